//! The hydro scheme driven on one level of fixed-size blocks with ghost layers: ghost filling
//! (same-level copies and physical boundaries, from a plan built once; inflow sides from fixed
//! or position- and time-dependent states), the directional sweeps with alternating order or,
//! optionally, the average of both orders (symmetric under the exchange of the axes), the
//! time-step control, and the boundary budgets. Rayon runs over blocks; every reduction is
//! done in block order, so results are bitwise identical for any number of threads.
//!
//! Operator splitting: Strang (1968) SIAM J. Numer. Anal. 5, 506 (alternating order); the
//! averaged pair of orders is the symmetrically weighted sequential splitting (Csomós, Faragó
//! & Havasi 2005, Comput. Math. Appl. 50, 1017).

use super::boundary::{
    Boundaries, Boundary, BoundaryBudget, InflowFunction, InflowState, PlaneBudget, SideBudget,
};
use super::sweep::{sweep, FaceFlux, Pencil, SweepError, SweepMaterial, SweepParams, NG};
use crate::eos::Eos;
use crate::strength::{MaterialPoint, StrengthModel, StressLayout};
use didymos_amr::{CoordSys, Geometry, IndexBox, IntVect};
use rayon::prelude::*;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A material as the solver sees it.
#[derive(Debug)]
pub struct MaterialModel {
    /// Name from the deck.
    pub name: String,
    /// Equation of state.
    pub eos: Box<dyn Eos>,
    /// Shock slope dU_s/du_p for the Riemann solver (dimensionless).
    pub shock_slope: f64,
    /// Pressure floor, Pa.
    pub p_min: f64,
    /// Whether the material is the background fill (the gas that stands for vacuum). Its sound
    /// speed does not limit the time step (shock-heated wisps of it would otherwise throttle
    /// the whole run), and in a cell shared with other materials it does only its own p dV
    /// work: the cell's dissipation goes to the other materials (see the sweep).
    pub background: bool,
    /// Strength model (`None`: a fluid). A level with strength needs the advected fields of
    /// [`crate::state::extra_fields`] (deviatoric stress components, plastic strain, …).
    pub strength: Option<Box<dyn StrengthModel>>,
}

/// Time-step and scheme settings.
#[derive(Clone, Copy, Debug)]
pub struct HydroConfig {
    /// Courant number on |u| + c, per direction.
    pub cfl: f64,
    /// Largest relative volume change of a cell in one cycle.
    pub max_volume_change: f64,
    /// Largest ratio of consecutive time steps.
    pub dt_growth: f64,
    /// First step as a fraction of the CFL step (the first cycle has no volume-change history).
    pub dt_start_fraction: f64,
    /// Sweep settings (closure, passive fraction).
    pub sweep: SweepParams,
    /// Make each cycle the average of the two sweep orders (x then y, and y then x, from the
    /// same start state), instead of alternating the order from cycle to cycle. The result is
    /// then invariant under the exchange of the axes: a planar problem symmetric under x ↔ y
    /// stays bitwise symmetric (in 3-D the forward and reverse orders are averaged, which
    /// makes the result symmetric under the exchange of the first and last axes). Costs twice
    /// the sweeps per cycle and one copy of the state. Off by default.
    pub symmetric_split: bool,
}

impl Default for HydroConfig {
    fn default() -> Self {
        Self {
            cfl: 0.45,
            max_volume_change: 0.2,
            dt_growth: 1.1,
            dt_start_fraction: 0.1,
            sweep: SweepParams::default(),
            symmetric_split: false,
        }
    }
}

/// Wall time spent in the phases of the cycles and regrids so far, s (cumulative; read by the
/// benchmarks and the run summary, never by the scheme).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Ghost filling.
    pub ghost_fill: f64,
    /// The directional sweeps (Lagrangian step and remap of every block).
    pub sweeps: f64,
    /// The coarse–fine flux correction.
    pub flux_correction: f64,
    /// Regrids (the transfer of the state and the rebuilt exchange plan).
    pub regrid: f64,
}

/// Which limit set a cycle's time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DtLimit {
    /// CFL on |u| + c.
    Cfl,
    /// Per-cycle volume-change limit.
    VolumeChange,
    /// Growth cap.
    Growth,
    /// Stopping exactly at the end time.
    EndTime,
}

/// State of one block, structure of arrays over its ghosted box (x fastest).
#[derive(Clone, Debug)]
pub struct BlockState<const D: usize> {
    /// Refinement level (0 the coarsest); `interior` and `ghosted` are boxes on its lattice.
    pub level: u32,
    /// Interior cells.
    pub interior: IndexBox<D>,
    /// Interior grown by `NG`.
    pub ghosted: IndexBox<D>,
    /// Momentum, `D × ncell` (component-major), kg m/s (per radian in r–z).
    pub mom: Vec<f64>,
    /// Material volume, `nmat × ncell`, m³.
    pub vol: Vec<f64>,
    /// Material mass, `nmat × ncell`, kg.
    pub mass: Vec<f64>,
    /// Material internal energy, `nmat × ncell`, J.
    pub ie: Vec<f64>,
    /// Advected per-material intensive fields, `nmat × nextra × ncell`: deviatoric stress
    /// components, equivalent plastic strain, damage, distension (zero until the strength and
    /// porosity models fill them).
    pub extra: Vec<f64>,
}

impl<const D: usize> BlockState<D> {
    /// Number of cells in the ghosted box.
    pub fn ncell(&self) -> usize {
        self.ghosted.num_cells() as usize
    }

    /// Local index of global cell `c` (must be inside the ghosted box).
    #[inline]
    pub fn index(&self, c: IntVect<D>) -> usize {
        let lo = self.ghosted.lo();
        let sh = self.ghosted.shape();
        let mut idx = 0i64;
        let mut stride = 1i64;
        for d in 0..D {
            idx += (c.0[d] - lo.0[d]) * stride;
            stride *= sh.0[d];
        }
        idx as usize
    }
}

/// Cell `i` of block `b`: its mass (kg) and the signal speed of the time step (m/s), the
/// mass-weighted mean over the non-fill materials above `passive` of the cell's volume of c²,
/// plus (4/3) G/ρ for elastic solids (the longitudinal speed). As in the sweep, slivers below
/// the passive fraction carry no pressure, so their ill-conditioned sound speeds do not count.
fn signal_speed<const D: usize>(
    mats: &[MaterialModel],
    b: &BlockState<D>,
    i: usize,
    passive: f64,
) -> (f64, f64) {
    let n = b.ncell();
    let nm = mats.len();
    let vcell: f64 = (0..nm).map(|m| b.vol[m * n + i]).sum();
    let (mut mass, mut mc2, mut mlim) = (0.0f64, 0.0f64, 0.0f64);
    for (m, mat) in mats.iter().enumerate() {
        let k = m * n + i;
        let (vm, mm) = (b.vol[k], b.mass[k]);
        mass += mm;
        if !mat.background && mm > 0.0 && vm > passive * vcell {
            let (rho, e) = (mm / vm, b.ie[k] / mm);
            let pt = mat.eos.evaluate(rho, e);
            let mut c2 = pt.c2.max(0.0);
            if let Some(model) = &mat.strength {
                let point = MaterialPoint::new(rho, pt.p, 0.0, e, rho * c2);
                let g = model.shear_modulus(&point, &[]);
                if g > 0.0 {
                    c2 += 4.0 / 3.0 * g / rho;
                }
            }
            mc2 += mm * c2;
            mlim += mm;
        }
    }
    let c_s = if mlim > 0.0 { (mc2 / mlim).sqrt() } else { 0.0 };
    (mass, c_s)
}

/// Names the cell where a step failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("cycle {cycle}, t = {time:e} s, block {block}, cell {cell:?}: {detail}")]
pub struct StepError {
    /// Cycle number.
    pub cycle: u64,
    /// Simulated time, s.
    pub time: f64,
    /// Block index.
    pub block: usize,
    /// Global cell index.
    pub cell: Vec<i64>,
    /// What went wrong, with the material and its state.
    pub detail: String,
}

/// A map keyed by block or face indices, looked up for every ghost cell when the exchange plan
/// is built and for every coarse–fine face: hashed by a multiply–rotate of the integer keys
/// (FxHash's scheme) instead of SipHash, which took 2 % of a benchmark run. Only looked up,
/// never iterated, so the hash cannot change a result.
type KeyMap<K, V> = HashMap<K, V, BuildHasherDefault<KeyHasher>>;

/// The hasher of [`KeyMap`].
#[derive(Clone, Copy, Default)]
struct KeyHasher(u64);

impl KeyHasher {
    #[inline]
    fn add(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.add(u64::from(b));
        }
    }
    fn write_u32(&mut self, v: u32) {
        self.add(u64::from(v));
    }
    fn write_u64(&mut self, v: u64) {
        self.add(v);
    }
    fn write_i64(&mut self, v: i64) {
        self.add(v as u64);
    }
    fn write_usize(&mut self, v: usize) {
        self.add(v as u64);
    }
}

/// Where a ghost cell's value comes from.
#[derive(Clone, Copy, Debug)]
enum Source {
    /// Copy of block `b`'s cell `idx` on the same level; momentum components in `flip`
    /// (bit d) change sign. A ghost beyond a boundary takes the intensive state of the cell
    /// it maps to: its extensive quantities times `ratio` = V_ghost / V_source, which differs
    /// from 1 beyond an r boundary away from the axis in r–z (a mirror or a clamped copy
    /// there is a larger or smaller ring); elsewhere it is exactly 1.
    Cell {
        b: u32,
        idx: u32,
        flip: u8,
        ratio: f64,
    },
    /// The part of coarser block `b`'s cell `idx` that the (finer) ghost cell covers. Where
    /// the coarse cell and its face neighbours hold one and the same material only, its
    /// density, specific energy and velocity are reconstructed linearly (slopes limited by
    /// the monotonised central limiter, about the r-weighted centroids; coefficients in
    /// `Level::lin[lin]`); elsewhere the coarse cell's extensive quantities times `ratio` =
    /// V_ghost / V_coarse, i.e. its intensive state unchanged (piecewise constant, so
    /// interfaces stay sharp and the ghost holds no new mixed cells).
    Coarse {
        b: u32,
        idx: u32,
        flip: u8,
        ratio: f64,
        lin: u32,
    },
    /// The sum of the 2^D cells `idx` of finer block `b` that the (coarser) ghost cell
    /// covers (extensive quantities summed and times `ratio` as for [`Source::Cell`],
    /// history fields mass-weighted).
    Fine {
        b: u32,
        idx: [u32; 8],
        flip: u8,
        ratio: f64,
    },
    /// Prescribed inflow state of boundary `side` (dim × 2 + hi).
    Inflow { side: u8 },
}

/// Geometry of one linearly prolonged ghost cell: the coarse source's face neighbours (local
/// indices in its block, low and high per axis), the centroid distances to them, m, and the
/// offset of the ghost's centroid from the coarse centroid, m (axes beyond `D` unused).
#[derive(Clone, Copy, Debug)]
struct LinCoeffs {
    nbr: [[u32; 2]; 3],
    h: [[f64; 2]; 3],
    off: [f64; 3],
}

/// The r-weighted centroid of cell `c` of `level` (midpoints on planar axes; on the r axis of
/// r–z, r̄ = r_c + Δr²/(12 r_c), which with a signed r_c also holds for the mirror cells
/// beyond the axis).
fn centroid<const D: usize>(geom: &Geometry<D>, level: u32, c: IntVect<D>) -> [f64; D] {
    let mut x = geom.cell_center(level, c);
    if geom.coord() == CoordSys::Axisymmetric {
        let dr = geom.cell_size(level)[0];
        x[0] += dr * dr / (12.0 * x[0]);
    }
    x
}

/// How the neighbour across a block face relates to the block, per pencil: bit 0 the low face
/// is coarse–fine, bit 1 the high face. Used to record the fluxes the coarse–fine correction
/// needs.
type FaceKinds = Vec<u8>;

/// One level of blocks and the scheme that advances it.
#[derive(Debug)]
pub struct Level<const D: usize> {
    /// Geometry (coordinate system, extent, level-0 cell size).
    pub geom: Geometry<D>,
    /// Materials in priority order (interface reconstruction order).
    pub materials: Vec<MaterialModel>,
    /// Boundary conditions.
    pub boundaries: Boundaries<D>,
    /// Scheme settings.
    pub config: HydroConfig,
    /// Number of advected per-material fields.
    pub nextra: usize,
    /// Blocks, in tiling order.
    pub blocks: Vec<BlockState<D>>,
    /// Simulated time, s.
    pub time: f64,
    /// Cycles taken.
    pub cycle: u64,
    /// Last time step, s (0 before the first).
    pub dt_last: f64,
    /// Largest relative volume change in the last cycle.
    pub last_volume_change: f64,
    /// Where the largest relative volume change of the cycle so far is: (value, refinement
    /// level, global cell on that level; a regrid may renumber the blocks). For the time-step
    /// report only; not part of the state.
    volume_change_at: (f64, usize, [i64; 3]),
    /// What crossed the domain boundary so far.
    pub budget: BoundaryBudget,
    /// How many cycles each limit set the step: CFL, volume change, growth, end time.
    pub dt_limit_counts: [u64; 4],
    /// Wall time per phase so far.
    pub phase_seconds: PhaseTimes,
    plan: Vec<Vec<(u32, Source)>>,
    /// Coefficients of the linearly prolonged ghost cells ([`Source::Coarse`]).
    lin: Vec<LinCoeffs>,
    /// Per block and direction, the coarse–fine flags of each pencil's end faces.
    face_kinds: Vec<Vec<FaceKinds>>,
    /// Per block, the ghost cells beyond an outflow side (local index, and per axis whether
    /// the ghost lies beyond its low (bit d) or high (bit D + d) side): their normal velocity is
    /// kept pointing out of the domain, so that an outflow side lets material leave but never
    /// feeds it in.
    no_inflow: Vec<Vec<(u32, u8)>>,
    /// Per mirror (bit d: mirrored across an axis-d boundary), the advected fields that change
    /// sign in the mirror image: the shear stress components s_ab with exactly one of a, b
    /// mirrored (bit x of the mask for field x).
    mirror_neg: [u64; 8],
    /// Ghost values per block, reused by every fill.
    fill_bufs: Vec<Vec<f64>>,
    /// Per block and fill (the sweep along each axis, then the full fill), the plan entries
    /// it writes, same-level copies merged into runs.
    fill_items: Vec<Vec<Vec<FillItem>>>,
    /// Block of each (level, block index) key, for the ghost plan and the flux correction.
    owners: KeyMap<(u32, IntVect<D>), usize>,
    /// Cells per block per axis.
    block_shape: IntVect<D>,
    /// Position- and time-dependent state of the inflow sides, if installed.
    inflow_fn: Option<InflowFunction<D>>,
    /// The medium beyond the absorbing sides.
    far_field_fn: Option<InflowFunction<D>>,
    /// Copy of the start state of a cycle (symmetric split), kept to avoid reallocating.
    spare: Vec<BlockState<D>>,
}

