//! Crater depth and diameter on the composite grid (the leaf blocks of every level), by the two
//! algorithms the CTH runs of the Stickle et al. (2020) code comparison used: the *simple*
//! finder, which follows the impact axis, and the *robust* finder, which scans the whole
//! cavity and is not fooled by a thin jet on the axis or by empty pockets in the target.
//! Definitions, the interpolation and the measured accuracy are in `docs/theory/crater.md`;
//! the threshold and the vacancy rule in decision 0014.
//!
//! Reference: Stickle, A. M. et al. (2020), Benchmarking impact hydrocodes in the strength
//! regime, Icarus 338, 113446 (the crater measures of the comparison). The algorithms here are
//! our own formulation of the two measures described there.
//!
//! # Conventions
//!
//! Axis `D − 1` is vertical (z) and the impact runs along −z; the other axes are lateral (r in
//! r–z; x, y in 3-D). The pre-impact surface is the plane `z = z0` ([`CraterSpec::surface`]),
//! with the target below it. For a cell:
//!
//! - the *target fraction* is `f = Σ_{m ∈ target} V_m / V_cell`, the target materials' volume
//!   over the geometric cell volume, so void and fill gas both count as empty;
//! - the *below-plane part* is `b = clamp((z0 − z_lo)/Δz, 0, 1)`;
//! - the cell is *filled* if `b > 0` and `f ≥ θ·b` (θ the [`CraterSpec::threshold`]), *open*
//!   if `b > 0` and `f < θ·b`. A cell wholly above the plane is neither: material above the
//!   plane (ejecta, the rim, a jet's top, the projectile) never enters a classification.
//!   `f/b` is the cell's fill relative to the undisturbed half-space, so the layer that the
//!   plane cuts is filled before impact wherever the plane lies in it.
//!
//! Every point the finders sample is the centre of a cell of the finest level, which is never
//! on a face of any leaf, so locating it is unambiguous.

use std::collections::HashMap;

use didymos_amr::{CoordSys, IndexBox, IntVect};

use crate::hydro::Level;

/// Default [`CraterSpec::threshold`]: a cell counts as target when at least half of its
/// below-plane part holds target material (decision 0014).
pub const DEFAULT_THRESHOLD: f64 = 0.5;

/// Cells a lateral walk may cross when it looks for the wall one layer below the plane.
const ROW_SEARCH_STEPS: usize = 16;

/// A coordinate within this many finest cells of a finest face counts as on the face.
const ON_FACE: f64 = 1e-7;

/// What the crater finders measure and how.
#[derive(Clone, Debug, PartialEq)]
pub struct CraterSpec {
    /// Indices of the materials that count as target (usually the target layers, and the
    /// projectile when its remains lining the crater count as its floor).
    pub target: Vec<usize>,
    /// Height of the pre-impact surface plane, the z coordinate (axis `D − 1`) \[m\]. Depth is
    /// measured below it and the diameter on it.
    pub surface: f64,
    /// Target fraction of a cell's below-plane part at and above which the cell is filled,
    /// dimensionless in (0, 1); [`DEFAULT_THRESHOLD`] by default.
    pub threshold: f64,
    /// Lateral coordinates of the impact axis \[m\]: `D − 1` values (x in planar 2-D; x, y in
    /// 3-D), or empty for the origin. Ignored in r–z, where the axis is r = 0.
    pub axis: Vec<f64>,
}

impl CraterSpec {
    /// A spec with the default threshold and the impact axis at the lateral origin: `target`
    /// material indices, surface plane at `surface` \[m\].
    pub fn new(target: Vec<usize>, surface: f64) -> Self {
        Self {
            target,
            surface,
            threshold: DEFAULT_THRESHOLD,
            axis: Vec::new(),
        }
    }
}

/// A measured crater.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct CraterSize {
    /// Depth of the crater floor below the surface plane \[m\], ≥ 0 (0 before impact).
    pub depth: f64,
    /// Diameter of the crater opening on the surface plane \[m\], ≥ 0.
    pub diameter: f64,
    /// Lateral distance from the impact axis of the point where the depth was measured \[m\]
    /// (0 for the simple finder, which measures on the axis).
    pub deepest_offset: f64,
    /// The cavity reaches the bottom or a lateral side of the domain: the figures are lower
    /// bounds.
    pub truncated: bool,
}

