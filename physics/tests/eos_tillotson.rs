//! Tillotson EOS: continuity across region boundaries, parameter validation (unit slips),
//! the benchmark's J/g energies, closed-form pressures and the cold-curve temperature.

use didymos_physics::eos::tillotson::{ColdExpansion, Transition, C2_FLOOR_FRACTION};
use didymos_physics::eos::{Eos, EosSpec, Tillotson, TillotsonParams};
use didymos_physics::materials;

const SETS: [&str; 5] = [
    "al6061-tillotson",
    "aluminum-tillotson-melosh89",
    "basalt-tillotson",
    "basalt-tillotson-ba99",
    "basalt-tillotson-isale",
];

fn params(name: &str) -> TillotsonParams {
    match materials::lookup(name).map(|e| e.eos) {
        Some(EosSpec::Tillotson(p)) => p,
        other => panic!("{name}: not a Tillotson entry: {other:?}"),
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Relative jump of p and c² between two evaluations.
fn jumps(eos: &Tillotson, (r1, e1): (f64, f64), (r2, e2): (f64, f64)) -> (f64, f64) {
    let (a, b) = (eos.evaluate(r1, e1), eos.evaluate(r2, e2));
    (rel(a.p, b.p), rel(a.c2, b.c2))
}

/// Smooth transition: p and c² continuous to 1e-9 relative across ρ = ρ0 (several e, every
/// region on the low-density side), across e = E_iv and e = E_cv (several ρ < ρ0), and
/// across e = 0 (where ω stops following e), for every set and cold-expansion variant. The
/// two sides are 1e-12 apart, which moves a smooth p or c² by ~1e-11 relative; a jump in a
/// derivative would show as O(1e-2) or more in c².
#[test]
fn smooth_tillotson_is_continuous_across_every_boundary() {
    for name in SETS {
        for cold in [
            ColdExpansion::KeepB,
            ColdExpansion::BEqualsA,
            ColdExpansion::ZeroB,
        ] {
            let mut p = params(name);
            p.cold_expansion = cold;
            p.transition = Transition::Smooth;
            let (rho0, e_iv, e_cv) = (p.rho0, p.e_iv, p.e_cv);
            let floor = C2_FLOOR_FRACTION * p.bulk_a / p.rho0;
            let eos = Tillotson::new(p);
            let label = format!("{name} {cold:?}");
            let d = 1e-12;
            for e in [
                1.0e5,
                0.5 * e_iv,
                e_iv + 0.3 * (e_cv - e_iv),
                e_iv + 0.7 * (e_cv - e_iv),
                2.0 * e_cv,
            ] {
                let (jp, jc) = jumps(&eos, (rho0 * (1.0 - d), e), (rho0, e));
                assert!(
                    jp < 1e-9 && jc < 1e-9,
                    "{label} ρ0, e {e}: jumps p {jp:e}, c² {jc:e}"
                );
            }
            for x in [0.8, 0.9, 0.95, 0.99] {
                let rho = x * rho0;
                for e_b in [e_iv, e_cv] {
                    let (jp, jc) = jumps(&eos, (rho, e_b * (1.0 - d)), (rho, e_b * (1.0 + d)));
                    assert!(
                        jp < 1e-9 && jc < 1e-9,
                        "{label} ρ {x}ρ0, e {e_b}: jumps p {jp:e}, c² {jc:e}"
                    );
                    assert!(
                        eos.evaluate(rho, e_b).c2 > floor,
                        "{label}: floored at boundary"
                    );
                }
                let (jp, jc) = jumps(&eos, (rho, -1e-6), (rho, 1e-6));
                assert!(
                    jp < 1e-9 && jc < 1e-9,
                    "{label} ρ {x}ρ0, e = 0: jumps p {jp:e}, c² {jc:e}"
                );
            }
        }
    }
}

/// Classical linear transition: p is continuous at E_iv and E_cv (1e-9), c² is not. The jump
/// of ∂p/∂e is exactly (P_e − P_c)/(E_cv − E_iv), here from the closed forms of both
/// branches (cold B kept), and it enters c² through p/ρ² (∂p/∂ρ is continuous).
#[test]
fn linear_tillotson_pressure_continuous_sound_speed_jumps() {
    for name in SETS {
        let mut p = params(name);
        p.transition = Transition::Linear;
        let eos = Tillotson::new(p.clone());
        let branches = |rho: f64, e: f64| {
            let eta = rho / p.rho0;
            let (mu, z) = (eta - 1.0, 1.0 / eta - 1.0);
            let w = 1.0 + e / (p.e0 * eta * eta);
            let pc = (p.a + p.b / w) * rho * e + p.bulk_a * mu + p.bulk_b * mu * mu;
            let pe = p.a * rho * e
                + (p.b * rho * e / w + p.bulk_a * mu * (-p.till_beta * z).exp())
                    * (-p.till_alpha * z * z).exp();
            (pc, pe)
        };
        for x in [0.8, 0.9, 0.95] {
            let rho = x * p.rho0;
            for e_b in [p.e_iv, p.e_cv] {
                let a = eos.evaluate(rho, e_b * (1.0 - 1e-12));
                let b = eos.evaluate(rho, e_b * (1.0 + 1e-12));
                assert!(rel(a.p, b.p) < 1e-9, "{name} ρ {x}ρ0 e {e_b}: p jump");
                assert!(rel(a.dp_drho, b.dp_drho) < 1e-9, "{name}: ∂p/∂ρ jump");
                let (pc, pe) = branches(rho, e_b);
                // Entering the transition ∂p/∂e gains the slope; leaving it, loses it.
                let sign = if e_b == p.e_iv { 1.0 } else { -1.0 };
                let want = sign * (pe - pc) / (p.e_cv - p.e_iv);
                let jump = b.dp_de - a.dp_de;
                assert!(
                    rel(jump, want) < 1e-6,
                    "{name} ρ {x}ρ0 e {e_b}: {jump} vs {want}"
                );
                let dc2 = b.c2 - a.c2;
                assert!(
                    rel(dc2, a.p / (rho * rho) * want) < 1e-5,
                    "{name}: c² jump {dc2}"
                );
            }
        }
        for e in [1.0e5, p.e_iv + 0.5 * (p.e_cv - p.e_iv), 2.0 * p.e_cv] {
            let (jp, jc) = jumps(&eos, (p.rho0 * (1.0 - 1e-12), e), (p.rho0, e));
            assert!(jp < 1e-9 && jc < 1e-9, "{name} ρ0 e {e}: {jp:e} {jc:e}");
        }
    }
}

/// The smooth weight gives the classical pressure at the transition midpoint (w(½) = ½).
#[test]
fn smooth_and_linear_agree_at_transition_midpoint() {
    for name in SETS {
        let mut p = params(name);
        let e_mid = 0.5 * (p.e_iv + p.e_cv);
        let rho = 0.7 * p.rho0;
        p.transition = Transition::Linear;
        let lin = Tillotson::new(p.clone()).pressure(rho, e_mid);
        p.transition = Transition::Smooth;
        let smooth = Tillotson::new(p).pressure(rho, e_mid);
        assert!(rel(smooth, lin) < 1e-14, "{name}: {smooth} vs {lin}");
    }
}

/// Puts a wrong value into a parameter set.
type Slip = fn(&mut TillotsonParams);

/// Energies given in the wrong unit are rejected with a message that says so: E0 = 4.87e12
/// (B&A basalt in erg/g written as J/kg), E_cv = 1.82e11 (same slip), E_iv = 4.72 (MJ/kg
/// written as J/kg).
#[test]
fn implausible_energies_rejected() {
    let good = params("basalt-tillotson-ba99");
    assert_eq!(good.validate(), Ok(()));
    let cases: [(&str, Slip); 4] = [
        ("e0", |p| p.e0 = 4.87e12),
        ("e_cv", |p| p.e_cv = 1.82e11),
        ("e_iv", |p| p.e_iv = 4.72),
        ("e0", |p| p.e0 = 5.0),
    ];
    for (field, slip) in cases {
        let mut p = good.clone();
        slip(&mut p);
        let err = p.validate().expect_err("unit slip accepted");
        assert_eq!(err.field, field);
        assert!(err.message.contains("unit slip"), "{err}");
        assert!(EosSpec::Tillotson(p).build().is_err());
    }
    let mut p = good.clone();
    p.e_iv = 2.0e7; // above E_cv = 1.82e7
    assert_eq!(p.validate().expect_err("E_iv > E_cv").field, "e_iv");
    let mut p = good.clone();
    p.bulk_a = 0.0;
    assert_eq!(p.validate().expect_err("A = 0").field, "bulk_a");
    let mut p = good;
    p.rho0 = f64::NAN;
    assert_eq!(p.validate().expect_err("ρ0 NaN").field, "rho0");
}

/// Stickle et al. 2020 Table 3 prints the Tillotson energies in J/g; the library entries
/// must hold J/kg: basalt E0 4.87e5 J/g = 4.87e8 J/kg, E_iv 4.72e3 J/g = 4.72e6 J/kg,
/// E_cv 1.82e4 J/g = 1.82e7 J/kg; aluminium 5.0e3, 3.0e3, 15.0e3 J/g. The B&A set is written
/// in cgs (dyn/cm², erg/g).
#[test]
fn benchmark_energies_land_in_j_per_kg() {
    let b = params("basalt-tillotson");
    for (got, want) in [
        (b.e0, 4.87e8),
        (b.e_iv, 4.72e6),
        (b.e_cv, 1.82e7),
        (b.bulk_a, 26.0e9),
    ] {
        assert!(rel(got, want) < 1e-12, "basalt: {got} vs {want}");
    }
    let a = params("al6061-tillotson");
    for (got, want) in [(a.e0, 5.0e6), (a.e_iv, 3.0e6), (a.e_cv, 15.0e6)] {
        assert!(rel(got, want) < 1e-12, "aluminium: {got} vs {want}");
    }
    let ba = params("basalt-tillotson-ba99");
    for (got, want) in [
        (ba.bulk_a, 26.7e9),
        (ba.bulk_b, 26.7e9),
        (ba.e0, 4.87e8),
        (ba.rho0, 2700.0),
    ] {
        assert!(rel(got, want) < 1e-12, "B&A: {got} vs {want}");
    }
    assert!(rel(params("aluminum-tillotson-melosh89").e_cv, 13.9e6) < 1e-12);
    let is = params("basalt-tillotson-isale");
    assert_eq!((is.rho0, is.b, is.cv), (2860.0, 0.8, 1000.0));
}

/// P_c(2ρ0, 5 MJ/kg) for the B&A basalt set, closed form
/// (a + b/ω)ρe + Aμ + Bμ² with ω = 1 + e/(E0η²): 107.296 GPa with E0 = 487 MJ/kg and
/// 99.128 GPa with the slipped 4.87 MJ/kg (an independent Python evaluation
/// of the same closed form: 107.3 and 99.13 GPa).
#[test]
fn compressed_pressure_and_e0_sensitivity() {
    let mut p = params("basalt-tillotson-ba99");
    let eos = Tillotson::new(p.clone());
    assert!(rel(eos.pressure(5400.0, 5.0e6), 107.296_313_364e9) < 1e-9);
    p.e0 = 4.87e6;
    let eos = Tillotson::new(p);
    assert!(rel(eos.pressure(5400.0, 5.0e6), 99.127_941_176e9) < 1e-9);
}

/// Cold-curve reference: E_c(ρ) against an independent RK4 integration in ρ (Python,
/// 200000 steps, compressed/cold branch with B kept), and T = T0 on the curve; the table is
/// RK4 in ln ρ with cubic Hermite read-back, so agreement is expected to ~1e-7.
#[test]
fn cold_curve_temperature() {
    for (name, rows) in [
        (
            "basalt-tillotson",
            [
                (0.9, 48_052.304_923),
                (1.5, 1_210_719.864_509),
                (2.0, 4_854_885.029_531),
                (3.0, 19_449_557.991_623),
            ],
        ),
        (
            "aluminum-tillotson-melosh89",
            [
                (0.9, 140_192.986_183),
                (1.5, 3_316_705.474_722),
                (2.0, 12_172_294.871_009),
                (3.0, 41_438_036.699_468),
            ],
        ),
    ] {
        let p = params(name);
        let (rho0, t0, cv) = (p.rho0, p.t0, p.cv);
        let eos = Tillotson::new(p);
        assert_eq!(eos.temperature(rho0, 0.0), t0);
        for (x, ec) in rows {
            let rho = x * rho0;
            assert!(
                rel(eos.cold_energy(rho), ec) < 1e-6,
                "{name} E_c({x}ρ0) = {} vs {ec}",
                eos.cold_energy(rho)
            );
            // 1 MJ/kg above the cold curve is 1e6/c_v kelvin above T0 (to the E_c tolerance).
            let t = eos.temperature(rho, ec + 1.0e6);
            let tol = 1e-6 * ec / cv + 1e-9;
            assert!((t - (t0 + 1.0e6 / cv)).abs() < tol, "{name} T({x}ρ0) = {t}");
            let e = eos.energy_at_temperature(rho, 1234.5);
            assert!((eos.temperature(rho, e) - 1234.5).abs() < 1e-9);
        }
    }
}

/// A hot, strongly expanded basalt state of the kind a vapour sliver in the fill reaches in
/// Case 1b at 26 µs (ρ 130 kg/m³ = 0.048 ρ0, e 7.2 MJ/kg, p ≈ 10⁸ Pa): the expanded branch's
/// exponentials make ∂p/∂ρ|_e negative there, and the thermodynamic c² = ∂p/∂ρ|_e +
/// (p/ρ²) ∂p/∂e fell to the floor (31 m/s), a release speed p/(ρc) of 3·10⁴ m/s. The sound
/// speed takes ∂p/∂ρ|_e ≥ 0 (decision note 0023): c² is the thermal part (p/ρ²) ∂p/∂e, which
/// the expanded branch bounds below by a·p/ρ (∂p/∂e ≥ aρ). Derivatives by central
/// differences (relative tolerance 1e-6, their truncation error at a 1e-5 step).
#[test]
fn expanded_hot_states_keep_the_thermal_sound_speed() {
    let p = params("basalt-tillotson");
    let eos = Tillotson::new(p.clone());
    for (rho, e) in [(130.0, 7.2e6), (100.0, 7.2e6), (130.0, 6.5e6)] {
        let pt = eos.evaluate(rho, e);
        let h_r = 1e-5 * rho;
        let h_e = 1e-5 * e;
        let dp_drho = (eos.pressure(rho + h_r, e) - eos.pressure(rho - h_r, e)) / (2.0 * h_r);
        let dp_de = (eos.pressure(rho, e + h_e) - eos.pressure(rho, e - h_e)) / (2.0 * h_e);
        assert!(pt.p > 0.0, "ρ {rho}, e {e}: p {}", pt.p);
        assert!(
            dp_drho < 0.0,
            "ρ {rho}, e {e}: ∂p/∂ρ {dp_drho} (the case under test)"
        );
        let thermal = pt.p / (rho * rho) * dp_de;
        assert!(
            rel(pt.c2, thermal) < 1e-6,
            "ρ {rho}, e {e}: c² {} vs (p/ρ²) ∂p/∂e {thermal}",
            pt.c2
        );
        assert!(
            pt.c2 >= p.a * pt.p / rho,
            "ρ {rho}, e {e}: c² {} below a p/ρ {}",
            pt.c2,
            p.a * pt.p / rho
        );
        println!(
            "ρ {rho} kg/m³, e {e:.2e} J/kg: p {:.3e} Pa, ∂p/∂ρ|_e {dp_drho:.3e} m²/s², c {:.1} m/s, \
             p/(ρc) {:.1} m/s",
            pt.p,
            pt.c2.sqrt(),
            pt.p / (rho * pt.c2.sqrt())
        );
    }
}
