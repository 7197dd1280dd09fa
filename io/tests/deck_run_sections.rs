//! The sections a hydro run needs: `[mesh]`, `[boundaries]`, `[hydro]`, `[[regions]]`,
//! `[output]`, and the two run keys of `[[materials]]`.
//!
//! Complete decks are checked value by value against their SI figures (unit conversions by
//! hand: 1 cm = 1e-2 m, 1 km/s = 1e3 m/s, 1 us = 1e-6 s); every validation rule has a failing
//! deck whose error kind, line and column (counted by hand from the deck text, 1-based, columns
//! in characters), key and message are asserted; `--set` overrides of array elements; and the
//! resolved deck of full run decks reads back to an equal deck.

use didymos_amr::CoordSys;
use didymos_io::deck::{
    parse_deck, BoundarySide, Deck, DeckError, DeckErrorKind, HydroSpec, InflowSpec,
};
use didymos_physics::hydro::Closure;
use didymos_physics::shapes::Shape;
use didymos_physics::strength::YieldAveraging;

fn sets(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

fn parse(file: &str, text: &str, args: &[&str]) -> Deck {
    match parse_deck(file, text, &sets(args)) {
        Ok(d) => d,
        Err(e) => panic!("{e}\n--- deck ---\n{text}"),
    }
}

fn error(text: &str) -> DeckError {
    match parse_deck("deck.toml", text, &[]) {
        Ok(d) => panic!("expected an error, got {d:?}\n--- deck ---\n{text}"),
        Err(e) => e,
    }
}

fn set_error(text: &str, args: &[&str]) -> DeckError {
    match parse_deck("deck.toml", text, &sets(args)) {
        Ok(d) => panic!("expected an error, got {d:?}"),
        Err(e) => e,
    }
}

/// Relative difference. A unit conversion multiplies or divides two or three doubles, so a few
/// ulps (1e-15 relative) is the tolerance; 1e-12 where a constant is divided through.
fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            if *y == 0.0 {
                *x == 0.0
            } else {
                rel(*x, *y) < 1e-15
            }
        })
}

/// Checks the kind, `deck.toml:line:col: key: ` at the start of the message, and that every
/// one of `parts` appears in it.
fn check(e: &DeckError, kind: DeckErrorKind, (line, col): (u32, u32), key: &str, parts: &[&str]) {
    let shown = e.to_string();
    assert_eq!(e.kind, kind, "{shown}");
    assert_eq!((e.line, e.column), (Some(line), Some(col)), "{shown}");
    assert_eq!(e.key.as_deref(), Some(key), "{shown}");
    assert_eq!(e.set_arg, None, "{shown}");
    let prefix = format!("deck.toml:{line}:{col}: {key}: ");
    assert!(
        shown.starts_with(&prefix),
        "`{shown}` should start with `{prefix}`"
    );
    for p in parts {
        assert!(shown.contains(p), "`{p}` missing from `{shown}`");
    }
}

/// An error attributed to `--set <arg>`.
fn check_set(e: &DeckError, kind: DeckErrorKind, arg: &str, key: &str, parts: &[&str]) {
    let shown = e.to_string();
    assert_eq!(e.kind, kind, "{shown}");
    assert_eq!(e.set_arg.as_deref(), Some(arg), "{shown}");
    assert_eq!((e.line, e.column), (None, None), "{shown}");
    assert_eq!(e.key.as_deref(), Some(key), "{shown}");
    assert!(
        shown.starts_with(&format!("deck.toml: --set {arg}: {key}: ")),
        "{shown}"
    );
    for p in parts {
        assert!(shown.contains(p), "`{p}` missing from `{shown}`");
    }
}

/// Stickle et al. (2020) Case 1a in r–z: an Al-6061 sphere of diameter 0.635 cm at 5 km/s
/// straight down (−z) onto an Al-6061 half-space (a box reaching to the mesh edges), in a
/// 100 µbar background gas, outflow all round and the axis reflecting.
const RZ_IMPACT: &str = r#"version = 1

[run]
name = "case1a-rz"
end_time = "100 us"

[mesh]
geometry = "axisymmetric"
lo = [0, "-4 cm"]
hi = ["4 cm", "2 cm"]
cells = [128, 192]

[boundaries]
x_hi = "outflow"
y_lo = { type = "outflow" }
y_hi = "outflow"

[[materials]]
name = "gas"
library = "background-gas"
background = true

[[materials]]
name = "target"
library = "al6061-mg"

[[materials]]
name = "projectile"
library = "al6061-mg"
shock_slope = 1.37

[[regions]]
material = "gas"

[[regions]]
material = "target"
geometry = { shape = "box", lo = [0, "-4 cm"], hi = ["4 cm", 0] }

[[regions]]
material = "projectile"
velocity = [0, "-5 km/s"]
[regions.geometry]
radius = "0.3175 cm"
shape = "sphere"
centre = [0, "0.3175 cm"]

[output]
plot_interval = "10 us"
"#;

