//! Checkpoint files: a run restarted from a file continues bit for bit as the uninterrupted
//! run; a write that fails part-way leaves the previous checkpoint whole and readable; cut
//! short, damaged, foreign and other-version files are refused with a message naming the
//! cause; and the size of a checkpoint is the documented layout to the byte (measured, with
//! the time to write and read it, at 10⁵ cells).

use didymos_amr::tagging::Tag;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_io::atomic::temporary_path;
use didymos_io::checkpoint::{
    read_checkpoint, read_info, write_checkpoint, write_checkpoint_with_hook, Checkpoint,
    CheckpointError, FORMAT_VERSION,
};
use didymos_io::deck::parse_deck;
use didymos_physics::hydro::{
    Adaptor, AmrConfig, Boundaries, Boundary, BoundaryBudget, HydroConfig, Level, LevelSnapshot,
    MaterialModel, SideBudget,
};
use didymos_physics::materials;
use didymos_physics::state::{distension_index, extra_fields};
use didymos_physics::strength::{ShearModulus, StrengthModel, VonMises};
use std::path::Path;

/// Projectile radius, m.
const RP: f64 = 0.003;
/// Al-6061 reference density, kg/m³ (the library entries, Stickle et al. 2020 Table 2).
const RHO_AL: f64 = 2703.0;
/// Cycles between regrids.
const EVERY: u64 = 3;

fn material(name: &str, background: bool) -> MaterialModel {
    let e = materials::lookup(name).unwrap();
    MaterialModel {
        name: name.into(),
        eos: e.eos.build().unwrap(),
        shock_slope: 1.37,
        p_min: if background { 0.0 } else { -1e30 },
        background,
        strength: None,
    }
}

/// An r–z impact on `cells` level-0 cells in blocks of `block`: an Al-6061 (Tillotson) sphere
/// at 5 km/s onto Al-6061 (Mie–Grüneisen, von Mises Y = 275 MPa, ν = 0.33) in the background
/// fill, refined (up to `max_level`) on the projectile and where the pressure exceeds 1 GPa.
fn build(cells: [i64; 2], block: [i64; 2], max_level: u32) -> (Level<2>, Adaptor<2>) {
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, -0.02],
        [0.02, 0.01],
        IntVect::new(cells),
    )
    .unwrap();
    let mut target = material("al6061-mg", false);
    target.strength = Some(Box::new(
        VonMises::new(275e6, ShearModulus::PoissonRatio(0.33), None).unwrap(),
    ) as Box<dyn StrengthModel>);
    let mats = vec![
        material("al6061-tillotson", false),
        target,
        material("background-gas", true),
    ];
    let mut lvl = Level::new(
        geom,
        block,
        mats,
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Outflow],
            hi: [Boundary::Outflow, Boundary::Outflow],
        },
        HydroConfig::default(),
        extra_fields(2, true).len(),
    )
    .unwrap();
    let cfg = AmrConfig {
        max_level,
        regrid_interval: EVERY,
        refine_materials: vec![0],
        interfaces: false,
        lohner: None,
        ..AmrConfig::default()
    };
    let mut ad = Adaptor::new(&mut lvl, cfg).unwrap();
    ad.add_criterion(Box::new(|lvl, b, layout, tags| {
        for (k, c) in layout.cells().cells().enumerate() {
            if lvl.mixture(b, b.index(c)).2 > 1e9 {
                tags[k] = Tag::Refine;
            }
        }
    }));
    (lvl, ad)
}

