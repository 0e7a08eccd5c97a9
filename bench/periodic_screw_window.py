#!/usr/bin/env python3
"""Mass flow and pellet-pellet coordination of a periodic screw section over a window of frames,
the same definitions for both codes: mass flow = total axial momentum / period (sum m v_x / P),
coordination = 2 x (pairs whose centres are closer than r_i + r_j, minimum image along x) / N.
Frames: feedzone export CSVs (id,x,y,z,vx,vy,vz,wx,wy,wz,d,rho) or LIGGGHTS custom dumps
(ITEM: ATOMS id x y z vx vy vz radius mass). Prints: frames, mean and sample spread of each.
usage: periodic_screw_window.py PERIOD FRAME..."""
import math
import sys


def read_csv(path):
    out = []
    with open(path) as f:
        head = f.readline().strip().split(",")
        col = {n: k for k, n in enumerate(head)}
        for line in f:
            c = line.strip().split(",")
            if len(c) < len(head):
                continue
            x, y, z = float(c[col["x"]]), float(c[col["y"]]), float(c[col["z"]])
            r = 0.5 * float(c[col["d"]])
            m = float(c[col["rho"]]) * 4.0 / 3.0 * math.pi * r ** 3
            out.append((x, y, z, float(c[col["vx"]]), r, m))
    return out


def read_dump(path):
    out = []
    with open(path) as f:
        lines = f.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[k].split()[2:]
    col = {n: j for j, n in enumerate(names)}
    for l in lines[k + 1:]:
        c = l.split()
        if len(c) != len(names):
            continue
        out.append((float(c[col["x"]]), float(c[col["y"]]), float(c[col["z"]]),
                    float(c[col["vx"]]), float(c[col["radius"]]), float(c[col["mass"]])))
    return out


def measure(pellets, period):
    flow = sum(p[5] * p[3] for p in pellets) / period  # kg/s
    rmax = max(p[4] for p in pellets)
    h = 2 * rmax
    nx = max(3, int(period // h))
    hx = period / nx
    cells = {}
    for i, p in enumerate(pellets):
        key = (int(math.floor((p[0] % period) / hx)) % nx, int(math.floor(p[1] / h)),
               int(math.floor(p[2] / h)))
        cells.setdefault(key, []).append(i)
    pairs = 0
    for (cx, cy, cz), members in cells.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    other = cells.get(((cx + dx) % nx, cy + dy, cz + dz))
                    if not other:
                        continue
                    for i in members:
                        pi = pellets[i]
                        for j in other:
                            if j <= i:
                                continue
                            pj = pellets[j]
                            ddx = pj[0] - pi[0]
                            ddx -= period * round(ddx / period)
                            dd = ddx * ddx + (pj[1] - pi[1]) ** 2 + (pj[2] - pi[2]) ** 2
                            if dd < (pi[4] + pj[4]) ** 2:
                                pairs += 1
    return flow * 3600, 2.0 * pairs / len(pellets)


def stats(v):
    m = sum(v) / len(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return m, s


def main():
    period = float(sys.argv[1])
    flows, coords = [], []
    for path in sys.argv[2:]:
        pellets = read_csv(path) if path.endswith(".csv") else read_dump(path)
        g, z = measure(pellets, period)
        flows.append(g)
        coords.append(z)
    (gm, gs), (zm, zs) = stats(flows), stats(coords)
    print("frames %d pellets %d mass_flow_kg_per_h %.4g spread %.3g coordination %.4f spread %.4f"
          % (len(flows), len(pellets), gm, gs, zm, zs))


if __name__ == "__main__":
    main()
