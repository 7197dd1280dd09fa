//! Restart: a run continued from a snapshot of its level and adaptor is bitwise the run that
//! was never interrupted.
//!
//! The problem is a small r–z impact (an aluminium sphere at 5 km/s into an aluminium
//! half-space with von Mises strength, in the background fill, the fill above the projectile
//! drifting out through the top), on a base mesh with two levels of refinement regridded
//! every three cycles, with the budget's surface and crossing planes set. The reference run
//! takes N + M cycles; the restarted runs are rebuilt from the set-up alone (no initial
//! state painted), restored from the reference's snapshots after N cycles, and take M more.
//! The exact answer is the reference itself: every interior value, the clock, the time-step
//! history and tallies, the budget and the mesh must be equal bit for bit, and so must every
//! ghost value after a fill. Snapshots are taken between regrids (N = 25) and on a regrid cycle
//! (N = 27), and the run is continued with a different thread count from the one it was
//! snapshotted with.

use crate::common::*;
use didymos_amr::tagging::Tag;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::hydro::{
    Adaptor, AdaptorSnapshot, AmrConfig, Boundaries, Boundary, BoundaryBudget, HydroConfig, Level,
    LevelSnapshot, RestoreError, SideBudget,
};
use didymos_physics::state::{distension_index, extra_fields, stress_components};
use didymos_physics::strength::{ShearModulus, StrengthModel, VonMises};

/// Projectile radius, m.
const RP: f64 = 0.003;
/// Impact speed, m/s.
const V_IMPACT: f64 = 5000.0;
/// Al-6061 reference density, kg/m³ (the library entries, Stickle et al. 2020 Table 2).
const RHO_AL: f64 = 2703.0;
/// Speed of the fill above z = 2 RP, m/s (upwards, out through the top).
const V_FILL: f64 = 200.0;
/// Pressure above which the shocked region is refined, Pa.
const P_REFINE: f64 = 1e9;
/// Cycles between regrids.
const EVERY: u64 = 3;
/// Cycles of the reference run.
const TOTAL: u64 = 60;

/// The set-up as a deck would define it: mesh, materials (projectile Al-6061 Tillotson, a
/// fluid; target Al-6061 Mie–Grüneisen with von Mises strength, Y = 275 MPa, ν = 0.33; the
/// background fill), boundaries, scheme and refinement settings. No material is painted.
fn build() -> (Level<2>, Adaptor<2>) {
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Axisymmetric,
        [0.0, -0.02],
        [0.02, 0.01],
        IntVect::new([32, 48]),
    )
    .unwrap();
    let projectile = library("al6061-tillotson", 1.37, false);
    let mut target = library("al6061-mg", 1.37, false);
    target.strength = Some(Box::new(
        VonMises::new(275e6, ShearModulus::PoissonRatio(0.33), None).unwrap(),
    ) as Box<dyn StrengthModel>);
    let fill = library("background-gas", 1.33, true);
    let nx = extra_fields(2, true).len();
    let mut lvl = Level::new(
        geom,
        [8, 8],
        vec![projectile, target, fill],
        Boundaries {
            lo: [Boundary::Reflecting, Boundary::Outflow],
            hi: [Boundary::Outflow, Boundary::Outflow],
        },
        HydroConfig::default(),
        nx,
    )
    .unwrap();
    // Refinement follows the projectile and the shocked region (a model-specific criterion),
    // so that the mesh keeps changing in the few cycles of the test.
    let cfg = AmrConfig {
        max_level: 2,
        regrid_interval: EVERY,
        refine_materials: vec![0],
        interfaces: false,
        lohner: None,
        ..AmrConfig::default()
    };
    let mut ad = Adaptor::new(&mut lvl, cfg).unwrap();
    ad.add_criterion(Box::new(|lvl, b, layout, tags| {
        for (k, c) in layout.cells().cells().enumerate() {
            let p = lvl.mixture(b, b.index(c)).2;
            if p > P_REFINE {
                tags[k] = Tag::Refine;
            } else if p > 0.5 * P_REFINE && tags[k] == Tag::Clear {
                tags[k] = Tag::Keep;
            }
        }
    }));
    (lvl, ad)
}

/// Fraction of the r–z cell [lo, hi] inside the ball of radius `RP` centred at (0, RP),
/// sampled on 8 × 8 points.
fn ball(lo: [f64; 3], hi: [f64; 3]) -> f64 {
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
}

/// The initial state: fill everywhere (its upper part moving up), the target below z = 0,
/// the projectile touching the surface; distension 1 in every material's slot.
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
    lvl.paint(2, rho_g, e_g, [0.0, V_FILL, 0.0], &|lo, hi| {
        ((hi[1] - 2.0 * RP) / (hi[1] - lo[1])).clamp(0.0, 1.0)
    });
    lvl.paint(1, RHO_AL, 0.0, [0.0; 3], &|lo, hi| {
        ((0.0 - lo[1]) / (hi[1] - lo[1])).clamp(0.0, 1.0)
    });
    lvl.paint(0, RHO_AL, 0.0, [0.0, -V_IMPACT, 0.0], &ball);
    lvl.fill_ghosts();
}

