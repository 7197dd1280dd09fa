//! PNG pictures of a mesh's fields: for 2-D meshes two maps — the materials (each cell
//! coloured by its materials' volume fractions) and log10 pressure — and for 1-D meshes line
//! plots of density, velocity and pressure.
//!
//! The blocks may lie on any refinement level: every cell is drawn as a rectangle of its own
//! level's cell size at its own position, and 1-D points sit at their own cell centres. When
//! the mesh has more than one level, both maps also outline every block's interior with a
//! one-pixel line (black over the materials, white over the pressure, so the lines stand out
//! from both colour maps; the level of a block shows in its size, every block having the same
//! number of cells); blocks under 6 pixels across on screen are left unoutlined so that their
//! cells stay visible. A single-level mesh is drawn without outlines: its regular block grid
//! says nothing about the solution. The title states the levels present and the cells on each.
//! A 3-D mesh is drawn as its cells cut by the mid-plane of the last axis.

use crate::plot::{render_png, write_panels, Panel, PlotError, Series};
use didymos_amr::IndexBox;
use didymos_physics::hydro::Level;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use rayon::prelude::*;
use std::path::Path;

const MATERIAL_COLOURS: [(f64, f64, f64); 6] = [
    (0.85, 0.33, 0.10),
    (0.00, 0.45, 0.74),
    (0.93, 0.93, 0.93),
    (0.47, 0.67, 0.19),
    (0.49, 0.18, 0.56),
    (0.93, 0.69, 0.13),
];

/// Block outlines over the materials map and over the pressure map.
const OUTLINE_ON_MATERIALS: RGBColor = BLACK;
const OUTLINE_ON_PRESSURE: RGBColor = WHITE;

/// Smallest block, in pixels per axis, that gets an outline.
const MIN_OUTLINED_PX: i32 = 6;

/// Width of one map panel's plotting column, pixels.
const PANEL_WIDTH: u32 = 520;

fn viridis(t: f64) -> RGBColor {
    // A five-stop approximation of the viridis map.
    const S: [(f64, f64, f64); 5] = [
        (0.267, 0.005, 0.329),
        (0.230, 0.322, 0.546),
        (0.128, 0.567, 0.551),
        (0.369, 0.789, 0.383),
        (0.993, 0.906, 0.144),
    ];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let k = (t.floor() as usize).min(3);
    let f = t - k as f64;
    let c = |a: f64, b: f64| ((a + (b - a) * f) * 255.0) as u8;
    RGBColor(
        c(S[k].0, S[k + 1].0),
        c(S[k].1, S[k + 1].1),
        c(S[k].2, S[k + 1].2),
    )
}

/// One interior cell of a 2-D map.
#[derive(Clone, Copy, Debug, PartialEq)]
struct MapCell {
    /// Low corner (x, y), m.
    lo: [f64; 2],
    /// High corner (x, y), m.
    hi: [f64; 2],
    /// Volume-fraction-weighted material colour.
    rgb: [u8; 3],
    /// Mixture pressure, Pa, until [`field_map`] replaces it by log10 of the floored pressure.
    p: f64,
}

/// Everything the 2-D picture draws.
#[derive(Debug)]
struct FieldMap {
    /// The cells, block by block.
    cells: Vec<MapCell>,
    /// Interior of every drawn block as (low corner, high corner), m.
    blocks: Vec<([f64; 2], [f64; 2])>,
    /// Ends of the log10-pressure colour scale (log10 Pa).
    log_p: (f64, f64),
    /// Interior cells on each level (index = level), of the whole mesh.
    cells_per_level: Vec<u64>,
}

impl FieldMap {
    /// True if cells of more than one level are present.
    fn multi_level(&self) -> bool {
        self.cells_per_level.iter().filter(|&&n| n > 0).count() > 1
    }
}

/// Interior cells on each level (index = level).
fn cells_per_level<const D: usize>(lvl: &Level<D>) -> Vec<u64> {
    let mut counts = Vec::new();
    for b in &lvl.blocks {
        let l = b.level as usize;
        if counts.len() <= l {
            counts.resize(l + 1, 0);
        }
        counts[l] += b.interior.num_cells();
    }
    counts
}

