#!/usr/bin/env python3
"""What a ParaView user sees (issue 31, item 11): runs an elastic plate with a
hole (PD against a Q2 FE reference, VTU, and again as HDF5/XDMF) and the
brittle B2 coarse fracture test (it ends in a failed specimen), then reads
every file they wrote: each VTU with VTK's own reader (vtkXMLUnstructuredGridReader,
Debian's python3-vtk9; a warning or error of VTK fails the test), each PVD
(VTK 9.1 has no PVD reader: its XML) and every file it lists, each CSV (a
header of unique names), the JSON, the XDMF (with VTK's XDMF reader where
the VTK has one; Debian's 9.1 has none).

It checks: fe_reference.vtu has one Lagrange cell of degree 2 per FE cell
(9 points in VTK's order: the edge points lie on their edges, on the hole
where the edge is); every array has the kind the README's "Looking at the
results in ParaView" states (cell, point or field data), the per-particle
arrays one value per cell, in the cells' order (each near the mean of the
node-averaged field over its cell's points); the displacement is the active
vector; every frame has the PD arrays of fields.vtu, the last frame's equal to
them; the frames' field data `step`, `load_factor`, `equilibrium` equal the
rows of load_steps.csv, the last frame (the failed specimen) has equilibrium
0; the XDMF gives every cell its own vertices (per-cell values stay per
cell).

The code before this test (45ec74c) fails it: fe_reference.vtu had 4 linear
cells per Q2 cell (880 VTK_QUAD for 220 cells), every array was point data, no
active vector, no field data, the frames lacked pd_nodal_damage and the
stresses, the profile CSVs had the header x,x,y,... or y,x,y,..., and the XDMF
merged the vertices (fewer points than 4 per cell).

usage: paraview_outputs.py PDFE SOURCE_DIR WORK_DIR"""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import VTK_LAGRANGE_QUADRILATERAL, VTK_QUAD
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

pdfe, source, work = sys.argv[1:4]
failures = []


def fail(message):
    failures.append(message)


def run(name, scene, *settings):
    folder = os.path.join(work, name)
    shutil.rmtree(folder, ignore_errors=True)
    args = [pdfe, os.path.join(source, scene), "--output", folder, "--set", "Output/Plots=false"]
    for s in settings:
        args += ["--set", s]
    done = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"{name}: pdfe exited with {done.returncode}: {done.stderr.strip()}")
    return folder


# --- what the README says each array is --------------------------------------
readme = open(os.path.join(source, "README.md")).read()
section = readme[readme.index("### Looking at the results in ParaView"):]
section = section[:section.index("\n## ")]
stated = {}  # array name -> "cell" | "point" | "field"
for bullet in re.split(r"\n- ", section):
    kind = re.match(r"\*\*(Cell|Point|Field) data\*\*", bullet)
    if kind:
        for name in re.findall(r"`([a-z_]+)`", bullet):
            stated[name] = kind.group(1).lower()
if not stated:
    sys.exit("README.md: no **Cell data**, **Point data**, **Field data** bullets in 'Looking at the results in ParaView'")


# --- reading ------------------------------------------------------------------
def read_vtu(path):
    """The grid as VTK reads it; VTK's warnings and errors are failures."""
    reader = vtkXMLUnstructuredGridReader()
    complaints = []
    for event in (vtkCommand.ErrorEvent, vtkCommand.WarningEvent):
        reader.AddObserver(event, lambda obj, ev: complaints.append(ev))
    reader.SetFileName(path)
    reader.Update()
    if complaints or reader.GetErrorCode() != 0:
        fail(f"{path}: VTK's reader reports {complaints or reader.GetErrorCode()}")
    return reader.GetOutput()


def arrays(grid):
    """name -> (kind, number of tuples, components)"""
    found = {}
    for kind, data in (("point", grid.GetPointData()), ("cell", grid.GetCellData()), ("field", grid.GetFieldData())):
        for i in range(data.GetNumberOfArrays()):
            a = data.GetAbstractArray(i)
            found[a.GetName()] = (kind, a.GetNumberOfTuples(), a.GetNumberOfComponents())
    return found


def values(grid, name):
    for data in (grid.GetCellData(), grid.GetPointData(), grid.GetFieldData()):
        a = data.GetArray(name)
        if a is not None:
            return [a.GetTuple(i) for i in range(a.GetNumberOfTuples())]
    return None


