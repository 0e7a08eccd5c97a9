#!/usr/bin/env python3
"""Table and figure of the full-channel conveying study (scripts/rolling_study.sh: rolling
resistance, channel depth, pellet size) against Darnell-Mol open discharge at the DEM's own bulk
density (`feedzone plug` with pressure_out = pressure_in, flow_area = "channel", the run's screw,
barrel and friction; Tadmor-Klein with equal stress ratios gives the same open-discharge angle, so
it is not a second column).

Usage: python3 scripts/rolling_study_report.py RUNS_DIR FEEDZONE_BINARY OUT_DIR
Per run (RUNS_DIR/NAME/): output and its standard error and steady verdict (summary.json), the
packing and coordination averaged over the window (results.h5 time series), and from the
snapshots in the window: the bed's co-rotation (mean angular velocity of the pellets about the
screw axis, lab frame, over the screw's) and the mean axial velocity over the positive
displacement speed (lead x N)."""
import glob, json, math, os, subprocess, sys, tempfile
import h5py
import numpy as np

runs_dir, exe, out = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(out, exist_ok=True)
RHO_S = 945.0


def case_value(resolved, section, key, default=None, text=False):
    sec = None
    for line in open(resolved):
        s = line.split('#')[0].strip()
        if s.startswith('['):
            sec = s.strip('[]')
        elif '=' in s and sec == section and s.split('=')[0].strip() == key:
            v = s.split('=', 1)[1].strip()
            return v.strip('"') if text else float(v)
    return default


def pellet_of(resolved):
    """sphere, or the clump preset with its spheres and aspect (the [pellet] keys)."""
    if case_value(resolved, "pellet", "shape", "sphere", text=True) != "clump":
        return "sphere"
    preset = case_value(resolved, "pellet", "preset", "lentil", text=True)
    n = case_value(resolved, "pellet", "spheres", 3)
    a = case_value(resolved, "pellet", "aspect", 0.6)
    return f"{preset} ({n:.0f} spheres, aspect {a:g})"


def plug_open_discharge(H, rpm, rho_b, model, D, lead, e, mu_b, mu_s):
    text = f"""[plug]
model = "{model}"
flow_area = "channel"
pressure_in = 1.0e3
pressure_out = 1.0e3
[plug_geometry]
barrel_diameter = {D}
channel_depth = {H}
lead = {lead}
flight_width = {e}
flights = 1
length = {2 * lead}
[plug_operation]
screw_speed_rpm = {rpm}
[plug_friction]
barrel = {mu_b}
screw = {mu_s}
[plug_bulk_density]
law = "constant"
value = {rho_b}
"""
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "plug.toml")
        open(p, "w").write(text)
        subprocess.run([exe, "plug", p, "--out", os.path.join(d, "o")], check=True,
                       stdout=subprocess.DEVNULL, env=dict(os.environ, FEEDZONE_PYTHON="true"))
        s = json.load(open(os.path.join(d, "o", "summary.json")))
    od = s["open_discharge"]
    return od["mass_flow_kg_per_h"], od["conveying_angle_deg"], s["positive_displacement_mass_flow_kg_per_h"]


