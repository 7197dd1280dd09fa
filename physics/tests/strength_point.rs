//! Material-point tests of the strength update: one material, a prescribed velocity gradient,
//! the constitutive update only (no hydro). Each test names its exact solution and tolerance.

use didymos_physics::strength::{
    deviatoric_work, elastic_energy_density, radial_return, update_deviator, Deviator,
    MaterialPoint, MeltSpec, ShearModulus, SimonMelt, StrengthModel, StrengthSpec, SymTensor,
    VelocityGradient, VonMises, VonMisesParams, YieldConvention,
};

/// Al-like constants: G = 26 GPa, K = 73.65 GPa, Y = 0.29 GPa (equivalent convention).
const G: f64 = 26.0e9;
const K: f64 = 73.65e9;
const Y: f64 = 0.29e9;

fn point() -> MaterialPoint {
    MaterialPoint::new(2703.0, 0.0, 300.0, 0.0, K)
}

fn von_mises(y: f64) -> Box<dyn StrengthModel> {
    StrengthSpec::VonMises(VonMisesParams {
        yield_stress: y,
        poisson_ratio: None,
        shear_modulus: Some(G),
        yield_convention: YieldConvention::Equivalent,
        melt: None,
        tensile_strength: None,
    })
    .build()
    .expect("valid von Mises parameters")
}

/// Largest component difference between two tensors.
fn max_diff(a: &SymTensor, b: &SymTensor) -> f64 {
    let d = *a - *b;
    [d.xx, d.yy, d.zz, d.xy, d.yz, d.zx]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Simple shear v_x = γ̇ y to shear strain γ in `n` equal steps, elastic; returns the largest
/// component error against the Jaumann solution, relative to G, and the final deviator.
fn simple_shear(gamma: f64, n: usize) -> (f64, Deviator) {
    let model = von_mises(1e30);
    let rate = 1.0e5;
    let dt = gamma / rate / n as f64;
    let l = VelocityGradient::plane(0.0, rate, 0.0, 0.0);
    let mut s = Deviator::ZERO;
    for _ in 0..n {
        update_deviator(&*model, &point(), &mut [], &l, dt, &mut s);
    }
    let c = G * (1.0 - gamma.cos());
    let exact = SymTensor::new(c, -c, 0.0, G * gamma.sin(), 0.0, 0.0);
    (max_diff(&s, &exact) / G, s)
}

// Simple shear, elastic: the Jaumann-rate hypoelastic solution (Dienes 1979, Acta Mech. 32,
// 217) is s_xx = −s_yy = G(1 − cos γ), s_xy = G sin γ, s_zz = 0. Step Δγ = γ̇Δt = 1e-3
// (2000 steps to γ = 2); tolerance 1e-6 G on every component (measured 1.3e-7 G at γ = 2).
// The scheme is second order: halving Δγ divides the error by 4 (observed order within
// 2 ± 0.05).
#[test]
fn simple_shear_matches_jaumann_solution() {
    for (gamma, n) in [(0.5, 500), (1.0, 1000), (2.0, 2000)] {
        let (err, s) = simple_shear(gamma, n);
        assert!(err < 1e-6, "γ = {gamma}: error {err:e} G");
        assert!(s.xx > 0.0, "rotation sign: s_xx must be +G(1 − cos γ)");
    }
    let (e1, _) = simple_shear(2.0, 500);
    let (e2, _) = simple_shear(2.0, 1000);
    let order = (e1 / e2).log2();
    assert!((order - 2.0).abs() < 0.05, "observed order {order}");
}

fn rodrigues(w: &[[f64; 3]; 3], omega: f64, theta: f64) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let k2: f64 = (0..3).map(|m| w[i][m] * w[m][j]).sum::<f64>() / (omega * omega);
            let id = if i == j { 1.0 } else { 0.0 };
            r[i][j] = id + theta.sin() * w[i][j] / omega + (1.0 - theta.cos()) * k2;
        }
    }
    r
}

