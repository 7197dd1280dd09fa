//! Tests of the block tree: 2:1 balance across faces, edges and corners after random regrids,
//! exact tiling, neighbour queries, Morton order and weighted partitioning, in 1-D, 2-D and 3-D.
//!
//! Every property is checked by brute force over the leaves on the finest lattice (explicit
//! integer boxes, pairwise overlap and contact tests), written independently of the tree code;
//! the hand-checked cases list their expected leaves explicitly.

use std::collections::BTreeSet;
use std::ops::Range;

use didymos_amr::tree::{
    neighbour_offsets, partition, BlockId, BlockTree, Neighbour, Origin, PartitionError,
    RegridFlag, TreeError,
};
use didymos_amr::IntVect;
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Independent helpers
// ---------------------------------------------------------------------------------------------

fn id<const D: usize>(level: u32, index: [i64; D]) -> BlockId<D> {
    BlockId::new(level, IntVect(index))
}

/// Closed-open box `[lo, hi)` of a block on the block lattice of `lattice` (≥ its level).
fn fine_box<const D: usize>(b: BlockId<D>, lattice: u32) -> ([i64; D], [i64; D]) {
    let s = 1i64 << (lattice - b.level);
    let lo = b.index.0.map(|c| c * s);
    let hi = lo.map(|c| c + s);
    (lo, hi)
}

/// The closed regions share at least one point (faces, edges, corners).
fn touch<const D: usize>(a: &([i64; D], [i64; D]), b: &([i64; D], [i64; D])) -> bool {
    (0..D).all(|d| a.0[d] <= b.1[d] && b.0[d] <= a.1[d])
}

/// The open regions intersect (the boxes share a cell).
fn overlap<const D: usize>(a: &([i64; D], [i64; D]), b: &([i64; D], [i64; D])) -> bool {
    (0..D).all(|d| a.0[d] < b.1[d] && b.0[d] < a.1[d])
}

/// SplitMix64 finaliser: a reproducible hash for random flags.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform number in [0, 1) from a seed, a round, a salt and a block.
fn unit<const D: usize>(seed: u64, round: u32, salt: u64, b: BlockId<D>) -> f64 {
    let mut h = mix(seed ^ (u64::from(round) << 40) ^ salt);
    h = mix(h ^ u64::from(b.level));
    for c in b.index.0 {
        h = mix(h ^ c as u64);
    }
    (h >> 11) as f64 / (1u64 << 53) as f64
}

/// Random flags: refine with probability `p_ref` below `level_cap`; else coarsen if the
/// leaf's family is picked (probability `p_coarse`, drawn per parent so that whole families
/// get flagged and merges happen) and the leaf itself is (probability 0.95).
fn random_flags<const D: usize>(
    tree: &BlockTree<D>,
    seed: u64,
    round: u32,
    p_ref: f64,
    p_coarse: f64,
    level_cap: u32,
) -> Vec<RegridFlag> {
    tree.leaves()
        .iter()
        .map(|&b| {
            if b.level < level_cap && unit(seed, round, 1, b) < p_ref {
                RegridFlag::Refine
            } else if b
                .parent()
                .is_some_and(|p| unit(seed, round, 2, p) < p_coarse)
                && unit(seed, round, 3, b) < 0.95
            {
                RegridFlag::Coarsen
            } else {
                RegridFlag::Keep
            }
        })
        .collect()
}

/// Brute-force check of the tree invariants on the `max_level` lattice: levels within
/// `max_level`, leaves inside the domain, pairwise disjoint, total volume equal to the domain's,
/// and any two touching leaves (closed regions sharing a point) at most one level apart.
fn assert_invariants<const D: usize>(tree: &BlockTree<D>, base: [i64; D], max_level: u32) {
    let leaves = tree.leaves();
    let boxes: Vec<_> = leaves.iter().map(|&b| fine_box(b, max_level)).collect();
    let mut volume: u128 = 0;
    for (b, bx) in leaves.iter().zip(&boxes) {
        assert!(
            b.level <= max_level,
            "{b} deeper than max level {max_level}"
        );
        for d in 0..D {
            assert!(
                bx.0[d] >= 0 && bx.1[d] <= base[d] << max_level,
                "{b} outside the domain"
            );
        }
        volume += (0..D)
            .map(|d| (bx.1[d] - bx.0[d]) as u128)
            .product::<u128>();
    }
    let domain: u128 = base.iter().map(|&n| (n << max_level) as u128).product();
    assert_eq!(volume, domain, "leaves do not tile the domain by volume");
    for i in 0..leaves.len() {
        for j in i + 1..leaves.len() {
            assert!(
                !overlap(&boxes[i], &boxes[j]),
                "{} overlaps {}",
                leaves[i],
                leaves[j]
            );
            if touch(&boxes[i], &boxes[j]) {
                assert!(
                    leaves[i].level.abs_diff(leaves[j].level) <= 1,
                    "2:1 violated: {} touches {}",
                    leaves[i],
                    leaves[j]
                );
            }
        }
    }
    let mut sorted = leaves.to_vec();
    sorted.sort();
    assert_eq!(sorted, leaves, "leaves() is not sorted");
    let finest = leaves.iter().map(|b| b.level).max().unwrap_or(0);
    assert_eq!(tree.finest_level(), finest);
}

