//! Two-dimensional verification: conservation on closed (periodic) domains and budgets with
//! outflow, determinism across thread counts, interface advection, and the Noh (cylindrical,
//! spherical) and Sedov (r–z) problems against their exact solutions.

use crate::common::*;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::exact::{noh, Geometry as Sym, Sedov};
use didymos_physics::hydro::{
    Boundaries, Boundary, HydroConfig, InflowFunction, InflowState, Level, Totals,
};

fn level2(
    coord: CoordSys,
    lo: [f64; 2],
    hi: [f64; 2],
    n: [i64; 2],
    mats: Vec<didymos_physics::hydro::MaterialModel>,
    bc: Boundaries<2>,
) -> Level<2> {
    let geom = Geometry::<2>::from_bounds(coord, lo, hi, IntVect::new(n)).unwrap();
    Level::new(geom, [16, 16], mats, bc, HydroConfig::default(), 0).unwrap()
}

/// A three-material periodic box: gas background, a dense stiffened-gas disk moving
/// diagonally, and a high-pressure gas disk that launches a shock through the others.
fn three_material_box(n: i64) -> Level<2> {
    let mats = vec![
        stiffened(4.4, 6e8, 1000.0),
        ideal_gas(1.4),
        ideal_gas(5.0 / 3.0),
    ];
    let mut lvl = level2(
        CoordSys::Cartesian,
        [0.0, 0.0],
        [1.0, 1.0],
        [n, n],
        mats,
        Boundaries::all(Boundary::Periodic),
    );
    lvl.paint(1, 1.0, 2.5e5, [0.0; 3], &|_, _| 1.0);
    lvl.paint(
        0,
        1000.0,
        (1e5 + 4.4 * 6e8) / (3.4 * 1000.0),
        [30.0, 20.0, 0.0],
        &disk([0.35, 0.4], 0.18),
    );
    lvl.paint(2, 5.0, 3.0e6, [0.0; 3], &disk([0.7, 0.65], 0.12));
    lvl
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

// Closed box (periodic), three materials, 1000 cycles: per-material mass, momentum
// and total energy conserved to 1e-12 relative (the scheme updates every conserved quantity by
// antisymmetric face fluxes; the bound leaves room for round-off accumulation only).
#[test]
fn closed_box_conserves_to_round_off() {
    let mut lvl = three_material_box(64);
    lvl.fill_ghosts();
    let t0 = lvl.totals();
    for _ in 0..1000 {
        lvl.advance(f64::INFINITY).unwrap();
    }
    let t1 = lvl.totals();
    let e_scale = t0.energy();
    let p_scale = t0.mass.iter().sum::<f64>() * 30.0;
    for m in 0..3 {
        let dm = rel(t1.mass[m], t0.mass[m], t0.mass[m]);
        println!("material {m}: mass {dm:.2e}");
        assert!(dm < 1e-12, "mass of material {m}: {dm:e}");
    }
    for d in 0..2 {
        let dp = rel(t1.momentum[d], t0.momentum[d], p_scale);
        assert!(dp < 1e-12, "momentum {d}: {dp:e}");
    }
    let de = rel(t1.energy(), t0.energy(), e_scale);
    println!("energy {de:.2e}; time {:.3e} s", lvl.time);
    assert!(de < 1e-12, "total energy: {de:e}");
}

fn budget_closes(before: &Totals, after: &Totals, lvl: &Level<2>) -> (f64, f64) {
    lvl.closure_errors(before, after)
}

// With outflow on every side, a blast that pushes material out of the box: initial totals =
// current totals + what the boundary budget counted as leaving, to 1e-12 relative.
#[test]
fn outflow_budget_closes() {
    let mats = vec![ideal_gas(1.4), ideal_gas(5.0 / 3.0)];
    let mut lvl = level2(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [1.0, 1.0],
        [32, 32],
        mats,
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Outflow],
            hi: [Boundary::Outflow, Boundary::Outflow],
        },
    );
    lvl.paint(0, 1.0, 2.5, [0.0; 3], &|_, _| 1.0);
    lvl.paint(1, 2.0, 50.0, [0.0, 3.0, 0.0], &disk([0.0, 0.5], 0.3));
    lvl.fill_ghosts();
    let before = lvl.totals();
    let t_end = 0.25;
    while lvl.time < t_end {
        lvl.advance(t_end).unwrap();
    }
    let after = lvl.totals();
    let (dm, de) = budget_closes(&before, &after, &lvl);
    let left: f64 = lvl.budget.mass.iter().sum();
    println!(
        "mass left {:.3}% of initial; closure mass {dm:.2e} energy {de:.2e}",
        100.0 * left / before.mass.iter().sum::<f64>()
    );
    assert!(
        left > 0.01 * before.mass.iter().sum::<f64>(),
        "material must leave"
    );
    assert!(
        dm < 1e-12 && de < 1e-12,
        "budget closure mass {dm:e} energy {de:e}"
    );
}

