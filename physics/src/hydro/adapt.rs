//! Adaptive refinement of a [`Level`]'s block mesh: physical tagging criteria evaluated per
//! block (projectile material present, material interfaces, mixed cells, the Löhner (1987)
//! estimator and the normalised gradient on density and/or pressure for shocks, geometric
//! regions, and a hook for model-specific criteria such as the plastic strain rate), a tag
//! buffer, the per-block decision with hysteresis, the 2:1-balanced block tree's regrid, and
//! the conservative transfer of the state ([`Level::regrid`]). The level's blocks are kept on
//! the tree's Morton (Z-order) curve, with per-block cost weights for a partition along it.
//! Berger & Colella (1989), J. Comput. Phys. 82, 64, for the structured AMR cycle; Löhner
//! (1987), Comput. Methods Appl. Mech. Eng. 61, 323, for the estimator.

use super::level::{BlockState, Level, RestoreError};
use didymos_amr::tagging::{
    decide_block, dilate_tags, max_level_for_block, tag_lohner, tag_material_interfaces,
    tag_material_present, tag_mixed_cells, tag_normalized_gradient, tag_regions, BlockAction,
    BlockLayout, GradientParams, LohnerForm, LohnerParams, Region, RegionKind, Shape, Tag,
    Thresholds,
};
use didymos_amr::tree::{partition, BlockId, BlockTree, RegridFlag};
use didymos_amr::IntVect;
use rayon::prelude::*;
use std::ops::Range;

/// A field the shock criteria (Löhner, normalised gradient) look at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TagField {
    /// Mixture density, kg/m³.
    Density,
    /// Mixture pressure (volume-weighted over the materials present), Pa.
    Pressure,
}

/// Shape of a refinement region, coordinates in metres (r, z in r–z), one per mesh axis.
#[derive(Clone, Debug, PartialEq)]
pub enum RegionShape {
    /// The box `lo ≤ x < hi`, m.
    Box {
        /// Low corner, m.
        lo: Vec<f64>,
        /// High corner, m.
        hi: Vec<f64>,
    },
    /// The ball `|x − center| ≤ radius`, m (a sphere of revolution about the r–z axis).
    Ball {
        /// Centre, m.
        center: Vec<f64>,
        /// Radius, m.
        radius: f64,
    },
}

/// A geometric refinement region.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionSpec {
    /// Where.
    pub shape: RegionShape,
    /// `true`: cells inside are refined to `level`; `false`: blocks overlapping it are
    /// limited to `level` (a ceiling on every criterion).
    pub refine: bool,
    /// Level (0: the base mesh).
    pub level: u32,
}

/// Refinement settings (deck section `[amr]`).
#[derive(Clone, Debug, PartialEq)]
pub struct AmrConfig {
    /// Levels above the base mesh (0: no refinement).
    pub max_level: u32,
    /// Cycles between regrids.
    pub regrid_interval: u64,
    /// Cells by which tags are widened before a block decides (at most `NG − 1`).
    pub buffer: usize,
    /// Materials whose presence (volume fraction above 10⁻⁶; kept above 10⁻⁹) refines.
    pub refine_materials: Vec<usize>,
    /// Refine where the dominant material changes across a face.
    pub interfaces: bool,
    /// Refine cells holding more than one material (fractions above 10⁻⁶).
    pub mixed_cells: bool,
    /// Fields the shock criteria evaluate.
    pub fields: Vec<TagField>,
    /// Löhner estimator thresholds (refine, derefine), dimensionless in [0, 1]; `None`: off.
    pub lohner: Option<(f64, f64)>,
    /// Normalised-gradient thresholds (refine, derefine), dimensionless (the largest relative
    /// change of the field per cell); `None`: off. The normalisation floor is 10⁻³ of the
    /// field's largest magnitude on the mesh.
    pub gradient: Option<(f64, f64)>,
    /// Highest level the shock criteria (Löhner, gradient) refine to: at this level they hold
    /// a block (keep), above it they do not act; `None`: `max_level`. Material, interface and
    /// region criteria are not capped. As the refinement indicators of CTH can be limited
    /// per indicator: a shock that has left the crater need not be followed at the finest
    /// level across the whole mesh.
    pub shock_level: Option<u32>,
    /// Geometric regions.
    pub regions: Vec<RegionSpec>,
}

