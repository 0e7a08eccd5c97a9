#!/usr/bin/python3
"""The seed's Table 3 at its own flow times, beside the shortened runs of docs/validation.md.

usage: scripts/table3_full_report.py RUNS_DIR [--short docs/validation.md] [--prefill PREFILL.h5]
                                     [--out docs]

RUNS_DIR holds run1 .. run7 of `scripts/seed_table3.sh PREFILL.h5 RUNS_DIR` (the full flow times;
run 5 with `--set output.snapshot_every_turns=0.25`, so that the seed's 2.55 s and 4.95 s are
snapshots); runs not finished are listed as missing. --short: the report whose "Runs" table
holds the shortened runs (`SHORT=1`), read for the comparison. Writes OUT/validation-full.md and
OUT/figures/validation-full/*.png. Needs python3-matplotlib python3-h5py.

What it reports, per run: the output over the seed's window (the last half of the flow time),
the 90-degree outputs against time with the window's drift (least-squares slope of the interval
rates against time, and its standard error) and the first half of the window against the
second; the specific output fitted over the full runs beside the shortened ones; at 100 rpm the
coordination distribution (seed Fig 9) and the packing across and along the channel (Figs 14,
15) at the seed's flow times 2.55 s and 4.95 s, from the snapshots nearest to them.
"""
import argparse
import glob
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from validation_report import (SEED_GEOMETRY, SEED_TABLE3, SEED_TABLE4, draw_packing,  # noqa: E402
                               fit, helix_offset, load_run, packing_states)

SEED_FLOW_TIMES = (2.55, 4.95)  # s at 100 rpm: the seed's Figs 9, 14, 15


def shortened_outputs(report):
    """{run: (flow time [s], output [kg/h])} from the "Runs" table of a validation report."""
    out = {}
    if not report or not os.path.exists(report):
        return out
    row = re.compile(r"^\| (\d) \| (\d+) \| \d+ \| ([0-9.]+) \| [^|]* \| ([0-9.]+) \|")
    text = open(report).read()
    if "## Runs" not in text:
        return out
    runs = text[text.index("## Runs"):]
    for line in runs[:runs.find("\n## ", 3)].splitlines():  # the shortened runs' table only
        m = row.match(line)
        if m:
            out[int(m.group(1))] = (float(m.group(3)), float(m.group(4)))
    return out


def interval_rates(run, origin=None):
    """(interval mid-times from origin [s], 90-degree outputs [kg/h], origin) at the section;
    origin: the pre-fill's end when given (a run continued from a later checkpoint then keeps
    its flow times), else the run's first observation."""
    h = run["h5"]
    t = h["time_series/time_s"]
    m = h["time_series/mass_beyond_section_kg"]
    start = t[0] if origin is None else origin
    return 0.5 * (t[1:] + t[:-1]) - start, np.diff(m) / np.diff(t) * 3600, start


def drift(t, q):
    """Least-squares slope of q against t [kg/h per s] and its standard error."""
    if len(t) < 3:
        return float("nan"), float("nan")
    A = np.vstack([t, np.ones_like(t)]).T
    (b, a), *_ = np.linalg.lstsq(A, q, rcond=None)
    res = q - (b * t + a)
    se = math.sqrt(float(res @ res) / (len(t) - 2) / float(((t - t.mean()) ** 2).sum()))
    return float(b), se


