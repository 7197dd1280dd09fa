//! Conservative transfer of cell data between a level and the next finer one (refinement
//! ratio 2): restriction (fine → coarse) and prolongation (coarse → fine), in planar 1-D, 2-D,
//! 3-D and axisymmetric r–z geometry.
//!
//! Fields are `&[f64]` slices over a ghosted [`IndexBox`] in the box's cell order (axis 0
//! fastest, [`IndexBox::linear_index`]), wrapped in [`Field`] / [`FieldMut`]. Each operator
//! says whether it treats the field as **intensive** (a per-volume or per-mass value: density,
//! specific energy, velocity, volume fraction) or **extensive** (an amount per cell: mass,
//! momentum, energy, material volume). Values carry the caller's unit; the operators only
//! form volume-weighted combinations of them. Outputs go to caller-provided slices; nothing
//! is allocated per cell.
//!
//! Notation: coarse cell `C` of level `l−1` has the `2^D` children `2C + k`, `k ∈ {0,1}^D`,
//! numbered `k₀ + 2k₁ + 4k₂` (axis 0 fastest, like the cell order). `V` are cell volumes from
//! [`Geometry`] (per radian in r–z, `V = r_c·Δr·Δz`), `u = 2⁻⁵³` is the unit round-off and
//! `ε = 2u` the machine epsilon.
//!
//! # Restriction
//!
//! - **Extensive** ([`restrict_sum`]): `m_C = Σ_k m_k`, summed pairwise in a fixed order —
//!   children pairs along axis 0 first, then the pair sums along axis 1, then axis 2. The
//!   extensive prolongations below split amounts along the reverse of this tree, which is why
//!   prolongation followed by restriction returns the coarse amount bit for bit.
//! - **Intensive** ([`restrict_average`]), the volume-weighted mean `ρ_C = Σ V_k ρ_k / Σ V_k`.
//!   In planar geometry all children have the same volume (a product of cell sizes, bitwise
//!   equal for every cell), so this is `2⁻ᴰ Σ_k ρ_k` with the pairwise sum above; the scaling
//!   by `2⁻ᴰ` is exact. In r–z a child's volume depends only on its radial index, so with the
//!   z-pair sums `σ_{k_r} = ρ_{k_r,0} + ρ_{k_r,1}` and the radial weights
//!   `w_{k_r} = V_{k_r} / (V_lo + V_hi)`:
//!
//!   `ρ_C = ½·(σ_big + w_small·(σ_small − σ_big))`,
//!
//!   where "big" is the child with the larger `|V|` (the outer one off the axis). The weight
//!   `w_big = fl(V_big / fl(V_lo + V_hi))` lies in `[½, 1]`, so `w_small = 1 − w_big` is exact
//!   (Sterbenz) and the two weights sum to one exactly. This form is the volume-weighted mean
//!   (exactly, in real arithmetic, for these weights), returns a constant field bit for bit
//!   (`σ_small − σ_big = 0`), and multiplies the only cancelling difference by the smaller
//!   weight.
//!
//! # Linear prolongation (intensive, [`prolong_linear`])
//!
//! For each coarse cell, one slope per axis from its face neighbours, limited by
//! [`Limiter`] (monotonised central or minmod). Along a planar axis the one-sided and central
//! differences per coarse cell are `δ₋ = ρ_C − ρ_{C−e}`, `δ₊ = ρ_{C+e} − ρ_C`,
//! `δ₀ = ½(ρ_{C+e} − ρ_{C−e})`; the limited slope `s` gives the children the offsets `∓s/4`
//! (their centres lie a quarter of a coarse cell from the coarse centre).
//!
//! **r–z, radial axis.** A linear profile `ρ(r) = ρ_C + g·(r − r̄_C)` has the cell mean `ρ_C`
//! only about the volume-weighted centroid `r̄ = ∫r² dr / ∫r dr = r_c + Δr²/(12 r_c)` (not the
//! midpoint `r_c`), and its mean over a child is its value at the child's centroid. Hence:
//!
//! - Slopes are gradients over centroid distances. Between coarse neighbours with midpoints
//!   `r_a`, `r_b = r_a + Δr`:
//!   `r̄_b − r̄_a = Δr + (Δr²/12)(1/r_b − 1/r_a) = Δr·(1 − Δr²/(12 r_a r_b))`,
//!   evaluated in this form, free of the cancellation of subtracting two centroids far from
//!   the axis. `g₋ = (ρ_C − ρ_{C−e})/h₋`, `g₊ = (ρ_{C+e} − ρ_C)/h₊`,
//!   `g₀ = (ρ_{C+e} − ρ_{C−e})/(h₋ + h₊)`, so data linear in `r` give `g₋ = g₊ = g₀` exactly in
//!   real arithmetic. Signed radii make the same formulas valid for the mirror ghost cell
//!   across the axis (its centroid is `−r̄` of the cell it mirrors).
//! - Fine offsets are measured from the coarse centroid to the fine centroids. The coarse
//!   centroid is the volume-weighted mean of the children's, `r̄_C = w_lo r̄_lo + w_hi r̄_hi`
//!   (`w_lo + w_hi = 1`), so with `K = r̄_hi − r̄_lo = h·(1 − h²/(12 r_lo r_hi))` (`h = Δr/2`,
//!   `r_lo`, `r_hi` the fine midpoints):
//!
//!   `d_hi = r̄_hi − r̄_C = w_lo·K`,  `d_lo = r̄_lo − r̄_C = −w_hi·K`,
//!
//!   and the children get `ρ_C + g·d_k`. Then `Σ_k V_k d_k ∝ w_lo w_hi K − w_hi w_lo K = 0`:
//!   the fine volume-weighted mean is `ρ_C` whatever `g`, and data linear in `r` are
//!   reproduced exactly at the fine centroids. The weights are the same floating-point
//!   numbers restriction uses. (With midpoint offsets instead, the children of the axis cell
//!   would be off by `g·Δr/12` (inner) and `5g·Δr/36` (outer).)
//!
//! **Joint limiting.** A child's offset is the sum of the per-axis offsets,
//! `δ_k = Σ_d o_{d,k_d}`. If some `ρ_C + δ_k` falls outside `[min, max]` of the coarse cell
//! and its `2D` face neighbours, all offsets are scaled by one factor
//! `φ = (1 − 4ε)·min_k (bound − ρ_C)/δ_k` (the `1 − 4ε` absorbs the four roundings between
//! the ratio and the stored value). Scaling keeps the weighted sum of offsets zero, so limiting
//! never breaks conservation, and no prolonged value leaves the neighbourhood's range: the
//! operator creates no new extrema.
//!
//! **Round-off.** In planar geometry the offsets of child `k` and of its mirror child are
//! computed as exact negatives, so they cancel exactly in the restriction sum. First-order
//! bounds, with `S = max_k |ρ_k|` and `T = max_k |ρ_k − ρ_C|` over the children of `C`:
//!
//! - planar: `|R(P ρ)_C − ρ_C| ≤ (D+1)·u·S` (one rounding per child value, `D` levels of
//!   pairwise sum; the scaling by `2⁻ᴰ` is exact) — `2ε·S` in 3-D;
//! - r–z: `|R(P ρ)_C − ρ_C| ≤ 3u·S + 5u·T` (child value, z-pair sum and final sum `u·S` each;
//!   the imbalance of the two rounded radial offsets, the offset sums and their scaling
//!   `u·T` each; the difference and product in the restriction `u·T` each).
//!
//! # Extensive prolongation ([`prolong_linear_extensive`], [`prolong_constant_extensive`])
//!
//! The coarse amount `m_C` is split down the reverse of the restriction tree: first between
//! the two halves along axis `D−1`, then each half along axis `D−2`, …, axis 0. At each split
//! the intended parts `(a, b)` come from the corresponding intensive prolongation (densities
//! `m/V`, amounts `V_k ρ_k`); the part with the larger share `p` is clamped to `[m/2, 2m]`
//! (signed by `m`) and the other set to `m − p`, which is then exact (Sterbenz), so the parts
//! sum to the parent exactly and [`restrict_sum`] returns `m_C` bit for bit. The clamp changes
//! nothing for amounts that keep the sign of their parent (mass, energy, volume); for signed
//! amounts (momentum) it limits a child's opposite-sign share to at most `|m|` — a sign change
//! inside one cell with a larger swing cannot be split exactly in floating point.
//!
//! # Piecewise-constant prolongation ([`prolong_constant`])
//!
//! Each child takes the coarse value: for volume fractions and other quantities where a
//! linear profile would create new mixed cells. Followed by [`restrict_average`] it is the
//! identity bit for bit (planar and r–z).
//!
//! # References
//! Volume-weighted restriction and conservative limited-linear prolongation are the standard
//! block-AMR transfer operators: M. J. Berger & P. Colella, "Local adaptive mesh refinement for
//! shock hydrodynamics", J. Comput. Phys. 82 (1989) 64–84. The monotonised central limiter is
//! B. van Leer, "Towards the ultimate conservative difference scheme IV", J. Comput. Phys. 23
//! (1977) 276–299; minmod is P. L. Roe, Annu. Rev. Fluid Mech. 18 (1986) 337–365. The joint
//! scaling to the neighbourhood's range follows T. J. Barth & D. C. Jespersen, AIAA paper
//! 89-0366 (1989). Sterbenz's lemma (`x − y` is exact for `y/2 ≤ x ≤ 2y`): P. H. Sterbenz,
//! *Floating-Point Computation* (Prentice-Hall, 1974); the round-off bounds use the standard
//! model of N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed. (SIAM,
//! 2002), ch. 2–4.