impl Default for AmrConfig {
    /// No refinement; when `max_level` is raised: regrid every 4 cycles, buffer 2, interfaces
    /// and the Löhner estimator on density (0.8 / 0.2, the FLASH cut-offs).
    fn default() -> Self {
        Self {
            max_level: 0,
            regrid_interval: 4,
            buffer: 2,
            refine_materials: Vec::new(),
            interfaces: true,
            mixed_cells: false,
            fields: vec![TagField::Density],
            lohner: Some((0.8, 0.2)),
            gradient: None,
            shock_level: None,
            regions: Vec::new(),
        }
    }
}

/// A model-specific tagging criterion (e.g. the plastic strain rate of a strength model): it
/// sees the level, a block and the layout of the tagged cells (the block's interior grown by
/// the buffer, over its ghosted storage), and raises tags in `tags` (one per tagged cell).
pub type Criterion<const D: usize> =
    Box<dyn Fn(&Level<D>, &BlockState<D>, &BlockLayout<D>, &mut [Tag]) + Send + Sync>;

/// The block tree that shadows a level's mesh, and the settings that drive it. The level's
/// blocks are kept in the tree's Morton order.
pub struct Adaptor<const D: usize> {
    tree: BlockTree<D>,
    config: AmrConfig,
    regions: Vec<Region<D>>,
    /// `order[k]`: the tree-leaf index of the level's block `k`.
    order: Vec<usize>,
    criteria: Vec<Criterion<D>>,
}

impl<const D: usize> std::fmt::Debug for Adaptor<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Adaptor")
            .field("config", &self.config)
            .field("leaves", &self.tree.num_leaves())
            .field("criteria", &self.criteria.len())
            .finish()
    }
}

fn vec_of<const D: usize>(v: &[f64], what: &str) -> Result<[f64; D], String> {
    if v.len() != D {
        return Err(format!(
            "region {what} has {} coordinates, the mesh {D}",
            v.len()
        ));
    }
    Ok(std::array::from_fn(|d| v[d]))
}

impl<const D: usize> Adaptor<D> {
    /// An adaptor for `lvl`, which must be the uniform base mesh ([`Level::new`]).
    pub fn new(lvl: &mut Level<D>, config: AmrConfig) -> Result<Self, String> {
        let bs = lvl.block_shape();
        let domain = lvl.geom.domain(0);
        let base = IntVect::new(std::array::from_fn(|d| domain.shape().0[d] / bs.0[d]));
        let tree = BlockTree::new(base, bs, config.max_level).map_err(|e| e.to_string())?;
        let ng = super::sweep::NG;
        if config.buffer >= ng {
            return Err(format!(
                "amr.buffer {} must be below the {ng} ghost layers",
                config.buffer
            ));
        }
        // A coarse block's ghost layer must come from blocks at most one level away: with
        // 2:1 balance between neighbouring blocks, that needs blocks of at least two ghost
        // depths.
        if config.max_level > 0 && (0..D).any(|d| bs.0[d] < 2 * ng as i64) {
            return Err(format!(
                "blocks of {:?} cells are too small to refine: at least {} per axis",
                bs.0,
                2 * ng
            ));
        }
        let mut regions = Vec::with_capacity(config.regions.len());
        for r in &config.regions {
            let shape = match &r.shape {
                RegionShape::Box { lo, hi } => Shape::Box {
                    lo: vec_of(lo, "box corner")?,
                    hi: vec_of(hi, "box corner")?,
                },
                RegionShape::Ball { center, radius } => Shape::Ball {
                    center: vec_of(center, "ball centre")?,
                    radius: *radius,
                },
            };
            let kind = if r.refine {
                RegionKind::Refine
            } else {
                RegionKind::Limit
            };
            regions.push(Region::new(shape, kind, r.level).map_err(|e| e.to_string())?);
        }
        let mut ad = Self {
            tree,
            config,
            regions,
            order: Vec::new(),
            criteria: Vec::new(),
        };
        ad.set_order();
        let leaves = ad.ordered_leaves();
        if lvl.leaves() != leaves {
            lvl.regrid(&leaves)?;
        }
        Ok(ad)
    }

