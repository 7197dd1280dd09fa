//! The built-in benchmark cases (Stickle et al. 2020, Icarus 338, 113446) at 5 cells per
//! projectile radius to a short end time, run by name as `didymos run <case> --cppr 5` does:
//! each must finish (no non-physical state), close mass and energy with the boundary losses,
//! and show its case's behaviour — the strengthless craters growing monotonically, the strong
//! one beginning to stop. The full-length runs at 10–40 cppr are benchmarks, not tests.

use didymos::benchmark::{case_deck, runnable_case, History};

/// Finest cell at 5 cppr: projectile radius 0.3175 cm / 5, m.
const CELL: f64 = 0.3175e-2 / 5.0;

fn run(case: &str, end: &str) -> (didymos::run::RunSummary, History) {
    let c = runnable_case(case).unwrap_or_else(|e| panic!("{e}"));
    let d =
        case_deck(c, Some(5), &[format!("run.end_time={end}")]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.run.name, format!("{case}-5cppr"));
    assert_eq!(d.amr.max_level, 2);
    assert_eq!(d.amr.shock_level, Some(1));
    let dir = tempfile::tempdir().unwrap();
    let s = didymos::run::run_deck(&d, Some(dir.path())).unwrap_or_else(|e| panic!("{e}"));
    let h = History::read(dir.path()).unwrap_or_else(|e| panic!("{e}"));
    // Conservation with the boundary losses counted: mass to round-off (1e-12, the hydro
    // tests' bar), energy including the fill's floors and caps to 1e-10.
    assert!(
        s.mass_error < 1e-12,
        "{case}: mass closure {:.2e}",
        s.mass_error
    );
    assert!(
        s.energy_error < 1e-10,
        "{case}: energy closure {:.2e}",
        s.energy_error
    );
    for m in &h.rows {
        for v in [
            m.depth,
            m.diameter,
            m.beta_boundary_flux,
            m.beta_cth_v90,
            m.beta_plane_crossing,
        ] {
            assert!(v.is_finite(), "{case}: non-finite measure at {} s", m.time);
        }
    }
    println!(
        "{case}: {} cycles, {} cells {:?}, {:.1} s; mass {:.1e}, energy {:.1e}; at {:.0} µs depth {:.3} cm, diameter {:.3} cm, β {:.3} / {:.3} / {:.3}",
        s.cycles,
        s.cells,
        s.cells_per_level,
        s.wall_seconds,
        s.mass_error,
        s.energy_error,
        h.end * 1e6,
        h.rows.last().unwrap().depth * 100.0,
        h.rows.last().unwrap().diameter * 100.0,
        h.rows.last().unwrap().beta_boundary_flux,
        h.rows.last().unwrap().beta_cth_v90,
        h.rows.last().unwrap().beta_plane_crossing,
    );
    (s, h)
}

/// After the first 2 µs (contact and the first cavity cell) the robust depth and diameter never
/// fall by more than half a finest cell below their running maximum, and they grow overall.
fn assert_monotone_growth(case: &str, h: &History) {
    let mut max = (0.0f64, 0.0f64);
    for m in h.rows.iter().filter(|m| m.time > 2e-6) {
        assert!(
            m.depth >= max.0 - 0.5 * CELL && m.diameter >= max.1 - 0.5 * CELL,
            "{case}: crater shrinks at {:.2} µs: depth {:.4} cm (max {:.4}), diameter {:.4} cm (max {:.4})",
            m.time * 1e6,
            m.depth * 100.0,
            max.0 * 100.0,
            m.diameter * 100.0,
            max.1 * 100.0
        );
        max = (max.0.max(m.depth), max.1.max(m.diameter));
    }
    let first = h.at(5e-6).unwrap();
    let last = h.rows.last().unwrap();
    assert!(
        last.depth > first.depth + 2.0 * CELL,
        "{case}: depth did not grow"
    );
    assert!(
        last.diameter > first.diameter + 2.0 * CELL,
        "{case}: diameter did not grow"
    );
    // β above 1 and growing while the crater is open (the ejecta carry upward momentum).
    assert!(last.beta_boundary_flux > first.beta_boundary_flux && first.beta_boundary_flux > 1.0);
}

