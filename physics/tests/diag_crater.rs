//! Crater finders on synthetic composite grids of three refinement levels: cavities of known
//! shape (hemisphere, paraboloid) painted into a target half-space, a thin axial jet, internal
//! vacancies and a cavity wall crossing coarse–fine boundaries.
//!
//! The target fractions are painted per cell from the exact shape: at each of 256 radial
//! sub-samples (r-weighted in r–z) the target's extent in z is intersected with the cell
//! exactly, so the fractions are exact to ~1e-4 and the measured errors are the finders' own.
//!
//! Tolerance: half a cell of the level where the quantity is measured (the finest level where
//! the floor and the rim are finest). A cell-level finder would be off by up to a whole cell;
//! half a cell is the resolution the benchmark asks for, and the interpolation of the finders
//! is exact for a flat floor and a vertical wall, so the remaining error is the curvature of the
//! cavity within one or two cells (a few hundredths of a cell; the figures are printed).

use crate::common::ideal_gas;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::diag::{crater_robust, crater_simple, CraterError, CraterSize, CraterSpec};
use didymos_physics::hydro::{
    Adaptor, AmrConfig, Boundaries, Boundary, HydroConfig, Level, RegionShape, RegionSpec,
};

/// Level-0 cell size \[m\]; levels 1 and 2 halve it.
const DX0: f64 = 0.1;
/// Finest (level-2) cell size \[m\].
const DXF: f64 = DX0 / 4.0;
/// Pre-impact surface \[m\].
const Z0: f64 = 0.0;
/// Radial sub-samples per cell when painting.
const SUB: usize = 256;

/// Target extent along z inside [z_lo, z_hi] at lateral distance ρ from the axis
/// (m, m, m → m).
type Profile<'a> = dyn Fn(f64, f64, f64) -> f64 + Sync + 'a;

fn box_region(lo: [f64; 2], hi: [f64; 2], level: u32) -> RegionSpec {
    RegionSpec {
        shape: RegionShape::Box {
            lo: lo.to_vec(),
            hi: hi.to_vec(),
        },
        refine: true,
        level,
    }
}

/// A 2-D mesh (r–z or planar) over `lo`–`hi` with 8 × 8-cell blocks and level-0 cells of
/// `DX0`, refined by geometric regions up to level 2; materials: 0 target, 1 fill gas.
fn mesh(coord: CoordSys, lo: [f64; 2], hi: [f64; 2], regions: Vec<RegionSpec>) -> Level<2> {
    let n = IntVect::new(std::array::from_fn(|d| {
        ((hi[d] - lo[d]) / DX0).round() as i64
    }));
    let geom = Geometry::<2>::from_bounds(coord, lo, hi, n).unwrap();
    let mut lvl = Level::new(
        geom,
        [8, 8],
        vec![ideal_gas(3.0), ideal_gas(5.0 / 3.0)],
        Boundaries::all(Boundary::Reflecting),
        HydroConfig::default(),
        0,
    )
    .unwrap();
    let cfg = AmrConfig {
        max_level: 2,
        interfaces: false,
        lohner: None,
        fields: Vec::new(),
        buffer: 0,
        regions,
        ..AmrConfig::default()
    };
    let mut ad = Adaptor::new(&mut lvl, cfg).unwrap();
    // One level per regrid. A region tags only below its own level, so a further regrid would
    // coarsen the blocks it refined: stop after two.
    for _ in 0..2 {
        ad.adapt(&mut lvl).unwrap();
    }
    let per_level = ad.cells_per_level();
    assert_eq!(per_level.len(), 3, "three levels: {per_level:?}");
    assert!(
        per_level.iter().all(|&n| n > 0),
        "three levels: {per_level:?}"
    );
    lvl
}

/// The standard r–z test mesh: r ∈ [0, 2.4], z ∈ [−1.6, 0.8] m, level 2 over the crater
/// region r < 1, −0.95 < z < 0.1, level 1 around it, level 0 beyond.
fn rz_mesh() -> Level<2> {
    mesh(
        CoordSys::Axisymmetric,
        [0.0, -1.6],
        [2.4, 0.8],
        vec![
            box_region([0.0, -1.1], [1.3, 0.25], 1),
            box_region([0.0, -0.95], [0.99, 0.1], 2),
        ],
    )
}