/// "level 0: 4096 cells", or "levels 0–2: 3072 / 3840 / 1024 cells" (every level between
/// the coarsest and finest present is listed).
fn level_summary(counts: &[u64]) -> String {
    let first = counts.iter().position(|&n| n > 0);
    let last = counts.iter().rposition(|&n| n > 0);
    match (first, last) {
        (Some(a), Some(b)) if a == b => format!("level {a}: {} cells", counts[a]),
        (Some(a), Some(b)) => {
            let list: Vec<String> = counts[a..=b].iter().map(|n| n.to_string()).collect();
            format!("levels {a}–{b}: {} cells", list.join(" / "))
        }
        _ => "no cells".to_string(),
    }
}

/// The drawn cells of a block with interior `interior`: all of them, or with `slab` (3-D)
/// those whose index along the last axis is `slab`.
fn drawn_box<const D: usize>(interior: &IndexBox<D>, slab: Option<i64>) -> IndexBox<D> {
    let (mut lo, mut hi) = (interior.lo(), interior.hi());
    if let Some(k) = slab {
        lo.0[D - 1] = lo.0[D - 1].max(k);
        hi.0[D - 1] = hi.0[D - 1].min(k + 1);
    }
    IndexBox::new(lo, hi)
}

/// The cells and block rectangles of a 2-D (or 3-D, mid-plane) map, with the pressure colour
/// scale: six decades below the peak pressure, so dimensionless and SI problems both show.
fn field_map<const D: usize>(lvl: &Level<D>) -> FieldMap {
    let geom = &lvl.geom;
    let nm = lvl.nmat();
    let (glo, ghi) = (geom.lo(), geom.hi());
    let mid = 0.5 * (glo[D - 1] + ghi[D - 1]);
    // Index of the cell holding the mid-plane on a level, 3-D only.
    let slab = |level: u32| -> Option<i64> {
        (D >= 3).then(|| ((mid - glo[D - 1]) / geom.cell_size(level)[D - 1]).floor() as i64)
    };
    let mut cells: Vec<MapCell> = lvl
        .blocks
        .par_iter()
        .flat_map_iter(|b| {
            let n = b.ncell();
            let g = geom.level(b.level);
            let bx = drawn_box(&b.interior, slab(b.level));
            let mut out = Vec::with_capacity(bx.num_cells() as usize);
            for c in bx.cells() {
                let i = b.index(c);
                let (_, _, p) = lvl.mixture(b, i);
                let v: f64 = (0..nm).map(|k| b.vol[k * n + i]).sum();
                let mut col = (0.0, 0.0, 0.0);
                for k in 0..nm {
                    let f = b.vol[k * n + i] / v.max(1e-300);
                    let mc = MATERIAL_COLOURS[k % MATERIAL_COLOURS.len()];
                    col.0 += f * mc.0;
                    col.1 += f * mc.1;
                    col.2 += f * mc.2;
                }
                let byte = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
                out.push(MapCell {
                    lo: [g.face_coord(0, c[0]), g.face_coord(1, c[1])],
                    hi: [g.face_coord(0, c[0] + 1), g.face_coord(1, c[1] + 1)],
                    rgb: [byte(col.0), byte(col.1), byte(col.2)],
                    p,
                });
            }
            out
        })
        .collect();
    let blocks = lvl
        .blocks
        .iter()
        .filter(|b| !drawn_box(&b.interior, slab(b.level)).is_empty())
        .map(|b| {
            let g = geom.level(b.level);
            let (lo, hi) = (b.interior.lo(), b.interior.hi());
            (
                [g.face_coord(0, lo[0]), g.face_coord(1, lo[1])],
                [g.face_coord(0, hi[0]), g.face_coord(1, hi[1])],
            )
        })
        .collect();
    // Only finite pressures set the scale: a failed state may hold infinities or NaN.
    let pmax = cells
        .iter()
        .filter(|c| c.p.is_finite())
        .fold(f64::NEG_INFINITY, |m, c| m.max(c.p));
    let floor = (pmax * 1e-6).max(f64::MIN_POSITIVE);
    let mut lmin = f64::INFINITY;
    for c in cells.iter_mut().filter(|c| c.p.is_finite()) {
        c.p = c.p.max(floor).log10();
        lmin = lmin.min(c.p);
    }
    if !lmin.is_finite() {
        lmin = floor.log10();
    }
    let mut lmax = pmax.max(floor).log10();
    if lmax - lmin < 1e-6 {
        lmax = lmin + 1.0;
    }
    // NaN and infinite pressures go to the ends of the scale rather than poisoning it.
    for c in cells.iter_mut().filter(|c| !c.p.is_finite()) {
        c.p = if c.p == f64::INFINITY { lmax } else { lmin };
    }
    FieldMap {
        cells,
        blocks,
        log_p: (lmin, lmax),
        cells_per_level: cells_per_level(lvl),
    }
}

