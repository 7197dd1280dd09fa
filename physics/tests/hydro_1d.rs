//! One-dimensional verification of the Lagrange + remap scheme against exact solutions:
//! Sod, two-material shock tubes (ideal gases; water–air with stiffened gas), and the Al-6061
//! planar impact at 5 km/s (Mie–Grüneisen) with release at a free surface.

use crate::common::*;
use didymos_physics::eos::Eos;
use didymos_physics::exact::{GasState, RiemannProblem};
use didymos_physics::hydro::{Level, MaterialModel};

fn e_of(s: &GasState) -> f64 {
    (s.p + s.gamma * s.p_inf) / ((s.gamma - 1.0) * s.rho)
}

/// Sets up a two-state tube with material 0 left of x0 and material 1 right of it.
fn tube(lvl: &mut Level<1>, l: &GasState, r: &GasState, x0: f64, m_left: usize, m_right: usize) {
    let (el, er) = (e_of(l), e_of(r));
    lvl.paint(m_left, l.rho, el, [l.u, 0.0, 0.0], &|lo, hi| {
        overlap(lo, hi, f64::NEG_INFINITY, x0)
    });
    lvl.paint(m_right, r.rho, er, [r.u, 0.0, 0.0], &|lo, hi| {
        overlap(lo, hi, x0, f64::INFINITY)
    });
}

fn sod_l1(n: i64) -> f64 {
    let (l, r) = (
        GasState::ideal(1.0, 0.0, 1.0, 1.4),
        GasState::ideal(0.125, 0.0, 0.1, 1.4),
    );
    let mut lvl = line(vec![ideal_gas(1.4)], 0.0, 1.0, n);
    tube(&mut lvl, &l, &r, 0.5, 0, 0);
    run_to(&mut lvl, 0.2);
    let exact = RiemannProblem::new(l, r, 0.5)
        .solve()
        .unwrap()
        .sample_cells(0.0, 1.0, n as usize, 0.2)
        .unwrap();
    profile(&lvl)
        .iter()
        .zip(&exact)
        .map(|(c, e)| (c.1 - e.fluid.rho).abs())
        .sum::<f64>()
        / n as f64
}

// Sod (γ = 1.4, t = 0.2): L1(ρ) ≤ 2.5e-3 at N = 256 — a second-order anchor code (Athena++,
// PLM + HLLC) measured 2.1e-3 on this machine class — and observed order ≥ 0.8 over
// N = 64…512 (first order is the expected asymptotic rate with discontinuities; the anchor
// measured 0.85).
#[test]
fn sod_error_and_observed_order() {
    let e: Vec<f64> = [64, 128, 256, 512].iter().map(|&n| sod_l1(n)).collect();
    println!("Sod L1(rho): {e:?}");
    assert!(e[2] <= 2.5e-3, "L1 at N = 256: {}", e[2]);
    let order = (e[0] / e[3]).ln() / 8f64.ln();
    assert!(order >= 0.8, "observed order {order}");
}

/// Runs a two-material tube and checks the interface position (within one cell of the exact
/// contact) and the absence of oscillations at the interface (p and u within 1 % of the jump
/// across the contact region's star values).
fn two_material(
    mats: Vec<MaterialModel>,
    l: GasState,
    r: GasState,
    x0: f64,
    t_end: f64,
    n: i64,
) -> (f64, f64, f64) {
    let mut lvl = line(mats, 0.0, 1.0, n);
    tube(&mut lvl, &l, &r, x0, 0, 1);
    run_to(&mut lvl, t_end);
    let sol = RiemannProblem::new(l, r, x0).solve().unwrap();
    let xc_exact = sol.contact_position(t_end);
    let prof = profile(&lvl);
    // Interface position: total volume of the left material (it fills [0, x_c]).
    let dx = 1.0 / n as f64;
    let xc: f64 = prof.iter().map(|c| c.4 * dx).sum();
    let (ps, us) = (sol.star().p, sol.star().u);
    let (mut dp, mut du) = (0.0f64, 0.0f64);
    for c in prof.iter().filter(|c| (c.0 - xc_exact).abs() < 5.0 * dx) {
        dp = dp.max((c.3 - ps).abs());
        du = du.max((c.2 - us).abs());
    }
    let jump_p = (l.p - r.p).abs();
    let jump_u = us.abs().max(1e-300);
    println!(
        "interface {xc:.6} exact {xc_exact:.6} dx {dx:.6}; max|p-p*|/Δp {:.3e}; max|u-u*|/u* {:.3e}",
        dp / jump_p,
        du / jump_u
    );
    ((xc - xc_exact).abs() / dx, dp / jump_p, du / jump_u)
}

// Ideal gases γ = 1.4 | 1.67 (Sod states): exact contact from the exact Riemann solver
// (Toro 2009 ch. 4, stiffened-gas form).
#[test]
fn two_ideal_gases() {
    let (cells, dp, du) = two_material(
        vec![ideal_gas(1.4), ideal_gas(5.0 / 3.0)],
        GasState::ideal(1.0, 0.0, 1.0, 1.4),
        GasState::ideal(0.125, 0.0, 0.1, 5.0 / 3.0),
        0.5,
        0.2,
        256,
    );
    assert!(cells <= 1.0, "interface {cells} cells from exact");
    assert!(dp <= 0.01 && du <= 0.01, "oscillation dp {dp} du {du}");
}