def check_kinds(path, grid, required):
    """Every array as the README states it, one tuple per cell, point or file; @p required all there."""
    found = arrays(grid)
    sizes = {"cell": grid.GetNumberOfCells(), "point": grid.GetNumberOfPoints(), "field": 1}
    for name in required:
        if name not in found:
            fail(f"{path}: no array '{name}'")
    for name, (kind, tuples, _) in found.items():
        if stated.get(name) != kind:
            fail(f"{path}: '{name}' is {kind} data, the README says {stated.get(name, 'nothing about it')}")
        if tuples != sizes[kind]:
            fail(f"{path}: '{name}' has {tuples} tuples for {sizes[kind]} {kind}s")
    vector = grid.GetPointData().GetVectors()
    return found, None if vector is None else vector.GetName()


def check_cell_order(path, grid, cell_name, point_name, component, tolerance):
    """The cell array against the mean of the point array over each cell's points, as the
    relative RMS difference: the per-particle values belong to their cells. (Measured: 0.04 for
    pd_u_y of the elastic run, 0.18 for pd_damage of B2's last frame; shifted by one cell
    0.27 and 0.67, shuffled 1.3.)"""
    cell, point = values(grid, cell_name), values(grid, point_name)
    if cell is None or point is None:
        return math.nan
    difference = size = 0.0
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        mean = sum(point[ids.GetId(k)][component] for k in range(ids.GetNumberOfIds())) / ids.GetNumberOfIds()
        difference += (cell[c][0] - mean) ** 2
        size += mean ** 2
    relative = math.sqrt(difference / size) if size > 0 else math.inf
    if not relative <= tolerance:
        fail(f"{path}: '{cell_name}' differs from the cell means of '{point_name}' by {relative:.3g} (RMS, "
             f"relative; at most {tolerance})")
    return relative


def check_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header = rows[0] if rows else []
    repeated = sorted({h for h in header if header.count(h) > 1})
    if not header or repeated:
        fail(f"{path}: header {','.join(header)} repeats {repeated}" if header else f"{path}: empty")
    if any(len(r) != len(header) for r in rows[1:]):
        fail(f"{path}: a row without {len(header)} values")
    return header, rows[1:]


def check_pvd(path):
    """The PVD's data sets (timestep, file), every file there."""
    series = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(path).getroot().iter("DataSet")]
    for _, name in series:
        if not os.path.isfile(os.path.join(os.path.dirname(path), name)):
            fail(f"{path}: lists '{name}', which is not there")
    return series


def read_folder(folder):
    """Every file of the folder (and frames/) read by its reader; returns the grids by name."""
    grids = {}
    for root, _, names in os.walk(folder):
        for name in sorted(names):
            path = os.path.join(root, name)
            relative = os.path.relpath(path, folder)
            if name.endswith(".vtu"):
                grids[relative] = read_vtu(path)
            elif name.endswith(".pvd"):
                check_pvd(path)
            elif name.endswith(".csv"):
                check_csv(path)
            elif name.endswith(".json"):
                json.load(open(path))
            elif name.endswith(".xdmf"):
                ET.parse(path)
            elif name.endswith(".h5"):
                if open(path, "rb").read(8) != b"\x89HDF\r\n\x1a\n":
                    fail(f"{path}: not an HDF5 file")
            elif name == ".pdfe-manifest":
                # the list of what the run wrote: every file of the folder, no other
                listed = {line for line in open(path).read().splitlines() if line and not line.startswith("#")}
                written = {os.path.relpath(os.path.join(r, n), folder) for r, _, ns in os.walk(folder) for n in ns}
                written -= {".pdfe-manifest", ".pdfe.lock"}
                if listed != written:
                    fail(f"{path}: lists {sorted(listed - written)} not in the folder, "
                         f"misses {sorted(written - listed)}")
            elif name != "parameters.prm" and name != ".pdfe.lock":
                fail(f"{path}: a file this test does not read")
    return grids


PD_CELL = ["pd_u_x", "pd_u_y", "pd_damage"]
PD_POINT = ["pd_nodal_displacement", "pd_nodal_damage", "pd_sigma_xx", "pd_sigma_yy", "pd_sigma_xy", "pd_von_mises"]
STATE = ["step", "load_factor", "equilibrium"]