// Results are bitwise identical with 1 and 2 threads.
#[test]
fn bitwise_identical_across_thread_counts() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut lvl = three_material_box(64);
            lvl.fill_ghosts();
            for _ in 0..50 {
                lvl.advance(f64::INFINITY).unwrap();
            }
            let mut bits = Vec::new();
            for b in &lvl.blocks {
                bits.extend(
                    b.mass
                        .iter()
                        .chain(&b.ie)
                        .chain(&b.vol)
                        .chain(&b.mom)
                        .map(|v| v.to_bits()),
                );
            }
            (bits, lvl.time.to_bits())
        })
    };
    assert!(run(1) == run(2), "1 and 2 threads differ");
}

// A dense disk translated diagonally through a periodic box at uniform pressure for one
// period: per-material volume conserved to 1e-12 relative, pressure and velocity stay
// uniform, and the shape error (L1 of the volume fraction against the exact disk, relative to
// the disk area) is bounded by 0.15 at 16 cells per radius — the measured figure with Youngs
// PLIC in split sweeps is printed.
#[test]
fn interface_advection_diagonal() {
    let mats = vec![stiffened(4.4, 6e8, 1000.0), ideal_gas(1.4)];
    let n = 64;
    let mut lvl = level2(
        CoordSys::Cartesian,
        [0.0, 0.0],
        [1.0, 1.0],
        [n, n],
        mats,
        Boundaries::all(Boundary::Periodic),
    );
    let p0 = 1.0e5;
    let u = [100.0, 100.0, 0.0];
    lvl.paint(1, 1.0, p0 / (0.4 * 1.0), u, &|_, _| 1.0);
    let e_water = (p0 + 4.4 * 6e8) / (3.4 * 1000.0);
    let shape = disk([0.5, 0.5], 0.25);
    lvl.paint(0, 1000.0, e_water, u, &shape);
    lvl.fill_ghosts();
    let t0 = lvl.totals();
    let t_end = 1.0 / 100.0; // one period
    while lvl.time < t_end {
        lvl.advance(t_end).unwrap();
    }
    let t1 = lvl.totals();
    for m in 0..2 {
        let dv = rel(t1.volume[m], t0.volume[m], t0.volume[m]);
        assert!(dv < 1e-12, "volume of material {m}: {dv:e}");
    }
    let dx = 1.0 / n as f64;
    let (mut err, mut dpu) = (0.0, 0.0f64);
    for b in &lvl.blocks {
        let nc = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            let ctr = lvl.geom.cell_center(0, c);
            let lo = [ctr[0] - 0.5 * dx, ctr[1] - 0.5 * dx, 0.0];
            let hi = [ctr[0] + 0.5 * dx, ctr[1] + 0.5 * dx, 0.0];
            let f = b.vol[i] / (b.vol[i] + b.vol[nc + i]);
            err += (f - shape(lo, hi)).abs() * dx * dx;
            let (_, ux, p) = cell_state(&lvl, b, i);
            dpu = dpu.max((p - p0).abs() / p0).max((ux - 100.0).abs() / 100.0);
        }
    }
    let rel_shape = err / (std::f64::consts::PI * 0.25 * 0.25);
    println!("shape error {rel_shape:.4}; max |Δp|/p, |Δu|/u = {dpu:.2e}");
    assert!(rel_shape < 0.15, "shape error {rel_shape}");
    assert!(dpu < 1e-6, "uniform p and u disturbed: {dpu:e}");
}

