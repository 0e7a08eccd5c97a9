#!/usr/bin/python3
"""The back-pressure study's table and figure (docs/coupling.md §6) from the run folders that
scripts/plug_study.sh made: one row per back pressure with the transition L/D +- u, the output,
the filled length, the plate's mean force against its target, packing and coordination at the
interface, the slope of ln(axial stress) along the DEM's filled part against the Darnell-Mol
slope for the same mass flow and bulk density (the plug model's profile from the interface), the
largest overlap and the wall time.

Usage: /usr/bin/python3 scripts/plug_study_report.py STUDY_DIR [--md OUT.md] [--png OUT.png]
"""
import argparse
import glob
import json
import math
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def slope_ln(x, y):
    """Least-squares slope of ln y against x over the points with y > 0 (1/m), or None."""
    pts = [(a, math.log(b)) for a, b in zip(x, y) if b > 0 and math.isfinite(b)]
    if len(pts) < 3:
        return None
    xs, ys = np.array([p[0] for p in pts]), np.array([p[1] for p in pts])
    return float(np.polyfit(xs, ys, 1)[0])


def run_row(folder):
    s = json.load(open(os.path.join(folder, "summary.json")))
    bp = s.get("back_pressure", {})
    row = {
        "folder": folder,
        "P": bp.get("target_pressure_Pa"),
        "k": None,
        "G": s.get("mass_flow_kg_per_h"),
        "x_LD": s.get("transition_location_LD"),
        "u_LD": s.get("transition_uncertainty_LD"),
        "P_t": s.get("pressure_at_transition_Pa"),
        "P_end": s.get("pressure_end_Pa"),
        "force_ratio": bp.get("mean_force_over_target"),
        "wide_open": bp.get("wide_open_fraction"),
        "overlap": bp.get("largest_overlap_fraction"),
        "wall_s": s.get("wall_seconds"),
        "released": bp.get("released_pellets"),
    }
    case = open(os.path.join(folder, "case.resolved.toml")).read()
    for line in case.splitlines():
        if line.strip().startswith("stiffness"):
            row["k"] = float(line.split("=")[1].split("#")[0])
            break
    with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
        prof = f["coupling/dem_profile"]
        x = prof["x_m"][()]
        row["x_LD_bins"] = prof["x_LD"][()]
        row["packing"] = prof["packing"][()]
        row["coordination"] = prof["coordination"][()]
        row["stress"] = prof["axial_stress_Pa"][()]
        iface = s.get("coupling", {}).get("interface", {})
        x_i = iface.get("position_m")
        row["x_i"] = x_i
        # Filled part: from the interface to the flights' end (screw.length), bins with load.
        end = float(case.split("[screw]")[1].split("length =")[1].split("\n")[0].split("#")[0])
        row["end"] = end
        D = 0.0508
        if x_i is not None:
            sel = [(a, b) for a, b in zip(x, row["stress"]) if x_i <= a <= end]
            row["filled_LD"] = (end - x_i) / D
            row["dem_slope"] = slope_ln([a for a, _ in sel], [b for _, b in sel])
        else:
            row["filled_LD"], row["dem_slope"] = None, None
        row["plug_slope"] = None
        if "plug/profile" in f:
            pp = f["plug/profile"]
            row["plug_slope"] = slope_ln(pp["position_m"][()], pp["pressure_Pa"][()])
    iface = s.get("coupling", {}).get("interface", {})
    row["phi_i"] = iface.get("packing")
    row["z_i"] = iface.get("coordination")
    return row


def fmt(v, spec):
    return "–" if v is None else format(v, spec)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("--md")
    ap.add_argument("--png")
    a = ap.parse_args()
    rows = [run_row(d) for d in sorted(glob.glob(os.path.join(a.study, "p*")))
            if os.path.exists(os.path.join(d, "summary.json"))]
    rows.sort(key=lambda r: r["P"])
    lines = [
        "| back pressure [Pa] | k1 [N/m] | transition L/D ± u | output [kg/h] | filled length [L/D] | "
        "plate force / target | packing, Z at the interface | σ at the transition [Pa] | "
        "plug P at the section's end [Pa] | d ln σ/dx DEM [1/m] | d ln P/dx Darnell–Mol [1/m] | "
        "largest overlap [d] | wall [s] |",
        "|---:|---:|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        tr = "none" if r["x_LD"] is None else f"{r['x_LD']:.2f} ± {r['u_LD']:.2f}"
        lines.append(
            f"| {r['P']:.0f} | {r['k']:.4g} | {tr} | {fmt(r['G'], '.1f')} | {fmt(r['filled_LD'], '.2f')} | "
            f"{fmt(r['force_ratio'], '.3f')} | {fmt(r['phi_i'], '.3f')}, {fmt(r['z_i'], '.2f')} | "
            f"{fmt(r['P_t'], '.4g')} | {fmt(r['P_end'], '.4g')} | {fmt(r['dem_slope'], '.1f')} | "
            f"{fmt(r['plug_slope'], '.1f')} | {fmt(r['overlap'], '.3f')} | {fmt(r['wall_s'], '.0f')} |")
    table = "\n".join(lines) + "\n"
    md = a.md or os.path.join(a.study, "plug_study.md")
    open(md, "w").write(table)
    print(table)

    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
    for r in rows:
        lab = f"{r['P'] / 1e3:g} kPa (k1 {r['k']:.3g})"
        ax[0].plot(r["x_LD_bins"], r["packing"], label=lab)
        ax[1].plot(r["x_LD_bins"], r["coordination"], label=lab)
        st = np.where(r["stress"] > 0, r["stress"], np.nan)
        ax[2].semilogy(r["x_LD_bins"], st, label=lab)
        if r["x_LD"] is not None:
            for k in range(3):
                ax[k].axvline(r["x_LD"], ls=":", color=ax[k].lines[-1].get_color())
    for k, name in enumerate(["packing", "coordination (mechanical)", "axial stress −σxx [Pa]"]):
        ax[k].set_xlabel("x / D_b")
        ax[k].set_ylabel(name)
        ax[k].set_xlim(0, rows[0]["end"] / 0.0508 + 0.1 if rows else 3)
    ax[0].legend(fontsize=7)
    fig.suptitle("back pressure through the plate: along the channel (window mean), transition dotted")
    fig.tight_layout()
    png = a.png or os.path.join(a.study, "plug_study.png")
    fig.savefig(png, dpi=110)
    print("wrote", md, png)


if __name__ == "__main__":
    main()