// Rigid rotation: L skew only (D = 0). The Hughes–Winget step is an exact rotation by
// 2 atan(|ω|Δt/2) about the spin axis, so after N steps s = R s0 Rᵀ with the composed angle
// (Rodrigues formula, computed independently here), and J2, J3 and the principal values are
// unchanged. 10⁴ steps of |ω|Δt = 0.01 (about 16 turns); tolerance 1e-10 relative (round-off).
#[test]
fn rigid_rotation_preserves_invariants() {
    let model = von_mises(1e30);
    let s0 = SymTensor::new(120e6, -70e6, 0.0, 35e6, -20e6, 55e6).deviatoric();
    let w = [
        [0.0, 300.0, -200.0],
        [-300.0, 0.0, 600.0],
        [200.0, -600.0, 0.0],
    ];
    let omega = (300.0f64 * 300.0 + 600.0 * 600.0 + 200.0 * 200.0).sqrt();
    let dt = 0.01 / omega;
    let n = 10_000;
    let l = VelocityGradient::new(w);
    let mut s = s0;
    for _ in 0..n {
        let out = update_deviator(&*model, &point(), &mut [], &l, dt, &mut s);
        assert!(!out.yielded);
    }
    let scale = s0.equivalent();
    assert!((s.j2() - s0.j2()).abs() < 1e-10 * s0.j2(), "J2");
    assert!((s.j3() - s0.j3()).abs() < 1e-10 * scale.powi(3), "J3");
    for (a, b) in s.eigenvalues().iter().zip(s0.eigenvalues()) {
        assert!((a - b).abs() < 1e-10 * scale, "eigenvalue {a} vs {b}");
    }
    let [i1, i2, i3] = s.invariants();
    let [j1, j2, j3] = s0.invariants();
    assert!(i1.abs() < 1e-10 * scale);
    assert!((i2 - j2).abs() < 1e-10 * scale * scale);
    assert!((i3 - j3).abs() < 1e-10 * scale.powi(3));
    assert!(j1.abs() < 1e-10 * scale);

    let theta = n as f64 * 2.0 * (0.5 * omega * dt).atan();
    let want = s0.rotated(&rodrigues(&w, omega, theta));
    assert!(max_diff(&s, &want) < 1e-10 * scale, "rotation");
}

// Uniaxial strain along x (D = diag(ε̇, 0, 0)), von Mises, compression then reverse loading.
// Exact solution (Wilkins 1964; elastic–perfectly plastic): elastic σ_xx − σ_yy = 2Gε up to
// |ε| = ε_HEL = Y/(2G); then the plateau s_xx = −⅔Y, s_yy = s_zz = ⅓Y (σ_xx − σ_yy = −Y) with
// √(3J2) = Y, and ε̄_p = ⅔|ε| − Y/(3G); on reversal the material is elastic for a strain change
// Y/G (stress-difference change 2Y) and then yields in tension. The yield points fall on step
// boundaries, so the discrete solution is exact up to round-off: tolerances 1e-12 relative.
#[test]
fn uniaxial_strain_past_yield_and_reverse() {
    let model = von_mises(Y);
    let eps_hel = Y / (2.0 * G);
    let rate: f64 = -1.0e4;
    let per_hel = 50;
    let dt = eps_hel / rate.abs() / per_hel as f64;
    let load = VelocityGradient::uniaxial(rate);
    let mut s = Deviator::ZERO;
    let mut eps_p = 0.0;
    for step in 1..=3 * per_hel {
        let out = update_deviator(&*model, &point(), &mut [], &load, dt, &mut s);
        eps_p += out.plastic_strain_increment;
        let eps = rate * dt * step as f64;
        assert!(s.trace().abs() < 1e-12 * Y, "traceless");
        if step <= per_hel {
            assert!(
                ((s.xx - s.yy) - 2.0 * G * eps).abs() < 1e-12 * Y,
                "elastic slope"
            );
            assert!((s.zz - s.yy).abs() < 1e-12 * Y, "out-of-plane s_zz = s_yy");
        } else {
            assert!(out.yielded);
            assert!((s.equivalent() - Y).abs() < 1e-12 * Y, "on the surface");
            assert!((s.xx + 2.0 / 3.0 * Y).abs() < 1e-12 * Y, "s_xx = −⅔Y");
            assert!(((s.xx - s.yy) + Y).abs() < 1e-12 * Y, "σ_xx − σ_yy = −Y");
            let want = 2.0 / 3.0 * eps.abs() - Y / (3.0 * G);
            assert!((eps_p - want).abs() < 1e-12 * want, "ε̄_p {eps_p} vs {want}");
            assert!((out.plastic_strain_rate - 2.0 / 3.0 * rate.abs()).abs() < 1e-9 * rate.abs());
        }
    }
    let eps_p_loaded = eps_p;
    // Reverse: elastic for 2 ε_HEL (steps 1..=100), then tensile yield.
    let unload = VelocityGradient::uniaxial(-rate);
    for step in 1..=3 * per_hel {
        let out = update_deviator(&*model, &point(), &mut [], &unload, dt, &mut s);
        eps_p += out.plastic_strain_increment;
        let de = -rate * dt * step as f64;
        if step <= 2 * per_hel {
            assert!(out.plastic_strain_increment < 1e-15, "elastic on reversal");
            assert!(((s.xx - s.yy) - (-Y + 2.0 * G * de)).abs() < 1e-12 * Y);
        } else {
            assert!(((s.xx - s.yy) - Y).abs() < 1e-12 * Y, "reverse yield at +Y");
        }
    }
    let want = eps_p_loaded + 2.0 / 3.0 * eps_hel;
    assert!((eps_p - want).abs() < 1e-12 * want);
}

