//! Adaptive refinement against the uniform grid at the finest resolution: Sod (1-D), Sedov
//! (r–z) and spherical Noh (r–z) on a base grid plus two or three levels reach the uniform
//! grid's L1 density error and shock position within 10 % with at most 35 % of its cell
//! updates (cells × cycles; one global time step, no subcycling).
//!
//! Shock position: the adaptive run's error against the exact position may exceed the uniform
//! run's by 10 % of it plus half a finest cell (the resolution of the front measurement).

use crate::common::*;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::exact::{noh, GasState, Geometry as Sym, RiemannProblem, Sedov};
use didymos_physics::hydro::{
    Adaptor, AmrConfig, Boundaries, Boundary, HydroConfig, InflowFunction, InflowState, Level,
    RegionShape, RegionSpec, TagField,
};

/// Runs `lvl` to `t_end`, regridding every `cfg.regrid_interval` cycles; `init` paints the
/// initial state and is repeated after each initial refinement. Returns the cell updates.
fn run_adaptive<const D: usize>(
    lvl: &mut Level<D>,
    cfg: AmrConfig,
    init: &dyn Fn(&mut Level<D>),
    t_end: f64,
) -> u64 {
    init(lvl);
    lvl.fill_ghosts();
    let every = cfg.regrid_interval;
    let mut ad = Adaptor::new(lvl, cfg.clone()).unwrap();
    for _ in 0..cfg.max_level {
        if !ad.adapt(lvl).unwrap() {
            break;
        }
        init(lvl);
        lvl.fill_ghosts();
    }
    let mut updates = 0;
    while lvl.time < t_end {
        updates += cells(lvl);
        lvl.advance(t_end).unwrap();
        if lvl.cycle % every == 0 {
            ad.adapt(lvl).unwrap();
        }
    }
    updates
}

fn cells<const D: usize>(l: &Level<D>) -> u64 {
    l.blocks.iter().map(|b| b.interior.num_cells()).sum()
}

/// Runs a uniform level to `t`; returns the cell updates.
fn run_uniform<const D: usize>(lvl: &mut Level<D>, t: f64) -> u64 {
    lvl.fill_ghosts();
    let mut up = 0;
    while lvl.time < t {
        up += cells(lvl);
        lvl.advance(t).unwrap();
    }
    up
}

/// The comparison of one adaptive run with the uniform fine run.
struct Comparison {
    l1: (f64, f64),
    front: (f64, f64),
    exact_front: f64,
    updates: (u64, u64),
    dx_fine: f64,
}