use serde::{Deserialize, Serialize};

use crate::geometry::{CoordSys, Geometry, LevelGeometry};
use crate::index::{IndexBox, IntVect};

/// Refinement ratio between consecutive levels.
const RATIO: i64 = 2;
/// Largest dimension the fixed-size per-cell scratch arrays hold.
const MAX_DIM: usize = 3;
/// Children of a coarse cell in [`MAX_DIM`] dimensions.
const MAX_CHILDREN: usize = 1 << MAX_DIM;
/// Shrinks the joint limiter factor so four roundings cannot push a value past its bound.
const LIMIT_SHRINK: f64 = 1.0 - 4.0 * f64::EPSILON;

// ---------------------------------------------------------------------------------------------
// Errors and field views
// ---------------------------------------------------------------------------------------------

/// Errors of the transfer operators (all detected before any value is written).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TransferError {
    /// A field slice does not have one value per cell of its box.
    #[error("a field over a box of {cells} cells was given {len} values")]
    LengthMismatch {
        /// Number of cells in the box.
        cells: u64,
        /// Length of the slice.
        len: usize,
    },
    /// Level 0 has no coarser level.
    #[error("level {fine_level} has no coarser level to transfer to or from")]
    NoCoarserLevel {
        /// The fine level that was passed.
        fine_level: u32,
    },
    /// A field's box does not contain all the cells the transfer reads or writes.
    #[error("the {operand} field's box {available} does not contain the cells {needed}")]
    NotCovered {
        /// Which field: `"coarse"` or `"fine"`.
        operand: &'static str,
        /// The box of cells needed \[cells\].
        needed: String,
        /// The field's box \[cells\].
        available: String,
    },
    /// The operators handle 1 to 3 dimensions.
    #[error("transfer operators support 1 to 3 dimensions, got {dim}")]
    UnsupportedDimension {
        /// The dimension requested.
        dim: usize,
    },
}