    /// Adds a model-specific criterion (evaluated after the built-in ones, before the buffer).
    pub fn add_criterion(&mut self, c: Criterion<D>) {
        self.criteria.push(c);
    }

    /// The settings.
    pub fn config(&self) -> &AmrConfig {
        &self.config
    }

    /// Cells per level of the current mesh.
    pub fn cells_per_level(&self) -> Vec<u64> {
        self.tree.cells_per_level()
    }

    /// Puts the tree's leaves on the Morton curve.
    fn set_order(&mut self) {
        let pos: std::collections::HashMap<BlockId<D>, usize> = self
            .tree
            .leaves()
            .iter()
            .enumerate()
            .map(|(i, &b)| (b, i))
            .collect();
        self.order = self.tree.morton_order().iter().map(|b| pos[b]).collect();
    }

    fn ordered_leaves(&self) -> Vec<(u32, IntVect<D>)> {
        let l = self.tree.leaves();
        self.order
            .iter()
            .map(|&i| (l[i].level, l[i].index))
            .collect()
    }

    /// Tags every block, regrids the tree and carries the state over; returns whether the mesh
    /// changed. The ghost cells are filled first (the criteria's stencils reach into them).
    pub fn adapt(&mut self, lvl: &mut Level<D>) -> Result<bool, String> {
        lvl.fill_ghosts();
        let flags = self.flags(lvl)?;
        let regrid = self
            .tree
            .regrid_flags(&flags)
            .map_err(|e| format!("regrid: {e}"))?;
        if !regrid.changed() {
            return Ok(false);
        }
        self.tree = regrid.tree;
        self.set_order();
        lvl.regrid_filled(&self.ordered_leaves())?;
        Ok(true)
    }

    /// Contiguous ranges of the level's blocks (along the Morton curve) of nearly equal cost,
    /// one per part: the cost of a block is its cells times the materials present in it (the
    /// sweep's work grows with the materials a cell holds). Ready for a distributed backend;
    /// the shared-memory solver runs over all blocks.
    pub fn partition(&self, lvl: &Level<D>, parts: usize) -> Result<Vec<Range<usize>>, String> {
        let nm = lvl.nmat();
        let w: Vec<f64> = lvl
            .blocks
            .iter()
            .map(|b| {
                let n = b.ncell();
                let present = (0..nm)
                    .filter(|&m| b.interior.cells().any(|c| b.vol[m * n + b.index(c)] > 0.0))
                    .count()
                    .max(1);
                (b.interior.num_cells() as usize * present) as f64
            })
            .collect();
        partition(&w, parts).map_err(|e| e.to_string())
    }