const MAX_MATERIALS: usize = 16;

impl<const D: usize> Level<D> {
    /// A level covering the geometry's level-0 domain with blocks of `block` cells per axis
    /// (the domain must divide evenly), empty of material.
    pub fn new(
        geom: Geometry<D>,
        block: [i64; D],
        materials: Vec<MaterialModel>,
        boundaries: Boundaries<D>,
        config: HydroConfig,
        nextra: usize,
    ) -> Result<Self, String> {
        let domain = geom.domain(0);
        let shape = IntVect::new(block);
        let mut leaves = Vec::new();
        for d in 0..D {
            if block[d] <= 0 || domain.shape().0[d] % block[d] != 0 {
                return Err(format!(
                    "the domain {:?} is not a whole number of {block:?} blocks",
                    domain.shape().0
                ));
            }
        }
        let base = IndexBox::new(
            IntVect::ZERO,
            IntVect::new(std::array::from_fn(|d| domain.shape().0[d] / shape.0[d])),
        );
        for c in base.cells() {
            leaves.push((0, c));
        }
        Self::with_leaves(geom, block, &leaves, materials, boundaries, config, nextra)
    }

    /// A mesh of leaf blocks on several refinement levels (ratio 2), empty of material.
    /// `leaves` lists each block as (level, block index on that level's block lattice): block
    /// `j` of level `l` covers cells `j·block … (j + 1)·block − 1` of level `l`. The leaves
    /// must tile the domain without overlap, and blocks that touch (across a face, an edge or
    /// a corner) must differ by at most one level; the block extent must be at least the
    /// ghost depth on every axis. Blocks are stored in the order given.
    pub fn with_leaves(
        geom: Geometry<D>,
        block: [i64; D],
        leaves: &[(u32, IntVect<D>)],
        materials: Vec<MaterialModel>,
        boundaries: Boundaries<D>,
        config: HydroConfig,
        nextra: usize,
    ) -> Result<Self, String> {
        if materials.is_empty() || materials.len() > MAX_MATERIALS {
            return Err(format!(
                "between 1 and {MAX_MATERIALS} materials are supported, got {}",
                materials.len()
            ));
        }
        let axisym = geom.coord() == CoordSys::Axisymmetric;
        let needed = crate::state::extra_fields(D, axisym).len();
        if materials.iter().any(|m| m.strength.is_some()) && nextra < needed {
            return Err(format!(
                "materials with strength need {needed} advected fields per material ({}), got {nextra}",
                crate::state::extra_fields(D, axisym).join(", ")
            ));
        }
        let shape = IntVect::new(block);
        if (0..D).any(|d| block[d] < NG as i64) {
            return Err(format!(
                "blocks of {block:?} cells are smaller than the {NG} ghost layers"
            ));
        }
        let nm = materials.len();
        let mut blocks = Vec::with_capacity(leaves.len());
        let mut covered = 0.0f64;
        for &(level, j) in leaves {
            let lo = IntVect::new(std::array::from_fn(|d| j.0[d] * block[d]));
            let t = IndexBox::new(lo, lo + shape);
            if !geom.domain(level).contains_box(&t) {
                return Err(format!(
                    "block {:?} of level {level} lies outside the domain",
                    j.0
                ));
            }
            covered += 0.5f64.powi((level as i32) * D as i32);
            let ghosted = t.grow(NG as i64);
            let n = ghosted.num_cells() as usize;
            blocks.push(BlockState {
                level,
                interior: t,
                ghosted,
                mom: vec![0.0; D * n],
                vol: vec![0.0; nm * n],
                mass: vec![0.0; nm * n],
                ie: vec![0.0; nm * n],
                extra: vec![0.0; nm * nextra * n],
            });
        }
        // The leaves must cover the domain exactly once: their level-0 measure adds up to the
        // domain's (overlaps are caught by the owner map below).
        let base_blocks =
            geom.domain(0).num_cells() as f64 / shape.0.iter().product::<i64>() as f64;
        if (covered - base_blocks).abs() > 1e-9 * base_blocks {
            return Err(format!(
                "the leaves cover {covered} base blocks of the domain's {base_blocks}"
            ));
        }
        if geom.coord() == CoordSys::Axisymmetric
            && geom.lo()[0] == 0.0
            && boundaries.lo[0] != Boundary::Reflecting
        {
            return Err("the r = 0 boundary of an r–z mesh must be reflecting (the axis)".into());
        }
        let mut lvl = Self {
            geom,
            materials,
            boundaries,
            config,
            nextra,
            blocks,
            time: 0.0,
            cycle: 0,
            dt_last: 0.0,
            last_volume_change: 0.0,
            volume_change_at: (0.0, 0, [0; 3]),
            budget: BoundaryBudget::new(nm, D),
            dt_limit_counts: [0; 4],
            phase_seconds: PhaseTimes::default(),
            plan: Vec::new(),
            lin: Vec::new(),
            face_kinds: Vec::new(),
            no_inflow: Vec::new(),
            mirror_neg: mirror_masks(D, axisym, nextra),
            fill_bufs: Vec::new(),
            fill_items: Vec::new(),
            owners: KeyMap::default(),
            block_shape: shape,
            inflow_fn: None,
            far_field_fn: None,
            spare: Vec::new(),
        };
        lvl.build_plan()?;
        Ok(lvl)
    }

    /// The block holding cell `c` of level `level` and how it relates: the same level, one
    /// coarser, or one finer (then the block holds all 2^D children of `c`).
    fn locate(&self, level: u32, c: IntVect<D>) -> Option<(usize, i32)> {
        let bs = self.block_shape;
        let key = |l: u32, x: IntVect<D>| {
            (
                l,
                IntVect::new(std::array::from_fn(|d| x.0[d].div_euclid(bs.0[d]))),
            )
        };
        if let Some(&b) = self.owners.get(&key(level, c)) {
            return Some((b, 0));
        }
        if level > 0 {
            if let Some(&b) = self.owners.get(&key(level - 1, c.coarsen(2))) {
                return Some((b, -1));
            }
        }
        self.owners
            .get(&key(level + 1, c.refine(2)))
            .map(|&b| (b, 1))
    }

    /// Builds the ghost-exchange plan once per mesh (same-level copies, coarse-to-fine and
    /// fine-to-coarse transfers, boundary mappings) and the coarse–fine face flags.
    fn build_plan(&mut self) -> Result<(), String> {
        let bs = self.block_shape;
        let mut owners = KeyMap::with_capacity_and_hasher(self.blocks.len(), Default::default());
        for (i, b) in self.blocks.iter().enumerate() {
            let j = IntVect::new(std::array::from_fn(|d| b.interior.lo().0[d] / bs.0[d]));
            if owners.insert((b.level, j), i).is_some() {
                return Err(format!(
                    "block {:?} of level {} is given twice",
                    j.0, b.level
                ));
            }
        }
        self.owners = owners;
        let mut plan = Vec::with_capacity(self.blocks.len());
        let mut lin = Vec::new();
        let mut no_inflow_all = Vec::with_capacity(self.blocks.len());
        let mut need_all = Vec::with_capacity(self.blocks.len());
        let mut kinds_all = Vec::with_capacity(self.blocks.len());
        for b in &self.blocks {
            let level = b.level;
            let domain = self.geom.domain(level);
            let (lo, hi) = (domain.lo(), domain.hi());
            let mut entries = Vec::new();
            let mut no_inflow = Vec::new();
            let mut needs = Vec::new();
            for c in b.ghosted.cells() {
                if b.interior.contains(c) {
                    continue;
                }
                let local = b.index(c) as u32;
                let mut g = c;
                let mut flip = 0u8;
                let mut out_sides = 0u8;
                let mut inflow = None;
                for d in 0..D {
                    let (l, h) = (lo.0[d], hi.0[d]);
                    let side_bc = if g.0[d] < l {
                        Some((0u8, &self.boundaries.lo[d]))
                    } else if g.0[d] >= h {
                        Some((1u8, &self.boundaries.hi[d]))
                    } else {
                        None
                    };
                    if let Some((hi_side, bc)) = side_bc {
                        match bc {
                            Boundary::Reflecting => {
                                g.0[d] = if hi_side == 0 {
                                    2 * l - 1 - g.0[d]
                                } else {
                                    2 * h - 1 - g.0[d]
                                };
                                flip |= 1 << d;
                            }
                            Boundary::Outflow => {
                                g.0[d] = g.0[d].clamp(l, h - 1);
                                out_sides |= 1 << (d + D * hi_side as usize);
                            }
                            Boundary::Periodic => {
                                g.0[d] = l + (g.0[d] - l).rem_euclid(h - l);
                            }
                            Boundary::Inflow(_) | Boundary::Absorbing => {
                                inflow = Some(d as u8 * 2 + hi_side);
                                g.0[d] = g.0[d].clamp(l, h - 1);
                            }
                        }
                    }
                }
                let src = match inflow {
                    Some(side) => Source::Inflow { side },
                    None => {
                        let (ob, rel) = self.locate(level, g).ok_or_else(|| {
                            format!(
                                "ghost cell {:?} of a level-{level} block has no source: the \
                                 blocks are not 2:1 balanced",
                                c.0
                            )
                        })?;
                        let o = &self.blocks[ob];
                        match rel {
                            0 => Source::Cell {
                                b: ob as u32,
                                idx: o.index(g) as u32,
                                flip,
                                ratio: if g == c {
                                    1.0
                                } else {
                                    self.geom.cell_volume(level, c).abs()
                                        / self.geom.cell_volume(level, g).abs()
                                },
                            },
                            -1 => {
                                let gc = g.coarsen(2);
                                // The mirrored or wrapped cell's volume: the ghost itself may
                                // lie beyond the axis, where the geometry's volume is negative.
                                let ratio = self.geom.cell_volume(level, c).abs()
                                    / self.geom.cell_volume(level - 1, gc).abs();
                                let xc = centroid(&self.geom, level - 1, gc);
                                let xg = centroid(&self.geom, level, g);
                                let mut co = LinCoeffs {
                                    nbr: [[0; 2]; 3],
                                    h: [[1.0; 2]; 3],
                                    off: [0.0; 3],
                                };
                                for d in 0..D {
                                    for (k, s) in [(0usize, -1i64), (1, 1)] {
                                        let mut q = gc;
                                        q.0[d] += s;
                                        co.nbr[d][k] = o.index(q) as u32;
                                        let xq = centroid(&self.geom, level - 1, q);
                                        co.h[d][k] = (xq[d] - xc[d]).abs();
                                    }
                                    co.off[d] = xg[d] - xc[d];
                                }
                                lin.push(co);
                                Source::Coarse {
                                    b: ob as u32,
                                    idx: o.index(gc) as u32,
                                    flip,
                                    ratio,
                                    lin: (lin.len() - 1) as u32,
                                }
                            }
                            _ => {
                                let mut idx = [0u32; 8];
                                let kids =
                                    IndexBox::new(g.refine(2), g.refine(2) + IntVect::splat(2));
                                for (k, f) in kids.cells().enumerate() {
                                    idx[k] = o.index(f) as u32;
                                }
                                Source::Fine {
                                    b: ob as u32,
                                    idx,
                                    flip,
                                    ratio: if g == c {
                                        1.0
                                    } else {
                                        self.geom.cell_volume(level, c).abs()
                                            / self.geom.cell_volume(level, g).abs()
                                    },
                                }
                            }
                        }
                    }
                };
                entries.push((local, src));
                if out_sides != 0 {
                    no_inflow.push((local, out_sides));
                }
                // The d-sweep reads the ghosts along d and one transverse layer (the 3×3
                // neighbourhood of the interface reconstruction); bit 7: a full fill.
                let mut mask = 1u8 << 7;
                for d in 0..D {
                    let inside = (0..D).all(|e| {
                        e == d
                            || (c.0[e] >= b.interior.lo().0[e] - 1
                                && c.0[e] < b.interior.hi().0[e] + 1)
                    });
                    if inside {
                        mask |= 1 << d;
                    }
                }
                needs.push(mask);
            }
            plan.push(entries);
            need_all.push(needs);
            no_inflow_all.push(no_inflow);
            // Coarse–fine flags of each pencil's end faces, per direction.
            let mut per_dir = Vec::with_capacity(D);
            for d in 0..D {
                let mut flags = Vec::new();
                for start in pencil_starts(b, d) {
                    let mut f = 0u8;
                    for (bit, cell) in [
                        (1u8, {
                            let mut q = start;
                            q.0[d] = b.interior.lo().0[d] - 1;
                            q
                        }),
                        (2u8, {
                            let mut q = start;
                            q.0[d] = b.interior.hi().0[d];
                            q
                        }),
                    ] {
                        // Across a periodic side the neighbour is the wrapped cell.
                        let mut cell = cell;
                        if let Boundary::Periodic = self.boundaries.lo[d] {
                            let (l, h) = (lo.0[d], hi.0[d]);
                            cell.0[d] = l + (cell.0[d] - l).rem_euclid(h - l);
                        }
                        if domain.contains(cell) {
                            if let Some((_, rel)) = self.locate(level, cell) {
                                if rel != 0 {
                                    f |= bit;
                                }
                            }
                        }
                    }
                    flags.push(f);
                }
                per_dir.push(flags);
            }
            kinds_all.push(per_dir);
        }
        self.plan = plan;
        self.lin = lin;
        self.no_inflow = no_inflow_all;
        self.fill_items = need_all
            .iter()
            .zip(&self.plan)
            .map(|(needs, entries)| {
                fill_masks::<D>()
                    .map(|mask| fill_items(entries, needs, mask))
                    .collect()
            })
            .collect();
        self.face_kinds = kinds_all;
        Ok(())
    }

    /// Cells per block per axis.
    pub fn block_shape(&self) -> IntVect<D> {
        self.block_shape
    }

    /// The leaf blocks as (level, block index), in storage order.
    pub fn leaves(&self) -> Vec<(u32, IntVect<D>)> {
        let bs = self.block_shape;
        self.blocks
            .iter()
            .map(|b| {
                (
                    b.level,
                    IntVect::new(std::array::from_fn(|d| b.interior.lo().0[d] / bs.0[d])),
                )
            })
            .collect()
    }

    /// Replaces the mesh by the leaf blocks `leaves` (as in [`Level::with_leaves`]), carrying
    /// the state over conservatively. A block that was a leaf keeps its data; a block inside a
    /// coarser old leaf takes that leaf's intensive state, piecewise constant (every extensive
    /// quantity times the volume ratio of the cells, so volume fractions stay sharp and no new
    /// mixed cell appears); a block whose 2^D children were old leaves takes their sums
    /// (history fields mass-weighted). Per-material volume, mass, internal energy, momentum and
    /// the history fields are conserved to round-off (exactly in planar geometry, where the
    /// volume ratios are powers of two). A new block that is finer than an old leaf by more
    /// than one level is filled from that leaf in one step; one coarser than old leaves by
    /// more than one level is an error.
    pub fn regrid(&mut self, leaves: &[(u32, IntVect<D>)]) -> Result<(), String> {
        // The linear prolongation reads the old blocks' ghost layers.
        self.fill_ghosts();
        self.regrid_filled(leaves)
    }

