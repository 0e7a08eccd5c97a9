#!/usr/bin/python3
"""Plot the plug pressure (log scale) and conveying angle along the screw from a
`feedzone plug` profile.h5. Usage: /usr/bin/python3 scripts/plot_plug.py profile.h5 pressure.png
Needs Debian's python3-matplotlib and python3-h5py."""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(h5_path, png_path):
    with h5py.File(h5_path, "r") as f:
        g = f["profile"]
        l = g["position"][:]
        p = g["pressure"][:]
        th = g["conveying_angle"][:]
        model = f.attrs.get("model", b"")
        model = model.decode() if isinstance(model, bytes) else str(model)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.semilogy(l * 1e3, p, "b-", label="pressure P")
    ax.set_xlabel("axial position l [mm]")
    ax.set_ylabel("P [Pa]", color="b")
    ax2 = ax.twinx()
    ax2.plot(l * 1e3, th, "r--", label="conveying angle")
    ax2.set_ylabel("conveying angle [deg]", color="r")
    ax.set_title(f"feedzone plug: {model}")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
