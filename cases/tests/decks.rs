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