#[test]
fn case1a_at_5_cppr_grows_its_crater_and_conserves() {
    let (_, h) = run("case1a", "20 us");
    assert_monotone_growth("case1a", &h);
}

#[test]
fn case1b_at_5_cppr_grows_its_crater_and_conserves() {
    let (_, h) = run("case1b", "20 us");
    assert_monotone_growth("case1b", &h);
}

/// Case 1a′: with Y = 275 MPa the crater's growth stops — the depth gained in the second half
/// of the run is less than a third of that gained in the first (a strengthless crater keeps
/// growing as t^0.3–0.4, which would gain more than half as much again) — and β falls after its
/// maximum, as the paper describes: the boundary-flux β at 40 µs is below 95 % of its 15 µs
/// value (measured 1.382 → 1.147, −17 %; Case 1a gains over 50 % in the same time). Before the
/// strength-bearing surface held tension in the cells it shares with the gas (decision note
/// 0019) it crept up instead (1.64 → 1.72).
#[test]
fn case1a_prime_at_5_cppr_begins_to_stop() {
    let (_, h) = run("case1a-prime", "40 us");
    let mid = h.at(20e-6).unwrap();
    let early = h.at(2e-6).unwrap();
    let last = *h.rows.last().unwrap();
    let first_half = mid.depth - early.depth;
    let second_half = last.depth - mid.depth;
    assert!(
        first_half > 4.0 * CELL,
        "depth gained by 20 µs: {first_half:.3e} m"
    );
    assert!(
        second_half < first_half / 3.0,
        "depth gained 20–40 µs {second_half:.3e} m vs 2–20 µs {first_half:.3e} m"
    );
    let b15 = h.at(15e-6).unwrap().beta_boundary_flux;
    println!(
        "case1a-prime: depth gained {:.3} cm by 20 µs, {:.4} cm after; β {b15:.3} at 15 µs, {:.3} at 40 µs",
        first_half * 100.0,
        second_half * 100.0,
        last.beta_boundary_flux
    );
    assert!(b15 > 1.3, "β at 15 µs {b15}");
    assert!(
        last.beta_boundary_flux < 0.95 * b15,
        "β does not fall: {b15} at 15 µs, {} at 40 µs",
        last.beta_boundary_flux
    );
}

/// A run whose time step collapses stops with a diagnosis and leaves its state to inspect: the
/// equal-strain closure (each material takes the cell's strain) heats a target sliver of 1e-4
/// of a cell in the gas without bound in Case 1a at 5 cppr (measured on the current deck:
/// 5.9e13 J/kg, the step down from 5.5e-8 s to 3.7e-14 s by 1.93 µs; 3.6e13 J/kg by 2.4 µs on
/// the previous one). The message names the block, the cell, the
/// materials and their states; the failed checkpoint reads back.
#[test]
fn a_collapsing_time_step_stops_the_run_with_a_diagnosis() {
    let c = runnable_case("case1a").unwrap();
    let d = case_deck(
        c,
        Some(5),
        &[
            "run.end_time=4 us".to_string(),
            "hydro.closure=equal_strain".to_string(),
        ],
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let e = didymos::run::run_deck(&d, Some(dir.path())).expect_err("the step collapses");
    let msg = e.to_string();
    println!("{msg}");
    for part in [
        "time step collapsed",
        "block ",
        "cell [",
        "`target`: fraction",
        "energy",
    ] {
        assert!(msg.contains(part), "{part}: {msg}");
    }
    let ck = dir.path().join(didymos::run::FAILED_CHECKPOINT_FILE);
    let info = didymos_io::checkpoint::read_info(&ck).unwrap_or_else(|e| panic!("{e}"));
    assert!(info.time > 1e-6 && info.time < 4e-6, "{}", info.time);
    assert!(dir.path().join("plt_failed.vtkhdf").exists());
}