/// Noh set-up: unit density, inward unit speed toward the origin, p ≈ 0 (e = 1e-6), on the
/// quadrant [0, 1]² with reflecting symmetry planes at the low sides. The high sides are
/// inflow boundaries holding the exact solution: by t = 1 all the gas ahead of the shock has
/// entered through them (it started beyond r = 1), so a zero-gradient edge would replace the
/// converging inflow, ρ0 (1 + u0 t/r)^(d−1), by whatever its edge cells held, and the
/// corner beyond r = 1 would feed gas that was never part of the problem.
fn noh_level(coord: CoordSys, sym: Sym, n: i64) -> Level<2> {
    let e0 = 1e-6;
    let inflow = Boundary::Inflow(InflowState {
        material: 0,
        density: 1.0,
        energy: e0,
        velocity: [0.0; 3],
    });
    let mut lvl = level2(
        coord,
        [0.0, 0.0],
        [1.0, 1.0],
        [n, n],
        vec![ideal_gas(5.0 / 3.0)],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Reflecting],
            hi: [inflow.clone(), inflow],
        },
    );
    let exact = noh(sym, 5.0 / 3.0, 1.0, 1.0).unwrap();
    lvl.set_inflow_function(InflowFunction(Box::new(move |_, _, x: [f64; 2], t| {
        let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
        // Beyond r = 1 the gas is always ahead of the shock: cold, compressed ballistically
        // (the small initial energy along its adiabat, e ∝ ρ^(γ−1)).
        let s = exact.sample(r, t).unwrap();
        InflowState {
            material: 0,
            density: s.rho,
            energy: e0 * s.rho.powf(2.0 / 3.0),
            velocity: [s.u * x[0] / r, s.u * x[1] / r, 0.0],
        }
    })));
    // Velocity −x̂/|x| varies per cell: paint cell by cell with the cell-centre direction.
    let dx = 1.0 / n as f64;
    for j in 0..n {
        for i in 0..n {
            let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            let r = (x * x + y * y).sqrt();
            let (x0, y0) = (i as f64 * dx, j as f64 * dx);
            lvl.paint(0, 1.0, e0, [-x / r, -y / r, 0.0], &move |lo, _| {
                if (lo[0] - x0).abs() < 0.25 * dx && (lo[1] - y0).abs() < 0.25 * dx {
                    1.0
                } else {
                    0.0
                }
            });
        }
    }
    lvl
}