/// A read-only field over a (ghosted) box: one value per cell in the box's cell order, in the
/// caller's unit.
#[derive(Clone, Copy, Debug)]
pub struct Field<'a, const D: usize> {
    bx: IndexBox<D>,
    data: &'a [f64],
}

impl<'a, const D: usize> Field<'a, D> {
    /// Wraps `data`, the values over `bx` in cell order.
    ///
    /// # Errors
    /// [`TransferError::LengthMismatch`] unless `data.len()` equals the number of cells of `bx`.
    pub fn new(bx: IndexBox<D>, data: &'a [f64]) -> Result<Self, TransferError> {
        check_len(&bx, data.len())?;
        Ok(Self { bx, data })
    }

    /// The box the values cover \[cells\].
    #[inline]
    pub fn index_box(&self) -> IndexBox<D> {
        self.bx
    }

    /// The values, in the box's cell order.
    #[inline]
    pub fn data(&self) -> &'a [f64] {
        self.data
    }
}

/// A writable field over a (ghosted) box: one value per cell in the box's cell order, in the
/// caller's unit.
#[derive(Debug)]
pub struct FieldMut<'a, const D: usize> {
    bx: IndexBox<D>,
    data: &'a mut [f64],
}

impl<'a, const D: usize> FieldMut<'a, D> {
    /// Wraps `data`, the values over `bx` in cell order.
    ///
    /// # Errors
    /// [`TransferError::LengthMismatch`] unless `data.len()` equals the number of cells of `bx`.
    pub fn new(bx: IndexBox<D>, data: &'a mut [f64]) -> Result<Self, TransferError> {
        check_len(&bx, data.len())?;
        Ok(Self { bx, data })
    }

    /// The box the values cover \[cells\].
    #[inline]
    pub fn index_box(&self) -> IndexBox<D> {
        self.bx
    }

    /// The values, in the box's cell order.
    #[inline]
    pub fn data(&self) -> &[f64] {
        self.data
    }

    /// The values, mutably, in the box's cell order.
    #[inline]
    pub fn data_mut(&mut self) -> &mut [f64] {
        self.data
    }

    /// A read-only view of the same values.
    #[inline]
    pub fn as_field(&self) -> Field<'_, D> {
        Field {
            bx: self.bx,
            data: self.data,
        }
    }
}

fn check_len<const D: usize>(bx: &IndexBox<D>, len: usize) -> Result<(), TransferError> {
    let cells = bx.num_cells();
    if u64::try_from(len).ok() != Some(cells) {
        return Err(TransferError::LengthMismatch { cells, len });
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Limiters and the stencil helper
// ---------------------------------------------------------------------------------------------

/// Slope limiter of the linear prolongation, applied per axis to the one-sided differences
/// `δ₋`, `δ₊` and the central difference `δ₀` (per coarse cell in planar axes, per metre of
/// centroid distance on the r–z radial axis). Both return 0 unless `δ₋` and `δ₊` have the same
/// sign; the joint scaling described in the [module docs](crate::transfer) is applied afterwards in
/// either case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Limiter {
    /// Monotonised central (van Leer 1977): `minmod(2δ₋, 2δ₊, δ₀)`. Second-order on smooth
    /// data and least diffusive of the two.
    #[default]
    MonotonizedCentral,
    /// Minmod (Roe 1986): `minmod(δ₋, δ₊)`. Most dissipative, smallest slopes.
    Minmod,
}

impl Limiter {
    #[inline]
    fn limit(self, dm: f64, dp: f64, central: f64) -> f64 {
        if dm.is_nan() || dp.is_nan() {
            return f64::NAN;
        }
        let sign = if dm > 0.0 && dp > 0.0 {
            1.0
        } else if dm < 0.0 && dp < 0.0 {
            -1.0
        } else {
            return 0.0;
        };
        let mag = match self {
            Self::MonotonizedCentral => (2.0 * dm.abs()).min(2.0 * dp.abs()).min(central.abs()),
            Self::Minmod => dm.abs().min(dp.abs()),
        };
        sign * mag
    }
}

/// Prolongation scheme, for [`prolong_source_box`] and [`coarse_cells_needed`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Prolongation {
    /// Piecewise constant: reads only the parent of each fine cell.
    Constant,
    /// Limited linear: reads the parent and its face neighbours.
    Linear(Limiter),
}

/// The coarse cells (of level `l−1`) that prolonging into `fine_region` (cells of level `l`)
/// reads: the region coarsened by 2, grown by one cell on every side for
/// [`Prolongation::Linear`] (the slope stencil). Empty for an empty region.
pub fn prolong_source_box<const D: usize>(
    fine_region: &IndexBox<D>,
    scheme: Prolongation,
) -> IndexBox<D> {
    if fine_region.is_empty() {
        return IndexBox::new(fine_region.lo(), fine_region.lo());
    }
    let parents = fine_region.coarsen(RATIO);
    match scheme {
        Prolongation::Constant => parents,
        Prolongation::Linear(_) => parents.grow(1),
    }
}

