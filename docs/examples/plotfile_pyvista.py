#!/usr/bin/env python3
"""Load a didymos plotfile with pyvista, slice it, revolve an r-z field into 3-D and render a
PNG off-screen.

    python plotfile_pyvista.py plt00001.vtkhdf [plotfile-pyvista.png]

The plotfile is one unstructured grid of all leaf cells (docs/user-guide/plotfiles.md), so
pyvista.read returns a pyvista.UnstructuredGrid with the arrays as cell data. In r-z the grid
lies in the x-y plane with x = r and y = z. The picture has three panels:

1. the r-z plane, mirrored about the axis, coloured by pressure, with the cells drawn (the
   refinement levels show as the cell sizes);
2. the solid materials revolved about the axis through 270 degrees into 3-D, coloured by
   pressure, so the cut faces show the interior;
3. a slice along the axis (the plane r = small): pressure against z.

Needs pyvista (vtk >= 9.2): pip install pyvista. Off-screen rendering uses EGL (Mesa's
software renderer is enough); no X server is needed.
"""

import os
import sys

import numpy as np

# Without a display, go straight to EGL instead of trying X first.
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import pyvista as pv  # noqa: E402


def text(values):
    return [str(v) for v in np.atleast_1d(values)]


def solid_fraction(grid):
    """Sum of the volume fractions of the non-background materials."""
    fd = grid.field_data
    keys = text(fd["material_keys"])
    background = np.asarray(fd["material_background"])
    return sum(
        np.asarray(grid.cell_data[f"volume_fraction_{k}"])
        for k, bg in zip(keys, background)
        if not bg
    )


def block_outlines(grid):
    """The outlines of the mesh blocks as line segments. The cells of a block are stored
    together, in block order, so each block is a run of equal `block` values."""
    quads = grid.cells.reshape(-1, 5)[:, 1:]
    xy = grid.points[quads][:, :, :2]  # (cells, 4 corners, r z)
    block = np.asarray(grid.cell_data["block"])
    starts = np.flatnonzero(np.r_[True, block[1:] != block[:-1]])
    lo = np.minimum.reduceat(xy.min(axis=1), starts)
    hi = np.maximum.reduceat(xy.max(axis=1), starts)
    corners = np.stack(
        [lo, np.c_[hi[:, 0], lo[:, 1]], hi, np.c_[lo[:, 0], hi[:, 1]]], axis=1
    )  # (blocks, 4, 2)
    pts = np.zeros((corners.shape[0] * 4, 3))
    pts[:, :2] = corners.reshape(-1, 2)
    first = 4 * np.arange(corners.shape[0])[:, None]
    segs = np.stack([first + [0, 1, 2, 3], first + [1, 2, 3, 0]], axis=2).reshape(-1, 2)
    lines = np.hstack([np.full((segs.shape[0], 1), 2), segs]).ravel()
    return pv.PolyData(pts, lines=lines)


