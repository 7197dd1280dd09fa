//! The hydro scheme on a mesh of blocks on several refinement levels: ghost cells filled across
//! coarse–fine boundaries (piecewise-constant prolongation, summed restriction) and the
//! coarse–fine flux correction keep every conserved quantity, per material, to round-off, keep
//! a uniform flow uniform across the refinement boundaries, and give the same bits for any
//! thread count.

use crate::common::{disk, ideal_gas, stiffened};
use didymos_amr::{CoordSys, Geometry, IntVect};
use didymos_physics::hydro::{Boundaries, Boundary, HydroConfig, Level, MaterialModel};

/// 64 × 64 level-0 cells in 16 × 16 blocks on the unit square: the centre 2 × 2 base blocks
/// refined once, and the level-1 block next to the centre refined again (2:1 balanced: every
/// block touching a level-2 block is on level 1).
fn refined_leaves() -> Vec<(u32, IntVect<2>)> {
    let mut leaves = Vec::new();
    let centre = |i: i64, j: i64| (1..=2).contains(&i) && (1..=2).contains(&j);
    for j in 0..4 {
        for i in 0..4 {
            if !centre(i, j) {
                leaves.push((0, IntVect::new([i, j])));
            }
        }
    }
    for j in 2..6 {
        for i in 2..6 {
            if (i, j) != (3, 3) {
                leaves.push((1, IntVect::new([i, j])));
            }
        }
    }
    for j in 6..8 {
        for i in 6..8 {
            leaves.push((2, IntVect::new([i, j])));
        }
    }
    leaves
}

fn refined_box(mats: Vec<MaterialModel>) -> Level<2> {
    let geom = Geometry::<2>::from_bounds(
        CoordSys::Cartesian,
        [0.0, 0.0],
        [1.0, 1.0],
        IntVect::new([64, 64]),
    )
    .unwrap();
    Level::with_leaves(
        geom,
        [16, 16],
        &refined_leaves(),
        mats,
        Boundaries::all(Boundary::Periodic),
        HydroConfig::default(),
        0,
    )
    .unwrap()
}

/// The three-material periodic box of the single-level conservation test on the refined mesh:
/// a dense stiffened-gas disk moving diagonally across the refinement boundaries and a
/// high-pressure gas disk whose shock crosses them.
fn three_material_refined_box() -> Level<2> {
    let mats = vec![
        stiffened(4.4, 6e8, 1000.0),
        ideal_gas(1.4),
        ideal_gas(5.0 / 3.0),
    ];
    let mut lvl = refined_box(mats);
    lvl.paint(1, 1.0, 2.5e5, [0.0; 3], &|_, _| 1.0);
    lvl.paint(
        0,
        1000.0,
        (1e5 + 4.4 * 6e8) / (3.4 * 1000.0),
        [30.0, 20.0, 0.0],
        &disk([0.35, 0.4], 0.18),
    );
    lvl.paint(2, 5.0, 3.0e6, [0.0; 3], &disk([0.7, 0.65], 0.12));
    lvl.fill_ghosts();
    lvl
}

// Closed box on three levels, 400 cycles: per-material mass, both momentum components and
// total energy conserved to 1e-12 relative (every update is a face flux, and at coarse–fine
// faces the coarse side takes the sum of the fine fluxes; the bound leaves room for round-off
// accumulation only).
#[test]
fn refined_closed_box_conserves_to_round_off() {
    let mut lvl = three_material_refined_box();
    assert_eq!(lvl.blocks.len(), 31);
    let t0 = lvl.totals();
    for _ in 0..400 {
        lvl.advance(f64::INFINITY).unwrap();
    }
    let t1 = lvl.totals();
    let p_scale = t0.mass.iter().sum::<f64>() * 30.0;
    for m in 0..3 {
        let dm = (t1.mass[m] - t0.mass[m]).abs() / t0.mass[m];
        println!("material {m}: mass {dm:.2e}");
        assert!(dm < 1e-12, "mass of material {m}: {dm:e}");
    }
    for d in 0..2 {
        let dp = (t1.momentum[d] - t0.momentum[d]).abs() / p_scale;
        println!("momentum {d}: {dp:.2e}");
        assert!(dp < 1e-12, "momentum {d}: {dp:e}");
    }
    let de = (t1.energy() - t0.energy()).abs() / t0.energy();
    println!("energy {de:.2e}; time {:.3e} s", lvl.time);
    assert!(de < 1e-12, "total energy: {de:e}");
}