/// Paints fill gas everywhere, then the target from `profile`; `axis` is the lateral axis
/// position (planar only).
fn paint(lvl: &mut Level<2>, axis: f64, profile: &Profile<'_>) {
    let rz = lvl.geom.coord() == CoordSys::Axisymmetric;
    lvl.paint(1, 1.0, 1.0, [0.0; 3], &|_, _| 1.0);
    lvl.paint(0, 2700.0, 1.0, [0.0; 3], &|lo, hi| {
        let (mut t, mut w) = (0.0, 0.0);
        for j in 0..SUB {
            let x = lo[0] + (j as f64 + 0.5) / SUB as f64 * (hi[0] - lo[0]);
            let wt = if rz { x } else { 1.0 };
            t += wt * profile((x - axis).abs(), lo[1], hi[1]);
            w += wt * (hi[1] - lo[1]);
        }
        t / w
    });
}

/// Length of `z < top` inside [z_lo, z_hi] \[m\].
fn below(top: f64, zlo: f64, zhi: f64) -> f64 {
    (top.min(zhi) - zlo).clamp(0.0, zhi - zlo)
}

/// Length of [a, b] ∩ [z_lo, z_hi] \[m\].
fn overlap(a: f64, b: f64, zlo: f64, zhi: f64) -> f64 {
    (b.min(zhi) - a.max(zlo)).max(0.0)
}

/// Top of the target with a hemispherical cavity of radius `r0` \[m\].
fn hemisphere_top(r0: f64, rho: f64) -> f64 {
    if rho < r0 {
        Z0 - (r0 * r0 - rho * rho).sqrt()
    } else {
        Z0
    }
}

/// Top of the target with a paraboloid cavity of depth `h` and radius `a` \[m\].
fn paraboloid_top(h: f64, a: f64, rho: f64) -> f64 {
    if rho < a {
        Z0 - h * (1.0 - (rho / a).powi(2))
    } else {
        Z0
    }
}

fn spec() -> CraterSpec {
    CraterSpec::new(vec![0], Z0)
}

fn both(lvl: &Level<2>, spec: &CraterSpec) -> (CraterSize, CraterSize) {
    (
        crater_simple(lvl, spec).unwrap(),
        crater_robust(lvl, spec).unwrap(),
    )
}

/// Prints and checks depth and diameter against the exact values with tolerances `tol_d`
/// (depth) and `tol_w` (diameter), m.
fn check(what: &str, got: CraterSize, depth: f64, diameter: f64, tol_d: f64, tol_w: f64) {
    let (ed, ew) = (got.depth - depth, got.diameter - diameter);
    println!(
        "{what}: depth {:.5} m (error {:+.4} finest cells), diameter {:.5} m (error {:+.4} finest cells)",
        got.depth,
        ed / DXF,
        got.diameter,
        ew / DXF
    );
    assert!(ed.abs() <= tol_d, "{what}: depth {} vs {depth}", got.depth);
    assert!(
        ew.abs() <= tol_w,
        "{what}: diameter {} vs {diameter}",
        got.diameter
    );
    assert!(!got.truncated, "{what}: cavity reaches the domain boundary");
}

/// Refinement level of the leaf holding the point `x` \[m\].
fn level_at(lvl: &Level<2>, x: [f64; 2]) -> u32 {
    lvl.blocks
        .iter()
        .find(|b| {
            let lg = lvl.geom.level(b.level);
            (0..2).all(|d| {
                lg.face_coord(d, b.interior.lo()[d]) <= x[d]
                    && x[d] < lg.face_coord(d, b.interior.hi()[d])
            })
        })
        .map(|b| b.level)
        .unwrap()
}

// Hemisphere R = 0.8 m (32 finest cells) on the axis, floor and rim on level 2: both finders
// within half a finest cell of depth R and diameter 2R.
#[test]
fn hemisphere_both_finders_within_half_a_cell() {
    let r0 = 0.8;
    let mut lvl = rz_mesh();
    assert_eq!(level_at(&lvl, [0.01, -r0 - 0.01]), 2);
    assert_eq!(level_at(&lvl, [r0 + 0.01, Z0 - 0.01]), 2);
    paint(&mut lvl, 0.0, &|rho, zlo, zhi| {
        below(hemisphere_top(r0, rho), zlo, zhi)
    });
    let (s, r) = both(&lvl, &spec());
    let tol = 0.5 * DXF;
    check("hemisphere simple", s, r0, 2.0 * r0, tol, tol);
    check("hemisphere robust", r, r0, 2.0 * r0, tol, tol);
    // The robust finder's deepest point is within one finest cell of the axis.
    assert!(r.deepest_offset < DXF, "{}", r.deepest_offset);
}