def revolve(grid, angle=270.0, sectors=36):
    """The r-z cells swept about the z axis (pyvista's y axis) through `angle` degrees in
    `sectors` steps: each quadrilateral becomes `sectors` hexahedra (degenerate at r = 0),
    carrying its cell data. Returns an UnstructuredGrid with x = r cos(theta), y = z,
    z = r sin(theta)."""
    quads = grid.cells.reshape(-1, 5)[:, 1:]  # 4 point ids per cell
    r, z = grid.points[:, 0], grid.points[:, 1]
    theta = np.radians(np.linspace(0.0, angle, sectors + 1))
    pts = np.empty((sectors + 1, grid.n_points, 3))
    pts[:, :, 0] = np.cos(theta)[:, None] * r[None, :]
    pts[:, :, 1] = z[None, :]
    pts[:, :, 2] = np.sin(theta)[:, None] * r[None, :]
    k = np.arange(sectors)[:, None, None] * grid.n_points
    hexes = np.concatenate([quads[None] + k, quads[None] + k + grid.n_points], axis=2)
    cells = np.hstack([np.full((hexes.shape[0] * hexes.shape[1], 1), 8), hexes.reshape(-1, 8)])
    types = np.full(cells.shape[0], pv.CellType.HEXAHEDRON, dtype=np.uint8)
    out = pv.UnstructuredGrid(cells.ravel(), types, pts.reshape(-1, 3))
    for name in grid.cell_data.keys():
        a = np.asarray(grid.cell_data[name])
        out.cell_data[name] = np.concatenate([a] * sectors)
    return out


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[3].strip(), file=sys.stderr)
        return 2
    path = argv[1]
    png = argv[2] if len(argv) > 2 else "plotfile-pyvista.png"

    grid = pv.read(path)
    fd = grid.field_data
    t = float(fd["time"][0])
    coords = text(fd["coordinate_system"])[0]
    print(f"{path}: {grid.n_cells} cells, t = {t:.3e} s, {coords}")
    if coords != "axisymmetric":
        print("this example revolves an r-z plotfile", file=sys.stderr)
        return 2
    grid.cell_data["pressure_GPa"] = np.asarray(grid.cell_data["pressure"]) / 1e9
    grid.cell_data["solid_fraction"] = solid_fraction(grid)
    # Lengths in cm for the picture.
    grid.points = grid.points * 100.0

    # Slice along the axis: the plane r = 0.1 % of the domain width cuts the first column of
    # cells of every level; each cut cell gives one line segment with that cell's values.
    r_cut = 1e-3 * (grid.bounds[1] - grid.bounds[0])
    axis = grid.slice(normal="x", origin=(r_cut, 0.0, 0.0))
    zc = axis.cell_centers().points[:, 1]
    order = np.argsort(zc)
    z_axis, p_axis = zc[order], np.asarray(axis.cell_data["pressure_GPa"])[order]
    k = int(np.argmax(p_axis))
    print(f"axis slice: {axis.n_cells} cells, peak pressure {p_axis[k]:.3f} GPa at z = {z_axis[k]:.3f} cm")

    # Revolve the solid cells (more than half solid) into 3-D.
    solid = grid.extract_cells(np.flatnonzero(grid.cell_data["solid_fraction"] > 0.5))
    solid3d = revolve(solid)
    print(f"revolved: {solid3d.n_cells} hexahedra from {solid.n_cells} solid r-z cells")

    plim = [float(np.min(grid.cell_data["pressure_GPa"])), float(np.max(grid.cell_data["pressure_GPa"]))]
    sbar = dict(title="pressure [GPa]", n_labels=5, fmt="%.1f", vertical=False)
    p = pv.Plotter(off_screen=True, shape=(1, 3), window_size=(1950, 700), border=False)

    # The material boundary: the solid fraction 0.5 contour. Merging the blocks' coincident
    # points first makes the point values continuous across block boundaries.
    surface = (
        grid.clean(tolerance=0.0)
        .cell_data_to_point_data()
        .contour([0.5], scalars="solid_fraction")
    )
    mirror = (1.0, 0.0, 0.0)
    p.subplot(0, 0)
    p.add_text(f"r-z plane, t = {t * 1e6:.2f} us, blocks outlined", font_size=11)
    both = grid.merge(grid.reflect(mirror, point=(0.0, 0.0, 0.0)))
    p.add_mesh(both, scalars="pressure_GPa", cmap="coolwarm", clim=plim, scalar_bar_args=sbar)
    for lines, colour, width in [(block_outlines(grid), "#444444", 0.8), (surface, "black", 2.0)]:
        p.add_mesh(lines, color=colour, line_width=width)
        p.add_mesh(lines.reflect(mirror, point=(0.0, 0.0, 0.0)), color=colour, line_width=width)
    p.view_xy()
    p.camera.zoom(1.3)

    p.subplot(0, 1)
    p.add_text("solid materials revolved (270 deg)", font_size=11)
    p.add_mesh(solid3d, scalars="pressure_GPa", cmap="coolwarm", clim=plim,
               show_scalar_bar=False)
    # Look into the missing quadrant (x > 0, z < 0) from above, z of r-z (pyvista's y) up.
    b = solid3d.bounds
    c = np.array([0.0, 0.5 * (b[2] + b[3]), 0.0])
    d = 1.6 * max(b[1] - b[0], b[3] - b[2])
    p.camera_position = [tuple(c + d * np.array([0.9, 0.8, -0.9])), tuple(c), (0.0, 1.0, 0.0)]

    p.subplot(0, 2)
    chart = pv.Chart2D(x_label="z [cm]", y_label="pressure on the axis [GPa]")
    chart.line(z_axis, p_axis, color="tab:red", width=2.0)
    chart.title = "slice along the axis"
    p.add_chart(chart)

    p.screenshot(png)
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
