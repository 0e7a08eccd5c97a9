#!/usr/bin/env python3
"""Draws DIR/pareto.png from DIR/study.json (written by `feedzone study`): for each measured
quantity, the cost of every run (its CPU time where measured, else its wall time) against its deviation from its knob's reference,
one marker per run, one colour and marker shape per knob, the tolerance as a dashed line.
Usage: study_report.py DIR. Prints "figure: PATH" for the figure it wrote."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("output_rel", "output_rel", "|Δ output| / output", 100.0, "%"),
    ("packing_abs", "packing_abs", "|Δ mean packing fraction|", 1.0, ""),
    ("coordination_tv", "coordination_tv", "TV distance, coordination", 1.0, ""),
    ("velocity_rel_rms", "velocity_rel_rms", "velocity RMS diff. / ref. RMS", 100.0, "%"),
]
MARKERS = "osD^v<>pPX*h"


def main(folder):
    d = Path(folder)
    study = json.loads((d / "study.json").read_text())
    runs = [r for r in study["runs"] if r.get("finished")]
    knobs = [k["key"] for k in study["knobs"]]
    tol = study["tolerances"]
    # The cost: CPU seconds where the study measured them for every run, else wall seconds.
    cost_key = "cpu_seconds" if runs and all(r.get("cpu_seconds") is not None for r in runs) \
        else "wall_seconds"
    cost_label = ("cost: CPU time of the run [s]" if cost_key == "cpu_seconds"
                  else "cost: wall time of the run [s]")
    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    for ax, (key, tol_key, label, scale, unit) in zip(axes.flat, PANELS):
        for i, knob in enumerate(knobs):
            pts = [r for r in runs if r["knob"] == knob and r[cost_key] is not None]
            xs, ys, names = [], [], []
            for r in pts:
                v = r["deviation"][key]
                if v is None:
                    continue
                xs.append(r[cost_key])
                ys.append(abs(v) * scale)
                names.append(r["value"] + (" *" if r["reference"] else ""))
            if not xs:
                continue
            line = ax.plot(xs, ys, MARKERS[i % len(MARKERS)], ms=7, alpha=0.85, label=knob)[0]
            for x, y, n in zip(xs, ys, names):
                ax.annotate(n, (x, y), fontsize=7, xytext=(4, 3), textcoords="offset points",
                            color=line.get_color())
        ax.axhline(tol[tol_key] * scale, ls="--", color="grey", lw=1, label="tolerance")
        ax.set_xlabel(cost_label)
        ax.set_ylabel(label + (f" [{unit}]" if unit else ""))
        ax.set_ylim(bottom=0)
        ax.set_xlim(left=0)
        ax.grid(alpha=0.3)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    seen = {}
    for h, lab in zip(handles, labels):
        seen.setdefault(lab, h)
    for ax in axes.flat[1:]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.suptitle(f"Speed against accuracy: {study['case']} (* = the knob's reference)")
    fig.tight_layout(rect=(0, 0, 0.83, 0.96))
    fig.legend(list(seen.values()), list(seen.keys()), loc="center right", fontsize=8)
    out = d / "pareto.png"
    fig.savefig(out, dpi=110)
    print(f"figure: {out}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1])