// One radial return by hand: s* = (200, −100, −100; xy 50) MPa, so J2* = 300²/3 + 50² =
// 32500 MPa², σ*_eq = √97500 = 312.2498999199199 MPa; Y = 250 MPa, G = 25 GPa:
// scale φ = Y/σ*_eq = 0.8006407690254356, Δε̄_p = (σ*_eq − Y)/(3G) = 8.299986655989324e-4,
// W_p = Y Δε̄_p = 2.074996663997331e5 J/m³ (hand/calculator arithmetic), which also equals
// sⁿ⁺¹ : (s* − sⁿ⁺¹)/(2G). Tolerance 1e-13 relative (round-off).
#[test]
fn radial_return_by_hand() {
    let trial = SymTensor::new(200e6, -100e6, -100e6, 50e6, 0.0, 0.0);
    let (y, g) = (250e6, 25e9);
    let r = radial_return(&trial, y, g);
    assert!(r.yielded);
    assert!((r.trial_equivalent - 312.2498999199199e6).abs() < 1e-13 * 312.25e6);
    assert!((r.stress.xx / trial.xx - 0.8006407690254356).abs() < 1e-13);
    assert!((r.stress.xy / trial.xy - 0.8006407690254356).abs() < 1e-13);
    assert!((r.stress.equivalent() - y).abs() < 1e-13 * y);
    assert!((r.plastic_strain_increment - 8.299986655989324e-4).abs() < 1e-13 * 8.3e-4);
    assert!((r.plastic_work - 2.074996663997331e5).abs() < 1e-13 * 2.075e5);
    let dissipated = r.stress.double_dot(&(trial - r.stress)) / (2.0 * g);
    assert!((dissipated - r.plastic_work).abs() < 1e-12 * r.plastic_work);

    // Inside the surface nothing changes.
    let e = radial_return(&(trial * 0.5), y, g);
    assert!(!e.yielded && e.stress == trial * 0.5 && e.plastic_work == 0.0);
}

// Energy bookkeeping in uniaxial compression to 3 ε_HEL: the deviatoric stress work
// Σ ½(sⁿ + sⁿ⁺¹):D Δt (what the hydro adds to ρe) equals the stored elastic energy
// J2/(2G) = Y²/(6G) plus the summed plastic work Σ Y Δε̄_p = Y(⅔|ε| − Y/(3G)); with the yield
// point on a step boundary this holds exactly (trapezoidal rule on a linear elastic branch,
// constant stress on the plateau). Tolerance 1e-12 relative (round-off).
#[test]
fn deviatoric_work_is_stored_plus_dissipated() {
    let model = von_mises(Y);
    let eps_hel = Y / (2.0 * G);
    let rate: f64 = -2.0e4;
    let dt = eps_hel / rate.abs() / 40.0;
    let l = VelocityGradient::uniaxial(rate);
    let d = l.strain_rate();
    let mut s = Deviator::ZERO;
    let (mut work, mut plastic) = (0.0, 0.0);
    for _ in 0..120 {
        let old = s;
        let out = update_deviator(&*model, &point(), &mut [], &l, dt, &mut s);
        work += deviatoric_work(&old, &s, &d, dt);
        plastic += out.plastic_work;
    }
    let stored = elastic_energy_density(&s, G);
    assert!((stored - Y * Y / (6.0 * G)).abs() < 1e-12 * stored);
    let want_plastic = Y * (2.0 / 3.0 * 3.0 * eps_hel - Y / (3.0 * G));
    assert!((plastic - want_plastic).abs() < 1e-12 * want_plastic);
    assert!(
        (work - (stored + plastic)).abs() < 1e-12 * work,
        "{work} vs {stored} + {plastic}"
    );
}