/// Errors in a crater measurement request.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CraterError {
    /// The mesh is neither 2-D nor 3-D.
    #[error("crater finders need a 2-D or 3-D mesh (a vertical and a lateral axis), got {dim}-D")]
    Dimension {
        /// Mesh dimension.
        dim: usize,
    },
    /// No target material was named.
    #[error("no target material given for the crater finder")]
    NoTarget,
    /// A target material index is out of range.
    #[error("crater target material {index} does not exist: the mesh has {nmat} materials")]
    UnknownMaterial {
        /// The bad index.
        index: usize,
        /// Materials on the mesh.
        nmat: usize,
    },
    /// The threshold is not in (0, 1).
    #[error("crater threshold must lie strictly between 0 and 1, got {0}")]
    Threshold(f64),
    /// The surface plane is not finite or not inside the domain.
    #[error("crater surface z = {z} m must lie in the domain's vertical extent ({lo} m, {hi} m]")]
    Surface {
        /// Requested surface \[m\].
        z: f64,
        /// Domain bottom \[m\].
        lo: f64,
        /// Domain top \[m\].
        hi: f64,
    },
    /// The impact axis has the wrong number of coordinates.
    #[error("crater impact axis needs {expected} lateral coordinates, got {got}")]
    AxisLength {
        /// `D − 1`.
        expected: usize,
        /// Given.
        got: usize,
    },
    /// The impact axis is not finite or lies outside the domain.
    #[error("crater impact axis {axis:?} m lies outside the domain")]
    AxisOutside {
        /// Lateral coordinates \[m\].
        axis: Vec<f64>,
    },
    /// The level holds no block.
    #[error("the mesh has no blocks")]
    EmptyMesh,
}

/// Crater depth and diameter by the *simple* finder: the depth is where the first filled cell
/// lies going down the impact axis from the surface plane; the diameter is the distance between
/// the walls met going out from the axis along the plane, the first filled cell on each side
/// (in r–z and with the axis on a mirror side of the domain, twice the one wall's distance).
/// A filled cell at the axis (a jet rising through the plane) ends both walks at once.
///
/// # Errors
/// [`CraterError`] for a bad spec (unknown material, threshold outside (0, 1), surface or axis
/// outside the domain) or a mesh that is not 2-D or 3-D.
pub fn crater_simple<const D: usize>(
    lvl: &Level<D>,
    spec: &CraterSpec,
) -> Result<CraterSize, CraterError> {
    let g = Composite::new(lvl, spec)?;
    let z = D - 1;
    let mut out = CraterSize::default();

    // Depth: down the axis from the layer that the plane cuts.
    let mut p = g.axis_point();
    let mut hint = None;
    let mut floor = None;
    while let Some(c) = g.locate(p, hint) {
        let i = g.info(c);
        if i.filled(g.theta) {
            floor = Some(i);
            break;
        }
        p[z] = i.lo[z] - 0.5 * g.dxf[z];
        hint = Some(c.block);
    }
    match floor {
        Some(f) => {
            let mut q = p;
            q[z] = f.hi[z] + 0.5 * g.dxf[z];
            let above = g.locate(q, Some(f.cell.block)).map(|c| g.info(c));
            out.depth = (g.z0 - g.floor_height(&f, above.as_ref())).max(0.0);
        }
        None => {
            out.depth = g.z0 - g.lo[z];
            out.truncated = true;
        }
    }

    // Diameter: out from the axis along the plane, each side that the domain has.
    let mut width = 0.0;
    let mut sides = 0;
    for s in [1.0, -1.0] {
        let mut p = g.axis_point();
        p[0] = g.fine_center_side(0, g.axis[0], s);
        if !(g.lo[0] < p[0] && p[0] < g.hi[0]) {
            continue;
        }
        sides += 1;
        let Some(c0) = g.locate(p, None) else {
            continue;
        };
        let first = g.info(c0);
        let wall = if first.filled(g.theta) {
            g.wall_position(None, &first, 0, s)
        } else {
            let mut open = first;
            loop {
                p[0] = if s > 0.0 {
                    open.hi[0] + 0.5 * g.dxf[0]
                } else {
                    open.lo[0] - 0.5 * g.dxf[0]
                };
                match g.locate(p, Some(open.cell.block)) {
                    None => {
                        out.truncated = true;
                        break if s > 0.0 { open.hi[0] } else { open.lo[0] };
                    }
                    Some(c) => {
                        let i = g.info(c);
                        if i.filled(g.theta) {
                            break g.wall_at_plane(Some(&open), &i, p, 0, s);
                        }
                        open = i;
                    }
                }
            }
        };
        width += (s * (wall - g.axis[0])).max(0.0);
    }
    out.diameter = if sides == 1 { 2.0 * width } else { width };
    Ok(out)
}