// A uniform flow carrying a material interface at constant pressure across the coarse–fine
// boundaries in both directions (the velocity points into and out of the refined centre over
// the run): pressure and velocity stay uniform to 1e-12 relative. Exact for the scheme: the
// prolonged and restricted ghost states are the uniform state, and the flux correction moves
// volume and mass of each material at its own density.
#[test]
fn uniform_flow_with_interface_stays_uniform_across_levels() {
    let (p0, u0, v0) = (1.0e5, 40.0, -25.0);
    let mut lvl = refined_box(vec![ideal_gas(1.4), ideal_gas(5.0 / 3.0)]);
    // Ideal gas: e = p / ((γ − 1) ρ).
    lvl.paint(0, 1.0, p0 / (0.4 * 1.0), [u0, v0, 0.0], &|_, _| 1.0);
    lvl.paint(
        1,
        3.0,
        p0 / ((2.0 / 3.0) * 3.0),
        [u0, v0, 0.0],
        &disk([0.45, 0.55], 0.2),
    );
    lvl.fill_ghosts();
    let t_end = 0.01; // the disk moves 0.4 and 0.25: across the refined centre and out
    while lvl.time < t_end {
        lvl.advance(t_end).unwrap();
    }
    let (mut dp, mut du) = (0.0f64, 0.0f64);
    for b in &lvl.blocks {
        for c in b.interior.cells() {
            let (_, u, p) = lvl.mixture(b, b.index(c));
            dp = dp.max((p - p0).abs() / p0);
            du = du.max(((u[0] - u0).powi(2) + (u[1] - v0).powi(2)).sqrt() / u0.hypot(v0));
        }
    }
    println!(
        "after {} cycles: max |p − p0|/p0 {dp:.2e}, |u − u0|/|u0| {du:.2e}",
        lvl.cycle
    );
    assert!(dp < 1e-12, "pressure {dp:e}");
    assert!(du < 1e-12, "velocity {du:e}");
}

// With refinement, results are bitwise identical with 1 and 2 threads.
#[test]
fn refined_mesh_is_bitwise_identical_across_thread_counts() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut lvl = three_material_refined_box();
            for _ in 0..40 {
                lvl.advance(f64::INFINITY).unwrap();
            }
            let mut bits = Vec::new();
            for b in &lvl.blocks {
                for v in b.mass.iter().chain(&b.ie).chain(&b.vol).chain(&b.mom) {
                    bits.push(v.to_bits());
                }
            }
            (bits, lvl.time.to_bits())
        })
    };
    assert_eq!(run(1), run(2));
}

/// The refined leaves with the level-1 ring moved by one base block: the centre refined block
/// set shifted to base blocks (0..=1, 1..=2), without the level-2 blocks.
fn shifted_leaves() -> Vec<(u32, IntVect<2>)> {
    let mut leaves = Vec::new();
    let refined = |i: i64, j: i64| (0..=1).contains(&i) && (1..=2).contains(&j);
    for j in 0..4 {
        for i in 0..4 {
            if refined(i, j) {
                for cj in 0..2 {
                    for ci in 0..2 {
                        leaves.push((1, IntVect::new([2 * i + ci, 2 * j + cj])));
                    }
                }
            } else {
                leaves.push((0, IntVect::new([i, j])));
            }
        }
    }
    leaves
}

// Regridding carries the state conservatively: alternating between two meshes every 20
// cycles (blocks refined, coarsened, and refined by two levels in one step) while the shock
// and the interfaces move, per-material mass, momentum and total energy are conserved to 1e-12
// relative (prolongation scales each extensive quantity by the cells' volume ratio, 1/4 here;
// restriction sums).
#[test]
fn regrids_conserve_to_round_off() {
    let mut lvl = three_material_refined_box();
    let t0 = lvl.totals();
    let meshes = [shifted_leaves(), refined_leaves()];
    for k in 0..10 {
        for _ in 0..20 {
            lvl.advance(f64::INFINITY).unwrap();
        }
        lvl.regrid(&meshes[k % 2]).unwrap();
    }
    let t1 = lvl.totals();
    let p_scale = t0.mass.iter().sum::<f64>() * 30.0;
    for m in 0..3 {
        let dm = (t1.mass[m] - t0.mass[m]).abs() / t0.mass[m];
        println!("material {m}: mass {dm:.2e}");
        assert!(dm < 1e-12, "mass of material {m}: {dm:e}");
    }
    for d in 0..2 {
        let dp = (t1.momentum[d] - t0.momentum[d]).abs() / p_scale;
        assert!(dp < 1e-12, "momentum {d}: {dp:e}");
    }
    let de = (t1.energy() - t0.energy()).abs() / t0.energy();
    println!("energy {de:.2e} after 10 regrids");
    assert!(de < 1e-12, "total energy: {de:e}");
}