impl Comparison {
    fn report_and_check(&self, name: &str) {
        let share = self.updates.1 as f64 / self.updates.0 as f64;
        let ratio = self.l1.1 / self.l1.0;
        let err = |r: f64| (r - self.exact_front).abs();
        println!(
            "{name}: uniform L1 {:.4e}, front {:.4}; adaptive L1 {:.4e} ({ratio:.3} of uniform), \
             front {:.4}; exact front {:.4}; cell updates {} vs {} ({:.1} %)",
            self.l1.0,
            self.front.0,
            self.l1.1,
            self.front.1,
            self.exact_front,
            self.updates.1,
            self.updates.0,
            100.0 * share
        );
        assert!(ratio <= 1.10, "{name}: L1 {ratio} of the uniform grid's");
        assert!(
            share <= 0.35,
            "{name}: {share} of the uniform grid's cell updates"
        );
        assert!(
            err(self.front.1) <= 1.10 * err(self.front.0) + 0.5 * self.dx_fine,
            "{name}: front {} vs uniform {} (exact {})",
            self.front.1,
            self.front.0,
            self.exact_front
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Sod
// ---------------------------------------------------------------------------------------------

fn sod_problem() -> RiemannProblem {
    RiemannProblem::new(
        GasState::ideal(1.0, 0.0, 1.0, 1.4),
        GasState::ideal(0.125, 0.0, 0.1, 1.4),
        0.5,
    )
}

fn sod_paint(lvl: &mut Level<1>) {
    // e = p / ((γ − 1) ρ).
    lvl.paint(0, 1.0, 2.5, [0.0; 3], &|lo, hi| {
        overlap(lo, hi, f64::NEG_INFINITY, 0.5)
    });
    lvl.paint(0, 0.125, 2.0, [0.0; 3], &|lo, hi| {
        overlap(lo, hi, 0.5, f64::INFINITY)
    });
}

fn finest_level<const D: usize>(lvl: &Level<D>) -> u32 {
    lvl.blocks.iter().map(|b| b.level).max().unwrap_or(0)
}

/// L1 density error of a (composite) 1-D solution against the exact cell averages on the
/// `n_fine`-cell lattice: each cell is compared with the mean of the exact averages it covers.
fn sod_l1(lvl: &Level<1>, n_fine: usize, t: f64) -> f64 {
    let exact = sod_problem()
        .solve()
        .unwrap()
        .sample_cells(0.0, 1.0, n_fine, t)
        .unwrap();
    let top = finest_level(lvl);
    let mut err = 0.0;
    for b in &lvl.blocks {
        let k = 1usize << (top - b.level);
        for c in b.interior.cells() {
            let rho = cell_state(lvl, b, b.index(c)).0;
            let f0 = c.0[0] as usize * k;
            let ex = exact[f0..f0 + k].iter().map(|e| e.fluid.rho).sum::<f64>() / k as f64;
            err += (rho - ex).abs() * k as f64;
        }
    }
    err / n_fine as f64
}

/// Position of the shock: the last downward crossing of the density midway between the
/// post-shock (0.26557) and pre-shock (0.125) states, linearly interpolated between cell
/// centres.
fn sod_front(pts: &[(f64, f64)]) -> f64 {
    let mid = 0.5 * (0.26557 + 0.125);
    let mut x = 0.0;
    for w in pts.windows(2) {
        if w[0].1 >= mid && w[1].1 < mid {
            x = w[0].0 + (w[0].1 - mid) / (w[0].1 - w[1].1) * (w[1].0 - w[0].0);
        }
    }
    x
}

fn sod_points(lvl: &Level<1>) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = lvl
        .blocks
        .iter()
        .flat_map(|b| {
            b.interior.cells().map(move |c| {
                (
                    lvl.geom.cell_center(b.level, c)[0],
                    cell_state(lvl, b, b.index(c)).0,
                )
            })
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

fn sod_line(n: i64) -> Level<1> {
    let geom =
        Geometry::<1>::from_bounds(CoordSys::Cartesian, [0.0], [1.0], IntVect::new([n])).unwrap();
    Level::new(
        geom,
        [8],
        vec![ideal_gas(1.4)],
        Boundaries::all(Boundary::Outflow),
        HydroConfig::default(),
        0,
    )
    .unwrap()
}

// Sod (γ = 1.4, t = 0.2) at 512 cells against 64 base cells plus three levels, blocks of 8,
// refined by the Löhner estimator on density (0.3 / 0.1). The exact shock lies at
// 0.5 + 1.75216 · 0.2 (Toro 2009, Table 4.3, test 1 family; from the exact solver).
// Measured: uniform L1 1.3841e-3, adaptive 1.3868e-3 (1.002), 32.2 % of the cell updates.
#[test]
fn sod_adaptive_matches_uniform_fine() {
    let (t, n_fine) = (0.2, 512usize);
    let mut fine = sod_line(n_fine as i64);
    sod_paint(&mut fine);
    let up_fine = run_uniform(&mut fine, t);
    let mut amr = sod_line((n_fine / 8) as i64);
    let cfg = AmrConfig {
        max_level: 3,
        interfaces: false,
        lohner: Some((0.3, 0.1)),
        ..AmrConfig::default()
    };
    let up = run_adaptive(&mut amr, cfg, &sod_paint, t);
    let exact_pts: Vec<(f64, f64)> = sod_problem()
        .solve()
        .unwrap()
        .sample_cells(0.0, 1.0, 8192, t)
        .unwrap()
        .iter()
        .enumerate()
        .map(|(i, c)| ((i as f64 + 0.5) / 8192.0, c.fluid.rho))
        .collect();
    Comparison {
        l1: (sod_l1(&fine, n_fine, t), sod_l1(&amr, n_fine, t)),
        front: (sod_front(&sod_points(&fine)), sod_front(&sod_points(&amr))),
        exact_front: sod_front(&exact_pts),
        updates: (up_fine, up),
        dx_fine: 1.0 / n_fine as f64,
    }
    .report_and_check("Sod");
}

// ---------------------------------------------------------------------------------------------
// Sedov and Noh in r–z
// ---------------------------------------------------------------------------------------------

fn quadrant(n: i64, extent: f64, block: i64, gamma: f64, hi: Boundary) -> Level<2> {
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [extent, extent],
        IntVect::new([n, n]),
    )
    .unwrap();
    Level::new(
        geom,
        [block, block],
        vec![ideal_gas(gamma)],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Reflecting],
            hi: [hi.clone(), hi],
        },
        HydroConfig::default(),
        0,
    )
    .unwrap()
}

/// Volume-weighted L1 density error against a radial exact solution, each cell compared with
/// the r-weighted mean of the exact density at 4 × 4 sub-points.
fn radial_l1(lvl: &Level<2>, exact: &dyn Fn(f64) -> f64) -> f64 {
    let (mut err, mut vol) = (0.0, 0.0);
    for b in &lvl.blocks {
        let h = lvl.geom.cell_size(b.level);
        for c in b.interior.cells() {
            let x = lvl.geom.cell_center(b.level, c);
            let (mut s, mut w) = (0.0, 0.0);
            for a in 0..4 {
                for q in 0..4 {
                    let r = x[0] + (a as f64 - 1.5) / 4.0 * h[0];
                    let z = x[1] + (q as f64 - 1.5) / 4.0 * h[1];
                    s += r * exact(r.hypot(z));
                    w += r;
                }
            }
            let v = lvl.geom.cell_volume(b.level, c);
            err += (cell_state(lvl, b, b.index(c)).0 - s / w).abs() * v;
            vol += v;
        }
    }
    err / vol
}

/// Sedov: ambient ρ = 1, e = 1e-8; E = 1 (whole sphere) in the cells whose centre lies within
/// `r_dep` of the origin, whatever their level. A mesh too coarse to hold that sphere puts
/// the energy in the corner cell (the refinement region at the origin then resolves it and
/// the painting is repeated).
fn sedov_paint(lvl: &mut Level<2>, r_dep: f64) {
    lvl.paint(0, 1.0, 1e-8, [0.0; 3], &|_, _| 1.0);
    let mut v_dep = 0.0;
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let x = lvl.geom.cell_center(b.level, c);
            if x[0].hypot(x[1]) < r_dep {
                v_dep += lvl.geom.cell_volume(b.level, c);
            }
        }
    }
    let corner = v_dep == 0.0;
    let h = lvl.geom.cell_size(0)[0];
    if corner {
        v_dep = lvl.geom.cell_volume(0, IntVect::ZERO);
    }
    let e_spec = 1.0 / (4.0 * std::f64::consts::PI) / v_dep;
    lvl.paint(0, 1.0, e_spec, [0.0; 3], &|lo, hi| {
        let r = (0.5 * (lo[0] + hi[0])).hypot(0.5 * (lo[1] + hi[1]));
        if r < r_dep || (corner && r < 0.75 * h) {
            1.0
        } else {
            0.0
        }
    });
}