/// Picture size (pixels) of the two maps of a domain from `lo` to `hi` (m).
fn picture_size(lo: [f64; 2], hi: [f64; 2]) -> (u32, u32) {
    let aspect = (hi[1] - lo[1]) / (hi[0] - lo[0]);
    let hgt = ((PANEL_WIDTH as f64) * aspect).clamp(200.0, 1400.0) as u32;
    (2 * PANEL_WIDTH + 120, hgt + 110)
}

/// Map from domain coordinates (m) to pixels of a map panel.
type Frame = Cartesian2d<RangedCoordf64, RangedCoordf64>;

/// Draws the two maps on `root`; returns the coordinate maps of the materials and pressure
/// panels.
fn draw_maps<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &FieldMap,
    title: &str,
    names: &str,
    lo: [f64; 2],
    hi: [f64; 2],
) -> Result<[Frame; 2], String> {
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| e.to_string())?;
    let (left, right) = root.split_horizontally(PANEL_WIDTH + 60);
    let (lmin, lmax) = map.log_p;
    let mut frames: [Option<Frame>; 2] = [None, None];
    for (panel, area) in [(0, &left), (1, &right)] {
        let caption = if panel == 0 {
            format!("materials: {names}")
        } else {
            format!("log10 pressure [Pa]: {lmin:.1} to {lmax:.1}")
        };
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(lo[0]..hi[0], lo[1]..hi[1])
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (r) [m]")
            .y_desc("y (z) [m]")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(map.cells.iter().map(|c| {
                let colour = if panel == 0 {
                    RGBColor(c.rgb[0], c.rgb[1], c.rgb[2])
                } else {
                    viridis((c.p - lmin) / (lmax - lmin))
                };
                Rectangle::new([(c.lo[0], c.lo[1]), (c.hi[0], c.hi[1])], colour.filled())
            }))
            .map_err(|e| e.to_string())?;
        if map.multi_level() {
            let line = if panel == 0 {
                OUTLINE_ON_MATERIALS
            } else {
                OUTLINE_ON_PRESSURE
            };
            let spec = chart.as_coord_spec().clone();
            // Blocks too small on screen for an outline to leave their cells visible get none.
            let visible = |&&(a, b): &&([f64; 2], [f64; 2])| {
                let (p, q) = (spec.translate(&(a[0], a[1])), spec.translate(&(b[0], b[1])));
                (q.0 - p.0).abs() >= MIN_OUTLINED_PX && (q.1 - p.1).abs() >= MIN_OUTLINED_PX
            };
            chart
                .draw_series(map.blocks.iter().filter(visible).map(|&(a, b)| {
                    Rectangle::new([(a[0], a[1]), (b[0], b[1])], line.stroke_width(1))
                }))
                .map_err(|e| e.to_string())?;
        }
        frames[panel] = Some(chart.as_coord_spec().clone());
    }
    match frames {
        [Some(a), Some(b)] => Ok([a, b]),
        _ => Err("a map panel was not drawn".to_string()),
    }
}

fn title<const D: usize>(lvl: &Level<D>, counts: &[u64]) -> String {
    format!(
        "t = {:.4e} s, cycle {}; {}",
        lvl.time,
        lvl.cycle,
        level_summary(counts)
    )
}

