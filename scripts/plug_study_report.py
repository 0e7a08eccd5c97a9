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
import re
import tomllib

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


PROGRESS = re.compile(r"t = ([0-9.]+) s .*? pellets (\d+) .*? fed +(\d+) +plate ([0-9.eE+-]+)/([0-9.eE+-]+) N")


def progress(folder):
    """The progress lines of FOLDER.log (scripts/plug_study.sh): (t, pellets, fed, F, F_target)."""
    log = folder.rstrip("/") + ".log"
    if not os.path.exists(log):
        return []
    return [tuple(float(g) for g in m.groups()) for m in map(PROGRESS.search, open(log)) if m]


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
    # The plate once the bed reaches it (its push first above half the target): the mean of
    # F / F_t over the progress lines from then on; and the output through the plate over the
    # averaged part (fed - the growth in the domain = through the plate, between two lines).
    lines = progress(folder)
    reached = [k for k, l in enumerate(lines) if l[4] > 0 and l[3] >= 0.5 * l[4]]
    row["t_reach"] = lines[reached[0]][0] if reached else None
    row["force_after"] = (float(np.mean([l[3] / l[4] for l in lines[reached[0]:]]))
                          if reached else None)
    cfg = tomllib.loads(case)
    row["G_plate"], row["fed"] = None, None
    if len(lines) > 1 and "feed" in s:
        t0 = cfg["output"].get("average_start_fraction", 0.5) * cfg["run"]["duration"]
        a = min(lines, key=lambda l: abs(l[0] - t0))
        b = lines[-1]
        d, rho = cfg["particles"]["diameter"], cfg["particles"]["density"]
        m = rho * math.pi / 6 * d ** 3  # one pellet (no size spread in these cases)
        if b[0] > a[0]:  # through the plate = the fed less the growth in the domain (the start's
            # pellets, lattice or pre-fill, cancel between the two lines)
            row["G_plate"] = ((b[2] - b[1]) - (a[2] - a[1])) * m / (b[0] - a[0]) * 3600
            row["fed"] = (b[2] - a[2]) * m / (b[0] - a[0]) * 3600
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
        end = cfg["screw"]["length"]
        row["end"] = end
        D = cfg["barrel"]["diameter"]
        row["D"] = D
        if x_i is not None:
            sel = [k for k, a in enumerate(x) if x_i <= a <= end]
            row["filled_LD"] = (end - x_i) / D
            row["dem_slope"] = slope_ln([x[k] for k in sel], [row["stress"][k] for k in sel])
            row["phi_filled"] = float(np.mean(row["packing"][sel])) if sel else None
            row["z_filled"] = float(np.mean(row["coordination"][sel])) if sel else None
        else:
            row["filled_LD"], row["dem_slope"] = None, None
            row["phi_filled"], row["z_filled"] = None, None
        row["plug_slope"] = None
        if "plug/profile" in f:
            pp = f["plug/profile"]
            row["plug_slope"] = slope_ln(pp["position_m"][()], pp["pressure_Pa"][()])
        # G in each window (the flow section's mass between a window's first and last
        # observation), and the bed's history: pellets in the domain and packing by turn.
        ts = f["time_series"]
        t, mb = ts["time_s"][()], ts["mass_beyond_section_kg"][()]
        row["t"], row["n_domain"] = t, ts["pellets_in_domain"][()]
        row["packing_by_turn"] = ts["packing_by_turn"][()]
        at = prof.attrs
        nw = int(at["windows"])
        t0, t1 = float(at["time_first_s"]), float(at["time_last_s"])
        row["G_windows"] = []
        for k in range(nw):
            a, b = t0 + k * (t1 - t0) / nw, t0 + (k + 1) * (t1 - t0) / nw
            ia, ib = int(np.argmin(abs(t - a))), int(np.argmin(abs(t - b)))
            if t[ib] > t[ia]:
                row["G_windows"].append((mb[ib] - mb[ia]) / (t[ib] - t[ia]) * 3600)
        row["window_x_LD"] = [x / D for x in f["coupling/transition/window_x_m"][()]] \
            if "coupling/transition/window_x_m" in f else []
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
        "| back pressure [Pa] | k1 [N/m] | transition L/D ± u (per window) | G at the flow section "
        "[kg/h] (per window) | through the plate [kg/h] | fed [kg/h] | filled length [L/D] | "
        "packing, Z over the filled part | plate force / target after the bed reached it (at t) | "
        "σ at the transition [Pa] | plug P at the section's end [Pa] | d ln σ/dx DEM [1/m] | "
        "d ln P/dx Darnell–Mol [1/m] | largest overlap [d] | wall [s] |",
        "|---:|---:|---|---|---:|---:|---:|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        wx = ", ".join(f"{x:.2f}" for x in r["window_x_LD"])
        tr = "none" if r["x_LD"] is None else f"{r['x_LD']:.2f} ± {r['u_LD']:.2f} ({wx})"
        gw = ", ".join(f"{g:.0f}" for g in r["G_windows"])
        plate = ("–" if r["force_after"] is None
                 else f"{r['force_after']:.3f} (from {r['t_reach']:.1f} s)")
        lines.append(
            f"| {r['P']:.0f} | {r['k']:.4g} | {tr} | {fmt(r['G'], '.1f')} ({gw}) | "
            f"{fmt(r['G_plate'], '.1f')} | {fmt(r['fed'], '.1f')} | {fmt(r['filled_LD'], '.2f')} | "
            f"{fmt(r['phi_filled'], '.3f')}, {fmt(r['z_filled'], '.2f')} | {plate} | "
            f"{fmt(r['P_t'], '.4g')} | {fmt(r['P_end'], '.4g')} | {fmt(r['dem_slope'], '.1f')} | "
            f"{fmt(r['plug_slope'], '.1f')} | {fmt(r['overlap'], '.3f')} | {fmt(r['wall_s'], '.0f')} |")
    table = "\n".join(lines) + "\n"
    md = a.md or os.path.join(a.study, "plug_study.md")
    open(md, "w").write(table)
    print(table)

    fig, ax = plt.subplots(2, 3, figsize=(15, 8.4))
    ax = ax.ravel()
    for r in rows:
        lab = f"{r['P'] / 1e3:g} kPa (k1 {r['k']:.3g})"
        ax[0].plot(r["x_LD_bins"], r["packing"], label=lab)
        c = ax[0].lines[-1].get_color()
        ax[1].plot(r["x_LD_bins"], r["coordination"], color=c, label=lab)
        st = np.where(r["stress"] > 0, r["stress"], np.nan)
        ax[2].semilogy(r["x_LD_bins"], st, color=c, label=lab)
        if r["x_LD"] is not None:
            for k in range(3):
                ax[k].axvline(r["x_LD"], ls=":", color=c)
            if r["plug_slope"] is not None and r["P_t"]:
                xs = np.linspace(r["x_i"], r["end"], 20)
                ax[2].semilogy(xs / r["D"], r["P_t"] * np.exp(r["plug_slope"] * (xs - r["x_i"])),
                               ls="--", color=c)
        ax[3].plot(r["t"], r["n_domain"], color=c, label=lab)
        pbt = r["packing_by_turn"]
        if pbt.ndim == 2 and pbt.shape[1] >= 4:
            ax[4].plot(r["t"], pbt[:, 3], color=c, label=lab)
            ax[4].plot(r["t"], pbt[:, 2], color=c, ls="--")
    P = [r["P"] / 1e3 for r in rows]
    ax[5].semilogx(P, [r["G"] for r in rows], "o-", label="G at the flow section")
    ax[5].semilogx(P, [r["G_plate"] for r in rows], "s--", label="through the plate")
    ax[5].set_ylabel("output [kg/h]")
    ax[5].set_xlabel("back pressure [kPa]")
    tx = ax[5].twinx()
    tx.errorbar([p for p, r in zip(P, rows) if r["x_LD"] is not None],
                [r["x_LD"] for r in rows if r["x_LD"] is not None],
                yerr=[r["u_LD"] for r in rows if r["x_LD"] is not None], fmt="k^:", label="transition")
    tx.set_ylabel("transition L/D (black)")
    ax[5].legend(fontsize=7, loc="lower left")
    end_LD = rows[0]["end"] / rows[0]["D"] + 0.1 if rows else 3
    for k, name in enumerate(["packing", "coordination (mechanical)",
                              "axial stress −σxx [Pa] (- - Darnell–Mol)"]):
        ax[k].set_xlabel("x / D_b")
        ax[k].set_ylabel(name)
        ax[k].set_xlim(0, end_LD)
    ax[2].set_ylim(bottom=1)
    ax[3].set_xlabel("t [s]")
    ax[3].set_ylabel("pellets in the domain")
    ax[4].set_xlabel("t [s]")
    ax[4].set_ylabel("packing of turn 4 (solid) and turn 3 (dashed)")
    ax[0].legend(fontsize=7)
    fig.suptitle("back pressure through the plate: along the channel (window mean; transition "
                 "dotted), the bed's history, and output and transition against P")
    fig.tight_layout()
    png = a.png or os.path.join(a.study, "plug_study.png")
    fig.savefig(png, dpi=100)
    print("wrote", md, png)


if __name__ == "__main__":
    main()