/// Fill everywhere (moving up at 200 m/s above z = 2 RP), the target below z = 0, the
/// projectile touching the surface at 5 km/s; distension 1 in every material's slot.
fn paint(lvl: &mut Level<2>) {
    let (nm, nx) = (lvl.nmat(), lvl.nextra);
    let di = distension_index(2, true);
    for b in &mut lvl.blocks {
        let n = b.ncell();
        for v in [&mut b.mom, &mut b.vol, &mut b.mass, &mut b.ie, &mut b.extra] {
            v.fill(0.0);
        }
        for m in 0..nm {
            b.extra[(m * nx + di) * n..(m * nx + di + 1) * n].fill(1.0);
        }
    }
    let gas = &lvl.materials[2].eos;
    let (rho_g, e_g) = (gas.reference_density(), gas.reference_energy());
    lvl.paint(2, rho_g, e_g, [0.0; 3], &|_, _| 1.0);
    lvl.paint(2, rho_g, e_g, [0.0, 200.0, 0.0], &|lo, hi| {
        ((hi[1] - 2.0 * RP) / (hi[1] - lo[1])).clamp(0.0, 1.0)
    });
    lvl.paint(1, RHO_AL, 0.0, [0.0; 3], &|lo, hi| {
        ((0.0 - lo[1]) / (hi[1] - lo[1])).clamp(0.0, 1.0)
    });
    lvl.paint(0, RHO_AL, 0.0, [0.0, -5000.0, 0.0], &|lo, hi| {
        let mut k = 0;
        for a in 0..8 {
            for b in 0..8 {
                let r = lo[0] + (a as f64 + 0.5) / 8.0 * (hi[0] - lo[0]);
                let z = lo[1] + (b as f64 + 0.5) / 8.0 * (hi[1] - lo[1]);
                if r * r + (z - RP) * (z - RP) < RP * RP {
                    k += 1;
                }
            }
        }
        k as f64 / 64.0
    });
    lvl.fill_ghosts();
}

/// The initial state with its initial refinement and the budget planes.
fn start() -> (Level<2>, Adaptor<2>) {
    let (mut lvl, mut ad) = build([32, 48], [8, 8], 2);
    paint(&mut lvl);
    for _ in 0..2 {
        if !ad.adapt(&mut lvl).unwrap() {
            break;
        }
        paint(&mut lvl);
    }
    lvl.budget.set_plane(1, 0.0, &[false, false, true]);
    lvl.budget.set_crossing(1, RP);
    (lvl, ad)
}

/// Cycles to `until`, regridding every `EVERY`-th; the number of regrids that changed the mesh.
fn run(lvl: &mut Level<2>, ad: &mut Adaptor<2>, until: u64) -> usize {
    let mut changed = 0;
    while lvl.cycle < until {
        lvl.advance(f64::INFINITY).unwrap();
        if lvl.cycle % EVERY == 0 && ad.adapt(lvl).unwrap() {
            changed += 1;
        }
    }
    changed
}

fn side_bits(out: &mut Vec<u64>, s: &SideBudget) {
    out.extend(s.mass.iter().chain(&s.momentum).map(|x| x.to_bits()));
}

fn budget_bits(b: &BoundaryBudget) -> Vec<u64> {
    let mut out: Vec<u64> = b
        .mass
        .iter()
        .chain(&b.internal)
        .chain(&b.momentum)
        .chain(&b.fill_momentum)
        .chain([&b.kinetic, &b.work, &b.fill_energy])
        .map(|x| x.to_bits())
        .collect();
    for s in &b.sides {
        side_bits(&mut out, s);
    }
    for p in [&b.above, &b.crossing] {
        match p {
            Some(p) => {
                out.extend([p.axis as u64, p.height.to_bits()]);
                side_bits(&mut out, &p.out);
            }
            None => out.push(u64::MAX),
        }
    }
    out
}