    /// [`Level::regrid`] when the ghost cells are already filled (the adaptor fills them for
    /// its criteria just before).
    pub(super) fn regrid_filled(&mut self, leaves: &[(u32, IntVect<D>)]) -> Result<(), String> {
        // The regrid's own ghost fill counts as regrid time, not as ghost filling.
        let (t0, fill0) = (std::time::Instant::now(), self.phase_seconds.ghost_fill);
        let r = self.regrid_inner(leaves);
        self.phase_seconds.ghost_fill = fill0;
        self.phase_seconds.regrid += t0.elapsed().as_secs_f64();
        r
    }

    fn regrid_inner(&mut self, leaves: &[(u32, IntVect<D>)]) -> Result<(), String> {
        let nm = self.nmat();
        let nx = self.nextra;
        let bs = self.block_shape;
        let covered: f64 = leaves
            .iter()
            .map(|&(l, _)| 0.5f64.powi((l as i32) * D as i32))
            .sum();
        let base_blocks =
            self.geom.domain(0).num_cells() as f64 / bs.0.iter().product::<i64>() as f64;
        if (covered - base_blocks).abs() > 1e-9 * base_blocks {
            return Err(format!(
                "the leaves cover {covered} base blocks of the domain's {base_blocks}"
            ));
        }
        let background: Vec<bool> = self.materials.iter().map(|m| m.background).collect();
        let old = std::mem::take(&mut self.blocks);
        let old_owners = std::mem::take(&mut self.owners);
        let geom = &self.geom;
        let mut blocks = Vec::with_capacity(leaves.len());
        let mut taken: Vec<Option<BlockState<D>>> = old.into_iter().map(Some).collect();
        // Keys of new blocks that were leaves, to move their data rather than copy it.
        let mut moved = vec![None; leaves.len()];
        for (k, &(level, j)) in leaves.iter().enumerate() {
            if let Some(&ob) = old_owners.get(&(level, j)) {
                moved[k] = taken[ob].take();
            }
        }
        let source = |ob: usize, taken: &[Option<BlockState<D>>]| -> Result<usize, String> {
            if taken[ob].is_some() {
                Ok(ob)
            } else {
                Err("an old leaf is used both as itself and as a source".into())
            }
        };
        for (k, &(level, j)) in leaves.iter().enumerate() {
            if let Some(b) = moved[k].take() {
                blocks.push(b);
                continue;
            }
            let lo = IntVect::new(std::array::from_fn(|d| j.0[d] * bs.0[d]));
            let interior = IndexBox::new(lo, lo + bs);
            let ghosted = interior.grow(NG as i64);
            let n = ghosted.num_cells() as usize;
            let mut nb = BlockState {
                level,
                interior,
                ghosted,
                mom: vec![0.0; D * n],
                vol: vec![0.0; nm * n],
                mass: vec![0.0; nm * n],
                ie: vec![0.0; nm * n],
                extra: vec![0.0; nm * nx * n],
            };
            // A coarser old leaf covering the block?
            let mut parent = None;
            for up in 1..=level {
                let shift = 1i64 << up;
                let pj = IntVect::new(std::array::from_fn(|d| j.0[d].div_euclid(shift)));
                if let Some(&ob) = old_owners.get(&(level - up, pj)) {
                    parent = Some((source(ob, &taken)?, up));
                    break;
                }
            }
            if let Some((ob, up)) = parent {
                let Some(src) = taken[ob].as_ref() else {
                    return Err("regrid source missing".into());
                };
                let ratio_of = 1i64 << up;
                let ns = src.ncell();
                // One level up: a limited linear reconstruction inside pure-material coarse
                // cells; the rest (and deeper jumps) piecewise constant below.
                let mut done = vec![false; n];
                if up == 1 {
                    let pbox = IndexBox::new(
                        IntVect::new(std::array::from_fn(|d| lo.0[d].div_euclid(2))),
                        IntVect::new(std::array::from_fn(|d| (lo.0[d] + bs.0[d]).div_euclid(2))),
                    );
                    for cc in pbox.cells() {
                        prolong_linear_cell(geom, src, cc, &mut nb, nm, nx, &background, &mut done);
                    }
                }
                for c in interior.cells() {
                    if done[nb.index(c)] {
                        continue;
                    }
                    let cc = IntVect::new(std::array::from_fn(|d| c.0[d].div_euclid(ratio_of)));
                    let (i, si) = (nb.index(c), src.index(cc));
                    let ratio =
                        geom.cell_volume(level, c).abs() / geom.cell_volume(src.level, cc).abs();
                    for d in 0..D {
                        nb.mom[d * n + i] = src.mom[d * ns + si] * ratio;
                    }
                    for m in 0..nm {
                        nb.vol[m * n + i] = src.vol[m * ns + si] * ratio;
                        nb.mass[m * n + i] = src.mass[m * ns + si] * ratio;
                        nb.ie[m * n + i] = src.ie[m * ns + si] * ratio;
                    }
                    for q in 0..nm * nx {
                        nb.extra[q * n + i] = src.extra[q * ns + si];
                    }
                }
                blocks.push(nb);
                continue;
            }
            // Otherwise its children must have been leaves.
            let kids = IndexBox::new(j.refine(2), j.refine(2) + IntVect::splat(2));
            let mut found = Vec::with_capacity(1 << D);
            for kj in kids.cells() {
                match old_owners.get(&(level + 1, kj)) {
                    Some(&ob) => found.push(source(ob, &taken)?),
                    None => {
                        return Err(format!(
                            "block {:?} of level {level} is neither an old leaf, inside one, \
                             nor the parent of old leaves",
                            j.0
                        ))
                    }
                }
            }
            for c in interior.cells() {
                let i = nb.index(c);
                let fine = IndexBox::new(c.refine(2), c.refine(2) + IntVect::splat(2));
                // Masses first (the history fields are mass-weighted).
                let mut ke_children = 0.0;
                for f in fine.cells() {
                    let Some(src) = found
                        .iter()
                        .filter_map(|&ob| taken[ob].as_ref())
                        .find(|s| s.interior.contains(f))
                    else {
                        return Err("a child cell has no old leaf".into());
                    };
                    let (ns, si) = (src.ncell(), src.index(f));
                    let m_f: f64 = (0..nm).map(|m| src.mass[m * ns + si]).sum();
                    ke_children += kinetic(src, si, m_f);
                    for d in 0..D {
                        nb.mom[d * n + i] += src.mom[d * ns + si];
                    }
                    for m in 0..nm {
                        nb.vol[m * n + i] += src.vol[m * ns + si];
                        nb.mass[m * n + i] += src.mass[m * ns + si];
                        nb.ie[m * n + i] += src.ie[m * ns + si];
                        for x in 0..nx {
                            let q = m * nx + x;
                            nb.extra[q * n + i] += src.mass[m * ns + si] * src.extra[q * ns + si];
                        }
                    }
                }
                // The kinetic energy the summed momentum no longer holds (Σ½p²/m is convex)
                // stays as heat, as in the remap, so total energy is kept.
                let mass: f64 = (0..nm).map(|m| nb.mass[m * n + i]).sum();
                let heat = ke_children - kinetic(&nb, i, mass);
                let v = geom.cell_volume(level, c).abs();
                deposit_heat(
                    &mut nb,
                    &self.materials,
                    self.config.sweep.passive_fraction * v,
                    i,
                    heat,
                );
                for m in 0..nm {
                    let mt = nb.mass[m * n + i];
                    for x in 0..nx {
                        let q = m * nx + x;
                        nb.extra[q * n + i] = if mt > 0.0 {
                            nb.extra[q * n + i] / mt
                        } else {
                            0.0
                        };
                    }
                }
            }
            blocks.push(nb);
        }
        self.blocks = blocks;
        self.spare.clear();
        self.build_plan()?;
        self.fill_ghosts();
        Ok(())
    }

    /// Number of materials.
    pub fn nmat(&self) -> usize {
        self.materials.len()
    }

    /// Installs a position- and time-dependent state for the [`Boundary::Inflow`] sides
    /// (replacing their fixed states): ghost cells beyond an inflow side take the state the
    /// function gives at their centre and at the time of the sweep.
    pub fn set_inflow_function(&mut self, f: InflowFunction<D>) {
        self.inflow_fn = Some(f);
    }

    /// Installs the medium beyond the [`Boundary::Absorbing`] sides: ghost cells beyond such a
    /// side take the state the function gives at their centre (and the time of the sweep).
    /// Without one, they hold nothing (a void), which no deck produces.
    pub fn set_far_field_function(&mut self, f: InflowFunction<D>) {
        self.far_field_fn = Some(f);
    }

    /// Fills every ghost cell of every block from the plan (inflow ghosts at the current
    /// time; within a cycle, the start of the step, which the Lagrangian step then evolves).
    pub fn fill_ghosts(&mut self) {
        self.fill_ghosts_masked(u8::MAX);
    }

    /// Fills the ghost cells a sweep along `d` reads: the layers along `d` and one transverse
    /// layer (the corners beyond it are not read).
    fn fill_ghosts_for(&mut self, d: usize) {
        self.fill_ghosts_masked(1 << d);
    }

    fn fill_ghosts_masked(&mut self, mask: u8) {
        // Level by level from the coarsest: a fine block's coarse–fine ghosts read the coarse
        // block's ghost layer (for the slopes), which the previous pass filled.
        let t0 = std::time::Instant::now();
        let finest = self.blocks.iter().map(|b| b.level).max().unwrap_or(0);
        for level in 0..=finest {
            self.fill_ghosts_of(level, mask);
        }
        self.phase_seconds.ghost_fill += t0.elapsed().as_secs_f64();
    }

    /// Fills the ghost cells of the blocks of one level whose entries match `mask`.
    fn fill_ghosts_of(&mut self, level: u32, mask: u8) {
        let t = self.time;
        let nm = self.nmat();
        let nx = self.nextra;
        let ncomp = D + 3 * nm + nm * nx;
        let blocks = &self.blocks;
        let geom = &self.geom;
        let bcs = &self.boundaries;
        let inflow_fn = &self.inflow_fn;
        let far_field_fn = &self.far_field_fn;
        let lin = &self.lin;
        let mirror_neg = &self.mirror_neg;
        let slot = fill_slot::<D>(mask);
        let items = &self.fill_items;
        // One buffer per block, kept between fills (no allocation per fill). Gathered from
        // the sources first and scattered into the ghosts after, so that no block is read
        // while it is written.
        let mut values = std::mem::take(&mut self.fill_bufs);
        values.resize_with(self.blocks.len(), Vec::new);
        values
            .par_iter_mut()
            .zip(self.plan.par_iter())
            .enumerate()
            .for_each(|(bi, (buf, entries))| {
                buf.clear();
                let dst = &blocks[bi];
                if dst.level != level {
                    return;
                }
                buf.reserve(entries.len() * ncomp);
                for item in &items[bi][slot] {
                    let (local, src) = match *item {
                        FillItem::Run { b, src, len, .. } => {
                            let s = &blocks[b as usize];
                            let n = s.ncell();
                            let (i, len) = (src as usize, len as usize);
                            for d in 0..D {
                                push_run(buf, &s.mom[d * n + i..][..len]);
                            }
                            for m in 0..nm {
                                push_run(buf, &s.vol[m * n + i..][..len]);
                                push_run(buf, &s.mass[m * n + i..][..len]);
                                push_run(buf, &s.ie[m * n + i..][..len]);
                            }
                            for q in 0..nm * nx {
                                push_run(buf, &s.extra[q * n + i..][..len]);
                            }
                            continue;
                        }
                        FillItem::One(k) => entries[k as usize],
                    };
                    match src {
                        Source::Cell {
                            b,
                            idx,
                            flip,
                            ratio,
                        } => {
                            let (s, i) = (&blocks[b as usize], idx as usize);
                            push_scaled(buf, s, i, nm, nx, flip, ratio, mirror_neg[flip as usize]);
                        }
                        Source::Coarse {
                            b,
                            idx,
                            flip,
                            ratio,
                            lin: li,
                        } => {
                            let (s, i) = (&blocks[b as usize], idx as usize);
                            if let Some(m) = pure_stencil(s, i, &lin[li as usize], nm) {
                                push_linear::<D>(
                                    buf,
                                    s,
                                    i,
                                    &lin[li as usize],
                                    m,
                                    nm,
                                    nx,
                                    flip,
                                    ratio,
                                    mirror_neg[flip as usize],
                                );
                                continue;
                            }
                            push_scaled(buf, s, i, nm, nx, flip, ratio, mirror_neg[flip as usize]);
                        }
                        Source::Fine {
                            b,
                            idx,
                            flip,
                            ratio,
                        } => {
                            let s = &blocks[b as usize];
                            let n = s.ncell();
                            let kids = &idx[..1 << D];
                            for d in 0..D {
                                let v: f64 = kids.iter().map(|&k| s.mom[d * n + k as usize]).sum();
                                let v = v * ratio;
                                buf.push(if flip & (1 << d) != 0 { -v } else { v });
                            }
                            for m in 0..nm {
                                let sum = |a: &[f64]| -> f64 {
                                    kids.iter().map(|&k| a[m * n + k as usize]).sum::<f64>() * ratio
                                };
                                buf.push(sum(&s.vol));
                                buf.push(sum(&s.mass));
                                buf.push(sum(&s.ie));
                            }
                            // History fields are per unit mass: mass-weighted means.
                            for m in 0..nm {
                                let mt: f64 =
                                    kids.iter().map(|&k| s.mass[m * n + k as usize]).sum();
                                for x in 0..nx {
                                    let q = m * nx + x;
                                    let v = if mt > 0.0 {
                                        kids.iter()
                                            .map(|&k| {
                                                s.mass[m * n + k as usize]
                                                    * s.extra[q * n + k as usize]
                                            })
                                            .sum::<f64>()
                                            / mt
                                    } else {
                                        kids.iter()
                                            .map(|&k| s.extra[q * n + k as usize])
                                            .sum::<f64>()
                                            / kids.len() as f64
                                    };
                                    buf.push(signed(v, mirror_neg[flip as usize], x));
                                }
                            }
                        }
                        Source::Inflow { side } => {
                            let d = (side / 2) as usize;
                            let bc = if side % 2 == 0 {
                                &bcs.lo[d]
                            } else {
                                &bcs.hi[d]
                            };
                            let c = dst
                                .ghosted
                                .cell_at(local as usize)
                                .unwrap_or(dst.ghosted.lo());
                            let v = geom.cell_volume(dst.level, c).abs();
                            let mut push = |st: &InflowState| {
                                let mass = st.density * v;
                                for d in 0..D {
                                    buf.push(mass * st.velocity[d]);
                                }
                                for m in 0..nm {
                                    let here = m == st.material;
                                    buf.push(if here { v } else { 0.0 });
                                    buf.push(if here { mass } else { 0.0 });
                                    buf.push(if here { mass * st.energy } else { 0.0 });
                                }
                                buf.extend(std::iter::repeat_n(0.0, nm * nx));
                            };
                            let state_fn = match bc {
                                Boundary::Absorbing => far_field_fn.as_ref(),
                                Boundary::Inflow(_) => inflow_fn.as_ref(),
                                _ => None,
                            };
                            match (state_fn, bc) {
                                (Some(f), _) => push(&(f.0)(
                                    d,
                                    side % 2 == 1,
                                    geom.cell_center(dst.level, c),
                                    t,
                                )),
                                (None, Boundary::Inflow(st)) => push(st),
                                // The plan maps only inflow and absorbing sides here; an
                                // absorbing side without its far field holds a void.
                                _ => buf.extend(std::iter::repeat_n(0.0, ncomp)),
                            }
                        }
                    }
                }
            });
        self.blocks
            .par_iter_mut()
            .zip(self.plan.par_iter())
            .zip(values.par_iter())
            .zip(self.no_inflow.par_iter())
            .zip(self.fill_items.par_iter())
            .filter(|((((blk, _), _), _), _)| blk.level == level)
            .for_each(|((((blk, entries), buf), outs), items)| {
                let n = blk.ncell();
                let mut e = 0;
                for item in &items[slot] {
                    let local = match *item {
                        FillItem::Run { dst, len, .. } => {
                            let (i, len) = (dst as usize, len as usize);
                            let mut put = |a: &mut [f64], f: usize| {
                                copy_run(&mut a[f * n + i..][..len], &buf[e..e + len]);
                                e += len;
                            };
                            for d in 0..D {
                                put(&mut blk.mom, d);
                            }
                            for m in 0..nm {
                                put(&mut blk.vol, m);
                                put(&mut blk.mass, m);
                                put(&mut blk.ie, m);
                            }
                            for q in 0..nm * nx {
                                put(&mut blk.extra, q);
                            }
                            continue;
                        }
                        FillItem::One(k) => entries[k as usize].0,
                    };
                    let i = local as usize;
                    let v = &buf[e..e + ncomp];
                    e += ncomp;
                    for d in 0..D {
                        blk.mom[d * n + i] = v[d];
                    }
                    for m in 0..nm {
                        blk.vol[m * n + i] = v[D + 3 * m];
                        blk.mass[m * n + i] = v[D + 3 * m + 1];
                        blk.ie[m * n + i] = v[D + 3 * m + 2];
                    }
                    for q in 0..nm * nx {
                        blk.extra[q * n + i] = v[D + 3 * nm + q];
                    }
                }
                for &(local, sides) in outs {
                    let i = local as usize;
                    for d in 0..D {
                        let p = &mut blk.mom[d * n + i];
                        if sides & (1 << d) != 0 {
                            *p = p.min(0.0);
                        }
                        if sides & (1 << (D + d)) != 0 {
                            *p = p.max(0.0);
                        }
                    }
                }
            });
        self.fill_bufs = values;
    }

