//! `--set path.to.key=value` overrides: precedence, unit strings, adding keys, and the errors
//! for unknown paths and malformed arguments (attributed to the `--set` argument, not a line).

use didymos_io::deck::{parse_deck, Deck, DeckError, DeckErrorKind};
use didymos_physics::strength::StrengthSpec;

const BASE: &str = "\
version = 1
[run]
name = \"al-al\"

[[materials]]
name = \"projectile\"
library = \"al6061-mg\"
[materials.strength]
type = \"von_mises\"
yield_stress = \"275 MPa\"
poisson_ratio = 0.33

[[materials]]
name = \"target\"
library = \"al6061-tillotson\"
";

fn sets(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

fn deck(args: &[&str]) -> Deck {
    match parse_deck("deck.toml", BASE, &sets(args)) {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    }
}

fn error(args: &[&str]) -> DeckError {
    match parse_deck("deck.toml", BASE, &sets(args)) {
        Ok(d) => panic!("expected an error, got {d:?}"),
        Err(e) => e,
    }
}

fn yield_stress(d: &Deck, i: usize) -> f64 {
    match &d.materials[i].strength {
        StrengthSpec::VonMises(p) => p.yield_stress,
        other => panic!("{other:?}"),
    }
}

/// Relative difference; unit conversions are a product of two or three doubles, so a few
/// ulps (1e-15 relative) is the tolerance.
fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// An error attributed to `--set <arg>`: no line or column, and the argument in the message.
fn check_set(e: &DeckError, kind: DeckErrorKind, arg: &str, key: Option<&str>, parts: &[&str]) {
    let shown = e.to_string();
    assert_eq!(e.kind, kind, "{shown}");
    assert_eq!(e.set_arg.as_deref(), Some(arg), "{shown}");
    assert_eq!((e.line, e.column), (None, None), "{shown}");
    assert_eq!(e.key.as_deref(), key, "{shown}");
    let prefix = match key {
        Some(k) => format!("deck.toml: --set {arg}: {k}: "),
        None => format!("deck.toml: --set {arg}: "),
    };
    assert!(
        shown.starts_with(&prefix),
        "`{shown}` should start with `{prefix}`"
    );
    for p in parts {
        assert!(shown.contains(p), "`{p}` missing from `{shown}`");
    }
}

#[test]
fn override_takes_precedence_over_the_deck() {
    assert!(rel(yield_stress(&deck(&[]), 0), 2.75e8) < 1e-15);
    let d = deck(&["materials.0.strength.yield_stress=300 MPa"]);
    assert!(
        rel(yield_stress(&d, 0), 3.0e8) < 1e-15,
        "{}",
        yield_stress(&d, 0)
    );
    // The later of two overrides of one key wins.
    let d = deck(&["run.name=first", "run.name=second"]);
    assert_eq!(d.run.name, "second");
}

#[test]
fn unit_strings_plain_numbers_and_quoted_values() {
    // 100 us = 1e-4 s, unquoted, quoted, and as a plain SI number.
    for arg in [
        "run.end_time=100 us",
        "run.end_time=\"100 us\"",
        "run.end_time=1e-4",
    ] {
        let t = deck(&[arg]).run.end_time.unwrap_or(f64::NAN);
        assert!(rel(t, 1e-4) < 1e-15, "{arg}: {t}");
    }
    // 0.29 GPa = 2.9e8 Pa.
    let d = deck(&["materials.0.strength.yield_stress=\"0.29 GPa\""]);
    assert!(rel(yield_stress(&d, 0), 2.9e8) < 1e-15);
}

#[test]
fn override_adds_keys_the_deck_omits() {
    // `run.end_time` is absent from the deck.
    assert_eq!(deck(&[]).run.end_time, None);
    let t = deck(&["run.end_time=50 us"])
        .run
        .end_time
        .unwrap_or(f64::NAN);
    assert!(rel(t, 5e-5) < 1e-15, "{t}");

    // A whole strength table for the target, key by key and as an inline table.
    let by_key = deck(&[
        "materials.1.strength.type=von_mises",
        "materials.1.strength.yield_stress=1 GPa",
        "materials.1.strength.shear_modulus=26 GPa",
    ]);
    let inline = deck(&[
        "materials.1.strength={ type = \"von_mises\", yield_stress = \"1 GPa\", shear_modulus = \"26 GPa\" }",
    ]);
    assert_eq!(by_key, inline);
    assert!(rel(yield_stress(&by_key, 1), 1e9) < 1e-15);
    match &by_key.materials[1].strength {
        StrengthSpec::VonMises(p) => {
            assert!(rel(p.shear_modulus.unwrap_or(f64::NAN), 2.6e10) < 1e-15);
            assert_eq!(p.poisson_ratio, None);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unknown_override_paths_are_rejected() {
    check_set(
        &error(&["run.endtime=1"]),
        DeckErrorKind::UnknownKey,
        "run.endtime=1",
        Some("run.endtime"),
        &["unknown key `endtime`", "`end_time`"],
    );
    check_set(
        &error(&["crater.threshold=0.5"]),
        DeckErrorKind::UnknownKey,
        "crater.threshold=0.5",
        Some("crater"),
        &["unknown key `crater`", "`materials`", "`mesh`", "`amr`"],
    );
    check_set(
        &error(&["amr.maxlevel=4"]),
        DeckErrorKind::UnknownKey,
        "amr.maxlevel=4",
        Some("amr.maxlevel"),
        &["unknown key `maxlevel`", "`max_level`"],
    );
    check_set(
        &error(&["materials.0.strength.yeild_stress=1 GPa"]),
        DeckErrorKind::UnknownKey,
        "materials.0.strength.yeild_stress=1 GPa",
        Some("materials[0].strength.yeild_stress"),
        &["unknown key `yeild_stress`", "`yield_stress`"],
    );
}

#[test]
fn override_values_get_the_deck_checks() {
    check_set(
        &error(&["run.end_time=5 MPa"]),
        DeckErrorKind::WrongUnit,
        "run.end_time=5 MPa",
        Some("run.end_time"),
        &["`5 MPa`", "a time is expected"],
    );
    check_set(
        &error(&["materials.0.strength.poisson_ratio=0.5"]),
        DeckErrorKind::Unphysical,
        "materials.0.strength.poisson_ratio=0.5",
        Some("materials[0].strength.poisson_ratio"),
        &["(-1, 0.5)", "got 0.5"],
    );
    // The override creates a strength table that lacks its yield stress.
    check_set(
        &error(&["materials.1.strength.type=von_mises"]),
        DeckErrorKind::MissingKey,
        "materials.1.strength.type=von_mises",
        Some("materials[1].strength.yield_stress"),
        &["missing required key `yield_stress`"],
    );
    check_set(
        &error(&["materials.1.library=al6061"]),
        DeckErrorKind::UnknownMaterial,
        "materials.1.library=al6061",
        Some("materials[1].library"),
        &["unknown library material `al6061`", "`al6061-mg`"],
    );
}

#[test]
fn errors_elsewhere_still_point_into_the_file() {
    // The bad value is in the deck (line 3, column 12), not in the override.
    let text = "version = 1\n[run]\nend_time = \"5 kg\"\n";
    let e = match parse_deck("deck.toml", text, &sets(&["run.name=x"])) {
        Ok(d) => panic!("{d:?}"),
        Err(e) => e,
    };
    assert_eq!(e.kind, DeckErrorKind::WrongUnit, "{e}");
    assert_eq!(
        (e.line, e.column, e.set_arg.as_deref()),
        (Some(3), Some(12), None),
        "{e}"
    );
    assert!(
        e.to_string().starts_with("deck.toml:3:12: run.end_time: "),
        "{e}"
    );
}

#[test]
fn malformed_overrides() {
    let cases: [(&str, Option<&str>, &str); 7] = [
        ("run.end_time", None, "expected `path.to.key=value`"),
        ("=5", None, "key path before `=` is empty"),
        ("run..name=x", None, "empty key in path `run..name`"),
        ("0.name=x", None, "starts with an index"),
        ("run.0=1", Some("run[0]"), "`run` is a table, not an array"),
        (
            "run.name.0=1",
            Some("run.name[0]"),
            "`run.name` is a string, not an array",
        ),
        (
            "materials.name=x",
            Some("materials.name"),
            "select an element by number first, e.g. `materials.0.name`",
        ),
    ];
    for (arg, key, part) in cases {
        check_set(&error(&[arg]), DeckErrorKind::Override, arg, key, &[part]);
    }
    check_set(
        &error(&["materials.7.name=x"]),
        DeckErrorKind::Override,
        "materials.7.name=x",
        Some("materials[7].name"),
        &["index 7 is out of range: `materials` has 2 element(s)"],
    );
    check_set(
        &error(&["run.name.first=x"]),
        DeckErrorKind::Override,
        "run.name.first=x",
        Some("run.name.first"),
        &["`run.name` is a string, not a table"],
    );
}
