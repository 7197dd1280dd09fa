//! One test per class of deck error. Each asserts the kind, the exact line and column (counted
//! by hand from the deck text beside it, 1-based, columns in characters), the key path, and
//! that the displayed message says what was expected.

use didymos_io::deck::{load_deck, parse_deck, DeckError, DeckErrorKind};
use didymos_physics::materials;

fn error(text: &str) -> DeckError {
    match parse_deck("deck.toml", text, &[]) {
        Ok(d) => panic!("expected an error, got {d:?}"),
        Err(e) => e,
    }
}

/// Checks the kind, `deck.toml:line:col: key: ` at the start of the message, and that every
/// one of `parts` appears in it.
fn check(
    e: &DeckError,
    kind: DeckErrorKind,
    (line, col): (u32, u32),
    key: Option<&str>,
    parts: &[&str],
) {
    let shown = e.to_string();
    assert_eq!(e.kind, kind, "{shown}");
    assert_eq!((e.line, e.column), (Some(line), Some(col)), "{shown}");
    assert_eq!(e.key.as_deref(), key, "{shown}");
    assert_eq!(e.set_arg, None, "{shown}");
    let prefix = match key {
        Some(k) => format!("deck.toml:{line}:{col}: {k}: "),
        None => format!("deck.toml:{line}:{col}: "),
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
fn toml_syntax_error() {
    // Line 3: the second `=` is column 12.
    let e = error("version = 1\n[run]\nend_time = = 5\n");
    check(
        &e,
        DeckErrorKind::Syntax,
        (3, 12),
        None,
        &["TOML syntax error", "expected"],
    );

    // Line 3: the string is still open at the end of the line, column 14.
    let e = error("version = 1\n[run]\nname = \"al-al\n");
    check(
        &e,
        DeckErrorKind::Syntax,
        (3, 14),
        None,
        &["TOML syntax error", "string"],
    );
}

#[test]
fn unknown_key_top_level() {
    // Line 3, `crater` inside the brackets: column 2 (a section of a later release).
    let e = error("version = 1\n\n[crater]\nthreshold = 0.5\n");
    check(
        &e,
        DeckErrorKind::UnknownKey,
        (3, 2),
        Some("crater"),
        &[
            "unknown key `crater`",
            "expected one of `version`, `run`, `mesh`, `boundaries`, `hydro`, `materials`, \
             `regions`, `output`, `amr`",
        ],
    );
    // A misspelt top-level value key, line 2 column 1.
    let e = error("version = 1\nend_time = 5\n");
    check(
        &e,
        DeckErrorKind::UnknownKey,
        (2, 1),
        Some("end_time"),
        &["`run`"],
    );
}

#[test]
fn unknown_key_nested() {
    let deck = "\
version = 1
[[materials]]
name = \"projectile\"
library = \"al6061-mg\"
[materials.strength]
type = \"von_mises\"
yeild_stress = \"275 MPa\"
poisson_ratio = 0.33
";
    check(
        &error(deck),
        DeckErrorKind::UnknownKey,
        (7, 1),
        Some("materials[0].strength.yeild_stress"),
        &[
            "unknown key `yeild_stress`",
            "`yield_stress`",
            "`poisson_ratio`",
        ],
    );

    // Inside an explicit EOS of the second material, with `type` written last: line 9.
    let deck = "\
version = 1
[[materials]]
name = \"projectile\"
library = \"al6061-mg\"
[[materials]]
name = \"gas\"
[materials.eos]
gamma = 1.4
rho_0 = 1.2
type = \"ideal_gas\"
";
    check(
        &error(deck),
        DeckErrorKind::UnknownKey,
        (9, 1),
        Some("materials[1].eos.rho_0"),
        &["unknown key `rho_0`", "`rho0`"],
    );

    // A `type = "none"` strength takes no parameters; inline table, `x` at column 29.
    let deck = "\
version = 1
[[materials]]
name = \"a\"
library = \"al6061-mg\"
strength = { type = \"none\", x = 1 }
";
    check(
        &error(deck),
        DeckErrorKind::UnknownKey,
        (5, 29),
        Some("materials[0].strength.x"),
        &["unknown key `x`", "no keys besides `type`"],
    );
}

#[test]
fn missing_required_key() {
    // Points at the table that should hold the key: `[materials.strength]`, line 5.
    let deck = "\
version = 1
[[materials]]
name = \"projectile\"
library = \"al6061-mg\"
[materials.strength]
type = \"von_mises\"
poisson_ratio = 0.33
";
    check(
        &error(deck),
        DeckErrorKind::MissingKey,
        (5, 1),
        Some("materials[0].strength.yield_stress"),
        &["missing required key `yield_stress`"],
    );

    // A material without a name: its `[[materials]]` header, line 4.
    let deck = "version = 1\n[run]\nname = \"x\"\n[[materials]]\nlibrary = \"al6061-mg\"\n";
    check(
        &error(deck),
        DeckErrorKind::MissingKey,
        (4, 1),
        Some("materials[0].name"),
        &["missing required key `name`"],
    );

    // No version at all: the top of the file.
    check(
        &error("[run]\nname = \"x\"\n"),
        DeckErrorKind::MissingKey,
        (1, 1),
        Some("version"),
        &["missing required key `version`", "expected `version = 1`"],
    );

    // An EOS table without `type`, line 4.
    let deck = "version = 1\n[[materials]]\nname = \"a\"\n[materials.eos]\nrho0 = 1.2\n";
    check(
        &error(deck),
        DeckErrorKind::MissingKey,
        (4, 1),
        Some("materials[0].eos.type"),
        &["missing required key `type`"],
    );

    // von_mises with neither elastic constant: the (inline) strength table, column 12.
    let deck = "\
version = 1
[[materials]]
name = \"a\"
library = \"al6061-mg\"
strength = { type = \"von_mises\", yield_stress = \"275 MPa\" }
";
    check(
        &error(deck),
        DeckErrorKind::MissingKey,
        (5, 12),
        Some("materials[0].strength.poisson_ratio"),
        &["`poisson_ratio`", "`shear_modulus`"],
    );
}

#[test]
fn wrong_type() {
    // `5` at line 3, column 8.
    let e = error("version = 1\n[[materials]]\nname = 5\nlibrary = \"al6061-mg\"\n");
    check(
        &e,
        DeckErrorKind::WrongType,
        (3, 8),
        Some("materials[0].name"),
        &["expected a string, got integer `5`"],
    );
    // A quantity given as a boolean: `true` at column 12.
    let e = error("version = 1\n[run]\nend_time = true\n");
    check(
        &e,
        DeckErrorKind::WrongType,
        (3, 12),
        Some("run.end_time"),
        &["expected a time", "got true"],
    );
}

#[test]
fn unit_of_the_wrong_dimension() {
    // `"5 km/s"` starts at column 12 of line 3.
    let e = error("version = 1\n[run]\nend_time = \"5 km/s\"\n");
    check(
        &e,
        DeckErrorKind::WrongUnit,
        (3, 12),
        Some("run.end_time"),
        &["`5 km/s`", "a time is expected", "\"100 us\""],
    );

    let deck = "\
version = 1
[[materials]]
name = \"target\"
[materials.eos]
type = \"mie_gruneisen\"
rho0 = \"2.703 g/cm^3\"
c0 = \"5.22 GPa\"
";
    check(
        &error(deck),
        DeckErrorKind::WrongUnit,
        (7, 6),
        Some("materials[0].eos.c0"),
        &["`5.22 GPa`", "a velocity is expected"],
    );
}

#[test]
fn unknown_unit() {
    let deck = "\
version = 1
[[materials]]
name = \"target\"
[materials.eos]
type = \"mie_gruneisen\"
rho0 = \"2.703 g/cm^3\"
c0 = \"5.22 furlongs/s\"
";
    check(
        &error(deck),
        DeckErrorKind::UnknownUnit,
        (7, 6),
        Some("materials[0].eos.c0"),
        &["unknown unit `furlongs`", "known: m, g, s"],
    );
}

const MG_TARGET: &str = "\
version = 1
[[materials]]
name = \"target\"
[materials.eos]
type = \"mie_gruneisen\"
rho0 = \"-2.7 g/cm^3\"
c0 = \"5.22 km/s\"
s = 1.37
gamma0 = 1.97
cv = \"1.07e11 erg/g/eV\"
";

fn strength_deck(strength: &str) -> String {
    format!(
        "version = 1\n[[materials]]\nname = \"projectile\"\nlibrary = \"al6061-mg\"\n\
         [materials.strength]\ntype = \"von_mises\"\n{strength}"
    )
}

#[test]
fn unphysical_values() {
    // Negative density: the value at line 6, column 8; the message gives the SI value and
    // the value as written.
    check(
        &error(MG_TARGET),
        DeckErrorKind::Unphysical,
        (6, 8),
        Some("materials[0].eos.rho0"),
        &[
            "reference density must be positive",
            "-2700",
            "\"-2.7 g/cm^3\"",
        ],
    );

    // Poisson ratio at the upper bound 0.5 (excluded): line 8, column 17.
    let deck = strength_deck("yield_stress = \"275 MPa\"\npoisson_ratio = 0.5\n");
    check(
        &error(&deck),
        DeckErrorKind::Unphysical,
        (8, 17),
        Some("materials[0].strength.poisson_ratio"),
        &["Poisson ratio in the open interval (-1, 0.5)", "got 0.5"],
    );

    // Yield stress zero and negative: line 7, column 16.
    for (text, si) in [("0 MPa", "got 0 Pa"), ("-275 MPa", "got -275000000 Pa")] {
        let deck = strength_deck(&format!(
            "yield_stress = \"{text}\"\npoisson_ratio = 0.33\n"
        ));
        check(
            &error(&deck),
            DeckErrorKind::Unphysical,
            (7, 16),
            Some("materials[0].strength.yield_stress"),
            &["yield stress > 0", si, text],
        );
    }

    // A negative tensile strength: line 9, column 20; a length where a pressure belongs is a
    // unit error at the same place.
    let deck = strength_deck(
        "yield_stress = \"275 MPa\"\npoisson_ratio = 0.33\ntensile_strength = \"-5 MPa\"\n",
    );
    check(
        &error(&deck),
        DeckErrorKind::Unphysical,
        (9, 20),
        Some("materials[0].strength.tensile_strength"),
        &["tensile strength >= 0", "got -5000000 Pa", "\"-5 MPa\""],
    );
    let deck = strength_deck(
        "yield_stress = \"275 MPa\"\npoisson_ratio = 0.33\ntensile_strength = \"5 cm\"\n",
    );
    let e = error(&deck);
    assert_eq!(e.kind, DeckErrorKind::WrongUnit, "{e}");
    assert_eq!((e.line, e.column), (Some(9), Some(20)), "{e}");

    // A negative end time, line 3 column 12; a non-finite one likewise.
    check(
        &error("version = 1\n[run]\nend_time = \"-1 us\"\n"),
        DeckErrorKind::Unphysical,
        (3, 12),
        Some("run.end_time"),
        &["end time > 0", "\"-1 us\""],
    );
    check(
        &error("version = 1\n[run]\nend_time = nan\n"),
        DeckErrorKind::Unphysical,
        (3, 12),
        Some("run.end_time"),
        &["finite time"],
    );

    // Inside an inline table: the value starts at column 49.
    let deck = "\
version = 1
[[materials]]
name = \"a\"
library = \"al6061-mg\"
strength = { type = \"von_mises\", yield_stress = \"-1 MPa\", poisson_ratio = 0.3 }
";
    check(
        &error(deck),
        DeckErrorKind::Unphysical,
        (5, 49),
        Some("materials[0].strength.yield_stress"),
        &["yield stress > 0"],
    );
}

#[test]
fn unknown_material_name() {
    // `"al6061-mgg"` at line 4, column 11; the message lists every library name.
    let e = error("version = 1\n[[materials]]\nname = \"p\"\nlibrary = \"al6061-mgg\"\n");
    check(
        &e,
        DeckErrorKind::UnknownMaterial,
        (4, 11),
        Some("materials[0].library"),
        &["unknown library material `al6061-mgg`", "known:"],
    );
    for name in materials::names() {
        assert!(e.message.contains(&format!("`{name}`")), "{name}: {e}");
    }
}

#[test]
fn unknown_model_type() {
    let e = error(
        "version = 1\n[[materials]]\nname = \"a\"\n[materials.eos]\ntype = \"mie_gruneisn\"\n",
    );
    check(
        &e,
        DeckErrorKind::UnknownVariant,
        (5, 8),
        Some("materials[0].eos.type"),
        &[
            "unknown model type `mie_gruneisn`",
            "`mie_gruneisen`",
            "`tillotson`",
        ],
    );
}

#[test]
fn wrong_version() {
    check(
        &error("version = 2\n"),
        DeckErrorKind::Version,
        (1, 11),
        Some("version"),
        &["unsupported deck version 2", "reads version 1"],
    );
    check(
        &error("version = \"1\"\n"),
        DeckErrorKind::WrongType,
        (1, 11),
        Some("version"),
        &["expected the integer deck version 1", "got \"1\""],
    );
}

#[test]
fn library_and_eos_both_or_neither() {
    let deck = "\
version = 1
[[materials]]
name = \"projectile\"
library = \"al6061-mg\"
[materials.eos]
type = \"ideal_gas\"
gamma = 1.4
rho0 = 1.2
cv = 718
";
    check(
        &error(deck),
        DeckErrorKind::Conflict,
        (4, 11),
        Some("materials[0].library"),
        &[
            "`projectile`",
            "both `library` and `eos`",
            "expected one of them",
        ],
    );

    let deck = "version = 1\n[[materials]]\nname = \"projectile\"\n";
    check(
        &error(deck),
        DeckErrorKind::MissingKey,
        (2, 1),
        Some("materials[0].eos"),
        &["`projectile`", "neither `library` nor `eos`"],
    );
}

#[test]
fn duplicate_material_name() {
    let deck = "\
version = 1
[[materials]]
name = \"a\"
library = \"air\"
[[materials]]
name = \"a\"
library = \"al6061-mg\"
";
    check(
        &error(deck),
        DeckErrorKind::Conflict,
        (6, 8),
        Some("materials[1].name"),
        &["`a` is already used by materials[0]"],
    );
}

#[test]
fn missing_file_names_the_path() {
    let dir = match tempfile::tempdir() {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let path = dir.path().join("no-such-deck.toml");
    let e = match load_deck(&path, &[]) {
        Ok(d) => panic!("{d:?}"),
        Err(e) => e,
    };
    assert_eq!(e.kind, DeckErrorKind::Io);
    assert_eq!(e.file, path.display().to_string());
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("{}: cannot read the deck", path.display())),
        "{shown}"
    );
}