    /// Paints a region: in each interior cell, the fraction `frac(lo, hi)` of the cell (by
    /// volume) becomes `material` at density `rho` (kg/m³), specific internal energy `e`
    /// (J/kg) and velocity `vel` (m/s); what was there keeps the rest, scaled. Regions painted
    /// later lie on top.
    pub fn paint(
        &mut self,
        material: usize,
        rho: f64,
        e: f64,
        vel: [f64; 3],
        frac: &(dyn Fn([f64; 3], [f64; 3]) -> f64 + Sync),
    ) {
        let nm = self.nmat();
        let geom = &self.geom;
        self.blocks.par_iter_mut().for_each(|b| {
            let n = b.ncell();
            let dx = geom.cell_size(b.level);
            for c in b.interior.cells() {
                let i = b.index(c);
                let ctr = geom.cell_center(b.level, c);
                let mut lo = [0.0; 3];
                let mut hi = [0.0; 3];
                for d in 0..D {
                    lo[d] = ctr[d] - 0.5 * dx[d];
                    hi[d] = ctr[d] + 0.5 * dx[d];
                }
                let f = frac(lo, hi).clamp(0.0, 1.0);
                if f <= 0.0 {
                    continue;
                }
                let v = geom.cell_volume(b.level, c);
                let keep = 1.0 - f;
                for d in 0..D {
                    b.mom[d * n + i] *= keep;
                }
                for m in 0..nm {
                    let k = m * n + i;
                    b.vol[k] *= keep;
                    b.mass[k] *= keep;
                    b.ie[k] *= keep;
                }
                let k = material * n + i;
                let mass = rho * f * v;
                b.vol[k] += f * v;
                b.mass[k] += mass;
                b.ie[k] += mass * e;
                for d in 0..D {
                    b.mom[d * n + i] += mass * vel[d];
                }
            }
        });
    }

    /// Totals over the interior: per-material mass (kg) and internal energy (J), momentum
    /// (kg m/s), kinetic energy (J). Summed block by block in block order (deterministic).
    pub fn totals(&self) -> Totals {
        let nm = self.nmat();
        let parts: Vec<Totals> = self
            .blocks
            .par_iter()
            .map(|b| {
                let n = b.ncell();
                let mut t = Totals::new(nm, D);
                for c in b.interior.cells() {
                    let i = b.index(c);
                    let mut mass = 0.0;
                    for m in 0..nm {
                        t.mass[m] += b.mass[m * n + i];
                        t.internal[m] += b.ie[m * n + i];
                        t.volume[m] += b.vol[m * n + i];
                        mass += b.mass[m * n + i];
                    }
                    for d in 0..D {
                        let p = b.mom[d * n + i];
                        t.momentum[d] += p;
                        if mass > 0.0 {
                            t.kinetic += 0.5 * p * p / mass;
                        }
                    }
                }
                t
            })
            .collect();
        let mut total = Totals::new(nm, D);
        for p in &parts {
            total.add(p);
        }
        total
    }

    /// Mixture state of cell `i` of block `b`: density (kg/m³), velocity per axis (m/s) and
    /// pressure (Pa, volume-weighted over the materials holding more than 1e-6 of the cell).
    pub fn mixture(&self, b: &BlockState<D>, i: usize) -> (f64, [f64; D], f64) {
        let n = b.ncell();
        let (mut m, mut v, mut pv, mut vv) = (0.0, 0.0, 0.0, 0.0);
        for k in 0..self.nmat() {
            m += b.mass[k * n + i];
            v += b.vol[k * n + i];
        }
        for k in 0..self.nmat() {
            let j = k * n + i;
            if b.vol[j] > 1e-6 * v && b.mass[j] > 0.0 {
                let p = self.materials[k]
                    .eos
                    .pressure(b.mass[j] / b.vol[j], b.ie[j] / b.mass[j]);
                pv += p * b.vol[j];
                vv += b.vol[j];
            }
        }
        let u = std::array::from_fn(|d| if m > 0.0 { b.mom[d * n + i] / m } else { 0.0 });
        (m / v.max(1e-300), u, if vv > 0.0 { pv / vv } else { 0.0 })
    }

    /// Relative closure errors between the totals `initial` taken earlier and `now` (the
    /// current [`Level::totals`]): the largest over materials of |mass now + mass out − initial|
    /// / initial, and the same for total energy, with what the boundary budget counted leaving.
    pub fn closure_errors(&self, initial: &Totals, now: &Totals) -> (f64, f64) {
        let b = &self.budget;
        let mut dm = 0.0f64;
        for m in 0..initial.mass.len() {
            if initial.mass[m] > 0.0 {
                dm = dm.max((now.mass[m] + b.mass[m] - initial.mass[m]).abs() / initial.mass[m]);
            }
        }
        let e0 = initial.energy();
        let de = (now.energy() + b.energy() - b.fill_energy - e0).abs() / e0.abs().max(1e-300);
        (dm, de)
    }

    /// The stable time step for the next cycle and the limit that set it.
    pub fn next_dt(&self, t_end: f64) -> (f64, DtLimit) {
        let geom = &self.geom;
        let mats = &self.materials;
        let passive = self.config.sweep.passive_fraction;
        let rates: Vec<f64> = self
            .blocks
            .par_iter()
            .map(|b| {
                let n = b.ncell();
                let dx = geom.cell_size(b.level);
                let mut rate = 0.0f64; // max (|u| + c)/Δx over cells and directions
                for c in b.interior.cells() {
                    let i = b.index(c);
                    let (mass, c_s) = signal_speed(mats, b, i, passive);
                    if mass <= 0.0 {
                        continue;
                    }
                    for d in 0..D {
                        let u = (b.mom[d * n + i] / mass).abs();
                        rate = rate.max((u + c_s) / dx[d]);
                    }
                }
                rate
            })
            .collect();
        let rate = rates.iter().copied().fold(0.0f64, f64::max);
        let mut dt = if rate > 0.0 {
            self.config.cfl / rate
        } else {
            f64::INFINITY
        };
        let mut why = DtLimit::Cfl;
        if self.dt_last == 0.0 {
            dt *= self.config.dt_start_fraction;
        } else {
            if self.last_volume_change > 0.0 {
                let dv = self.dt_last * self.config.max_volume_change / self.last_volume_change;
                if dv < dt {
                    dt = dv;
                    why = DtLimit::VolumeChange;
                }
            }
            let g = self.dt_last * self.config.dt_growth;
            if g < dt {
                dt = g;
                why = DtLimit::Growth;
            }
        }
        let left = t_end - self.time;
        if left <= dt * (1.0 + 1e-12) {
            dt = left;
            why = DtLimit::EndTime;
        }
        (dt, why)
    }

    /// Where the time step is set, for a diagnosis when it collapses: the cell of the largest
    /// CFL rate (|u| + c)/Δx over the level (block, global cell, rate, and each material's
    /// volume fraction, density, specific internal energy and pressure), and the last cycle's
    /// largest relative Lagrangian volume change. Scans every cell: for failures, not steps.
    pub fn time_step_report(&self) -> (usize, Vec<i64>, String) {
        let nm = self.nmat();
        let passive = self.config.sweep.passive_fraction;
        let mut best = (0.0f64, 0usize, Vec::new(), String::new());
        for (bi, b) in self.blocks.iter().enumerate() {
            let n = b.ncell();
            let dx = self.geom.cell_size(b.level);
            for c in b.interior.cells() {
                let i = b.index(c);
                let vol: f64 = (0..nm).map(|m| b.vol[m * n + i]).sum();
                let (mass, cs) = signal_speed(&self.materials, b, i, passive);
                if mass <= 0.0 || vol <= 0.0 {
                    continue;
                }
                for d in 0..D {
                    let u = b.mom[d * n + i] / mass;
                    let rate = (u.abs() + cs) / dx[d];
                    if rate > best.0 {
                        let text = format!(
                            "(|u| + c)/dx = {rate:.3e} 1/s along axis {d} (u = {u:.4e} m/s, c = {cs:.4e} m/s, dx = {:.4e} m, level {}){}",
                            dx[d],
                            b.level,
                            self.cell_materials_text(b, i)
                        );
                        best = (rate, bi, c.0.to_vec(), text);
                    }
                }
            }
        }
        let mut text = format!(
            "{}; last cycle's largest relative volume change {:.3e}",
            best.3, self.last_volume_change
        );
        // Where that change was, when this level saw it (a step limited by the volume change,
        // not the CFL, is set there).
        let (dv, level, cell) = &self.volume_change_at;
        if *dv > 0.0 {
            let c = IntVect(std::array::from_fn(|d| cell[d]));
            let found = self
                .blocks
                .iter()
                .enumerate()
                .find(|(_, b)| b.level as usize == *level && b.interior.contains(c));
            if let Some((bi, b)) = found {
                let i = b.index(c);
                let mass: f64 = (0..nm).map(|m| b.mass[m * b.ncell() + i]).sum();
                let u: Vec<String> = (0..D)
                    .map(|d| format!("{:.4e}", b.mom[d * b.ncell() + i] / mass.max(1e-300)))
                    .collect();
                text.push_str(&format!(
                    ", in block {bi}, cell {:?} (level {}, velocity [{}] m/s){}",
                    &cell[..D],
                    b.level,
                    u.join(", "),
                    self.cell_materials_text(b, i)
                ));
            }
        }
        (best.1, best.2, text)
    }

    /// "; `name`: fraction …, density …, energy …, pressure …" for each material in cell `i`
    /// of `b` (volume fractions of the cell's material volume).
    fn cell_materials_text(&self, b: &BlockState<D>, i: usize) -> String {
        let (nm, n) = (self.nmat(), b.ncell());
        let vol: f64 = (0..nm).map(|m| b.vol[m * n + i]).sum();
        let mut text = String::new();
        for (m, mat) in self.materials.iter().enumerate().take(nm) {
            let k = m * n + i;
            if b.vol[k] > 0.0 && b.mass[k] > 0.0 {
                let (rho, e) = (b.mass[k] / b.vol[k], b.ie[k] / b.mass[k]);
                let p = mat.eos.evaluate(rho, e).p;
                text.push_str(&format!(
                    "; `{}`: fraction {:.3e}, density {rho:.4e} kg/m^3, energy {e:.4e} J/kg, pressure {p:.4e} Pa",
                    mat.name,
                    b.vol[k] / vol
                ));
            }
        }
        text
    }

