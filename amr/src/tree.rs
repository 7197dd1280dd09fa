//! The block tree: a quadtree (2-D) / octree (3-D) / binary tree (1-D) of fixed-size blocks
//! with refinement ratio 2 and 2:1 balance across faces, edges and corners.
//!
//! # Model
//!
//! - The level-0 domain is a lattice of `base_blocks[d]` root blocks per axis; every root is the
//!   root of its own tree (a forest, as in p4est). Every block holds `block_size[d]` cells per
//!   axis on its own level, whatever the level.
//! - A block is named by a [`BlockId`]: its level and its position on that level's *block
//!   lattice*. Block `index` on level `l` covers cells `index·block_size .. (index+1)·block_size`
//!   of level `l` ([`BlockTree::cell_box`]); its children on level `l+1` have indices
//!   `2·index + {0,1}^D`. Block indices are dimensionless counts.
//! - The tree stores only its **leaves**, the blocks that hold data, as a sorted `Vec`
//!   ([`BlockId`]'s [`Ord`]: level, then index in cell order). Everything is deterministic:
//!   no hashing with random state, no dependence on thread count.
//! - Invariants, established by every constructor and by [`BlockTree::regrid`]: the leaves tile
//!   the domain exactly, no leaf is deeper than `max_level`, and any two leaves whose closed
//!   regions share at least a point (faces, edges, corners) differ by at most one level.
//!
//! # Regridding
//!
//! A regrid works on the set of *internal* (refined) nodes, one ordered set per level, which
//! determines the leaves. Balance is the condition "for every internal node `p` on level
//! `m ≥ 1`, every level-`(m−1)` position whose closed region touches `p` is internal"; it is
//! equivalent to the 2:1 condition on leaves and is enforced by one sweep from the finest level
//! down (a ripple: marking a node internal only ever adds internal nodes on coarser levels,
//! which are visited later). Complete flagged families are then merged, finest level first,
//! where the merge keeps balance. Each regrid refines a block at most once and coarsens a family at
//! most once, so every new leaf is an old leaf, a child of an old leaf, or the parent of 2^D old
//! leaves ([`Origin`]). The balance sweep costs `2^D − 1` ordered-set look-ups per internal
//! node and the coarsening check `4^D − 2^D` per candidate family, so a regrid of `N` leaves is
//! `O(N log N)`; nothing is done per cell.
//!
//! # Boundaries
//!
//! Every lattice-position look-up (neighbour queries, the balance sweep, the coarsening check,
//! leaf validation) goes through one private function, `BlockTree::resolve`, that maps a
//! position to one inside the domain or reports that it is outside. Today it reports
//! "outside" ([`Neighbour::Boundary`]) for every position beyond the domain; periodic axes are
//! added by wrapping the position there instead.
//!
//! # References
//! - C. Burstedde, L. C. Wilcox, O. Ghattas, "p4est: Scalable algorithms for parallel adaptive
//!   mesh refinement on forests of octrees", SIAM J. Sci. Comput. 33(3), 1103–1133 (2011):
//!   linear Morton-ordered leaf storage, 2:1 balance across faces, edges and corners.
//! - T. Isaac, C. Burstedde, O. Ghattas, "Low-cost parallel algorithms for 2:1 octree
//!   balance", IEEE IPDPS 2012: balance by ripple propagation.
//! - G. M. Morton, "A computer oriented geodetic data base and a new technique in file
//!   sequencing", IBM technical report (1966): the Z-order curve.

use std::collections::BTreeSet;
use std::fmt;
use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::index::{IndexBox, IntVect};

/// Largest number of root blocks a tree accepts, so that a bad domain description fails with an
/// error instead of exhausting memory (2^24 ≈ 1.7·10⁷ roots).
pub const MAX_ROOTS: u64 = 1 << 24;

