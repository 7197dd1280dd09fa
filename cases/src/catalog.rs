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
    /// Whether `--cppr` places the block grid off the target surface ([`surface_offset`]).
    pub offset_grid: bool,
    /// The mesh extent `--cppr` writes into the deck (the deck's `mesh.cells` must fit it).
    pub domain: Domain,
}

/// The extent of a benchmark deck's mesh, m, before [`surface_offset`] moves it down: r from
/// the axis to `r`, z over `z` with the target surface at z = 0 on a base-block boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// Radial extent, m.
    pub r: f64,
    /// Axial extent (bottom, top), m.
    pub z: [f64; 2],
}

/// Cells per projectile radius of the benchmark decks' base mesh: `--cppr N` asks for
/// log2(N / BASE_CPPR) levels above it.
pub const BASE_CPPR: f64 = 1.25;

/// Resolutions `--cppr` accepts: BASE_CPPR × 2^L for L = 1 to the deck's level limit.
pub const CPPR_CHOICES: [u32; 5] = [5, 10, 20, 40, 80];

/// Base cell of the benchmark decks, m (1.25 cells per 0.3175 cm projectile radius).
pub const BASE_CELL: f64 = 0.254e-2;

/// Cells per block edge in the benchmark decks.
pub const BLOCK_CELLS: u32 = 8;

/// The domain of a crater that stops early (Case 1a′, about 1.2 cm deep and 2.3 cm wide):
/// 40 base cells in r (10.16 cm), 48 of target below the surface and 16 of gas above.
pub const SMALL_DOMAIN: Domain = Domain {
    r: 10.16e-2,
    z: [-12.192e-2, 4.064e-2],
};

/// The domain of the strengthless cases, whose craters still grow at 400 µs (about 5 cm deep
/// and 4.6 cm in radius): twice [`SMALL_DOMAIN`]'s target in r and depth, 80 base cells in r
/// (20.32 cm) and 96 of target (24.384 cm), so that the slow flow under and beside the crater
/// is not drained by the outflow sides (decision note 0020); the same 16 cells of gas.
pub const HALF_SPACE_DOMAIN: Domain = Domain {
    r: 20.32e-2,
    z: [-24.384e-2, 4.064e-2],
};

/// How far below the surface (z = 0) the benchmark domain's block grid is moved at `levels`
/// levels of refinement, m: half a block of the level below the finest (four of its cells),
/// so that the flat target surface lies inside one row of that level's blocks, which refine
/// into a single row of finest blocks. With the surface on a block boundary the interface tags
/// of both rows refine, and the undisturbed surface alone holds twice the finest cells
/// (decision note 0017). The offset is a whole number of finest cells (eight), so the finest
/// mesh still has a face on the surface, as without it.
pub fn surface_offset(levels: u32) -> f64 {
    let below_finest = BASE_CELL / f64::from(1u32 << levels.saturating_sub(1));
    0.5 * f64::from(BLOCK_CELLS) * below_finest
}

/// The `--set` overrides that give a benchmark deck `cppr` cells per projectile radius at the
/// finest level (shocks followed one level below it; with `offset_grid` the domain's block grid
/// placed by [`surface_offset`], without it the surface on a block boundary), or why `cppr` is
/// not available.
pub fn cppr_overrides(cppr: u32, case: &CaseInfo) -> Result<Vec<String>, String> {
    if !CPPR_CHOICES.contains(&cppr) {
        return Err(format!(
            "--cppr {cppr}: expected one of {} (the base mesh has {BASE_CPPR} cells per \
             projectile radius and each level halves the cell)",
            CPPR_CHOICES.map(|c| c.to_string()).join(", ")
        ));
    }
    let level = (f64::from(cppr) / BASE_CPPR).log2().round() as u32;
    let s = if case.offset_grid {
        surface_offset(level)
    } else {
        0.0
    };
    // In µm, which the offsets (multiples of 2^-k of 2.54 mm down to 80 cppr) are exact in.
    let um = |x: f64| format!("\"{} um\"", (x * 1e6 * 1e4).round() / 1e4);
    Ok(vec![
        format!("amr.max_level={level}"),
        format!("amr.shock_level={}", level - 1),
        format!("mesh.lo=[\"0 cm\", {}]", um(case.domain.z[0] - s)),
        format!(
            "mesh.hi=[{}, {}]",
            um(case.domain.r),
            um(case.domain.z[1] - s)
        ),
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
        offset_grid: true,
        domain: HALF_SPACE_DOMAIN,
    },
    CaseInfo {
        name: "case1b",
        summary: "basalt sphere into basalt half-space, 5 km/s, Tillotson, no strength",
        runnable: true,
        deck: Some(include_str!("../decks/benchmark/case1b.toml")),
        offset_grid: true,
        domain: HALF_SPACE_DOMAIN,
    },
    CaseInfo {
        name: "case1a-prime",
        summary: "as case1a with von Mises strength, Y = 275 MPa",
        runnable: true,
        deck: Some(include_str!("../decks/benchmark/case1a-prime.toml")),
        // With strength the thinner finest strip along the free surface (coarse–fine faces
        // eight finest cells below it) tangled a far-field surface cell at 63.5 µs at 10 cppr;
        // with the surface on a block boundary the run passes 70 µs (decision note 0017).
        offset_grid: false,
        domain: SMALL_DOMAIN,
    },
    CaseInfo {
        name: "case2",
        summary: "basalt into basalt, 5 km/s, pressure-dependent strength and damage",
        runnable: false,
        deck: None,
        offset_grid: false,
        domain: SMALL_DOMAIN,
    },
    CaseInfo {
        name: "case3",
        summary: "basalt into porous basalt (20, 45, 60 %), 5 km/s, strength, damage, porosity",
        runnable: false,
        deck: None,
        offset_grid: false,
        domain: SMALL_DOMAIN,
    },
    CaseInfo {
        name: "case4",
        summary: "basalt into a 30 cm basalt sphere, 5 km/s: finite target size",
        runnable: false,
        deck: None,
        offset_grid: false,
        domain: SMALL_DOMAIN,
    },
];

/// Looks a case up by name.
pub fn find(name: &str) -> Option<&'static CaseInfo> {
    CASES.iter().find(|c| c.name == name)
}