/// One cycle as a run driver takes it: a step, then a regrid on every `EVERY`-th cycle.
/// Returns whether the mesh changed.
fn cycle(lvl: &mut Level<2>, ad: &mut Adaptor<2>) -> bool {
    lvl.advance(f64::INFINITY).unwrap();
    lvl.cycle % EVERY == 0 && ad.adapt(lvl).unwrap()
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// The reference run on `threads` threads: the initial refinement (repainting after each
/// regrid, as a run does), the budget planes at the surface and 1 RP above it, then `TOTAL`
/// cycles. Returns the final level and adaptor, the snapshots after the cycles in `at`, and
/// the cycles after which the mesh changed.
#[allow(clippy::type_complexity)]
fn reference(
    threads: usize,
    at: &[u64],
) -> (
    Level<2>,
    Adaptor<2>,
    Vec<(LevelSnapshot<2>, AdaptorSnapshot<2>)>,
    Vec<u64>,
) {
    pool(threads).install(|| {
        let (mut lvl, mut ad) = build();
        paint(&mut lvl);
        for _ in 0..2 {
            if !ad.adapt(&mut lvl).unwrap() {
                break;
            }
            paint(&mut lvl);
        }
        let fill: Vec<bool> = lvl.materials.iter().map(|m| m.background).collect();
        lvl.budget.set_plane(1, 0.0, &fill);
        lvl.budget.set_crossing(1, RP);
        let mut snaps = Vec::new();
        let mut changed = Vec::new();
        while lvl.cycle < TOTAL {
            if cycle(&mut lvl, &mut ad) {
                changed.push(lvl.cycle);
            }
            if at.contains(&lvl.cycle) {
                snaps.push((lvl.snapshot(), ad.snapshot()));
            }
        }
        (lvl, ad, snaps, changed)
    })
}

/// A run rebuilt from the set-up, restored from `snap` and continued to `TOTAL` cycles on
/// `threads` threads; also the cycles after which the mesh changed.
fn restarted(
    threads: usize,
    snap: (LevelSnapshot<2>, AdaptorSnapshot<2>),
) -> (Level<2>, Adaptor<2>, Vec<u64>) {
    pool(threads).install(|| {
        let (mut lvl, mut ad) = build();
        lvl.restore(snap.0).unwrap();
        ad.restore(snap.1, &lvl).unwrap();
        let mut changed = Vec::new();
        while lvl.cycle < TOTAL {
            if cycle(&mut lvl, &mut ad) {
                changed.push(lvl.cycle);
            }
        }
        (lvl, ad, changed)
    })
}

fn push_side(out: &mut Vec<u64>, s: &SideBudget) {
    out.extend(s.mass.iter().chain(&s.momentum).map(|x| x.to_bits()));
}

/// Every number of a budget, as bits.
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
        push_side(&mut out, s);
    }
    for p in [&b.above, &b.crossing] {
        match p {
            Some(p) => {
                out.extend([p.axis as u64, p.height.to_bits()]);
                push_side(&mut out, &p.out);
            }
            None => out.push(u64::MAX),
        }
    }
    out
}