// Sedov (γ = 1.4, E = 1, ρ0 = 1, t = 1; spherical in r–z; exact radius 1.0328 from the
// similarity solution) at 128² against 32² base cells plus two levels, blocks of 8², refined
// by the Löhner estimator on density (0.9 / 0.8), buffer 1, regrid every 2 cycles, and a
// region at the origin that holds the deposited energy on the finest level (as the uniform
// run holds it).
// Measured: uniform L1 7.481e-2, front 1.0348; adaptive 7.306e-2 (0.977), front 1.0340;
// 32.2 % of the cell updates.
#[test]
fn sedov_adaptive_matches_uniform_fine() {
    let (t, ext, n_fine) = (1.0, 1.2, 128i64);
    let exact = Sedov::new(Sym::Spherical, 1.4, 1.0, 1.0).unwrap();
    let r_exact = exact.shock_radius(t);
    let ex = |r: f64| exact.sample(r, t).unwrap().rho;
    let r_dep = 3.5 * ext / n_fine as f64;
    let front = |l: &Level<2>| {
        let peak = l
            .blocks
            .iter()
            .flat_map(|b| b.interior.cells().map(move |c| (b, b.index(c))))
            .map(|(b, i)| cell_state(l, b, i).0)
            .fold(0.0f64, f64::max);
        shock_radius(l, 0.5 * (1.0 + peak), r_exact, (0.5, 1.0)).0
    };
    let mut fine = quadrant(n_fine, ext, 16, 1.4, Boundary::Outflow);
    sedov_paint(&mut fine, r_dep);
    let up_fine = run_uniform(&mut fine, t);
    let mut amr = quadrant(n_fine / 4, ext, 8, 1.4, Boundary::Outflow);
    let cfg = AmrConfig {
        max_level: 2,
        interfaces: false,
        fields: vec![TagField::Density],
        lohner: Some((0.9, 0.8)),
        buffer: 1,
        regrid_interval: 2,
        regions: vec![RegionSpec {
            shape: RegionShape::Ball {
                center: vec![0.0, 0.0],
                radius: 2.0 * r_dep,
            },
            refine: true,
            level: 2,
        }],
        ..AmrConfig::default()
    };
    let up = run_adaptive(&mut amr, cfg, &|l| sedov_paint(l, r_dep), t);
    Comparison {
        l1: (radial_l1(&fine, &ex), radial_l1(&amr, &ex)),
        front: (front(&fine), front(&amr)),
        exact_front: r_exact,
        updates: (up_fine, up),
        dx_fine: ext / n_fine as f64,
    }
    .report_and_check("Sedov r–z");
}