/// Crater depth and diameter by the *robust* finder. The cavity is the set of open cells
/// (at least partly below the surface plane) joined by faces, through open cells, to an open
/// cell of the layer that the plane cuts; of the separate cavities found this way the crater is
/// the one whose opening comes nearest the impact axis (the larger by volume on a tie). Open
/// cells not joined to the opening — vacancies inside the target — are ignored. The depth is
/// the deepest floor of the crater's cells, each floor interpolated from the target fractions
/// of the filled cell below an open one and of the open cell; the diameter is twice the
/// largest distance from the axis of the opening's wall on the plane.
///
/// # Errors
/// As [`crater_simple`].
pub fn crater_robust<const D: usize>(
    lvl: &Level<D>,
    spec: &CraterSpec,
) -> Result<CraterSize, CraterError> {
    let g = Composite::new(lvl, spec)?;
    let z = D - 1;
    let mut offsets = Vec::with_capacity(lvl.blocks.len() + 1);
    let mut total = 0usize;
    for b in &lvl.blocks {
        offsets.push(total);
        total += b.interior.num_cells() as usize;
    }
    let slot = |c: Cell<D>| -> usize {
        // Cells handed out by `locate` lie in their block's interior.
        offsets[c.block] + lvl.blocks[c.block].interior.linear_index(c.c).unwrap_or(0)
    };
    const UNSEEN: u32 = u32::MAX;
    let mut label = vec![UNSEEN; total];
    let mut queue: Vec<Cell<D>> = Vec::new();
    let mut comps: Vec<Component> = Vec::new();
    let mut nb = [None; 4];

    for (k, b) in lvl.blocks.iter().enumerate() {
        let lg = lvl.geom.level(b.level);
        let row = ((g.zp - g.lo[z]) / lg.cell_size()[z]).floor() as i64;
        if row < b.interior.lo()[z] || row >= b.interior.hi()[z] {
            continue;
        }
        let mut lo = b.interior.lo();
        let mut hi = b.interior.hi();
        lo[z] = row;
        hi[z] = row + 1;
        for c in IndexBox::new(lo, hi).cells() {
            let seed = Cell { block: k, c };
            if label[slot(seed)] != UNSEEN || g.info(seed).filled(g.theta) {
                continue;
            }
            // A new cavity: flood it breadth first.
            let id = comps.len() as u32;
            let start = queue.len();
            label[slot(seed)] = id;
            queue.push(seed);
            let mut comp = Component {
                start,
                end: start,
                nearest: f64::INFINITY,
                volume: 0.0,
            };
            let mut head = start;
            while head < queue.len() {
                let cur = queue[head];
                head += 1;
                let ci = g.info(cur);
                comp.volume += lvl.geom.cell_volume(ci.level, cur.c);
                if g.in_plane_layer(&ci) {
                    comp.nearest = comp.nearest.min(g.lateral_distance(&ci.center()));
                }
                for d in 0..D {
                    for s in [1.0, -1.0] {
                        let n = g.face_neighbours(&ci, d, s, &mut nb);
                        for &cn in nb[..n].iter().flatten() {
                            let j = slot(cn);
                            if label[j] != UNSEEN {
                                continue;
                            }
                            let ni = g.info(cn);
                            if ni.b <= 0.0 || ni.filled(g.theta) {
                                continue;
                            }
                            label[j] = id;
                            queue.push(cn);
                        }
                    }
                }
            }
            comp.end = queue.len();
            comps.push(comp);
        }
    }

    let tie = 0.5 * g.dxf[..z].iter().cloned().fold(f64::INFINITY, f64::min);
    let Some(crater) = comps.iter().min_by(|a, b| {
        if (a.nearest - b.nearest).abs() <= tie {
            b.volume.total_cmp(&a.volume)
        } else {
            a.nearest.total_cmp(&b.nearest)
        }
    }) else {
        return Ok(CraterSize::default());
    };

    let mut out = CraterSize::default();
    let mut deepest = f64::NEG_INFINITY;
    let mut widest = 0.0f64;
    for &cur in &queue[crater.start..crater.end] {
        let ci = g.info(cur);
        // Floors: a filled cell right below an open one.
        let n = g.face_neighbours(&ci, z, -1.0, &mut nb);
        if n == 0 {
            out.truncated = true;
            let dep = g.z0 - ci.lo[z];
            if dep > deepest {
                deepest = dep;
                out.deepest_offset = g.lateral_distance(&ci.center());
            }
        }
        for &cn in nb[..n].iter().flatten() {
            let ni = g.info(cn);
            if !ni.filled(g.theta) {
                continue;
            }
            let dep = g.z0 - g.floor_height(&ni, Some(&ci));
            if dep > deepest {
                deepest = dep;
                // The narrower of the two cells gives the column's lateral position.
                let narrow = if ni.level >= ci.level { &ni } else { &ci };
                out.deepest_offset = g.lateral_distance(&narrow.center());
            }
        }
        // Walls: a filled cell beside an open one of the plane layer, on the side away from
        // the axis.
        if !g.in_plane_layer(&ci) {
            continue;
        }
        for d in 0..z {
            for s in [1.0, -1.0] {
                let face = if s > 0.0 { ci.hi[d] } else { ci.lo[d] };
                if s * (face - g.axis[d]) <= 0.0 {
                    continue;
                }
                let mut pts = [[0.0; D]; 4];
                let np = g.plane_face_samples(&ci, d, s, &mut pts);
                for &p in &pts[..np] {
                    // In 3-D a wall is measured along the lateral axis closest to its normal:
                    // along x where |x − x_c| ≥ |y − y_c| and along y elsewhere. A walk along
                    // x across a wall that runs nearly along x averages it over a long stretch.
                    if (0..z).any(|t| t != d && (p[t] - g.axis[t]).abs() > (face - g.axis[d]).abs())
                    {
                        continue;
                    }
                    let w = match g.locate(p, Some(cur.block)) {
                        None => {
                            out.truncated = true;
                            face
                        }
                        Some(cw) => {
                            let wi = g.info(cw);
                            if !wi.filled(g.theta) {
                                continue;
                            }
                            g.wall_at_plane(Some(&ci), &wi, p, d, s)
                        }
                    };
                    let mut q = p;
                    q[d] = w;
                    widest = widest.max(g.lateral_distance(&q));
                }
            }
        }
    }
    out.depth = deepest.max(0.0);
    out.diameter = 2.0 * widest;
    Ok(out)
}

