#!/usr/bin/env python3
"""Open a didymos plotfile with pyvista.read and check it against the HDF5 file itself.

    python check_plotfile.py plt00001.vtkhdf [more.vtkhdf ...]

Prints the array names, components, units and ranges, the cells per refinement level and the
field data, then checks that what pyvista returns agrees with the file read directly with h5py:
the dataset type, the number of cells and points, the set of cell arrays (every array of
/VTKHDF/CellData, each with one value or vector per cell), the arrays the schema requires for
the file's materials, and the cells per level (the `level` array against the
`cells_per_level` field data). Exits with status 1 on any mismatch, 2 if a file cannot be read.

Needs pyvista (with vtk >= 9.2) and h5py: pip install pyvista h5py
"""

import sys

import h5py
import numpy as np
import pyvista as pv

# Arrays every plotfile of format 1 holds, besides volume_fraction_<key> and density_<key> for
# each material key (see docs/user-guide/plotfiles.md).
COMMON = [
    "density",
    "pressure",
    "temperature",
    "velocity",
    "von_mises_stress",
    "plastic_strain",
    "level",
    "block",
]


def text(values):
    """Field-data strings as Python strings (h5py gives bytes, pyvista str)."""
    return [v.decode() if isinstance(v, bytes) else str(v) for v in np.atleast_1d(values)]


def check(path):
    problems = []

    def expect(ok, what):
        if not ok:
            problems.append(what)

    with h5py.File(path, "r") as f:
        root = f["VTKHDF"]
        h5_type = root.attrs["Type"]
        h5_type = h5_type.decode() if isinstance(h5_type, bytes) else str(h5_type)
        h5_cells = int(root["NumberOfCells"][0])
        h5_points = int(root["NumberOfPoints"][0])
        h5_arrays = {name: root["CellData"][name].shape for name in root["CellData"]}
        units = {
            name: root["CellData"][name].attrs["units"].decode() for name in root["CellData"]
        }
        fd = root["FieldData"]
        keys = text(fd["material_keys"][()])
        per_level = [int(n) for n in fd["cells_per_level"][()]]

    grid = pv.read(path)
    print(f"{path}: pyvista {pv.__version__}, vtk {pv.vtk_version_info}")
    print(f"  {type(grid).__name__}: {grid.n_cells} cells, {grid.n_points} points")
    expect(h5_type == "UnstructuredGrid", f"/VTKHDF Type is {h5_type!r}")
    expect(isinstance(grid, pv.UnstructuredGrid), f"pyvista returned {type(grid).__name__}")
    expect(grid.n_cells == h5_cells, f"{grid.n_cells} cells in pyvista, {h5_cells} in the file")
    expect(grid.n_points == h5_points, f"{grid.n_points} points, {h5_points} in the file")

    field = grid.field_data
    time = float(field["time"][0])
    cycle = int(field["cycle"][0])
    run = text(field["run_name"])[0]
    coords = text(field["coordinate_system"])[0]
    axes = ", ".join(text(field["axis_names"]))
    print(f"  run {run!r}, t = {time:.6e} s, cycle {cycle}, {coords} ({axes})")
    print(f"  materials: {', '.join(text(field['material_names']))} (keys {', '.join(keys)})")
    print(f"  field data ({len(field.keys())}): {', '.join(sorted(field.keys()))}")

    names = sorted(grid.cell_data.keys())
    print(f"  cell arrays ({len(names)}):")
    for name in names:
        a = np.asarray(grid.cell_data[name])
        comps = 1 if a.ndim == 1 else a.shape[1]
        print(
            f"    {name:28s} {comps} x {a.shape[0]:7d}  [{units.get(name, '?')}]"
            f"  {a.min():.4e} .. {a.max():.4e}"
        )
        expect(a.shape[0] == grid.n_cells, f"{name}: {a.shape[0]} values for {grid.n_cells} cells")
        h5_shape = h5_arrays.get(name)
        expect(h5_shape is not None, f"{name}: in pyvista, not in the file")
        if h5_shape is not None:
            expect(tuple(a.shape) == tuple(h5_shape), f"{name}: shape {a.shape}, file {h5_shape}")
    missing = sorted(set(h5_arrays) - set(names))
    expect(not missing, f"in the file, not in pyvista: {missing}")
    required = [f"volume_fraction_{k}" for k in keys] + [f"density_{k}" for k in keys] + COMMON
    absent = [n for n in required if n not in names]
    expect(not absent, f"arrays the schema requires are missing: {absent}")

    if "level" in names:
        levels = np.asarray(grid.cell_data["level"])
        counted = np.bincount(levels, minlength=len(per_level)).tolist()
        print(f"  cells per level: {counted} (field data {per_level}, total {sum(per_level)})")
        expect(counted == per_level, f"cells per level {counted}, field data {per_level}")
        expect(sum(per_level) == grid.n_cells, f"levels hold {sum(per_level)} cells")
    if len(keys) > 0 and all(f"volume_fraction_{k}" in names for k in keys):
        total = sum(np.asarray(grid.cell_data[f"volume_fraction_{k}"]) for k in keys)
        worst = float(np.max(np.abs(total - 1.0)))
        print(f"  largest |sum of volume fractions - 1|: {worst:.3e}")
        # The fractions are V_k / sum V: their sum is 1 to a few ulp per material.
        expect(worst <= 1e-14, f"volume fractions sum to 1 within {worst:.3e}")

    for p in problems:
        print(f"  MISMATCH: {p}")
    print(f"  {'OK' if not problems else 'FAILED'}: {path}")
    return not problems


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    ok = True
    for path in argv[1:]:
        try:
            ok &= check(path)
        except (OSError, KeyError, TypeError, ValueError) as e:
            print(f"{path}: cannot read the plotfile: {e}", file=sys.stderr)
            return 2
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
