//! Symmetry under the exchange of the axes: with `HydroConfig::symmetric_split` a planar
//! problem symmetric under x ↔ y stays bitwise symmetric, and the averaged cycle keeps every
//! conservation law.

use crate::common::*;
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::hydro::{Boundaries, Boundary, HydroConfig, Level};

/// Sub-sampled fraction (8×8 points) of the union of disks `(centre, radius)`. The distance
/// is summed as dx² + dy², so a cell and its transpose see the same bits when the disk set is
/// symmetric.
fn disks(set: Vec<([f64; 2], f64)>) -> impl Fn([f64; 3], [f64; 3]) -> f64 + Sync {
    move |lo, hi| {
        let mut k = 0;
        for a in 0..8 {
            for b in 0..8 {
                let x = lo[0] + (a as f64 + 0.5) / 8.0 * (hi[0] - lo[0]);
                let y = lo[1] + (b as f64 + 0.5) / 8.0 * (hi[1] - lo[1]);
                if set
                    .iter()
                    .any(|(c, r)| (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) < r * r)
                {
                    k += 1;
                }
            }
        }
        k as f64 / 64.0
    }
}

/// Three materials on the unit square, symmetric under x ↔ y: air with a high-pressure
/// (300 bar) quarter-disk of air at the origin corner, water (stiffened gas) in a disk on the
/// diagonal and in a pair of disks that are each other's mirror images, and a light gas
/// (γ = 5/3) disk on the diagonal. Every interface starts in pressure equilibrium at 1 bar.
/// Reflecting walls at x = 0 and y = 0, outflow at x = 1 and y = 1.
fn corner_blast(symmetric_split: bool) -> Level<2> {
    let n = 64;
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Cartesian,
        [0.0, 0.0],
        [1.0, 1.0],
        IntVect::new([n, n]),
    )
    .unwrap();
    let config = HydroConfig {
        symmetric_split,
        ..HydroConfig::default()
    };
    let mats = vec![
        stiffened(4.4, 6e8, 1000.0),
        ideal_gas(1.4),
        ideal_gas(5.0 / 3.0),
    ];
    let bc = Boundaries {
        lo: [Boundary::Reflecting, Boundary::Reflecting],
        hi: [Boundary::Outflow, Boundary::Outflow],
    };
    let mut lvl = Level::new(geom, [16, 16], mats, bc, config, 0).unwrap();
    let p0 = 1e5;
    lvl.paint(1, 1.0, p0 / 0.4, [0.0; 3], &|_, _| 1.0);
    lvl.paint(
        1,
        10.0,
        300.0 * p0 / (0.4 * 10.0),
        [0.0; 3],
        &disks(vec![([0.0, 0.0], 0.3)]),
    );
    lvl.paint(
        0,
        1000.0,
        (p0 + 4.4 * 6e8) / (3.4 * 1000.0),
        [0.0; 3],
        &disks(vec![
            ([0.6, 0.6], 0.1),
            ([0.7, 0.25], 0.12),
            ([0.25, 0.7], 0.12),
        ]),
    );
    lvl.paint(
        2,
        0.2,
        p0 / ((2.0 / 3.0) * 0.2),
        [0.0; 3],
        &disks(vec![([0.38, 0.38], 0.08)]),
    );
    lvl
}

/// Number of interior cells (i, j) whose state is not the bitwise transpose of (j, i)'s:
/// per-material volume, mass and internal energy equal, momentum components swapped.
fn asymmetric_cells(lvl: &Level<2>) -> usize {
    let nm = lvl.nmat();
    let at = |c: IntVect<2>| {
        let b = lvl
            .blocks
            .iter()
            .find(|b| b.interior.contains(c))
            .expect("interior cell");
        (b, b.index(c))
    };
    let mut bad = 0;
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let t = IntVect::new([c.0[1], c.0[0]]);
            let (i, (bt, it)) = (b.index(c), at(t));
            let (n, nt) = (b.ncell(), bt.ncell());
            let mut same = b.mom[i].to_bits() == bt.mom[nt + it].to_bits()
                && b.mom[n + i].to_bits() == bt.mom[it].to_bits();
            for m in 0..nm {
                for (f, g) in [(&b.vol, &bt.vol), (&b.mass, &bt.mass), (&b.ie, &bt.ie)] {
                    same &= f[m * n + i].to_bits() == g[m * nt + it].to_bits();
                }
            }
            if !same {
                bad += 1;
            }
        }
    }
    bad
}

// 300 cycles of a corner blast through three materials with the symmetric split: every cell
// equals its transpose bitwise (volumes, masses and internal energies of every material;
// x-momentum of (i, j) = y-momentum of (j, i)), and initial = current + boundary budget to
// 1e-12 relative in per-material mass and total energy (the averaged cycle is a convex
// combination of two conservative ones). The alternating split, which is not symmetric under
// transposition, breaks the bitwise symmetry on the same problem (asserted, so the check can
// fail).
#[test]
fn symmetric_split_keeps_bitwise_xy_symmetry_and_conservation() {
    let mut lvl = corner_blast(true);
    lvl.fill_ghosts();
    assert_eq!(asymmetric_cells(&lvl), 0, "initial state must be symmetric");
    let before = lvl.totals();
    for _ in 0..300 {
        lvl.advance(f64::INFINITY).unwrap();
    }
    let after = lvl.totals();
    let bad = asymmetric_cells(&lvl);
    let (dm, de) = lvl.closure_errors(&before, &after);
    let b = &lvl.budget;
    let left: f64 = b.mass.iter().sum::<f64>() / before.mass.iter().sum::<f64>();
    println!(
        "t = {:.3e} s: {bad} asymmetric cells; mass left {:.2} %; closure mass {dm:.1e} energy {de:.1e}",
        lvl.time,
        100.0 * left
    );
    assert_eq!(bad, 0, "{bad} cells differ from their transpose");
    assert!(left > 1e-3, "the blast must reach the outflow boundary");
    assert!(
        dm < 1e-12 && de < 1e-12,
        "closure mass {dm:e} energy {de:e}"
    );

    let mut alt = corner_blast(false);
    alt.fill_ghosts();
    for _ in 0..300 {
        alt.advance(f64::INFINITY).unwrap();
    }
    let bad_alt = asymmetric_cells(&alt);
    println!("alternating split: {bad_alt} asymmetric cells");
    assert!(
        bad_alt > 0,
        "the alternating split was expected to break the symmetry"
    );
}