def geometric_coordination(x, rad, c, g):
    """Contacts per pellet counted from the positions alone: overlapping pellets, the barrel
    (r + a > R_b), the root (r - a < R_r) and a flight face (normal gap < a), for the snapshots
    of runs made before snapshots carried their own step's contact record. Counts overlaps, not
    compressive forces: a few % above the record (the check in the report)."""
    n = len(rad)
    order = np.argsort(x[:, 0])
    xs, rs = x[order], rad[order]
    reach = 2 * rs.max()
    lo = np.searchsorted(xs[:, 0], xs[:, 0] - reach)
    hi = np.searchsorted(xs[:, 0], xs[:, 0] + reach)
    pairs = np.zeros(n, int)
    for i in range(n):
        j = np.arange(lo[i], hi[i])
        j = j[j != i]
        d = np.linalg.norm(xs[j] - xs[i], axis=1)
        pairs[i] = int((d < rs[j] + rs[i]).sum())
    z = np.empty(n, int)
    z[order] = pairs
    L = g["L"]
    b = L / (2 * math.pi)
    r = np.hypot(x[:, 1], x[:, 2])
    th = np.arctan2(x[:, 2], x[:, 1])
    rm = 0.5 * (g["Rb"] + g["Rr"])
    a = g["e"] * math.sqrt(rm * rm + b * b) / rm
    u = (x[:, 0] - b * th - c) % L  # axial distance from the flight band's centre
    gap = np.minimum(u - a / 2, L - a / 2 - u) * r / np.sqrt(r * r + b * b)
    z += (r + rad > g["Rb"]).astype(int) + (r - rad < g["Rr"]).astype(int) + (gap < rad).astype(int)
    return z