/// Every number of a level snapshot (checks, clock, history, tallies, budget, mesh, arrays)
/// as bits.
fn snapshot_bits(s: &LevelSnapshot<2>) -> Vec<u64> {
    let mut out = vec![
        s.time.to_bits(),
        s.cycle,
        s.dt_last.to_bits(),
        s.last_volume_change.to_bits(),
        s.nextra as u64,
    ];
    out.extend(s.lo.iter().chain(&s.hi).map(|x| x.to_bits()));
    out.extend(s.cells.0.iter().chain(&s.block_shape.0).map(|&i| i as u64));
    out.extend(s.dt_limit_counts);
    out.extend(s.phase_seconds.map(f64::to_bits));
    out.extend(budget_bits(&s.budget));
    for b in &s.blocks {
        out.push(b.level as u64);
        out.extend(b.index.0.iter().map(|&i| i as u64));
        for v in [&b.mom, &b.vol, &b.mass, &b.ie, &b.extra] {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
    }
    out
}

/// The state bits that evolve the same in two runs (the phase wall times do not).
fn state_bits(lvl: &Level<2>) -> Vec<u64> {
    let mut s = lvl.snapshot();
    s.phase_seconds = [0.0; 4];
    snapshot_bits(&s)
}

fn checkpoint_of(lvl: &Level<2>, ad: &Adaptor<2>, deck: &str, driver: &[u8]) -> Checkpoint<2> {
    Checkpoint {
        deck: deck.to_string(),
        level: lvl.snapshot(),
        adaptor: Some(ad.snapshot()),
        driver: driver.to_vec(),
    }
}

/// The resolved Case 1a′ deck of the repository, as a run stores it.
fn deck_text() -> String {
    let text = include_str!("../../cases/decks/impact-al-rz-strength.toml");
    parse_deck("impact-al-rz-strength.toml", text, &[])
        .unwrap()
        .resolved_toml()
}

// Write after 15 cycles, read back, restore into a level and adaptor built afresh, take 15 more
// cycles: every state value equals the uninterrupted run's bit for bit (0 differing), the
// mesh is the same, the file gives back the deck and the driver blob byte for byte, and the
// snapshot read equals the one written in every bit (phase wall times included). The run must
// regrid after the checkpoint, or the test would not show what it claims.
#[test]
fn run_restarted_from_a_file_is_bitwise_the_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.ckpt");
    let deck = deck_text();
    let driver: Vec<u8> = (0..=255u8).cycle().take(1000).collect();
    let (mut lvl, mut ad) = start();
    run(&mut lvl, &mut ad, 15);
    let written = checkpoint_of(&lvl, &ad, &deck, &driver);
    let size = write_checkpoint(&path, &written).unwrap();
    assert_eq!(size, std::fs::metadata(&path).unwrap().len());
    let changed = run(&mut lvl, &mut ad, 30);
    assert!(changed > 0, "the mesh must change after the checkpoint");

    let info = read_info(&path).unwrap();
    assert_eq!(
        (info.version, info.dims, info.cycle),
        (FORMAT_VERSION, 2, 15)
    );
    assert_eq!(info.time.to_bits(), written.level.time.to_bits());
    assert_eq!(info.deck, deck);
    let back = read_checkpoint::<2>(&path).unwrap();
    assert_eq!(back.deck, deck);
    assert_eq!(back.driver, driver);
    assert_eq!(back.adaptor, written.adaptor);
    let (a, b) = (snapshot_bits(&written.level), snapshot_bits(&back.level));
    assert_eq!(a.len(), b.len());
    assert_eq!(a.iter().zip(&b).filter(|(x, y)| x != y).count(), 0);

    let (mut fresh, mut fresh_ad) = build([32, 48], [8, 8], 2);
    fresh.restore(back.level).unwrap();
    fresh_ad.restore(back.adaptor.unwrap(), &fresh).unwrap();
    assert_eq!(run(&mut fresh, &mut fresh_ad, 30), changed);
    let (want, got) = (state_bits(&lvl), state_bits(&fresh));
    assert_eq!(want.len(), got.len());
    let diff = want.iter().zip(&got).filter(|(x, y)| x != y).count();
    println!(
        "checkpoint after cycle 15: {size} bytes; {changed} regrids changed the mesh after it; \
         {diff} of {} state values differ after cycle 30",
        want.len()
    );
    assert_eq!(diff, 0);
    assert_eq!(fresh_ad.leaves(), ad.leaves());
}