/// Brute-force check that `new` follows from `old` and `flags`, and that its origins are
/// right.
fn assert_regrid_consistent<const D: usize>(
    old: &BlockTree<D>,
    flags: &[RegridFlag],
    new: &BlockTree<D>,
    origin: &[Origin<D>],
    max_level: u32,
) {
    let old_set: BTreeSet<BlockId<D>> = old.leaves().iter().copied().collect();
    let flag_of = |b: BlockId<D>| {
        old.leaves()
            .iter()
            .position(|&x| x == b)
            .map(|i| flags[i])
            .unwrap_or(RegridFlag::Keep)
    };
    assert_eq!(origin.len(), new.num_leaves());
    for (&b, &o) in new.leaves().iter().zip(origin) {
        let children: Vec<BlockId<D>> = (0..1usize << D)
            .map(|m| {
                BlockId::new(
                    b.level + 1,
                    IntVect(std::array::from_fn(|d| {
                        2 * b.index[d] + ((m >> d) & 1) as i64
                    })),
                )
            })
            .collect();
        match o {
            Origin::Unchanged => assert!(old_set.contains(&b), "{b} marked unchanged"),
            Origin::Refined { parent } => {
                let p = BlockId::new(b.level - 1, IntVect(b.index.0.map(|c| c.div_euclid(2))));
                assert_eq!(parent, p);
                assert!(old_set.contains(&p), "{b} refined from a non-leaf");
            }
            Origin::Coarsened => {
                for c in &children {
                    assert!(old_set.contains(c), "{b} coarsened from a non-leaf {c}");
                    assert_eq!(flag_of(*c), RegridFlag::Coarsen, "{c} merged unflagged");
                }
            }
        }
    }
    // Every leaf flagged for refinement below max level is covered by finer leaves now.
    for (&b, &f) in old.leaves().iter().zip(flags) {
        if f == RegridFlag::Refine && b.level < max_level {
            let bb = fine_box(b, max_level);
            for &n in new.leaves() {
                if overlap(&bb, &fine_box(n, max_level)) {
                    assert!(
                        n.level > b.level,
                        "{b} flagged for refinement, {n} covers it"
                    );
                }
            }
        }
    }
}

/// A random balanced tree from `rounds` regrids with random flags.
#[allow(clippy::too_many_arguments)]
fn random_tree<const D: usize>(
    base: [i64; D],
    max_level: u32,
    seed: u64,
    rounds: u32,
    p_ref: f64,
    p_coarse: f64,
    level_cap: u32,
) -> BlockTree<D> {
    let mut tree = BlockTree::new(IntVect(base), IntVect::splat(4), max_level).expect("tree");
    for round in 0..rounds {
        let flags = random_flags(&tree, seed, round, p_ref, p_coarse, level_cap);
        tree = tree.regrid_flags(&flags).expect("flags").tree;
    }
    tree
}

// ---------------------------------------------------------------------------------------------
// Balance and tiling under random regrids
// ---------------------------------------------------------------------------------------------

fn run_random_regrids<const D: usize>(
    base: [i64; D],
    max_level: u32,
    seed: u64,
    rounds: u32,
    p_ref: f64,
    p_coarse: f64,
    use_closures: bool,
) {
    let mut tree = BlockTree::new(IntVect(base), IntVect::splat(8), max_level).expect("tree");
    for round in 0..rounds {
        let flags = random_flags(&tree, seed, round, p_ref, p_coarse, max_level + 1);
        let out = if use_closures {
            let lookup =
                |b: BlockId<D>, want: RegridFlag| tree.position(b).map(|i| flags[i]) == Some(want);
            tree.regrid(&|b| lookup(b, RegridFlag::Refine), &|b| {
                lookup(b, RegridFlag::Coarsen)
            })
        } else {
            tree.regrid_flags(&flags).expect("flag count")
        };
        assert_invariants(&out.tree, base, max_level);
        assert_regrid_consistent(&tree, &flags, &out.tree, &out.origin, max_level);
        // The library's own validation accepts the result (round trip through a leaf list).
        let rebuilt = BlockTree::from_leaves(
            IntVect(base),
            IntVect::splat(8),
            max_level,
            out.tree.leaves().iter().rev().copied(),
        );
        assert_eq!(rebuilt.as_ref(), Ok(&out.tree));
        // A regrid without flags changes nothing.
        let idle = out.tree.regrid(&|_| false, &|_| false);
        assert_eq!(idle.tree, out.tree);
        assert!(!idle.changed());
        tree = out.tree;
    }
}

