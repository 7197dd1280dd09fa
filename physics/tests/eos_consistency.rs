//! Thermodynamic consistency of every EOS: the returned ∂p/∂ρ, ∂p/∂e and c² against centred
//! finite differences of the returned p(ρ, e), on grids of states inside each region.
//!
//! Differences are Richardson-extrapolated centred differences (steps h and h/2, error
//! O(h⁴)) with h = 1e-4 of the variable (or of an energy scale near e = 0), so truncation
//! error is ~1e-16 and round-off ~1e-12 relative: a 1e-6 tolerance detects any wrong term
//! while never failing on a correct one. Every state keeps more than 2h from a region
//! boundary.

use didymos_physics::eos::tillotson::{ColdExpansion, Transition, C2_FLOOR_FRACTION};
use didymos_physics::eos::{Eos, EosSpec};
use didymos_physics::materials;

const TOL: f64 = 1e-6;

fn model(name: &str) -> Box<dyn Eos> {
    let entry = materials::lookup(name).unwrap_or_else(|| panic!("no library entry {name}"));
    entry.eos.build().unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn derivative(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    let d1 = (f(x + h) - f(x - h)) / (2.0 * h);
    let d2 = (f(x + 0.5 * h) - f(x - 0.5 * h)) / h;
    (4.0 * d2 - d1) / 3.0
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Checks one state; `e_scale` (J/kg) sets the energy step near e = 0.
/// Returns false (c² not compared, derivatives still checked) where the raw c² is not
/// positive, so the model floors it.
fn check(label: &str, eos: &dyn Eos, rho: f64, e: f64, e_scale: f64) -> bool {
    let pt = eos.evaluate(rho, e);
    assert_eq!(
        pt.p,
        eos.pressure(rho, e),
        "{label}: pressure() differs from evaluate()"
    );
    let fd_rho = derivative(|r| eos.pressure(r, e), rho, 1e-4 * rho);
    let fd_e = derivative(|x| eos.pressure(rho, x), e, 1e-4 * e.abs().max(e_scale));
    // Tillotson takes ∂p/∂ρ|_e at no less than 0 in the sound speed (decision note 0023).
    let fd_rho_c2 = if eos.model() == "tillotson" {
        fd_rho.max(0.0)
    } else {
        fd_rho
    };
    let fd_c2 = fd_rho_c2 + pt.p / (rho * rho) * fd_e;
    assert!(
        rel(pt.dp_drho, fd_rho) < TOL,
        "{label} (ρ {rho}, e {e}): dp/dρ {} vs FD {fd_rho} (rel {:.2e})",
        pt.dp_drho,
        rel(pt.dp_drho, fd_rho)
    );
    assert!(
        rel(pt.dp_de, fd_e) < TOL,
        "{label} (ρ {rho}, e {e}): dp/de {} vs FD {fd_e} (rel {:.2e})",
        pt.dp_de,
        rel(pt.dp_de, fd_e)
    );
    if fd_c2 <= 0.0 {
        // Deep tension: the model floors c² instead (checked by the caller).
        return false;
    }
    assert!(
        rel(pt.c2, fd_c2) < TOL,
        "{label} (ρ {rho}, e {e}): c² {} vs FD {fd_c2} (rel {:.2e})",
        pt.c2,
        rel(pt.c2, fd_c2)
    );
    true
}

#[test]
fn ideal_gas_consistent() {
    for name in ["background-gas", "air"] {
        let eos = model(name);
        for rho in [1e-6, 1e-3, 1.0, 1e3] {
            for e in [1e3, 2e5, 1e7, 1e9] {
                assert!(check(name, eos.as_ref(), rho, e, 1e3), "c² > 0 expected");
            }
        }
    }
}

#[test]
fn stiffened_gas_consistent() {
    let eos = model("water-sg");
    for rho in [800.0, 1000.0, 1500.0, 3000.0] {
        for e in [1.0e6, 5.0e6, 1.0e8] {
            assert!(
                check("water-sg", eos.as_ref(), rho, e, 1e5),
                "c² > 0 expected"
            );
        }
    }
}

/// Compression below and above the clamp (η_c = 0.9/1.37 = 0.657, ρ = 2.92ρ0) and tension.
#[test]
fn mie_gruneisen_consistent() {
    let eos = model("al6061-mg");
    let rho0 = eos.reference_density();
    for eta in [-0.25, -0.1, -0.01, 0.01, 0.1, 0.3, 0.6, 0.7, 0.75] {
        let rho = rho0 / (1.0 - eta);
        for e in [-1.0e5, 0.0, 1.0e5, 3.0e6, 2.0e7] {
            assert!(
                check("al6061-mg", eos.as_ref(), rho, e, 1e5),
                "c² > 0 expected"
            );
        }
    }
}

fn tillotson_variant(name: &str, cold: ColdExpansion, transition: Transition) -> Box<dyn Eos> {
    let mut spec = materials::lookup(name).expect("entry").eos;
    if let EosSpec::Tillotson(p) = &mut spec {
        p.cold_expansion = cold;
        p.transition = transition;
    }
    spec.build().expect("valid")
}

/// Every region of every Tillotson variant: compressed (including e < 0, where ω uses
/// e = 0), cold expanded, transition, hot expanded.
#[test]
fn tillotson_consistent_all_regions() {
    for name in [
        "aluminum-tillotson-melosh89",
        "al6061-tillotson",
        "basalt-tillotson",
        "basalt-tillotson-isale",
    ] {
        let (e_iv, e_cv, bulk_a) = match materials::lookup(name).expect("entry").eos {
            EosSpec::Tillotson(p) => (p.e_iv, p.e_cv, p.bulk_a),
            _ => unreachable!("Tillotson entry"),
        };
        let de = e_cv - e_iv;
        for cold in [
            ColdExpansion::KeepB,
            ColdExpansion::BEqualsA,
            ColdExpansion::ZeroB,
        ] {
            for transition in [Transition::Smooth, Transition::Linear] {
                let eos = tillotson_variant(name, cold, transition);
                let rho0 = eos.reference_density();
                let label = format!("{name} {cold:?} {transition:?}");
                let mut states = Vec::new();
                // Compressed.
                for x in [1.01, 1.3, 2.0, 3.0] {
                    for e in [-2.0e4, 1.0e5, 0.5 * e_iv, 2.0 * e_iv, 3.0 * e_cv] {
                        states.push((x, e));
                    }
                }
                // Cold expanded (c² > 0 above ~0.76ρ0).
                for x in [0.8, 0.9, 0.99] {
                    for e in [-2.0e4, 1.0e5, 0.5 * e_iv, 0.9 * e_iv] {
                        states.push((x, e));
                    }
                }
                // Transition and hot expanded.
                for x in [0.3, 0.6, 0.8, 0.99] {
                    for t in [0.1, 0.5, 0.9] {
                        states.push((x, e_iv + t * de));
                    }
                    for e in [1.1 * e_cv, 3.0 * e_cv] {
                        states.push((x, e));
                    }
                }
                let floor = C2_FLOOR_FRACTION * bulk_a / rho0;
                let rho_min = eos.valid_domain().rho_min;
                for (x, e) in states {
                    if !check(&label, eos.as_ref(), x * rho0, e, 1e5) {
                        // Floored only outside the documented domain, and to the floor.
                        assert!(x * rho0 < rho_min, "{label}: floored at {x}ρ0, e {e}");
                        assert_eq!(eos.evaluate(x * rho0, e).c2, floor, "{label} floor");
                    }
                }
            }
        }
    }
}