/// Largest number of cells per axis on the finest level a tree accepts (2^62), leaving headroom
/// for ghost-cell arithmetic in `i64` \[cells\].
pub const MAX_CELLS_PER_AXIS: i64 = 1 << 62;

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// Errors of the block tree: bad construction input, bad queries, bad leaf sets.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TreeError {
    /// The domain has fewer than one base block along an axis.
    #[error("the domain needs at least one base block along axis {axis}, got {count}")]
    ZeroBaseBlocks {
        /// Axis with no block.
        axis: usize,
        /// The requested number of base blocks.
        count: i64,
    },
    /// The block size is below one cell along an axis.
    #[error("block size along axis {axis} must be at least 1 cell, got {size}")]
    ZeroBlockSize {
        /// Axis with the bad size.
        axis: usize,
        /// The requested block size \[cells\].
        size: i64,
    },
    /// The level-0 domain has no cell along an axis.
    #[error("the level-0 domain needs at least one cell along axis {axis}, got {cells}")]
    EmptyDomain {
        /// Axis with no cell.
        axis: usize,
        /// The requested number of cells \[cells\].
        cells: i64,
    },
    /// The level-0 domain is not a whole number of blocks along an axis.
    #[error(
        "level-0 domain of {cells} cells along axis {axis} is not a multiple of the block size \
         {block} cells"
    )]
    DomainNotMultipleOfBlock {
        /// Axis of the mismatch.
        axis: usize,
        /// Level-0 cells along the axis \[cells\].
        cells: i64,
        /// Block size along the axis \[cells\].
        block: i64,
    },
    /// The finest level would hold more cells along an axis than the index range supports.
    #[error(
        "max level {max_level} is too deep along axis {axis}: the finest level would exceed \
         {MAX_CELLS_PER_AXIS} cells or the Morton-key range"
    )]
    TooDeep {
        /// Axis that overflows.
        axis: usize,
        /// The requested maximum level.
        max_level: u32,
    },
    /// The domain has more root blocks than [`MAX_ROOTS`].
    #[error("the domain has {roots} base blocks, more than the limit {MAX_ROOTS}")]
    TooManyRoots {
        /// Number of base blocks requested.
        roots: u128,
    },
    /// A query named a block that is not a leaf of the tree.
    #[error("block on level {level} at {index:?} is not a leaf of the tree")]
    NotALeaf {
        /// Level of the block.
        level: u32,
        /// Block-lattice index of the block.
        index: Vec<i64>,
    },
    /// A neighbour offset is zero or has a component outside {−1, 0, 1}.
    #[error("neighbour offset {offset:?} must have components in {{-1, 0, 1}} and not be zero")]
    BadOffset {
        /// The offending offset.
        offset: Vec<i64>,
    },
    /// The number of regrid flags differs from the number of leaves.
    #[error("got {got} regrid flags for {expected} leaves")]
    FlagCount {
        /// Number of leaves.
        expected: usize,
        /// Number of flags passed.
        got: usize,
    },
    /// A leaf passed to [`BlockTree::from_leaves`] is deeper than the maximum level or lies
    /// outside the domain.
    #[error("leaf on level {level} at {index:?} lies outside the domain or deeper than max level")]
    LeafOutOfRange {
        /// Level of the leaf.
        level: u32,
        /// Block-lattice index of the leaf.
        index: Vec<i64>,
    },
    /// Two leaves passed to [`BlockTree::from_leaves`] overlap (one equals or contains the
    /// other); the named leaf is the finer one.
    #[error("leaf on level {level} at {index:?} overlaps another leaf")]
    OverlappingLeaves {
        /// Level of the leaf.
        level: u32,
        /// Block-lattice index of the leaf.
        index: Vec<i64>,
    },
    /// The leaves passed to [`BlockTree::from_leaves`] leave part of the domain uncovered.
    #[error("the leaves do not cover the whole domain")]
    IncompleteCover,
    /// The leaves passed to [`BlockTree::from_leaves`] break 2:1 balance: the children of the
    /// named refined block touch a leaf two or more levels coarser than they are.
    #[error(
        "children of refined block on level {level} at {index:?} touch a leaf two or more levels \
         coarser"
    )]
    Unbalanced {
        /// Level of the refined (internal) block.
        level: u32,
        /// Block-lattice index of the refined block.
        index: Vec<i64>,
    },
}

impl TreeError {
    fn not_a_leaf<const D: usize>(id: BlockId<D>) -> Self {
        Self::NotALeaf {
            level: id.level,
            index: id.index.0.to_vec(),
        }
    }
}

/// Errors of [`partition`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PartitionError {
    /// Zero parts were requested.
    #[error("cannot partition into zero parts")]
    ZeroParts,
    /// A weight is negative or not finite.
    #[error("weight {index} is {value}; weights must be finite and non-negative")]
    BadWeight {
        /// Position of the weight in the order.
        index: usize,
        /// The weight (arbitrary cost unit).
        value: f64,
    },
}

// ---------------------------------------------------------------------------------------------
// BlockId
// ---------------------------------------------------------------------------------------------

/// A block: its level and its position on that level's block lattice \[blocks\].
///
/// The derived [`Ord`] compares the level first, then the index in cell order (axis `D−1`
/// slowest), so sorting is deterministic and [`BlockTree::leaves`] is binary-searchable.
/// Serialized as `{ level, index }`.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Serialize, Deserialize)]
pub struct BlockId<const D: usize> {
    /// Refinement level, 0 = coarsest.
    pub level: u32,
    /// Position on the level's block lattice \[blocks\].
    pub index: IntVect<D>,
}

impl<const D: usize> BlockId<D> {
    /// The block at `index` \[blocks\] on `level`.
    #[inline]
    pub const fn new(level: u32, index: IntVect<D>) -> Self {
        Self { level, index }
    }

    /// The parent block (one level coarser), or `None` on level 0.
    #[inline]
    pub fn parent(self) -> Option<Self> {
        (self.level > 0).then(|| Self::new(self.level - 1, self.index.coarsen(2)))
    }