/// The cells of the coarse block `coarse_block` that prolonging into `fine_region` reads, or
/// `None` if the block supplies none of them \[cells of level `l−1`\]. A ghost fill gathers
/// these from every overlapping coarse block into a scratch field covering
/// [`prolong_source_box`].
pub fn coarse_cells_needed<const D: usize>(
    fine_region: &IndexBox<D>,
    coarse_block: &IndexBox<D>,
    scheme: Prolongation,
) -> Option<IndexBox<D>> {
    prolong_source_box(fine_region, scheme).intersect(coarse_block)
}

// ---------------------------------------------------------------------------------------------
// Internal helpers
// ---------------------------------------------------------------------------------------------

/// Offsets of cells in a field slice, valid for cells already checked to lie in the box.
#[derive(Clone, Copy)]
struct Layout<const D: usize> {
    lo: IntVect<D>,
    stride: [usize; D],
}

impl<const D: usize> Layout<D> {
    fn of(bx: &IndexBox<D>) -> Self {
        let shape = bx.shape();
        let mut stride = [0usize; D];
        let mut s = 1usize;
        for d in 0..D {
            stride[d] = s;
            // The box's cell count equals a slice length, so the products fit a usize.
            s = s.saturating_mul(shape[d].unsigned_abs() as usize);
        }
        Self {
            lo: bx.lo(),
            stride,
        }
    }

    #[inline]
    fn offset(&self, c: IntVect<D>) -> usize {
        let mut k = 0usize;
        for d in 0..D {
            k += (c[d] - self.lo[d]) as usize * self.stride[d];
        }
        k
    }

    /// Offsets of the `2^D` children of a cell relative to child 0, child `k₀ + 2k₁ + 4k₂`.
    fn child_offsets(&self) -> [usize; MAX_CHILDREN] {
        let mut off = [0usize; MAX_CHILDREN];
        for (k, o) in off.iter_mut().enumerate().take(1 << D) {
            *o = (0..D)
                .filter(|d| (k >> d) & 1 == 1)
                .map(|d| self.stride[d])
                .sum();
        }
        off
    }
}

/// The child cell `2c + k` for child number `k`.
#[inline]
fn child<const D: usize>(c: IntVect<D>, k: usize) -> IntVect<D> {
    let mut f = c.refine(RATIO);
    for d in 0..D {
        f[d] += ((k >> d) & 1) as i64;
    }
    f
}

fn check_dim<const D: usize>() -> Result<(), TransferError> {
    if (1..=MAX_DIM).contains(&D) {
        Ok(())
    } else {
        Err(TransferError::UnsupportedDimension { dim: D })
    }
}

fn check_level(fine_level: u32) -> Result<(), TransferError> {
    if fine_level == 0 {
        Err(TransferError::NoCoarserLevel { fine_level })
    } else {
        Ok(())
    }
}

fn check_covered<const D: usize>(
    operand: &'static str,
    available: &IndexBox<D>,
    needed: &IndexBox<D>,
) -> Result<(), TransferError> {
    if available.contains_box(needed) {
        Ok(())
    } else {
        Err(TransferError::NotCovered {
            operand,
            needed: needed.to_string(),
            available: available.to_string(),
        })
    }
}

/// Pairwise sum of the `2^D` values, axis 0 pairs first (the order the extensive splits
/// invert).
#[inline]
fn pairwise_sum<const D: usize>(mut v: [f64; MAX_CHILDREN]) -> f64 {
    let mut n = 1usize << D;
    while n > 1 {
        n /= 2;
        for j in 0..n {
            v[j] = v[2 * j] + v[2 * j + 1];
        }
    }
    v[0]
}

/// Radial weights of the two radial children of coarse radial index `ic`, from the fine
/// cells' volumes: `w_big = fl(V_big/fl(V_lo + V_hi)) ∈ [½, 1]`, `w_small = 1 − w_big`
/// (exact). Falls back to ½ each for a coarse cell straddling `r = 0` (zero total volume,
/// not a physical cell).
#[derive(Clone, Copy)]
struct RadialWeights {
    w_lo: f64,
    w_hi: f64,
    hi_is_big: bool,
}

impl RadialWeights {
    #[inline]
    fn of<const D: usize>(fine: &LevelGeometry<D>, ic: i64) -> Self {
        let mut f = IntVect::<D>::ZERO;
        f[0] = RATIO * ic;
        let v_lo = fine.cell_volume(f);
        f[0] += 1;
        let v_hi = fine.cell_volume(f);
        let hi_is_big = v_hi.abs() >= v_lo.abs();
        let big = if hi_is_big { v_hi } else { v_lo };
        let mut w_big = big / (v_lo + v_hi);
        if !(0.5..=1.0).contains(&w_big) {
            w_big = 0.5;
        }
        let w_small = 1.0 - w_big;
        if hi_is_big {
            Self {
                w_lo: w_small,
                w_hi: w_big,
                hi_is_big,
            }
        } else {
            Self {
                w_lo: w_big,
                w_hi: w_small,
                hi_is_big,
            }
        }
    }
}

/// Distance between the centroids of two adjacent r–z cells of width `dr` \[m\] with midpoints
/// `ra`, `rb = ra + dr` \[m\]: `dr·(1 − dr²/(12 ra rb))` \[m\]. Falls back to `dr` if a midpoint
/// sits exactly on the axis (only for cells straddling `r = 0`).
#[inline]
fn centroid_spacing(dr: f64, ra: f64, rb: f64) -> f64 {
    let s = dr * (1.0 - dr * dr / (12.0 * ra * rb));
    if s.is_finite() && s > 0.0 {
        s
    } else {
        dr
    }
}

