//! Command-line behaviour of the `didymos` binary: exit codes, messages and files.
//! The deck-error tests check the contract of the CLI (one message on stderr naming the file,
//! line and column, exit code 2, no panic); the message wording is tested in `io/tests`.

use std::path::Path;
use std::process::{Command, Output};

fn didymos(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_didymos"))
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_LOG")
        .output()
        .expect("the didymos binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

const GOOD: &str = r#"version = 1
[run]
name = "cli-test"
end_time = "100 us"

[[materials]]
name = "projectile"
library = "al6061-mg"
"#;

/// Writes `text` as deck.toml, runs `didymos check`, asserts exit 2, `deck.toml:LINE:COL`, the key,
/// and no panic.
fn assert_bad_deck(text: &str, line: usize, key: &str) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.toml"), text).unwrap();
    let o = didymos(&["check", "deck.toml"], dir.path());
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "exit code for bad deck; stderr: {err}"
    );
    assert!(!err.contains("panicked"), "must not panic: {err}");
    assert!(
        err.contains(&format!("deck.toml:{line}:")),
        "message names file and line {line}: {err}"
    );
    assert!(err.contains(key), "message names key `{key}`: {err}");
    assert_eq!(
        err.lines().filter(|l| l.starts_with("error")).count(),
        1,
        "{err}"
    );
}

#[test]
fn bad_deck_syntax() {
    assert_bad_deck(
        &GOOD.replace("name = \"cli-test\"", "name = \"cli-test"),
        3,
        "",
    );
}

#[test]
fn bad_deck_unknown_key() {
    assert_bad_deck(&GOOD.replace("end_time", "end_tme"), 4, "end_tme");
}

#[test]
fn bad_deck_wrong_dimension() {
    assert_bad_deck(&GOOD.replace("\"100 us\"", "\"100 km/s\""), 4, "end_time");
}

#[test]
fn bad_deck_unknown_unit() {
    assert_bad_deck(
        &GOOD.replace("\"100 us\"", "\"100 fortnights\""),
        4,
        "end_time",
    );
}

#[test]
fn bad_deck_unknown_material() {
    assert_bad_deck(&GOOD.replace("al6061-mg", "unobtainium"), 8, "library");
}

#[test]
fn bad_deck_unphysical_density() {
    let deck = r#"version = 1
[[materials]]
name = "slab"
[materials.eos]
type = "ideal_gas"
gamma = 1.4
molar_mass = "29 g/mol"
rho0 = "-1.2 kg/m^3"
"#;
    assert_bad_deck(deck, 8, "rho0");
}

#[test]
fn bad_deck_poisson_ratio() {
    let deck = format!(
        "{GOOD}[materials.strength]\ntype = \"von_mises\"\nyield_stress = \"275 MPa\"\npoisson_ratio = 0.5\n"
    );
    assert_bad_deck(&deck, 12, "poisson_ratio");
}