    /// One flag per tree leaf, in the tree's order.
    fn flags(&self, lvl: &Level<D>) -> Result<Vec<RegridFlag>, String> {
        let nm = lvl.nmat();
        let cfg = &self.config;
        let err = |e: didymos_amr::tagging::TagError| e.to_string();
        let present = Thresholds::new(1e-6, 1e-9).map_err(err)?;
        let lohner = match cfg.lohner {
            Some((r, d)) => Some(
                LohnerParams::new(
                    LohnerForm::Diagonal,
                    0.01,
                    Thresholds::new(r, d).map_err(err)?,
                )
                .map_err(err)?,
            ),
            None => None,
        };
        let gradient = match cfg.gradient {
            Some((r, d)) => Some(Thresholds::new(r, d).map_err(err)?),
            None => None,
        };
        let shock = lohner.is_some() || gradient.is_some();
        let need_p = shock && cfg.fields.contains(&TagField::Pressure);
        let need_rho = shock && cfg.fields.contains(&TagField::Density);
        // Normalisation floors of the gradient: 10⁻³ of each field's largest magnitude,
        // reduced in block order.
        let floors = if gradient.is_some() {
            let per: Vec<(f64, f64)> = lvl
                .blocks
                .par_iter()
                .map(|b| {
                    let mut m = (0.0f64, 0.0f64);
                    for c in b.interior.cells() {
                        let (rho, _, p) = lvl.mixture(b, b.index(c));
                        m = (m.0.max(rho.abs()), m.1.max(p.abs()));
                    }
                    m
                })
                .collect();
            let m = per
                .iter()
                .fold((0.0f64, 0.0f64), |a, b| (a.0.max(b.0), a.1.max(b.1)));
            (
                1e-3 * m.0.max(f64::MIN_POSITIVE),
                1e-3 * m.1.max(f64::MIN_POSITIVE),
            )
        } else {
            (1.0, 1.0)
        };
        let tree_leaves = self.tree.leaves();
        let per_block: Vec<Result<RegridFlag, String>> = lvl
            .blocks
            .par_iter()
            .zip(self.order.par_iter())
            .map(|(b, &li)| {
                let id = tree_leaves[li];
                debug_assert_eq!(b.level, id.level);
                let n = b.ncell();
                let tag_box = b.interior.grow(cfg.buffer as i64);
                let layout = BlockLayout::new(b.ghosted, tag_box).map_err(err)?;
                let mut fracs: Vec<Vec<f64>> = vec![vec![0.0; n]; nm];
                let mut rho = if need_rho { vec![0.0; n] } else { Vec::new() };
                let mut p = if need_p { vec![0.0; n] } else { Vec::new() };
                for i in 0..n {
                    let v: f64 = (0..nm).map(|m| b.vol[m * n + i]).sum();
                    if v > 0.0 {
                        for (m, f) in fracs.iter_mut().enumerate() {
                            f[i] = b.vol[m * n + i] / v;
                        }
                    }
                    if need_rho {
                        rho[i] = (0..nm).map(|m| b.mass[m * n + i]).sum::<f64>() / v.max(1e-300);
                    }
                    if need_p {
                        p[i] = if v > 0.0 { lvl.mixture(b, i).2 } else { 0.0 };
                    }
                }
                let mut tags = vec![Tag::Clear; tag_box.num_cells() as usize];
                for &m in &cfg.refine_materials {
                    tag_material_present(&fracs[m], &layout, &present, &mut tags).map_err(err)?;
                }
                let views: Vec<&[f64]> = fracs.iter().map(|f| f.as_slice()).collect();
                if cfg.interfaces && nm > 1 {
                    tag_material_interfaces(&views, &layout, &mut tags).map_err(err)?;
                }
                if cfg.mixed_cells && nm > 1 {
                    tag_mixed_cells(&views, &layout, 1e-6, &mut tags).map_err(err)?;
                }
                let shock_top = cfg.shock_level.unwrap_or(cfg.max_level);
                if shock && id.level <= shock_top {
                    // At the cap the shock criteria tag into their own marks, which hold the
                    // level but do not refine.
                    let mut own = if id.level == shock_top {
                        vec![Tag::Clear; tags.len()]
                    } else {
                        Vec::new()
                    };
                    let into = if id.level == shock_top {
                        &mut own
                    } else {
                        &mut tags
                    };
                    for (field, on, floor) in [(&rho, need_rho, floors.0), (&p, need_p, floors.1)] {
                        if !on {
                            continue;
                        }
                        if let Some(params) = &lohner {
                            tag_lohner(field, &layout, params, into).map_err(err)?;
                        }
                        if let Some(th) = gradient {
                            let gp = GradientParams::new(floor, th).map_err(err)?;
                            tag_normalized_gradient(field, &layout, &gp, into).map_err(err)?;
                        }
                    }
                    for (t, o) in tags.iter_mut().zip(&own) {
                        *t = (*t).max((*o).min(Tag::Keep));
                    }
                }
                let lg = lvl.geom.level(b.level);
                tag_regions(&self.regions, &lg, &tag_box, &mut tags).map_err(err)?;
                for c in &self.criteria {
                    c(lvl, b, &layout, &mut tags);
                }
                dilate_tags(&mut tags, &tag_box, cfg.buffer).map_err(err)?;
                let top = max_level_for_block(&self.regions, &lg, &b.interior, cfg.max_level);
                let action =
                    decide_block(&tags, &tag_box, &b.interior, id.level, top).map_err(err)?;
                Ok(match action {
                    BlockAction::Refine => RegridFlag::Refine,
                    BlockAction::Keep => RegridFlag::Keep,
                    BlockAction::Derefine | BlockAction::MustDerefine => RegridFlag::Coarsen,
                })
            })
            .collect();
        let mut flags = vec![RegridFlag::Keep; tree_leaves.len()];
        for (k, f) in per_block.into_iter().enumerate() {
            flags[self.order[k]] = f?;
        }
        Ok(flags)
    }

