#!/usr/bin/python3
"""The validation report against the seed paper, from the Table 3 run folders.

usage: scripts/validation_report.py RUNS_DIR [--plug PLUG_DIR] [--plug-dem PLUG_DEM_DIR]
                                    [--plug-dem-density RHO] [--settle SETTLE_DIR]
                                    [--prefill PREFILL.h5] [--out docs]

RUNS_DIR holds run1 .. run7 (scripts/seed_table3.sh); runs not finished are listed as missing.
PLUG_DIR: a `feedzone plug cases/seed/plug-table2.toml` folder (the plug model's open discharge for
the same extruder); PLUG_DEM_DIR: the same with the DEM's own bulk density. Writes
OUT/validation.md and OUT/figures/validation/*.png. SETTLE_DIR: a 100 rpm flow run from the
pre-fill settled longer (scripts/seed_settle_sensitivity.sh), compared interval by interval with
run5's start: the sensitivity to the settling threshold. Needs python3-matplotlib python3-h5py.
"""
import argparse
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import h5py  # noqa: E402
import numpy as np  # noqa: E402

SEED_TABLE3 = {1: (10, 15), 2: (20, 15), 3: (30, 10), 4: (50, 6), 5: (100, 5), 6: (150, 5), 7: (180, 5)}
SEED_TABLE4 = [
    ("Experiment (Moysey & Thompson)", 1.36),
    ("DEM, Moysey & Thompson", 1.34),
    ("DEM, seed paper", 1.31),
    ("Darnell-Mol (seed)", 1.23),
    ("Tadmor-Klein (seed)", 0.93),
]


def load_run(folder):
    s = os.path.join(folder, "summary.json")
    if not os.path.exists(s):
        return None
    with open(s) as f:
        summary = json.load(f)
    r = {"summary": summary, "folder": folder}
    h = os.path.join(folder, "results.h5")
    if os.path.exists(h):
        with h5py.File(h, "r") as f:
            r["h5"] = {}

            def grab(name, obj):
                if isinstance(obj, h5py.Dataset):
                    r["h5"][name] = np.array(obj)

            f.visititems(grab)
    return r