/// Every evolving number of a level (the clock, step history, tallies, budget, the mesh and
/// every interior value), as bits.
fn state_bits(lvl: &Level<2>) -> Vec<u64> {
    let s = lvl.snapshot();
    let mut out = vec![
        s.time.to_bits(),
        s.cycle,
        s.dt_last.to_bits(),
        s.last_volume_change.to_bits(),
    ];
    out.extend(s.dt_limit_counts);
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

/// Every array of every block over the ghosted boxes, after a full ghost fill, as bits.
fn ghosted_bits(lvl: &mut Level<2>) -> Vec<u64> {
    lvl.fill_ghosts();
    let mut out = Vec::new();
    for b in &lvl.blocks {
        for v in [&b.mom, &b.vol, &b.mass, &b.ie, &b.extra] {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
    }
    out
}

/// The number of values that differ between two bit vectors of the same length.
fn differing(a: &[u64], b: &[u64]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

// The reference runs on two threads; the snapshot after cycle 25 (a cycle after a regrid, so
// the reference's ghost cells are only partly fresh) continues on one thread, the one after
// cycle 27 (a regrid cycle) on two. Exact: zero differing values of the state, of the ghosted
// arrays after a fill, and the same leaves in the same order; the run must regrid after
// either restart point, reach three levels, and yield the target (plastic strain > 0), or the
// test would not exercise what it claims.
#[test]
fn restarted_run_is_bitwise_the_uninterrupted_run() {
    let t0 = std::time::Instant::now();
    let (mut reference_lvl, reference_ad, snaps, changed) = reference(2, &[25, 27]);
    assert_eq!(snaps.len(), 2);
    let expect = state_bits(&reference_lvl);
    let expect_ghosted = ghosted_bits(&mut reference_lvl);
    let levels = reference_ad.cells_per_level();
    println!(
        "reference: {TOTAL} cycles to t = {:.4e} s, mesh changed after cycles {changed:?}, \
         cells per level {levels:?}, {} state values",
        reference_lvl.time,
        expect.len()
    );
    assert!(
        levels.len() == 3 && levels[2] > 0,
        "three levels: {levels:?}"
    );
    assert!(
        changed.iter().any(|&c| c > 27),
        "the mesh must change after the restart points: {changed:?}"
    );
    let stress = stress_components(2, true).len();
    let nx = reference_lvl.nextra;
    let peak_eps = reference_lvl
        .blocks
        .iter()
        .flat_map(|b| {
            let n = b.ncell();
            b.interior
                .cells()
                .map(move |c| b.extra[(nx + stress) * n + b.index(c)])
        })
        .fold(0.0f64, f64::max);
    println!("peak plastic strain of the target {peak_eps:.3e}");
    assert!(peak_eps > 0.0, "the target must yield");
    let out_top = reference_lvl.budget.sides[3].mass[2];
    assert!(out_top > 0.0, "the fill must leave through the top");

    for ((level_snap, ad_snap), threads) in snaps.into_iter().zip([1, 2]) {
        let n = level_snap.cycle;
        let (mut lvl, ad, changed_after) = restarted(threads, (level_snap, ad_snap));
        let got = state_bits(&lvl);
        assert_eq!(
            got.len(),
            expect.len(),
            "restart after cycle {n}: state size"
        );
        let diff = differing(&got, &expect);
        println!(
            "restart after cycle {n} on {threads} thread(s): {diff} differing state values, \
             mesh changed after {changed_after:?}"
        );
        assert_eq!(diff, 0, "restart after cycle {n}");
        assert_eq!(
            ad.leaves(),
            reference_ad.leaves(),
            "restart after cycle {n}: mesh"
        );
        let got_ghosted = ghosted_bits(&mut lvl);
        assert_eq!(got_ghosted.len(), expect_ghosted.len());
        assert_eq!(
            differing(&got_ghosted, &expect_ghosted),
            0,
            "restart after cycle {n}: ghosted arrays"
        );
        assert_eq!(
            changed_after,
            changed
                .iter()
                .copied()
                .filter(|&c| c > n)
                .collect::<Vec<_>>(),
            "restart after cycle {n}: regrids"
        );
    }
    println!("wall {:.2} s", t0.elapsed().as_secs_f64());
}

// A snapshot refuses to go into a level built differently, and an inconsistent one is refused
// without touching the level (exact: the level's state bits unchanged).
#[test]
fn mismatched_or_inconsistent_snapshots_are_refused() {
    let (mut lvl, _ad) = build();
    paint(&mut lvl);
    lvl.advance(f64::INFINITY).unwrap();
    let good = lvl.snapshot();
    let before = state_bits(&lvl);

    let mut names = good.clone();
    names.materials.swap(0, 1);
    assert!(matches!(
        lvl.restore(names),
        Err(RestoreError::Mismatch {
            what: "materials",
            ..
        })
    ));
    let mut shape = good.clone();
    shape.block_shape = IntVect::new([16, 16]);
    assert!(matches!(
        lvl.restore(shape),
        Err(RestoreError::Mismatch {
            what: "block shape",
            ..
        })
    ));
    let mut short = good.clone();
    short.blocks[0].mass.pop();
    let e = lvl.restore(short).unwrap_err();
    assert!(matches!(e, RestoreError::Invalid(_)), "{e}");
    println!("{e}");
    let mut gap = good.clone();
    gap.blocks.pop();
    let e = lvl.restore(gap).unwrap_err();
    assert!(e.to_string().contains("cover"), "{e}");
    let mut twice = good.clone();
    let first = twice.blocks[0].clone();
    twice.blocks[1] = first;
    let e = lvl.restore(twice).unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    let mut budget = good.clone();
    budget.budget.sides.pop();
    assert!(matches!(lvl.restore(budget), Err(RestoreError::Invalid(_))));
    assert_eq!(differing(&state_bits(&lvl), &before), 0);

    // An adaptor snapshot whose leaves are not the level's.
    let (mut fresh, mut ad) = build();
    fresh.restore(good).unwrap();
    let mut other = ad.snapshot();
    other.leaves.reverse();
    let e = ad.restore(other, &fresh).unwrap_err();
    println!("{e}");
    assert!(matches!(e, RestoreError::Invalid(_)));
    let mut deeper = ad.snapshot();
    deeper.max_level = 3;
    assert!(matches!(
        ad.restore(deeper, &fresh),
        Err(RestoreError::Mismatch { .. })
    ));
}