#[test]
fn missing_deck_file_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let o = didymos(&["check", "nowhere.toml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("nowhere.toml"));
}

#[test]
fn check_prints_resolved_deck_in_si_with_overrides() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.toml"), GOOD).unwrap();
    let o = didymos(
        &["check", "deck.toml", "--set", "run.end_time=400 us"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    // 400 us = 4e-4 s; Stickle et al. (2020) Table 2 rho0 = 2.703 g/cm^3 = 2703 kg/m^3.
    let resolved: toml::Value = toml::from_str(&out).expect("resolved deck is TOML");
    let t = resolved["run"]["end_time"].as_float().unwrap();
    assert!((t - 4.0e-4).abs() < 1e-18, "end_time {t}");
    let rho0 = resolved["materials"][0]["eos"]["rho0"].as_float().unwrap();
    assert!((rho0 - 2703.0).abs() < 1e-9, "rho0 {rho0}");
}

#[test]
fn unknown_override_path_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.toml"), GOOD).unwrap();
    let o = didymos(&["check", "deck.toml", "--set", "run.wibble=3"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("wibble"), "{}", stderr(&o));
}

#[test]
fn hugoniot_symmetric_impact_and_files() {
    let dir = tempfile::tempdir().unwrap();
    let o = didymos(
        &["hugoniot", "al6061-mg", "--impact", "5 km/s", "--out", "h"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    // Symmetric Al-6061 impact at 5 km/s: u_p = 2.5 km/s, P = 58.4 GPa (Rankine–Hugoniot with
    // Stickle et al. 2020 Table 2 parameters). The impact row follows the "Symmetric impact" line.
    let impact_row = out
        .lines()
        .skip_while(|l| !l.starts_with("Symmetric impact"))
        .nth(2)
        .expect("impact row");
    let cols: Vec<f64> = impact_row
        .split_whitespace()
        .map(|c| c.parse().unwrap())
        .collect();
    assert!((cols[0] - 2.5).abs() < 1e-6, "u_p {impact_row}");
    assert!((cols[2] - 58.4).abs() / 58.4 < 3e-3, "P {impact_row}");
    for f in ["hugoniot.csv", "hugoniot.h5", "hugoniot.png"] {
        let p = dir.path().join("h").join(f);
        assert!(
            p.metadata().map(|m| m.len() > 100).unwrap_or(false),
            "{f} written"
        );
    }
    let csv = std::fs::read_to_string(dir.path().join("h/hugoniot.csv")).unwrap();
    assert!(csv.starts_with("up[m/s],us[m/s],p[Pa],rho[kg/m^3],e[J/kg],t[K]"));
}

#[test]
fn hugoniot_unknown_material_lists_library() {
    let dir = tempfile::tempdir().unwrap();
    let o = didymos(&["hugoniot", "kryptonite", "--no-files"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("al6061-mg"), "{}", stderr(&o));
}

#[test]
fn hugoniot_bad_velocity_unit() {
    let dir = tempfile::tempdir().unwrap();
    let o = didymos(
        &["hugoniot", "al6061-mg", "--impact", "5 GPa", "--no-files"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("velocity"), "{}", stderr(&o));
}

#[test]
fn unavailable_commands_say_so() {
    let dir = tempfile::tempdir().unwrap();
    // Cases whose models are not in this build: exit 3, saying so and naming the runnable ones.
    for args in [
        vec!["run", "case2"],
        vec!["converge", "case3", "--cppr", "5"],
    ] {
        let o = didymos(&args, dir.path());
        assert_eq!(o.status.code(), Some(3), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("case1a, case1b, case1a-prime"),
            "{}",
            stderr(&o)
        );
    }
    // Bad input: a resolution the base mesh cannot give, a directory without a run, a time
    // that is not one. Exit 2, nothing run.
    for (args, part) in [
        (
            vec!["run", "case1a", "--cppr", "7"],
            "expected one of 5, 10, 20, 40, 80",
        ),
        (vec!["compare", "out/case1a"], "summary.json"),
        (vec!["converge", "case1a", "--at", "5 m"], "--at"),
        (vec!["run", "sod.toml", "--cppr", "5"], "deck"),
    ] {
        let o = didymos(&args, dir.path());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(part), "{args:?}: {}", stderr(&o));
    }
    // Restart is available: a missing checkpoint is bad input (exit 2) naming the file.
    let o = didymos(&["restart", "checkpoint_000001.ckpt"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("checkpoint_000001.ckpt"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn cases_lists_the_benchmark() {
    let dir = tempfile::tempdir().unwrap();
    let o = didymos(&["cases"], dir.path());
    assert_eq!(o.status.code(), Some(0));
    for c in [
        "case1a",
        "case1b",
        "case1a-prime",
        "case2",
        "case3",
        "case4",
    ] {
        assert!(stdout(&o).contains(c), "{c}");
    }
}