def fit(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    origin = float((x @ y) / (x @ x))
    A = np.vstack([x, np.ones_like(x)]).T
    slope, icpt = np.linalg.lstsq(A, y, rcond=None)[0]
    res = y - (slope * x + icpt)
    r2 = 1 - float(res @ res) / float(((y - y.mean()) ** 2).sum()) if len(x) > 2 else float("nan")
    return origin, float(slope), float(icpt), r2


def plug_value(folder):
    if not folder:
        return None
    p = os.path.join(folder, "summary.json")
    if not os.path.exists(p):
        return None
    with open(p) as f:
        s = json.load(f)
    od = s.get("open_discharge") or {}
    return od.get("specific_output_kg_per_h_per_rpm", s.get("specific_output_kg_per_h_per_rpm"))


# ---- Packing at the seed's flow times (Figs 14, 15) from the run's snapshots ----
# The observers' profiles are averages over the averaging window; the seed shows the packing at
# several flow times. Pellet centres of a snapshot (and of the pre-fill for t = 0) are binned in
# the helical channel: the flight's helix offset c comes from the snapshot's own flight triangles
# (x - b theta over their vertices), u = (x - b theta - c) mod L is the axial distance from the
# band's centre, the channel's centre line is at x_c = x - u + L/2, xi = 1 at the pushing flank
# (u = a/2) and 0 at the trailing one (u = L - a/2), as dem/observers/helical_coordinates.hpp.
# Each pellet counts whole in the bin of its centre (the observers split it exactly); bins as the
# observers': 0.30 rad of the channel along it, ten across it over one whole turn at 2.5 L/D.
SEED_GEOMETRY = dict(Rb=0.0254, Rr=0.01524, L=0.0508, e=0.00508)


def helix_offset(f, b, L):
    names = [n.decode() if isinstance(n, bytes) else n for n in f["walls/names"][:]]
    k = names.index("flights")
    idx = np.unique(f["walls/cells"][:][f["walls/wall"][:] == k].ravel())
    p = f["walls/points"][:][idx]
    q = 2 * math.pi * ((p[:, 0] - b * np.arctan2(p[:, 2], p[:, 1])) % L) / L
    return (math.atan2(np.sin(q).mean(), np.cos(q).mean()) % (2 * math.pi)) * L / (2 * math.pi)


def snapshot_packing(positions, radii, c, g):
    Rb, Rr, L = g["Rb"], g["Rr"], g["L"]
    b = L / (2 * math.pi)
    rm = 0.5 * (Rb + Rr)
    a = g["e"] * math.sqrt(rm * rm + b * b) / rm  # axial flight thickness
    W = L - a
    r = np.hypot(positions[:, 1], positions[:, 2])
    keep = (r >= Rr) & (r <= Rb)
    x, th, vol = positions[keep, 0], np.arctan2(positions[keep, 2], positions[keep, 1]), \
        4 / 3 * math.pi * radii[keep] ** 3
    u = (x - b * th - c) % L
    xc = x - u + L / 2
    xi = 1 - (u - a / 2) / W
    ring = 0.5 * (Rb * Rb - Rr * Rr)
    dx = b * 0.30  # 0.30 rad along the channel
    edges = np.arange(0, 7 * L + dx, dx)
    along = np.histogram(xc, bins=edges, weights=vol)[0] / (W * 0.30 * ring)
    x0 = 2.5 * 2 * Rb
    sel = np.abs(xc - x0) <= L / 2
    across = np.histogram(xi[sel], bins=np.linspace(0, 1, 11), weights=vol[sel])[0] / (
        W / 10 * 2 * math.pi * ring)
    return 0.5 * (edges[1:] + edges[:-1]) / (2 * Rb), along, np.linspace(0.05, 0.95, 10), across


def packing_states(run5, prefill, snaps):
    """(flow time, positions, radii, helix offset) of the pre-fill (t = 0, when given) and of the
    snapshot files snaps, for snapshot_packing."""
    g = SEED_GEOMETRY
    b = g["L"] / (2 * math.pi)
    start = float(run5["h5"]["time_series/time_s"][0])
    states = []
    if prefill and os.path.exists(prefill) and snaps:
        with h5py.File(snaps[0], "r") as f:
            c0, t0 = helix_offset(f, b, g["L"]), float(f.attrs["time_s"])
        with h5py.File(prefill, "r") as f:
            # the screw stands where the first snapshot has it, less the turns in between
            turns = (t0 - start) * run5["summary"]["screw_speed_rpm"] / 60
            shift = (turns - round(turns)) * g["L"]  # whole turns bring the helix back
            states.append((0.0, f["particles/x"][:], f["particles/radius"][:], (c0 - shift) % g["L"]))
    for sp in snaps:
        with h5py.File(sp, "r") as f:
            states.append((float(f.attrs["time_s"]) - start, f["pellets/position"][:],
                           f["pellets/radius"][:], helix_offset(f, b, g["L"])))
    return states


def draw_packing(states, across_png, along_png):
    """Figs 14 (across the channel at 2.5 L/D) and 15 (along it) for the states; a line of
    figures per state."""
    fig1, ax1 = plt.subplots(figsize=(5, 3.6))
    fig2, ax2 = plt.subplots(figsize=(6, 3.6))
    lines = []
    for t, x, rad, c in states:
        xa, pa, xi, pc = snapshot_packing(x, rad, c, SEED_GEOMETRY)
        ax1.plot(xi, pc, "-o", ms=3, label=f"t = {t:.2f} s")
        ax2.plot(xa, pa, "-", lw=1, label=f"t = {t:.2f} s")
        m = (xa > 2) & (xa < 6.5) & (pa > 0)
        lines.append(f"t = {t:.2f} s: across at 2.5 L/D {pc.min():.2f}–{pc.max():.2f} (core "
                     f"{pc[3:7].mean():.2f}, flights {pc[0]:.2f} / {pc[-1]:.2f}); along 2–6.5 L/D "
                     f"{pa[m].min():.2f}–{pa[m].max():.2f}, mean {pa[m].mean():.2f}")
    ax1.set_xlabel("across the channel: 0 trailing flight, 1 pushing flight")
    ax1.set_ylabel("packing fraction at 2.5 L/D (one turn)")
    ax1.legend(fontsize=7)
    fig1.tight_layout()
    fig1.savefig(across_png, dpi=150)
    ax2.set_xlabel("channel centre line [L/D]")
    ax2.set_ylabel("packing fraction, 100 rpm")
    ax2.legend(fontsize=7)
    fig2.tight_layout()
    fig2.savefig(along_png, dpi=150)
    plt.close(fig1)
    plt.close(fig2)
    return lines


def flow_time_packing(run5, prefill, figdir, P):
    """Figs 14 and 15 at the flow times the run holds: the pre-fill (t = 0) and the snapshots."""
    snaps = sorted(glob.glob(os.path.join(run5["folder"], "snapshots", "snapshot_*.h5")))
    if not snaps:
        return
    lines = draw_packing(packing_states(run5, prefill, snaps),
                         os.path.join(figdir, "fig14_packing_across_flow_times.png"),
                         os.path.join(figdir, "fig15_packing_along_flow_times.png"))
    P("At the flow times the 100 rpm run holds (the pre-fill and its snapshots; pellet centres "
      "binned, see the script): ")
    P("")
    for ln in lines:
        P("- " + ln)
    P("")
    P("![packing across, flow times](figures/validation/fig14_packing_across_flow_times.png)")
    P("")
    P("![packing along, flow times](figures/validation/fig15_packing_along_flow_times.png)")
    P("")
    P("The seed (Figs 14, 15, at 0, 2.55 and 4.95 s): small variations across at rest, then a "
      "maximum at the channel core, non-symmetrical towards the flights, rising with time; along "
      "the channel no fluctuations under the hopper, then cyclic ones at the screw's frequency "
      "(peaks at the bottom of the channel) between about 0.5 and 0.7, the channel less filled "
      "towards the discharge. Our flow times are shorter (the run is 1.2 s). Ours: the core "
      "denser than the flanks, the trailing side loosest (the bins next to each flight count "
      "pellet centres, which keep a radius from the flight: biased low there); along the channel "
      "flat at 0.55–0.60 under and after the hopper to about 4 L/D, then one deep minimum per "
      "turn (the empty top of a partly filled channel) and the bed thinning towards the "
      "discharge.")
    P("")


def across_velocity_by_depth(run5):
    """The down-channel velocity across the channel from the run's last snapshot, split into the
    root and barrel halves of the depth, lab and screw frame (helical_coordinates.hpp: e_l =
    (b e_x + r e_theta)/N, screw frame v - omega e_x x, omega = -2 pi rpm/60): whether the seed's
    sign change between the flights hides at one depth. Five bins across, one turn at 2.5 L/D."""
    snaps = sorted(glob.glob(os.path.join(run5["folder"], "snapshots", "snapshot_*.h5")))
    if not snaps:
        return []
    g = SEED_GEOMETRY
    Rb, Rr, L = g["Rb"], g["Rr"], g["L"]
    b = L / (2 * math.pi)
    rm = 0.5 * (Rb + Rr)
    a = g["e"] * math.sqrt(rm * rm + b * b) / rm
    W = L - a
    om = -2 * math.pi * run5["summary"]["screw_speed_rpm"] / 60
    with h5py.File(snaps[-1], "r") as f:
        c = helix_offset(f, b, L)
        x, v, t = f["pellets/position"][:], f["pellets/velocity"][:], float(f.attrs["time_s"])
    r = np.hypot(x[:, 1], x[:, 2])
    th = np.arctan2(x[:, 2], x[:, 1])
    keep = (r >= Rr) & (r <= Rb)
    x, v, r, th = x[keep], v[keep], r[keep], th[keep]
    u = (x[:, 0] - b * th - c) % L
    xc, xi = x[:, 0] - u + L / 2, 1 - (u - a / 2) / W
    n = np.sqrt(b * b + r * r)
    lab = (b * v[:, 0] + r * (-np.sin(th) * v[:, 1] + np.cos(th) * v[:, 2])) / n
    screw = lab - om * r * r / n
    sel = np.abs(xc - 2.5 * 2 * Rb) <= L / 2
    out = []
    start = float(run5["h5"]["time_series/time_s"][0])
    for lo, hi, name in ((0, 0.5, "root half"), (0.5, 1.0, "barrel half")):
        m = sel & (r - Rr >= lo * (Rb - Rr)) & (r - Rr < hi * (Rb - Rr))
        k = np.minimum((xi[m] * 5).astype(int), 4)
        fl = [lab[m][k == i].mean() for i in range(5)]
        fs = [screw[m][k == i].mean() for i in range(5)]
        out.append(f"{name} of the depth ({int(m.sum())} pellets, t = {t - start:.2f} s): lab "
                   + ", ".join(f"{q:+.3f}" for q in fl) + "; screw frame "
                   + ", ".join(f"{q:+.3f}" for q in fs) + " m/s (trailing → pushing)")
    return out


def window_from_series(run):
    """The averaging window's output again from the run's time series: every observation from
    the window's start less half a step (the schedule of app/observe/measurements.cpp since the
    rounding fix), the net mass through the section over that span, and the spread of the
    whole intervals in it."""
    h, s = run["h5"], run["summary"]
    t = h.get("time_series/time_s")
    m = h.get("time_series/mass_beyond_section_kg")
    start = (s.get("measurements") or {}).get("window_start_s")
    if t is None or m is None or start is None:
        return None
    sel = t >= start - 0.5 * s.get("dt_s", 0)
    tt, mm = t[sel], m[sel]
    if len(tt) < 2:
        return None
    rates = np.diff(mm) / np.diff(tt) * 3600
    return dict(mean=float((mm[-1] - mm[0]) / (tt[-1] - tt[0]) * 3600),
                sd=float(np.std(rates, ddof=1)) if len(rates) > 1 else 0.0,
                intervals=len(rates), start=float(tt[0]), end=float(tt[-1]))


def settle_row(settle_dir, run5):
    """The settling threshold's sensitivity: the 90-degree outputs of a 100 rpm run from the
    pre-fill settled longer against run5's first intervals (the same start but for the settling)."""
    if not settle_dir or not run5:
        return "not measured"
    s = load_run(settle_dir)
    if not s or "time_series/mass_flow_kg_per_h" not in s["h5"]:
        return "not measured (no run in " + os.path.basename(settle_dir) + ")"
    a = s["h5"]["time_series/mass_flow_kg_per_h"]
    b = run5["h5"]["time_series/mass_flow_kg_per_h"]
    n = min(len(a), len(b))
    a, b = a[:n], b[:n]
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 1:
        return "not measured (no common interval)"
    ma, mb = float(np.mean(a[ok])), float(np.mean(b[ok]))
    longer = load_run(os.path.join(os.path.dirname(settle_dir), "longer"))
    ke_note = ""
    if longer:
        n_p = longer["summary"]["ledger"]["in_domain"]
        ke_note = (f" (0.3 s more at rest: KE per pellet {longer['summary']['kinetic_energy_final_J'] / n_p:.2e} J, "
                   f"against the threshold's {1e-3 * 945 * math.pi / 6 * 0.003 ** 3 * 9.81 * 0.003:.2e} J, 1e-3 m g d)")
    return (f"pre-fill settled 0.3 s longer{ke_note}, then 100 rpm: output over the first {int(ok.sum())} "
            f"90° intervals {ma:.1f} kg/h against {mb:.1f} kg/h from the pre-fill as it is, "
            f"{100 * (ma - mb) / mb:+.1f} %; the run-to-run noise of the seed at 100 rpm is in docs/speed-accuracy.md")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs")
    ap.add_argument("--plug")
    ap.add_argument("--plug-dem")
    ap.add_argument("--plug-dem-density", default="?", help="the bulk density of --plug-dem, for the table")
    ap.add_argument("--settle", help="a 100 rpm run from a longer-settled pre-fill (sensitivity)")
    ap.add_argument("--prefill", help="the pre-fill checkpoint (t = 0 of the flow-time packing)")
    ap.add_argument("--out", default="docs")
    a = ap.parse_args()
    figdir = os.path.join(a.out, "figures", "validation")
    os.makedirs(figdir, exist_ok=True)

    runs = {k: load_run(os.path.join(a.runs, f"run{k}")) for k in SEED_TABLE3}
    done = {k: r for k, r in runs.items() if r}
    lines = []
    P = lines.append
    P("# Validation against the seed paper")
    P("")
    # The command as a reader would type it (folders by role, not this machine's paths).
    cmd = "scripts/validation_report.py RUNS"
    if a.plug:
        cmd += " --plug PLUG"
    if a.plug_dem:
        cmd += f" --plug-dem PLUG_DEM --plug-dem-density {a.plug_dem_density}"
    if a.settle:
        cmd += " --settle SETTLE"
    if a.prefill:
        cmd += " --prefill PREFILL.h5"
    cmd += " --out docs"
    P("Generated by `" + cmd + "` (RUNS = the `SHORT=1 scripts/seed_table3.sh PREFILL.h5 RUNS` "
      "folder; PLUG = `feedzone plug cases/seed/plug-table2.toml --out PLUG`, PLUG_DEM the same with "
      "`--set plug_bulk_density.value=` the DEM's bulk density; SETTLE = "
      "`scripts/seed_settle_sensitivity.sh PREFILL.h5 SETTLE`) from the Table 3 run "
      "folders of `scripts/seed_table3.sh` (which start from the pre-fill of `cases/seed/prefill.toml`). "
      "Inputs are the seed's Table 2, untouched; what the paper does not give is ours and listed below. "
      "Nothing was fitted to the paper's results.")
    P("")
    P("## Runs")
    P("")
    P("| run | rpm | seed flow time [s] | ours [s] | window [s] | output at 4.5 L/D [kg/h] | spread (sd of 90° intervals) [kg/h] | intervals | wall [s] | particle-steps/s |")
    P("|---|---|---|---|---|---|---|---|---|---|")
    xs, ys, sds, too_short, recomputed = [], [], [], [], []
    for k, (rpm, t) in SEED_TABLE3.items():
        r = runs[k]
        if not r:
            P(f"| {k} | {rpm} | {t} | not run | | | | | | |")
            continue
        s = r["summary"]
        w = s.get("mass_flow_window", {})
        q = s.get("mass_flow_kg_per_h", float("nan"))
        again = window_from_series(r)
        if again and again["intervals"] > s.get("mass_flow_intervals", 0):
            # a run made before the observation-schedule fix lost whole intervals to rounding
            recomputed.append(f"{rpm} rpm ({s.get('mass_flow_intervals', 0)} → {again['intervals']} "
                              f"intervals, {q:.2f} → {again['mean']:.2f} kg/h)")
            s = dict(s, mass_flow_kg_per_h=again["mean"], mass_flow_std_kg_per_h=again["sd"],
                     mass_flow_intervals=again["intervals"])
            w = {"start_s": again["start"], "end_s": again["end"]}
            q = again["mean"]
        P(f"| {k} | {rpm} | {t} | {s.get('simulated_seconds', 0) - r['h5'].get('time_series/time_s', [0])[0]:.2f} | "
          f"{w.get('start_s', 0):.2f}–{w.get('end_s', 0):.2f} | {q:.2f} | {s.get('mass_flow_std_kg_per_h', float('nan')):.2f} | "
          f"{s.get('mass_flow_intervals', 0)} | {s.get('wall_seconds', 0):.0f} | {s.get('particle_steps_per_second', 0):.3g} |")
        if s.get("mass_flow_intervals", 0) < 1:
            too_short.append(f"{rpm} rpm")  # no whole 90-degree interval inside the window
            continue
        xs.append(rpm)
        ys.append(q)
        sds.append(s.get("mass_flow_std_kg_per_h", 0.0))
    P("")

    P("## Specific output (seed Fig 8, Table 4)")
    P("")
    if len(xs) >= 2:
        origin, slope, icpt, r2 = fit(xs, ys)
        P(f"Least squares over the {len(xs)} runs: slope through the origin **{origin:.3f} kg/h/rpm**; "
          f"with an intercept {slope:.3f} kg/h/rpm (intercept {icpt:.2f} kg/h, R² {r2:.4f}).")
        P("")
        P("| source | specific output [kg/h/rpm] | feedzone − source |")
        P("|---|---|---|")
        P(f"| **feedzone DEM** (this report) | **{origin:.3f}** | |")
        for name, v in SEED_TABLE4:
            P(f"| {name} | {v:.2f} | {origin - v:+.3f} ({100 * (origin - v) / v:+.1f} %) |")
        pv = plug_value(a.plug)
        if pv:
            P(f"| feedzone Darnell–Mol, ρ_b = 524.5 kg/m³ (`feedzone plug cases/seed/plug-table2.toml`) | {pv:.3f} | {origin - pv:+.3f} |")
        pd = plug_value(a.plug_dem)
        if pd:
            P(f"| feedzone Darnell–Mol, ρ_b = {a.plug_dem_density} kg/m³ from the DEM's packing at 4.5 L/D, 100 rpm (`--set plug_bulk_density.value=...`) | {pd:.3f} | {origin - pd:+.3f} |")
        fig, ax = plt.subplots(figsize=(5, 3.6))
        ax.errorbar(xs, ys, yerr=sds, fmt="o", capsize=3,
                    label="feedzone DEM, 4.5 L/D (bars: sd of the 90° intervals)")
        xx = np.linspace(0, max(xs) * 1.05, 50)
        ax.plot(xx, origin * xx, "-", label=f"fit through 0: {origin:.3f} kg/h/rpm")
        ax.plot(xx, 1.31 * xx, "--", color="grey", label="seed DEM: 1.31 kg/h/rpm")
        ax.plot(xx, 1.36 * xx, ":", color="k", label="experiment: 1.36 kg/h/rpm")
        ax.set_xlabel("screw speed [rpm]")
        ax.set_ylabel("output [kg/h]")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(figdir, "fig8_output_vs_speed.png"), dpi=150)
        plt.close(fig)
        P("")
        P("![output against speed](figures/validation/fig8_output_vs_speed.png)")
    else:
        P("Fewer than two runs finished: no fit yet.")
    P("")

    # Fig 9: coordination distributions.
    P("## Coordination number distribution (seed Fig 9)")
    P("")
    fig, ax = plt.subplots(figsize=(5, 3.6))
    drew = False
    for k, label in ((5, "100 rpm"), (4, "50 rpm")):
        r = done.get(k)
        if not r or "coordination/contacts" not in r["h5"]:
            continue
        c = r["h5"]["coordination/contacts"]
        if not drew:
            ax.plot(c, r["h5"]["coordination/frequency_start"], "k-o", ms=3, label="t = 0 (settled pre-fill)")
            drew = True
        ax.plot(c, r["h5"]["coordination/frequency_end"], "-o", ms=3, label=label)
        zs = (c * r["h5"]["coordination/frequency_start"]).sum()
        ze = (c * r["h5"]["coordination/frequency_end"]).sum()
        P(f"- {label}: mean coordination {zs:.2f} at t = 0, {ze:.2f} over the window.")
    if drew:
        ax.set_xlabel("contacts per pellet (pellets and walls)")
        ax.set_ylabel("normalised frequency")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(figdir, "fig9_coordination.png"), dpi=150)
        P("")
        P("![coordination](figures/validation/fig9_coordination.png)")
        P("")
        P("The seed: the core of the distribution decreases with increasing screw speed, its shape kept.")
    plt.close(fig)
    P("")

    r = done.get(5)
    if r:
        h = r["h5"]
        P("## Velocities at 100 rpm (seed Figs 10–12)")
        P("")
        if "profiles/along_channel/x_LD" in h:
            x = h["profiles/along_channel/x_LD"]
            m = h["profiles/along_channel/packing"] > 0.05
            fig, ax = plt.subplots(figsize=(5, 3.6))
            ax.plot(x[m], h["profiles/along_channel/v_cross_m_s"][m], "-", label="cross-channel (screw frame)")
            ax.plot(x[m], h["profiles/along_channel/v_down_m_s"][m], "-", label="down-channel (screw frame)")
            ax.set_xlabel("axial position [L/D]")
            ax.set_ylabel("mean velocity [m/s]")
            ax.legend(fontsize=7)
            fig.tight_layout()
            fig.savefig(os.path.join(figdir, "fig10_velocity_along.png"), dpi=150)
            plt.close(fig)
            P("![velocity along](figures/validation/fig10_velocity_along.png)")
            P("")
        if "profiles/across_channel/xi" in h:
            xi = h["profiles/across_channel/xi"]
            vd = h["profiles/across_channel/v_down_m_s"]
            vc = h["profiles/across_channel/v_cross_m_s"]
            fig, ax = plt.subplots(figsize=(5, 3.6))
            ax.plot(xi, vd, "-o", ms=3, label="down-channel")
            ax.plot(xi, vc, "-s", ms=3, label="cross-channel")
            ax.axhline(0, color="grey", lw=0.5)
            ax.set_xlabel("across the channel: 0 trailing flight, 1 pushing flight")
            ax.set_ylabel("mean velocity, screw frame [m/s]")
            ax.legend(fontsize=7)
            fig.tight_layout()
            fig.savefig(os.path.join(figdir, "fig11_12_velocity_across.png"), dpi=150)
            plt.close(fig)
            P("![velocity across](figures/validation/fig11_12_velocity_across.png)")
            P("")
            vdl = h.get("profiles/across_channel/v_lab_down")
            vcl = h.get("profiles/across_channel/v_lab_cross")
            P(f"At 2.5 L/D, screw frame: down-channel velocity near the pushing flight {vd[-1]:+.3f} m/s, near "
              f"the trailing flight {vd[0]:+.3f} m/s, mean {np.mean(vd):+.3f} m/s; cross-channel mean "
              f"{np.mean(vc):+.3f} m/s.")
            if vdl is not None and vcl is not None:
                P(f"Barrel (lab) frame: down-channel near the pushing flight {vdl[-1]:+.3f} m/s, near the trailing "
                  f"flight {vdl[0]:+.3f} m/s, mean {np.mean(vdl):+.3f} m/s; cross-channel mean {np.mean(vcl):+.3f} m/s.")
            P("")
            gap = vd[-1] - vd[0]
            P(f"Across the channel the screw-frame down-channel velocity changes by {gap:+.3f} m/s from the "
              f"trailing to the pushing flight, {100 * gap / np.mean(vd):+.0f} % of its mean; it is lowest "
              "next to both flights (their friction) and highest in the middle: a plug-like profile.")
            P("")
            for ln in across_velocity_by_depth(r):
                P("- Down-channel velocity across the channel, " + ln)
            P("")
            P("The seed: down-channel positive near the pushing flight and negative near the trailing one, "
              "positive on average, \"a significant gradient from the trailing to the pushing flight, with a nil "
              "velocity at the centre\" (its conclusions); cross-channel positive. It does not say in which "
              "frame; the helical basis "
              "and both frames are defined in dem/observers/helical_coordinates.hpp (a pellet at rest in the "
              "barrel has screw-frame down-channel velocity −ω r²/N > 0).")
            P("")

    P("## Packing fraction (seed Figs 14, 15)")
    P("")
    fig, ax = plt.subplots(figsize=(5, 3.6))
    any_across = False
    for k, (rpm, _) in SEED_TABLE3.items():
        r = done.get(k)
        if r and "profiles/across_channel/xi" in r["h5"]:
            ax.plot(r["h5"]["profiles/across_channel/xi"], r["h5"]["profiles/across_channel/packing"], "-o", ms=3,
                    label=f"{rpm} rpm")
            any_across = True
    if any_across:
        ax.set_xlabel("across the channel: 0 trailing flight, 1 pushing flight")
        ax.set_ylabel("packing fraction at 2.5 L/D")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(figdir, "fig14_packing_across.png"), dpi=150)
        P("![packing across](figures/validation/fig14_packing_across.png)")
        P("")
    plt.close(fig)
    r = done.get(5)
    if r and "profiles/along_channel/x_LD" in r["h5"]:
        h = r["h5"]
        x, pk = h["profiles/along_channel/x_LD"], h["profiles/along_channel/packing"]
        fig, ax = plt.subplots(figsize=(5, 3.6))
        ax.plot(x, pk, "-")
        ax.set_xlabel("axial position [L/D]")
        ax.set_ylabel("packing fraction, 100 rpm")
        fig.tight_layout()
        fig.savefig(os.path.join(figdir, "fig15_packing_along.png"), dpi=150)
        plt.close(fig)
        m = pk > 0.05
        P("![packing along](figures/validation/fig15_packing_along.png)")
        P("")
        near = (x > 4.0) & (x < 5.0)
        P(f"At 100 rpm the packing along the filled channel ranges {pk[m].min():.2f}–{pk[m].max():.2f}, "
          f"{pk[near].mean():.3f} around the flow section (4–5 L/D) "
          f"(seed: 0.5–0.7 along the channel, the bed less filled towards the discharge).")
    P("")
    if done.get(5):
        flow_time_packing(done[5], a.prefill, figdir, P)
    P("## Reading")
    P("")
    if len(xs) >= 2:
        P(f"- Specific output: {origin:.3f} kg/h/rpm from {len(xs)} of the seven speeds, "
          f"{100 * (origin - 1.31) / 1.31:+.1f} % against the seed's DEM and {100 * (origin - 1.36) / 1.36:+.1f} % "
          "against the experiment. Nothing was tuned; the difference is not explained yet (candidates: the "
          "hopper and its level feed, which the paper does not give, and the short flow times below).")
    for k in sorted(done):
        ts = done[k]["h5"].get("time_series/mass_flow_kg_per_h")
        if ts is None:
            continue
        f = ts[np.isfinite(ts)]
        if len(f) >= 3:
            P(f"- {SEED_TABLE3[k][0]} rpm: the 90° output went from {f[0]:.1f} to {f[-1]:.1f} kg/h over the run "
              "(first and last interval): the shortened runs are still settling into their flow, so the "
              "full-length runs may move the slope.")
    if recomputed:
        P("- Window recomputed from the time series (the run was made before the observation "
          "schedule's rounding fix, which had dropped whole intervals at the window's edges): "
          + "; ".join(recomputed) + ".")
    if too_short:
        P(f"- Left out of the fit: {', '.join(too_short)} — the shortened run has no whole 90° interval "
          "inside its averaging window (its output column reads 0); it needs its longer flow time.")
    missing = [f"{SEED_TABLE3[k][0]} rpm" for k in SEED_TABLE3 if not runs[k]]
    if missing:
        P(f"- Not run yet: {', '.join(missing)} (`SHORT=1 RUNS=\"1 2 3\" scripts/seed_table3.sh PREFILL.h5 DIR`).")
    P("- Across the channel at 2.5 L/D the down-channel velocity does not change sign between the flights "
      "in either frame, over the window or in the last snapshot, in the root or the barrel half of the "
      "depth, unlike the seed's Fig 11; the seed does not state its frame or its averaging, and this is "
      "open.")
    P("")
    P('## Rolling resistance and the pour')
    P('')
    P("Rolling resistance (`contact.rolling_friction`, `contact.wall_rolling_friction`, docs/contact-laws.md) is off in every run above (mu_r = 0: the seed's spheres roll freely). Its measured effect on `cases/pour.toml` (epsd, the same mu_r on pellets and walls): the poured bulk density falls from 549.2 kg/m³ (mu_r 0) to 546.0 (0.1) and 538.0 (0.3), -2 %; the core packing from 0.623 to 0.611 and 0.610. The table and the calibration procedure are in docs/contact-laws.md; mu_r is a pellet property to be measured with a pour or a heap, never fitted to an extruder's output. Its effect on the Table 3 output (from the pre-fill) is not measured yet; its effect on the conveying of a full channel of the same screw is measured below (\"Rolling resistance, channel depth and pellet size\").")
    P('')
    P("## What the paper does not give: our choices")
    P("")
    P("| item | ours | where | sensitivity |")
    P("|---|---|---|---|")
    P("| hopper | opening 1.5 leads long (76.2 mm) × 40 mm over the first turns, 150 mm high | cases/seed/prefill.toml | not measured (each pre-fill is ~30 min); the feed rate is the seed's, so the hopper size changes only where the pellets land |")
    P("| settling threshold | KE per pellet < 1e-3 m g d (rms speed 7.7 mm/s) | prefill.settle_kinetic_energy | "
      + settle_row(a.settle, done.get(5)) + " |")
    P("| feed during the flow runs | hopper kept filled to 0.10 m above the barrel (level mode) | cases/seed/table3.toml | the seed keeps feeding but gives no rate |")
    P("| averaging window | the last 3/4 of each shortened run (SHORT=1) | output.average_start_fraction | docs/speed-accuracy.md measures the window as a knob |")
    P("| flight thickness | 5.08 mm normal at the mean radius, converted to an axial one | screw.flight_thickness_kind | docs/extruder-scene.md |")
    P("| bins | along: 0.30 rad at the root (the seed's); across: 10 bins over the channel width, one 0.30 rad window at 2.5 L/D turning with the screw | output.* | the along-channel bins split pellets exactly; the across bins sample each cut pellet with 1,024 points (worst 1.5 % of a pellet's volume, rms 0.25 %) |")
    P("")
    per_s = [r["summary"]["wall_seconds"] / (r["summary"]["simulated_seconds"] - r["h5"]["time_series/time_s"][0])
             for r in done.values() if "time_series/time_s" in r["h5"] and r["summary"].get("wall_seconds")]
    cost = f"{np.median(per_s):.0f}" if per_s else "?"
    hours = f"{61 * np.median(per_s) / 3600:.0f}" if per_s else "?"
    P(f"Flow times: the seed's Table 3 runs are 61 s of flow in all, about {hours} hours on one core here "
      f"(median {cost} s of wall time per simulated second, 22,500-26,000 pellets, dt 1e-5 s, in the runs above). "
      "The runs above are shortened "
      "(`SHORT=1`: 1.5–2 revolutions at 100–180 rpm, 0.75–1 at 10–50 rpm; the window "
      "is the last 3/4 of each run). At the low speeds the window is a fraction of a revolution and "
      "the flight passing the counting section makes the mean uncertain (the spread column). Wall "
      "times above are on one core of the shared 2-core machine with a second run beside it. The "
      "full-length runs are `scripts/seed_table3.sh PREFILL.h5` (resumable); those made so far, "
      "beside these, are in docs/validation-full.md (`scripts/table3_full_report.py`).")
    P("")
    # Sections measured by other scripts (bench/periodic_screw_vs_liggghts.sh) are kept as they are.
    kept = "## feedzone against LIGGGHTS in a periodic screw"
    target = os.path.join(a.out, "validation.md")
    if os.path.exists(target):
        with open(target) as f:
            old = f.read()
        if kept in old:
            lines.append(old[old.index(kept):].rstrip("\n"))
    with open(target, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote", os.path.join(a.out, "validation.md"))


if __name__ == "__main__":
    main()