// Noh (1987), γ = 5/3, t = 1.0: cylindrical (2-D planar quadrant) post-shock density 16 and
// spherical (r–z quadrant) 64 within 5 % in the band 0.4–0.8 r_s, away from the wall-heating
// zone at the origin; shock radius u0 (γ − 1)/2 · t = 1/3 within 2 % (the sector mean of the
// front located at the density midway between the exact pre- and post-shock states). Exact
// inflow at the outer edges (see `noh_level`); mass entering through them is counted by the
// boundary budget, which closes to 1e-12 relative.
//
// Measured at N = 160: cylindrical shock 0.3365 (+0.95 %), density 15.79 (−1.3 %), sector
// radii 0.3355–0.3382; spherical shock 0.3383 (+1.49 %), density 62.32 (−2.6 %), sector radii
// 0.3362–0.3475 (the sector next to the r–z axis runs ahead: the axis jet of r–z Noh runs).
// Both errors fall at first order (N = 128: +1.19 %/−1.5 % and +1.73 %/−3.4 %; N = 192:
// +0.86 %/−1.1 % and +1.22 %/−2.2 %): the shocked gas carries the excess entropy of the
// start-up at the origin (wall heating), expands slightly and pushes the front out, where the
// converging pre-shock density is lower.
#[test]
fn noh_cylindrical_and_spherical() {
    for (coord, sym) in [
        (CoordSys::Cartesian, Sym::Cylindrical),
        (CoordSys::Axisymmetric, Sym::Spherical),
    ] {
        let mut lvl = noh_level(coord, sym, 160);
        lvl.fill_ghosts();
        let before = lvl.totals();
        let t = 1.0;
        run_to(&mut lvl, t);
        let exact = noh(sym, 5.0 / 3.0, 1.0, 1.0).unwrap();
        let r_exact = exact.shock_radius(t);
        // Threshold midway between the exact pre-shock density at the front, ρ0(1 + u0 t/R)^(d−1),
        // and the post-shock density.
        let d = if sym == Sym::Spherical { 3 } else { 2 };
        let pre = (1.0 + t / r_exact).powi(d - 1);
        let mid = 0.5 * (pre + exact.post_shock_density());
        let (radii, rho) = sector_radii(&lvl, mid, r_exact, (0.4, 0.8));
        let r_num = radii.iter().sum::<f64>() / radii.len() as f64;
        let (r_min, r_max) = radii
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
        let after = lvl.totals();
        let dm = rel(
            after.mass[0] + lvl.budget.mass[0],
            before.mass[0],
            after.mass[0],
        );
        println!(
            "{sym:?}: shock {r_num:.4} (exact {r_exact:.4}; sectors {r_min:.4}..{r_max:.4}), \
             post-shock density {rho:.2} (exact {}); mass closure {dm:.1e}",
            exact.post_shock_density()
        );
        assert!(
            (rho - exact.post_shock_density()).abs() / exact.post_shock_density() < 0.05,
            "{sym:?} density {rho}"
        );
        assert!(
            (r_num - r_exact).abs() / r_exact < 0.02,
            "{sym:?} shock radius {r_num}"
        );
        assert!(dm < 1e-12, "{sym:?} mass budget {dm:e}");
    }
}

/// r-weighted centroid of the radial interval [a, b], m.
fn centroid_r(a: f64, b: f64) -> f64 {
    2.0 / 3.0 * (a * a + a * b + b * b) / (a + b)
}

// Cold gas converging on the r–z axis with u_r = −a r, uniform in z (a = 1 s⁻¹, ρ0 = 1):
// every parcel keeps its speed, so ρ = ρ0/(1 − a t)² stays uniform and u_r = −a r/(1 − a t)
// (exact; the outer edge holds this state). At t = 0.5 (ρ = 4) with 64 cells across r:
// density within 2 % and the cell velocity (the mass average, −a r̄/(1 − a t) at the
// r-weighted centroid r̄) within 1.5 % in every cell. Measured: density 1.02 % and velocity
// 0.8 % off in the cell on the axis, below 0.5 % elsewhere. This checks the r–z
// reconstruction, which places cell averages at the r-weighted centroids (2/3 of the width
// in the axis cell); placed mid-cell, the axis cell ends 15 % too dense.
#[test]
fn rz_homologous_compression_at_the_axis() {
    let (n, a, t_end) = (64i64, 1.0, 0.5);
    let e0 = 1e-6;
    let inflow = Boundary::Inflow(InflowState {
        material: 0,
        density: 1.0,
        energy: e0,
        velocity: [0.0; 3],
    });
    let mut lvl = level2(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [1.0, 0.25],
        [n, n / 4],
        vec![ideal_gas(5.0 / 3.0)],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Periodic],
            hi: [inflow, Boundary::Periodic],
        },
    );
    lvl.set_inflow_function(InflowFunction(Box::new(move |_, _, x: [f64; 2], t| {
        let f = 1.0 - a * t;
        InflowState {
            material: 0,
            density: 1.0 / (f * f),
            // Adiabatic compression of the small initial energy, e ∝ ρ^(γ−1).
            energy: e0 * f.powf(-4.0 / 3.0),
            velocity: [-a * x[0] / f, 0.0, 0.0],
        }
    })));
    let dx = 1.0 / n as f64;
    for i in 0..n {
        let (lo, hi) = (i as f64 * dx, (i + 1) as f64 * dx);
        let u = -a * centroid_r(lo, hi);
        lvl.paint(0, 1.0, e0, [u, 0.0, 0.0], &move |l, _| {
            if (l[0] - lo).abs() < 0.25 * dx {
                1.0
            } else {
                0.0
            }
        });
    }
    run_to(&mut lvl, t_end);
    let f = 1.0 - a * t_end;
    let (mut drho, mut du) = (0.0f64, 0.0f64);
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let (rho, u, _) = cell_state(&lvl, b, b.index(c));
            let (lo, hi) = (c.0[0] as f64 * dx, (c.0[0] + 1) as f64 * dx);
            let u_exact = -a * centroid_r(lo, hi) / f;
            drho = drho.max((rho * f * f - 1.0).abs());
            du = du.max((u - u_exact).abs() / u_exact.abs());
        }
    }
    println!("homologous r–z compression: max density error {drho:.3e}, velocity {du:.3e}");
    assert!(drho < 0.02, "density error {drho:e}");
    assert!(du < 0.015, "velocity error {du:e}");
}

