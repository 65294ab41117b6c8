#!/usr/bin/env python3
"""Checks a fields.vtu written in pieces (doc/theory.md §15): valid XML, the
pieces' cells add up to the mesh's, every compressed array decodes to its
size, the nodal PD displacement of the points on the edge y = max equals
the edge profile (profile_y_max.csv, written by other code from the same
node averages) to single precision, and each piece's cell data pd_u_x,
pd_u_y is that of its own cells: near the mean nodal displacement over each
cell's points (relative RMS difference).

usage: vtu_pieces.py OUTPUT_FOLDER N_CELLS MIN_PIECES"""
import base64
import csv
import struct
import sys
import xml.etree.ElementTree as ET
import zlib

folder, n_cells, min_pieces = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
# measured 0.21 (this scene's ADR stops early on a distorted mesh: a rough
# field); the cell data shifted by one row of cells gives 1.1, by 20,000 cells 1.5
RMS_BOUND = 0.5
root = ET.parse(folder + "/fields.vtu").getroot()
pieces = root.find("UnstructuredGrid").findall("Piece")
failures = []
if len(pieces) < min_pieces:
    failures.append(f"{len(pieces)} pieces, expected at least {min_pieces}")


def decode(array):
    """deal.II's binary VTU: base64 of the zlib header (blocks, block size,
    last block size, compressed sizes), then base64 of the compressed bytes."""
    text = array.text.strip()
    header = base64.b64decode(text[:24])
    blocks, _, _, compressed = struct.unpack("<4I", header)
    if blocks != 1:
        raise ValueError(f"{blocks} zlib blocks")
    data = zlib.decompress(base64.b64decode(text[24:])[:compressed])
    kind = {"Float32": "f", "Float64": "d", "Int32": "i", "UInt8": "B"}[array.get("type")]
    return struct.unpack(f"<{len(data) // struct.calcsize(kind)}{kind}", data)


cells = points = 0
off = norm = 0.0  # sums of (cell u - mean nodal u of its points)^2 and of (mean nodal u)^2
edge = {}  # x on y = max -> (u_x, u_y)
y_max = None
for p in pieces:
    n_p, n_c = int(p.get("NumberOfPoints")), int(p.get("NumberOfCells"))
    cells += n_c
    points += n_p
    xyz = decode(p.find("Points/DataArray"))
    if len(xyz) != 3 * n_p:
        failures.append(f"a piece has {len(xyz)} coordinates for {n_p} points")
    cell_arrays = [a.get("Name") for a in p.findall("CellData/DataArray")]
    if "pd_u_x" not in cell_arrays or "pd_u_y" not in cell_arrays:
        failures.append(f"a piece has no cell data pd_u_x, pd_u_y (cell data: {cell_arrays})")
    decoded = {}
    for a in p.iter("DataArray"):
        values = decode(a)
        decoded[a.get("Name")] = values
        size = n_c if a.get("Name") in ("offsets", "types") or a.get("Name") in cell_arrays else None
        if size is not None and len(values) != size:
            failures.append(f"{a.get('Name')}: {len(values)} values for {n_c} cells")
        if a.get("Name") == "pd_nodal_displacement":
            if len(values) != 3 * n_p:
                failures.append(f"pd_nodal_displacement: {len(values)} values for {n_p} points")
            top = max(xyz[1::3])
            y_max = top if y_max is None else max(y_max, top)
            for k in range(n_p):
                edge.setdefault((round(xyz[3 * k + 1], 6), round(xyz[3 * k], 6)), (values[3 * k], values[3 * k + 1]))
    if "pd_u_y" in decoded and "pd_nodal_displacement" in decoded:
        nodal, points_of = decoded["pd_nodal_displacement"], decoded["connectivity"]
        for d, name in enumerate(("pd_u_x", "pd_u_y")):
            for c in range(n_c):
                mean = sum(nodal[3 * points_of[4 * c + k] + d] for k in range(4)) / 4
                off += (decoded[name][c] - mean) ** 2
                norm += mean ** 2
rms = (off / norm) ** 0.5 if norm > 0 else float("inf")
if not rms <= RMS_BOUND:
    failures.append(f"cell data pd_u_x, pd_u_y differ from their cells' nodal means by {rms:.3g} (RMS, relative)")
if cells != n_cells or points != 4 * n_cells:
    failures.append(f"{cells} cells and {points} points in the pieces, expected {n_cells} and {4 * n_cells}")

compared = 0
with open(folder + "/profile_y_max.csv") as f:
    for row in csv.DictReader(f):
        key = (round(float(row["y"]), 6), round(float(row["x"]), 6))
        if key not in edge:
            failures.append(f"profile point {key} is in no piece")
            continue
        for c, name in enumerate(("pd_u_x", "pd_u_y")):
            expected = float(row[name])
            if abs(edge[key][c] - expected) > 1e-6 * abs(expected) + 1e-30:
                failures.append(f"{name} at {key}: {edge[key][c]} in the VTU, {expected} in the profile")
        compared += 1
if compared == 0:
    failures.append("no profile point compared")
print(f"{len(pieces)} pieces, {cells} cells, {compared} edge nodes compared with profile_y_max.csv, "
      f"cell pd_u within {rms:.2g} of the nodal means (RMS)")
for failure in failures[:10]:
    print("  " + failure)
sys.exit(1 if failures else 0)