/// Counts of what random regrids did: (merged families, complete flagged families refused by
/// balance, leaves refined by balance without a flag), by brute force over the old leaves.
fn regrid_stats<const D: usize>(
    base: [i64; D],
    max_level: u32,
    seeds: Range<u64>,
    rounds: u32,
    p_ref: f64,
    p_coarse: f64,
) -> (usize, usize, usize) {
    let (mut merged, mut refused, mut forced) = (0, 0, 0);
    for seed in seeds {
        let mut tree = BlockTree::new(IntVect(base), IntVect::splat(8), max_level).expect("tree");
        for round in 0..rounds {
            let flags = random_flags(&tree, seed, round, p_ref, p_coarse, max_level);
            let out = tree.regrid_flags(&flags).expect("flags");
            let new: BTreeSet<BlockId<D>> = out.tree.leaves().iter().copied().collect();
            let mut families: Vec<BlockId<D>> = Vec::new();
            for (&b, &f) in tree.leaves().iter().zip(&flags) {
                let gone = !new.contains(&b);
                let finer = gone && !b.parent().is_some_and(|p| new.contains(&p));
                if f != RegridFlag::Refine && finer && b.level < max_level {
                    forced += 1;
                }
                if f == RegridFlag::Coarsen {
                    families.extend(b.parent());
                }
            }
            families.sort();
            for w in families.chunk_by(|a, b| a == b) {
                if w.len() == 1 << D {
                    if new.contains(&w[0]) {
                        merged += 1;
                    } else {
                        refused += 1;
                    }
                }
            }
            tree = out.tree;
        }
    }
    (merged, refused, forced)
}