/// Per-coarse-cell limited linear reconstruction.
#[derive(Clone, Copy)]
struct LinearKernel<const D: usize> {
    limiter: Limiter,
    axisymmetric: bool,
    coarse: LevelGeometry<D>,
    fine: LevelGeometry<D>,
}

impl<const D: usize> LinearKernel<D> {
    /// Child values `out[k]` of coarse cell `c` with value `centre` and face neighbours
    /// `nbr[d] = [ρ(c − e_d), ρ(c + e_d)]`.
    #[inline]
    fn values(
        &self,
        c: IntVect<D>,
        centre: f64,
        nbr: &[[f64; 2]; D],
        out: &mut [f64; MAX_CHILDREN],
    ) {
        let n = 1usize << D;
        let (mut lo_b, mut hi_b) = (centre, centre);
        // Offsets per axis for the low and the high child.
        let mut off = [[0.0f64; 2]; D];
        for d in 0..D {
            let [m, p] = nbr[d];
            lo_b = lo_b.min(m).min(p);
            hi_b = hi_b.max(m).max(p);
            if self.axisymmetric && d == 0 {
                let dr = self.coarse.cell_size()[0];
                let r_m = self.coarse.center_coord(0, c[0] - 1);
                let r_0 = self.coarse.center_coord(0, c[0]);
                let r_p = self.coarse.center_coord(0, c[0] + 1);
                let h_m = centroid_spacing(dr, r_m, r_0);
                let h_p = centroid_spacing(dr, r_0, r_p);
                let g = self.limiter.limit(
                    (centre - m) / h_m,
                    (p - centre) / h_p,
                    (p - m) / (h_m + h_p),
                );
                let h = self.fine.cell_size()[0];
                let k_sp = centroid_spacing(
                    h,
                    self.fine.center_coord(0, RATIO * c[0]),
                    self.fine.center_coord(0, RATIO * c[0] + 1),
                );
                let w = RadialWeights::of(&self.fine, c[0]);
                let t = g * k_sp;
                off[0] = [-(w.w_hi * t), w.w_lo * t];
            } else {
                let s = self.limiter.limit(centre - m, p - centre, 0.5 * (p - m));
                let q = 0.25 * s;
                off[d] = [-q, q];
            }
        }
        // Child offsets, summed in axis order so mirror children get exact negatives.
        let mut e = [0.0f64; MAX_CHILDREN];
        let mut violated = false;
        for k in 0..n {
            let mut s = off[0][k & 1];
            for d in 1..D {
                s += off[d][(k >> d) & 1];
            }
            e[k] = s;
            let v = centre + s;
            out[k] = v;
            violated |= v > hi_b || v < lo_b;
        }
        if !violated {
            return;
        }
        let mut phi = 1.0f64;
        for &ek in &e[..n] {
            let ratio = if ek > 0.0 {
                (hi_b - centre) / ek
            } else if ek < 0.0 {
                (lo_b - centre) / ek
            } else {
                continue;
            };
            if ratio < phi {
                phi = ratio;
            }
        }
        let phi = phi * LIMIT_SHRINK;
        for k in 0..n {
            let mut v = centre + phi * e[k];
            // A no-op except under gradual underflow, where the bound argument does not hold.
            if v > hi_b {
                v = hi_b;
            } else if v < lo_b {
                v = lo_b;
            }
            out[k] = v;
        }
    }
}

/// Splits `m` into two parts that sum to `m` exactly, close to the intended `(a, b)`
/// (`a + b ≈ m`); see the module docs.
#[inline]
fn split_exact(m: f64, a: f64, b: f64) -> (f64, f64) {
    if !m.is_finite() {
        return (0.5 * m, 0.5 * m);
    }
    if m == 0.0 {
        return (m, m);
    }
    let positive = m > 0.0;
    let a_is_major = if positive { a >= b } else { a <= b };
    let major = if a_is_major { a } else { b };
    let (half, twice) = (0.5 * m, 2.0 * m);
    let p = if positive {
        major.max(half).min(twice)
    } else {
        major.min(half).max(twice)
    };
    let q = m - p;
    if a_is_major {
        (p, q)
    } else {
        (q, p)
    }
}

/// Distributes `m` over the `2^D` children so that [`pairwise_sum`] of the result is `m` bit
/// for bit, following the intended child amounts `intended`.
#[inline]
fn distribute_exact<const D: usize>(
    m: f64,
    intended: &[f64; MAX_CHILDREN],
    out: &mut [f64; MAX_CHILDREN],
) {
    let n = 1usize << D;
    // Stage s of the restriction tree holds 2^(D−s) partial sums at tree[start[s]..].
    let mut tree = [0.0f64; 2 * MAX_CHILDREN];
    let mut start = [0usize; MAX_DIM + 1];
    tree[..n].copy_from_slice(&intended[..n]);
    let mut len = n;
    for s in 0..D {
        let next = start[s] + len;
        for j in 0..len / 2 {
            tree[next + j] = tree[start[s] + 2 * j] + tree[start[s] + 2 * j + 1];
        }
        start[s + 1] = next;
        len /= 2;
    }
    let mut amt = [0.0f64; 2 * MAX_CHILDREN];
    amt[start[D]] = m;
    for s in (1..=D).rev() {
        for j in 0..(n >> s) {
            let lo = start[s - 1] + 2 * j;
            let (x, y) = split_exact(amt[start[s] + j], tree[lo], tree[lo + 1]);
            amt[lo] = x;
            amt[lo + 1] = y;
        }
    }
    out[..n].copy_from_slice(&amt[..n]);
}

