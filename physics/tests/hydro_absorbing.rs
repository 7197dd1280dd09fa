//! The absorbing boundary (`Boundary::Absorbing`): the boundary faces solve the Riemann problem
//! against the far-field medium, so a flow into the side meets that medium's resistance — the
//! exact Riemann solution between the interior and the far field — and a weak wave leaves
//! with little reflection. Lines on [0, 1] m, the absorbing side at x = 1.

use crate::common::*;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::hydro::{
    Boundaries, Boundary, HydroConfig, InflowFunction, InflowState, Level, MaterialModel,
};

const GAMMA: f64 = 1.4;

fn e_of(rho: f64, p: f64) -> f64 {
    p / ((GAMMA - 1.0) * rho)
}

/// A line of `n` cells of `mat` on [0, 1] m, `lo` at x = 0 and absorbing at x = 1 into a far
/// field of the same material at rest at density `rho_far` and specific energy `e_far`.
fn line_into_far_field(
    n: i64,
    mat: MaterialModel,
    lo: Boundary,
    rho_far: f64,
    e_far: f64,
) -> Level<1> {
    let geom =
        Geometry::<1>::from_bounds(CoordSys::Cartesian, [0.0], [1.0], IntVect::new([n])).unwrap();
    let mut lvl = Level::new(
        geom,
        [32],
        vec![mat],
        Boundaries {
            lo: [lo],
            hi: [Boundary::Absorbing],
        },
        HydroConfig::default(),
        0,
    )
    .unwrap();
    let far = InflowState {
        material: 0,
        density: rho_far,
        energy: e_far,
        velocity: [0.0; 3],
    };
    lvl.set_far_field_function(InflowFunction(Box::new(move |_, _, _, _| far.clone())));
    lvl
}

/// Al-6061 (Mie–Grüneisen, U_s = c0 + s u_p with c0 = 5220 m/s, s = 1.37) moving at
/// u0 = 100 m/s into the side, against a far field of the same aluminium at rest: exactly as
/// two equal bodies colliding, the face moves at u* = u0/2 and a shock runs back into the
/// moving metal behind which p = p0 + ρ0 (c0 + s u*) u* = 0.7147 GPa and
/// ρ = ρ0 (c0 + s u*)/(c0 + (s − 1) u*). With an outflow side the metal would leave at 100 m/s
/// with no shock at all. The face Riemann solver (Dukowicz 1985) is exact for a linear U_s–u_p
/// Hugoniot, so the bars are the scheme's: the plateau between the shock and the side within
/// 0.1 % of u* and p*, and the mass out through the side within 0.2 % of ρ* u* t.
#[test]
fn flow_into_the_side_meets_the_far_field_as_two_equal_bodies_colliding() {
    let (n, t_end, u0) = (256, 5e-5, 100.0);
    let mat = library("al6061-mg", 1.37, false);
    let (rho0, e0) = (mat.eos.reference_density(), mat.eos.reference_energy());
    let p0 = mat.eos.pressure(rho0, e0);
    let (c0, s) = (5220.0, 1.37);
    // The same metal keeps flowing in at x = 0, so that only the side at x = 1 acts.
    let feed = Boundary::Inflow(InflowState {
        material: 0,
        density: rho0,
        energy: e0,
        velocity: [u0, 0.0, 0.0],
    });
    let mut lvl = line_into_far_field(n, mat, feed, rho0, e0);
    lvl.paint(0, rho0, e0, [u0, 0.0, 0.0], &|_, _| 1.0);
    run_to(&mut lvl, t_end);
    let us = 0.5 * u0;
    let ps = p0 + rho0 * (c0 + s * us) * us;
    let rhos = rho0 * (c0 + s * us) / (c0 + (s - 1.0) * us);
    // The shock runs into the metal at c0 + s u* relative to it: at u0 − (c0 + s u*) in the lab.
    let x_shock = 1.0 + (u0 - (c0 + s * us)) * t_end;
    let (mut worst_u, mut worst_p, mut cells) = (0.0f64, 0.0f64, 0);
    for c in profile(&lvl).iter().filter(|c| c.0 > x_shock + 0.03) {
        worst_u = worst_u.max((c.2 - us).abs() / us);
        worst_p = worst_p.max((c.3 - ps).abs() / (ps - p0));
        cells += 1;
    }
    println!(
        "u* {us} p* {ps:.6e} ρ* {rhos:.3}; shock at {x_shock:.4} m; {cells} plateau cells: \
         worst u {worst_u:.2e}, p {worst_p:.2e}"
    );
    assert!(cells > 30, "{cells}");
    assert!(worst_u <= 1e-3 && worst_p <= 1e-3, "{worst_u} {worst_p}");
    // The high side of axis 0 (the feed at x = 0 counts as an inflow on the low side).
    let out = lvl.budget.sides[1].mass[0];
    let expect = rhos * us * t_end;
    println!("mass out {out:.6e} kg/m², exact {expect:.6e}");
    assert!((out - expect).abs() <= 2e-3 * expect, "{out} {expect}");
}

/// A weak pressure pulse (1e-3 of the ambient, 0.1 m wide) runs out through the side into a
/// far field of the ambient state. After it has left, what the side reflected is what remains:
/// at most 0.1 % of the pulse's amplitude (a matched impedance reflects only at second order in
/// the amplitude and by the scheme's dissipation at the face).
#[test]
fn a_weak_pulse_leaves_through_the_side() {
    let n = 256;
    let (rho0, p0) = (1.0, 1.0);
    let c0 = (GAMMA * p0 / rho0).sqrt();
    let amp = 1e-3 * p0;
    let mut lvl = line_into_far_field(n, ideal_gas(GAMMA), Boundary::Outflow, rho0, e_of(rho0, p0));
    lvl.paint(0, rho0, e_of(rho0, p0), [0.0; 3], &|_, _| 1.0);
    // A right-running simple wave: δp = amp, δρ = δp / c², δu = δp / (ρ c), on [0.4, 0.5] m.
    let (drho, du) = (amp / (c0 * c0), amp / (rho0 * c0));
    lvl.paint(
        0,
        rho0 + drho,
        e_of(rho0 + drho, p0 + amp),
        [du, 0.0, 0.0],
        &|lo, hi| overlap(lo, hi, 0.4, 0.5),
    );
    // The pulse reaches x = 1 after 0.5 / c and has left by 0.6 / c; a reflection would be
    // back at x ≈ 0.8 by 0.8 / c.
    run_to(&mut lvl, 0.8 / c0);
    let worst = profile(&lvl)
        .iter()
        .map(|c| (c.3 - p0).abs())
        .fold(0.0f64, f64::max);
    println!(
        "largest |p − p0| after the pulse left: {:.3e} of the amplitude",
        worst / amp
    );
    assert!(worst <= 1e-3 * amp, "{}", worst / amp);
}