    /// Takes one cycle with the step chosen by [`Level::next_dt`] toward `t_end` (s), counting
    /// which limit set it; returns the step taken.
    pub fn advance(&mut self, t_end: f64) -> Result<f64, StepError> {
        let (dt, why) = self.next_dt(t_end);
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(StepError {
                cycle: self.cycle,
                time: self.time,
                block: 0,
                cell: vec![],
                detail: format!("time step collapsed to {dt:e} s"),
            });
        }
        self.dt_limit_counts[why as usize] += 1;
        self.step(dt)?;
        Ok(dt)
    }

    /// Advances one cycle of step `dt` (s): one Lagrange + remap sweep per direction, in
    /// alternating order (or, with [`HydroConfig::symmetric_split`], the average of both
    /// orders).
    pub fn step(&mut self, dt: f64) -> Result<(), StepError> {
        self.volume_change_at = (0.0, 0, [0; 3]);
        let max_dv = if self.config.symmetric_split && D > 1 {
            self.step_symmetric(dt)?
        } else {
            let mut order = [0usize; D];
            for (k, o) in order.iter_mut().enumerate() {
                *o = if self.cycle % 2 == 0 { k } else { D - 1 - k };
            }
            let mut budget = std::mem::take(&mut self.budget);
            let r = self.sweeps(&order, dt, &mut budget);
            self.budget = budget;
            r?
        };
        // No ghost fill here: every sweep fills first, and so do the regrid and the tagging
        // (a third fill per cycle cost a tenth of the cycle).
        self.time += dt;
        self.cycle += 1;
        self.dt_last = dt;
        self.last_volume_change = max_dv;
        Ok(())
    }

    /// One sweep per direction of `order`, each after a ghost fill, adding the boundary fluxes
    /// to `budget`; returns the largest relative volume change.
    fn sweeps(
        &mut self,
        order: &[usize],
        dt: f64,
        budget: &mut BoundaryBudget,
    ) -> Result<f64, StepError> {
        let mut max_dv = 0.0f64;
        for &d in order {
            let _span = tracing::trace_span!("sweep", dir = d).entered();
            self.fill_ghosts_for(d);
            max_dv = max_dv.max(self.sweep_dir(d, dt, budget)?);
        }
        Ok(max_dv)
    }

    /// The cycle as the average of the forward and reverse sweep orders from the same start
    /// state. Averaging the extensive per-cell states (volume, mass and internal energy per
    /// material, momentum) and the boundary budgets keeps every conservation law; the kinetic
    /// energy the averaged momentum no longer holds (Σ½p²/m is convex) is returned to the
    /// materials as heat by mass, as the remap does, so total energy is kept per cell. Each
    /// average is `0.5 * (a + b)`, which is unchanged when the two orders swap roles: with
    /// the x-sweep of a state equal to the transposed y-sweep of the transposed state, a
    /// state symmetric under x ↔ y stays bitwise symmetric.
    fn step_symmetric(&mut self, dt: f64) -> Result<f64, StepError> {
        let nm = self.nmat();
        let nx = self.nextra;
        if self.spare.len() != self.blocks.len() {
            self.spare = self.blocks.clone();
        } else {
            for (s, b) in self.spare.iter_mut().zip(&self.blocks) {
                copy_state(s, b);
            }
        }
        let mut forward = [0usize; D];
        let mut reverse = [0usize; D];
        for k in 0..D {
            forward[k] = k;
            reverse[k] = D - 1 - k;
        }
        let mut bud_a = BoundaryBudget::new(nm, D);
        let fresh = |pl: &Option<PlaneBudget>| {
            pl.clone().map(|mut pl| {
                pl.out = SideBudget {
                    mass: vec![0.0; nm],
                    momentum: vec![0.0; D],
                };
                pl
            })
        };
        bud_a.above = fresh(&self.budget.above);
        bud_a.crossing = fresh(&self.budget.crossing);
        let mut bud_b = bud_a.clone();
        let dv_a = self.sweeps(&forward, dt, &mut bud_a)?;
        // blocks: start state again; spare: the forward result.
        std::mem::swap(&mut self.blocks, &mut self.spare);
        let dv_b = self.sweeps(&reverse, dt, &mut bud_b)?;
        self.blocks
            .par_iter_mut()
            .zip(self.spare.par_iter())
            .for_each(|(b, a)| average_states(b, a, nm, nx));
        let half = |x: f64, y: f64| 0.5 * (x + y);
        let g = &mut self.budget;
        for m in 0..nm {
            g.mass[m] += half(bud_a.mass[m], bud_b.mass[m]);
            g.internal[m] += half(bud_a.internal[m], bud_b.internal[m]);
        }
        g.kinetic += half(bud_a.kinetic, bud_b.kinetic);
        g.work += half(bud_a.work, bud_b.work);
        g.fill_energy += half(bud_a.fill_energy, bud_b.fill_energy);
        g.plastic_work += half(bud_a.plastic_work, bud_b.plastic_work);
        for d in 0..D {
            g.fill_momentum[d] += half(bud_a.fill_momentum[d], bud_b.fill_momentum[d]);
        }
        for d in 0..D {
            g.momentum[d] += half(bud_a.momentum[d], bud_b.momentum[d]);
        }
        let merge = |g: &mut SideBudget, a: &SideBudget, b: &SideBudget| {
            for (x, (y, z)) in g.mass.iter_mut().zip(a.mass.iter().zip(&b.mass)) {
                *x += half(*y, *z);
            }
            for (x, (y, z)) in g
                .momentum
                .iter_mut()
                .zip(a.momentum.iter().zip(&b.momentum))
            {
                *x += half(*y, *z);
            }
        };
        for (s, (a, b)) in g.sides.iter_mut().zip(bud_a.sides.iter().zip(&bud_b.sides)) {
            merge(s, a, b);
        }
        if let (Some(pl), Some(a), Some(b)) = (g.above.as_mut(), &bud_a.above, &bud_b.above) {
            merge(&mut pl.out, &a.out, &b.out);
        }
        if let (Some(pl), Some(a), Some(b)) =
            (g.crossing.as_mut(), &bud_a.crossing, &bud_b.crossing)
        {
            merge(&mut pl.out, &a.out, &b.out);
        }
        Ok(dv_a.max(dv_b))
    }

    fn sweep_dir(
        &mut self,
        d: usize,
        dt: f64,
        budget: &mut BoundaryBudget,
    ) -> Result<f64, StepError> {
        let t_sweep = std::time::Instant::now();
        let nm = self.nmat();
        let nx = self.nextra;
        let geom = &self.geom;
        let radial_sys = geom.coord() == CoordSys::Axisymmetric;
        let mats: Vec<SweepMaterial> = self
            .materials
            .iter()
            .map(|m| SweepMaterial {
                eos: m.eos.as_ref(),
                shock_slope: m.shock_slope,
                p_min: m.p_min,
                background: m.background,
                // The fill is kept at least at its initial temperature (decision note 0010).
                e_floor: if m.background {
                    m.eos.reference_energy()
                } else {
                    f64::NEG_INFINITY
                },
                strength: m.strength.as_deref(),
                tensile_strength: m.strength.as_ref().map_or(0.0, |s| s.tensile_strength()),
            })
            .collect();
        let stress = self
            .materials
            .iter()
            .any(|m| m.strength.is_some())
            .then(|| StressLayout::new(D, radial_sys));
        let params = self.config.sweep;
        let (cycle, time) = (self.cycle, self.time);
        let face_kinds = &self.face_kinds;
        let bcs = &self.boundaries;
        let crossing_plane = budget.crossing.as_ref().map(|c| (c.axis, c.height));
        let results: Vec<Result<BlockSweep<D>, StepError>> = self
            .blocks
            .par_iter_mut()
            .enumerate()
            .map_init(
                || {
                    let mut p = Pencil::new(nm, D - 1, nx);
                    p.dims = D;
                    p.dir = d;
                    p.stress = stress;
                    (p, Vec::new())
                },
                |(pc, vol0), (bi, b)| {
                    // The interface stencils read the volumes as they were before this sweep:
                    // pencils scatter as they go, and neighbouring blocks must see the same data.
                    vol0.clear();
                    vol0.extend_from_slice(&b.vol);
                    let domain = geom.domain(b.level);
                    let dx = geom.cell_size(b.level);
                    let n_along = b.ghosted.shape().0[d] as usize;
                    // Storage distance between neighbours along d (x fastest).
                    let stride = (0..d)
                        .map(|e| b.ghosted.shape().0[e] as usize)
                        .product::<usize>();
                    pc.resize(n_along);
                    let ncell = b.ncell();
                    let mut mass_buf = [0.0f64; MAX_MATERIALS];
                    let mass_buf = &mut mass_buf[..nm];
                    let mut out = BlockSweep {
                        max_dv: 0.0,
                        max_dv_cell: [0; 3],
                        fill: FillTally::new(D),
                        boundary: Vec::new(),
                        plastic_work: 0.0,
                        crossing: (vec![0.0; nm], 0.0),
                        coarse_fine: Vec::new(),
                    };
                    // The face of this level nearest the crossing plane, when this sweep is
                    // along its axis: counted by the block whose interior holds the cell above.
                    let plane_face = crossing_plane.and_then(|(axis, h)| {
                        (axis == d).then(|| {
                            ((h - geom.lo()[d]) / dx[d]).round() as i64 - b.interior.lo().0[d]
                        })
                    });
                    let lo_bnd = b.interior.lo().0[d] == domain.lo().0[d];
                    let hi_bnd = b.interior.hi().0[d] == domain.hi().0[d];
                    pc.wall = [
                        lo_bnd && matches!(bcs.lo[d], Boundary::Reflecting),
                        hi_bnd && matches!(bcs.hi[d], Boundary::Reflecting),
                    ];
                    let kinds = &face_kinds[bi][d];
                    for (p_i, start) in pencil_starts(b, d).enumerate() {
                        let ctr = geom.cell_center(b.level, start);
                        // Geometry of the pencil.
                        pc.radial = radial_sys && d == 0;
                        let mut cross = 1.0;
                        let mut depth = 1.0;
                        for e in 0..D {
                            if e == d {
                                continue;
                            }
                            depth = dx[e];
                            cross *= if radial_sys && e == 0 {
                                ctr[0].abs() * dx[0]
                            } else {
                                dx[e]
                            };
                        }
                        pc.cross = cross;
                        pc.depth = depth;
                        let x0 = geom.lo()[d] + (start.0[d] as f64) * dx[d];
                        for k in 0..=n_along {
                            pc.xf[k] = x0 + k as f64 * dx[d];
                        }
                        // Gather. Cell i of the pencil is storage index li0 + i × stride.
                        let li0 = b.index(start);
                        for i in 0..n_along {
                            let li = li0 + i * stride;
                            pc.mom_n[i] = b.mom[d * ncell + li];
                            let mut t = 0;
                            for e in 0..D {
                                if e != d {
                                    pc.mom_t[t * n_along + i] = b.mom[e * ncell + li];
                                    t += 1;
                                }
                            }
                            for m in 0..nm {
                                pc.vol[m * n_along + i] = b.vol[m * ncell + li];
                                pc.mass[m * n_along + i] = b.mass[m * ncell + li];
                                pc.ie[m * n_along + i] = b.ie[m * ncell + li];
                                for x in 0..nx {
                                    pc.extra[(m * nx + x) * n_along + i] =
                                        b.extra[(m * nx + x) * ncell + li];
                                }
                            }
                        }
                        gather_fraction_blocks(b, vol0, pc, start, d, nm);
                        let st = sweep(pc, &mats, &params, dt).map_err(|e| {
                            let (cell_i, detail) = match &e {
                                SweepError::Tangled { cell, .. } => (*cell, e.to_string()),
                                SweepError::BadState { cell, material, .. } => (
                                    *cell,
                                    format!("material `{}`: {e}", material_name(&mats, *material)),
                                ),
                            };
                            let mut cc = start;
                            cc.0[d] = start.0[d] + cell_i as i64;
                            StepError {
                                cycle,
                                time,
                                block: bi,
                                cell: cc.0.to_vec(),
                                detail,
                            }
                        })?;
                        if st.max_volume_change > out.max_dv {
                            out.max_dv = st.max_volume_change;
                            out.max_dv_cell[..D].copy_from_slice(&start.0);
                            out.max_dv_cell[d] += st.max_volume_change_cell as i64;
                        }
                        out.fill.energy += st.floor_energy - st.cap_energy;
                        out.plastic_work += st.plastic_work;
                        let mut t = 0;
                        for e in 0..D {
                            let j = if e == d {
                                0
                            } else {
                                t += 1;
                                t
                            };
                            out.fill.momentum[e] -= st.cap_momentum[j];
                        }
                        if let Some(kf) = plane_face {
                            let k = kf + NG as i64;
                            if kf >= 0 && kf < b.interior.shape().0[d] {
                                let k = k as usize;
                                let mom = pc.advected_through(k, mass_buf);
                                let up: f64 = (0..nm)
                                    .filter(|&m| !mats[m].background)
                                    .map(|m| mass_buf[m])
                                    .sum();
                                let all: f64 = mass_buf.iter().sum();
                                if up > 0.0 && all > 0.0 {
                                    for m in 0..nm {
                                        out.crossing.0[m] += mass_buf[m];
                                    }
                                    out.crossing.1 += mom * up / all;
                                }
                            }
                        }
                        let mut face = [0.0; 3];
                        face[..D].copy_from_slice(&ctr[..D]);
                        if lo_bnd {
                            face[d] = pc.xf[NG];
                            out.boundary.push((false, face, pc.face_flux(NG, dt)));
                        }
                        if hi_bnd {
                            face[d] = pc.xf[n_along - NG];
                            out.boundary
                                .push((true, face, pc.face_flux(n_along - NG, dt)));
                        }
                        // Fluxes through coarse–fine faces, keyed by the face (the cell on its
                        // high side) and whether this block lies on the face's high side.
                        // A face on a periodic side is keyed by its image on the low side.
                        let flags = kinds.get(p_i).copied().unwrap_or(0);
                        if flags & 1 != 0 {
                            let mut f = start;
                            f.0[d] = b.interior.lo().0[d];
                            out.coarse_fine.push((f, f, true, pc.face_flux(NG, dt)));
                        }
                        if flags & 2 != 0 {
                            let mut f = start;
                            f.0[d] = b.interior.hi().0[d];
                            let mut cell = f;
                            cell.0[d] -= 1;
                            if f.0[d] == domain.hi().0[d] {
                                f.0[d] = domain.lo().0[d];
                            }
                            let flux = pc.face_flux(n_along - NG, dt);
                            out.coarse_fine.push((f, cell, false, flux));
                        }
                        // Scatter the interior.
                        for i in NG..n_along - NG {
                            let li = li0 + i * stride;
                            b.mom[d * ncell + li] = pc.mom_n[i];
                            let mut t = 0;
                            for e in 0..D {
                                if e != d {
                                    b.mom[e * ncell + li] = pc.mom_t[t * n_along + i];
                                    t += 1;
                                }
                            }
                            for m in 0..nm {
                                b.vol[m * ncell + li] = pc.vol[m * n_along + i];
                                b.mass[m * ncell + li] = pc.mass[m * n_along + i];
                                b.ie[m * ncell + li] = pc.ie[m * n_along + i];
                                for x in 0..nx {
                                    b.extra[(m * nx + x) * ncell + li] =
                                        pc.extra[(m * nx + x) * n_along + i];
                                }
                            }
                        }
                    }
                    Ok(out)
                },
            )
            .collect();
        let mut max_dv = 0.0f64;
        let mut coarse_fine = Vec::new();
        for (bi, r) in results.into_iter().enumerate() {
            let r = r?;
            max_dv = max_dv.max(r.max_dv);
            if r.max_dv > self.volume_change_at.0 {
                let level = self.blocks[bi].level as usize;
                self.volume_change_at = (r.max_dv, level, r.max_dv_cell);
            }
            budget.fill_energy += r.fill.energy;
            budget.plastic_work += r.plastic_work;
            for (a, b) in budget.fill_momentum.iter_mut().zip(&r.fill.momentum) {
                *a += b;
            }
            if let Some(c) = budget.crossing.as_mut() {
                for (a, b) in c.out.mass.iter_mut().zip(&r.crossing.0) {
                    *a += b;
                }
                c.out.momentum[d] += r.crossing.1;
            }
            for (hi, centre, f) in r.boundary {
                budget.add_face(d, hi, &centre[..D], &f);
            }
            for (face, cell, high_side, f) in r.coarse_fine {
                coarse_fine.push((bi, face, cell, high_side, f));
            }
        }
        self.phase_seconds.sweeps += t_sweep.elapsed().as_secs_f64();
        if !coarse_fine.is_empty() {
            let t0 = std::time::Instant::now();
            self.correct_coarse_fine(d, coarse_fine, budget)?;
            self.phase_seconds.flux_correction += t0.elapsed().as_secs_f64();
        }
        Ok(max_dv)
    }

    /// Refluxing (Berger & Colella 1989, J. Comput. Phys. 82, 64): at every coarse–fine face
    /// of direction `d`, the coarse cell's update is redone with the sum of the fine fluxes
    /// through the face in place of its own, so that per-material volume, mass, internal energy
    /// and history fields, the momentum and the total energy leave the fine side exactly as
    /// they enter the coarse side. The coarse cell's kinetic energy changes with its momentum;
    /// the difference from the corrected total-energy flux is deposited as heat by the rule of
    /// the sweep (the non-fill materials first). Records are applied in block order, so the
    /// result does not depend on the thread count.
    fn correct_coarse_fine(
        &mut self,
        d: usize,
        records: Vec<(usize, IntVect<D>, IntVect<D>, bool, FaceFlux)>,
        budget: &mut BoundaryBudget,
    ) -> Result<(), StepError> {
        let nm = self.nmat();
        let nx = self.nextra;
        // Fine faces, by (level, face).
        let mut fine: KeyMap<(u32, IntVect<D>), usize> = KeyMap::default();
        for (k, (bi, face, _, _, _)) in records.iter().enumerate() {
            fine.insert((self.blocks[*bi].level, *face), k);
        }
        let passive = self.config.sweep.passive_fraction;
        for (bi, face, cell, high_side, fc) in &records {
            let level = self.blocks[*bi].level;
            // Is this block the coarse side? Then the faces one level finer exist.
            let first_fine = face.refine(2);
            if !fine.contains_key(&(level + 1, first_fine)) {
                continue;
            }
            let mut sum = FaceFlux {
                vol: vec![0.0; nm],
                mass: vec![0.0; nm],
                ie: vec![0.0; nm],
                ke: 0.0,
                mom_n: 0.0,
                mom_t: vec![0.0; D - 1],
                work: 0.0,
                extra: vec![0.0; nm * nx],
            };
            let mut tr = IntVect::splat(2);
            tr.0[d] = 1;
            for f in IndexBox::new(first_fine, first_fine + tr).cells() {
                let Some(&k) = fine.get(&(level + 1, f)) else {
                    return Err(StepError {
                        cycle: self.cycle,
                        time: self.time,
                        block: *bi,
                        cell: f.0.to_vec(),
                        detail: "a coarse–fine face has no fine flux (unbalanced mesh)".into(),
                    });
                };
                let ff = &records[k].4;
                for m in 0..nm {
                    sum.vol[m] += ff.vol[m];
                    sum.mass[m] += ff.mass[m];
                    sum.ie[m] += ff.ie[m];
                }
                for q in 0..nm * nx {
                    sum.extra[q] += ff.extra[q];
                }
                sum.ke += ff.ke;
                sum.mom_n += ff.mom_n;
                for t in 0..D - 1 {
                    sum.mom_t[t] += ff.mom_t[t];
                }
                sum.work += ff.work;
            }
            // The coarse cell next to the face and the sign of the correction: a cell on the
            // face's low side lost the face flux, one on its high side gained it.
            let (cell, s) = (*cell, if *high_side { 1.0 } else { -1.0 });
            let delta = |coarse: f64, fine: f64| s * (fine - coarse);
            let geom_v = self.geom.cell_volume(level, cell).abs();
            let mats = &self.materials;
            let b = &mut self.blocks[*bi];
            let n = b.ncell();
            let i = b.index(cell);
            let mass0: f64 = (0..nm).map(|m| b.mass[m * n + i]).sum();
            let ke0 = kinetic(b, i, mass0);
            // Change of the cell's total energy the correction makes, and the change of its
            // internal energy applied so far.
            let mut e_delta = delta(fc.ke, sum.ke) + delta(fc.work, sum.work);
            let mut ie_applied = 0.0;
            for m in 0..nm {
                let k = m * n + i;
                let m_old = b.mass[k];
                b.vol[k] += delta(fc.vol[m], sum.vol[m]);
                b.mass[k] += delta(fc.mass[m], sum.mass[m]);
                let die = delta(fc.ie[m], sum.ie[m]);
                b.ie[k] += die;
                e_delta += die;
                ie_applied += die;
                for x in 0..nx {
                    let q = m * nx + x;
                    let amount = b.extra[q * n + i] * m_old + delta(fc.extra[q], sum.extra[q]);
                    b.extra[q * n + i] = if b.mass[k] > 0.0 {
                        amount / b.mass[k]
                    } else {
                        0.0
                    };
                }
                // A material the correction drains below zero is emptied, and the mass this
                // makes is booked as an inflow in the budget, so the closure stays exact. The
                // fine faces take what the coarse cell's ghost copy held at the start of the
                // sweep, which its own faces may have taken too: the coarse and fine remaps do
                // not see each other (Case 1a′ at 20 cppr: 2.6e-25 kg of target out of a gas
                // cell of 3.8e-15 kg that held none; Case 1a at 20 cppr on the 2× domain of
                // decision note 0018: 3.9e-13 kg of ejecta, 68 % of a gas cell's mass, where the
                // refined region ends). The internal energy stays in the cell as heat.
                if b.mass[k] < 0.0 {
                    let made = -b.mass[k];
                    if made > 1e-8 * mass0 {
                        tracing::warn!(
                            block = *bi,
                            cell = ?cell.0,
                            material = %mats[m].name,
                            made_kg = made,
                            cell_kg = mass0,
                            "the coarse–fine correction emptied a material; the mass it made \
                             is booked as an inflow"
                        );
                    }
                    budget.mass[m] -= made;
                    ie_applied -= b.ie[k];
                    b.ie[k] = 0.0;
                    b.mass[k] = 0.0;
                    b.vol[k] = 0.0;
                }
                if b.mass[k] < 0.0 || !b.ie[k].is_finite() {
                    return Err(StepError {
                        cycle: self.cycle,
                        time: self.time,
                        block: *bi,
                        cell: cell.0.to_vec(),
                        detail: format!(
                            "material `{}`: mass {:e} kg after the coarse–fine flux correction \
                             (before it {:e} kg; coarse-face flux {:e} kg, fine-face fluxes \
                             {:e} kg; cell mass {:e} kg)",
                            mats[m].name, b.mass[k], m_old, fc.mass[m], sum.mass[m], mass0
                        ),
                    });
                }
            }
            b.mom[d * n + i] += delta(fc.mom_n, sum.mom_n);
            let mut t = 0;
            for e in 0..D {
                if e != d {
                    b.mom[e * n + i] += delta(fc.mom_t[t], sum.mom_t[t]);
                    t += 1;
                }
            }
            let mass1: f64 = (0..nm).map(|m| b.mass[m * n + i]).sum();
            let ke1 = kinetic(b, i, mass1);
            // Total energy changes by e_delta: the heat is what the kinetic energy and the
            // internal-energy fluxes did not take.
            let heat = e_delta - (ke1 - ke0) - ie_applied;
            deposit_heat(b, mats, passive * geom_v, i, heat);
            let vsum: f64 = (0..nm).map(|m| b.vol[m * n + i].max(0.0)).sum();
            for m in 0..nm {
                let k = m * n + i;
                b.vol[k] = if vsum > 0.0 {
                    b.vol[k].max(0.0) * geom_v / vsum
                } else {
                    0.0
                };
            }
        }
        Ok(())
    }
}