rows = []
for d in sorted(glob.glob(os.path.join(runs_dir, "*", "summary.json"))):
    run = os.path.dirname(d)
    name = os.path.basename(run)
    s = json.load(open(d))
    if "heap" in s:
        continue  # an angle-of-repose heap (below), not a channel run
    res = os.path.join(run, "case.resolved.toml")
    H = case_value(res, "screw", "channel_depth")
    dia = case_value(res, "particles", "diameter")
    rpm = case_value(res, "kinematics", "rpm")
    mr = case_value(res, "contact", "rolling_friction", 0.0)
    geo = dict(D=case_value(res, "barrel", "diameter"), lead=case_value(res, "screw", "lead"),
               e=case_value(res, "screw", "flight_thickness"),
               mu_b=case_value(res, "barrel", "friction"), mu_s=case_value(res, "screw", "friction"))
    o = s["output"]
    t0 = o["window_start_s"] or 0.0
    with h5py.File(os.path.join(run, "results.h5")) as f:
        ts = f["time_series"]
        t = ts["time_s"][:]
        w = t >= t0
        packing = float(np.mean(ts["packing_by_turn"][:][w]))
        coord = float(np.mean(ts["coordination_mean"][:][w]))
    # The channel observers count member spheres; a clump's solid is its union (summary's ratio).
    packing /= s.get("initial_fill", {}).get("member_volume_over_union", 1.0)
    omega_s = 2 * math.pi * rpm / 60.0  # the screw turns at -omega_s about +x
    snap_turns = case_value(res, "output", "snapshot_every_turns", 1.0)
    corot, vax, c_barrel, c_root = [], [], [], []
    R_b = 0.5 * geo["D"]
    R_r = R_b - H
    for snap in sorted(glob.glob(os.path.join(run, "snapshots", "snapshot_*.h5"))):
        with h5py.File(snap) as f:
            x = f["pellets/position"][:]
            v = f["pellets/velocity"][:]
        # the snapshot's time: its index times the interval
        idx = int(os.path.basename(snap).split('_')[1].split('.')[0])
        ts_ = idx * snap_turns * 60.0 / rpm
        if ts_ < t0 - 1e-9 or v.shape[0] == 0:
            continue
        r2 = x[:, 1] ** 2 + x[:, 2] ** 2
        wx = (x[:, 1] * v[:, 2] - x[:, 2] * v[:, 1]) / r2
        corot.append(float(np.mean(wx)) / (-omega_s))
        # The layers one pellet diameter thick at the barrel and at the root: how much of the
        # screw's speed the pellets there carry (0 at the barrel: no slip there; 1 at the root).
        r = np.sqrt(r2)
        outer, inner = r > R_b - dia, r < R_r + dia
        if outer.any():
            c_barrel.append(float(np.mean(wx[outer])) / (-omega_s))
        if inner.any():
            c_root.append(float(np.mean(wx[inner])) / (-omega_s))
        vax.append(float(np.mean(v[:, 0])) / (geo["lead"] * rpm / 60.0))
    rho_b = RHO_S * packing
    dm, dm_theta, pd = plug_open_discharge(H, rpm, rho_b, "darnell_mol", **geo)
    rows.append(dict(name=name, pellet=pellet_of(res),
                     fill=s.get("initial_fill", {}).get("degree_of_fill", 1.0), H=H, d=dia, Hd=H / dia, rpm=rpm, mr=mr, out=o["kg_per_h"],
                     se=o["standard_error_kg_per_h"], steady=o["steady"], drift=o["drift_kg_per_h"],
                     drift_se=o["drift_standard_error_kg_per_h"], packing=packing,
                     coord=coord, corot=np.mean(corot) if corot else float('nan'),
                     vax=np.mean(vax) if vax else float('nan'),
                     c_barrel=np.mean(c_barrel) if c_barrel else float('nan'),
                     c_root=np.mean(c_root) if c_root else float('nan'), dm=dm, dm_theta=dm_theta,
                     pd=pd, wall=s["wall_seconds"], snaps=len(corot)))

rows.sort(key=lambda r: (r["rpm"], r["d"], r["H"], r["pellet"] != "sphere", r["pellet"], r["mr"]))
md = ["| run | pellet | rpm | H [mm] | d [mm] | H/d | mu_r | output [kg/h] ± se | drift across the window [kg/h] ± se | packing | Z | co-rotation: bed, barrel layer, root layer | v_x / (lead N) | Darnell-Mol [kg/h] (theta) | DEM / DM | wall [s] |",
      "|---|---|---:|---:|---:|---:|---:|---|---|---:|---:|---:|---:|---|---:|---:|"]
for r in rows:
    out_s = "null" if r["out"] is None else f'{r["out"]:.1f} ± {r["se"]:.1f}'
    drift_s = "" if r["drift"] is None else f'{r["drift"]:+.1f} ± {r["drift_se"]:.1f}' + (" (steady)" if r["steady"] else "")
    ratio = "" if r["out"] is None else f'{r["out"] / r["dm"]:.2f}'
    md.append(f'| {r["name"]} | {r["pellet"]} | {r["rpm"]:.0f} | {1e3 * r["H"]:.2f} | {1e3 * r["d"]:.0f} | {r["Hd"]:.2f} | {r["mr"]:.2f} | {out_s} | {drift_s} | {r["packing"]:.3f} | {r["coord"]:.2f} | {r["corot"]:.3f}, {r["c_barrel"]:.3f}, {r["c_root"]:.3f} | {r["vax"]:.3f} | {r["dm"]:.1f} ({r["dm_theta"]:.1f}°) | {ratio} | {r["wall"]:.0f} |')