// The interpolation does not depend on the threshold for a sharp cavity: θ = 0.3 and 0.7
// classify the interface cells differently but give the same depth and diameter as θ = 0.5
// within the same half-cell tolerance.
#[test]
fn hemisphere_is_insensitive_to_the_threshold() {
    let r0 = 0.8;
    let mut lvl = rz_mesh();
    paint(&mut lvl, 0.0, &|rho, zlo, zhi| {
        below(hemisphere_top(r0, rho), zlo, zhi)
    });
    let tol = 0.5 * DXF;
    for theta in [0.3, 0.7] {
        let sp = CraterSpec {
            threshold: theta,
            ..spec()
        };
        let (s, r) = both(&lvl, &sp);
        check(
            &format!("hemisphere simple θ={theta}"),
            s,
            r0,
            2.0 * r0,
            tol,
            tol,
        );
        check(
            &format!("hemisphere robust θ={theta}"),
            r,
            r0,
            2.0 * r0,
            tol,
            tol,
        );
    }
}

// Paraboloids of depth h and radius a = 0.8 m: a deep one (h/a = 0.75) and a shallow one
// (h/a = 0.5, wall slope 1 at the rim, where the wall measured half a cell below the plane
// would be half a cell inside the rim without the extrapolation to the plane).
#[test]
fn paraboloid_both_finders_within_half_a_cell() {
    let a = 0.8;
    let tol = 0.5 * DXF;
    for h in [0.6, 0.4] {
        let mut lvl = rz_mesh();
        paint(&mut lvl, 0.0, &|rho, zlo, zhi| {
            below(paraboloid_top(h, a, rho), zlo, zhi)
        });
        let (s, r) = both(&lvl, &spec());
        check(&format!("paraboloid h={h} simple"), s, h, 2.0 * a, tol, tol);
        check(&format!("paraboloid h={h} robust"), r, h, 2.0 * a, tol, tol);
    }
}

// Before impact (flat surface, with the plane on a cell face and inside a cell): depth 0 and
// diameter 0 from both finders, exactly.
#[test]
fn flat_surface_gives_zero() {
    for z_surface in [Z0, Z0 - 0.3 * DXF] {
        let mut lvl = rz_mesh();
        paint(&mut lvl, 0.0, &|_, zlo, zhi| below(z_surface, zlo, zhi));
        let sp = CraterSpec::new(vec![0], z_surface);
        let (s, r) = both(&lvl, &sp);
        println!("flat surface at {z_surface}: simple {s:?}, robust {r:?}");
        // Zero up to rounding. In r–z the ring measure r²/2 is quadratic at the axis, so a
        // full axis cell whose fraction is 1 ulp short of 1 puts the wall √ulp·Δr ≈ 1e-8 Δr
        // off the axis: 1e-6 of a cell bounds that.
        for c in [s, r] {
            assert!(c.depth.abs() < 1e-12, "{c:?}");
            assert!(c.diameter.abs() < 1e-6 * DXF, "{c:?}");
        }
    }
}

// A thin target jet on the axis (one and two finest cells wide) rising from the floor of the
// hemisphere to 0.2 m above the surface, as in porous-target runs. The robust finder still
// gives depth R and diameter 2R (its deepest column is next to the jet, where the sphere lies
// (1.5 Δ)²/2R = 0.035 finest cells higher); the simple finder meets the jet at the plane and
// reports depth 0 and diameter at most the jet's width, as the benchmark paper reports for
// CTH's simple method on porous targets.
#[test]
fn axial_jet_fools_only_the_simple_finder() {
    let r0 = 0.8;
    let tol = 0.5 * DXF;
    for cells in [1.0, 2.0] {
        let w = cells * DXF;
        let mut lvl = rz_mesh();
        paint(&mut lvl, 0.0, &move |rho, zlo, zhi| {
            let top = if rho < w {
                Z0 + 0.2
            } else {
                hemisphere_top(r0, rho)
            };
            below(top, zlo, zhi)
        });
        let (s, r) = both(&lvl, &spec());
        check(
            &format!("jet {cells} cells robust"),
            r,
            r0,
            2.0 * r0,
            tol,
            tol,
        );
        println!("jet {cells} cells simple: {s:?}");
        assert!(s.depth < 0.1 * r0, "simple depth {}", s.depth);
        assert!(
            s.diameter <= 2.0 * w + 1e-12,
            "simple diameter {}",
            s.diameter
        );
        assert!(r.deepest_offset >= w, "robust measured inside the jet");
    }
}