/// Adds `heat` (J) to the internal energies of cell `i` of `b` by mass: among the materials
/// other than the background fill that hold more than `v_passive` (m³) of the cell when there
/// are any, otherwise among all (the rule of the sweep, decision note 0010).
fn deposit_heat<const D: usize>(
    b: &mut BlockState<D>,
    mats: &[MaterialModel],
    v_passive: f64,
    i: usize,
    heat: f64,
) {
    let n = b.ncell();
    let nm = mats.len();
    let host = |b: &BlockState<D>, m: usize| {
        !mats[m].background && b.vol[m * n + i] > v_passive && b.mass[m * n + i] > 0.0
    };
    let host_mass: f64 = (0..nm)
        .filter(|&m| host(b, m))
        .map(|m| b.mass[m * n + i])
        .sum();
    if host_mass > 0.0 {
        for m in 0..nm {
            if host(b, m) {
                b.ie[m * n + i] += heat * b.mass[m * n + i] / host_mass;
            }
        }
        return;
    }
    let mass: f64 = (0..nm).map(|m| b.mass[m * n + i]).sum();
    if mass > 0.0 {
        for m in 0..nm {
            b.ie[m * n + i] += heat * b.mass[m * n + i] / mass;
        }
    }
}

/// Kinetic energy of cell `i` of `b` holding `mass` kg, J.
/// Fills the 2^D children (in `nb`) of coarse cell `cc` of `src` by a conservative limited
/// linear reconstruction, if `cc` and its face neighbours hold one and the same material only
/// (marking them in `done`) and is not one of the `constant` materials (the background
/// fill): the density linear about the volume centroid, the specific
/// internal energy and the velocity linear about the children's mass centroid, so that the
/// children's mass, internal energy and momentum sum to the coarse cell's. The kinetic energy
/// the velocity slopes add, ½ Σ m_k (g·δx_k)², is taken from the internal energy (slopes are
/// scaled down so that this stays below a tenth of it), keeping the total energy. Slopes are
/// monotonised central about the r-weighted centroids (van Leer 1977).
#[allow(clippy::too_many_arguments)]
fn prolong_linear_cell<const D: usize>(
    geom: &Geometry<D>,
    src: &BlockState<D>,
    cc: IntVect<D>,
    nb: &mut BlockState<D>,
    nm: usize,
    nx: usize,
    constant: &[bool],
    done: &mut [bool],
) {
    let (ns, n) = (src.ncell(), nb.ncell());
    let (lc, lf) = (src.level, nb.level);
    let i = src.index(cc);
    let mut co = LinCoeffs {
        nbr: [[0; 2]; 3],
        h: [[1.0; 2]; 3],
        off: [0.0; 3],
    };
    let xc = centroid(geom, lc, cc);
    for d in 0..D {
        for (k, sgn) in [(0usize, -1i64), (1, 1)] {
            let mut q = cc;
            q.0[d] += sgn;
            if !src.ghosted.contains(q) {
                return;
            }
            co.nbr[d][k] = src.index(q) as u32;
            co.h[d][k] = (centroid(geom, lc, q)[d] - xc[d]).abs();
        }
    }
    let Some(m) = pure_stencil(src, i, &co, nm) else {
        return;
    };
    // The background fill stands for vacuum: it is kept piecewise constant, so that its
    // temperature floor and speed caps see only states the fill already had.
    if constant[m] {
        return;
    }
    let rho = |c: usize| src.mass[m * ns + c] / src.vol[m * ns + c];
    let e = |c: usize| src.ie[m * ns + c] / src.mass[m * ns + c];
    let slope = |f: &dyn Fn(usize) -> f64, d: usize| {
        let [l, r] = co.nbr[d];
        mc_slope(f(l as usize), f(i), f(r as usize), co.h[d])
    };
    let g_rho: [f64; D] = std::array::from_fn(|d| slope(&rho, d));
    let g_e: [f64; D] = std::array::from_fn(|d| slope(&e, d));
    let mut g_u = [[0.0; D]; D];
    for (c, row) in g_u.iter_mut().enumerate() {
        *row = std::array::from_fn(|d| {
            slope(&|q: usize| src.mom[c * ns + q] / src.mass[m * ns + q], d)
        });
    }
    let kids = IndexBox::new(cc.refine(2), cc.refine(2) + IntVect::splat(2));
    let nk = 1usize << D;
    let mut xk = [[0.0; D]; 8];
    let mut mk = [0.0; 8];
    let mut vk = [0.0; 8];
    let (v_c, m_c) = (src.vol[m * ns + i], src.mass[m * ns + i]);
    let v_geo: f64 = kids.cells().map(|f| geom.cell_volume(lf, f).abs()).sum();
    let mut xm = [0.0; D];
    for (k, f) in kids.cells().enumerate() {
        xk[k] = centroid(geom, lf, f);
        // The coarse material volume shared by geometric volume (a pure cell may hold less
        // than its geometric volume only by round-off).
        vk[k] = v_c * geom.cell_volume(lf, f).abs() / v_geo;
        let r: f64 = rho(i) + (0..D).map(|d| g_rho[d] * (xk[k][d] - xc[d])).sum::<f64>();
        mk[k] = r * vk[k];
        for d in 0..D {
            xm[d] += mk[k] * xk[k][d];
        }
    }
    let msum: f64 = mk[..nk].iter().sum();
    for x in xm.iter_mut() {
        *x /= msum;
    }
    // Rescale the masses to the coarse mass exactly (round-off of the centroid sums).
    for m_k in mk[..nk].iter_mut() {
        *m_k *= m_c / msum;
    }
    let u_c: [f64; D] = std::array::from_fn(|c| src.mom[c * ns + i] / m_c);
    let mut dke = 0.0;
    for k in 0..nk {
        for row in &g_u {
            let du: f64 = (0..D).map(|d| row[d] * (xk[k][d] - xm[d])).sum();
            dke += 0.5 * mk[k] * du * du;
        }
    }
    let ie_c = src.ie[m * ns + i];
    let scale = if dke > 0.1 * ie_c {
        (0.1 * ie_c / dke).max(0.0).sqrt()
    } else {
        1.0
    };
    let dke = dke * scale * scale;
    for (k, f) in kids.cells().enumerate() {
        let j = nb.index(f);
        let de: f64 = (0..D).map(|d| g_e[d] * (xk[k][d] - xm[d])).sum();
        for c in 0..D {
            let du: f64 = (0..D).map(|d| g_u[c][d] * (xk[k][d] - xm[d])).sum();
            nb.mom[c * n + j] = mk[k] * (u_c[c] + scale * du);
        }
        for q in 0..nm {
            nb.vol[q * n + j] = 0.0;
            nb.mass[q * n + j] = 0.0;
            nb.ie[q * n + j] = 0.0;
        }
        nb.vol[m * n + j] = vk[k];
        nb.mass[m * n + j] = mk[k];
        nb.ie[m * n + j] = mk[k] * (e(i) + de) - dke * mk[k] / m_c;
        for q in 0..nm * nx {
            nb.extra[q * n + j] = src.extra[q * ns + i];
        }
        done[j] = true;
    }
}

/// One step of a ghost fill: `len` ghost cells from `dst` on, copied unchanged from the
/// cells from `src` on of same-level block `b` (the bulk of every fill: whole rows of a
/// neighbour, moved as slices), or one plan entry by its index.
#[derive(Clone, Copy, Debug)]
enum FillItem {
    Run {
        b: u32,
        src: u32,
        dst: u32,
        len: u32,
    },
    One(u32),
}

/// Appends a short run (at most a block row with its ghosts) to `buf`: in chunks of four, so
/// that the copies are inlined moves rather than calls to `memmove`, which for runs this short
/// cost more than the data.
#[inline]
fn push_run(buf: &mut Vec<f64>, a: &[f64]) {
    let mut chunks = a.chunks_exact(4);
    for c in &mut chunks {
        buf.extend_from_slice(&[c[0], c[1], c[2], c[3]]);
    }
    for &v in chunks.remainder() {
        buf.push(v);
    }
}