// Refining every block and coarsening back returns every field: bitwise in cells prolonged
// piecewise constant (mixed cells and those next to an interface: the children hold exact
// quarters, whose sum is exact), and to round-off in pure cells, prolonged linearly: the
// reconstruction is conservative, and the kinetic energy its velocity slopes add is taken
// from the internal energy and returned by the coarsening's kinetic-energy defect. Bound:
// 1e-13 of each quantity's largest magnitude on the mesh (a few hundred ulp).
#[test]
fn refine_then_coarsen_is_the_identity() {
    let mut lvl = three_material_refined_box();
    for _ in 0..10 {
        lvl.advance(f64::INFINITY).unwrap();
    }
    let before = lvl.leaves();
    let snapshot = cell_values(&lvl);
    let mut finer = Vec::new();
    for &(l, j) in &before {
        for cj in 0..2 {
            for ci in 0..2 {
                finer.push((l + 1, IntVect::new([2 * j.0[0] + ci, 2 * j.0[1] + cj])));
            }
        }
    }
    lvl.regrid(&finer).unwrap();
    assert_eq!(lvl.blocks.len(), 4 * before.len());
    lvl.regrid(&before).unwrap();
    let after = cell_values(&lvl);
    let (mut exact, mut worst) = (0usize, 0.0f64);
    for k in 0..11 {
        let scale = snapshot.iter().map(|v| v[k].abs()).fold(0.0, f64::max);
        for (a, b) in snapshot.iter().zip(&after) {
            worst = worst.max((a[k] - b[k]).abs() / scale);
        }
    }
    for (a, b) in snapshot.iter().zip(&after) {
        if a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()) {
            exact += 1;
        }
    }
    println!(
        "refine then coarsen: {exact} of {} cells bitwise, largest deviation {worst:.1e}",
        snapshot.len()
    );
    assert!(worst <= 1e-13, "largest relative deviation {worst:e}");
    assert!(exact > 0, "no cell returned bitwise");
}

/// Every interior cell's volumes, masses, energies (three materials) and momenta, block by
/// block.
fn cell_values(lvl: &Level<2>) -> Vec<[f64; 11]> {
    let mut v = Vec::new();
    for b in &lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let i = b.index(c);
            let mut q = [0.0; 11];
            for m in 0..3 {
                q[3 * m] = b.vol[m * n + i];
                q[3 * m + 1] = b.mass[m * n + i];
                q[3 * m + 2] = b.ie[m * n + i];
            }
            q[9] = b.mom[i];
            q[10] = b.mom[n + i];
            v.push(q);
        }
    }
    v
}

// A mesh that is not 2:1 balanced or does not cover the domain is refused with a message.
#[test]
fn unbalanced_or_incomplete_meshes_are_refused() {
    let mut lvl = three_material_refined_box();
    // A level-2 block next to a level-0 block: drop the level-1 ring around the level-2 blocks.
    let mut bad: Vec<(u32, IntVect<2>)> = refined_leaves();
    bad.retain(|&(l, _)| l == 0);
    bad.push((0, IntVect::new([1, 1])));
    bad.push((0, IntVect::new([2, 1])));
    bad.push((0, IntVect::new([1, 2])));
    for j in 4..6 {
        for i in 4..6 {
            bad.push((1, IntVect::new([i, j])));
        }
    }
    for j in 6..8 {
        for i in 6..8 {
            bad.push((2, IntVect::new([i, j])));
        }
    }
    let err = lvl.regrid(&bad).unwrap_err();
    assert!(err.contains("cover") || err.contains("2:1"), "{err}");
    let mut lvl = three_material_refined_box();
    let mut short = refined_leaves();
    short.pop();
    let err = lvl.regrid(&short).unwrap_err();
    assert!(err.contains("cover"), "{err}");
}