#[test]
fn rz_impact_deck_parses_to_si() {
    let d = parse("case1a.toml", RZ_IMPACT, &[]);
    assert_eq!(d.dimension(), Some(2));
    // 100 us = 1e-4 s.
    assert!(rel(d.run.end_time.unwrap_or(f64::NAN), 1e-4) < 1e-15);

    let Some(mesh) = &d.mesh else {
        panic!("no mesh")
    };
    assert_eq!(mesh.geometry, CoordSys::Axisymmetric);
    // 4 cm = 0.04 m, 2 cm = 0.02 m.
    assert!(close(&mesh.lo, &[0.0, -0.04]), "{:?}", mesh.lo);
    assert!(close(&mesh.hi, &[0.04, 0.02]), "{:?}", mesh.hi);
    assert_eq!(mesh.cells, vec![128, 192]);
    // Default block: min(32, cells), which divides 128 and 192.
    assert_eq!(mesh.block, vec![32, 32]);
    // 0.04 m / 128 = 3.125e-4 m, 0.06 m / 192 = 3.125e-4 m: 10.16 cells per projectile radius.
    assert!(close(&mesh.cell_size(), &[3.125e-4, 3.125e-4]));

    // The axis (x_lo, r = 0) is reflecting without being asked; the rest outflow.
    let b = &d.boundaries;
    assert_eq!(b.x_lo, BoundarySide::Reflecting);
    for side in [&b.x_hi, &b.y_lo, &b.y_hi, &b.z_lo, &b.z_hi] {
        assert_eq!(*side, BoundarySide::Outflow);
    }

    // [hydro] absent: the solver's defaults; the fill's speed cap defaults to the fastest
    // region's initial speed (the 5 km/s projectile).
    assert_eq!(
        d.hydro,
        HydroSpec {
            closure: Closure::Compressibility,
            mixed_cell_yield: YieldAveraging::AllMaterials,
            cfl: 0.45,
            max_volume_change: 0.2,
            dt_growth: 1.1,
            dt_start_fraction: 0.1,
            passive_fraction: 1e-6,
            fill_speed_cap: Some(5000.0),
        }
    );

    let names: Vec<&str> = d.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["gas", "target", "projectile"]);
    assert_eq!(
        d.materials.iter().map(|m| m.background).collect::<Vec<_>>(),
        [true, false, false]
    );
    assert_eq!(d.materials[1].shock_slope, None);
    assert_eq!(d.materials[2].shock_slope, Some(1.37));
    assert_eq!(d.material_index("projectile"), Some(2));

    assert_eq!(d.regions.len(), 3);
    let [gas, target, projectile] = &d.regions[..] else {
        panic!("{:?}", d.regions)
    };
    // Background gas at its reference density: 100 µbar · 4 g/mol / (R · 293.15 K) with
    // R = 8.314462618 J/(mol K) (CODATA 2018) = 1.64110325833113e-5 kg/m³ (computed
    // independently in 30-digit decimal arithmetic).
    assert_eq!(gas.material, "gas");
    assert_eq!(gas.geometry, None);
    assert!(rel(gas.density.unwrap_or(f64::NAN), 1.64110325833113e-5) < 1e-12);
    assert_eq!(gas.velocity, vec![0.0, 0.0]);
    assert_eq!(gas.samples, 4);
    assert_eq!(
        (
            gas.energy,
            gas.temperature,
            gas.pressure,
            gas.deposit_energy
        ),
        (None, None, None, None)
    );

    // Target box: 0 ≤ r ≤ 4 cm, −4 cm ≤ z ≤ 0, Al-6061 at 2.703 g/cm³ = 2703 kg/m³ (Stickle
    // et al. 2020 Table 2).
    match &target.geometry {
        Some(Shape::Box { lo, hi }) => {
            assert!(close(lo, &[0.0, -0.04, 0.0]), "{lo:?}");
            assert!(close(hi, &[0.04, 0.0, 0.0]), "{hi:?}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(target.density, Some(2703.0));

    // Projectile: radius 0.3175 cm = 3.175e-3 m (diameter 0.635 cm), centred one radius above
    // the surface on the axis, at −5 km/s = −5000 m/s along z.
    match &projectile.geometry {
        Some(Shape::Sphere { centre, radius }) => {
            assert!(close(centre, &[0.0, 3.175e-3, 0.0]), "{centre:?}");
            assert!(rel(*radius, 3.175e-3) < 1e-15, "{radius}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(projectile.velocity, vec![0.0, -5000.0]);
    assert_eq!(projectile.radial_velocity, None);
    assert!(projectile.radial_origin.is_empty());

    // Output: default directory from the run name, 200 history rows over 100 us = 5e-7 s,
    // plots every 10 us = 1e-5 s.
    assert_eq!(d.output.directory.as_deref(), Some("out/case1a-rz"));
    assert!(rel(d.output.history_interval.unwrap_or(f64::NAN), 5e-7) < 1e-15);
    assert!(rel(d.output.plot_interval.unwrap_or(f64::NAN), 1e-5) < 1e-15);
}

const PLANAR_BLAST: &str = r#"version = 1
[run]
name = "blast"
end_time = "1 ms"
[mesh]
lo = ["-1 m", "-1 m"]
hi = ["1 m", "1 m"]
cells = [64, 100]
block = [16, 20]
[boundaries]
x_lo = "periodic"
x_hi = "periodic"
y_lo = { type = "inflow", material = "air", velocity = [0, "340 m/s"], temperature = "300 K" }
y_hi = "reflecting"
[hydro]
closure = "pressure_equilibrium"
mixed_cell_yield = "strength_bearing"
cfl = 0.3
[[materials]]
name = "air"
library = "air"
background = true
[[regions]]
material = "air"
pressure = "1 bar"
[[regions]]
material = "air"
deposit_energy = "1 MJ/m"
geometry = { shape = "cylinder", centre = [0, 0], axis = [0, 0, 1], radius = "5 cm", half_length = "1 m" }
[output]
directory = "runs/blast"
history_interval = "1 us"
"#;

const NOH_1D: &str = r#"version = 1
[run]
end_time = "0.6 s"
[mesh]
lo = [0]
hi = [1]
cells = [100]
[[materials]]
name = "gas"
[materials.eos]
type = "ideal_gas"
gamma = 1.6666666666666667
rho0 = 1
cv = 1
[[regions]]
material = "gas"
radial_velocity = -1
energy = "1e-6 J/kg"
[[regions]]
material = "gas"
geometry = { shape = "box", lo = [0], hi = ["1 cm"] }
deposit_energy = "2 kJ/m^2"
"#;

/// `absorbing` is a plain side kind, as a string or a table, and resolves back to its name.
#[test]
fn absorbing_sides_parse_and_resolve() {
    let text = RZ_IMPACT
        .replace("x_hi = \"outflow\"", "x_hi = \"absorbing\"")
        .replace(
            "y_lo = { type = \"outflow\" }",
            "y_lo = { type = \"absorbing\" }",
        );
    let d = parse("case1a.toml", &text, &[]);
    assert_eq!(d.boundaries.x_hi, BoundarySide::Absorbing);
    assert_eq!(d.boundaries.y_lo, BoundarySide::Absorbing);
    assert_eq!(d.boundaries.y_hi, BoundarySide::Outflow);
    let resolved = d.resolved_toml();
    assert!(resolved.contains("x_hi = \"absorbing\""), "{resolved}");
    let again = parse("resolved.toml", &resolved, &[]);
    assert_eq!(again.boundaries, d.boundaries);
}

#[test]
fn planar_and_one_d_decks_take_their_defaults() {
    let d = parse("blast.toml", PLANAR_BLAST, &[]);
    assert_eq!(d.dimension(), Some(2));
    let Some(mesh) = &d.mesh else {
        panic!("no mesh")
    };
    assert_eq!(mesh.geometry, CoordSys::Cartesian);
    assert_eq!(mesh.block, vec![16, 20]);
    assert_eq!(d.boundaries.x_lo, BoundarySide::Periodic);
    assert_eq!(d.boundaries.x_hi, BoundarySide::Periodic);
    assert_eq!(d.boundaries.y_hi, BoundarySide::Reflecting);
    // Inflow of air at its reference density, 1 bar · 28.97 g/mol / (R · 293.15 K)
    // = 1.18856903484632 kg/m³ (30-digit decimal arithmetic), at 340 m/s up, 300 K.
    match &d.boundaries.y_lo {
        BoundarySide::Inflow(InflowSpec {
            material,
            density,
            velocity,
            energy,
            temperature,
            pressure,
        }) => {
            assert_eq!(material, "air");
            assert!(rel(*density, 1.18856903484632) < 1e-12, "{density}");
            assert_eq!(velocity, &vec![0.0, 340.0]);
            assert_eq!(
                (*energy, *temperature, *pressure),
                (None, Some(300.0), None)
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(d.hydro.closure, Closure::PressureEquilibrium);
    assert_eq!(d.hydro.mixed_cell_yield, YieldAveraging::StrengthBearing);
    assert_eq!(d.hydro.cfl, 0.3);
    assert_eq!(d.hydro.dt_growth, 1.1);
    // 1 bar = 1e5 Pa; 1 MJ/m = 1e6 J per metre of depth.
    assert_eq!(d.regions[0].pressure, Some(1e5));
    assert_eq!(d.regions[1].deposit_energy, Some(1e6));
    assert_eq!(d.output.directory.as_deref(), Some("runs/blast"));
    // 1 us = 1e-6 s (given, not end_time / 200).
    assert!(rel(d.output.history_interval.unwrap_or(f64::NAN), 1e-6) < 1e-15);
    // Not given: end_time / 20 (1 ms / 20).
    assert!(rel(d.output.plot_interval.unwrap_or(f64::NAN), 5e-5) < 1e-15);

    let d = parse("decks/noh.toml", NOH_1D, &[]);
    assert_eq!(d.dimension(), Some(1));
    let Some(mesh) = &d.mesh else {
        panic!("no mesh")
    };
    // 100 cells: 32 does not divide them, the largest divisor up to 32 is 25.
    assert_eq!(mesh.block, vec![25]);
    let noh = &d.regions[0];
    assert_eq!(noh.radial_velocity, Some(-1.0));
    assert_eq!(noh.radial_origin, vec![0.0]);
    assert!(noh.velocity.is_empty());
    assert_eq!(noh.energy, Some(1e-6));
    assert_eq!(noh.density, Some(1.0));
    // 2 kJ/m^2 = 2000 J per square metre of cross-section.
    assert_eq!(d.regions[1].deposit_energy, Some(2000.0));
    assert_eq!(d.regions[1].velocity, vec![0.0]);
    // Name from the file stem; 0.6 s / 200 = 3e-3 s.
    assert_eq!(d.output.directory.as_deref(), Some("out/noh"));
    assert!(rel(d.output.history_interval.unwrap_or(f64::NAN), 3e-3) < 1e-15);

    // In r–z the deposited energy is per radian, in J.
    let rz = RZ_IMPACT.replace(
        "material = \"gas\"\n",
        "material = \"gas\"\ndeposit_energy = \"2 kJ\"\n",
    );
    let d = parse("sedov.toml", &rz, &[]);
    assert_eq!(d.regions[0].deposit_energy, Some(2000.0));
}

#[test]
fn output_cadence_in_cycles_replaces_the_default_in_time() {
    // Cycles only: no default interval in time for that output; the others keep theirs.
    let text = RZ_IMPACT.replace(
        "plot_interval = \"10 us\"\n",
        "plot_cycles = 50\ncheckpoint_cycles = 200\n",
    );
    let d = parse("c.toml", &text, &[]);
    assert_eq!(d.output.plot_cycles, Some(50));
    assert_eq!(d.output.checkpoint_cycles, Some(200));
    assert_eq!(d.output.history_cycles, None);
    assert_eq!(d.output.plot_interval, None);
    assert_eq!(d.output.checkpoint_interval, None);
    assert!(d.output.history_interval.is_some());
    // Both given: both kept (either one due writes).
    let text = RZ_IMPACT.replace(
        "plot_interval = \"10 us\"\n",
        "history_cycles = 10\nhistory_interval = \"1 us\"\n",
    );
    let d = parse("c.toml", &text, &[]);
    assert_eq!(d.output.history_cycles, Some(10));
    assert!(rel(d.output.history_interval.unwrap_or(f64::NAN), 1e-6) < 1e-15);
    // The resolved deck carries them and reads back to the same.
    let again = parse("c.toml", &d.resolved_toml(), &[]);
    assert_eq!(again.output, d.output);
}

#[test]
fn a_deck_without_a_mesh_still_reads_for_its_materials() {
    let d = parse(
        "m.toml",
        "version = 1\n[[materials]]\nname = \"al\"\nlibrary = \"al6061-mg\"\n",
        &[],
    );
    assert_eq!(d.dimension(), None);
    assert!(d.regions.is_empty());
    assert_eq!(d.boundaries.x_lo, BoundarySide::Outflow);
    assert_eq!(d.output.history_interval, None);
    assert_eq!(d.output.directory.as_deref(), Some("out/m"));
}

/// Lines 1–9 of the failing decks below: a run with an end time and two materials.
const MATS: &str = "\
version = 1
[run]
end_time = \"1 us\"
[[materials]]
name = \"gas\"
library = \"air\"
[[materials]]
name = \"al\"
library = \"al6061-mg\"
";

/// Lines 10–13: a planar 2-D mesh.
const MESH2: &str = "\
[mesh]
lo = [0, 0]
hi = [\"1 cm\", \"2 cm\"]
cells = [10, 20]
";

/// Lines 10–14: an r–z mesh with the axis on its low r side.
const MESH_RZ: &str = "\
[mesh]
geometry = \"axisymmetric\"
lo = [0, 0]
hi = [\"1 cm\", \"2 cm\"]
cells = [10, 20]
";

const GAS_REGION: &str = "[[regions]]\nmaterial = \"gas\"\n";

fn deck(parts: &[&str]) -> String {
    let mut s = MATS.to_string();
    for p in parts {
        s.push_str(p);
    }
    s
}

#[test]
fn mesh_errors() {
    use DeckErrorKind as K;
    let mesh = |lines: &str| deck(&["[mesh]\n", lines, GAS_REGION]);

    // Line 11, the array at column 6.
    check(
        &error(&mesh("lo = [0, 0, 0]\nhi = [1, 1, 1]\ncells = [4, 4, 4]\n")),
        K::Unsupported,
        (11, 6),
        "mesh.lo",
        &["3-D arrives in a later release", "1-D and 2-D"],
    );
    check(
        &error(&mesh("lo = []\nhi = []\ncells = []\n")),
        K::Mismatch,
        (11, 6),
        "mesh.lo",
        &["one value per axis", "empty"],
    );
    check(
        &error(&mesh("lo = [0, 0]\nhi = [\"1 cm\"]\ncells = [10, 20]\n")),
        K::Mismatch,
        (12, 6),
        "mesh.hi",
        &["expected 2 value(s), one per axis as `lo` has, got 1"],
    );
    // hi[1] = "-2 cm" starts at column 15 of line 12.
    check(
        &error(&mesh(
            "lo = [0, 0]\nhi = [\"1 cm\", \"-2 cm\"]\ncells = [10, 20]\n",
        )),
        K::Unphysical,
        (12, 15),
        "mesh.hi[1]",
        &[
            "expected hi > lo along axis 1",
            "lo = 0 m, hi = -0.02 m",
            "(from \"-2 cm\")",
        ],
    );
    // A unit error in one element is located to that element.
    check(
        &error(&mesh(
            "lo = [0, 0]\nhi = [\"1 cm\", \"2 kg\"]\ncells = [10, 20]\n",
        )),
        K::WrongUnit,
        (12, 15),
        "mesh.hi[1]",
        &["`2 kg`", "a length is expected"],
    );
    // cells[1] at column 14 of line 13.
    check(
        &error(&mesh("lo = [0, 0]\nhi = [1, 1]\ncells = [10, 0]\n")),
        K::Unphysical,
        (13, 14),
        "mesh.cells[1]",
        &["expected at least 1 cell along axis 1, got 0"],
    );
    check(
        &error(&mesh("lo = [0, 0]\nhi = [1, 1]\ncells = [10, 20.5]\n")),
        K::WrongType,
        (13, 14),
        "mesh.cells[1]",
        &["expected an integer", "20.5"],
    );
    // block[1] = 6 at column 13 of line 14; 20 cells: the message suggests 5.
    check(
        &error(&mesh(
            "lo = [0, 0]\nhi = [1, 1]\ncells = [10, 20]\nblock = [5, 6]\n",
        )),
        K::Mismatch,
        (14, 13),
        "mesh.block[1]",
        &[
            "a block of 6 cells does not divide the 20 cells along axis 1 (mesh.cells[1])",
            "e.g. 5",
        ],
    );
    check(
        &error(&mesh(
            "lo = [0, 0]\nhi = [1, 1]\ncells = [10, 20]\nblock = [5]\n",
        )),
        K::Mismatch,
        (14, 9),
        "mesh.block",
        &["expected 2 value(s)", "got 1"],
    );
    // 37 cells have no divisor from 4 to 32 for a default block.
    check(
        &error(&mesh("lo = [0, 0]\nhi = [1, 1]\ncells = [10, 37]\n")),
        K::Mismatch,
        (13, 14),
        "mesh.cells[1]",
        &["the 37 cells along axis 1", "give `mesh.block`", "e.g. 64"],
    );
    // r–z is 2-D only: `geometry` value at column 12 of line 11.
    check(
        &error(&mesh(
            "geometry = \"axisymmetric\"\nlo = [0]\nhi = [1]\ncells = [10]\n",
        )),
        K::Mismatch,
        (11, 12),
        "mesh.geometry",
        &["axisymmetric (r–z) mesh is 2-D", "1 value(s)"],
    );
    // r–z below the axis: lo[0] at column 7 of line 12.
    check(
        &error(&mesh(
            "geometry = \"axisymmetric\"\nlo = [\"-1 cm\", 0]\nhi = [1, 1]\ncells = [10, 20]\n",
        )),
        K::Unphysical,
        (12, 7),
        "mesh.lo[0]",
        &[
            "must not extend below the axis",
            "-0.01 m",
            "(from \"-1 cm\")",
        ],
    );
    check(
        &error(&mesh(
            "geometry = \"spherical\"\nlo = [0]\nhi = [1]\ncells = [10]\n",
        )),
        K::UnknownVariant,
        (11, 12),
        "mesh.geometry",
        &["unknown value `spherical`", "`cartesian`", "`axisymmetric`"],
    );
    // Missing `cells`: the [mesh] header, line 10.
    check(
        &error(&mesh("lo = [0]\nhi = [1]\n")),
        K::MissingKey,
        (10, 1),
        "mesh.cells",
        &["missing required key `cells`"],
    );
}

#[test]
fn a_mesh_needs_an_end_time_and_regions() {
    use DeckErrorKind as K;
    // No end time: the [run] table, line 2.
    let no_end = deck(&[MESH2, GAS_REGION]).replace("end_time = \"1 us\"", "name = \"x\"");
    check(
        &error(&no_end),
        K::MissingKey,
        (2, 1),
        "run.end_time",
        &["a run on a mesh needs `end_time`", "\"100 us\""],
    );
    // A mesh and no regions, regions and no mesh: the top-level table.
    check(
        &error(&deck(&[MESH2])),
        K::MissingKey,
        (1, 1),
        "regions",
        &["needs at least one [[regions]]"],
    );
    check(
        &error(&deck(&[GAS_REGION])),
        K::MissingKey,
        (1, 1),
        "mesh",
        &["[[regions]] are painted onto a mesh", "no [mesh]"],
    );
}

#[test]
fn boundary_errors() {
    use DeckErrorKind as K;
    // Line 15 is [boundaries] and 16 the side after the r–z mesh (lines 10–14).
    let rz = |side: &str| deck(&[MESH_RZ, "[boundaries]\n", side, GAS_REGION]);
    // Planar mesh (10–13): [boundaries] at 14, the side at 15.
    let planar = |side: &str| deck(&[MESH2, "[boundaries]\n", side, GAS_REGION]);

    check(
        &error(&rz("x_lo = \"outflow\"\n")),
        K::Conflict,
        (16, 8),
        "boundaries.x_lo",
        &[
            "the r = 0 axis",
            "must be \"reflecting\"",
            "got \"outflow\"",
        ],
    );
    // With r ≥ 1 cm the low r side is not the axis, but r still cannot be periodic.
    let off_axis = rz("x_hi = \"periodic\"\n").replace("lo = [0, 0]", "lo = [\"0.5 cm\", 0]");
    check(
        &error(&off_axis),
        K::Conflict,
        (16, 8),
        "boundaries.x_hi",
        &["radius of an r–z mesh cannot be periodic"],
    );
    check(
        &error(&planar("y_lo = \"periodic\"\n")),
        K::Mismatch,
        (15, 8),
        "boundaries.y_lo",
        &[
            "a periodic `y_lo` needs `y_hi = \"periodic\"` too",
            "`y_hi` defaults to \"outflow\"",
        ],
    );
    // A side the 2-D mesh does not have: the key, column 1.
    check(
        &error(&planar("z_hi = \"reflecting\"\n")),
        K::Conflict,
        (15, 1),
        "boundaries.z_hi",
        &[
            "the mesh is 2-D, so it has no `z_hi` side",
            "`x_lo`, `x_hi`, `y_lo`, `y_hi`",
        ],
    );
    check(
        &error(&planar("x_hi = \"outlfow\"\n")),
        K::UnknownVariant,
        (15, 8),
        "boundaries.x_hi",
        &[
            "unknown value `outlfow`",
            "`outflow`",
            "`absorbing`",
            "`type = \"inflow\"`",
        ],
    );
    check(
        &error(&planar("x_hi = { type = \"outlet\" }\n")),
        K::UnknownVariant,
        (15, 17),
        "boundaries.x_hi.type",
        &["unknown model type `outlet`", "`reflecting`"],
    );
    check(
        &error(&planar("x_hi = \"inflow\"\n")),
        K::WrongType,
        (15, 8),
        "boundaries.x_hi",
        &["expected an inflow table", "got \"inflow\""],
    );
    check(
        &error(&planar("x_hi = 3\n")),
        K::WrongType,
        (15, 8),
        "boundaries.x_hi",
        &["expected a boundary kind", "got integer `3`"],
    );
    // Inline inflow tables: `material` value at column 38, `velocity` value at 56 (its second
    // element at 67), the third key at 68 (counted from `x_lo = { type = "inflow", `).
    check(
        &error(&planar(
            "x_lo = { type = \"inflow\", material = \"air\", velocity = [\"1 km/s\", 0] }\n",
        )),
        K::UnknownMaterial,
        (15, 38),
        "boundaries.x_lo.material",
        &[
            "no material named `air`",
            "the deck's materials are `gas`, `al`",
        ],
    );
    check(
        &error(&planar(
            "x_lo = { type = \"inflow\", material = \"gas\", velocity = [\"1 km/s\"] }\n",
        )),
        K::Mismatch,
        (15, 56),
        "boundaries.x_lo.velocity",
        &["expected 2 velocity component(s), one per axis of the 2-D mesh (x, y), got 1"],
    );
    check(
        &error(&planar(
            "x_lo = { type = \"inflow\", material = \"gas\", temperature = \"300 K\", pressure = \"1 bar\" }\n",
        )),
        K::Conflict,
        (15, 68),
        "boundaries.x_lo.pressure",
        &["at most one of `energy`, `temperature`, `pressure`", "`temperature` is already given"],
    );
    check(
        &error(&planar(
            "x_lo = { type = \"inflow\", material = \"gas\", velocity = [\"1 km/s\", \"2 K\"] }\n",
        )),
        K::WrongUnit,
        (15, 67),
        "boundaries.x_lo.velocity[1]",
        &["`2 K`", "a velocity is expected"],
    );
    check(
        &error(&planar(
            "x_lo = { type = \"inflow\", material = \"gas\", density = -1 }\n",
        )),
        K::Unphysical,
        (15, 55),
        "boundaries.x_lo.density",
        &["expected a density > 0, got -1 kg/m^3"],
    );
}

#[test]
fn region_errors() {
    use DeckErrorKind as K;
    // Region table at line 14, its keys from line 15.
    let planar = |lines: &str| deck(&[MESH2, "[[regions]]\n", lines]);
    // r–z: region table at line 15, keys from 16.
    let rz = |lines: &str| deck(&[MESH_RZ, "[[regions]]\n", lines]);

    check(
        &error(&planar("material = \"sand\"\n")),
        K::UnknownMaterial,
        (15, 12),
        "regions[0].material",
        &[
            "no material named `sand`",
            "the deck's materials are `gas`, `al`",
        ],
    );
    check(
        &error(&planar("material = \"gas\"\nvelocity = [\"1 km/s\"]\n")),
        K::Mismatch,
        (16, 12),
        "regions[0].velocity",
        &["expected 2 velocity component(s), one per axis of the 2-D mesh (x, y), got 1"],
    );
    check(
        &error(&rz("material = \"gas\"\nvelocity = [0, 0, 0]\n")),
        K::Mismatch,
        (17, 12),
        "regions[0].velocity",
        &["(r, z), got 3"],
    );
    check(
        &error(&planar(
            "material = \"gas\"\nvelocity = [0, 0]\nradial_velocity = \"-1 km/s\"\n",
        )),
        K::Conflict,
        (17, 1),
        "regions[0].radial_velocity",
        &["either `velocity` or `radial_velocity`, not both"],
    );
    check(
        &error(&planar("material = \"gas\"\nradial_origin = [0, 0]\n")),
        K::Conflict,
        (16, 1),
        "regions[0].radial_origin",
        &["`radial_origin` goes only with `radial_velocity`"],
    );
    check(
        &error(&planar(
            "material = \"gas\"\nradial_velocity = \"-1 km/s\"\nradial_origin = [0, 0, 0]\n",
        )),
        K::Mismatch,
        (17, 17),
        "regions[0].radial_origin",
        &["expected 2 radial_origin component(s)", "got 3"],
    );
    // radial_origin[0] = "1 mm" at column 18 of line 18.
    check(
        &error(&rz(
            "material = \"gas\"\nradial_velocity = \"-1 km/s\"\nradial_origin = [\"1 mm\", 0]\n",
        )),
        K::Unphysical,
        (18, 18),
        "regions[0].radial_origin[0]",
        &[
            "must lie on the axis (r = 0)",
            "r = 0.001 m",
            "(from \"1 mm\")",
        ],
    );
    check(
        &error(&planar(
            "material = \"gas\"\nenergy = \"1 kJ/kg\"\npressure = \"1 bar\"\n",
        )),
        K::Conflict,
        (17, 1),
        "regions[0].pressure",
        &[
            "at most one of `energy`, `temperature`, `pressure`, `deposit_energy`",
            "`energy` is already given",
        ],
    );
    check(
        &error(&planar(
            "material = \"gas\"\ntemperature = \"300 K\"\ndeposit_energy = 1\n",
        )),
        K::Conflict,
        (17, 1),
        "regions[0].deposit_energy",
        &["`temperature` is already given"],
    );
    for (n, col) in [("0", 11), ("65", 11), ("-3", 11)] {
        check(
            &error(&planar(&format!("material = \"gas\"\nsamples = {n}\n"))),
            K::Unphysical,
            (16, col),
            "regions[0].samples",
            &[&format!("expected 1 to 64 sub-samples per axis, got {n}")],
        );
    }
    check(
        &error(&planar("material = \"gas\"\ndensity = \"-1 g/cm^3\"\n")),
        K::Unphysical,
        (16, 11),
        "regions[0].density",
        &[
            "expected a density > 0, got -1000 kg/m^3",
            "(from \"-1 g/cm^3\")",
        ],
    );
    check(
        &error(&planar("material = \"gas\"\ntemperature = \"-5 K\"\n")),
        K::Unphysical,
        (16, 15),
        "regions[0].temperature",
        &["expected a temperature > 0, got -5 K"],
    );
    // The unit of deposit_energy follows the mesh: J/m in planar 2-D, J (per radian) in r–z.
    check(
        &error(&planar("material = \"gas\"\ndeposit_energy = \"1 MJ\"\n")),
        K::WrongUnit,
        (16, 18),
        "regions[0].deposit_energy",
        &[
            "`1 MJ` is a kg m^2 s^-2 quantity",
            "an energy per unit length (J/m",
        ],
    );
    check(
        &error(&rz("material = \"gas\"\ndeposit_energy = \"1 MJ/m\"\n")),
        K::WrongUnit,
        (17, 18),
        "regions[0].deposit_energy",
        &["an energy per radian", "divide a total by 2π"],
    );
    check(
        &error(&planar(
            "material = \"gas\"\ndeposit_energy = \"1 MJ/furlong\"\n",
        )),
        K::UnknownUnit,
        (16, 18),
        "regions[0].deposit_energy",
        &["unknown unit `furlong`"],
    );
    check(
        &error(&planar(
            "material = \"gas\"\ndeposit_energy = \"-1 MJ/m\"\n",
        )),
        K::Unphysical,
        (16, 18),
        "regions[0].deposit_energy",
        &["expected a deposited energy > 0, got -1000000 J/m"],
    );
    check(
        &error(&planar("material = \"gas\"\ndeposit_energy = true\n")),
        K::WrongType,
        (16, 18),
        "regions[0].deposit_energy",
        &["expected an energy", "got boolean `true`"],
    );
}

#[test]
fn region_geometry_errors_are_located() {
    use DeckErrorKind as K;
    // [[regions]] at line 14, `material` 15, the shape table from line 16.
    let shape = |lines: &str| deck(&[MESH2, "[[regions]]\nmaterial = \"al\"\n", lines]);
    let sphere = |centre: &str, radius: &str| {
        shape(&format!(
            "[regions.geometry]\nshape = \"sphere\"\ncentre = {centre}\nradius = {radius}\n"
        ))
    };

    // From Shape::validate, at the value (line 19, column 10), with the value as written.
    check(
        &error(&sphere("[0, \"1 cm\"]", "\"-2 mm\"")),
        K::Unphysical,
        (19, 10),
        "regions[0].geometry.radius",
        &["radius must be positive, got -0.002 m", "(from \"-2 mm\")"],
    );
    // A unit error inside a point: centre[1] at column 14 of line 18.
    check(
        &error(&sphere("[0, \"1 km/s\"]", "\"2 mm\"")),
        K::WrongUnit,
        (18, 14),
        "regions[0].geometry.centre[1]",
        &["`1 km/s`", "a length is expected"],
    );
    check(
        &error(&sphere("[0, 0, 0, 0]", "\"2 mm\"")),
        K::WrongType,
        (18, 10),
        "regions[0].geometry.centre",
        &["expected 1 to 3 components", "got [0, 0, 0, 0]"],
    );
    check(
        &error(&shape(
            "[regions.geometry]\nshape = \"sphre\"\ncentre = [0, 0]\nradius = 1\n",
        )),
        K::UnknownVariant,
        (17, 9),
        "regions[0].geometry.shape",
        &[
            "unknown shape `sphre`",
            "`sphere`",
            "`half_space`",
            "`cylinder`",
        ],
    );
    check(
        &error(&shape(
            "[regions.geometry]\nshape = \"sphere\"\ncentre = [0, 0]\ndiameter = \"4 mm\"\n",
        )),
        K::UnknownKey,
        (19, 1),
        "regions[0].geometry.diameter",
        &["unknown key `diameter`", "`radius`"],
    );
    check(
        &error(&shape(
            "[regions.geometry]\nshape = \"sphere\"\ncentre = [0, 0]\n",
        )),
        K::MissingKey,
        (16, 1),
        "regions[0].geometry.radius",
        &["missing required key `radius`"],
    );
    check(
        &error(&shape("[regions.geometry]\ncentre = [0, 0]\nradius = 1\n")),
        K::MissingKey,
        (16, 1),
        "regions[0].geometry.shape",
        &["missing required key `shape`"],
    );
    // Inline: hi[1] at column 61; a box empty along z would not matter in 2-D, along y does.
    check(
        &error(&shape(
            "geometry = { shape = \"box\", lo = [0, \"1 cm\"], hi = [\"1 cm\", \"1 cm\"] }\n",
        )),
        K::Unphysical,
        (16, 61),
        "regions[0].geometry.hi[1]",
        &[
            "box is empty along coordinate 1",
            "lo = 0.01 m, hi = 0.01 m",
        ],
    );
    // A normal along the third axis has no component in the plane of a 2-D run: column 61.
    check(
        &error(&shape(
            "geometry = { shape = \"half_space\", point = [0, 0], normal = [0, 0, 1] }\n",
        )),
        K::Unphysical,
        (16, 61),
        "regions[0].geometry.normal",
        &["has no component in the first 2 coordinate(s)"],
    );
    check(
        &error(&shape("geometry = \"sphere\"\n")),
        K::WrongType,
        (16, 12),
        "regions[0].geometry",
        &[
            "expected a shape table with a `shape` key",
            "got string \"sphere\"",
        ],
    );
}

#[test]
fn hydro_output_and_material_errors() {
    use DeckErrorKind as K;
    // Mesh 10–13, region 14–15, the section header at 16 and the key at 17.
    let section = |header: &str, line: &str| deck(&[MESH2, GAS_REGION, header, line]);
    let hydro = |line: &str| section("[hydro]\n", line);
    let output = |line: &str| section("[output]\n", line);
    let amr = |line: &str| section("[amr]\n", line);
    let diag = |line: &str| section("[diagnostics]\n", line);

    let cases: [(String, K, u32, &str, &str); 27] = [
        (diag("target = [\"rock\"]\nsurface = \"1 cm\"\n"), K::UnknownMaterial, 11, "diagnostics.target[0]", "no material named `rock`"),
        (diag("threshold = 1.5\ntarget = [\"al\"]\nsurface = \"1 cm\"\n"), K::Unphysical, 13, "diagnostics.threshold", "expected a volume fraction in (0, 1), got 1.5"),
        (diag("surface = \"3 cm\"\ntarget = [\"al\"]\n"), K::Unphysical, 11, "diagnostics.surface", "expected a height inside the mesh, 0 to 0.02 m along its last axis, got 0.03 m"),
        (diag("stations = [[0, 0, 0]]\ntarget = [\"al\"]\nsurface = \"1 cm\"\n"), K::WrongType, 13, "diagnostics.stations[0]", "expected a point with 2 coordinates (one per mesh axis), got 3"),
        (hydro("cfl = 1.0\n"), K::Unphysical, 7, "hydro.cfl", "expected a Courant number in (0, 1), got 1"),
        (hydro("max_volume_change = 1.5\n"), K::Unphysical, 21, "hydro.max_volume_change", "in (0, 1), got 1.5"),
        (hydro("dt_growth = 0.9\n"), K::Unphysical, 13, "hydro.dt_growth", "growth factor ≥ 1, got 0.9"),
        (hydro("dt_start_fraction = 0\n"), K::Unphysical, 21, "hydro.dt_start_fraction", "in (0, 1], got 0"),
        (hydro("passive_fraction = 0.1\n"), K::Unphysical, 20, "hydro.passive_fraction", "in [0, 0.01], got 0.1"),
        (hydro("fill_speed_cap = \"-5 km/s\"\n"), K::Unphysical, 18, "hydro.fill_speed_cap", "expected a speed > 0, got -5000"),
        (hydro("fill_speed_cap = \"5 km\"\n"), K::WrongUnit, 18, "hydro.fill_speed_cap", "a velocity is expected"),
        (hydro("closure = \"equal_stress\"\n"), K::UnknownVariant, 11, "hydro.closure", "unknown value `equal_stress`, expected one of `equal_strain`, `compressibility`, `pressure_equilibrium`"),
        (hydro("mixed_cell_yield = \"solid_only\"\n"), K::UnknownVariant, 20, "hydro.mixed_cell_yield", "unknown value `solid_only`, expected `all_materials` or `strength_bearing`"),
        (hydro("cfl = \"0.4 s\"\n"), K::WrongUnit, 7, "hydro.cfl", "a dimensionless number is expected"),
        (amr("max_level = 9\n"), K::Unphysical, 13, "amr.max_level", "expected an integer from 0 to 6, got 9"),
        (amr("refine_materials = [\"rock\"]\n"), K::UnknownMaterial, 21, "amr.refine_materials[0]", "no material named `rock`"),
        (amr("lohner_derefine = 0.9\n"), K::Unphysical, 19, "amr.lohner_derefine", "expected a threshold in [0, lohner_refine = 0.8], got 0.9"),
        (amr("fields = [\"velocity\"]\n"), K::Unphysical, 11, "amr.fields[0]", "expected \"density\" or \"pressure\", got \"velocity\""),
        (amr("gradient_derefine = 0.1\n"), K::Unphysical, 21, "amr.gradient_derefine", "gradient_derefine needs gradient_refine"),
        (amr("regions = [{ kind = \"grow\", level = 1, center = [0, 0], radius = \"1 cm\" }]\nmax_level = 2\n"), K::Unphysical, 21, "amr.regions[0].kind", "expected \"refine\" or \"limit\", got \"grow\""),
        (amr("regions = [{ kind = \"refine\", level = 3, center = [0, 0], radius = \"1 cm\" }]\nmax_level = 2\n"), K::Unphysical, 39, "amr.regions[0].level", "expected a level from 0 to max_level = 2, got 3"),
        (amr("regions = [{ kind = \"refine\", level = 1, center = [0, 0] }]\nmax_level = 2\n"), K::Unphysical, 12, "amr.regions[0]", "expected a box (`lo` and `hi`) or a ball (`center` and `radius`)"),
        (output("history_interval = \"-1 us\"\n"), K::Unphysical, 20, "output.history_interval", "expected an interval > 0, got -0.000001 s (from \"-1 us\")"),
        (output("plot_interval = \"5 m\"\n"), K::WrongUnit, 17, "output.plot_interval", "a time is expected"),
        (output("directory = \"\"\n"), K::WrongType, 13, "output.directory", "expected a non-empty directory name"),
        (output("plot_cycles = 0\n"), K::Unphysical, 15, "output.plot_cycles", "expected a number of cycles from 1 to 1000000000, got 0"),
        (output("history_cycles = -3\n"), K::Unphysical, 18, "output.history_cycles", "got -3"),
    ];
    for (text, kind, col, key, part) in &cases {
        check(&error(text), *kind, (17, *col), key, &[part]);
    }

    // `[[materials]]` run keys, appended to the second material (line 10).
    check(
        &error(&deck(&["shock_slope = 0\n"])),
        K::Unphysical,
        (10, 15),
        "materials[1].shock_slope",
        &["expected a shock slope dU_s/du_p > 0", "got 0"],
    );
    check(
        &error(&deck(&["background = \"yes\"\n"])),
        K::WrongType,
        (10, 14),
        "materials[1].background",
        &["expected a boolean", "\"yes\""],
    );
    // Seventeen materials: the 17th header is line 2 + 16 · 3 = 50.
    let mut many = String::from("version = 1\n");
    for i in 0..17 {
        many.push_str(&format!(
            "[[materials]]\nname = \"m{i}\"\nlibrary = \"air\"\n"
        ));
    }
    check(
        &error(&many),
        K::Unsupported,
        (50, 1),
        "materials[16]",
        &["at most 16 materials are supported", "defines 17"],
    );
}

#[test]
fn overrides_of_array_elements() {
    // 64 cells along r; the default block follows (32 divides 64); 5 cm = 0.05 m.
    let d = parse(
        "case1a.toml",
        RZ_IMPACT,
        &["mesh.cells.0=64", "mesh.hi.0=5 cm"],
    );
    let Some(mesh) = &d.mesh else {
        panic!("no mesh")
    };
    assert_eq!(mesh.cells, vec![64, 192]);
    assert_eq!(mesh.block, vec![32, 32]);
    assert!(close(&mesh.hi, &[0.05, 0.02]), "{:?}", mesh.hi);
    // A whole array the deck leaves out, then one element of it.
    let d = parse(
        "case1a.toml",
        RZ_IMPACT,
        &["mesh.block=[32, 32]", "mesh.block.1=64"],
    );
    assert_eq!(d.mesh.map(|m| m.block), Some(vec![32, 64]));

    // An element of a region's velocity, a point of its shape, a boundary side.
    let d = parse(
        "case1a.toml",
        RZ_IMPACT,
        &[
            "regions.2.velocity.1=-3 km/s",
            "regions.2.geometry.centre.1=\"1 cm\"",
            "boundaries.y_hi=reflecting",
        ],
    );
    assert_eq!(d.regions[2].velocity, vec![0.0, -3000.0]);
    match &d.regions[2].geometry {
        Some(Shape::Sphere { centre, .. }) => assert!(close(centre, &[0.0, 0.01, 0.0])),
        other => panic!("{other:?}"),
    }
    assert_eq!(d.boundaries.y_hi, BoundarySide::Reflecting);

    // Errors in overridden elements name the --set argument.
    check_set(
        &set_error(RZ_IMPACT, &["mesh.block=[48, 32]"]),
        DeckErrorKind::Mismatch,
        "mesh.block=[48, 32]",
        "mesh.block[0]",
        &[
            "a block of 48 cells does not divide the 128 cells along axis 0",
            "e.g. 32",
        ],
    );
    check_set(
        &set_error(RZ_IMPACT, &["regions.1.geometry.hi.1=5 kg"]),
        DeckErrorKind::WrongUnit,
        "regions.1.geometry.hi.1=5 kg",
        "regions[1].geometry.hi[1]",
        &["`5 kg`", "a length is expected"],
    );
    check_set(
        &set_error(RZ_IMPACT, &["boundaries.x_lo=outflow"]),
        DeckErrorKind::Conflict,
        "boundaries.x_lo=outflow",
        "boundaries.x_lo",
        &["the r = 0 axis"],
    );
    check_set(
        &set_error(RZ_IMPACT, &["mesh.cells.2=1"]),
        DeckErrorKind::Override,
        "mesh.cells.2=1",
        "mesh.cells[2]",
        &["index 2 is out of range: `mesh.cells` has 2 element(s)"],
    );
}

#[test]
fn resolved_run_decks_round_trip() {
    for (file, text) in [
        ("case1a.toml", RZ_IMPACT),
        ("blast.toml", PLANAR_BLAST),
        ("noh.toml", NOH_1D),
    ] {
        let d = parse(file, text, &[]);
        let resolved = d.resolved_toml();
        let back = parse("deck.resolved.toml", &resolved, &[]);
        assert_eq!(back, d, "{resolved}");
        assert_eq!(back.resolved_toml(), resolved);

        let table: toml::Table = match resolved.parse() {
            Ok(t) => t,
            Err(e) => panic!("{e}\n{resolved}"),
        };
        // Sides beyond the mesh dimension are left out; every default is written.
        let dim = d.dimension().unwrap_or(0);
        let sides = table["boundaries"].as_table().map(|t| t.len());
        assert_eq!(sides, Some(2 * dim), "{resolved}");
        assert!(table["mesh"]["block"].is_array(), "{resolved}");
        assert!(table["hydro"]["cfl"].is_float(), "{resolved}");
        assert!(table["output"]["directory"].is_str(), "{resolved}");
        for r in table["regions"]
            .as_array()
            .map(Vec::as_slice)
            .unwrap_or_default()
        {
            assert!(
                r["density"].is_float() && r["samples"].is_integer(),
                "{resolved}"
            );
        }
    }

    // The r–z deck in SI: plain numbers, the axis written out as reflecting.
    let text = parse("case1a.toml", RZ_IMPACT, &[]).resolved_toml();
    let table: toml::Table = match text.parse() {
        Ok(t) => t,
        Err(e) => panic!("{e}\n{text}"),
    };
    assert_eq!(table["boundaries"]["x_lo"].as_str(), Some("reflecting"));
    assert_eq!(table["mesh"]["geometry"].as_str(), Some("axisymmetric"));
    assert_eq!(table["regions"][2]["velocity"][1].as_float(), Some(-5000.0));
    assert_eq!(
        table["regions"][2]["geometry"]["shape"].as_str(),
        Some("sphere")
    );
    // The inflow table of the planar deck keeps its tag and its filled-in density and state.
    let text = parse("blast.toml", PLANAR_BLAST, &[]).resolved_toml();
    let table: toml::Table = match text.parse() {
        Ok(t) => t,
        Err(e) => panic!("{e}\n{text}"),
    };
    let inflow = &table["boundaries"]["y_lo"];
    assert_eq!(inflow["type"].as_str(), Some("inflow"));
    assert_eq!(inflow["temperature"].as_float(), Some(300.0));
    let rho = inflow["density"].as_float().unwrap_or(f64::NAN);
    assert!(rel(rho, 1.18856903484632) < 1e-12, "{rho}");
}