// A central peak that stays below the surface (top 0.4 m below it): the simple finder reports
// the peak's top as the floor (depth 0.4 m, within half a cell) and the true diameter; the
// robust one the true depth 0.8 m.
#[test]
fn submerged_axial_peak_gives_the_simple_finder_its_top() {
    let (r0, w, top) = (0.8, 2.0 * DXF, Z0 - 0.4);
    let tol = 0.5 * DXF;
    let mut lvl = rz_mesh();
    paint(&mut lvl, 0.0, &|rho, zlo, zhi| {
        let t = if rho < w {
            top
        } else {
            hemisphere_top(r0, rho)
        };
        below(t, zlo, zhi)
    });
    let (s, r) = both(&lvl, &spec());
    check("submerged peak simple", s, Z0 - top, 2.0 * r0, tol, tol);
    check("submerged peak robust", r, r0, 2.0 * r0, tol, tol);
}

// Vacancies in the target below the hemisphere's floor: the finest cell on the axis right
// below the floor cell (z ∈ [−0.85, −0.825] m, so counting it would give depth 0.85 m), a
// 2 × 2-cell ring below the floor near the axis, two small toroidal pockets (one reaching
// 0.99 m deep), and a pit in the surface layer outside the crater (r ∈ [0.9, 0.95] m, which
// as part of the crater would make the diameter 1.9 m). Both finders return the clean
// crater's figures; the robust one ignores the pockets because no open path joins them to the
// opening, and the pit because its opening is farther from the axis than the crater's.
#[test]
fn vacancies_below_the_floor_are_ignored() {
    let r0 = 0.8;
    let tol = 0.5 * DXF;
    // Rectangles (r_lo, r_hi, z_lo, z_hi) and disks in the r–z plane (r_c, z_c, radius), m.
    let rects = [
        (0.0, DXF, -0.85, -0.825),
        (0.1, 0.15, -0.9, -0.85),
        (0.9, 0.95, -0.05, 0.0),
    ];
    let disks = [(0.3, -0.95, 0.04), (0.55, -0.75, 0.03)];
    let profile = move |rho: f64, zlo: f64, zhi: f64| {
        let mut t = below(hemisphere_top(r0, rho), zlo, zhi);
        for &(ra, rb, za, zb) in &rects {
            if ra <= rho && rho < rb {
                t -= overlap(za, zb, zlo, zhi);
            }
        }
        for &(rc, zc, rad) in &disks {
            let dr: f64 = rho - rc;
            if dr.abs() < rad {
                let h = (rad * rad - dr * dr).sqrt();
                t -= overlap(zc - h, zc + h, zlo, zhi);
            }
        }
        t.max(0.0)
    };
    let mut lvl = rz_mesh();
    paint(&mut lvl, 0.0, &profile);
    // The pockets are really there: the axis cell below the floor is empty.
    let empty_axis_cell = lvl.blocks.iter().any(|b| {
        b.level == 2
            && b.interior.cells().any(|c| {
                let x = lvl.geom.cell_center(2, c);
                let f = b.vol[b.index(c)] / lvl.geom.cell_volume(2, c);
                x[0] < DXF && (x[1] + 0.8375).abs() < 1e-9 && f < 1e-9
            })
    });
    assert!(empty_axis_cell);
    let (s, r) = both(&lvl, &spec());
    check("vacancies simple", s, r0, 2.0 * r0, tol, tol);
    check("vacancies robust", r, r0, 2.0 * r0, tol, tol);
}

