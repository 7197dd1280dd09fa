//! The benchmark cases of Stickle et al. (2020), Icarus 338, 113446: what each one is and
//! whether this build can run it. `didymos cases` prints this table.

/// One benchmark case.
#[derive(Clone, Copy, Debug)]
pub struct CaseInfo {
    /// Name used on the command line.
    pub name: &'static str,
    /// One-line description.
    pub summary: &'static str,
    /// Whether `didymos run <name>` works in this build.
    pub runnable: bool,
    /// The deck (TOML) of a runnable case, at its default resolution.
    pub deck: Option<&'static str>,
}

/// Cells per projectile radius of the benchmark decks' base mesh: `--cppr N` asks for
/// log2(N / BASE_CPPR) levels above it.
pub const BASE_CPPR: f64 = 1.25;

/// Resolutions `--cppr` accepts: BASE_CPPR × 2^L for L = 1 to the deck's level limit.
pub const CPPR_CHOICES: [u32; 5] = [5, 10, 20, 40, 80];

/// The `--set` overrides that give a benchmark deck `cppr` cells per projectile radius at the
/// finest level (shocks followed one level below it), or why `cppr` is not available.
pub fn cppr_overrides(cppr: u32) -> Result<Vec<String>, String> {
    if !CPPR_CHOICES.contains(&cppr) {
        return Err(format!(
            "--cppr {cppr}: expected one of {} (the base mesh has {BASE_CPPR} cells per \
             projectile radius and each level halves the cell)",
            CPPR_CHOICES.map(|c| c.to_string()).join(", ")
        ));
    }
    let level = (f64::from(cppr) / BASE_CPPR).log2().round() as u32;
    Ok(vec![
        format!("amr.max_level={level}"),
        format!("amr.shock_level={}", level - 1),
    ])
}

/// The benchmark cases, in the paper's order.
pub const CASES: &[CaseInfo] = &[
    CaseInfo {
        name: "case1a",
        summary:
            "Al-6061 sphere (0.635 cm) into Al-6061 half-space, 5 km/s, Mie-Gruneisen, no strength",
        runnable: true,
        deck: Some(include_str!("../decks/benchmark/case1a.toml")),
    },
    CaseInfo {
        name: "case1b",
        summary: "basalt sphere into basalt half-space, 5 km/s, Tillotson, no strength",
        runnable: true,
        deck: Some(include_str!("../decks/benchmark/case1b.toml")),
    },
    CaseInfo {
        name: "case1a-prime",
        summary: "as case1a with von Mises strength, Y = 275 MPa",
        runnable: true,
        deck: Some(include_str!("../decks/benchmark/case1a-prime.toml")),
    },
    CaseInfo {
        name: "case2",
        summary: "basalt into basalt, 5 km/s, pressure-dependent strength and damage",
        runnable: false,
        deck: None,
    },
    CaseInfo {
        name: "case3",
        summary: "basalt into porous basalt (20, 45, 60 %), 5 km/s, strength, damage, porosity",
        runnable: false,
        deck: None,
    },
    CaseInfo {
        name: "case4",
        summary: "basalt into a 30 cm basalt sphere, 5 km/s: finite target size",
        runnable: false,
        deck: None,
    },
];

/// Looks a case up by name.
pub fn find(name: &str) -> Option<&'static CaseInfo> {
    CASES.iter().find(|c| c.name == name)
}