/// Gathers the face neighbours of the coarse cell at offset `oc`.
#[inline]
fn neighbours<const D: usize>(data: &[f64], oc: usize, layout: &Layout<D>) -> [[f64; 2]; D] {
    std::array::from_fn(|d| [data[oc - layout.stride[d]], data[oc + layout.stride[d]]])
}

/// Validates a prolongation and returns the coarse cells to visit (empty: nothing to do).
fn prolong_setup<const D: usize>(
    fine_level: u32,
    coarse: &Field<'_, D>,
    fine: &FieldMut<'_, D>,
    region: &IndexBox<D>,
    scheme: Prolongation,
) -> Result<Option<IndexBox<D>>, TransferError> {
    check_dim::<D>()?;
    check_level(fine_level)?;
    if region.is_empty() {
        return Ok(None);
    }
    check_covered("fine", &fine.bx, region)?;
    check_covered("coarse", &coarse.bx, &prolong_source_box(region, scheme))?;
    Ok(Some(region.coarsen(RATIO)))
}

/// Writes the children values `vals` of coarse cell `c` that lie in `region`.
#[inline]
fn write_children<const D: usize>(
    c: IntVect<D>,
    vals: &[f64; MAX_CHILDREN],
    region: &IndexBox<D>,
    fine: &mut [f64],
    layout: &Layout<D>,
    child_off: &[usize; MAX_CHILDREN],
) {
    let n = 1usize << D;
    let f0 = c.refine(RATIO);
    if region.contains_box(&IndexBox::new(f0, f0 + RATIO)) {
        let base = layout.offset(f0);
        for k in 0..n {
            fine[base + child_off[k]] = vals[k];
        }
    } else {
        for k in 0..n {
            let f = child(c, k);
            if region.contains(f) {
                fine[layout.offset(f)] = vals[k];
            }
        }
    }
}

/// Validates a restriction.
fn restrict_setup<const D: usize>(
    fine_level: u32,
    fine: &Field<'_, D>,
    coarse: &FieldMut<'_, D>,
    region: &IndexBox<D>,
) -> Result<bool, TransferError> {
    check_dim::<D>()?;
    check_level(fine_level)?;
    if region.is_empty() {
        return Ok(false);
    }
    check_covered("coarse", &coarse.bx, region)?;
    check_covered("fine", &fine.bx, &region.refine(RATIO))?;
    Ok(true)
}

// ---------------------------------------------------------------------------------------------
// Restriction
// ---------------------------------------------------------------------------------------------

/// Restriction of an **intensive** field: each coarse cell of `region` (level
/// `fine_level − 1`) gets the volume-weighted mean `Σ V_f ρ_f / Σ V_f` of its `2^D` children
/// in `fine` (level `fine_level`), r-weighted in r–z (see the [module docs](crate::transfer) for the
/// evaluation). Unit: that of the field.
///
/// A constant field is returned bit for bit in planar and r–z geometry.
///
/// # Errors
/// [`TransferError::NoCoarserLevel`] for `fine_level == 0`; [`TransferError::NotCovered`] if
/// `coarse` does not contain `region` or `fine` does not contain its children;
/// [`TransferError::UnsupportedDimension`] unless `1 ≤ D ≤ 3`.
pub fn restrict_average<const D: usize>(
    geom: &Geometry<D>,
    fine_level: u32,
    fine: Field<'_, D>,
    coarse: &mut FieldMut<'_, D>,
    region: &IndexBox<D>,
) -> Result<(), TransferError> {
    if !restrict_setup(fine_level, &fine, coarse, region)? {
        return Ok(());
    }
    let (fl, cl) = (Layout::of(&fine.bx), Layout::of(&coarse.bx));
    let child_off = fl.child_offsets();
    let n = 1usize << D;
    match geom.coord() {
        CoordSys::Cartesian => {
            let scale = 0.5f64.powi(D as i32);
            for c in region.cells() {
                let base = fl.offset(c.refine(RATIO));
                let mut v = [0.0f64; MAX_CHILDREN];
                for k in 0..n {
                    v[k] = fine.data[base + child_off[k]];
                }
                coarse.data[cl.offset(c)] = pairwise_sum::<D>(v) * scale;
            }
        }
        CoordSys::Axisymmetric => {
            let flg = geom.level(fine_level);
            for c in region.cells() {
                let base = fl.offset(c.refine(RATIO));
                let w = RadialWeights::of(&flg, c[0]);
                // z-pair sums of the inner (k_r = 0) and outer (k_r = 1) children.
                let sig_lo = fine.data[base + child_off[0]] + fine.data[base + child_off[2]];
                let sig_hi = fine.data[base + child_off[1]] + fine.data[base + child_off[3]];
                let (big, small, w_small) = if w.hi_is_big {
                    (sig_hi, sig_lo, w.w_lo)
                } else {
                    (sig_lo, sig_hi, w.w_hi)
                };
                coarse.data[cl.offset(c)] = 0.5 * (big + w_small * (small - big));
            }
        }
    }
    Ok(())
}