    /// The block on the coarser-or-equal `level` that contains this one, or `None` if `level`
    /// is finer than this block's level.
    #[inline]
    pub fn ancestor(self, level: u32) -> Option<Self> {
        let k = self.level.checked_sub(level)?;
        let index = if k >= 63 {
            // Floor division by 2^k ≥ 2^63: only the sign survives.
            self.index.0.map(|c| if c < 0 { -1 } else { 0 }).into()
        } else {
            self.index.coarsen(1i64 << k)
        };
        Some(Self::new(level, index))
    }

    /// The 2^D children (one level finer) in cell order: axis 0 fastest, which is also their
    /// sorted order.
    pub fn children(self) -> impl ExactSizeIterator<Item = Self> {
        let level = self.level.saturating_add(1);
        let lo = self.index.0.map(|c| c.saturating_mul(2)).into();
        IndexBox::with_shape(lo, IntVect::splat(2))
            .cells()
            .map(move |index| Self::new(level, index))
    }

    /// The region of this block on the block lattice of a finer-or-equal `level`:
    /// `[index·2^k, (index+1)·2^k)` with `k = level − self.level` \[blocks\]. For a coarser
    /// `level` the block's ancestor's single-block box is returned.
    pub fn region_on(self, level: u32) -> IndexBox<D> {
        if level < self.level {
            let a = self.ancestor(level).map_or(self.index, |a| a.index);
            return IndexBox::with_shape(a, IntVect::splat(1));
        }
        let k = level - self.level;
        let s = if k >= 62 { i64::MAX } else { 1i64 << k };
        let lo: IntVect<D> = self.index.0.map(|c| c.saturating_mul(s)).into();
        let hi: IntVect<D> = self
            .index
            .0
            .map(|c| c.saturating_add(1).saturating_mul(s))
            .into();
        IndexBox::new(lo, hi)
    }
}

impl<const D: usize> fmt::Display for BlockId<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "L{}{}", self.level, self.index)
    }
}

/// The `3^D − 1` neighbour offsets `{−1, 0, 1}^D \ {0}` (faces, edges and corners) in cell
/// order, axis 0 fastest.
pub fn neighbour_offsets<const D: usize>() -> impl Iterator<Item = IntVect<D>> {
    IndexBox::new(IntVect::splat(-1), IntVect::splat(2))
        .cells()
        .filter(|o| *o != IntVect::ZERO)
}

// ---------------------------------------------------------------------------------------------
// Queries' result types
// ---------------------------------------------------------------------------------------------

/// What lies across one face, edge or corner of a leaf (the block-sized region at the
/// neighbouring position of the leaf's own level), as needed for ghost filling.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Neighbour<const D: usize> {
    /// A leaf on the same level.
    Same(BlockId<D>),
    /// The leaf one level coarser that covers the region.
    Coarser(BlockId<D>),
    /// The leaves one level finer inside the region that touch the queried leaf, sorted: one
    /// across a corner, two (2-D) or four (3-D) across a face, two across a 3-D edge.
    Finer(Vec<BlockId<D>>),
    /// The region is outside the domain (a physical boundary).
    Boundary,
}

/// How a leaf is to change in a regrid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum RegridFlag {
    /// Keep the leaf unless 2:1 balance forces a refinement.
    #[default]
    Keep,
    /// Refine the leaf into its 2^D children (ignored on the maximum level).
    Refine,
    /// Merge the leaf with its siblings if all 2^D of them are flagged so and balance allows.
    Coarsen,
}

/// Where a leaf of a regridded tree came from, for the data transfer of a regrid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Origin<const D: usize> {
    /// The same block was a leaf of the old tree: copy its data.
    Unchanged,
    /// The block is a child of the old leaf `parent`: prolong from it.
    Refined {
        /// The old leaf refined into this block and its siblings.
        parent: BlockId<D>,
    },
    /// The block is the parent of 2^D old leaves, its [`BlockId::children`]: restrict from
    /// them.
    Coarsened,
}

/// The result of a regrid: the new tree and where each of its leaves came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Regrid<const D: usize> {
    /// The new, balanced tree.
    pub tree: BlockTree<D>,
    /// `origin[i]` is the origin of `tree.leaves()[i]`.
    pub origin: Vec<Origin<D>>,
}

impl<const D: usize> Regrid<D> {
    /// True if the leaf set changed.
    pub fn changed(&self) -> bool {
        self.origin.iter().any(|o| *o != Origin::Unchanged)
    }

    /// The new leaves paired with their origins, in the order of [`BlockTree::leaves`].
    pub fn iter(&self) -> impl Iterator<Item = (BlockId<D>, Origin<D>)> + '_ {
        self.tree
            .leaves()
            .iter()
            .copied()
            .zip(self.origin.iter().copied())
    }
}

// ---------------------------------------------------------------------------------------------
// BlockTree
// ---------------------------------------------------------------------------------------------