// The cavity wall crossing coarse–fine boundaries. (a) Floor on level 2, the upper wall and
// rim on level 1: the wall of a hemisphere R = 0.7 m leaves the level-2 blocks at r = 0.4 m.
// (b) The reverse: floor on level 1, rim on level 2. (c) A paraboloid (h = 0.5, a = 0.7 m)
// with the rim right at a level-2/level-1 boundary (r = 0.6–0.8 m on level 2 next to level-1
// cells). Tolerance: half a cell of the level where each quantity is measured.
#[test]
fn cavity_wall_across_levels() {
    let rz = CoordSys::Axisymmetric;
    let (lo, hi) = ([0.0, -1.6], [2.4, 0.8]);
    let dx1 = 2.0 * DXF;
    let r0 = 0.7;

    let mut a = mesh(
        rz,
        lo,
        hi,
        vec![
            box_region([0.0, -1.1], [1.2, 0.25], 1),
            box_region([0.0, -0.9], [0.35, -0.45], 2),
        ],
    );
    assert_eq!(level_at(&a, [0.01, -r0 - 0.01]), 2);
    assert_eq!(level_at(&a, [0.45, -0.45]), 1);
    assert_eq!(level_at(&a, [r0 + 0.01, Z0 - 0.01]), 1);
    paint(&mut a, 0.0, &|rho, zlo, zhi| {
        below(hemisphere_top(r0, rho), zlo, zhi)
    });
    let (s, r) = both(&a, &spec());
    check(
        "across levels (a) simple",
        s,
        r0,
        2.0 * r0,
        0.5 * DXF,
        0.5 * dx1,
    );
    check(
        "across levels (a) robust",
        r,
        r0,
        2.0 * r0,
        0.5 * DXF,
        0.5 * dx1,
    );

    let mut b = mesh(
        rz,
        lo,
        hi,
        vec![
            box_region([0.0, -1.1], [1.2, 0.25], 1),
            box_region([0.61, -0.19], [0.79, 0.05], 2),
        ],
    );
    assert_eq!(level_at(&b, [0.01, -r0 - 0.01]), 1);
    assert_eq!(level_at(&b, [r0 + 0.01, Z0 - 0.01]), 2);
    paint(&mut b, 0.0, &|rho, zlo, zhi| {
        below(hemisphere_top(r0, rho), zlo, zhi)
    });
    let (s, r) = both(&b, &spec());
    check(
        "across levels (b) simple",
        s,
        r0,
        2.0 * r0,
        0.5 * dx1,
        0.5 * DXF,
    );
    check(
        "across levels (b) robust",
        r,
        r0,
        2.0 * r0,
        0.5 * dx1,
        0.5 * DXF,
    );

    let (h, ap) = (0.5, 0.7);
    let mut c = mesh(
        rz,
        lo,
        hi,
        vec![
            box_region([0.0, -1.1], [1.2, 0.25], 1),
            box_region([0.0, -0.75], [0.79, 0.05], 2),
        ],
    );
    assert_eq!(level_at(&c, [0.01, -h - 0.01]), 2);
    assert_eq!(level_at(&c, [0.79, Z0 - 0.01]), 2);
    assert_eq!(level_at(&c, [0.81, Z0 - 0.01]), 1);
    paint(&mut c, 0.0, &|rho, zlo, zhi| {
        below(paraboloid_top(h, ap, rho), zlo, zhi)
    });
    let (s, r) = both(&c, &spec());
    check(
        "across levels (c) simple",
        s,
        h,
        2.0 * ap,
        0.5 * DXF,
        0.5 * DXF,
    );
    check(
        "across levels (c) robust",
        r,
        h,
        2.0 * ap,
        0.5 * DXF,
        0.5 * DXF,
    );
}

// Planar 2-D, a full domain x ∈ [−2.4, 2.4] m with the impact axis at x = 0 in its middle: a
// semicircular trench of radius 0.8 m gives depth 0.8 m and width 1.6 m from both finders; with
// a one-cell jet on the axis splitting the cavity in two, the robust finder still gives both.
#[test]
fn planar_trench_with_and_without_jet() {
    let r0 = 0.8;
    let tol = 0.5 * DXF;
    let planar = || {
        mesh(
            CoordSys::Cartesian,
            [-2.4, -1.6],
            [2.4, 0.8],
            vec![
                box_region([-1.3, -1.1], [1.3, 0.25], 1),
                box_region([-0.99, -0.95], [0.99, 0.1], 2),
            ],
        )
    };
    let mut lvl = planar();
    paint(&mut lvl, 0.0, &|rho, zlo, zhi| {
        below(hemisphere_top(r0, rho), zlo, zhi)
    });
    let (s, r) = both(&lvl, &spec());
    check("planar trench simple", s, r0, 2.0 * r0, tol, tol);
    check("planar trench robust", r, r0, 2.0 * r0, tol, tol);

    let mut jet = planar();
    paint(&mut jet, 0.0, &|rho, zlo, zhi| {
        let top = if rho < 0.5 * DXF {
            Z0 + 0.2
        } else {
            hemisphere_top(r0, rho)
        };
        below(top, zlo, zhi)
    });
    let (s, r) = both(&jet, &spec());
    check("planar trench with jet robust", r, r0, 2.0 * r0, tol, tol);
    assert!(s.depth < 0.1 * r0, "simple depth {}", s.depth);
}