// Water–air (Saurel & Abgrall 1999): water γ = 4.4, p∞ = 6e8 Pa, ρ = 1000 kg/m³, p = 1e9 Pa |
// air γ = 1.4, ρ = 1 kg/m³, p = 1e5 Pa (density ratio 1000, pressure ratio 1e4), x0 = 0.7 m,
// t = 229 µs.
#[test]
fn water_air() {
    let (cells, dp, du) = two_material(
        vec![stiffened(4.4, 6e8, 1000.0), stiffened(1.4, 0.0, 1.0)],
        GasState::stiffened(1000.0, 0.0, 1e9, 4.4, 6e8),
        GasState::stiffened(1.0, 0.0, 1e5, 1.4, 0.0),
        0.7,
        229e-6,
        256,
    );
    assert!(cells <= 1.0, "interface {cells} cells from exact");
    assert!(dp <= 0.01 && du <= 0.01, "oscillation dp {dp} du {du}");
}

/// Release isentrope of `eos` from the Hugoniot state (ρ_H, e_H) down to p = 0: the
/// Riemann invariant gives the free-surface velocity u_fs = u_p + ∫ c/ρ dρ (RK4 in ρ).
fn free_surface_velocity(eos: &dyn Eos, up: f64, rho_h: f64, e_h: f64) -> f64 {
    let (mut rho, mut e, mut u) = (rho_h, e_h, up);
    let h = -rho_h * 1e-5;
    let f = |r: f64, e: f64| {
        let pt = eos.evaluate(r, e);
        (pt.p / (r * r), pt.c2.max(0.0).sqrt() / r)
    };
    while eos.pressure(rho, e) > 0.0 {
        let (k1e, k1u) = f(rho, e);
        let (k2e, k2u) = f(rho + 0.5 * h, e + 0.5 * h * k1e);
        let (k3e, k3u) = f(rho + 0.5 * h, e + 0.5 * h * k2e);
        let (k4e, k4u) = f(rho + h, e + h * k3e);
        e += h / 6.0 * (k1e + 2.0 * k2e + 2.0 * k3e + k4e);
        u -= h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
        rho += h;
    }
    u
}

// Al-6061 on Al-6061 at 5 km/s (Mie–Grüneisen, Stickle et al. 2020 Table 2): plateau 58.4 GPa
// ± 2 % and U_s = c0 + s u_p = 8.645 km/s ± 1 % (Rankine–Hugoniot, linear Us–up); the target's
// free surface, released into the 100 µbar background gas, moves at the velocity given by the
// release isentrope (computed above from the same EOS) within 3 %.
#[test]
fn al_al_planar_impact() {
    let mats = vec![
        library("al6061-mg", 1.37, false),
        library("al6061-mg", 1.37, false),
        library("background-gas", 4.0 / 3.0, true),
    ];
    let gas = didymos_physics::materials::lookup("background-gas")
        .unwrap()
        .eos
        .build()
        .unwrap();
    let n = 640;
    let mut lvl = line(mats, 0.0, 0.032, n);
    lvl.paint(
        2,
        gas.reference_density(),
        gas.reference_energy(),
        [0.0; 3],
        &|_, _| 1.0,
    );
    // Projectile [2, 10) mm at +5 km/s; target [10, 15) mm at rest; impact at t = 0.
    lvl.paint(0, 2703.0, 0.0, [5000.0, 0.0, 0.0], &|lo, hi| {
        overlap(lo, hi, 0.002, 0.010)
    });
    lvl.paint(1, 2703.0, 0.0, [0.0; 3], &|lo, hi| {
        overlap(lo, hi, 0.010, 0.015)
    });
    let shock_front = |lvl: &Level<1>| -> f64 {
        // Rightmost position where p crosses half the plateau.
        let prof = profile(lvl);
        let half = 0.5 * 58.4e9;
        let mut x = 0.0;
        for w in prof.windows(2) {
            if w[0].3 >= half && w[1].3 < half {
                x = w[0].0 + (w[0].3 - half) / (w[0].3 - w[1].3) * (w[1].0 - w[0].0);
            }
        }
        x
    };
    run_to(&mut lvl, 0.2e-6);
    let x1 = shock_front(&lvl);
    let plateau: Vec<f64> = profile(&lvl)
        .iter()
        .filter(|c| (c.0 - 0.0105).abs() < 0.0003)
        .map(|c| c.3)
        .collect();
    run_to(&mut lvl, 0.5e-6);
    let x2 = shock_front(&lvl);
    let us = (x2 - x1) / 0.3e-6;
    let p_mean = plateau.iter().sum::<f64>() / plateau.len() as f64;
    println!("plateau {:.3} GPa, shock speed {us:.1} m/s", p_mean / 1e9);
    assert!((p_mean - 58.4e9).abs() / 58.4e9 < 0.02, "plateau {p_mean}");
    assert!((us - 8645.0).abs() / 8645.0 < 0.01, "U_s {us}");
    // Free surface: the shock reaches the rear face (15 mm) at 0.578 µs.
    run_to(&mut lvl, 0.9e-6);
    let u_fs = profile(&lvl)
        .iter()
        .filter(|c| c.4 < 0.5 && c.1 > 1000.0)
        .map(|c| c.2)
        .fold(0.0f64, f64::max);
    let al = didymos_physics::materials::lookup("al6061-mg")
        .unwrap()
        .eos
        .build()
        .unwrap();
    // Hugoniot state at u_p = 2.5 km/s: ρ = ρ0 U_s/(U_s − u_p), e = u_p²/2.
    let rho_h = 2703.0 * 8645.0 / (8645.0 - 2500.0);
    let expected = free_surface_velocity(al.as_ref(), 2500.0, rho_h, 0.5 * 2500.0 * 2500.0);
    println!("free surface {u_fs:.1} m/s, release isentrope {expected:.1} m/s");
    assert!(
        (u_fs - expected).abs() / expected < 0.03,
        "u_fs {u_fs} vs {expected}"
    );
}