# --- the elastic run: PD against the Q2 FE reference ---------------------------
b1 = "benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm"
elastic = run("paraview_elastic", b1, "Mesh/Global refinements=1", "FE reference/Refinements=0")
summary_elastic = summary = json.load(open(elastic + "/summary.json"))
grids = read_folder(elastic)
fields = grids["fields.vtu"]
_, vector = check_kinds("fields.vtu", fields,
                        PD_CELL + PD_POINT + STATE + ["fe_u_x_at_particles", "fe_u_y_at_particles", "fe_displacement"])
if vector != "pd_nodal_displacement":
    fail(f"fields.vtu: the active vector is {vector}, not pd_nodal_displacement")
order = check_cell_order("fields.vtu", fields, "pd_u_y", "pd_nodal_displacement", 1, 0.1)
if values(fields, "equilibrium") != [(1.0,)] or values(fields, "load_factor") != [(1.0,)]:
    fail(f"fields.vtu: equilibrium {values(fields, 'equilibrium')}, load factor {values(fields, 'load_factor')}")

fe = grids["fe_reference.vtu"]
_, vector = check_kinds("fe_reference.vtu", fe,
                        ["fe_displacement", "fe_sigma_xx", "fe_sigma_yy", "fe_sigma_xy", "fe_von_mises"])
if vector != "fe_displacement":
    fail(f"fe_reference.vtu: the active vector is {vector}, not fe_displacement")
types = {fe.GetCellType(c) for c in range(fe.GetNumberOfCells())}
if types != {VTK_LAGRANGE_QUADRILATERAL} or fe.GetNumberOfCells() != summary["fe_reference_cells"]:
    fail(f"fe_reference.vtu: {fe.GetNumberOfCells()} cells of types {sorted(types)} for "
         f"{summary['fe_reference_cells']} Q2 cells (expected VTK_LAGRANGE_QUADRILATERAL = {VTK_LAGRANGE_QUADRILATERAL},"
         f" VTK_QUAD = {VTK_QUAD})")
radius = 0.005  # the hole of B1, at the origin
on_hole = edges = 0
for c in range(fe.GetNumberOfCells()):
    cell = fe.GetCell(c)
    p = [cell.GetPoints().GetPoint(k) for k in range(cell.GetNumberOfPoints())]
    if len(p) != 9:
        fail(f"fe_reference.vtu: cell {c} has {len(p)} points, a Q2 cell 9")
        break
    size = math.dist(p[0], p[2])
    # VTK's order: corners 0-3, then the points of the edges 0-1, 1-2, 2-3, 3-0, then the inner one
    for e, (a, b) in enumerate(((0, 1), (1, 2), (2, 3), (3, 0))):
        mid = [(p[a][d] + p[b][d]) / 2 for d in range(3)]
        edges += 1
        if math.dist(p[4 + e], mid) > 0.05 * size:
            fail(f"fe_reference.vtu: cell {c}: point {4 + e} is not on the edge {a}-{b}")
        if all(abs(math.hypot(q[0], q[1]) - radius) < 1e-9 for q in (p[a], p[b])):
            on_hole += 1
            if abs(math.hypot(p[4 + e][0], p[4 + e][1]) - radius) > 1e-7:
                fail(f"fe_reference.vtu: cell {c}: the edge {a}-{b} is on the hole, its point {4 + e} is not")
    if math.dist(p[8], [sum(q[d] for q in p[:4]) / 4 for d in range(3)]) > 0.05 * size:
        fail(f"fe_reference.vtu: cell {c}: point 8 is not inside")
if on_hole == 0:
    fail("fe_reference.vtu: no cell edge on the hole")

for edge in ("y_max", "x_min"):
    header, rows = check_csv(f"{elastic}/profile_{edge}.csv")
    along = header.index("x" if edge == "y_max" else "y")
    if [r[along] for r in rows] != sorted((r[along] for r in rows), key=float):
        fail(f"profile_{edge}.csv: the rows are not ordered along the edge")