// 3-D Cartesian, the impact axis at (x, y) = (0.03, −0.02) m, off the finest faces: a
// hemisphere R = 0.3 m (12 finest cells) on three levels (floor and rim on level 2). Both
// finders within half a finest cell; the robust diameter is twice the largest wall distance
// from the axis over the whole rim, the simple one the distance between the walls along x.
#[test]
fn hemisphere_in_3d() {
    let (r0, axis) = (0.3, [0.03, -0.02]);
    let lo = [-2.0, -2.0, -2.0];
    let hi = [2.0, 2.0, 0.4];
    let n = IntVect::new(std::array::from_fn(|d| {
        ((hi[d] - lo[d]) / DX0).round() as i64
    }));
    let geom = Geometry::<3>::from_bounds(CoordSys::Cartesian, lo, hi, n).unwrap();
    let mut lvl = Level::new(
        geom,
        [8, 8, 8],
        vec![ideal_gas(3.0), ideal_gas(5.0 / 3.0)],
        Boundaries::all(Boundary::Reflecting),
        HydroConfig::default(),
        0,
    )
    .unwrap();
    let region = |lo: [f64; 3], hi: [f64; 3], level| RegionSpec {
        shape: RegionShape::Box {
            lo: lo.to_vec(),
            hi: hi.to_vec(),
        },
        refine: true,
        level,
    };
    let cfg = AmrConfig {
        max_level: 2,
        interfaces: false,
        lohner: None,
        fields: Vec::new(),
        buffer: 0,
        regions: vec![
            region([-0.38, -0.38, -0.38], [0.38, 0.38, 0.1], 1),
            region([-0.35, -0.35, -0.35], [0.35, 0.35, 0.05], 2),
        ],
        ..AmrConfig::default()
    };
    let mut ad = Adaptor::new(&mut lvl, cfg).unwrap();
    for _ in 0..2 {
        ad.adapt(&mut lvl).unwrap();
    }
    let per_level = ad.cells_per_level();
    println!("3-D cells per level {per_level:?}");
    assert!(per_level.len() == 3 && per_level.iter().all(|&n| n > 0));
    const SUB3: usize = 12;
    lvl.paint(1, 1.0, 1.0, [0.0; 3], &|_, _| 1.0);
    lvl.paint(0, 2700.0, 1.0, [0.0; 3], &|lo, hi| {
        let mut t = 0.0;
        for i in 0..SUB3 {
            for j in 0..SUB3 {
                let x = lo[0] + (i as f64 + 0.5) / SUB3 as f64 * (hi[0] - lo[0]);
                let y = lo[1] + (j as f64 + 0.5) / SUB3 as f64 * (hi[1] - lo[1]);
                let rho = (x - axis[0]).hypot(y - axis[1]);
                t += below(hemisphere_top(r0, rho), lo[2], hi[2]);
            }
        }
        t / ((SUB3 * SUB3) as f64 * (hi[2] - lo[2]))
    });
    let sp = CraterSpec {
        axis: axis.to_vec(),
        ..spec()
    };
    let s = crater_simple(&lvl, &sp).unwrap();
    let r = crater_robust(&lvl, &sp).unwrap();
    let tol = 0.5 * DXF;
    check("3-D hemisphere simple", s, r0, 2.0 * r0, tol, tol);
    check("3-D hemisphere robust", r, r0, 2.0 * r0, tol, tol);
    assert!(matches!(
        crater_robust(
            &lvl,
            &CraterSpec {
                axis: vec![0.0],
                ..spec()
            }
        ),
        Err(CraterError::AxisLength {
            expected: 2,
            got: 1
        })
    ));
}

// Bad requests are typed errors, not panics.
#[test]
fn bad_specs_are_errors() {
    let lvl = rz_mesh();
    let bad = |sp: CraterSpec| crater_robust(&lvl, &sp).unwrap_err();
    assert_eq!(
        bad(CraterSpec::new(vec![2], Z0)),
        CraterError::UnknownMaterial { index: 2, nmat: 2 }
    );
    assert_eq!(bad(CraterSpec::new(vec![], Z0)), CraterError::NoTarget);
    assert_eq!(
        bad(CraterSpec {
            threshold: 1.0,
            ..spec()
        }),
        CraterError::Threshold(1.0)
    );
    assert!(matches!(
        bad(CraterSpec::new(vec![0], -1.6)),
        CraterError::Surface { .. }
    ));
    assert!(matches!(
        crater_simple(&lvl, &CraterSpec::new(vec![0], f64::NAN)),
        Err(CraterError::Surface { .. })
    ));
}