// Sedov point blast in r–z (γ = 1.4, ρ0 = 1): shock radius within 2 % of
// R = (E t²/(α ρ0))^(1/5), α = 0.851072 (Kamm & Timmes 2007; here from the exact module).
// The blast energy is deposited in the cells within 3.5 cells of the origin; the domain is the
// quadrant r, z ≥ 0 with a reflecting z = 0 plane, so it holds E/(4π) per radian... of the full
// sphere: E_domain (per radian) = E / (4π).
#[test]
fn sedov_rz_shock_radius() {
    let n = 96;
    let mut lvl = level2(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [1.2, 1.2],
        [n, n],
        vec![ideal_gas(1.4)],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Reflecting],
            hi: [Boundary::Outflow, Boundary::Outflow],
        },
    );
    lvl.paint(0, 1.0, 1e-8, [0.0; 3], &|_, _| 1.0);
    let e_total = 1.0;
    let dx = 1.2 / n as f64;
    let r_dep = 3.5 * dx;
    // Volume per radian of the deposition region: cells whose centre lies within r_dep.
    let mut v_dep = 0.0;
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let x = lvl.geom.cell_center(0, c);
            if (x[0] * x[0] + x[1] * x[1]).sqrt() < r_dep {
                v_dep += lvl.geom.cell_volume(0, c);
            }
        }
    }
    let e_per_radian = e_total / (4.0 * std::f64::consts::PI);
    let e_spec = e_per_radian / v_dep; // J per kg at ρ = 1
    lvl.paint(0, 1.0, e_spec, [0.0; 3], &|lo, hi| {
        let (x, y) = (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
        if (x * x + y * y).sqrt() < r_dep {
            1.0
        } else {
            0.0
        }
    });
    let t = 1.0;
    run_to(&mut lvl, t);
    let exact = Sedov::new(Sym::Spherical, 1.4, 1.0, e_total).unwrap();
    let r_exact = exact.shock_radius(t);
    // Threshold midway between the ambient density 1 and the scheme's peak behind the front.
    let peak = lvl
        .blocks
        .iter()
        .flat_map(|b| b.interior.cells().map(move |c| (b, b.index(c))))
        .map(|(b, i)| cell_state(&lvl, b, i).0)
        .fold(0.0f64, f64::max);
    let (r_num, _) = shock_radius(&lvl, 0.5 * (1.0 + peak), r_exact, (0.5, 1.0));
    println!("Sedov: shock {r_num:.4}, exact {r_exact:.4}");
    assert!(
        (r_num - r_exact).abs() / r_exact < 0.02,
        "shock radius {r_num} vs {r_exact}"
    );
}
