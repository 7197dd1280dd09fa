//! Every shipped deck under cases/decks parses and runs (at reduced size where it is large), and
//! the run closes its mass and energy budgets.

use std::path::{Path, PathBuf};

fn deck(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("decks")
        .join(name)
}

fn run(name: &str, overrides: &[&str]) -> didymos::run::RunSummary {
    let set: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let d = didymos_io::deck::load_deck(&deck(name), &set).unwrap_or_else(|e| panic!("{e}"));
    let out = tempfile::tempdir().unwrap();
    let s = didymos::run::run_deck(&d, Some(out.path())).unwrap_or_else(|e| panic!("{e}"));
    for f in [
        "deck.resolved.toml",
        "history.csv",
        "summary.json",
        "fields.png",
    ] {
        assert!(out.path().join(f).exists(), "{name}: {f} written");
    }
    // Per-material mass and total energy are conserved to round-off, closed by what the boundary
    // budget counted leaving (the scheme updates them with antisymmetric face fluxes).
    assert!(
        s.mass_error < 1e-12,
        "{name}: mass closure {:e}",
        s.mass_error
    );
    assert!(
        s.energy_error < 1e-11,
        "{name}: energy closure {:e}",
        s.energy_error
    );
    s
}

#[test]
fn one_dimensional_decks_run() {
    for name in [
        "sod.toml",
        "two-gas.toml",
        "water-air.toml",
        "al-al-planar.toml",
    ] {
        let s = run(name, &[]);
        assert!(s.cycles > 50, "{name}: {} cycles", s.cycles);
    }
}

#[test]
fn two_dimensional_decks_run_small() {
    run(
        "noh-cylindrical.toml",
        &["mesh.cells=[32, 32]", "run.end_time=0.2"],
    );
    run(
        "noh-spherical.toml",
        &["mesh.cells=[32, 32]", "run.end_time=0.2"],
    );
    run(
        "sedov-rz.toml",
        &["mesh.cells=[32, 32]", "run.end_time=0.2"],
    );
    run(
        "advection.toml",
        &["mesh.cells=[32, 32]", "run.end_time=2 ms"],
    );
}

/// The README's impact at 5 cells per projectile radius (half the deck's resolution) to the
/// deck's 20 µs: the run must stay physical (a NaN, negative density or tangled cell stops it
/// with an error), close mass to round-off with what left through the outflow sides, not be
/// throttled (the CFL estimate 0.45 Δx/(|u| + c) with |u| + c ≈ 11 km/s and Δx = 0.635 mm gives
/// about 26 ns, i.e. some 800 cycles; a run whose step collapses takes tens of thousands), and
/// the fill's floor and caps must stay negligible in the energy budget.
#[test]
fn impact_runs_at_five_cells_per_radius() {
    let s = run(
        "impact-al-rz.toml",
        &["mesh.cells=[48, 64]", "mesh.block=[16, 16]"],
    );
    assert!((s.time - 2e-5).abs() < 1e-12, "reached {:e} s", s.time);
    assert!(
        s.cycles < 2000,
        "{} cycles: the time step collapsed",
        s.cycles
    );
    assert!(
        s.dt_limit_shares[0] > 0.5,
        "CFL set only {:.1} % of the steps",
        100.0 * s.dt_limit_shares[0]
    );
    // The fill gas leaves through the outflow sides; the solids stay inside at 20 µs.
    assert!(s.mass_out[2] > 0.0, "fill mass out {:e}", s.mass_out[2]);
    assert!(
        s.fill_energy_fraction.abs() < 1e-6,
        "fill floor and caps changed {:e} of the energy",
        s.fill_energy_fraction
    );
}

/// The adaptive impact deck (base 2.5 cells per projectile radius, two levels above it) to
/// 5 µs: the mesh refines (three levels present), and regrids every 4 cycles keep mass and
/// energy closed to round-off with the outflow losses (the `run` helper asserts it).
#[test]
fn adaptive_impact_refines_and_conserves() {
    let s = run("impact-al-rz-amr.toml", &["run.end_time=5 us"]);
    assert_eq!(s.cells_per_level.len(), 3, "levels {:?}", s.cells_per_level);
    assert!(s.cells_per_level[2] > 0, "levels {:?}", s.cells_per_level);
    // The leaves tile the domain: the level-0 cells plus a quarter of the level-1 cells plus a
    // sixteenth of the level-2 cells make the 24 × 32 = 768 base cells.
    let c = &s.cells_per_level;
    let base_area = c[0] as f64 + c[1] as f64 / 4.0 + c[2] as f64 / 16.0;
    assert!(
        (base_area - 768.0).abs() < 1e-9,
        "cells {:?}",
        s.cells_per_level
    );
}

/// An absorbing side takes the deck's regions beyond it as its far field. Ideal gas (γ = 1.4)
/// at rest everywhere (ρ = p = 1), and a box of it over the whole mesh [0, 1] moving at 0.5
/// toward x = 1: beyond that side lies the gas at rest, so a shock runs back from it and the gas
/// leaves at the face state, ρ* u* = 1.2288 · 0.25 per unit time (Toro 2009 ch. 4). Through an
/// outflow side it would leave at ρ u = 0.5. The face solver's strong-shock slope for a gas
/// ((γ + 1)/2) puts u* 4.3 % low at this strength, hence the 6 % bar; the outflow value is 63 %
/// away. The gas at x = 0 moves away from that (outflow) side and takes nothing in.
#[test]
fn an_absorbing_side_meets_the_regions_beyond_it() {
    let text = r#"version = 1
[run]
name = "absorbing"
end_time = 0.3
[mesh]
lo = [0.0]
hi = [1.0]
cells = [200]
[boundaries]
x_hi = "absorbing"
[[materials]]
name = "gas"
[materials.eos]
type = "ideal_gas"
gamma = 1.4
cv = 1.0
rho0 = 1.0
[[regions]]
material = "gas"
density = 1.0
pressure = 1.0
[[regions]]
material = "gas"
density = 1.0
pressure = 1.0
velocity = [0.5]
geometry = { shape = "box", lo = [-1.0], hi = [1.0] }
"#;
    let d = didymos_io::deck::parse_deck("absorbing.toml", text, &[]).unwrap();
    let out = tempfile::tempdir().unwrap();
    let s = didymos::run::run_deck(&d, Some(out.path())).unwrap_or_else(|e| panic!("{e}"));
    let exact = 1.228794 * 0.25 * 0.3;
    println!("mass out {:.6} (exact {exact:.6})", s.mass_out[0]);
    assert!(
        (s.mass_out[0] - exact).abs() <= 0.06 * exact,
        "{}",
        s.mass_out[0]
    );
    assert!(s.mass_error < 1e-12 && s.energy_error < 1e-11);
}
