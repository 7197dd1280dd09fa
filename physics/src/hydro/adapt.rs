//! Adaptive refinement of a [`Level`]'s block mesh: physical tagging criteria evaluated per
//! block (projectile material present, material interfaces, the Löhner (1987) estimator on
//! density for shocks), a tag buffer, the per-block decision with hysteresis, the
//! 2:1-balanced block tree's regrid, and the conservative transfer of the state
//! ([`Level::regrid`]). Berger & Colella (1989), J. Comput. Phys. 82, 64, for the structured
//! AMR cycle; Löhner (1987), Comput. Methods Appl. Mech. Eng. 61, 323, for the estimator.

use super::level::Level;
use didymos_amr::tagging::{
    decide_block, dilate_tags, tag_lohner, tag_material_interfaces, tag_material_present,
    BlockAction, BlockLayout, LohnerForm, LohnerParams, Tag, Thresholds,
};
use didymos_amr::tree::{BlockId, BlockTree, RegridFlag};
use didymos_amr::IntVect;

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
    /// Löhner estimator thresholds on the density (refine, derefine), dimensionless
    /// in [0, 1]; `None`: no shock criterion.
    pub lohner: Option<(f64, f64)>,
}

/// The block tree that shadows a level's mesh, and the settings that drive it. The level's
/// blocks are kept in the order of the tree's leaves.
#[derive(Debug)]
pub struct Adaptor<const D: usize> {
    tree: BlockTree<D>,
    config: AmrConfig,
}

impl<const D: usize> Adaptor<D> {
    /// An adaptor for `lvl`, which must be the uniform base mesh ([`Level::new`]).
    pub fn new(lvl: &mut Level<D>, config: AmrConfig) -> Result<Self, String> {
        let bs = lvl.block_shape();
        let domain = lvl.geom.domain(0);
        let base = IntVect::new(std::array::from_fn(|d| domain.shape().0[d] / bs.0[d]));
        let tree = BlockTree::new(base, bs, config.max_level).map_err(|e| e.to_string())?;
        if config.buffer >= super::sweep::NG {
            return Err(format!(
                "amr.buffer {} must be below the {} ghost layers",
                config.buffer,
                super::sweep::NG
            ));
        }
        let leaves: Vec<(u32, IntVect<D>)> =
            tree.leaves().iter().map(|b| (b.level, b.index)).collect();
        if lvl.leaves() != leaves {
            lvl.regrid(&leaves)?;
        }
        Ok(Self { tree, config })
    }

    /// The settings.
    pub fn config(&self) -> &AmrConfig {
        &self.config
    }

    /// Cells per level of the current mesh.
    pub fn cells_per_level(&self) -> Vec<u64> {
        self.tree.cells_per_level()
    }

    /// Tags every block, regrids the tree and carries the state over; returns whether the mesh
    /// changed. Ghost cells must be filled (they are after every step).
    pub fn adapt(&mut self, lvl: &mut Level<D>) -> Result<bool, String> {
        let flags = self.flags(lvl)?;
        let regrid = self
            .tree
            .regrid_flags(&flags)
            .map_err(|e| format!("regrid: {e}"))?;
        if !regrid.changed() {
            return Ok(false);
        }
        let leaves: Vec<(u32, IntVect<D>)> = regrid
            .tree
            .leaves()
            .iter()
            .map(|b| (b.level, b.index))
            .collect();
        lvl.regrid(&leaves)?;
        self.tree = regrid.tree;
        Ok(true)
    }

    /// One flag per leaf, in the tree's order.
    fn flags(&self, lvl: &Level<D>) -> Result<Vec<RegridFlag>, String> {
        let nm = lvl.nmat();
        let cfg = &self.config;
        let present = Thresholds::new(1e-6, 1e-9).map_err(|e| e.to_string())?;
        let lohner = match cfg.lohner {
            Some((r, d)) => Some(
                LohnerParams::new(
                    LohnerForm::Diagonal,
                    0.01,
                    Thresholds::new(r, d).map_err(|e| e.to_string())?,
                )
                .map_err(|e| e.to_string())?,
            ),
            None => None,
        };
        let mut flags = Vec::with_capacity(lvl.blocks.len());
        let mut fracs: Vec<Vec<f64>> = vec![Vec::new(); nm];
        let mut rho = Vec::new();
        for (b, id) in lvl.blocks.iter().zip(self.tree.leaves()) {
            debug_assert_eq!(b.level, id.level);
            let n = b.ncell();
            let tag_box = b.interior.grow(cfg.buffer as i64);
            let layout = BlockLayout::new(b.ghosted, tag_box).map_err(|e| e.to_string())?;
            for f in fracs.iter_mut() {
                f.clear();
                f.resize(n, 0.0);
            }
            rho.clear();
            rho.resize(n, 0.0);
            for i in 0..n {
                let v: f64 = (0..nm).map(|m| b.vol[m * n + i]).sum();
                if v > 0.0 {
                    for (m, f) in fracs.iter_mut().enumerate() {
                        f[i] = b.vol[m * n + i] / v;
                    }
                }
                rho[i] = (0..nm).map(|m| b.mass[m * n + i]).sum::<f64>() / v.max(1e-300);
            }
            let mut tags = vec![Tag::Clear; tag_box.num_cells() as usize];
            let err = |e: didymos_amr::tagging::TagError| e.to_string();
            for &m in &cfg.refine_materials {
                tag_material_present(&fracs[m], &layout, &present, &mut tags).map_err(err)?;
            }
            if cfg.interfaces && nm > 1 {
                let views: Vec<&[f64]> = fracs.iter().map(|f| f.as_slice()).collect();
                tag_material_interfaces(&views, &layout, &mut tags).map_err(err)?;
            }
            if let Some(params) = &lohner {
                // Density only: pressure passes through zero in released and stretched
                // material, where the estimator's noise filter (ε|u|) vanishes and every
                // wiggle would refine.
                tag_lohner(&rho, &layout, params, &mut tags).map_err(err)?;
            }
            dilate_tags(&mut tags, &tag_box, cfg.buffer).map_err(err)?;
            let action =
                decide_block(&tags, &tag_box, &b.interior, id.level, cfg.max_level).map_err(err)?;
            flags.push(match action {
                BlockAction::Refine => RegridFlag::Refine,
                BlockAction::Keep => RegridFlag::Keep,
                BlockAction::Derefine | BlockAction::MustDerefine => RegridFlag::Coarsen,
            });
        }
        Ok(flags)
    }

    /// The leaf ids of the current mesh, in block order.
    pub fn leaves(&self) -> &[BlockId<D>] {
        self.tree.leaves()
    }
}