/// Restriction of an **extensive** field: each coarse cell of `region` gets the sum of its
/// `2^D` children's amounts, summed pairwise (axis 0 pairs first, then axis 1, then axis 2).
/// Unit: that of the field (an amount per cell). The geometry is not needed; it is taken
/// for symmetry with the other operators and to validate `fine_level`.
///
/// # Errors
/// As [`restrict_average`].
pub fn restrict_sum<const D: usize>(
    _geom: &Geometry<D>,
    fine_level: u32,
    fine: Field<'_, D>,
    coarse: &mut FieldMut<'_, D>,
    region: &IndexBox<D>,
) -> Result<(), TransferError> {
    if !restrict_setup(fine_level, &fine, coarse, region)? {
        return Ok(());
    }
    let (fl, cl) = (Layout::of(&fine.bx), Layout::of(&coarse.bx));
    let child_off = fl.child_offsets();
    let n = 1usize << D;
    for c in region.cells() {
        let base = fl.offset(c.refine(RATIO));
        let mut v = [0.0f64; MAX_CHILDREN];
        for k in 0..n {
            v[k] = fine.data[base + child_off[k]];
        }
        coarse.data[cl.offset(c)] = pairwise_sum::<D>(v);
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Prolongation
// ---------------------------------------------------------------------------------------------

/// Piecewise-constant prolongation of an **intensive** field: every fine cell of `region`
/// (level `fine_level`) takes the value of its parent in `coarse` (level `fine_level − 1`).
/// Unit: that of the field. Reads [`prolong_source_box`]`(region, Constant)`.
///
/// # Errors
/// [`TransferError::NoCoarserLevel`] for `fine_level == 0`; [`TransferError::NotCovered`] if
/// `fine` does not contain `region` or `coarse` does not contain the parents;
/// [`TransferError::UnsupportedDimension`] unless `1 ≤ D ≤ 3`.
pub fn prolong_constant<const D: usize>(
    _geom: &Geometry<D>,
    fine_level: u32,
    coarse: Field<'_, D>,
    fine: &mut FieldMut<'_, D>,
    region: &IndexBox<D>,
) -> Result<(), TransferError> {
    let Some(parents) = prolong_setup(fine_level, &coarse, fine, region, Prolongation::Constant)?
    else {
        return Ok(());
    };
    let (fl, cl) = (Layout::of(&fine.bx), Layout::of(&coarse.bx));
    let child_off = fl.child_offsets();
    for c in parents.cells() {
        let vals = [coarse.data[cl.offset(c)]; MAX_CHILDREN];
        write_children(c, &vals, region, fine.data, &fl, &child_off);
    }
    Ok(())
}

/// Piecewise-constant prolongation of an **extensive** field: each parent's amount is shared
/// among its children in proportion to their volumes (equal shares `m/2^D` in planar
/// geometry, exactly), split so that the children sum to the parent bit for bit (see the
/// [module docs](crate::transfer)). Only the children inside `region` are written. Unit: that of the
/// field (an amount per cell).
///
/// # Errors
/// As [`prolong_constant`].
pub fn prolong_constant_extensive<const D: usize>(
    geom: &Geometry<D>,
    fine_level: u32,
    coarse: Field<'_, D>,
    fine: &mut FieldMut<'_, D>,
    region: &IndexBox<D>,
) -> Result<(), TransferError> {
    let Some(parents) = prolong_setup(fine_level, &coarse, fine, region, Prolongation::Constant)?
    else {
        return Ok(());
    };
    let (fl, cl) = (Layout::of(&fine.bx), Layout::of(&coarse.bx));
    let child_off = fl.child_offsets();
    let n = 1usize << D;
    let flg = geom.level(fine_level);
    let rz = geom.coord() == CoordSys::Axisymmetric;
    let scale = 0.5f64.powi(D as i32);
    for c in parents.cells() {
        let m = coarse.data[cl.offset(c)];
        let mut intended = [0.0f64; MAX_CHILDREN];
        if rz {
            let w = RadialWeights::of(&flg, c[0]);
            for k in 0..n {
                let wr = if k & 1 == 0 { w.w_lo } else { w.w_hi };
                intended[k] = 0.5 * wr * m;
            }
        } else {
            intended = [m * scale; MAX_CHILDREN];
        }
        let mut vals = [0.0f64; MAX_CHILDREN];
        distribute_exact::<D>(m, &intended, &mut vals);
        write_children(c, &vals, region, fine.data, &fl, &child_off);
    }
    Ok(())
}

/// Conservative limited linear prolongation of an **intensive** field into the fine cells of
/// `region` (level `fine_level`) from `coarse` (level `fine_level − 1`), which must cover
/// [`prolong_source_box`]`(region, Linear(_))`, i.e. the parents and their face neighbours.
/// Unit: that of the field.
///
/// Per coarse cell: limited slopes per axis, applied about the coarse cell's centroid
/// (r-weighted in r–z) with the children's centroids as evaluation points, then one joint
/// scaling so no child leaves the `[min, max]` of the parent and its face neighbours. The
/// children's volume-weighted mean equals the coarse value to round-off (bounds in the
/// [module docs](crate::transfer)); data linear in the coordinates (in `r` about the centroids in r–z)
/// are reproduced wherever the limiter is inactive.
///
/// # Errors
/// As [`prolong_constant`], with the grown source box.
pub fn prolong_linear<const D: usize>(
    geom: &Geometry<D>,
    fine_level: u32,
    limiter: Limiter,
    coarse: Field<'_, D>,
    fine: &mut FieldMut<'_, D>,
    region: &IndexBox<D>,
) -> Result<(), TransferError> {
    let scheme = Prolongation::Linear(limiter);
    let Some(parents) = prolong_setup(fine_level, &coarse, fine, region, scheme)? else {
        return Ok(());
    };
    let (fl, cl) = (Layout::of(&fine.bx), Layout::of(&coarse.bx));
    let child_off = fl.child_offsets();
    let kernel = LinearKernel {
        limiter,
        axisymmetric: geom.coord() == CoordSys::Axisymmetric,
        coarse: geom.level(fine_level - 1),
        fine: geom.level(fine_level),
    };
    let mut vals = [0.0f64; MAX_CHILDREN];
    for c in parents.cells() {
        let oc = cl.offset(c);
        let nbr = neighbours(coarse.data, oc, &cl);
        kernel.values(c, coarse.data[oc], &nbr, &mut vals);
        write_children(c, &vals, region, fine.data, &fl, &child_off);
    }
    Ok(())
}

/// Conservative limited linear prolongation of an **extensive** field (amount per cell). The
/// amounts are converted to densities `m/V` (planar: the amounts themselves, all volumes
/// being equal), prolonged as in [`prolong_linear`], turned back into intended child amounts
/// `V_f ρ_f`, and the parent's amount is split along them so that the children sum to it bit
/// for bit ([`restrict_sum`] returns the parent exactly). Only the children inside `region`
/// are written. Unit: that of the field.
///
/// # Errors
/// As [`prolong_linear`].
pub fn prolong_linear_extensive<const D: usize>(
    geom: &Geometry<D>,
    fine_level: u32,
    limiter: Limiter,
    coarse: Field<'_, D>,
    fine: &mut FieldMut<'_, D>,
    region: &IndexBox<D>,
) -> Result<(), TransferError> {
    let scheme = Prolongation::Linear(limiter);
    let Some(parents) = prolong_setup(fine_level, &coarse, fine, region, scheme)? else {
        return Ok(());
    };
    let (fl, cl) = (Layout::of(&fine.bx), Layout::of(&coarse.bx));
    let child_off = fl.child_offsets();
    let rz = geom.coord() == CoordSys::Axisymmetric;
    let (clg, flg) = (geom.level(fine_level - 1), geom.level(fine_level));
    let kernel = LinearKernel {
        limiter,
        axisymmetric: rz,
        coarse: clg,
        fine: flg,
    };
    let n = 1usize << D;
    let scale = 0.5f64.powi(D as i32);
    let mut dens = [0.0f64; MAX_CHILDREN];
    let mut intended = [0.0f64; MAX_CHILDREN];
    let mut vals = [0.0f64; MAX_CHILDREN];
    for c in parents.cells() {
        let oc = cl.offset(c);
        let m = coarse.data[oc];
        if rz {
            let density = |cell: IntVect<D>, o: usize| coarse.data[o] / clg.cell_volume(cell);
            let nbr: [[f64; 2]; D] = std::array::from_fn(|d| {
                let e = IntVect::unit(d);
                [
                    density(c - e, oc - cl.stride[d]),
                    density(c + e, oc + cl.stride[d]),
                ]
            });
            kernel.values(c, density(c, oc), &nbr, &mut dens);
            for k in 0..n {
                intended[k] = dens[k] * flg.cell_volume(child(c, k));
            }
        } else {
            let nbr = neighbours(coarse.data, oc, &cl);
            kernel.values(c, m, &nbr, &mut dens);
            for k in 0..n {
                intended[k] = dens[k] * scale;
            }
        }
        distribute_exact::<D>(m, &intended, &mut vals);
        write_children(c, &vals, region, fine.data, &fl, &child_off);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_is_exact_and_clamped() {
        // 0.1 + 0.2 ≠ 0.3 in floating point, but the split parts sum to m exactly.
        let m = 0.3;
        let (x, y) = split_exact(m, 0.1, 0.2);
        assert_eq!(y, 0.2);
        assert_eq!(x + y, m);
        assert_eq!(x, m - 0.2);
        // Opposite-sign share larger than |m|: clamped to (−m, 2m).
        assert_eq!(split_exact(1.0, -5.0, 6.0), (-1.0, 2.0));
        assert_eq!(split_exact(-1.0, -6.0, 5.0), (-2.0, 1.0));
        assert_eq!(split_exact(0.0, -5.0, 5.0), (0.0, 0.0));
    }

    #[test]
    fn limiters_by_hand() {
        // δ₋ = 1, δ₊ = 2, δ₀ = 1.5: MC = min(2, 4, 1.5) = 1.5; minmod = 1.
        assert_eq!(Limiter::MonotonizedCentral.limit(1.0, 2.0, 1.5), 1.5);
        assert_eq!(Limiter::Minmod.limit(1.0, 2.0, 1.5), 1.0);
        // δ₋ = 0.25, δ₊ = 4: MC = 2δ₋ = 0.5.
        assert_eq!(Limiter::MonotonizedCentral.limit(0.25, 4.0, 2.125), 0.5);
        assert_eq!(Limiter::MonotonizedCentral.limit(-1.0, 2.0, 0.5), 0.0);
        assert_eq!(Limiter::Minmod.limit(-1.0, -3.0, -2.0), -1.0);
    }

    #[test]
    fn centroid_spacing_matches_centroids() {
        // Axis cell [0, 1] and its neighbour [1, 2]: r̄ = 2/3 and 14/9, spacing 8/9; the
        // mirror ghost [−1, 0] has r̄ = −2/3, spacing to the axis cell 4/3.
        assert!((centroid_spacing(1.0, 0.5, 1.5) - 8.0 / 9.0).abs() <= f64::EPSILON);
        assert!((centroid_spacing(1.0, -0.5, 0.5) - 4.0 / 3.0).abs() <= f64::EPSILON);
        assert_eq!(centroid_spacing(1.0, 0.0, 1.0), 1.0);
    }
}