// Axisymmetric hoop term: uniform radial expansion v_r = ε̇ r, v_z = 0, so D_rr = D_θθ = ε̇,
// D_zz = 0; elastic solution s_rr = s_θθ = ⅔Gε, s_zz = −(4/3)Gε, J2 = (4/3)G²ε² (linear in
// time, no spin: exact). Tolerance 1e-12 relative.
#[test]
fn axisymmetric_ring_expansion_includes_hoop_stress() {
    let model = von_mises(1e30);
    let rate = 1.0e3;
    let (dt, n) = (1.0e-8, 100);
    let l = VelocityGradient::axisymmetric(rate, 0.0, 0.0, 0.0, rate);
    let mut s = Deviator::ZERO;
    for _ in 0..n {
        update_deviator(&*model, &point(), &mut [], &l, dt, &mut s);
    }
    let eps = rate * dt * n as f64;
    let [rr, zz, rz, tt] = s.to_rz();
    let a = 2.0 / 3.0 * G * eps;
    assert!((rr - a).abs() < 1e-12 * a && (tt - a).abs() < 1e-12 * a);
    assert!((zz + 2.0 * a).abs() < 1e-12 * a && rz == 0.0);
    let j2 = 4.0 / 3.0 * G * G * eps * eps;
    assert!((s.j2() - j2).abs() < 1e-12 * j2);
}

// Melt (Simon curve, Al constants T_m0 = 933 K, a = 6 GPa, c = 3): T_m(0) = 933 K,
// T_m(6 GPa) = 933·2^(1/3) = 1175.5063395519167 K, T_m(42 GPa) = 933·8^(1/3) = 1866 K
// (formula evaluated by hand). Strength is zero at and above T_m(p), present just below it,
// and the update zeroes the deviator of a melted point. Tolerance 1e-12 relative.
#[test]
fn simon_melt_removes_strength() {
    let al = SimonMelt::ALUMINIUM;
    for (p, t) in [(0.0, 933.0), (6.0e9, 1175.5063395519167), (42.0e9, 1866.0)] {
        assert!((al.melt_temperature(p) - t).abs() < 1e-12 * t, "T_m({p})");
    }
    let model = VonMises::new(Y, ShearModulus::Constant(G), Some(MeltSpec::Simon(al)))
        .expect("valid parameters");
    let at = |t: f64| MaterialPoint {
        pressure: 6.0e9,
        temperature: t,
        ..point()
    };
    let tm = 1175.5063395519167;
    assert!(model.strength(&at(tm - 1e-6), &[]).bears_strength());
    assert!(model.strength(&at(tm + 1e-6), &[]).is_fluid());
    assert_eq!(model.yield_stress(&at(tm + 100.0), &[]), 0.0);
    assert_eq!(model.shear_modulus(&at(tm + 100.0), &[]), 0.0);

    let mut s = SymTensor::new(100e6, -50e6, -50e6, 20e6, 0.0, 0.0);
    let out = update_deviator(
        &model,
        &at(tm + 1.0),
        &mut [],
        &VelocityGradient::uniaxial(-1e5),
        1e-8,
        &mut s,
    );
    assert_eq!(s, SymTensor::ZERO);
    assert_eq!(out.plastic_strain_increment, 0.0);
    assert_eq!(out.plastic_work, 0.0);
}

// Shear modulus from the Poisson ratio follows the EOS bulk modulus point by point:
// G = 3K(1 − 2ν)/(2(1 + ν)); ν = 1/3 gives G = 3K/8 exactly (Landau & Lifshitz §5).
#[test]
fn shear_modulus_follows_bulk_modulus() {
    let model = VonMises::new(Y, ShearModulus::PoissonRatio(1.0 / 3.0), None).expect("valid");
    for k in [50e9, 73.65e9, 120e9] {
        let p = MaterialPoint {
            bulk_modulus: k,
            ..point()
        };
        let g = model.shear_modulus(&p, &[]);
        assert!((g - 0.375 * k).abs() < 1e-14 * k, "{g}");
    }
    let no_k = MaterialPoint {
        bulk_modulus: 0.0,
        ..point()
    };
    assert!(model.strength(&no_k, &[]).is_fluid());
}