open(os.path.join(out, "rolling_study.md"), "w").write("\n".join(md) + "\n")
json.dump(rows, open(os.path.join(out, "rolling_study.json"), "w"), indent=1, default=float)
print("\n".join(md))

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(1, 3, figsize=(13, 4))
sph = [r for r in rows if r["pellet"] == "sphere" and r["fill"] > 0.999]
# The clumps and the spheres at their solid fill (degree of fill below 1): points, not lines.
clumps = [r for r in rows if r["pellet"] != "sphere" or r["fill"] <= 0.999]
def tag(r):
    if r["pellet"] == "sphere":
        return f'spheres at fill {r["fill"]:.2f}, {r["rpm"]:.0f} rpm', "s"
    return f'{r["pellet"].split(" ")[0]} clump, {r["rpm"]:.0f} rpm', "^" if r["pellet"].startswith("lentil") else "D"
a = [r for r in sph if r["rpm"] == 100 and abs(r["d"] - 0.003) < 1e-9 and abs(r["H"] - 0.01016) < 1e-9]
a.sort(key=lambda r: r["mr"])
for rr, lab in ((a, "100 rpm"), (sorted([r for r in sph if r["rpm"] == 50], key=lambda r: r["mr"]), "50 rpm")):
    if rr:
        ax[0].errorbar([r["mr"] for r in rr], [r["out"] / r["rpm"] for r in rr],
                       yerr=[r["se"] / r["rpm"] for r in rr], marker="o", capsize=3, label="DEM " + lab)
for k, r in enumerate(clumps):  # the shape at mu_r = 0, beside the spheres' line
    lab, mk = tag(r)
    ax[0].errorbar([r["mr"] + 0.006 * (k + 1)], [r["out"] / r["rpm"]], yerr=[r["se"] / r["rpm"]],
                   marker=mk, ls="none", capsize=3, label=lab)
if a:
    ax[0].axhline(a[0]["dm"] / 100, ls="--", color="k", label="Darnell–Mol open discharge")
ax[0].set_xlabel("rolling friction μ_r (pellet–pellet and pellet–wall)")
ax[0].set_ylabel("specific output [kg/h/rpm]")
ax[0].set_title("seed screw, H/d 3.39, full periodic section")
ax[0].legend(fontsize=6)
for m, mk in ((0.0, "o"), (0.1, "s")):
    b = sorted([r for r in sph if r["rpm"] == 100 and abs(r["d"] - 0.003) < 1e-9 and abs(r["mr"] - m) < 1e-9], key=lambda r: r["Hd"])
    if b:
        ax[1].plot([r["Hd"] for r in b], [r["out"] / r["dm"] for r in b], marker=mk, label=f"d 3 mm, μ_r {m}")
    c = sorted([r for r in sph if r["rpm"] == 100 and abs(r["H"] - 0.01016) < 1e-9 and abs(r["mr"] - m) < 1e-9], key=lambda r: r["Hd"])
    if len(c) > 1:
        ax[1].plot([r["Hd"] for r in c], [r["out"] / r["dm"] for r in c], marker=mk, ls=":", label=f"H 10.16 mm, d varied, μ_r {m}")
ax[1].axhline(1, color="k", lw=0.8)
ax[1].set_xlabel("channel depth / pellet diameter H/d")
ax[1].set_ylabel("DEM output / Darnell–Mol (at the DEM's bulk density)")
ax[1].legend(fontsize=7)
ax[1].set_title("100 rpm")
for m, mk in ((0.0, "o"), (0.1, "s")):
    b = sorted([r for r in sph if r["rpm"] == 100 and abs(r["mr"] - m) < 1e-9], key=lambda r: r["Hd"])
    ax[2].plot([r["Hd"] for r in b], [r["corot"] for r in b], marker=mk, ls="none", label=f"μ_r {m}")