/// A forest of quad/octrees of fixed-size blocks over a box domain, 2:1 balanced across
/// faces, edges and corners.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BlockTree<const D: usize> {
    base_blocks: IntVect<D>,
    block_size: IntVect<D>,
    max_level: u32,
    /// Sorted, unique.
    leaves: Vec<BlockId<D>>,
    finest_level: u32,
}

/// Internal (refined) nodes, one ordered set of block indices per level `0..=max_level`.
type Internal<const D: usize> = Vec<BTreeSet<IntVect<D>>>;

/// Marks `idx` on `level` internal, and its ancestors, which an internal node needs.
fn mark_internal<const D: usize>(sets: &mut [BTreeSet<IntVect<D>>], level: usize, idx: IntVect<D>) {
    let (mut level, mut idx) = (level, idx);
    while sets[level].insert(idx) && level > 0 {
        level -= 1;
        idx = idx.coarsen(2);
    }
}

impl<const D: usize> BlockTree<D> {
    /// A tree whose leaves are the `base_blocks` root blocks (all on level 0), with blocks of
    /// `block_size` cells per axis \[cells\] and refinement allowed down to `max_level`.
    ///
    /// # Errors
    /// [`TreeError::ZeroBaseBlocks`], [`TreeError::ZeroBlockSize`] for counts below 1;
    /// [`TreeError::TooManyRoots`] beyond [`MAX_ROOTS`]; [`TreeError::TooDeep`] if the finest
    /// level would exceed [`MAX_CELLS_PER_AXIS`] cells or the Morton-key range
    /// ([`IntVect::MORTON_BITS`] bits per axis of block index).
    pub fn new(
        base_blocks: IntVect<D>,
        block_size: IntVect<D>,
        max_level: u32,
    ) -> Result<Self, TreeError> {
        Self::check_params(base_blocks, block_size, max_level)?;
        let leaves = IndexBox::new(IntVect::ZERO, base_blocks)
            .cells()
            .map(|index| BlockId::new(0, index))
            .collect();
        Ok(Self {
            base_blocks,
            block_size,
            max_level,
            leaves,
            finest_level: 0,
        })
    }

    /// A tree over a level-0 domain of `domain_cells` cells per axis \[cells\], cut into blocks
    /// of `block_size` cells \[cells\].
    ///
    /// # Errors
    /// [`TreeError::EmptyDomain`] for an axis without cells,
    /// [`TreeError::DomainNotMultipleOfBlock`] if a block does not divide the domain, and the
    /// errors of [`Self::new`].
    pub fn from_domain_cells(
        domain_cells: IntVect<D>,
        block_size: IntVect<D>,
        max_level: u32,
    ) -> Result<Self, TreeError> {
        let mut base = [0i64; D];
        for axis in 0..D {
            let (cells, block) = (domain_cells[axis], block_size[axis]);
            if cells < 1 {
                return Err(TreeError::EmptyDomain { axis, cells });
            }
            if block < 1 {
                return Err(TreeError::ZeroBlockSize { axis, size: block });
            }
            if cells % block != 0 {
                return Err(TreeError::DomainNotMultipleOfBlock { axis, cells, block });
            }
            base[axis] = cells / block;
        }
        Self::new(IntVect(base), block_size, max_level)
    }

    /// A tree from an explicit leaf set, e.g. read back from a checkpoint. The leaves may come
    /// in any order.
    ///
    /// # Errors
    /// The errors of [`Self::new`]; [`TreeError::LeafOutOfRange`] for a leaf outside the domain
    /// or deeper than `max_level`; [`TreeError::OverlappingLeaves`] for duplicated or nested
    /// leaves; [`TreeError::IncompleteCover`] if the leaves leave a gap;
    /// [`TreeError::Unbalanced`] if they break 2:1 balance.
    pub fn from_leaves(
        base_blocks: IntVect<D>,
        block_size: IntVect<D>,
        max_level: u32,
        leaves: impl IntoIterator<Item = BlockId<D>>,
    ) -> Result<Self, TreeError> {
        let mut tree = Self::new(base_blocks, block_size, max_level)?;
        let mut leaves: Vec<BlockId<D>> = leaves.into_iter().collect();
        leaves.sort_unstable();
        for w in leaves.windows(2) {
            if w[0] == w[1] {
                return Err(TreeError::OverlappingLeaves {
                    level: w[1].level,
                    index: w[1].index.0.to_vec(),
                });
            }
        }
        // Volume on the max-level block lattice; fits u128 by the bounds of `check_params`.
        let mut volume: u128 = 0;
        for &b in &leaves {
            if b.level > max_level || tree.resolve(b.level, b.index).is_none() {
                return Err(TreeError::LeafOutOfRange {
                    level: b.level,
                    index: b.index.0.to_vec(),
                });
            }
            let nested = (0..b.level)
                .filter_map(|l| b.ancestor(l))
                .any(|a| leaves.binary_search(&a).is_ok());
            if nested {
                return Err(TreeError::OverlappingLeaves {
                    level: b.level,
                    index: b.index.0.to_vec(),
                });
            }
            let v = 1u128
                .checked_shl(D as u32 * (max_level - b.level))
                .ok_or(TreeError::TooDeep { axis: 0, max_level })?;
            volume = volume.saturating_add(v);
        }
        let domain: u128 = base_blocks
            .0
            .iter()
            .map(|&n| n.unsigned_abs() as u128)
            .try_fold(1u128, |acc, n| acc.checked_mul(n))
            .and_then(|roots| roots.checked_mul(1u128.checked_shl(D as u32 * max_level)?))
            .ok_or(TreeError::TooDeep { axis: 0, max_level })?;
        // Disjoint leaves inside the domain with the domain's total volume tile it.
        if volume != domain {
            return Err(TreeError::IncompleteCover);
        }
        tree.leaves = leaves;
        tree.finest_level = tree.leaves.iter().map(|b| b.level).max().unwrap_or(0);
        let internal = tree.internal_nodes();
        tree.check_balance(&internal)?;
        Ok(tree)
    }