#[test]
fn random_regrids_exercise_merges_and_forcing() {
    // Guards the property tests against vacuity: with the flag generator they use, merges,
    // refused merges and balance-forced refinements all occur. Measured with 20 fixed seeds:
    // 2-D 34 merged, 37 refused, 133 forced; 3-D 29, 20, 91.
    let (m2, r2, f2) = regrid_stats([3, 2], 4, 0..20, 5, 0.15, 0.5);
    let (m3, r3, f3) = regrid_stats([2, 2, 1], 3, 0..20, 5, 0.08, 0.8);
    eprintln!(
        "2-D: merged {m2}, refused {r2}, forced {f2}; 3-D: merged {m3}, refused {r3}, forced {f3}"
    );
    assert!(m2 > 0 && r2 > 0 && f2 > 0);
    assert!(m3 > 0 && r3 > 0 && f3 > 0);
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_regrids_stay_balanced_2d(
        bx in 1i64..=3, by in 1i64..=3, max_level in 3u32..=4, seed in any::<u64>(),
        rounds in 2u32..=5, p_ref in 0.05f64..0.35, p_coarse in 0.0f64..0.6,
    ) {
        run_random_regrids([bx, by], max_level, seed, rounds, p_ref, p_coarse, false);
    }

    #[test]
    fn random_regrids_stay_balanced_1d(
        bx in 1i64..=5, max_level in 3u32..=6, seed in any::<u64>(),
        rounds in 2u32..=7, p_ref in 0.05f64..0.5, p_coarse in 0.0f64..0.6,
    ) {
        run_random_regrids([bx], max_level, seed, rounds, p_ref, p_coarse, true);
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_regrids_stay_balanced_3d(
        bx in 1i64..=2, by in 1i64..=2, bz in 1i64..=2, max_level in 3u32..=4,
        seed in any::<u64>(), rounds in 2u32..=5, p_ref in 0.03f64..0.15,
        p_coarse in 0.0f64..0.9,
    ) {
        run_random_regrids([bx, by, bz], max_level, seed, rounds, p_ref, p_coarse, true);
    }
}

// ---------------------------------------------------------------------------------------------
// Refine everything, then coarsen everything
// ---------------------------------------------------------------------------------------------

fn refine_all_then_coarsen_all<const D: usize>(tree: &BlockTree<D>) {
    let fine = tree.regrid(&|_| true, &|_| false);
    assert_eq!(fine.tree.num_leaves(), tree.num_leaves() << D);
    for (b, o) in fine.iter() {
        assert!(matches!(o, Origin::Refined { .. }), "{b}: {o:?}");
    }
    let coarse = fine.tree.regrid(&|_| false, &|_| true);
    assert_eq!(
        &coarse.tree, tree,
        "refine-all then coarsen-all is not the identity"
    );
    assert!(coarse.origin.iter().all(|o| *o == Origin::Coarsened));
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn refine_all_then_coarsen_all_is_identity_2d(
        bx in 1i64..=3, by in 1i64..=3, seed in any::<u64>(), rounds in 0u32..=4,
        p_ref in 0.05f64..0.4,
    ) {
        // Leaves stay below max level 4 (refinement flags only below level 3), so refining
        // everything is possible.
        let tree = random_tree([bx, by], 4, seed, rounds, p_ref, 0.2, 3);
        prop_assert!(tree.finest_level() <= 3);
        refine_all_then_coarsen_all(&tree);
    }

    #[test]
    fn refine_all_then_coarsen_all_is_identity_3d(
        bx in 1i64..=2, by in 1i64..=2, bz in 1i64..=2, seed in any::<u64>(),
        rounds in 0u32..=3, p_ref in 0.05f64..0.3,
    ) {
        let tree = random_tree([bx, by, bz], 3, seed, rounds, p_ref, 0.2, 2);
        prop_assert!(tree.finest_level() <= 2);
        refine_all_then_coarsen_all(&tree);
    }
}

// ---------------------------------------------------------------------------------------------
// Neighbour queries against brute force
// ---------------------------------------------------------------------------------------------

/// What lies across `offset` of leaf `x`, found by scanning all leaves on the finest lattice.
fn brute_neighbour<const D: usize>(
    tree: &BlockTree<D>,
    x: BlockId<D>,
    offset: IntVect<D>,
    base: [i64; D],
) -> Neighbour<D> {
    let lat = tree.max_level();
    let n = x.index + offset;
    if (0..D).any(|d| n[d] < 0 || n[d] >= base[d] << x.level) {
        return Neighbour::Boundary;
    }
    let region = fine_box(BlockId::new(x.level, n), lat);
    let xb = fine_box(x, lat);
    let inside: Vec<BlockId<D>> = tree
        .leaves()
        .iter()
        .copied()
        .filter(|&b| overlap(&fine_box(b, lat), &region))
        .collect();
    assert!(!inside.is_empty(), "no leaf covers an interior region");
    if inside.len() == 1 {
        let c = inside[0];
        assert!(
            c.level <= x.level,
            "one finer leaf cannot cover a block region"
        );
        if c.level == x.level {
            return Neighbour::Same(c);
        }
        assert_eq!(c.level + 1, x.level, "{c} next to {x}: not balanced");
        return Neighbour::Coarser(c);
    }
    // A refined region: the leaves in it that touch `x` (deeper leaves may sit on its far
    // side, not touching `x`).
    let mut finer: Vec<BlockId<D>> = inside
        .into_iter()
        .filter(|&b| touch(&fine_box(b, lat), &xb))
        .collect();
    assert!(
        finer.iter().all(|b| b.level == x.level + 1),
        "leaves {finer:?} touching {x}: not balanced"
    );
    finer.sort();
    Neighbour::Finer(finer)
}

fn check_neighbours<const D: usize>(tree: &BlockTree<D>, base: [i64; D]) -> usize {
    let offsets: Vec<IntVect<D>> = neighbour_offsets().collect();
    assert_eq!(offsets.len(), 3usize.pow(D as u32) - 1);
    let mut finer_seen = 0;
    for &x in tree.leaves() {
        let all = tree.neighbours(x).expect("leaf");
        assert_eq!(all.len(), offsets.len());
        for (&o, (o2, got)) in offsets.iter().zip(&all) {
            assert_eq!(o, *o2);
            let want = brute_neighbour(tree, x, o, base);
            assert_eq!(got, &want, "leaf {x}, offset {o}");
            assert_eq!(tree.neighbour(x, o).as_ref(), Ok(&want));
            if let Neighbour::Finer(v) = &want {
                // One finer leaf per corner, 2^(number of zero offset components) in general.
                let zeros = o.0.iter().filter(|&&c| c == 0).count();
                assert_eq!(v.len(), 1 << zeros);
                finer_seen += 1;
            }
        }
    }
    finer_seen
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn neighbours_match_brute_force_2d(
        bx in 1i64..=3, by in 1i64..=3, seed in any::<u64>(), rounds in 1u32..=4,
        p_ref in 0.1f64..0.4,
    ) {
        let base = [bx, by];
        let tree = random_tree(base, 3, seed, rounds, p_ref, 0.3, 3);
        check_neighbours(&tree, base);
    }

    #[test]
    fn neighbours_match_brute_force_3d(
        bx in 1i64..=2, by in 1i64..=2, bz in 1i64..=2, seed in any::<u64>(),
        rounds in 1u32..=3, p_ref in 0.05f64..0.25,
    ) {
        let base = [bx, by, bz];
        let tree = random_tree(base, 3, seed, rounds, p_ref, 0.3, 3);
        check_neighbours(&tree, base);
    }
}

#[test]
fn neighbour_query_sees_finer_leaves() {
    // A fixed 3-D tree with refinement: the brute-force comparison must meet Finer answers
    // (else the random trees above could pass without ever exercising them).
    let base = [2, 2, 2];
    let tree = random_tree(base, 3, 7, 3, 0.2, 0.0, 3);
    assert!(tree.finest_level() >= 2);
    assert!(check_neighbours(&tree, base) > 0);
}

#[test]
fn neighbour_query_errors() {
    let tree = BlockTree::<2>::new(IntVect([2, 2]), IntVect([4, 4]), 2).expect("tree");
    assert_eq!(
        tree.neighbour(id(0, [0, 0]), IntVect([0, 0])),
        Err(TreeError::BadOffset { offset: vec![0, 0] })
    );
    assert_eq!(
        tree.neighbour(id(0, [0, 0]), IntVect([2, 0])),
        Err(TreeError::BadOffset { offset: vec![2, 0] })
    );
    assert_eq!(
        tree.neighbour(id(1, [0, 0]), IntVect([1, 0])),
        Err(TreeError::NotALeaf {
            level: 1,
            index: vec![0, 0]
        })
    );
}

// ---------------------------------------------------------------------------------------------
// Morton order and partition
// ---------------------------------------------------------------------------------------------

/// `msb(x) < msb(y)`, without computing either (Chan's trick).
fn less_msb(x: u64, y: u64) -> bool {
    x < y && x < (x ^ y)
}

/// Z-order comparison of two points with non-negative coordinates, axis `D−1` most
/// significant at equal bit positions, written independently of `IntVect::morton_key`.
fn morton_less<const D: usize>(a: [i64; D], b: [i64; D]) -> bool {
    let mut j = D - 1;
    let mut x = (a[j] ^ b[j]) as u64;
    for k in (0..D - 1).rev() {
        let y = (a[k] ^ b[k]) as u64;
        if less_msb(x, y) {
            j = k;
            x = y;
        }
    }
    a[j] < b[j]
}

fn check_morton<const D: usize>(tree: &BlockTree<D>) {
    let order = tree.morton_order();
    let mut sorted = order.clone();
    sorted.sort();
    assert_eq!(sorted, tree.leaves(), "morton order is not a permutation");
    let lat = tree.finest_level();
    for w in order.windows(2) {
        assert!(
            morton_less(fine_box(w[0], lat).0, fine_box(w[1], lat).0),
            "{} before {} breaks Z order",
            w[0],
            w[1]
        );
    }
    // Every root's subtree (an aligned cube on the finest lattice) is one contiguous run.
    let root_of = |b: &BlockId<D>| b.index.0.map(|c| c >> b.level);
    let mut seen = BTreeSet::new();
    let mut prev = None;
    for b in &order {
        let r = root_of(b);
        if prev != Some(r) {
            assert!(seen.insert(r), "subtree of root {r:?} is split");
            prev = Some(r);
        }
    }
    // Equal weights: every part within one block of the ideal count.
    let weights = vec![1.0; order.len()];
    for parts in [1, 2, 3, 7] {
        let ranges = partition(&weights, parts).expect("partition");
        let ideal = order.len() as f64 / parts as f64;
        for r in &ranges {
            assert!((r.len() as f64 - ideal).abs() <= 1.0, "{r:?} vs {ideal}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn morton_order_is_a_z_ordered_permutation_2d(
        bx in 1i64..=3, by in 1i64..=3, seed in any::<u64>(), rounds in 0u32..=4,
        p_ref in 0.05f64..0.4,
    ) {
        check_morton(&random_tree([bx, by], 4, seed, rounds, p_ref, 0.2, 4));
    }

    #[test]
    fn morton_order_is_a_z_ordered_permutation_3d(
        bx in 1i64..=2, by in 1i64..=2, bz in 1i64..=2, seed in any::<u64>(),
        rounds in 0u32..=3, p_ref in 0.05f64..0.2,
    ) {
        check_morton(&random_tree([bx, by, bz], 3, seed, rounds, p_ref, 0.2, 3));
    }

    #[test]
    fn partition_is_contiguous_and_balanced(
        weights in proptest::collection::vec(prop_oneof![Just(0.0), 0.0f64..10.0], 0..300),
        parts in 1usize..=16,
    ) {
        let ranges = partition(&weights, parts).expect("valid input");
        prop_assert_eq!(ranges.len(), parts);
        prop_assert_eq!(ranges[0].start, 0);
        prop_assert_eq!(ranges[parts - 1].end, weights.len());
        for w in ranges.windows(2) {
            prop_assert_eq!(w[0].end, w[1].start);
        }
        let total: f64 = weights.iter().sum();
        let wmax = weights.iter().copied().fold(0.0, f64::max);
        if total > 0.0 {
            // Each cut within half the largest weight of its ideal place, so each part within
            // one largest weight of total/parts; 1e-9·total allows for summation rounding.
            for r in &ranges {
                let w: f64 = weights[r.clone()].iter().sum();
                prop_assert!(
                    (w - total / parts as f64).abs() <= wmax + 1e-9 * total,
                    "part {:?} weight {} vs ideal {}", r, w, total / parts as f64
                );
            }
        } else {
            for r in &ranges {
                prop_assert!((r.len() as f64 - weights.len() as f64 / parts as f64).abs() < 1.0);
            }
        }
    }
}

#[test]
fn partition_by_hand() {
    assert_eq!(partition(&[1.0; 4], 2), Ok(vec![0..2, 2..4]));
    // Ideal 3: the first item alone weighs 3.
    assert_eq!(partition(&[3.0, 1.0, 1.0, 1.0], 2), Ok(vec![0..1, 1..4]));
    // More parts than items: trailing or interleaved empty parts, still contiguous.
    assert_eq!(partition(&[1.0, 1.0], 4), Ok(vec![0..0, 0..1, 1..1, 1..2]));
    assert_eq!(partition(&[1.0], 0), Err(PartitionError::ZeroParts));
    assert_eq!(
        partition(&[1.0, -2.0], 2),
        Err(PartitionError::BadWeight {
            index: 1,
            value: -2.0
        })
    );
    assert!(matches!(
        partition(&[f64::NAN], 1),
        Err(PartitionError::BadWeight { index: 0, .. })
    ));
}

#[test]
fn morton_order_by_hand_2d() {
    // 2×2 roots, root (0,0) refined. On the level-1 lattice the lowest corners are
    // (0,0) (1,0) (0,1) (1,1) for the children and (2,0) (0,2) (2,2) for the roots, with
    // Z keys 0 1 2 3 4 8 12 (x bit lowest).
    let tree = BlockTree::<2>::new(IntVect([2, 2]), IntVect([4, 4]), 2)
        .expect("tree")
        .regrid(&|b| b == id(0, [0, 0]), &|_| false)
        .tree;
    assert_eq!(
        tree.morton_order(),
        vec![
            id(1, [0, 0]),
            id(1, [1, 0]),
            id(1, [0, 1]),
            id(1, [1, 1]),
            id(0, [1, 0]),
            id(0, [0, 1]),
            id(0, [1, 1]),
        ]
    );
}

// ---------------------------------------------------------------------------------------------
// Hand-checked cases
// ---------------------------------------------------------------------------------------------

#[test]
fn corner_block_to_level_two_forces_level_one_neighbours() {
    // 4×4 roots of 4×4 cells, max level 2. Round 1 refines root (0,0); round 2 refines its four
    // children, so level-2 leaves cover [0,1]² in root units. The closed square touches roots
    // (1,0), (0,1) and (1,1) (faces and the corner), which are two levels coarser and must be
    // refined to level 1; nothing else is forced.
    let tree = BlockTree::<2>::new(IntVect([4, 4]), IntVect([4, 4]), 2).expect("tree");
    let r1 = tree.regrid(&|b| b == id(0, [0, 0]), &|_| false);
    let r2 = r1.tree.regrid(&|b| b.level == 1, &|_| false);
    let got: BTreeSet<BlockId<2>> = r2.tree.leaves().iter().copied().collect();

    let mut want = BTreeSet::new();
    for j in 0..4 {
        for i in 0..4 {
            want.insert(id(2, [i, j])); // the refined corner, 16 blocks
        }
    }
    let level1 = [
        // children of root (1,0)
        [2, 0],
        [3, 0],
        [2, 1],
        [3, 1],
        // children of root (0,1)
        [0, 2],
        [1, 2],
        [0, 3],
        [1, 3],
        // children of root (1,1)
        [2, 2],
        [3, 2],
        [2, 3],
        [3, 3],
    ];
    for ix in level1 {
        want.insert(id(1, ix));
    }
    let level0 = [
        [2, 0],
        [3, 0],
        [2, 1],
        [3, 1],
        [0, 2],
        [1, 2],
        [2, 2],
        [3, 2],
        [0, 3],
        [1, 3],
        [2, 3],
        [3, 3],
    ];
    for ix in level0 {
        want.insert(id(0, ix));
    }
    assert_eq!(got, want);
    assert_eq!(r2.tree.num_leaves(), 40);
    assert_eq!(r2.tree.blocks_per_level(), vec![12, 12, 16]);
    // 16 cells per block: 12·16, 12·16, 16·16.
    assert_eq!(r2.tree.cells_per_level(), vec![192, 192, 256]);
    assert_eq!(r2.tree.num_cells(), 640);

    // Origins of round 2: 16 level-2 blocks from the four flagged children, 12 level-1 blocks
    // from the three forced roots, 12 roots unchanged.
    let mut refined_from = BTreeSet::new();
    let mut unchanged = 0;
    for (b, o) in r2.iter() {
        match o {
            Origin::Refined { parent } => {
                refined_from.insert(parent);
            }
            Origin::Unchanged => {
                assert_eq!(b.level, 0);
                unchanged += 1;
            }
            Origin::Coarsened => panic!("nothing was flagged for coarsening"),
        }
    }
    assert_eq!(unchanged, 12);
    let want_parents: BTreeSet<BlockId<2>> = [
        id(1, [0, 0]),
        id(1, [1, 0]),
        id(1, [0, 1]),
        id(1, [1, 1]),
        id(0, [1, 0]),
        id(0, [0, 1]),
        id(0, [1, 1]),
    ]
    .into_iter()
    .collect();
    assert_eq!(refined_from, want_parents);

    // Neighbours, by hand.
    let t = &r2.tree;
    let q = |b: (u32, [i64; 2]), o: [i64; 2]| t.neighbour(id(b.0, b.1), IntVect(o)).expect("query");
    assert_eq!(
        q((1, [2, 0]), [-1, 0]),
        Neighbour::Finer(vec![id(2, [3, 0]), id(2, [3, 1])])
    );
    assert_eq!(
        q((1, [2, 0]), [-1, 1]),
        Neighbour::Finer(vec![id(2, [3, 2])])
    );
    assert_eq!(q((1, [2, 0]), [0, -1]), Neighbour::Boundary);
    assert_eq!(q((1, [2, 0]), [1, 0]), Neighbour::Same(id(1, [3, 0])));
    assert_eq!(q((1, [3, 1]), [1, 1]), Neighbour::Coarser(id(0, [2, 1])));
    assert_eq!(q((2, [3, 3]), [1, 1]), Neighbour::Coarser(id(1, [2, 2])));
    assert_eq!(
        q((0, [2, 0]), [-1, 0]),
        Neighbour::Finer(vec![id(1, [3, 0]), id(1, [3, 1])])
    );

    // Cell boxes: level-1 block (3,2) with 4×4 cells covers cells [12,16)×[8,12) of level 1.
    let cb = t.cell_box(id(1, [3, 2]));
    assert_eq!((cb.lo(), cb.hi()), (IntVect([12, 8]), IntVect([16, 12])));
}

#[test]
fn chained_forcing_in_1d() {
    // Four roots, max level 3; each round refines the rightmost leaf inside root 0. Region
    // ends in root units: L1 b covers [b/2, (b+1)/2], L2 [b/4, ..], L3 [b/8, ..].
    // Round 2: L2 3 = [3/4, 1] touches root 1 (level 0) → root 1 refined to L1 2, 3.
    // Round 3: L3 7 = [7/8, 1] touches L1 2 = [1, 3/2] → L1 2 refined to L2 4, 5; L2 5 =
    // [5/4, 3/2] touches L1 3 (one level apart, fine) and nothing touches root 2.
    let tree = BlockTree::<1>::new(IntVect([4]), IntVect([16]), 3).expect("tree");
    let t1 = tree.regrid(&|b| b == id(0, [0]), &|_| false).tree;
    let t2 = t1.regrid(&|b| b == id(1, [1]), &|_| false).tree;
    assert_eq!(
        t2.morton_order(),
        vec![
            id(1, [0]),
            id(2, [2]),
            id(2, [3]),
            id(1, [2]),
            id(1, [3]),
            id(0, [2]),
            id(0, [3])
        ]
    );
    let t3 = t2.regrid(&|b| b == id(2, [3]), &|_| false).tree;
    assert_eq!(
        t3.morton_order(),
        vec![
            id(1, [0]),
            id(2, [2]),
            id(3, [6]),
            id(3, [7]),
            id(2, [4]),
            id(2, [5]),
            id(1, [3]),
            id(0, [2]),
            id(0, [3])
        ]
    );
    assert_eq!(t3.blocks_per_level(), vec![2, 2, 3, 2]);
    // 16 cells per block.
    assert_eq!(t3.cells_per_level(), vec![32, 32, 48, 32]);
}

#[test]
fn coarsening_respects_balance_and_cascades_1d() {
    // Two roots, max level 3. Build L1 0, L2 2, L2 3, L1 2, L1 3 (root 1 refined by balance).
    let tree = BlockTree::<1>::new(IntVect([2]), IntVect([8]), 3).expect("tree");
    let t = tree
        .regrid(&|b| b == id(0, [0]), &|_| false)
        .tree
        .regrid(&|b| b == id(1, [1]), &|_| false)
        .tree;
    let built = vec![id(1, [0]), id(1, [2]), id(1, [3]), id(2, [2]), id(2, [3])];
    assert_eq!(t.leaves(), built.as_slice());

    // Merging L1 2, 3 into root 1 would put root 1 next to L2 3 = [3/4, 1]: refused.
    let r = t.regrid(&|_| false, &|b| b.level == 1 && b.index[0] >= 2);
    assert_eq!(r.tree, t);

    // With L2 2, 3 flagged too, the finer family merges first (into L1 1), which then allows
    // root 1: leaves L1 0, L1 1, root 1.
    let r = t.regrid(&|_| false, &|b| b != id(1, [0]));
    assert_eq!(r.tree.leaves(), &[id(0, [1]), id(1, [0]), id(1, [1])]);
    assert_eq!(
        r.origin,
        vec![Origin::Coarsened, Origin::Unchanged, Origin::Coarsened]
    );

    // Balance by refinement wins: refining L2 3 to L3 6, 7 forces L1 2 (= [1, 3/2], touching
    // L3 7 = [7/8, 1]) to refine, which breaks the coarsen-flagged family L1 2, 3.
    let r = t.regrid(&|b| b == id(2, [3]), &|b| b.level == 1 && b.index[0] >= 2);
    assert_eq!(
        r.tree.morton_order(),
        vec![
            id(1, [0]),
            id(2, [2]),
            id(3, [6]),
            id(3, [7]),
            id(2, [4]),
            id(2, [5]),
            id(1, [3])
        ]
    );
}

#[test]
fn flags_on_max_level_and_flag_count() {
    let tree = BlockTree::<2>::new(IntVect([1, 1]), IntVect([2, 2]), 1).expect("tree");
    let t1 = tree.regrid(&|_| true, &|_| false).tree;
    assert_eq!(t1.num_leaves(), 4);
    // Level 1 is the maximum: refinement flags are ignored.
    let t2 = t1.regrid(&|_| true, &|_| false);
    assert_eq!(t2.tree, t1);
    assert!(!t2.changed());
    // A sibling flagged for refinement blocks the family's merge even when it cannot refine.
    let t3 = t1.regrid(&|b| b == id(1, [1, 1]), &|_| true);
    assert_eq!(t3.tree, t1);
    assert_eq!(
        t1.regrid_flags(&[RegridFlag::Keep; 3]),
        Err(TreeError::FlagCount {
            expected: 4,
            got: 3
        })
    );
}

#[test]
fn large_uniform_refinement_3d() {
    // 16³ roots refined twice: 4096·8² = 262 144 leaves on level 2, 4096 cells each (16³).
    let tree = BlockTree::<3>::new(IntVect([16, 16, 16]), IntVect([16, 16, 16]), 2).expect("tree");
    let t2 = tree
        .regrid(&|_| true, &|_| false)
        .tree
        .regrid(&|_| true, &|_| false)
        .tree;
    assert_eq!(t2.num_leaves(), 262_144);
    assert_eq!(t2.blocks_per_level(), vec![0, 0, 262_144]);
    assert_eq!(t2.cells_per_level(), vec![0, 0, 262_144 * 4096]);
    let back = t2.regrid(&|_| false, &|_| true);
    assert_eq!(back.tree.num_leaves(), 32_768);
    assert_eq!(back.tree.blocks_per_level(), vec![0, 32_768]);
    let order = t2.morton_order();
    assert_eq!(order.len(), 262_144);
    // Uniform level 2 on a 64³ lattice: the Morton order starts at the origin and ends at
    // the far corner.
    assert_eq!(order[0], id(2, [0, 0, 0]));
    assert_eq!(order[262_143], id(2, [63, 63, 63]));
}

// ---------------------------------------------------------------------------------------------
// Construction errors
// ---------------------------------------------------------------------------------------------

#[test]
fn construction_errors() {
    assert_eq!(
        BlockTree::<2>::new(IntVect([2, 0]), IntVect([8, 8]), 3),
        Err(TreeError::ZeroBaseBlocks { axis: 1, count: 0 })
    );
    assert_eq!(
        BlockTree::<3>::new(IntVect([1, 1, 1]), IntVect([8, -1, 8]), 3),
        Err(TreeError::ZeroBlockSize { axis: 1, size: -1 })
    );
    assert_eq!(
        BlockTree::<2>::from_domain_cells(IntVect([64, 60]), IntVect([16, 16]), 3),
        Err(TreeError::DomainNotMultipleOfBlock {
            axis: 1,
            cells: 60,
            block: 16
        })
    );
    assert_eq!(
        BlockTree::<2>::from_domain_cells(IntVect([0, 64]), IntVect([16, 16]), 3),
        Err(TreeError::EmptyDomain { axis: 0, cells: 0 })
    );
    assert_eq!(
        BlockTree::<2>::from_domain_cells(IntVect([64, 32]), IntVect([16, 16]), 3)
            .map(|t| t.base_blocks()),
        Ok(IntVect([4, 2]))
    );
    // 3-D Morton keys hold 42 bits per axis: 1 root · 2^42 blocks is the deepest allowed.
    assert!(BlockTree::<3>::new(IntVect([1, 1, 1]), IntVect([1, 1, 1]), 42).is_ok());
    assert_eq!(
        BlockTree::<3>::new(IntVect([1, 1, 1]), IntVect([1, 1, 1]), 43),
        Err(TreeError::TooDeep {
            axis: 0,
            max_level: 43
        })
    );
    assert_eq!(
        BlockTree::<1>::new(IntVect([1]), IntVect([1]), 70),
        Err(TreeError::TooDeep {
            axis: 0,
            max_level: 70
        })
    );
    assert_eq!(
        BlockTree::<3>::new(IntVect([512, 512, 512]), IntVect([8, 8, 8]), 0),
        Err(TreeError::TooManyRoots { roots: 1 << 27 })
    );
}

#[test]
fn from_leaves_validates() {
    let base = IntVect([2]);
    let bs = IntVect([8]);
    let ok = [id(0, [1]), id(1, [0]), id(1, [1])];
    assert!(BlockTree::<1>::from_leaves(base, bs, 2, ok).is_ok());
    assert_eq!(
        BlockTree::<1>::from_leaves(base, bs, 2, [id(0, [1]), id(1, [0])]),
        Err(TreeError::IncompleteCover)
    );
    assert_eq!(
        BlockTree::<1>::from_leaves(base, bs, 2, [id(0, [0]), id(0, [1]), id(1, [1])]),
        Err(TreeError::OverlappingLeaves {
            level: 1,
            index: vec![1]
        })
    );
    assert_eq!(
        BlockTree::<1>::from_leaves(base, bs, 2, [id(0, [0]), id(0, [1]), id(0, [1])]),
        Err(TreeError::OverlappingLeaves {
            level: 0,
            index: vec![1]
        })
    );
    assert_eq!(
        BlockTree::<1>::from_leaves(base, bs, 2, [id(0, [0]), id(0, [2])]),
        Err(TreeError::LeafOutOfRange {
            level: 0,
            index: vec![2]
        })
    );
    assert_eq!(
        BlockTree::<1>::from_leaves(base, bs, 1, [id(0, [0]), id(2, [4])]),
        Err(TreeError::LeafOutOfRange {
            level: 2,
            index: vec![4]
        })
    );
    // L2 3 = [3/4, 1] touches root 1 two levels up: refined node L1 1 is unbalanced.
    let unbalanced = [id(1, [0]), id(2, [2]), id(2, [3]), id(0, [1])];
    assert_eq!(
        BlockTree::<1>::from_leaves(base, bs, 2, unbalanced),
        Err(TreeError::Unbalanced {
            level: 1,
            index: vec![1]
        })
    );
}

#[test]
fn block_id_family() {
    let b = id(2, [5, -3]);
    assert_eq!(b.parent(), Some(id(1, [2, -2])));
    assert_eq!(b.ancestor(0), Some(id(0, [1, -1])));
    assert_eq!(b.ancestor(3), None);
    assert_eq!(id::<2>(0, [0, 0]).parent(), None);
    assert_eq!(
        id(0, [1, 2]).children().collect::<Vec<_>>(),
        vec![id(1, [2, 4]), id(1, [3, 4]), id(1, [2, 5]), id(1, [3, 5])]
    );
    let r = id(1, [1, 2]).region_on(3);
    assert_eq!((r.lo(), r.hi()), (IntVect([4, 8]), IntVect([8, 12])));
    assert_eq!(format!("{b}"), "L2(5, -3)");
}