// A write that fails part-way (an injected error once half the bytes are on disk, as a full
// disk would give) returns the error, removes its temporary file and leaves the previous
// checkpoint byte for byte as it was and readable. A temporary file left by a killed writer does not disturb
// reading the real one, and the next write replaces both.
#[test]
fn interrupted_write_leaves_the_previous_checkpoint_intact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.ckpt");
    let (mut lvl, mut ad) = start();
    run(&mut lvl, &mut ad, 6);
    let first = checkpoint_of(&lvl, &ad, "first", b"first");
    write_checkpoint(&path, &first).unwrap();
    let first_bytes = std::fs::read(&path).unwrap();
    run(&mut lvl, &mut ad, 9);
    let second = checkpoint_of(&lvl, &ad, "second", b"second");

    let half = first_bytes.len() as u64 / 2;
    let (mut failed_at, mut on_disk) = (0, 0);
    let tmp = temporary_path(&path);
    let r = write_checkpoint_with_hook(&path, &second, &mut |n| {
        if n > half {
            failed_at = n;
            on_disk = std::fs::metadata(&tmp).map(|m| m.len()).unwrap_or(0);
            Err(std::io::Error::other("injected: no space left"))
        } else {
            Ok(())
        }
    });
    let e = r.unwrap_err();
    println!("failed write: {e} (after {failed_at} bytes)");
    assert!(matches!(e, CheckpointError::Write { .. }), "{e}");
    assert!(e.to_string().contains("injected"), "{e}");
    // The failure came part-way, with the partial file on disk under the temporary name.
    assert!(failed_at > half && failed_at < second_size(&second));
    assert_eq!(on_disk, failed_at);
    assert!(
        !temporary_path(&path).exists(),
        "temporary file left behind"
    );
    assert_eq!(std::fs::read(&path).unwrap(), first_bytes);
    let back = read_checkpoint::<2>(&path).unwrap();
    assert_eq!((back.deck.as_str(), back.level.cycle), ("first", 6));
    assert_eq!(snapshot_bits(&back.level), snapshot_bits(&first.level));

    // A killed writer's leftovers: half a file under the temporary name.
    std::fs::write(temporary_path(&path), &first_bytes[..first_bytes.len() / 2]).unwrap();
    assert_eq!(read_checkpoint::<2>(&path).unwrap().level.cycle, 6);
    write_checkpoint(&path, &second).unwrap();
    assert!(!temporary_path(&path).exists());
    let back = read_checkpoint::<2>(&path).unwrap();
    assert_eq!((back.deck.as_str(), back.level.cycle), ("second", 9));

    // A directory that cannot be made (a file stands in its way): an error, nothing written.
    let blocked = dir.path().join("plain-file");
    std::fs::write(&blocked, b"x").unwrap();
    let e = write_checkpoint(&blocked.join("checkpoint.ckpt"), &second).unwrap_err();
    assert!(matches!(e, CheckpointError::Io(_)), "{e}");
}

/// The size of `c` as a file, bytes (written into a scratch directory).
fn second_size(c: &Checkpoint<2>) -> u64 {
    let dir = tempfile::tempdir().unwrap();
    write_checkpoint(&dir.path().join("c.ckpt"), c).unwrap()
}

fn corrupt(path: &Path, bytes: &[u8]) -> CheckpointError {
    std::fs::write(path, bytes).unwrap();
    read_checkpoint::<2>(path).unwrap_err()
}

