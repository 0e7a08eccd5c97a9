"""Opens a feedzone results.xmf with ParaView's XDMF 3 reader, headless, and checks what it reads.

usage: pvpython --force-offscreen-rendering scripts/check_xdmf_paraview.py RESULTS.xmf \
           [PELLETS POINTS0 CELLS0 POINTS1 CELLS1 ...]

With each of ParaView's XDMF readers that names blocks (Xdmf3ReaderT, and XDMFReader, the
XDMF 2 reader), for every time step: the reader gives a "pellets" block (points with Radius, Velocity,
AngularVelocity, Id) and a "walls" block (triangles with the cell array Wall); with the counts
given, the pellet count and each step's wall point and cell counts must match. Prints
"paraview ok: N time steps" and exits 0, else names the first problem and exits 1. Nothing is
rendered. Needs ParaView's Python (Debian: paraview python3-paraview).
"""
import sys

import re

from paraview.simple import XDMFReader, Xdmf3ReaderT


def fail(msg):
    print("paraview check failed:", msg)
    sys.exit(1)


def blocks(data):
    """{name: dataset} of the leaves of a multiblock tree; "walls[1]" (Xdmf3 names the blocks of
    later time steps so) counts as "walls"."""
    out = {}
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        md = it.GetCurrentMetaData()
        name = md.Get(data.NAME()) if md is not None and md.Has(data.NAME()) else None
        out[re.sub(r"\[\d+\]$", "", name) if name else name] = it.GetCurrentDataObject()
        it.GoToNextItem()
    return out


def check(reader_name, reader, counts):
    times = list(reader.TimestepValues) if reader.TimestepValues else []
    if not times:
        fail(f"{reader_name}: no time steps")
    for k, t in enumerate(times):
        # Update at that time and read the reader's own output (builtin session): a Fetch would
        # update without the time and get every step at once.
        reader.UpdatePipeline(t)
        data = reader.GetClientSideObject().GetOutputDataObject(0)
        b = blocks(data)
        if "pellets" not in b or "walls" not in b:
            fail(f"{reader_name} t = {t}: blocks {sorted(str(n) for n in b)}, expected pellets "
                 "and walls")
        p, w = b["pellets"], b["walls"]
        for name in ("Radius", "Velocity", "AngularVelocity", "Id"):
            if p.GetPointData().GetArray(name) is None:
                fail(f"{reader_name} t = {t}: pellets have no point array {name}")
        if w.GetCellData().GetArray("Wall") is None:
            fail(f"{reader_name} t = {t}: walls have no cell array Wall")
        if counts:
            if p.GetNumberOfPoints() != counts[0]:
                fail(f"{reader_name} t = {t}: {p.GetNumberOfPoints()} pellets, expected "
                     f"{counts[0]}")
            if len(counts) >= 3 + 2 * k:
                want_points, want_cells = counts[1 + 2 * k], counts[2 + 2 * k]
                if w.GetNumberOfPoints() != want_points or w.GetNumberOfCells() != want_cells:
                    fail(f"{reader_name} t = {t}: walls {w.GetNumberOfPoints()} points "
                         f"{w.GetNumberOfCells()} cells, expected {want_points} and {want_cells}")
        print(f"{reader_name} t = {t:.6g} s: {p.GetNumberOfPoints()} pellets, "
              f"{w.GetNumberOfCells()} wall triangles")
    return len(times)


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    xmf = argv[1]
    counts = [int(a) for a in argv[2:]]
    n = check("Xdmf3ReaderT", Xdmf3ReaderT(FileName=[xmf]), counts)
    check("XDMFReader", XDMFReader(FileNames=[xmf]), counts)
    print(f"paraview ok: {n} time steps")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