    fn check_params(
        base_blocks: IntVect<D>,
        block_size: IntVect<D>,
        max_level: u32,
    ) -> Result<(), TreeError> {
        let mut roots: u128 = 1;
        for axis in 0..D {
            let (count, size) = (base_blocks[axis], block_size[axis]);
            if count < 1 {
                return Err(TreeError::ZeroBaseBlocks { axis, count });
            }
            if size < 1 {
                return Err(TreeError::ZeroBlockSize { axis, size });
            }
            roots = roots.saturating_mul(count as u128);
            let too_deep = TreeError::TooDeep { axis, max_level };
            if max_level >= 62 {
                return Err(too_deep);
            }
            let blocks_fine = (count as u128) << max_level;
            let cells_fine = blocks_fine.saturating_mul(size as u128);
            if cells_fine > MAX_CELLS_PER_AXIS as u128
                || blocks_fine > 1u128 << IntVect::<D>::MORTON_BITS.min(63)
            {
                return Err(too_deep);
            }
        }
        if roots > u128::from(MAX_ROOTS) {
            return Err(TreeError::TooManyRoots { roots });
        }
        Ok(())
    }

    /// Number of root blocks per axis (the level-0 domain in blocks) \[blocks\].
    #[inline]
    pub fn base_blocks(&self) -> IntVect<D> {
        self.base_blocks
    }

    /// Cells per block along each axis, the same on every level \[cells\].
    #[inline]
    pub fn block_size(&self) -> IntVect<D> {
        self.block_size
    }

    /// Number of cells in one block.
    #[inline]
    pub fn cells_per_block(&self) -> u64 {
        IndexBox::new(IntVect::ZERO, self.block_size).num_cells()
    }

    /// The deepest level refinement may reach.
    #[inline]
    pub fn max_level(&self) -> u32 {
        self.max_level
    }

    /// The deepest level that holds a leaf.
    #[inline]
    pub fn finest_level(&self) -> u32 {
        self.finest_level
    }

    /// The leaves, sorted by [`BlockId`]'s [`Ord`] (level, then index in cell order).
    #[inline]
    pub fn leaves(&self) -> &[BlockId<D>] {
        &self.leaves
    }

    /// Number of leaves.
    #[inline]
    pub fn num_leaves(&self) -> usize {
        self.leaves.len()
    }

    /// True if `id` is a leaf.
    #[inline]
    pub fn is_leaf(&self, id: BlockId<D>) -> bool {
        self.position(id).is_some()
    }

    /// Position of the leaf `id` in [`Self::leaves`], or `None` if it is not a leaf
    /// (`O(log N)`).
    #[inline]
    pub fn position(&self, id: BlockId<D>) -> Option<usize> {
        self.leaves.binary_search(&id).ok()
    }

    /// The cells of block `id` on its own level: `[index·block_size, (index+1)·block_size)`
    /// \[cells\]. Defined for any block, leaf or not (saturating far outside the domain).
    pub fn cell_box(&self, id: BlockId<D>) -> IndexBox<D> {
        let lo: IntVect<D> = IntVect(std::array::from_fn(|d| {
            id.index[d].saturating_mul(self.block_size[d])
        }));
        let hi = IntVect(std::array::from_fn(|d| {
            lo[d].saturating_add(self.block_size[d])
        }));
        IndexBox::new(lo, hi)
    }

    /// The domain on the block lattice of `level`: `[0, base_blocks·2^level)` \[blocks\].
    pub fn domain_blocks(&self, level: u32) -> IndexBox<D> {
        let s = 1i64 << level.min(62);
        let hi = IntVect(std::array::from_fn(|d| {
            self.base_blocks[d].saturating_mul(s)
        }));
        IndexBox::new(IntVect::ZERO, hi)
    }