/// One cavity found by the flood: its cells are `queue[start..end]`.
#[derive(Clone, Copy, Debug)]
struct Component {
    start: usize,
    end: usize,
    /// Least lateral distance from the axis of its cells in the plane layer \[m\].
    nearest: f64,
    /// Volume of its cells [m^D planar, m³/rad r–z].
    volume: f64,
}

/// A leaf cell: the block that holds it and its index on that block's level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Cell<const D: usize> {
    block: usize,
    c: IntVect<D>,
}

/// What the finders need of a cell.
#[derive(Clone, Copy, Debug)]
struct Info<const D: usize> {
    cell: Cell<D>,
    level: u32,
    /// Low and high faces \[m\].
    lo: [f64; D],
    hi: [f64; D],
    /// Target fraction.
    f: f64,
    /// Below-plane part.
    b: f64,
}

impl<const D: usize> Info<D> {
    fn filled(&self, theta: f64) -> bool {
        self.b > 0.0 && self.f >= theta * self.b
    }

    /// Target fraction of the below-plane part, at most 1.
    fn fill(&self) -> f64 {
        if self.b >= 1.0 {
            self.f
        } else if self.b > 0.0 {
            (self.f / self.b).min(1.0)
        } else {
            0.0
        }
    }

    fn center(&self) -> [f64; D] {
        std::array::from_fn(|d| 0.5 * (self.lo[d] + self.hi[d]))
    }