/// Writes the field picture of `lvl` to `path` (PNG, atomically): two maps for 2-D and 3-D
/// meshes (3-D: the mid-plane of the last axis), line plots for 1-D meshes. Blocks may lie on
/// any level; see the module documentation for the block outlines.
pub fn write_fields<const D: usize>(lvl: &Level<D>, path: &Path) -> Result<(), PlotError> {
    if D == 1 {
        return write_line_fields(lvl, path);
    }
    let (glo, ghi) = (lvl.geom.lo(), lvl.geom.hi());
    let (lo, hi) = ([glo[0], glo[1]], [ghi[0], ghi[1]]);
    let map = field_map(lvl);
    let names: Vec<&str> = lvl.materials.iter().map(|m| m.name.as_str()).collect();
    let title = title(lvl, &map.cells_per_level);
    render_png(path, picture_size(lo, hi), |root| {
        draw_maps(root, &map, &title, &names.join(", "), lo, hi).map(|_| ())
    })
}

/// (cell centre x (m), density (kg/m³), velocity (m/s), pressure (Pa)) of every interior cell
/// of a 1-D mesh, each at its own level's cell centre, sorted by position.
fn line_rows<const D: usize>(lvl: &Level<D>) -> Vec<(f64, f64, f64, f64)> {
    let mut rows = Vec::with_capacity(
        lvl.blocks
            .iter()
            .map(|b| b.interior.num_cells())
            .sum::<u64>() as usize,
    );
    for b in &lvl.blocks {
        let g = lvl.geom.level(b.level);
        for c in b.interior.cells() {
            let i = b.index(c);
            let (rho, u, p) = lvl.mixture(b, i);
            rows.push((g.cell_center(c)[0], rho, u[0], p));
        }
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    rows
}

fn write_line_fields<const D: usize>(lvl: &Level<D>, path: &Path) -> Result<(), PlotError> {
    let rows = line_rows(lvl);
    let panel = |title: &str, y: &str, f: fn(&(f64, f64, f64, f64)) -> f64| Panel {
        title: title.to_string(),
        x_label: "x [m]".to_string(),
        y_label: y.to_string(),
        series: vec![Series {
            label: title.to_string(),
            points: rows.iter().map(|r| (r.0, f(r))).collect(),
            markers: false,
        }],
    };
    let panels = [
        panel("density", "rho [kg/m^3]", |r| r.1),
        panel("velocity", "u [m/s]", |r| r.2),
        panel("pressure", "p [Pa]", |r| r.3),
    ];
    write_panels(path, &title(lvl, &cells_per_level(lvl)), &panels, 3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::register_font;
    use didymos_amr::{CoordSys, Geometry, IntVect};
    use didymos_physics::eos::{EosSpec, IdealGasParams};
    use didymos_physics::hydro::{Boundaries, Boundary, HydroConfig, MaterialModel};
    use std::time::Instant;

    /// Ideal gas, γ = 1.4, c_v = 1 (a dimensionless test material).
    fn gas(name: &str) -> MaterialModel {
        let spec = EosSpec::IdealGas(IdealGasParams {
            gamma: 1.4,
            cv: Some(1.0),
            molar_mass: None,
            rho0: 1.0,
            t0: 1.0,
        });
        MaterialModel {
            name: name.into(),
            eos: spec.build().unwrap(),
            shock_slope: 1.2,
            p_min: 0.0,
            background: false,
            strength: None,
        }
    }

    /// 64 × 64 level-0 cells in 16 × 16 blocks on the unit square: the centre 2 × 2 base blocks
    /// refined once and the level-1 block (3, 3) refined again (2:1 balanced). Level-2 blocks
    /// cover [0.375, 0.5)², level-1 blocks the rest of [0.25, 0.75)².
    fn refined_leaves() -> Vec<(u32, IntVect<2>)> {
        let mut leaves = Vec::new();
        let centre = |i: i64, j: i64| (1..=2).contains(&i) && (1..=2).contains(&j);
        for j in 0..4 {
            for i in 0..4 {
                if !centre(i, j) {
                    leaves.push((0, IntVect::new([i, j])));
                }
            }
        }
        for j in 2..6 {
            for i in 2..6 {
                if (i, j) != (3, 3) {
                    leaves.push((1, IntVect::new([i, j])));
                }
            }
        }
        for j in 6..8 {
            for i in 6..8 {
                leaves.push((2, IntVect::new([i, j])));
            }
        }
        leaves
    }

    /// Fraction of the cell [lo, hi] inside the quadrant [0, 0.5)².
    fn quadrant(lo: [f64; 3], hi: [f64; 3]) -> f64 {
        let f = |d: usize| ((hi[d].min(0.5) - lo[d].max(0.0)) / (hi[d] - lo[d])).clamp(0.0, 1.0);
        f(0) * f(1)
    }

    /// The refined square with `outer` everywhere at p = 0.4 · 2.5e6 = 1e6 and `inner` in the
    /// quadrant [0, 0.5)² at p = 0.4 · 2.5e5 = 1e5 (the quadrant's sides are cell faces on every
    /// level, so every cell is pure).
    fn refined_square() -> Level<2> {
        let geom = Geometry::<2>::from_bounds(
            CoordSys::Cartesian,
            [0.0, 0.0],
            [1.0, 1.0],
            IntVect::new([64, 64]),
        )
        .unwrap();
        let mut lvl = Level::with_leaves(
            geom,
            [16, 16],
            &refined_leaves(),
            vec![gas("outer"), gas("inner")],
            Boundaries::all(Boundary::Outflow),
            HydroConfig::default(),
            0,
        )
        .unwrap();
        lvl.paint(0, 1.0, 2.5e6, [0.0; 3], &|_, _| 1.0);
        lvl.paint(1, 1.0, 2.5e5, [0.0; 3], &quadrant);
        lvl
    }

    // Levels 0, 1, 2 hold 12, 15 and 4 blocks of 256 cells.
    #[test]
    fn counts_cells_per_level() {
        let lvl = refined_square();
        let counts = cells_per_level(&lvl);
        assert_eq!(counts, vec![3072, 3840, 1024]);
        assert_eq!(
            level_summary(&counts),
            "levels 0–2: 3072 / 3840 / 1024 cells"
        );
        assert_eq!(level_summary(&[0, 4096]), "level 1: 4096 cells");
    }

    // Every cell's rectangle is its own level's cell, Δx = 2^-(6 + level) exactly on the unit
    // square of 64 base cells, and the rectangles tile the square exactly once: counted on the
    // level-2 lattice (256 × 256), every fine cell lies in exactly one rectangle, and the areas
    // add up to 1 (dyadic numbers, so the sum is exact).
    #[test]
    fn cell_rectangles_tile_the_domain_on_their_own_levels() {
        let lvl = refined_square();
        let map = field_map(&lvl);
        assert_eq!(map.cells.len(), 7936);
        let mut offset = 0;
        for b in &lvl.blocks {
            let dx = 0.5f64.powi(6 + b.level as i32);
            let n = b.interior.num_cells() as usize;
            for c in &map.cells[offset..offset + n] {
                assert_eq!(c.hi[0] - c.lo[0], dx, "level {} cell width", b.level);
                assert_eq!(c.hi[1] - c.lo[1], dx, "level {} cell height", b.level);
            }
            offset += n;
        }
        let mut hits = vec![0u8; 256 * 256];
        let mut area = 0.0;
        for c in &map.cells {
            area += (c.hi[0] - c.lo[0]) * (c.hi[1] - c.lo[1]);
            let (i0, i1) = ((c.lo[0] * 256.0) as usize, (c.hi[0] * 256.0) as usize);
            let (j0, j1) = ((c.lo[1] * 256.0) as usize, (c.hi[1] * 256.0) as usize);
            for j in j0..j1 {
                for i in i0..i1 {
                    hits[j * 256 + i] += 1;
                }
            }
        }
        assert!(hits.iter().all(|&h| h == 1), "each fine cell covered once");
        assert_eq!(area, 1.0);
        // The level-2 block (6, 6) is the square [0.375, 0.4375)², a quarter of a base block.
        assert!(map.blocks.contains(&([0.375, 0.375], [0.4375, 0.4375])));
        assert!(map.blocks.contains(&([0.0, 0.0], [0.25, 0.25])));
        // Pure cells at 1e5 and 1e6 Pa set the ends of the log scale.
        assert_eq!(map.log_p, (5.0, 6.0));
    }

    // A failed state's NaN and infinite pressures neither set nor break the scale: it stays
    // (5, 6) from the finite cells, with the NaN cell drawn at the low end and the infinite
    // one at the high end.
    #[test]
    fn non_finite_pressures_keep_the_scale() {
        let mut lvl = refined_square();
        let b = &mut lvl.blocks[0];
        let n = b.ncell();
        let (i, j) = (b.index(IntVect::new([0, 0])), b.index(IntVect::new([1, 0])));
        // Material 1 (`inner`) fills the block at the origin.
        b.ie[n + i] = f64::NAN;
        b.ie[n + j] = f64::INFINITY;
        let map = field_map(&lvl);
        assert_eq!(map.log_p, (5.0, 6.0));
        assert_eq!((map.cells[0].p, map.cells[1].p), (5.0, 6.0));
        assert!(map.cells.iter().all(|c| c.p.is_finite()));
    }

    /// Renders the maps of `lvl` into an RGB buffer; returns it with its width and the
    /// panels' coordinate maps.
    fn render_to_buffer(lvl: &Level<2>) -> (Vec<u8>, u32, [Frame; 2]) {
        register_font();
        let (lo, hi) = (lvl.geom.lo(), lvl.geom.hi());
        let (w, h) = picture_size(lo, hi);
        let mut buf = vec![0u8; (w * h * 3) as usize];
        let map = field_map(lvl);
        let frames = {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            let frames = draw_maps(&root, &map, "test", "outer, inner", lo, hi).unwrap();
            root.present().unwrap();
            frames
        };
        (buf, w, frames)
    }

    fn pixel(buf: &[u8], w: u32, frame: &Frame, x: f64, y: f64) -> [u8; 3] {
        let (px, py) = frame.translate(&(x, y));
        let k = 3 * (py as usize * w as usize + px as usize);
        [buf[k], buf[k + 1], buf[k + 2]]
    }

    // Pixels at cell centres, away from block edges, show the painted material: `outer` is
    // palette colour 0, (0.85, 0.33, 0.10) · 255 rounded = (217, 84, 26); `inner` is colour 1,
    // (0, 0.45, 0.74) · 255 rounded = (0, 115, 189). On the pressure map the 1e5 Pa cells are
    // the low end of the viridis stops, (0.267, 0.005, 0.329) · 255 truncated = (68, 1, 83),
    // and the 1e6 Pa cells the high end, (0.993, 0.906, 0.144) · 255 = (253, 231, 36). Block
    // boundaries carry the outline colours: black on the materials, white on the pressure.
    #[test]
    fn pixels_show_the_painted_materials_on_every_level() {
        let lvl = refined_square();
        let (buf, w, [mats, pres]) = render_to_buffer(&lvl);
        let (outer, inner) = ([217, 84, 26], [0, 115, 189]);
        let (low, high) = ([68, 1, 83], [253, 231, 36]);
        // (x, y, material colour, pressure colour, level)
        let probes = [
            (0.125, 0.125, inner, low, 0),
            (0.875, 0.875, outer, high, 0),
            (0.875, 0.125, outer, high, 0),
            (0.3125, 0.3125, inner, low, 1),
            (0.6875, 0.6875, outer, high, 1),
            (0.6875, 0.3125, outer, high, 1),
            (0.40625, 0.40625, inner, low, 2),
            (0.46875, 0.46875, inner, low, 2),
        ];
        for (x, y, m, p, level) in probes {
            assert_eq!(
                pixel(&buf, w, &mats, x, y),
                m,
                "materials at ({x}, {y}), level {level}"
            );
            assert_eq!(
                pixel(&buf, w, &pres, x, y),
                p,
                "pressure at ({x}, {y}), level {level}"
            );
        }
        // x = 0.5 between the level-1 blocks (3, 5) and (4, 5); y = 0.75 between the level-1
        // block (5, 5) and the base block (2, 3).
        for (x, y) in [(0.5, 0.6875), (0.6875, 0.75), (0.4375, 0.40625)] {
            assert_eq!(
                pixel(&buf, w, &mats, x, y),
                [0, 0, 0],
                "outline at ({x}, {y})"
            );
            assert_eq!(
                pixel(&buf, w, &pres, x, y),
                [255; 3],
                "outline at ({x}, {y})"
            );
        }
    }

    // The written file is a PNG (signature 89 50 4E 47 0D 0A 1A 0A) whose IHDR holds the
    // picture size of a square domain: 2 · 520 + 120 by 520 + 110 pixels.
    #[test]
    fn writes_a_png_of_the_expected_size() {
        let lvl = refined_square();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fields.png");
        write_fields(&lvl, &path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(&bytes[12..16], b"IHDR");
        let be =
            |k: usize| u32::from_be_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
        assert_eq!((be(16), be(20)), (1160, 630));
    }

    // A 1-D mesh of 64 base cells in blocks of 16 with the middle half on level 1: 16 + 64 + 16
    // points, each at its own cell centre ((i + ½)/64 coarse, (j + ½)/128 fine), in order.
    #[test]
    fn line_points_sit_at_their_own_cell_centres() {
        let geom =
            Geometry::<1>::from_bounds(CoordSys::Cartesian, [0.0], [1.0], IntVect::new([64]))
                .unwrap();
        let leaves: Vec<(u32, IntVect<1>)> = [(1, 5), (0, 0), (1, 2), (1, 4), (0, 3), (1, 3)]
            .iter()
            .map(|&(l, j)| (l, IntVect::new([j])))
            .collect();
        let mut lvl = Level::with_leaves(
            geom,
            [16],
            &leaves,
            vec![gas("gas")],
            Boundaries::all(Boundary::Outflow),
            HydroConfig::default(),
            0,
        )
        .unwrap();
        lvl.paint(0, 1.0, 2.5, [0.0; 3], &|_, _| 1.0);
        let rows = line_rows(&lvl);
        let expected: Vec<f64> = (0..16)
            .map(|i| (i as f64 + 0.5) / 64.0)
            .chain((32..96).map(|j| (j as f64 + 0.5) / 128.0))
            .chain((48..64).map(|i| (i as f64 + 0.5) / 64.0))
            .collect();
        assert_eq!(rows.len(), 96);
        for (r, x) in rows.iter().zip(&expected) {
            assert!((r.0 - x).abs() < 1e-15, "point at {} expected {x}", r.0);
            // p = (γ − 1) ρ e = 0.4 · 1 · 2.5 = 1.
            assert!((r.3 - 1.0).abs() < 1e-14, "pressure {}", r.3);
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("line.png");
        write_fields(&lvl, &path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    }

    // About a million cells (a 512² base of 16² blocks, all but the outer ring of blocks
    // refined: 31 744 + 921 600 cells) are collected and written as a PNG in well under the few
    // seconds the picture may take; the bound is 5 s.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "a timing test: run with --release")]
    fn a_million_cells_render_in_seconds() {
        let geom = Geometry::<2>::from_bounds(
            CoordSys::Cartesian,
            [0.0, 0.0],
            [1.0, 1.0],
            IntVect::new([512, 512]),
        )
        .unwrap();
        let mut leaves = Vec::new();
        for j in 0..32 {
            for i in 0..32 {
                if i == 0 || j == 0 || i == 31 || j == 31 {
                    leaves.push((0, IntVect::new([i, j])));
                } else {
                    for (a, b) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        leaves.push((1, IntVect::new([2 * i + a, 2 * j + b])));
                    }
                }
            }
        }
        let mut lvl = Level::with_leaves(
            geom,
            [16, 16],
            &leaves,
            vec![gas("outer"), gas("inner")],
            Boundaries::all(Boundary::Outflow),
            HydroConfig::default(),
            0,
        )
        .unwrap();
        lvl.paint(0, 1.0, 2.5e6, [0.0; 3], &|_, _| 1.0);
        lvl.paint(1, 1.0, 2.5e5, [0.0; 3], &quadrant);
        assert_eq!(cells_per_level(&lvl), vec![31_744, 921_600]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.png");
        let start = Instant::now();
        write_fields(&lvl, &path).unwrap();
        let secs = start.elapsed().as_secs_f64();
        println!("953 344 cells rendered in {secs:.2} s");
        assert!(secs < 5.0, "{secs} s");
    }
}