/// Copies a short run, in chunks of four as [`push_run`].
#[inline]
fn copy_run(dst: &mut [f64], src: &[f64]) {
    let mut d = dst.chunks_exact_mut(4);
    let mut s = src.chunks_exact(4);
    for (a, b) in (&mut d).zip(&mut s) {
        a[0] = b[0];
        a[1] = b[1];
        a[2] = b[2];
        a[3] = b[3];
    }
    for (a, &b) in d.into_remainder().iter_mut().zip(s.remainder()) {
        *a = b;
    }
}

/// The fills, in the order of [`Level::fill_items`]: the sweep along each axis, then the full.
fn fill_masks<const D: usize>() -> impl Iterator<Item = u8> {
    (0..D).map(|d| 1u8 << d).chain([u8::MAX])
}

/// Where fill `mask` (one of [`fill_masks`]) is kept.
fn fill_slot<const D: usize>(mask: u8) -> usize {
    if mask == u8::MAX {
        D
    } else {
        debug_assert!(mask.is_power_of_two() && (mask.trailing_zeros() as usize) < D);
        mask.trailing_zeros() as usize
    }
}

/// The plan entries a fill with `mask` writes, in plan order, consecutive unchanged copies
/// (same-level, no mirror, volume ratio 1) from consecutive cells of one block merged.
fn fill_items(entries: &[(u32, Source)], needs: &[u8], mask: u8) -> Vec<FillItem> {
    let mut items: Vec<FillItem> = Vec::new();
    for (k, (&(local, src), &nd)) in entries.iter().zip(needs).enumerate() {
        if nd & mask == 0 {
            continue;
        }
        if let Source::Cell {
            b,
            idx,
            flip: 0,
            ratio,
        } = src
        {
            if ratio == 1.0 {
                if let Some(FillItem::Run {
                    b: rb,
                    src: rs,
                    dst: rd,
                    len,
                }) = items.last_mut()
                {
                    if *rb == b && *rs + *len == idx && *rd + *len == local {
                        *len += 1;
                        continue;
                    }
                }
                items.push(FillItem::Run {
                    b,
                    src: idx,
                    dst: local,
                    len: 1,
                });
                continue;
            }
        }
        items.push(FillItem::One(k as u32));
    }
    items
}

/// Pushes cell `i` of `s` as a ghost value: its extensive quantities times `ratio`, the
/// momentum components in `flip` and the stress components in `neg` negated (a mirror).
#[allow(clippy::too_many_arguments)]
fn push_scaled<const D: usize>(
    buf: &mut Vec<f64>,
    s: &BlockState<D>,
    i: usize,
    nm: usize,
    nx: usize,
    flip: u8,
    ratio: f64,
    neg: u64,
) {
    let n = s.ncell();
    for d in 0..D {
        let v = s.mom[d * n + i] * ratio;
        buf.push(if flip & (1 << d) != 0 { -v } else { v });
    }
    for m in 0..nm {
        buf.push(s.vol[m * n + i] * ratio);
        buf.push(s.mass[m * n + i] * ratio);
        buf.push(s.ie[m * n + i] * ratio);
    }
    for q in 0..nm * nx {
        buf.push(signed(s.extra[q * n + i], neg, q % nx));
    }
}

/// The material `m` if coarse cell `i` of `s` and its face neighbours named by `co` hold
/// only material `m` (every other material's volume zero), so that a linear reconstruction
/// cannot smear an interface.
fn pure_stencil<const D: usize>(
    s: &BlockState<D>,
    i: usize,
    co: &LinCoeffs,
    nm: usize,
) -> Option<usize> {
    let n = s.ncell();
    let m = (0..nm).find(|&m| s.vol[m * n + i] > 0.0)?;
    let pure =
        |c: usize| (0..nm).all(|k| k == m || s.vol[k * n + c] == 0.0) && s.mass[m * n + c] > 0.0;
    if !pure(i) {
        return None;
    }
    for d in 0..D {
        for k in 0..2 {
            if !pure(co.nbr[d][k] as usize) {
                return None;
            }
        }
    }
    Some(m)
}

/// Monotonised central slope (per metre) from the values left, centre, right and the centroid
/// distances `h` to the neighbours (van Leer 1977, J. Comput. Phys. 23, 276).
#[inline]
fn mc_slope(ql: f64, qc: f64, qr: f64, h: [f64; 2]) -> f64 {
    let gl = (qc - ql) / h[0];
    let gr = (qr - qc) / h[1];
    if gl * gr <= 0.0 {
        return 0.0;
    }
    let g0 = (qr - ql) / (h[0] + h[1]);
    g0.signum() * (2.0 * gl.abs()).min(2.0 * gr.abs()).min(g0.abs())
}

/// Pushes the ghost state linearly reconstructed from pure coarse cell `i` of `s`: the
/// material's density, specific internal energy and the velocity, each with limited slopes
/// about the coarse centroid, evaluated at the ghost's centroid; the ghost is full of material
/// `m` (volume `ratio × V_coarse`). History fields are copied.
#[allow(clippy::too_many_arguments)]
fn push_linear<const D: usize>(
    buf: &mut Vec<f64>,
    s: &BlockState<D>,
    i: usize,
    co: &LinCoeffs,
    m: usize,
    nm: usize,
    nx: usize,
    flip: u8,
    ratio: f64,
    neg: u64,
) {
    let n = s.ncell();
    let rho = |c: usize| s.mass[m * n + c] / s.vol[m * n + c];
    let e = |c: usize| s.ie[m * n + c] / s.mass[m * n + c];
    let u = |d: usize, c: usize| s.mom[d * n + c] / s.mass[m * n + c];
    let recon = |f: &dyn Fn(usize) -> f64| -> f64 {
        let mut q = f(i);
        let qc = q;
        for d in 0..D {
            let [l, r] = co.nbr[d];
            q += mc_slope(f(l as usize), qc, f(r as usize), co.h[d]) * co.off[d];
        }
        q
    };
    let v = s.vol[m * n + i] * ratio;
    let mass = recon(&rho) * v;
    for d in 0..D {
        let p = mass * recon(&|c| u(d, c));
        buf.push(if flip & (1 << d) != 0 { -p } else { p });
    }
    let ie = mass * recon(&e);
    for k in 0..nm {
        if k == m {
            buf.extend_from_slice(&[v, mass, ie]);
        } else {
            buf.extend_from_slice(&[0.0, 0.0, 0.0]);
        }
    }
    for q in 0..nm * nx {
        buf.push(signed(s.extra[q * n + i], neg, q % nx));
    }
}

/// The masks of [`Level::mirror_neg`] for the stress layout of `dims` dimensions (r–z when
/// `axisym`): the stress components come first among the `nextra` advected fields.
fn mirror_masks(dims: usize, axisym: bool, nextra: usize) -> [u64; 8] {
    let pairs: &[(usize, usize)] = match StressLayout::new(dims, axisym) {
        StressLayout::Uniaxial => &[(0, 0), (1, 1), (2, 2)],
        StressLayout::PlaneStrain | StressLayout::Axisymmetric => &[(0, 0), (1, 1), (0, 1), (2, 2)],
        StressLayout::ThreeD => &[(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (2, 0)],
    };
    let mut masks = [0u64; 8];
    if nextra < pairs.len() {
        return masks;
    }
    for (f, mask) in masks.iter_mut().enumerate() {
        for (x, &(a, b)) in pairs.iter().enumerate() {
            if ((f >> a) ^ (f >> b)) & 1 == 1 {
                *mask |= 1 << x;
            }
        }
    }
    masks
}

/// `v`, negated when bit `x` of `mask` is set.
#[inline]
fn signed(v: f64, mask: u64, x: usize) -> f64 {
    if (mask >> x) & 1 == 1 {
        -v
    } else {
        v
    }
}

fn kinetic<const D: usize>(b: &BlockState<D>, i: usize, mass: f64) -> f64 {
    if mass <= 0.0 {
        return 0.0;
    }
    let n = b.ncell();
    (0..D)
        .map(|d| 0.5 * b.mom[d * n + i] * b.mom[d * n + i] / mass)
        .sum()
}

/// The first cell (on the ghosted low end along `d`) of each pencil of block `b` along `d`,
/// one per interior transverse position, in a fixed order.
fn pencil_starts<const D: usize>(b: &BlockState<D>, d: usize) -> impl Iterator<Item = IntVect<D>> {
    let mut l = b.interior.lo();
    l.0[d] = b.ghosted.lo().0[d];
    let mut h = b.interior.hi();
    h.0[d] = b.ghosted.lo().0[d] + 1;
    IndexBox::new(l, h).cells()
}

/// What one block's sweep returns.
struct BlockSweep<const D: usize> {
    max_dv: f64,
    /// The global cell of `max_dv` (the first D entries).
    max_dv_cell: [i64; 3],
    fill: FillTally,
    /// Domain-boundary faces: high side?, face centre (m), flux.
    boundary: Vec<(bool, [f64; 3], FaceFlux)>,
    /// Plastic work of the block's interior, J.
    plastic_work: f64,
    /// Upward crossings of the budget's interior plane: mass per material, and the momentum
    /// along the plane's axis of the materials other than the fill, kg m/s.
    crossing: (Vec<f64>, f64),
    /// Fluxes through coarse–fine faces: the face (the cell on its high side, wrapped to the
    /// low side across a periodic boundary), the block's cell next to it, whether the block
    /// lies on the face's high side, the flux.
    coarse_fine: Vec<(IntVect<D>, IntVect<D>, bool, FaceFlux)>,
}

/// What the background fill's floor and caps changed in one block's sweep.
struct FillTally {
    /// Energy added, J.
    energy: f64,
    /// Momentum added per axis, kg m/s.
    momentum: Vec<f64>,
}

impl FillTally {
    fn new(dims: usize) -> Self {
        Self {
            energy: 0.0,
            momentum: vec![0.0; dims],
        }
    }
}

/// Copies the state arrays of `src` into `dst` (same layout), reusing `dst`'s storage.
fn copy_state<const D: usize>(dst: &mut BlockState<D>, src: &BlockState<D>) {
    dst.level = src.level;
    dst.interior = src.interior;
    dst.ghosted = src.ghosted;
    for (a, b) in [
        (&mut dst.mom, &src.mom),
        (&mut dst.vol, &src.vol),
        (&mut dst.mass, &src.mass),
        (&mut dst.ie, &src.ie),
        (&mut dst.extra, &src.extra),
    ] {
        a.clear();
        a.extend_from_slice(b);
    }
}

/// Replaces the interior of `b` by the average of `b` and `a` (see `Level::step_symmetric`):
/// extensive fields averaged, advected intensive fields mass-weighted, and the kinetic energy
/// lost by averaging the momentum returned as heat by mass.
fn average_states<const D: usize>(b: &mut BlockState<D>, a: &BlockState<D>, nm: usize, nx: usize) {
    let n = b.ncell();
    let half = |x: f64, y: f64| 0.5 * (x + y);
    let kinetic = |mom: &[f64], i: usize, mass: f64| -> f64 {
        if mass > 0.0 {
            (0..D)
                .map(|d| 0.5 * mom[d * n + i] * mom[d * n + i] / mass)
                .sum()
        } else {
            0.0
        }
    };
    for c in b.interior.cells() {
        let i = b.index(c);
        let (mut ma, mut mb, mut mass) = (0.0, 0.0, 0.0);
        for m in 0..nm {
            let k = m * n + i;
            ma += a.mass[k];
            mb += b.mass[k];
        }
        let ke_ab = half(kinetic(&a.mom, i, ma), kinetic(&b.mom, i, mb));
        for m in 0..nm {
            let k = m * n + i;
            let m_new = half(a.mass[k], b.mass[k]);
            for x in 0..nx {
                let q = (m * nx + x) * n + i;
                let w = a.extra[q] * a.mass[k] + b.extra[q] * b.mass[k];
                b.extra[q] = if m_new > 0.0 {
                    0.5 * w / m_new
                } else {
                    half(a.extra[q], b.extra[q])
                };
            }
            b.vol[k] = half(a.vol[k], b.vol[k]);
            b.mass[k] = m_new;
            b.ie[k] = half(a.ie[k], b.ie[k]);
            mass += m_new;
        }
        for d in 0..D {
            let q = d * n + i;
            b.mom[q] = half(a.mom[q], b.mom[q]);
        }
        let heat = ke_ab - kinetic(&b.mom, i, mass);
        if mass > 0.0 {
            for m in 0..nm {
                let k = m * n + i;
                b.ie[k] += heat * b.mass[k] / mass;
            }
        }
    }
}

fn material_name<'a>(mats: &'a [SweepMaterial], m: usize) -> &'a str {
    mats.get(m).map(|x| x.eos.model()).unwrap_or("?")
}

/// For each mixed cell of the pencil starting at `start` along `d`, each material's volume
/// fractions on the 3×3 neighbourhood in the sweep frame (i along the sweep, j across it; in
/// 1-D only the middle row). Pure cells are skipped: the remap never reconstructs them.
fn gather_fraction_blocks<const D: usize>(
    b: &BlockState<D>,
    vol: &[f64],
    pc: &mut Pencil,
    start: IntVect<D>,
    d: usize,
    nm: usize,
) {
    let n = b.ncell();
    let np = pc.n;
    let frac = |c: IntVect<D>, m: usize| -> f64 {
        if !b.ghosted.contains(c) {
            return 0.0;
        }
        let i = b.index(c);
        let v: f64 = (0..nm).map(|q| vol[q * n + i]).sum();
        if v > 0.0 {
            vol[m * n + i] / v
        } else {
            0.0
        }
    };
    // The transverse axis of the 3×3 block (2-D: the other axis; 1-D: none).
    let e = if D >= 2 {
        Some(if d == 0 { 1 } else { 0 })
    } else {
        None
    };
    for i in 1..np - 1 {
        let mut c = start;
        c.0[d] += i as i64;
        let li = b.index(c);
        let present = (0..nm).filter(|&m| vol[m * n + li] > 0.0).count();
        if present < 2 {
            continue;
        }
        for m in 0..nm {
            let mut blk = [0.0f64; 9];
            for jj in 0..3usize {
                for ii in 0..3usize {
                    let mut q = c;
                    q.0[d] += ii as i64 - 1;
                    match e {
                        Some(e) => q.0[e] += jj as i64 - 1,
                        None if jj != 1 => continue,
                        None => {}
                    }
                    blk[3 * jj + ii] = frac(q, m);
                }
            }
            if e.is_none() {
                // 1-D: replicate the line so 2-D stencils see no transverse gradient.
                for ii in 0..3 {
                    blk[ii] = blk[3 + ii];
                    blk[6 + ii] = blk[3 + ii];
                }
            }
            pc.frac_blocks[m * np + i] = blk;
        }
    }
}

/// Conserved totals over the interior of a level.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Totals {
    /// Mass per material, kg.
    pub mass: Vec<f64>,
    /// Internal energy per material, J.
    pub internal: Vec<f64>,
    /// Volume per material, m³.
    pub volume: Vec<f64>,
    /// Momentum per direction, kg m/s.
    pub momentum: Vec<f64>,
    /// Kinetic energy, J.
    pub kinetic: f64,
}