# the same as HDF5 + XDMF
hdf5 = run("paraview_hdf5", b1, "Mesh/Global refinements=1", "FE reference/Refinements=0", "Output/Format=hdf5")
read_folder(hdf5)
for stem, cells, per_cell in (("fields", fields.GetNumberOfCells(), 4), ("fe_reference", fe.GetNumberOfCells(), 9)):
    grid = next(g for g in ET.parse(f"{hdf5}/{stem}.xdmf").getroot().iter("Grid") if g.find("Topology") is not None)
    topology, geometry = grid.find("Topology"), grid.find("Geometry/DataItem")
    points = int(geometry.get("Dimensions").split()[0])
    names = sorted(a.get("Name") for a in grid.iter("Attribute"))
    # the HDF5 patches of a Q2 cell are its 2 x 2 linear subcells, each cell with its own 9 points
    elements = cells * (4 if stem == "fe_reference" else 1)
    if int(topology.get("NumberOfElements")) != elements or points != cells * per_cell:
        fail(f"{stem}.xdmf: {topology.get('NumberOfElements')} cells and {points} points for {cells} cells "
             f"(each with its own {per_cell} points)")
    expected = sorted(arrays(fields if stem == "fields" else fe).keys() - set(STATE))
    if names != expected:
        fail(f"{stem}.xdmf: attributes {names}, the VTU's {expected}")
try:
    from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
except ImportError:
    vtkXdmfReader = None
if vtkXdmfReader is not None:
    reader = vtkXdmfReader()
    reader.SetFileName(f"{hdf5}/fields.xdmf")
    reader.Update()
    if reader.GetOutputDataObject(0).GetNumberOfCells() != fields.GetNumberOfCells():
        fail("fields.xdmf: vtkXdmfReader reads another number of cells")

# --- the fracture run: B2 coarse breaks ----------------------------------------
fracture = run("paraview_fracture", "benchmarks/b2_plate_hole_brittle/b2_coarse.prm")
summary = json.load(open(fracture + "/summary.json"))
grids = read_folder(fracture)
header, steps = check_csv(fracture + "/load_steps.csv")
series = check_pvd(fracture + "/fields.pvd")
if not summary.get("specimen_failed") or len(series) != len(steps):
    fail(f"fracture: specimen_failed {summary.get('specimen_failed')}, {len(series)} frames for {len(steps)} steps")
column = {name: header.index(name) for name in ("step", "load_factor", "equilibrium")}
for (time, name), row in zip(series, steps):
    frame = grids[name]
    check_kinds(name, frame, PD_CELL + PD_POINT + STATE)
    vector = frame.GetPointData().GetVectors()
    if vector is None or vector.GetName() != "pd_nodal_displacement":
        fail(f"{name}: the active vector is not pd_nodal_displacement")
    # (load_steps.csv and the PVD's timestep with 10 and 6 digits)
    state = {key: (values(frame, key) or [(math.nan,)])[0][0] for key in column}
    expected = {key: float(row[c]) for key, c in column.items()}
    if any(not math.isclose(state[key], expected[key], rel_tol=1e-9) for key in column) or \
            not math.isclose(time, expected["load_factor"], rel_tol=1e-6):
        fail(f"{name} (timestep {time}): field data {state}, load_steps.csv {expected}")
last = grids[series[-1][1]]
if values(last, "equilibrium") != [(0.0,)]:
    fail(f"the last frame {series[-1][1]}: equilibrium {values(last, 'equilibrium')}, the specimen failed")
if any(values(grids[name], "equilibrium") != [(1.0,)] for _, name in series[:-1]):
    fail("a frame before the last is marked as no equilibrium")
final = grids["fields.vtu"]
for name in PD_CELL + PD_POINT + STATE:
    if values(last, name) != values(final, name):
        fail(f"{series[-1][1]}: '{name}' differs from fields.vtu's")
damage = [v[0] for v in values(last, "pd_damage")]
if abs(max(damage) - summary["max_damage"]) > 1e-9 * summary["max_damage"]:
    fail(f"the last frame: largest pd_damage {max(damage)}, summary.json max_damage {summary['max_damage']}")
damage_order = check_cell_order(series[-1][1], last, "pd_damage", "pd_nodal_damage", 0, 0.35)

print(f"elastic: fe_reference.vtu {fe.GetNumberOfCells()} cells of types {sorted(types)} for "
      f"{summary_elastic['fe_reference_cells']} Q2 cells ({on_hole} edges on the hole), pd_u_y within {order:.2g} "
      f"of its cells' nodal means (RMS); fracture: {len(series)} frames, the last at load factor {series[-1][0]} with "
      f"equilibrium {values(last, 'equilibrium')}, largest damage {max(damage):.4g} (within {damage_order:.2g} of "
      f"the nodal means); {len(stated)} arrays in the README")
for f in failures[:20]:
    print("  " + f)
if len(failures) > 20:
    print(f"  ... and {len(failures) - 20} more")
sys.exit(1 if failures else 0)