    /// Height of the centre of the below-plane part \[m\].
    fn below_center(&self, z0: f64) -> f64 {
        0.5 * (self.lo[D - 1] + self.hi[D - 1].min(z0))
    }

    fn height(&self) -> f64 {
        self.hi[D - 1] - self.lo[D - 1]
    }
}

/// The composite grid as the finders see it: leaf lookup by position and the measurement
/// settings.
struct Composite<'a, const D: usize> {
    lvl: &'a Level<D>,
    /// Leaf block of each (level, block index on that level's block lattice).
    owners: HashMap<(u32, IntVect<D>), usize>,
    bs: [i64; D],
    finest: u32,
    /// Finest cell size \[m\].
    dxf: [f64; D],
    lo: [f64; D],
    hi: [f64; D],
    target: &'a [usize],
    theta: f64,
    z0: f64,
    /// Height of the finest-cell centre in the layer that the plane cuts \[m\].
    zp: f64,
    /// Impact axis: lateral coordinates (entry `D − 1` unused) \[m\].
    axis: [f64; D],
    axisym: bool,
}

impl<'a, const D: usize> Composite<'a, D> {
    fn new(lvl: &'a Level<D>, spec: &'a CraterSpec) -> Result<Self, CraterError> {
        if !(2..=3).contains(&D) {
            return Err(CraterError::Dimension { dim: D });
        }
        if lvl.blocks.is_empty() {
            return Err(CraterError::EmptyMesh);
        }
        if spec.target.is_empty() {
            return Err(CraterError::NoTarget);
        }
        let nmat = lvl.nmat();
        if let Some(&index) = spec.target.iter().find(|&&m| m >= nmat) {
            return Err(CraterError::UnknownMaterial { index, nmat });
        }
        let theta = spec.threshold;
        if !(theta > 0.0 && theta < 1.0) {
            return Err(CraterError::Threshold(theta));
        }
        let z = D - 1;
        let (lo, hi) = (lvl.geom.lo(), lvl.geom.hi());
        let z0 = spec.surface;
        if !(z0.is_finite() && z0 > lo[z] && z0 <= hi[z]) {
            return Err(CraterError::Surface {
                z: z0,
                lo: lo[z],
                hi: hi[z],
            });
        }
        let axisym = lvl.geom.coord() == CoordSys::Axisymmetric;
        let mut axis = [0.0; D];
        if !axisym && !spec.axis.is_empty() {
            if spec.axis.len() != z {
                return Err(CraterError::AxisLength {
                    expected: z,
                    got: spec.axis.len(),
                });
            }
            axis[..z].copy_from_slice(&spec.axis);
        }
        if (0..z).any(|d| !(axis[d].is_finite() && lo[d] <= axis[d] && axis[d] <= hi[d])) {
            return Err(CraterError::AxisOutside {
                axis: axis[..z].to_vec(),
            });
        }
        let bs = lvl.block_shape().0;
        let mut owners = HashMap::with_capacity(lvl.blocks.len());
        let mut finest = 0;
        for (k, b) in lvl.blocks.iter().enumerate() {
            let j = IntVect::new(std::array::from_fn(|d| {
                b.interior.lo()[d].div_euclid(bs[d])
            }));
            owners.insert((b.level, j), k);
            finest = finest.max(b.level);
        }
        let dxf = lvl.geom.cell_size(finest);
        let mut g = Self {
            lvl,
            owners,
            bs,
            finest,
            dxf,
            lo,
            hi,
            target: &spec.target,
            theta,
            z0,
            zp: 0.0,
            axis,
            axisym,
        };
        g.zp = g.fine_center_side(z, z0, -1.0);
        Ok(g)
    }

