//! β on constructed states (issue: diagnostics). A slab of dense "ejecta" gas rises at a uniform
//! v = 100 m/s through a light background fill moving with it, in an r–z column with the
//! pre-impact surface at z0 = 0.1 m, crosses the ejecta plane z0 + 0.05 m and leaves through the
//! top. Uniform velocity and pressure stay exact in this scheme (contacts advect without
//! disturbance), so every measure is known:
//!
//! - at every cycle, the momentum of the slab above the surface plus what the boundary budget
//!   counted leaving above it is the slab's M v: β by the boundary flux is 1 + M v / p_imp while
//!   the slab is partly in and partly out of the mesh;
//! - once the slab has left, all three definitions give 1 + M v / p_imp: the boundary flux by
//!   its outflow, the plane crossing by its upward crossings, and CTH's variant because the
//!   90th-percentile speed of the ejecta is v.
//!
//! Tolerance 1e-9 relative: the only departure from the exact values is the impulse of the
//! slab's own pressure (1e-3 Pa) on the top boundary while it crosses it, p A t ≈ 2e-10 of M v.
//! Measured: boundary flux 1.5 + 5.6e-11 (worst 3.8e-11 relative while the slab straddles the
//! top, 35 cycles), CTH variant 1.5 + 2.4e-14, plane crossing 1.5 exactly.

use crate::common::*;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::diag::BetaTally;
use didymos_physics::hydro::{Boundaries, Boundary, HydroConfig, InflowState, Level};

const V: f64 = 100.0;
const P: f64 = 1e-3;
const GAMMA: f64 = 1.4;
const RHO_SLAB: f64 = 1000.0;
const RHO_FILL: f64 = 1e-3;
const SURFACE: f64 = 0.1;
const PLANE: f64 = 0.15;

fn column() -> Level<2> {
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, 0.0],
        [0.1, 0.4],
        IntVect::new([16, 64]),
    )
    .unwrap();
    let slab = ideal_gas(GAMMA);
    let mut fill = ideal_gas(GAMMA);
    fill.background = true;
    let e_fill = P / ((GAMMA - 1.0) * RHO_FILL);
    Level::new(
        geom,
        [16, 16],
        vec![slab, fill],
        Boundaries {
            lo: [
                Boundary::Reflecting,
                Boundary::Inflow(InflowState {
                    material: 1,
                    density: RHO_FILL,
                    energy: e_fill,
                    velocity: [0.0, V, 0.0],
                }),
            ],
            hi: [Boundary::Reflecting, Boundary::Outflow],
        },
        HydroConfig::default(),
        0,
    )
    .unwrap()
}

#[test]
fn beta_of_a_rising_slab_is_exact_by_all_three_definitions() {
    let mut lvl = column();
    lvl.paint(
        1,
        RHO_FILL,
        P / ((GAMMA - 1.0) * RHO_FILL),
        [0.0, V, 0.0],
        &|_, _| 1.0,
    );
    // The slab: 0.105 m < z < 0.145 m, between the surface and the plane (cell faces every
    // 6.25 mm, so its ends sit inside cells: mixed cells at both ends).
    let slab = |lo: [f64; 3], hi: [f64; 3]| {
        ((hi[1].min(0.145) - lo[1].max(0.105)) / (hi[1] - lo[1])).clamp(0.0, 1.0)
    };
    lvl.paint(
        0,
        RHO_SLAB,
        P / ((GAMMA - 1.0) * RHO_SLAB),
        [0.0, V, 0.0],
        &slab,
    );
    let t0 = lvl.totals();
    let mv = t0.mass[0] * V;
    let p_imp = 2.0 * mv; // any impactor momentum: the exact β is 1.5
    let fill = [false, true];
    lvl.budget.set_plane(1, SURFACE, &fill);
    lvl.budget.set_crossing(1, PLANE);
    let mut tally = BetaTally::new(p_imp, SURFACE);
    let exact = 1.0 + mv / p_imp;
    lvl.fill_ghosts();
    let t_end = 3.5e-3; // the slab's top leaves at 2.55 ms, its bottom at 2.95 ms
    let mut worst_mid = 0.0f64;
    let mut straddled = 0;
    while lvl.time < t_end {
        lvl.advance(t_end).unwrap();
        let b = tally.record(&lvl, &lvl.budget);
        worst_mid = worst_mid.max((b.boundary_flux - exact).abs() / exact);
        if b.ejecta.mass > 0.0 && b.mass_out > 0.0 {
            straddled += 1;
        }
    }
    let b = tally.record(&lvl, &lvl.budget);
    println!(
        "β exact {exact}; boundary flux {:.15} (worst while crossing {worst_mid:.2e}, {straddled} \
         cycles straddling the top), CTH {:.15}, plane {:.15}; mass out {:.6e} of {:.6e}",
        b.boundary_flux, b.cth_v90, b.plane_crossing, b.mass_out, t0.mass[0]
    );
    assert!(
        straddled > 10,
        "the slab straddled the top in {straddled} cycles"
    );
    assert!(
        worst_mid < 1e-9,
        "boundary-flux β off by {worst_mid:e} while crossing"
    );
    assert!(
        b.ejecta.mass < 1e-12 * t0.mass[0],
        "slab left: {:e}",
        b.ejecta.mass
    );
    assert!((b.mass_out - t0.mass[0]).abs() < 1e-12 * t0.mass[0]);
    assert!((b.plane_mass - t0.mass[0]).abs() < 1e-12 * t0.mass[0]);
    for (name, beta) in [
        ("boundary flux", b.boundary_flux),
        ("CTH v90", b.cth_v90),
        ("plane crossing", b.plane_crossing),
    ] {
        assert!(
            (beta - exact).abs() < 1e-9 * exact,
            "{name}: {beta} vs {exact}"
        );
    }
}