def snapshots_at(run, times):
    """{seed time: (snapshot file, its flow time)} for the snapshots nearest to each time."""
    snaps = sorted(glob.glob(os.path.join(run["folder"], "snapshots", "snapshot_*.h5")))
    start = float(run["h5"]["time_series/time_s"][0])
    have = []
    for sp in snaps:
        with h5py.File(sp, "r") as f:
            have.append((float(f.attrs["time_s"]) - start, sp))
    out = {}
    for want in times:
        if have:
            t, sp = min(have, key=lambda p: abs(p[0] - want))
            if abs(t - want) < 0.08:
                out[want] = (sp, t)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs")
    ap.add_argument("--short", default="docs/validation.md")
    ap.add_argument("--prefill")
    ap.add_argument("--out", default="docs")
    ap.add_argument("--note", action="append", default=[], metavar="RUN=TEXT",
                    help="a line on one run under the table (why it was continued, say)")
    a = ap.parse_args()
    notes = dict((int(n.split("=", 1)[0]), n.split("=", 1)[1]) for n in a.note)
    figdir = os.path.join(a.out, "figures", "validation-full")
    os.makedirs(figdir, exist_ok=True)
    runs = {k: load_run(os.path.join(a.runs, f"run{k}")) for k in SEED_TABLE3}
    done = {k: r for k, r in runs.items() if r and "time_series/time_s" in r["h5"]}
    short = shortened_outputs(a.short)
    t_prefill = None  # the flow time's origin: the pre-fill's end
    if a.prefill and os.path.exists(a.prefill):
        with h5py.File(a.prefill, "r") as f:
            t_prefill = float(f.attrs["time_s"])
    lines = []
    P = lines.append
    P("# The seed's Table 3 at its own flow times")
    P("")
    P("Generated by `scripts/table3_full_report.py RUNS --short docs/validation.md --out docs` (RUNS = "
      "the `scripts/seed_table3.sh PREFILL.h5 RUNS` folder: the full flow times from the pre-fill of "
      "`cases/seed/prefill.toml`, run 5 with `--set output.snapshot_every_turns=0.25`). The shortened "
      "runs (`SHORT=1`) are those of docs/validation.md. Inputs are the seed's Table 2, untouched.")
    P("")
    P("## Runs")
    P("")
    P("| run | rpm | flow time [s] | window [s] | output at 4.5 L/D [kg/h] ± se | 90° intervals | drift over the window [kg/h per s] ± se | first / second half of the window [kg/h] | steady (summary) | shortened run: flow time [s], output [kg/h] | full − shortened | largest overlap [d] | wall [s] | particle-steps/s |")
    P("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    xs, ys, xs_short, ys_short, cont = [], [], [], [], []
    series = {}
    for k, (rpm, t_seed) in SEED_TABLE3.items():
        r = done.get(k)
        sh = short.get(k)
        if sh:
            xs_short.append(rpm)
            ys_short.append(sh[1])
        if not r:
            P(f"| {k} | {rpm} | {t_seed} (not run) | | | | | | | "
              f"{'%.2f, %.2f' % sh if sh else ''} | | | | |")
            continue
        s = r["summary"]
        o = s.get("output", {})
        q, se = o.get("kg_per_h", float("nan")), o.get("standard_error_kg_per_h", float("nan"))
        t, rates, start = interval_rates(r, t_prefill)
        w0, w1 = o.get("window_start_s", start) - start, o.get("window_end_s", start) - start
        sel = (t >= w0) & (t <= w1)
        b, bse = drift(t[sel], rates[sel])
        half = 0.5 * (w0 + w1)
        first = rates[sel & (t < half)].mean() if (sel & (t < half)).any() else float("nan")
        second = rates[sel & (t >= half)].mean() if (sel & (t >= half)).any() else float("nan")
        series[k] = (t, rates, w0, w1)
        flow = s.get("simulated_seconds", 0) - start
        P(f"| {k} | {rpm} | {flow:.2f} | {w0:.2f}–{w1:.2f} | {q:.2f} ± {se:.2f} | {int(sel.sum())} | "
          f"{b:+.2f} ± {bse:.2f} | {first:.1f} / {second:.1f} | {'yes' if o.get('steady') else 'no'} | "
          f"{'%.2f, %.2f' % sh if sh else '–'} | {('%+.2f (%+.1f %%)' % (q - sh[1], 100 * (q - sh[1]) / sh[1])) if sh else '–'} | "
          f"{np.nanmax(r['h5'].get('time_series/max_overlap_fraction', [np.nan])):.2f} | "
          f"{s.get('wall_seconds', 0):.0f} | {s.get('particle_steps_per_second', 0):.3g} |")
        xs.append(rpm)
        ys.append(q)
        if t_prefill is not None and r["h5"]["time_series/time_s"][0] - t_prefill > 0.05:
            cont.append(f"run {k} ({rpm} rpm) was continued (`--from`) from a checkpoint at flow time "
                        f"{r['h5']['time_series/time_s'][0] - t_prefill:.2f} s; its folder holds the "
                        "90° outputs from there on. " + notes.get(k, ""))
    P("")
    for c in cont:
        P("- " + c)
    if cont:
        P("")
    P("(Output: the mass through the section at 4.5 L/D over the window, the last half of the flow "
      "time, and its standard error over the 90° intervals (summary.json `output`). Drift: the "
      "least-squares slope of the 90° outputs against time inside the window; a steady output has "
      "a slope within about two standard errors of zero. Shortened: docs/validation.md, the same "
      "pre-fill and case, 1.5–2 revolutions at 100–180 rpm, 0.75–1 at 10–50 rpm.)")
    P("")

    if series:
        fig, ax = plt.subplots(figsize=(6.4, 4))
        for k, (t, rates, w0, w1) in series.items():
            line, = ax.plot(t, rates, "-", lw=0.8, label=f"{SEED_TABLE3[k][0]} rpm")
            sel = (t >= w0) & (t <= w1)
            ax.hlines(rates[sel].mean(), w0, w1, colors=line.get_color(), linestyles="--", lw=1.2)
            if k in short:
                ax.plot([short[k][0]], [short[k][1]], "o", color=line.get_color(), ms=5, mfc="none")
        ax.set_xlabel("flow time from the pre-fill [s]")
        ax.set_ylabel("output at 4.5 L/D per 90° [kg/h]")
        ax.legend(fontsize=7)
        ax.set_title("dashed: the window's mean; circles: the shortened run's output at its flow time", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(figdir, "output_vs_time.png"), dpi=150)
        plt.close(fig)
        P("![90-degree outputs against time](figures/validation-full/output_vs_time.png)")
        P("")

    moved = [(k, done[k]["summary"]["output"]["kg_per_h"], short[k]) for k in sorted(done)
             if k in short and "output" in done[k]["summary"]]
    if moved:
        P("What moved: " + "; ".join(
            f"{SEED_TABLE3[k][0]} rpm {q:.1f} kg/h at {SEED_TABLE3[k][1]} s against {sh[1]:.1f} at "
            f"{sh[0]:.2f} s ({100 * (q - sh[1]) / sh[1]:+.1f} %)" for k, q, sh in moved) + ". "
            "Why: the 90° outputs rise over the first seconds of flow (the figure) while the channel "
            "past the hopper fills from the pre-fill's state and the hopper's head builds; the shortened "
            "runs averaged over that rise, the full runs' windows (the last half of the seed's flow "
            "time) lie on the plateau. A full run is steady when its drift is within about two "
            "standard errors of zero and its two half-windows agree within their spread.")
        P("")
    P("## Specific output (seed Fig 8, Table 4)")
    P("")
    if xs:
        origin = fit(xs, ys)[0]
        per_run = ", ".join(f"{y / x:.3f} at {x} rpm" for x, y in zip(xs, ys))
        P(f"Full flow times, {len(xs)} run(s): slope through the origin **{origin:.3f} kg/h/rpm** "
          f"(per run: {per_run}).")
        sel = [i for i, x in enumerate(xs_short) if x in xs]
        if sel:
            so = fit([xs_short[i] for i in sel], [ys_short[i] for i in sel])[0]
            P(f"The shortened runs at the same speeds: {so:.3f} kg/h/rpm; all seven shortened runs: "
              f"{fit(xs_short, ys_short)[0]:.3f} kg/h/rpm.")
        P("")
        P("| source | specific output [kg/h/rpm] | full runs − source |")
        P("|---|---|---|")
        for name, v in SEED_TABLE4:
            P(f"| {name} | {v:.2f} | {origin - v:+.3f} ({100 * (origin - v) / v:+.1f} %) |")
        P("")
    else:
        P("No full run finished.")
        P("")

    r5 = done.get(5)
    if r5:
        at = snapshots_at(r5, SEED_FLOW_TIMES)
        P("## 100 rpm at the seed's flow times (seed Figs 9, 14, 15)")
        P("")
        if not at:
            P("Run 5 holds no snapshot near 2.55 s or 4.95 s (run it with "
              "`--set output.snapshot_every_turns=0.25`).")
        h = r5["h5"]
        fig, ax = plt.subplots(figsize=(5, 3.6))
        if "coordination/contacts" in h:
            c = h["coordination/contacts"]
            f0 = h["coordination/frequency_start"]
            ax.plot(c, f0, "k-o", ms=3, label="t = 0, contact record (all pellets)")
            P(f"- t = 0 (the settled pre-fill), contact record, all pellets: mean {(c * f0).sum():.2f}.")
        g = SEED_GEOMETRY
        snap_files = [sp for sp, _ in at.values()]
        states = packing_states(r5, a.prefill, snap_files)
        recorded = {}
        for sp, t in at.values():
            with h5py.File(sp, "r") as f:
                zr = np.rint(f["pellets/coordination"][:]).astype(int)
            if zr.max() > 0:
                recorded[round(t, 3)] = zr
        for t, x, rad, c in states:
            # the screw's channel only: the pellets of the hopper touch walls this count ignores
            rr = np.hypot(x[:, 1], x[:, 2])
            keep = (rr <= g["Rb"]) & (x[:, 0] > 0) & (x[:, 0] < 7 * g["L"])
            rows = [(geometric_coordination(x, rad, c, g)[keep], "overlaps", "-o")]
            if round(t, 3) in recorded:
                rows.append((recorded[round(t, 3)][keep], "contact record", "--s"))
            for z, how, style in rows:
                cnt = np.bincount(z, minlength=16)[:16]
                freq = cnt / cnt.sum()
                ax.plot(np.arange(16), freq, style, ms=3, label=f"t = {t:.2f} s, {how}")
                P(f"- t = {t:.2f} s, {how}: mean {z.mean():.2f}, mode {int(np.argmax(cnt))}, "
                  f"{100 * freq[:2].sum():.0f} % of the pellets with fewer than two contacts "
                  f"({len(z)} pellets in the channel).")
        P("")
        P("(Overlaps: pellets and walls that the pellet overlaps, counted from the positions, so that "
          "every flow time is counted alike: the snapshots of this run near 2.55 s hold no contact "
          "record, written a step after an observation before snapshots asked for their own step's. "
          "Contact record: the contacts the run's force loop counted, those pushing (F_n > 0); with "
          "Walton–Braun, an unloading contact keeps a plastic overlap at zero force, so the record "
          "counts fewer. The seed counts contacts, not said which; its Fig 9 is to be compared in "
          "shape and shift, not level.)")
        ax.set_xlabel("contacts per pellet (pellets and walls)")
        ax.set_ylabel("normalised frequency")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(figdir, "fig9_coordination_flow_times.png"), dpi=150)
        plt.close(fig)
        P("")
        P("![coordination at the flow times](figures/validation-full/fig9_coordination_flow_times.png)")
        P("")
        # the same states as Fig 9's: the pre-fill and the snapshots at the seed's times
        for ln in draw_packing(states, os.path.join(figdir, "fig14_packing_across.png"),
                               os.path.join(figdir, "fig15_packing_along.png")):
            P("- Packing at " + ln + ".")
        P("")
        P("![packing across](figures/validation-full/fig14_packing_across.png)")
        P("")
        P("![packing along](figures/validation-full/fig15_packing_along.png)")
        P("")
        P("(Pellet centres binned in the helical channel, each pellet whole in the bin of its centre: "
          "the bins next to a flight are biased low; scripts/validation_report.py, "
          "`snapshot_packing`.)")
        P("")
    with open(os.path.join(a.out, "validation-full.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {os.path.join(a.out, 'validation-full.md')} and {figdir}/")
    summarise_in(os.path.join(a.out, "validation.md"), lines)


SECTION = "## Table 3 at the seed's own flow times"


def summarise_in(report, lines):
    """The full runs' table, fit and what moved, as a section of the validation report (replaced
    when there, else added at its end: scripts/validation_report.py keeps what follows its
    LIGGGHTS section, so the section survives a regeneration of the shortened runs)."""
    if not os.path.exists(report):
        return
    text = open(report).read()
    head = next(i for i, ln in enumerate(lines) if ln.startswith("| run | rpm"))
    end = next(i for i in range(head, len(lines)) if not lines[i].startswith("|"))
    runs = [ln for ln in lines[head:end] if "(not run)" not in ln]
    fit_line = next((ln for ln in lines if ln.startswith("Full flow times,")), "")
    moved = next((ln for ln in lines if ln.startswith("What moved:")), "")
    body = [SECTION, "",
            "The Table 3 runs of the section \"Runs\" are shortened; these are the seed's own flow times, from the same "
            "pre-fill (`scripts/seed_table3.sh PREFILL.h5 RUNS`, then `scripts/table3_full_report.py "
            "RUNS`). The 90° outputs against time, Fig 9 and Figs 14–15 at the seed's 2.55 s and 4.95 s: "
            "docs/validation-full.md.", ""] + runs + ["", fit_line, "", moved, ""]
    block = "\n".join(body)
    if SECTION in text:
        start = text.index(SECTION)
        nxt = text.find("\n## ", start + len(SECTION))
        text = text[:start] + block + (text[nxt + 1:] if nxt >= 0 else "")
    else:
        text = text.rstrip("\n") + "\n\n" + block
    with open(report, "w") as f:
        f.write(text.rstrip("\n") + "\n")
    print("updated", report)


if __name__ == "__main__":
    main()