    /// The domain on the cell lattice of `level`: `[0, base_blocks·block_size·2^level)`
    /// \[cells\].
    pub fn domain_cells(&self, level: u32) -> IndexBox<D> {
        let b = self.domain_blocks(level).hi();
        let hi = IntVect(std::array::from_fn(|d| {
            b[d].saturating_mul(self.block_size[d])
        }));
        IndexBox::new(IntVect::ZERO, hi)
    }

    /// Maps a position on the block lattice of `level` into the domain, or `None` if it lies
    /// outside. This is the extension point for periodic domains: wrap `n` here.
    #[inline]
    fn resolve(&self, level: u32, n: IntVect<D>) -> Option<IntVect<D>> {
        self.domain_blocks(level).contains(n).then_some(n)
    }

    /// What lies across the face, edge or corner `offset` ∈ {−1, 0, 1}^D \ {0} of the leaf
    /// `id` (`O(log N)`).
    ///
    /// # Errors
    /// [`TreeError::NotALeaf`] if `id` is not a leaf; [`TreeError::BadOffset`] for a zero
    /// offset or a component outside {−1, 0, 1}.
    pub fn neighbour(&self, id: BlockId<D>, offset: IntVect<D>) -> Result<Neighbour<D>, TreeError> {
        if offset == IntVect::ZERO || offset.0.iter().any(|c| c.abs() > 1) {
            return Err(TreeError::BadOffset {
                offset: offset.0.to_vec(),
            });
        }
        if !self.is_leaf(id) {
            return Err(TreeError::not_a_leaf(id));
        }
        Ok(self.neighbour_unchecked(id, offset))
    }

    /// All `3^D − 1` neighbours of the leaf `id`, in the order of [`neighbour_offsets`].
    ///
    /// # Errors
    /// [`TreeError::NotALeaf`] if `id` is not a leaf.
    pub fn neighbours(&self, id: BlockId<D>) -> Result<Vec<(IntVect<D>, Neighbour<D>)>, TreeError> {
        if !self.is_leaf(id) {
            return Err(TreeError::not_a_leaf(id));
        }
        Ok(neighbour_offsets()
            .map(|o| (o, self.neighbour_unchecked(id, o)))
            .collect())
    }

    fn neighbour_unchecked(&self, id: BlockId<D>, offset: IntVect<D>) -> Neighbour<D> {
        let Some(n) = self.resolve(id.level, id.index + offset) else {
            return Neighbour::Boundary;
        };
        let same = BlockId::new(id.level, n);
        if self.is_leaf(same) {
            return Neighbour::Same(same);
        }
        if let Some(parent) = same.parent() {
            if self.is_leaf(parent) {
                return Neighbour::Coarser(parent);
            }
        }
        // Neither the position nor its parent is a leaf, so by 2:1 balance the position is
        // refined once: report its children on the side facing `id`.
        let finer = same
            .children()
            .filter(|c| {
                (0..D).all(|d| match offset[d] {
                    1 => c.index[d] == 2 * n[d],
                    -1 => c.index[d] == 2 * n[d] + 1,
                    _ => true,
                })
            })
            .collect();
        Neighbour::Finer(finer)
    }

    /// The internal nodes: every strict ancestor of a leaf.
    fn internal_nodes(&self) -> Internal<D> {
        let mut internal: Internal<D> = vec![BTreeSet::new(); self.max_level as usize + 1];
        for b in &self.leaves {
            if let Some(p) = b.parent() {
                mark_internal(&mut internal, p.level as usize, p.index);
            }
        }
        internal
    }