/// Noh in r–z (as in hydro_2d.rs): unit density converging at unit speed, e = 1e-6, exact
/// inflow at the outer sides; the velocity −x̂/|x| at each cell centre is set directly.
fn noh_paint(lvl: &mut Level<2>) {
    let e0 = 1e-6;
    let exact = noh(Sym::Spherical, 5.0 / 3.0, 1.0, 1.0).unwrap();
    lvl.set_inflow_function(InflowFunction(Box::new(move |_, _, x: [f64; 2], t| {
        let r = x[0].hypot(x[1]);
        let s = exact.sample(r, t).unwrap();
        InflowState {
            material: 0,
            density: s.rho,
            energy: e0 * s.rho.powf(2.0 / 3.0),
            velocity: [s.u * x[0] / r, s.u * x[1] / r, 0.0],
        }
    })));
    lvl.paint(0, 1.0, e0, [0.0; 3], &|_, _| 1.0);
    let geom = lvl.geom;
    for b in lvl.blocks.iter_mut() {
        let n = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            let x = geom.cell_center(b.level, c);
            let r = x[0].hypot(x[1]);
            b.mom[i] = -b.mass[i] * x[0] / r;
            b.mom[n + i] = -b.mass[i] * x[1] / r;
        }
    }
}

// Spherical Noh (γ = 5/3, t = 1, exact front 1/3, post-shock density 64; Noh 1987) at 128²
// against 32² base cells plus two levels, blocks of 8², refined by the Löhner estimator on
// density (0.8 / 0.6).
// Measured: uniform L1 0.1246, front 0.3377; adaptive 0.1269 (1.018), front 0.3386; 14.9 % of
// the cell updates.
#[test]
fn noh_adaptive_matches_uniform_fine() {
    let (t, n_fine) = (1.0, 128i64);
    let exact = noh(Sym::Spherical, 5.0 / 3.0, 1.0, 1.0).unwrap();
    let r_exact = exact.shock_radius(t);
    let ex = |r: f64| exact.sample(r, t).unwrap().rho;
    let inflow = || {
        Boundary::Inflow(InflowState {
            material: 0,
            density: 1.0,
            energy: 1e-6,
            velocity: [0.0; 3],
        })
    };
    // The median of the 12 sector radii: the sectors next to the axis carry the r–z axis
    // artefact of spherical Noh (a jet or a dip of a few cells), whose extent changes with
    // details at the axis and would dominate a mean.
    let front = |l: &Level<2>| {
        let pre = (1.0 + t / r_exact).powi(2);
        let (mut radii, _) = sector_radii(
            l,
            0.5 * (pre + exact.post_shock_density()),
            r_exact,
            (0.4, 0.8),
        );
        radii.sort_by(f64::total_cmp);
        0.5 * (radii[5] + radii[6])
    };
    let mut fine = quadrant(n_fine, 1.0, 16, 5.0 / 3.0, inflow());
    noh_paint(&mut fine);
    let up_fine = run_uniform(&mut fine, t);
    let mut amr = quadrant(n_fine / 4, 1.0, 8, 5.0 / 3.0, inflow());
    let cfg = AmrConfig {
        max_level: 2,
        interfaces: false,
        lohner: Some((0.8, 0.6)),
        ..AmrConfig::default()
    };
    let up = run_adaptive(&mut amr, cfg, &noh_paint, t);
    Comparison {
        l1: (radial_l1(&fine, &ex), radial_l1(&amr, &ex)),
        front: (front(&fine), front(&amr)),
        exact_front: r_exact,
        updates: (up_fine, up),
        dx_fine: 1.0 / n_fine as f64,
    }
    .report_and_check("Noh r–z");
}