    /// The leaf ids of the current mesh, in the level's block order.
    pub fn leaves(&self) -> Vec<BlockId<D>> {
        let l = self.tree.leaves();
        self.order.iter().map(|&i| l[i]).collect()
    }
}

/// What of an [`Adaptor`] evolves: its tree's leaves, in the level's block order (the Morton
/// order the adaptor keeps). The tagging and the per-block decision keep no history from one
/// regrid to the next, so with the level's snapshot this makes the next [`Adaptor::adapt`]
/// that of the run it was taken from. The settings, regions and criteria come from the deck;
/// `base_blocks`, `block_size` and `max_level` are kept to check the adaptor restored into.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdaptorSnapshot<const D: usize> {
    /// Root blocks per axis.
    pub base_blocks: IntVect<D>,
    /// Cells per block per axis.
    pub block_size: IntVect<D>,
    /// Deepest level allowed.
    pub max_level: u32,
    /// The leaves, in the level's block order.
    pub leaves: Vec<BlockId<D>>,
}

impl<const D: usize> Adaptor<D> {
    /// A snapshot of the tree (see [`AdaptorSnapshot`]).
    pub fn snapshot(&self) -> AdaptorSnapshot<D> {
        AdaptorSnapshot {
            base_blocks: self.tree.base_blocks(),
            block_size: self.tree.block_size(),
            max_level: self.tree.max_level(),
            leaves: self.leaves(),
        }
    }

    /// Replaces the tree by that of snapshot `s`, taken of an adaptor built from the same
    /// deck, and checks that `lvl` (restored first, [`Level::restore`]) holds the same blocks
    /// in the same order. On error the adaptor is left as it was.
    pub fn restore(&mut self, s: AdaptorSnapshot<D>, lvl: &Level<D>) -> Result<(), RestoreError> {
        let mine = (
            self.tree.base_blocks(),
            self.tree.block_size(),
            self.tree.max_level(),
        );
        if (s.base_blocks, s.block_size, s.max_level) != mine {
            return Err(RestoreError::Mismatch {
                what: "block tree (root blocks, block size, maximum level)",
                snapshot: format!(
                    "{:?}, {:?}, {}",
                    s.base_blocks.0, s.block_size.0, s.max_level
                ),
                run: format!("{:?}, {:?}, {}", mine.0 .0, mine.1 .0, mine.2),
            });
        }
        let tree =
            BlockTree::from_leaves(s.base_blocks, s.block_size, s.max_level, s.leaves.clone())
                .map_err(|e| RestoreError::Invalid(format!("block tree: {e}")))?;
        let old_tree = std::mem::replace(&mut self.tree, tree);
        let old_order = std::mem::take(&mut self.order);
        self.set_order();
        let problem = if self.leaves() != s.leaves {
            Some("the leaves are not in the tree's Morton order")
        } else if lvl.leaves() != self.ordered_leaves() {
            Some("the level's blocks are not the tree's leaves in its order")
        } else {
            None
        };
        if let Some(p) = problem {
            self.tree = old_tree;
            self.order = old_order;
            return Err(RestoreError::Invalid(p.into()));
        }
        Ok(())
    }
}