    /// The level-`(m−1)` positions, other than the parent, whose closed regions touch the
    /// level-`m` block `p` (`m ≥ 1`), inside the domain: per axis the parent's coordinate or
    /// its neighbour on `p`'s side.
    fn touching_parent_level(&self, p: BlockId<D>) -> impl Iterator<Item = IntVect<D>> + '_ {
        let g = p.index.coarsen(2);
        let side: [i64; D] = std::array::from_fn(|d| if p.index[d] % 2 == 0 { -1 } else { 1 });
        let level = p.level.saturating_sub(1);
        (1usize..1 << D).filter_map(move |mask| {
            let q = IntVect(std::array::from_fn(|d| {
                g[d] + if mask >> d & 1 == 1 { side[d] } else { 0 }
            }));
            self.resolve(level, q)
        })
    }

    /// Checks the balance condition on internal nodes (equivalent to 2:1 on leaves).
    fn check_balance(&self, internal: &Internal<D>) -> Result<(), TreeError> {
        for m in 1..internal.len() {
            for &p in &internal[m] {
                let id = BlockId::new(m as u32, p);
                if self
                    .touching_parent_level(id)
                    .any(|q| !internal[m - 1].contains(&q))
                {
                    return Err(TreeError::Unbalanced {
                        level: id.level,
                        index: p.0.to_vec(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Regrids with flags given by predicates on the leaves: a leaf is refined if
    /// `refine(leaf)` (below `max_level`), and a family of 2^D sibling leaves is merged into
    /// its parent if every sibling has `coarsen` true and `refine` false and the merge keeps
    /// 2:1 balance. Leaves are then refined further wherever 2:1 balance across faces, edges
    /// and corners requires it; balance by refinement wins over coarsening. Each predicate is
    /// called once per leaf.
    pub fn regrid(
        &self,
        refine: &dyn Fn(BlockId<D>) -> bool,
        coarsen: &dyn Fn(BlockId<D>) -> bool,
    ) -> Regrid<D> {
        let flags: Vec<RegridFlag> = self
            .leaves
            .iter()
            .map(|&b| {
                if refine(b) {
                    RegridFlag::Refine
                } else if coarsen(b) {
                    RegridFlag::Coarsen
                } else {
                    RegridFlag::Keep
                }
            })
            .collect();
        self.regrid_impl(&flags)
    }

    /// Regrids with one flag per leaf, `flags[i]` for `leaves()[i]`; the rules are those of
    /// [`Self::regrid`].
    ///
    /// # Errors
    /// [`TreeError::FlagCount`] if `flags.len() != self.num_leaves()`.
    pub fn regrid_flags(&self, flags: &[RegridFlag]) -> Result<Regrid<D>, TreeError> {
        if flags.len() != self.leaves.len() {
            return Err(TreeError::FlagCount {
                expected: self.leaves.len(),
                got: flags.len(),
            });
        }
        Ok(self.regrid_impl(flags))
    }

    fn regrid_impl(&self, flags: &[RegridFlag]) -> Regrid<D> {
        let max = self.max_level as usize;
        let mut internal = self.internal_nodes();

        // 1. Refinement by flag (ancestors of a leaf are internal already).
        for (b, f) in self.leaves.iter().zip(flags) {
            if *f == RegridFlag::Refine && b.level < self.max_level {
                internal[b.level as usize].insert(b.index);
            }
        }

        // 2. Balance by refinement, finest level first: an internal node on level m needs the
        //    level-(m−1) positions touching it to be internal; marking them only adds nodes on
        //    levels < m, which later iterations visit.
        for m in (1..max).rev() {
            let (lower, upper) = internal.split_at_mut(m);
            for &p in &upper[0] {
                for q in self.touching_parent_level(BlockId::new(m as u32, p)) {
                    mark_internal(lower, m - 1, q);
                }
            }
        }

        // 3. Coarsening of complete flagged families whose children were not refined, finest
        //    first, so that merging a fine family can enable a merge next to it one level up.
        //    A merge of parent P (level m) is accepted if no level-(m+1) position touching P
        //    (other than P's children) is internal, i.e. no leaf two levels finer would touch P.
        //    Merges on one level do not change the internal nodes of level m+1, so they are
        //    independent of each other.
        let mut parents: Vec<BlockId<D>> = self
            .leaves
            .iter()
            .zip(flags)
            .filter(|(_, f)| **f == RegridFlag::Coarsen)
            .filter_map(|(b, _)| b.parent())
            .collect();
        parents.sort_unstable();
        let family = 1usize << D;
        let mut candidates: Vec<BlockId<D>> = Vec::new();
        let mut i = 0;
        while i < parents.len() {
            let mut j = i;
            while j < parents.len() && parents[j] == parents[i] {
                j += 1;
            }
            if j - i == family {
                candidates.push(parents[i]);
            }
            i = j;
        }
        // Sorted by level ascending; walk levels descending.
        for m in (0..max).rev() {
            let lo = candidates.partition_point(|p| (p.level as usize) < m);
            let hi = candidates.partition_point(|p| (p.level as usize) <= m);
            let accepted: Vec<IntVect<D>> = candidates[lo..hi]
                .iter()
                .filter(|p| self.may_merge(**p, &internal[m + 1]))
                .map(|p| p.index)
                .collect();
            for p in accepted {
                internal[m].remove(&p);
            }
        }

        // 4. The new leaves: roots and children of internal nodes that are not internal.
        let mut leaves: Vec<BlockId<D>> = IndexBox::new(IntVect::ZERO, self.base_blocks)
            .cells()
            .filter(|r| !internal[0].contains(r))
            .map(|r| BlockId::new(0, r))
            .collect();
        for m in 0..max {
            for &p in &internal[m] {
                leaves.extend(
                    BlockId::new(m as u32, p)
                        .children()
                        .filter(|c| !internal[m + 1].contains(&c.index)),
                );
            }
        }
        leaves.sort_unstable();

        let origin = leaves
            .iter()
            .map(|&b| {
                if self.is_leaf(b) {
                    Origin::Unchanged
                } else {
                    match b.parent() {
                        Some(parent) if self.is_leaf(parent) => Origin::Refined { parent },
                        _ => {
                            // One refinement or one merge per block and regrid (module doc).
                            debug_assert!(b.children().all(|c| self.is_leaf(c)));
                            Origin::Coarsened
                        }
                    }
                }
            })
            .collect();
        let finest_level = leaves.iter().map(|b| b.level).max().unwrap_or(0);
        Regrid {
            tree: Self {
                base_blocks: self.base_blocks,
                block_size: self.block_size,
                max_level: self.max_level,
                leaves,
                finest_level,
            },
            origin,
        }
    }

    /// True if merging the children of `p` into `p` keeps balance, given the internal nodes
    /// `fine` of `p`'s children's level.
    fn may_merge(&self, p: BlockId<D>, fine: &BTreeSet<IntVect<D>>) -> bool {
        let level = p.level + 1;
        let own = IndexBox::with_shape(p.index * 2, IntVect::splat(2));
        // Children refined (by balance): the family is no longer a set of leaves.
        if own.cells().any(|c| fine.contains(&c)) {
            return false;
        }
        own.grow(1)
            .cells()
            .filter(|q| !own.contains(*q))
            .filter_map(|q| self.resolve(level, q))
            .all(|q| !fine.contains(&q))
    }

    /// The leaves along the Morton (Z) curve, independent of level: sorted by the Morton key of
    /// each leaf's lowest corner on the block lattice of [`Self::finest_level`], then by level.
    /// Every aligned subtree is contiguous in this order.
    pub fn morton_order(&self) -> Vec<BlockId<D>> {
        let f = self.finest_level;
        let mut keyed: Vec<(u128, BlockId<D>)> = self
            .leaves
            .iter()
            .map(|&b| {
                // Always `Some`: construction bounds the finest lattice to the key range.
                let key = b.region_on(f).lo().morton_key().unwrap_or(u128::MAX);
                (key, b)
            })
            .collect();
        keyed.sort_unstable();
        keyed.into_iter().map(|(_, b)| b).collect()
    }

    /// Number of leaves on each level `0..=finest_level`.
    pub fn blocks_per_level(&self) -> Vec<usize> {
        let mut n = vec![0usize; self.finest_level as usize + 1];
        for b in &self.leaves {
            n[b.level as usize] += 1;
        }
        n
    }

    /// Number of cells held by the leaves of each level `0..=finest_level`.
    pub fn cells_per_level(&self) -> Vec<u64> {
        let per_block = self.cells_per_block();
        self.blocks_per_level()
            .into_iter()
            .map(|n| (n as u64).saturating_mul(per_block))
            .collect()
    }

    /// Total number of cells held by the leaves.
    pub fn num_cells(&self) -> u64 {
        (self.leaves.len() as u64).saturating_mul(self.cells_per_block())
    }
}

// ---------------------------------------------------------------------------------------------
// Partition
// ---------------------------------------------------------------------------------------------

/// Splits a sequence of `weights.len()` items (e.g. the leaves in [`BlockTree::morton_order`],
/// `weights[i]` the cost of the `i`-th, any consistent unit) into `parts` contiguous ranges of
/// near-equal total weight. The ranges are in order, cover `0..weights.len()` and may be empty
/// when there are more parts than items.
///
/// Cut `k` is placed at the prefix sum closest to `k·W/parts` (`W` the total), so every cut is
/// within half an item's weight of its ideal position and every part's weight within one
/// (the largest) item's weight of `W/parts`. All-zero weights are split by count.
///
/// # Errors
/// [`PartitionError::ZeroParts`] for `parts == 0`; [`PartitionError::BadWeight`] for a
/// negative or non-finite weight.
pub fn partition(weights: &[f64], parts: usize) -> Result<Vec<Range<usize>>, PartitionError> {
    if parts == 0 {
        return Err(PartitionError::ZeroParts);
    }
    if let Some((index, &value)) = weights
        .iter()
        .enumerate()
        .find(|(_, w)| !(w.is_finite() && **w >= 0.0))
    {
        return Err(PartitionError::BadWeight { index, value });
    }
    let n = weights.len();
    let mut prefix = Vec::with_capacity(n + 1);
    let mut s = 0.0f64;
    prefix.push(0.0);
    for &w in weights {
        s += w;
        prefix.push(s);
    }
    let total = s;
    let mut cuts = Vec::with_capacity(parts + 1);
    cuts.push(0usize);
    for k in 1..parts {
        let cut = if total > 0.0 {
            let t = total * k as f64 / parts as f64;
            // First prefix index with S_i ≥ t, then the closer of i−1 and i (ties go low).
            let i = prefix.partition_point(|&p| p < t).min(n);
            if i > 0 && t - prefix[i - 1] <= prefix[i] - t {
                i - 1
            } else {
                i
            }
        } else {
            // u128 keeps n·k exact for any slice length.
            ((n as u128 * k as u128) / parts as u128) as usize
        };
        let prev = cuts.last().copied().unwrap_or(0);
        cuts.push(cut.clamp(prev, n));
    }
    cuts.push(n);
    Ok(cuts.windows(2).map(|w| w[0]..w[1]).collect())
}