for r in clumps:
    lab, mk = tag(r)
    ax[2].plot([r["Hd"]], [r["corot"]], marker=mk, ls="none", label=lab)
ax[2].set_xlabel("H/d")
ax[2].set_ylabel("bed co-rotation ω_bed / ω_screw (lab frame)")
ax[2].legend(fontsize=6)
fig.tight_layout()
fig.savefig(os.path.join(out, "rolling-study.png"), dpi=110)


# The angle-of-repose heaps (cases/repose.toml, scripts/rolling_study.sh OUT repose): the angle
# against mu_r, for spheres and the clump pellets.
heaps = []
for d in sorted(glob.glob(os.path.join(runs_dir, "*", "summary.json"))):
    s = json.load(open(d))
    if "heap" not in s:
        continue
    res = os.path.join(os.path.dirname(d), "case.resolved.toml")
    h = s["heap"]
    heaps.append(dict(name=os.path.basename(os.path.dirname(d)), pellet=pellet_of(res),
                      mu=case_value(res, "contact", "friction"),
                      mr=case_value(res, "contact", "rolling_friction", 0.0),
                      angle=h["angle_of_repose_deg"], se=h["angle_standard_error_deg"],
                      rings=h["fitted_rings"], apex=h["apex_height_m"], toe=h["toe_radius_m"],
                      pellets=h["pellets"], ke=s.get("kinetic_energy_final_J"),
                      wall=s["wall_seconds"]))
if heaps:
    heaps.sort(key=lambda r: (r["pellet"] != "sphere", r["pellet"], r["mu"], r["mr"]))
    hm = ["| run | pellet | mu | mu_r | angle of repose [°] ± se | fitted rings | apex height [mm] | toe radius [mm] | final kinetic energy [J] | wall [s] |",
          "|---|---|---:|---:|---|---:|---:|---:|---:|---:|"]
    f = lambda v, fmt: "null" if v is None else format(v, fmt)
    for r in heaps:
        ang = (f'{f(r["angle"], ".1f")} ± {f(r["se"], ".1f")}' if r["angle"] is not None else
               "none: spread flat" if r["apex"] < 1.5 * 0.003 else "null")
        hm.append(f'| {r["name"]} | {r["pellet"]} | {r["mu"]:.2f} | {r["mr"]:.2f} | {ang} | {r["rings"]} | {1e3 * r["apex"]:.1f} | {1e3 * r["toe"]:.0f} | {f(r["ke"], ".2e")} | {r["wall"]:.0f} |')
    open(os.path.join(out, "repose.md"), "w").write("\n".join(hm) + "\n")
    print("\n".join(hm))
    fig, ax = plt.subplots(figsize=(5.5, 4))
    flat = [r for r in heaps if r["angle"] is None and r["apex"] < 1.5 * 0.003]
    if flat:  # no heap stands (the apex below 1.5 d): the pellets spread over the plate
        ax.plot([r["mr"] for r in flat], [0] * len(flat), marker="o", mfc="none", ls="none",
                color="C0", label="no heap: spread flat")
    sp = [r for r in heaps if r["pellet"] == "sphere" and r["angle"] is not None]
    ax.errorbar([r["mr"] for r in sp], [r["angle"] for r in sp], yerr=[r["se"] or 0 for r in sp],
                marker="o", capsize=3, label="spheres, μ " + ", ".join(sorted({f'{r["mu"]:g}' for r in sp})))
    for r in heaps:
        if r["pellet"] != "sphere" and r["angle"] is not None:
            ax.errorbar([r["mr"]], [r["angle"]], yerr=[r["se"] or 0], marker="^", ls="none",
                        capsize=3, label=r["pellet"] + f', μ_r {r["mr"]:g}')
    ax.set_xlabel("rolling friction μ_r (pellet–pellet and pellet–plate)")
    ax.set_ylabel("angle of repose [°]")
    ax.set_title("fixed-funnel heap, 3 mm HDPE (cases/repose.toml)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "repose.png"), dpi=110)