    /// Centre of the finest cell next to coordinate `x` on axis `d`: on side `s` (+1 above,
    /// −1 below) if `x` is on a finest face, else the finest cell containing `x` \[m\].
    fn fine_center_side(&self, d: usize, x: f64, s: f64) -> f64 {
        let u = (x - self.lo[d]) / self.dxf[d];
        let k = if s > 0.0 {
            (u + ON_FACE).floor()
        } else {
            (u - ON_FACE).ceil() - 1.0
        };
        self.lo[d] + (k + 0.5) * self.dxf[d]
    }

    /// The sample point on the impact axis in the plane layer: the finest-cell centre just
    /// on the high side of the axis along every lateral axis (the low side for an axis on the
    /// domain's high side).
    fn axis_point(&self) -> [f64; D] {
        let z = D - 1;
        std::array::from_fn(|d| {
            if d == z {
                return self.zp;
            }
            let x = self.fine_center_side(d, self.axis[d], 1.0);
            if x < self.hi[d] {
                x
            } else {
                self.fine_center_side(d, self.axis[d], -1.0)
            }
        })
    }

    /// The leaf cell containing `x` \[m\], trying block `hint` first; `None` outside the
    /// domain.
    fn locate(&self, x: [f64; D], hint: Option<usize>) -> Option<Cell<D>> {
        if (0..D).any(|d| !(self.lo[d] < x[d] && x[d] < self.hi[d])) {
            return None;
        }
        if let Some(h) = hint {
            let b = &self.lvl.blocks[h];
            let c = self.lvl.geom.level(b.level).cell_containing(x)?;
            if b.interior.contains(c) {
                return Some(Cell { block: h, c });
            }
        }
        for l in (0..=self.finest).rev() {
            let c = self.lvl.geom.level(l).cell_containing(x)?;
            let j = IntVect::new(std::array::from_fn(|d| c[d].div_euclid(self.bs[d])));
            if let Some(&k) = self.owners.get(&(l, j)) {
                return Some(Cell { block: k, c });
            }
        }
        None
    }