impl Totals {
    fn new(nm: usize, d: usize) -> Self {
        Self {
            mass: vec![0.0; nm],
            internal: vec![0.0; nm],
            volume: vec![0.0; nm],
            momentum: vec![0.0; d],
            kinetic: 0.0,
        }
    }

    fn add(&mut self, o: &Totals) {
        for (a, b) in self.mass.iter_mut().zip(&o.mass) {
            *a += b;
        }
        for (a, b) in self.internal.iter_mut().zip(&o.internal) {
            *a += b;
        }
        for (a, b) in self.volume.iter_mut().zip(&o.volume) {
            *a += b;
        }
        for (a, b) in self.momentum.iter_mut().zip(&o.momentum) {
            *a += b;
        }
        self.kinetic += o.kinetic;
    }

    /// Total energy, J.
    pub fn energy(&self) -> f64 {
        self.internal.iter().sum::<f64>() + self.kinetic
    }
}

// ---------------------------------------------------------------------------------------------
// Snapshots for checkpoints and restart
// ---------------------------------------------------------------------------------------------

/// The interior of one block as a snapshot holds it: the arrays of [`BlockState`] over the
/// interior cells only (axis 0 fastest, components as in [`BlockState`]: momentum
/// `D × ni`, volume, mass and internal energy `nmat × ni`, advected fields
/// `nmat × nextra × ni`, with `ni` the interior's cell count).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BlockSnapshot<const D: usize> {
    /// Refinement level (0 the coarsest).
    pub level: u32,
    /// Block index on its level's block lattice (the block covers cells
    /// `index·block … (index + 1)·block − 1` of its level).
    pub index: IntVect<D>,
    /// Momentum, kg m/s (per radian in r–z).
    pub mom: Vec<f64>,
    /// Material volume, m³.
    pub vol: Vec<f64>,
    /// Material mass, kg.
    pub mass: Vec<f64>,
    /// Material internal energy, J.
    pub ie: Vec<f64>,
    /// Advected per-material intensive fields (units of [`crate::state::extra_fields`]).
    pub extra: Vec<f64>,
}

/// Everything of a [`Level`] that evolves, enough for the next cycles to be bitwise those of
/// the run it was taken from: the blocks' interior state in storage order, the clock, the
/// time-step history, the limit tallies, the boundary budget (with its per-side, above-plane
/// and plane-crossing parts) and the phase wall times. Ghost cells are not kept: every read
/// of a ghost cell is preceded by a fill in the same phase (each sweep fills what it reads, the
/// tagging and the regrid fill all), and a full fill is a function of the interiors and the
/// time only, so [`Level::restore`] refills them. What the deck defines (geometry, materials
/// and their models, boundaries, scheme settings, an inflow function) is not in it; the fields
/// `coord` … `materials` are kept to check that the level restored into is built alike.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LevelSnapshot<const D: usize> {
    /// Coordinate system of the mesh.
    pub coord: CoordSys,
    /// Low corner of the domain, m.
    pub lo: Vec<f64>,
    /// High corner of the domain, m.
    pub hi: Vec<f64>,
    /// Level-0 cells per axis.
    pub cells: IntVect<D>,
    /// Cells per block per axis.
    pub block_shape: IntVect<D>,
    /// Material names, in order.
    pub materials: Vec<String>,
    /// Advected fields per material.
    pub nextra: usize,
    /// The blocks, in the level's storage order.
    pub blocks: Vec<BlockSnapshot<D>>,
    /// Simulated time, s.
    pub time: f64,
    /// Cycles taken.
    pub cycle: u64,
    /// Last time step, s.
    pub dt_last: f64,
    /// Largest relative volume change in the last cycle.
    pub last_volume_change: f64,
    /// What crossed the boundary (and the planes) so far.
    pub budget: BoundaryBudget,
    /// Cycles each time-step limit set the step.
    pub dt_limit_counts: [u64; 4],
    /// Wall time per phase so far, s: ghost fill, sweeps, flux correction, regrid.
    pub phase_seconds: [f64; 4],
}

/// Why a snapshot cannot be restored into a level.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RestoreError {
    /// The level was built differently from the one the snapshot was taken of.
    #[error("the snapshot's {what} ({snapshot}) differs from this run's ({run})")]
    Mismatch {
        /// What differs.
        what: &'static str,
        /// The snapshot's value.
        snapshot: String,
        /// The level's value.
        run: String,
    },
    /// The snapshot contradicts itself (array lengths, blocks outside the domain, a mesh that
    /// does not tile the domain or is not 2:1 balanced).
    #[error("the snapshot is inconsistent: {0}")]
    Invalid(String),
}

/// Starting offsets (in the ghosted storage of `b`) of the interior's rows along axis 0, in
/// the order of the interior's cells; each row holds `b.interior.shape()[0]` cells.
fn interior_rows<const D: usize>(b: &BlockState<D>) -> impl Iterator<Item = usize> + '_ {
    let lo = b.interior.lo();
    let mut hi = b.interior.hi();
    hi.0[0] = lo.0[0] + 1;
    IndexBox::new(lo, hi).cells().map(|c| b.index(c))
}

/// The index of block `b` on its level's lattice of blocks of `shape` cells.
fn block_index<const D: usize>(b: &BlockState<D>, shape: IntVect<D>) -> IntVect<D> {
    IntVect::new(std::array::from_fn(|d| b.interior.lo().0[d] / shape.0[d]))
}

impl<const D: usize> BlockState<D> {
    /// `ncomp` components of `field` over the interior, in snapshot order.
    fn interior_of(&self, field: &[f64], ncomp: usize) -> Vec<f64> {
        let n = self.ncell();
        let row = self.interior.shape().0[0] as usize;
        let mut out = Vec::with_capacity(ncomp * self.interior.num_cells() as usize);
        for k in 0..ncomp {
            for start in interior_rows(self) {
                out.extend_from_slice(&field[k * n + start..k * n + start + row]);
            }
        }
        out
    }

    /// Writes `values` (snapshot order, one component after another) into the interior of
    /// `field`, whose rows start at `rows` (`row` cells each; `n` cells per component).
    fn set_interior(field: &mut [f64], values: &[f64], rows: &[usize], row: usize, n: usize) {
        let ni = rows.len() * row;
        for (k, comp) in values.chunks_exact(ni).enumerate() {
            for (r, &start) in rows.iter().enumerate() {
                let o = k * n + start;
                field[o..o + row].copy_from_slice(&comp[r * row..(r + 1) * row]);
            }
        }
    }
}

impl<const D: usize> Level<D> {
    /// A snapshot of everything that evolves (see [`LevelSnapshot`]).
    pub fn snapshot(&self) -> LevelSnapshot<D> {
        let (nm, nx) = (self.nmat(), self.nextra);
        let bs = self.block_shape;
        let blocks = self
            .blocks
            .par_iter()
            .map(|b| BlockSnapshot {
                level: b.level,
                index: block_index(b, bs),
                mom: b.interior_of(&b.mom, D),
                vol: b.interior_of(&b.vol, nm),
                mass: b.interior_of(&b.mass, nm),
                ie: b.interior_of(&b.ie, nm),
                extra: b.interior_of(&b.extra, nm * nx),
            })
            .collect();
        let p = self.phase_seconds;
        LevelSnapshot {
            coord: self.geom.coord(),
            lo: self.geom.lo().to_vec(),
            hi: self.geom.hi().to_vec(),
            cells: self.geom.domain(0).shape(),
            block_shape: bs,
            materials: self.materials.iter().map(|m| m.name.clone()).collect(),
            nextra: nx,
            blocks,
            time: self.time,
            cycle: self.cycle,
            dt_last: self.dt_last,
            last_volume_change: self.last_volume_change,
            budget: self.budget.clone(),
            dt_limit_counts: self.dt_limit_counts,
            phase_seconds: [p.ghost_fill, p.sweeps, p.flux_correction, p.regrid],
        }
    }

    /// Replaces the mesh and the state by those of snapshot `s`, taken of a level built from
    /// the same deck (same geometry, block shape, materials and advected fields; this level's
    /// current mesh and state do not matter), then rebuilds the ghost-exchange plan and fills
    /// the ghost cells. Install an inflow function ([`Level::set_inflow_function`]) and the
    /// budget planes before: the snapshot's budget replaces the level's. On error the level
    /// is left as it was.
    pub fn restore(&mut self, s: LevelSnapshot<D>) -> Result<(), RestoreError> {
        let (nm, nx) = (self.nmat(), self.nextra);
        let mismatch = |what, snapshot: String, run: String| {
            Err(RestoreError::Mismatch {
                what,
                snapshot,
                run,
            })
        };
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        if s.coord != self.geom.coord() {
            return mismatch(
                "coordinate system",
                format!("{:?}", s.coord),
                format!("{:?}", self.geom.coord()),
            );
        }
        let (lo, hi) = (self.geom.lo(), self.geom.hi());
        if bits(&s.lo) != bits(&lo) || bits(&s.hi) != bits(&hi) {
            return mismatch(
                "domain",
                format!("{:?} – {:?} m", s.lo, s.hi),
                format!("{lo:?} – {hi:?} m"),
            );
        }
        let cells = self.geom.domain(0).shape();
        if s.cells != cells {
            return mismatch(
                "base mesh",
                format!("{:?}", s.cells.0),
                format!("{:?}", cells.0),
            );
        }
        if s.block_shape != self.block_shape {
            return mismatch(
                "block shape",
                format!("{:?}", s.block_shape.0),
                format!("{:?}", self.block_shape.0),
            );
        }
        let names: Vec<String> = self.materials.iter().map(|m| m.name.clone()).collect();
        if s.materials != names {
            return mismatch("materials", s.materials.join(", "), names.join(", "));
        }
        if s.nextra != nx {
            return mismatch(
                "advected fields per material",
                s.nextra.to_string(),
                nx.to_string(),
            );
        }
        check_budget(&s.budget, nm, D)?;
        for (what, v) in [
            ("time", s.time),
            ("last time step", s.dt_last),
            ("last volume change", s.last_volume_change),
        ] {
            if !v.is_finite() {
                return Err(RestoreError::Invalid(format!("{what} is {v}")));
            }
        }
        let bs = self.block_shape;
        let mut covered = 0.0f64;
        let mut blocks = Vec::with_capacity(s.blocks.len());
        for (k, sb) in s.blocks.into_iter().enumerate() {
            // Far beyond any mesh the tree admits, and below the index range of the geometry.
            if sb.level > 40 {
                return Err(RestoreError::Invalid(format!(
                    "block {k} is on level {}",
                    sb.level
                )));
            }
            let corner: [Option<i64>; D] =
                std::array::from_fn(|d| sb.index.0[d].checked_mul(bs.0[d]));
            let Some(lo) = corner.iter().copied().collect::<Option<Vec<i64>>>() else {
                return Err(RestoreError::Invalid(format!(
                    "block {k} has the index {:?}",
                    sb.index.0
                )));
            };
            let lo = IntVect::new(std::array::from_fn(|d| lo[d]));
            let interior = IndexBox::new(lo, lo + bs);
            if !self.geom.domain(sb.level).contains_box(&interior) {
                return Err(RestoreError::Invalid(format!(
                    "block {k} ({:?} of level {}) lies outside the domain",
                    sb.index.0, sb.level
                )));
            }
            covered += 0.5f64.powi((sb.level as i32) * D as i32);
            let ghosted = interior.grow(NG as i64);
            let n = ghosted.num_cells() as usize;
            let ni = interior.num_cells() as usize;
            for (what, len, comps) in [
                ("momentum", sb.mom.len(), D),
                ("volume", sb.vol.len(), nm),
                ("mass", sb.mass.len(), nm),
                ("internal energy", sb.ie.len(), nm),
                ("advected fields", sb.extra.len(), nm * nx),
            ] {
                if len != comps * ni {
                    return Err(RestoreError::Invalid(format!(
                        "block {k}: {len} {what} values for {comps} × {ni}"
                    )));
                }
            }
            let mut b = BlockState {
                level: sb.level,
                interior,
                ghosted,
                mom: vec![0.0; D * n],
                vol: vec![0.0; nm * n],
                mass: vec![0.0; nm * n],
                ie: vec![0.0; nm * n],
                extra: vec![0.0; nm * nx * n],
            };
            let rows: Vec<usize> = interior_rows(&b).collect();
            let row = bs.0[0] as usize;
            BlockState::<D>::set_interior(&mut b.mom, &sb.mom, &rows, row, n);
            BlockState::<D>::set_interior(&mut b.vol, &sb.vol, &rows, row, n);
            BlockState::<D>::set_interior(&mut b.mass, &sb.mass, &rows, row, n);
            BlockState::<D>::set_interior(&mut b.ie, &sb.ie, &rows, row, n);
            BlockState::<D>::set_interior(&mut b.extra, &sb.extra, &rows, row, n);
            blocks.push(b);
        }
        let base_blocks =
            cells.0.iter().product::<i64>() as f64 / bs.0.iter().product::<i64>() as f64;
        if (covered - base_blocks).abs() > 1e-9 * base_blocks {
            return Err(RestoreError::Invalid(format!(
                "the blocks cover {covered} base blocks of the domain's {base_blocks}"
            )));
        }
        let old = std::mem::replace(&mut self.blocks, blocks);
        if let Err(e) = self.build_plan() {
            self.blocks = old;
            // The old mesh had a plan; rebuilding it cannot fail.
            let _ = self.build_plan();
            return Err(RestoreError::Invalid(e));
        }
        self.spare.clear();
        self.time = s.time;
        self.cycle = s.cycle;
        self.dt_last = s.dt_last;
        self.last_volume_change = s.last_volume_change;
        self.budget = s.budget;
        self.dt_limit_counts = s.dt_limit_counts;
        self.fill_ghosts();
        let [ghost_fill, sweeps, flux_correction, regrid] = s.phase_seconds;
        self.phase_seconds = PhaseTimes {
            ghost_fill,
            sweeps,
            flux_correction,
            regrid,
        };
        Ok(())
    }
}

/// Checks that a budget has the shape of one for `nm` materials on `dims` axes.
fn check_budget(b: &BoundaryBudget, nm: usize, dims: usize) -> Result<(), RestoreError> {
    let side_ok = |s: &SideBudget| s.mass.len() == nm && s.momentum.len() == dims;
    let plane_ok = |p: &Option<PlaneBudget>| {
        p.as_ref()
            .is_none_or(|p| p.axis < dims && p.height.is_finite() && side_ok(&p.out))
    };
    let ok = b.mass.len() == nm
        && b.internal.len() == nm
        && b.momentum.len() == dims
        && b.fill_momentum.len() == dims
        && b.sides.len() == 2 * dims
        && b.sides.iter().all(side_ok)
        && plane_ok(&b.above)
        && plane_ok(&b.crossing);
    if ok {
        Ok(())
    } else {
        Err(RestoreError::Invalid(format!(
            "the boundary budget is not one of {nm} materials on {dims} axes"
        )))
    }
}