// Cut short anywhere (7 lengths from 0 bytes to one short), one flipped bit in the data, a
// version other than this build's, a file of a 3-D run read as 2-D, a foreign file and a
// missing one: each refused with its own error, never a panic or a wrong state.
#[test]
fn truncated_corrupt_or_foreign_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.ckpt");
    let bad = dir.path().join("bad.ckpt");
    let (lvl, ad) = start();
    write_checkpoint(&good, &checkpoint_of(&lvl, &ad, "deck", b"")).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let n = bytes.len();
    for cut in [0, 10, 16, 23, 40, n / 2, n - 1] {
        let e = corrupt(&bad, &bytes[..cut]);
        assert!(
            matches!(e, CheckpointError::Truncated { .. }),
            "cut at {cut}: {e}"
        );
    }
    println!("{}", corrupt(&bad, &bytes[..n / 2]));
    let mut flipped = bytes.clone();
    flipped[n / 2] ^= 0x10;
    let e = corrupt(&bad, &flipped);
    println!("{e}");
    assert!(matches!(e, CheckpointError::Corrupt { .. }), "{e}");
    let mut version = bytes.clone();
    version[16..20].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    let e = corrupt(&bad, &version);
    println!("{e}");
    assert!(
        matches!(e, CheckpointError::Version { found, expected, .. }
            if found == FORMAT_VERSION + 1 && expected == FORMAT_VERSION),
        "{e}"
    );
    let e = read_checkpoint::<3>(&good).unwrap_err();
    assert!(
        matches!(
            e,
            CheckpointError::Dimension {
                found: 2,
                expected: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = corrupt(&bad, b"version = 1\n[run]\nname = \"not a checkpoint\"\n");
    assert!(matches!(e, CheckpointError::NotACheckpoint { .. }), "{e}");
    let e = read_checkpoint::<2>(&dir.path().join("missing.ckpt")).unwrap_err();
    assert!(
        matches!(&e, CheckpointError::Read { source, .. } if source.kind() == std::io::ErrorKind::NotFound),
        "{e}"
    );
    // The reads left the good file alone.
    assert_eq!(std::fs::read(&good).unwrap(), bytes);
}

// About 10⁵ cells (r–z 320 × 320 cells in 400 blocks, three materials, seven advected fields
// each): the file has exactly the documented size (24-byte header, 24-byte trailer, the
// payload of decision note 0015 counted field by field), and the write and read times are
// reported.
#[test]
fn checkpoint_size_and_time_at_1e5_cells() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.ckpt");
    let (mut lvl, ad) = build([320, 320], [16, 16], 0);
    paint(&mut lvl);
    lvl.budget.set_plane(1, 0.0, &[false, false, true]);
    lvl.budget.set_crossing(1, RP);
    let deck = deck_text();
    let t0 = std::time::Instant::now();
    let c = checkpoint_of(&lvl, &ad, &deck, &[7u8; 100]);
    let t_snap = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    let size = write_checkpoint(&path, &c).unwrap();
    let t_write = t1.elapsed().as_secs_f64();
    let t2 = std::time::Instant::now();
    let back = read_checkpoint::<2>(&path).unwrap();
    let t_read = t2.elapsed().as_secs_f64();
    let (mut fresh, _) = build([320, 320], [16, 16], 0);
    let t3 = std::time::Instant::now();
    fresh.restore(back.level).unwrap();
    let t_restore = t3.elapsed().as_secs_f64();

    let (nm, nx, d) = (3u64, lvl.nextra as u64, 2u64);
    let cells: u64 = lvl.blocks.iter().map(|b| b.interior.num_cells()).sum();
    let nb = lvl.blocks.len() as u64;
    let names: u64 = lvl.materials.iter().map(|m| 8 + m.name.len() as u64).sum();
    let writer = format!("didymos-io {}", env!("CARGO_PKG_VERSION")).len() as u64;
    let head = 8 + writer + 8 + 8 + 8 + deck.len() as u64;
    let side = 8 + 8 * nm + 8 + 8 * d;
    // A plane: present flag, axis, height, its side budget, and the fill mask (length and one
    // byte per material: set for the surface plane, empty for the crossing plane).
    let plane = 1 + 8 + 8 + side + 8;
    let budget =
        2 * (8 + 8 * nm) + 8 + 8 + 2 * (8 + 8 * d) + 8 + 8 + 8 + 2 * d * side + 2 * plane + nm;
    let block = 4 + 8 * d + 5 * 8 + 8 * cells / nb * (d + 3 * nm + nm * nx);
    let level = 4
        + 2 * (8 + 8 * d)
        + 2 * 8 * d
        + 8
        + names
        + 8
        + 8
        + nb * block
        + 4 * 8
        + budget
        + 4 * 8
        + 4 * 8;
    let adaptor = 1 + 8 * d + 8 * d + 4 + 8 + nb * (4 + 8 * d);
    let expected = 24 + head + level + adaptor + 8 + 100 + 24;
    let per_cell = 8 * (d + 3 * nm + nm * nx);
    println!(
        "{cells} cells in {nb} blocks: {size} bytes ({:.1} MB, {:.1} bytes per cell, of which \
         {per_cell} state); snapshot {:.3} s, write {:.3} s, read {:.3} s, restore {:.3} s",
        size as f64 / 1e6,
        size as f64 / cells as f64,
        t_snap,
        t_write,
        t_read,
        t_restore
    );
    assert_eq!(cells, 102_400);
    assert_eq!(size, expected);
    assert_eq!(state_bits(&fresh), state_bits(&lvl));
}