    fn info(&self, cell: Cell<D>) -> Info<D> {
        let b = &self.lvl.blocks[cell.block];
        let lg = self.lvl.geom.level(b.level);
        let n = b.ncell();
        let i = b.index(cell.c);
        let v: f64 = self.target.iter().map(|&m| b.vol[m * n + i]).sum();
        let f = v / lg.cell_volume(cell.c);
        let f = if f.is_finite() {
            f.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let lo = std::array::from_fn(|d| lg.face_coord(d, cell.c[d]));
        let hi = std::array::from_fn(|d| lg.face_coord(d, cell.c[d] + 1));
        let z = D - 1;
        let bz = ((self.z0 - lo[z]) / (hi[z] - lo[z])).clamp(0.0, 1.0);
        Info {
            cell,
            level: b.level,
            lo,
            hi,
            f,
            b: bz,
        }
    }

    /// The cell is in the layer that the plane cuts (`z_lo < z0 ≤ z_hi`).
    fn in_plane_layer(&self, i: &Info<D>) -> bool {
        let z = D - 1;
        i.lo[z] < self.zp && self.zp < i.hi[z]
    }

    /// Lateral distance of `x` from the impact axis \[m\].
    fn lateral_distance(&self, x: &[f64; D]) -> f64 {
        (0..D - 1)
            .map(|d| (x[d] - self.axis[d]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// Height of the target's top in the column of a filled cell `floor` and the cell
    /// `above` it \[m\]: the target of the two cells stacked from the filled cell's bottom,
    /// `z_lo + f·Δz + f_above·Δz_above`. Exact for one flat interface inside the two cells
    /// with full target below them.
    fn floor_height(&self, floor: &Info<D>, above: Option<&Info<D>>) -> f64 {
        let mut h = floor.lo[D - 1] + floor.f * floor.height();
        if let Some(a) = above {
            h += a.f * a.height();
        }
        h
    }

    /// Lateral measure along axis `d`: `r²/2` on the r axis (ring area per radian), else the
    /// coordinate.
    fn measure(&self, d: usize, x: f64) -> f64 {
        if self.axisym && d == 0 {
            0.5 * x * x
        } else {
            x
        }
    }

    /// Position of a wall along lateral axis `d` between an open cell `open` and the filled
    /// cell `wall` on its side `s` \[m\]: the below-plane fills of both stacked against the
    /// far face of the filled cell, in the lateral measure (evaluated as the open measure from
    /// the near face, so that full cells give the face exactly). Exact for one vertical wall
    /// inside the two cells with full target beyond them.
    fn wall_position(&self, open: Option<&Info<D>>, wall: &Info<D>, d: usize, s: f64) -> f64 {
        let width = |i: &Info<D>| {
            if self.axisym && d == 0 {
                // r_c·Δr: the difference of the halved squares without cancellation.
                0.5 * (i.lo[d] + i.hi[d]) * (i.hi[d] - i.lo[d])
            } else {
                i.hi[d] - i.lo[d]
            }
        };
        let mut m = (1.0 - wall.fill()) * width(wall);
        let (mut a, mut b) = (wall.lo[d], wall.hi[d]);
        if let Some(o) = open {
            m += (1.0 - o.fill()) * width(o);
            a = a.min(o.lo[d]);
            b = b.max(o.hi[d]);
        }
        let mu = if s > 0.0 {
            self.measure(d, a) + m
        } else {
            self.measure(d, b) - m
        };
        let x = if self.axisym && d == 0 {
            (2.0 * mu.max(0.0)).sqrt()
        } else {
            mu
        };
        x.clamp(a, b)
    }

    /// The wall between `open` and `wall` (cells of the plane layer, `p` the sample point in
    /// `wall`) carried from the height of the pair to the plane: linear extrapolation with the
    /// wall found one layer lower, when both pairs are on one level. The correction is at most
    /// one cell of `wall`, so a different object one layer down cannot pull the wall away.
    fn wall_at_plane(
        &self,
        open: Option<&Info<D>>,
        wall: &Info<D>,
        p: [f64; D],
        d: usize,
        s: f64,
    ) -> f64 {
        let z = D - 1;
        let w1 = self.wall_position(open, wall, d, s);
        let Some(open) = open else {
            return w1;
        };
        if open.level != wall.level {
            return w1;
        }
        let mut q = p;
        q[z] = open.lo[z].min(wall.lo[z]) - 0.5 * self.dxf[z];
        q[d] = self.fine_center_side(d, w1, -s);
        let Some((o2, w2)) = self.row_pair(q, d, s) else {
            return w1;
        };
        if o2.level != wall.level || w2.level != wall.level {
            return w1;
        }
        let x2 = self.wall_position(Some(&o2), &w2, d, s);
        let z1 = 0.5 * (open.below_center(self.z0) + wall.below_center(self.z0));
        let z2 = 0.5 * (o2.below_center(self.z0) + w2.below_center(self.z0));
        if z1 - z2 < 0.5 * self.dxf[z] {
            return w1;
        }
        let cap = wall.hi[d] - wall.lo[d];
        let corr = ((w1 - x2) * (self.z0 - z1) / (z1 - z2)).clamp(-cap, cap);
        w1 + corr
    }

    /// The open–filled pair of a wall facing side `s` along axis `d` near the point `q`:
    /// from a filled cell, inward (toward the axis, never across it) to the first open one;
    /// from an open cell, outward to the first filled one; at most [`ROW_SEARCH_STEPS`] cells.
    fn row_pair(&self, q: [f64; D], d: usize, s: f64) -> Option<(Info<D>, Info<D>)> {
        let first = self.info(self.locate(q, None)?);
        let mut p = q;
        if first.filled(self.theta) {
            let mut wall = first;
            for _ in 0..ROW_SEARCH_STEPS {
                p[d] = if s > 0.0 {
                    wall.lo[d] - 0.5 * self.dxf[d]
                } else {
                    wall.hi[d] + 0.5 * self.dxf[d]
                };
                if s * (p[d] - self.axis[d]) < 0.0 {
                    return None;
                }
                let i = self.info(self.locate(p, Some(wall.cell.block))?);
                if !i.filled(self.theta) {
                    return Some((i, wall));
                }
                wall = i;
            }
        } else {
            let mut open = first;
            for _ in 0..ROW_SEARCH_STEPS {
                p[d] = if s > 0.0 {
                    open.hi[d] + 0.5 * self.dxf[d]
                } else {
                    open.lo[d] - 0.5 * self.dxf[d]
                };
                let i = self.info(self.locate(p, Some(open.cell.block))?);
                if i.filled(self.theta) {
                    return Some((open, i));
                }
                open = i;
            }
        }
        None
    }

    /// Sample points (finest-cell centres) just across the face of `i` normal to `d` on side
    /// `s`: one per half of the face along each tangential axis when `i` is coarser than the
    /// finest level, so that every face neighbour of a 2:1-balanced mesh holds one. Returns
    /// their number (at most 4, `D ≤ 3`).
    fn face_samples(&self, i: &Info<D>, d: usize, s: f64, pts: &mut [[f64; D]; 4]) -> usize {
        let across = if s > 0.0 {
            i.hi[d] + 0.5 * self.dxf[d]
        } else {
            i.lo[d] - 0.5 * self.dxf[d]
        };
        let split = i.level < self.finest;
        self.tangential_samples(i, d, None, split, across, pts)
    }

    /// As [`Self::face_samples`] for a lateral face of a plane-layer cell, with every sample
    /// at the plane layer's height.
    fn plane_face_samples(&self, i: &Info<D>, d: usize, s: f64, pts: &mut [[f64; D]; 4]) -> usize {
        let across = if s > 0.0 {
            i.hi[d] + 0.5 * self.dxf[d]
        } else {
            i.lo[d] - 0.5 * self.dxf[d]
        };
        let split = i.level < self.finest;
        self.tangential_samples(i, d, Some(self.zp), split, across, pts)
    }

    fn tangential_samples(
        &self,
        i: &Info<D>,
        d: usize,
        fixed_z: Option<f64>,
        split: bool,
        across: f64,
        pts: &mut [[f64; D]; 4],
    ) -> usize {
        let z = D - 1;
        let mut n = 0;
        for mask in 0..(1usize << (D - 1)) {
            let mut p = [0.0; D];
            let mut bit = 0;
            let mut ok = true;
            for t in 0..D {
                if t == d {
                    p[t] = across;
                    continue;
                }
                if t == z {
                    if let Some(zz) = fixed_z {
                        p[t] = zz;
                        if mask & (1 << bit) != 0 {
                            ok = false;
                        }
                        bit += 1;
                        continue;
                    }
                }
                let second = mask & (1 << bit) != 0;
                bit += 1;
                if second && !split {
                    ok = false;
                }
                p[t] = if second {
                    0.5 * (i.lo[t] + i.hi[t]) + 0.5 * self.dxf[t]
                } else {
                    i.lo[t] + 0.5 * self.dxf[t]
                };
            }
            if ok {
                pts[n] = p;
                n += 1;
            }
        }
        n
    }

    /// The distinct leaf cells across the face of `i` normal to `d` on side `s`, into `out`;
    /// returns their number (0 at the domain boundary).
    fn face_neighbours(
        &self,
        i: &Info<D>,
        d: usize,
        s: f64,
        out: &mut [Option<Cell<D>>; 4],
    ) -> usize {
        let mut pts = [[0.0; D]; 4];
        let np = self.face_samples(i, d, s, &mut pts);
        let mut n = 0;
        for &p in &pts[..np] {
            if let Some(c) = self.locate(p, Some(i.cell.block)) {
                if !out[..n].contains(&Some(c)) {
                    out[n] = Some(c);
                    n += 1;
                }
            }
        }
        n
    }
}
