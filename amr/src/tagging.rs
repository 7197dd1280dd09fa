//! Refinement tagging: per-cell criteria that mark where a block needs finer cells, a buffer
//! that widens the marks, and the reduction of a block's marks to one refine / keep /
//! derefine decision.
//!
//! The mesh knows nothing about materials, so every criterion works on plain scalar fields
//! (pressure, density, a volume fraction, …) supplied by the physics layer.
//!
//! # Data layout
//!
//! A field is a `&[f64]` over a *ghosted* box, in that box's cell order (axis 0 fastest, see
//! [`crate::index`]). A [`BlockLayout`] pairs the ghosted box with the box of cells to
//! evaluate — usually the block interior. Tags are written into a caller-provided
//! `&mut [Tag]` over the evaluated box, in its cell order; nothing here allocates.
//! Stencil criteria (Löhner, normalised gradient, interfaces) read the one-cell halo of each
//! evaluated cell, edges and corners included, so they need a ghost width of at least 1.
//!
//! Evaluating on the interior grown by `k` cells (possible with a ghost width of `k + 1`)
//! lets [`dilate_tags`] carry a feature in a neighbour's cells into this block; otherwise the
//! buffer stops at the block edge. [`decide_block`] then reduces only the interior cells.
//!
//! # Tags and the two-threshold (hysteresis) scheme
//!
//! Each criterion yields a value `v` per cell and has two thresholds `derefine ≤ refine`
//! ([`Thresholds`]). A cell is
//!
//! - [`Tag::Refine`] if `v > refine`: the block must be refined;
//! - [`Tag::Keep`] if `derefine < v ≤ refine`: the block keeps its level — it is neither
//!   refined nor coarsened because of this cell;
//! - [`Tag::Clear`] if `v ≤ derefine`: this cell does not object to coarsening.
//!
//! A non-finite value (NaN, ±∞) is classified [`Tag::Keep`]: a corrupt state neither triggers a
//! refinement cascade nor destroys data by coarsening. Tags are ordered
//! `Clear < Keep < Refine` and criteria *merge* into a tag array by taking the maximum, so
//! one array collects every criterion and every field (pressure and density, say). The band
//! between the two thresholds is the hysteresis: a feature that has just triggered refinement
//! (value above `refine`) must fall below the lower `derefine` before the block may coarsen,
//! so a value hovering near one threshold does not make a block flip level every regrid.
//! [`delay_derefine`] adds hysteresis in time (derefine only after several consecutive
//! requests).
//!
//! # References
//!
//! - R. Löhner, "An adaptive finite element scheme for transient problems in CFD",
//!   *Comput. Methods Appl. Mech. Eng.* 61 (1987) 323–338: the normalised second-derivative
//!   error estimator.
//! - B. Fryxell et al., "FLASH: an adaptive mesh hydrodynamics code for modeling
//!   astrophysical thermonuclear flashes", *ApJS* 131 (2000) 273: its finite-difference form on
//!   block-structured meshes, with the noise filter ε; the FLASH code's defaults are a filter
//!   of 0.01, refinement above 0.8 and derefinement below 0.2.
//! - A. Mignone et al., "The PLUTO code for adaptive mesh computations in astrophysical fluid
//!   dynamics", *ApJS* 198 (2012) 7: the axis-by-axis form that keeps only the `k = l` terms.
//! - J. M. Stone et al., "The Athena++ adaptive mesh refinement framework", *ApJS* 249 (2020) 4:
//!   the derefinement delay counter (`derefine_count`); its blast-wave example refines on the
//!   normalised pressure difference `|Δp|/p`.

use crate::geometry::LevelGeometry;
use crate::index::IndexBox;

/// Errors of the tagging routines: inconsistent array sizes or invalid parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TagError {
    /// A slice does not hold one value per cell of its box.
    #[error("{what} has {got} values but its box holds {expected} cells")]
    LengthMismatch {
        /// Which slice.
        what: &'static str,
        /// Cells in the box the slice must cover.
        expected: usize,
        /// Length of the slice.
        got: usize,
    },
    /// The evaluated box does not sit inside the ghosted box with the halo a criterion needs.
    #[error("criterion needs {needed} ghost cell(s) around the evaluated box, the layout has {available}")]
    GhostTooNarrow {
        /// Ghost width the criterion reads \[cells\].
        needed: i64,
        /// Smallest distance from the evaluated box to the ghosted box's edge \[cells\];
        /// negative if the evaluated box sticks out.
        available: i64,
    },
    /// A box that must lie inside another does not.
    #[error("{inner} is not inside {outer}")]
    NotContained {
        /// The box that should be inside.
        inner: &'static str,
        /// The box that should contain it.
        outer: &'static str,
    },
    /// A parameter is out of its valid range.
    #[error("{name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Name of the parameter.
        name: &'static str,
        /// The rejected value (in the parameter's documented unit).
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// The derefinement threshold exceeds the refinement threshold.
    #[error("derefine threshold {derefine} exceeds refine threshold {refine}")]
    InvertedThresholds {
        /// Refinement threshold (unit of the criterion).
        refine: f64,
        /// Derefinement threshold (unit of the criterion).
        derefine: f64,
    },
}

/// Number of cells of a box as a `usize`, saturating (an oversized box then fails the length
/// check instead of wrapping).
#[inline]
fn box_len<const D: usize>(b: &IndexBox<D>) -> usize {
    usize::try_from(b.num_cells()).unwrap_or(usize::MAX)
}

#[inline]
fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), TagError> {
    if expected == got {
        Ok(())
    } else {
        Err(TagError::LengthMismatch {
            what,
            expected,
            got,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Tags, thresholds, layout
// ---------------------------------------------------------------------------------------------

/// Refinement mark of one cell, ordered `Clear < Keep < Refine`; criteria merge by maximum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
#[repr(u8)]
pub enum Tag {
    /// No criterion holds this cell at its level: coarsening is allowed as far as it is
    /// concerned.
    #[default]
    Clear = 0,
    /// A criterion lies in its hysteresis band: neither refine nor coarsen.
    Keep = 1,
    /// A criterion exceeds its refinement threshold: refine the block.
    Refine = 2,
}

/// The two thresholds of one criterion, `derefine ≤ refine`, in the unit of the criterion's
/// value (dimensionless for the Löhner estimator, the normalised gradient and volume
/// fractions). See the module documentation for the classification.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    refine: f64,
    derefine: f64,
}

impl Thresholds {
    /// Thresholds for refinement (`v > refine`) and for allowing derefinement
    /// (`v ≤ derefine`); `refine == derefine` means no hysteresis band.
    ///
    /// # Errors
    /// [`TagError::InvalidParameter`] if either is not finite;
    /// [`TagError::InvertedThresholds`] if `derefine > refine`.
    pub fn new(refine: f64, derefine: f64) -> Result<Self, TagError> {
        for (name, value) in [
            ("refine threshold", refine),
            ("derefine threshold", derefine),
        ] {
            if !value.is_finite() {
                return Err(TagError::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        if derefine > refine {
            return Err(TagError::InvertedThresholds { refine, derefine });
        }
        Ok(Self { refine, derefine })
    }

    /// Refinement threshold (unit of the criterion).
    #[inline]
    pub fn refine(&self) -> f64 {
        self.refine
    }

    /// Derefinement threshold (unit of the criterion).
    #[inline]
    pub fn derefine(&self) -> f64 {
        self.derefine
    }

    /// The tag of a cell whose criterion value is `v`: `Refine` above `refine`, `Keep` in
    /// `(derefine, refine]` or if `v` is not finite, `Clear` at or below `derefine`.
    #[inline]
    pub fn classify(&self, v: f64) -> Tag {
        if !v.is_finite() {
            Tag::Keep
        } else if v > self.refine {
            Tag::Refine
        } else if v > self.derefine {
            Tag::Keep
        } else {
            Tag::Clear
        }
    }
}

/// Where a block's fields live and which of their cells to evaluate: a ghosted box (the extent
/// of every field slice) and an evaluated box inside it (usually the interior; the extent of
/// every tag or output slice).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockLayout<const D: usize> {
    ghosted: IndexBox<D>,
    cells: IndexBox<D>,
    ghost_width: i64,
    strides: [usize; D],
    ghosted_len: usize,
}

impl<const D: usize> BlockLayout<D> {
    /// A layout from the ghosted box of the field storage and the box of cells to evaluate.
    ///
    /// # Errors
    /// [`TagError::NotContained`] if `cells` is not inside `ghosted`.
    pub fn new(ghosted: IndexBox<D>, cells: IndexBox<D>) -> Result<Self, TagError> {
        if !ghosted.contains_box(&cells) {
            return Err(TagError::NotContained {
                inner: "evaluated box",
                outer: "ghosted box",
            });
        }
        let ghost_width = if cells.is_empty() {
            i64::MAX
        } else {
            (0..D)
                .map(|d| (cells.lo()[d] - ghosted.lo()[d]).min(ghosted.hi()[d] - cells.hi()[d]))
                .min()
                .unwrap_or(i64::MAX)
        };
        let shape = ghosted.shape();
        let mut strides = [0usize; D];
        let mut s = 1usize;
        for d in 0..D {
            strides[d] = s;
            s = s.saturating_mul(usize::try_from(shape[d]).unwrap_or(usize::MAX));
        }
        Ok(Self {
            ghosted,
            cells,
            ghost_width,
            strides,
            ghosted_len: box_len(&ghosted),
        })
    }

    /// The ghosted box every field slice covers \[cells\].
    #[inline]
    pub fn ghosted(&self) -> IndexBox<D> {
        self.ghosted
    }

    /// The evaluated box every tag or output slice covers \[cells\].
    #[inline]
    pub fn cells(&self) -> IndexBox<D> {
        self.cells
    }

    /// Smallest distance from the evaluated box to the edge of the ghosted box \[cells\]
    /// (`i64::MAX` for an empty evaluated box).
    #[inline]
    pub fn ghost_width(&self) -> i64 {
        self.ghost_width
    }

    /// Position in the ghosted storage of cell `c` of the evaluated box.
    #[inline]
    fn offset(&self, c: crate::index::IntVect<D>) -> usize {
        let lo = self.ghosted.lo();
        let mut i = 0usize;
        for d in 0..D {
            // Non-negative and in range: `c` lies in `cells ⊆ ghosted`.
            i += (c[d] - lo[d]) as usize * self.strides[d];
        }
        i
    }

    fn check_field(&self, what: &'static str, u: &[f64]) -> Result<(), TagError> {
        check_len(what, self.ghosted_len, u.len())
    }

    fn check_out(&self, what: &'static str, len: usize) -> Result<(), TagError> {
        check_len(what, box_len(&self.cells), len)
    }

    fn check_ghosts(&self, needed: i64) -> Result<(), TagError> {
        if self.ghost_width >= needed {
            Ok(())
        } else {
            Err(TagError::GhostTooNarrow {
                needed,
                available: self.ghost_width,
            })
        }
    }

    /// Calls `f(k, i)` for every evaluated cell: `k` its position in the evaluated box, `i` its
    /// position in the ghosted storage. Walks contiguous pencils along axis 0.
    #[inline]
    fn for_each(&self, mut f: impl FnMut(usize, usize)) {
        if D == 0 || self.cells.is_empty() {
            return;
        }
        let n0 = self.cells.shape()[0] as usize;
        let mut hi = self.cells.hi();
        hi[0] = self.cells.lo()[0] + 1;
        let mut k = 0;
        for row in IndexBox::new(self.cells.lo(), hi).cells() {
            let base = self.offset(row);
            for x in 0..n0 {
                f(k, base + x);
                k += 1;
            }
        }
    }
}

/// Merges `t` into `slot`, keeping the stronger tag.
#[inline]
fn merge(slot: &mut Tag, t: Tag) {
    if t > *slot {
        *slot = t;
    }
}

// ---------------------------------------------------------------------------------------------
// Löhner estimator
// ---------------------------------------------------------------------------------------------

/// Which second-derivative terms the Löhner estimator sums.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum LohnerForm {
    /// Only the `k = l` terms (axis-by-axis, as in PLUTO). An ideal step from 0 to 1 gives
    /// `E = 1/(1 + 3ε)` and `1/(1 + ε)` on its two sides when it lies along a grid diagonal,
    /// and the same to `O(ε²)` when it is normal to an axis, in 1-D, 2-D and 3-D alike, so one
    /// threshold means the same in every dimension. The default.
    #[default]
    Diagonal,
    /// All `k, l` pairs (Löhner's tensor form, as in FLASH). The mixed terms also detect
    /// curvature that has no `k = l` part (a saddle `u = xy`), but on this compact stencil
    /// their denominators carry the gradient *normal* to an axis-aligned front while their
    /// numerators vanish, so an ideal axis-aligned step gives only `E ≈ 0.70` in 2-D and
    /// `0.57` in 3-D: thresholds tuned for 1-D, such as FLASH's 0.8, miss such fronts.
    Full,
}

/// Parameters of the Löhner criterion: the stencil form, the noise filter ε (dimensionless)
/// and the refine/derefine thresholds on `E ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LohnerParams {
    form: LohnerForm,
    filter: f64,
    thresholds: Thresholds,
}

impl Default for LohnerParams {
    /// [`LohnerForm::Diagonal`], ε = 0.01, refine above 0.8, derefine below 0.2 (the FLASH
    /// defaults for filter and cut-offs).
    fn default() -> Self {
        Self {
            form: LohnerForm::Diagonal,
            filter: 0.01,
            thresholds: Thresholds {
                refine: 0.8,
                derefine: 0.2,
            },
        }
    }
}

impl LohnerParams {
    /// Parameters from the form, the noise filter ε ≥ 0 (dimensionless; 0.01 in FLASH) and the
    /// thresholds on `E`.
    ///
    /// # Errors
    /// [`TagError::InvalidParameter`] if ε is negative or not finite.
    pub fn new(form: LohnerForm, filter: f64, thresholds: Thresholds) -> Result<Self, TagError> {
        if !(filter.is_finite() && filter >= 0.0) {
            return Err(TagError::InvalidParameter {
                name: "Löhner filter",
                value: filter,
                reason: "must be finite and non-negative",
            });
        }
        Ok(Self {
            form,
            filter,
            thresholds,
        })
    }

    /// The stencil form.
    #[inline]
    pub fn form(&self) -> LohnerForm {
        self.form
    }

    /// The noise filter ε (dimensionless).
    #[inline]
    pub fn filter(&self) -> f64 {
        self.filter
    }

    /// The thresholds on `E` (dimensionless).
    #[inline]
    pub fn thresholds(&self) -> Thresholds {
        self.thresholds
    }
}

/// Second differences below this multiple of the round-off scale `Σ|coefficient|·|u|` are
/// indistinguishable from rounding of the data and the arithmetic (each value carries up to
/// ½ ulp, the differences a few more), so they count as zero. This makes `E` exactly 0 for a
/// linear field in any direction, and for a uniform field even with ε = 0.
const ROUNDOFF: f64 = 4.0 * f64::EPSILON;

#[inline(always)]
fn above_roundoff(n: f64, scale: f64) -> f64 {
    if n.abs() <= ROUNDOFF * scale {
        0.0
    } else {
        n
    }
}

/// The Löhner estimator at storage position `i` (see [`lohner_estimate`] for the formula).
#[inline(always)]
fn lohner_at<const D: usize>(u: &[f64], i: usize, s: &[usize; D], full: bool, eps: f64) -> f64 {
    let uc = u[i];
    let mut num = 0.0;
    let mut den = 0.0;
    for p in 0..D {
        let up = u[i + s[p]];
        let um = u[i - s[p]];
        let scale = up.abs() + 2.0 * uc.abs() + um.abs();
        let n = above_roundoff((up - uc) - (uc - um), scale);
        let d = (up - uc).abs() + (uc - um).abs() + eps * scale;
        num += n * n;
        den += d * d;
        if !full {
            continue;
        }
        for q in 0..D {
            if q == p {
                continue;
            }
            let app = u[i + s[p] + s[q]];
            let apm = u[i + s[p] - s[q]];
            let amp = u[i - s[p] + s[q]];
            let amm = u[i - s[p] - s[q]];
            // Undivided p-derivative at the half points i ± ½e_q (central in p, averaged in q).
            let g_hi = 0.25 * ((app - amp) + (up - um));
            let g_lo = 0.25 * ((up - um) + (apm - amm));
            let scale = 0.25 * (app.abs() + apm.abs() + amp.abs() + amm.abs());
            // Equal to g_hi − g_lo in exact arithmetic, written so the centre column cancels.
            let n = above_roundoff(0.25 * ((app - apm) - (amp - amm)), scale);
            let d = g_hi.abs() + g_lo.abs() + eps * scale;
            num += n * n;
            den += d * d;
        }
    }
    if !(num.is_finite() && den.is_finite()) {
        f64::NAN
    } else if den > 0.0 {
        // |n| ≤ d holds term by term in exact arithmetic; the clamp removes rounding excess.
        (num / den).sqrt().min(1.0)
    } else {
        // den = 0 only if every difference (and, with ε > 0, every value) vanishes: no
        // curvature.
        0.0
    }
}

/// Löhner's normalised second-derivative error estimator `E ∈ [0, 1]` of the scalar field `u`
/// (any unit; `E` is dimensionless) on every evaluated cell, written into `out` (one value per
/// cell of `layout.cells()`, in its cell order).
///
/// With `e_k` the unit index vector of axis `k`, `u_{±k} = u(i ± e_k)`,
/// `u_{±k±l} = u(i ± e_k ± e_l)` and ε the filter, the estimator at cell `i` is
///
/// ```text
/// E = sqrt( Σ_{k,l} N_kl² / Σ_{k,l} D_kl² )
///
/// k = l:  N_kk = u_{+k} − 2u_i + u_{−k}
///         D_kk = |u_{+k} − u_i| + |u_i − u_{−k}| + ε (|u_{+k}| + 2|u_i| + |u_{−k}|)
///
/// k ≠ l:  g_k^± = ¼ [ (u_{+k±l} − u_{−k±l}) + (u_{+k} − u_{−k}) ]
///         N_kl = g_k^+ − g_k^− = ¼ (u_{+k+l} − u_{+k−l} − u_{−k+l} + u_{−k−l})
///         D_kl = |g_k^+| + |g_k^−| + ε ¼ (|u_{+k+l}| + |u_{+k−l}| + |u_{−k+l}| + |u_{−k−l}|)
/// ```
///
/// `N_kl` is `∂²u/∂x_k∂x_l Δx_k Δx_l` by central differences and `g_k^±` is
/// `∂u/∂x_k Δx_k` at the half points `i ± ½e_l` (at the faces `i ± ½e_k` when `k = l`), so the
/// `Δx` factors of the continuous form cancel and no geometry is needed; on a uniform block the
/// result is the same in planar and r–z coordinates. The ε term weights `|u|` with the absolute
/// stencil coefficients and keeps small wiggles on a large background from registering.
/// [`LohnerForm::Diagonal`] sums only `k = l`, [`LohnerForm::Full`] all pairs. Since
/// `|N_kl| ≤ D_kl` term by term (triangle inequality), `E ≤ 1`; as also `|N_kl|` is at most
/// the filter's sum of `|u|`, `E ≤ 1/(1 + ε)` (reached on the low side of a step from 0);
/// `E = 0` where the denominator vanishes. A second difference within `4·ε_mach·Σ|coefficient·u|` of zero (round-off of the
/// data) counts as zero, so `E` is exactly 0 on linear fields. For smooth `u`,
/// `E = O(Δx)` where `|∇u|Δx` dominates the filter and `O(Δx²)` where `ε|u|` does; at an ideal
/// step `E ≈ 1`. A cell whose stencil holds a non-finite value (or whose squares overflow,
/// `|u| ≳ 10^150`) gets NaN.
///
/// # Errors
/// [`TagError::LengthMismatch`] if `u` or `out` has the wrong length;
/// [`TagError::GhostTooNarrow`] if the layout has no ghost cell around the evaluated box.
pub fn lohner_estimate<const D: usize>(
    u: &[f64],
    layout: &BlockLayout<D>,
    form: LohnerForm,
    filter: f64,
    out: &mut [f64],
) -> Result<(), TagError> {
    if !(filter.is_finite() && filter >= 0.0) {
        return Err(TagError::InvalidParameter {
            name: "Löhner filter",
            value: filter,
            reason: "must be finite and non-negative",
        });
    }
    layout.check_field("field", u)?;
    layout.check_out("estimator output", out.len())?;
    if layout.cells.is_empty() {
        return Ok(());
    }
    layout.check_ghosts(1)?;
    let s = layout.strides;
    let full = form == LohnerForm::Full;
    layout.for_each(|k, i| out[k] = lohner_at(u, i, &s, full, filter));
    Ok(())
}

/// Merges the Löhner criterion on `u` into `tags` (one per evaluated cell): the tag of each
/// cell is raised to `params.thresholds().classify(E)` with `E` from [`lohner_estimate`].
///
/// # Errors
/// As [`lohner_estimate`], with `tags` in place of `out`.
pub fn tag_lohner<const D: usize>(
    u: &[f64],
    layout: &BlockLayout<D>,
    params: &LohnerParams,
    tags: &mut [Tag],
) -> Result<(), TagError> {
    layout.check_field("field", u)?;
    layout.check_out("tag array", tags.len())?;
    if layout.cells.is_empty() {
        return Ok(());
    }
    layout.check_ghosts(1)?;
    let s = layout.strides;
    let full = params.form == LohnerForm::Full;
    let th = params.thresholds;
    layout.for_each(|k, i| {
        merge(
            &mut tags[k],
            th.classify(lohner_at(u, i, &s, full, params.filter)),
        );
    });
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Normalised gradient
// ---------------------------------------------------------------------------------------------

/// Parameters of the normalised-gradient criterion: the floor of the normalisation (in the
/// unit of the field) and the thresholds on the dimensionless gradient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradientParams {
    floor: f64,
    thresholds: Thresholds,
}

impl GradientParams {
    /// Parameters from the normalisation floor `floor > 0` (unit of the field: e.g. \[Pa\] for
    /// pressure, \[kg/m³\] for density; it keeps the ratio finite where the field crosses zero
    /// and makes weak disturbances of a near-zero field irrelevant) and the thresholds on the
    /// dimensionless gradient (Athena++'s blast test refines above 0.3).
    ///
    /// # Errors
    /// [`TagError::InvalidParameter`] if `floor` is not finite and positive.
    pub fn new(floor: f64, thresholds: Thresholds) -> Result<Self, TagError> {
        check_floor(floor)?;
        Ok(Self { floor, thresholds })
    }

    /// The normalisation floor (unit of the field).
    #[inline]
    pub fn floor(&self) -> f64 {
        self.floor
    }

    /// The thresholds on the normalised gradient (dimensionless).
    #[inline]
    pub fn thresholds(&self) -> Thresholds {
        self.thresholds
    }
}

fn check_floor(floor: f64) -> Result<(), TagError> {
    if floor.is_finite() && floor > 0.0 {
        Ok(())
    } else {
        Err(TagError::InvalidParameter {
            name: "gradient floor",
            value: floor,
            reason: "must be finite and positive",
        })
    }
}

#[inline(always)]
fn gradient_at<const D: usize>(u: &[f64], i: usize, s: &[usize; D], floor: f64) -> f64 {
    let uc = u[i];
    let mut g = 0.0f64;
    let mut finite = uc.is_finite();
    for p in 0..D {
        let (up, um) = (u[i + s[p]], u[i - s[p]]);
        finite &= up.is_finite() && um.is_finite();
        g = g.max((up - um).abs());
    }
    if finite {
        g / (2.0 * uc.abs().max(floor))
    } else {
        f64::NAN
    }
}

/// The normalised gradient `G = max_k |u_{+k} − u_{−k}| / (2 max(|u_i|, floor))`
/// (dimensionless; `floor` in the unit of `u`) on every evaluated cell, written into `out`.
/// `G` is the largest relative change of `u` per cell, `|∂u/∂x_k| Δx_k / |u|`, by central
/// differences; NaN if the stencil holds a non-finite value.
///
/// # Errors
/// [`TagError::InvalidParameter`] if `floor` is not finite and positive;
/// [`TagError::LengthMismatch`] if `u` or `out` has the wrong length;
/// [`TagError::GhostTooNarrow`] if the layout has no ghost cell around the evaluated box.
pub fn normalized_gradient<const D: usize>(
    u: &[f64],
    layout: &BlockLayout<D>,
    floor: f64,
    out: &mut [f64],
) -> Result<(), TagError> {
    check_floor(floor)?;
    layout.check_field("field", u)?;
    layout.check_out("gradient output", out.len())?;
    if layout.cells.is_empty() {
        return Ok(());
    }
    layout.check_ghosts(1)?;
    let s = layout.strides;
    layout.for_each(|k, i| out[k] = gradient_at(u, i, &s, floor));
    Ok(())
}

/// Merges the normalised-gradient criterion on `u` into `tags`: each tag is raised to
/// `params.thresholds().classify(G)` with `G` from [`normalized_gradient`].
///
/// # Errors
/// As [`normalized_gradient`], with `tags` in place of `out`.
pub fn tag_normalized_gradient<const D: usize>(
    u: &[f64],
    layout: &BlockLayout<D>,
    params: &GradientParams,
    tags: &mut [Tag],
) -> Result<(), TagError> {
    layout.check_field("field", u)?;
    layout.check_out("tag array", tags.len())?;
    if layout.cells.is_empty() {
        return Ok(());
    }
    layout.check_ghosts(1)?;
    let s = layout.strides;
    let th = params.thresholds;
    layout.for_each(|k, i| {
        merge(
            &mut tags[k],
            th.classify(gradient_at(u, i, &s, params.floor)),
        )
    });
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Material masks
// ---------------------------------------------------------------------------------------------

/// Merges a "material present" criterion into `tags`: each tag is raised to
/// `thresholds.classify(f)` with `f` the cell's volume fraction of that material
/// (dimensionless, over the ghosted box). E.g. refine where a projectile fraction exceeds
/// 10⁻⁶. No ghost cells are read.
///
/// # Errors
/// [`TagError::LengthMismatch`] if `fraction` or `tags` has the wrong length.
pub fn tag_material_present<const D: usize>(
    fraction: &[f64],
    layout: &BlockLayout<D>,
    thresholds: &Thresholds,
    tags: &mut [Tag],
) -> Result<(), TagError> {
    layout.check_field("volume-fraction field", fraction)?;
    layout.check_out("tag array", tags.len())?;
    layout.for_each(|k, i| merge(&mut tags[k], thresholds.classify(fraction[i])));
    Ok(())
}

fn check_fractions<const D: usize>(
    fractions: &[&[f64]],
    layout: &BlockLayout<D>,
) -> Result<(), TagError> {
    fractions
        .iter()
        .try_for_each(|f| layout.check_field("volume-fraction field", f))
}

/// Marks as [`Tag::Refine`] every mixed cell: one where two or more of the materials' volume
/// fractions `fractions[m]` (dimensionless, each over the ghosted box) exceed `min_fraction`
/// (dimensionless, in `[0, 1)`; e.g. 10⁻⁶ to ignore numerical dust). Other tags are left as
/// they are. No ghost cells are read.
///
/// # Errors
/// [`TagError::InvalidParameter`] if `min_fraction` is outside `[0, 1)`;
/// [`TagError::LengthMismatch`] if a fraction field or `tags` has the wrong length.
pub fn tag_mixed_cells<const D: usize>(
    fractions: &[&[f64]],
    layout: &BlockLayout<D>,
    min_fraction: f64,
    tags: &mut [Tag],
) -> Result<(), TagError> {
    if !(0.0..1.0).contains(&min_fraction) {
        return Err(TagError::InvalidParameter {
            name: "mixed-cell minimum fraction",
            value: min_fraction,
            reason: "must lie in [0, 1)",
        });
    }
    check_fractions(fractions, layout)?;
    layout.check_out("tag array", tags.len())?;
    layout.for_each(|k, i| {
        let present = fractions.iter().filter(|f| f[i] > min_fraction).count();
        if present >= 2 {
            tags[k] = Tag::Refine;
        }
    });
    Ok(())
}

/// Index of the material with the largest fraction at storage position `i` (the lowest index
/// on ties; NaN fractions are ignored), or `None` if there is none.
#[inline]
fn dominant(fractions: &[&[f64]], i: usize) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (m, f) in fractions.iter().enumerate() {
        let v = f[i];
        match best {
            _ if v.is_nan() => {}
            Some((_, b)) if v <= b => {}
            _ => best = Some((m, v)),
        }
    }
    best.map(|(m, _)| m)
}

/// Marks as [`Tag::Refine`] every cell whose dominant material (largest volume fraction,
/// lowest index on ties) differs from that of a face neighbour on any axis — both cells of
/// such a face, so a sharp planar interface gives one tagged layer on each side. Fractions are
/// dimensionless, each over the ghosted box; neighbours in the ghost layer count. Other tags
/// are left as they are.
///
/// # Errors
/// [`TagError::LengthMismatch`] if a fraction field or `tags` has the wrong length;
/// [`TagError::GhostTooNarrow`] if the layout has no ghost cell around the evaluated box.
pub fn tag_material_interfaces<const D: usize>(
    fractions: &[&[f64]],
    layout: &BlockLayout<D>,
    tags: &mut [Tag],
) -> Result<(), TagError> {
    check_fractions(fractions, layout)?;
    layout.check_out("tag array", tags.len())?;
    if layout.cells.is_empty() || fractions.len() < 2 {
        return Ok(());
    }
    layout.check_ghosts(1)?;
    let s = layout.strides;
    layout.for_each(|k, i| {
        let here = dominant(fractions, i);
        let changes = (0..D).any(|p| {
            dominant(fractions, i + s[p]) != here || dominant(fractions, i - s[p]) != here
        });
        if changes {
            tags[k] = Tag::Refine;
        }
    });
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Geometric regions
// ---------------------------------------------------------------------------------------------

/// A shape in physical space, coordinates in metres (r, z in r–z geometry, where a ball
/// centred on the axis is a sphere of revolution and a box is an annular cylinder).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape<const D: usize> {
    /// The axis-aligned box `lo ≤ x < hi` \[m\] (half-open, like the cells).
    Box {
        /// Low corner \[m\].
        lo: [f64; D],
        /// High corner \[m\].
        hi: [f64; D],
    },
    /// The closed ball `|x − center| ≤ radius` (a circle in 2-D, an interval in 1-D).
    Ball {
        /// Centre \[m\].
        center: [f64; D],
        /// Radius \[m\].
        radius: f64,
    },
}

impl<const D: usize> Shape<D> {
    fn validate(&self) -> Result<(), TagError> {
        let bad = |name, value, reason| {
            Err(TagError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        match self {
            Shape::Box { lo, hi } => {
                for d in 0..D {
                    if !(lo[d].is_finite() && hi[d].is_finite()) {
                        return bad(
                            "region box corner",
                            if lo[d].is_finite() { hi[d] } else { lo[d] },
                            "must be finite",
                        );
                    }
                    if hi[d] <= lo[d] {
                        return bad(
                            "region box upper corner",
                            hi[d],
                            "must exceed the lower corner on every axis",
                        );
                    }
                }
            }
            Shape::Ball { center, radius } => {
                if let Some(&c) = center.iter().find(|c| !c.is_finite()) {
                    return bad("region ball centre", c, "must be finite");
                }
                if !(radius.is_finite() && *radius > 0.0) {
                    return bad("region ball radius", *radius, "must be finite and positive");
                }
            }
        }
        Ok(())
    }

    /// True if the point `x` \[m\] lies in the shape.
    #[inline]
    pub fn contains_point(&self, x: &[f64; D]) -> bool {
        match self {
            Shape::Box { lo, hi } => (0..D).all(|d| lo[d] <= x[d] && x[d] < hi[d]),
            Shape::Ball { center, radius } => {
                let r2: f64 = (0..D).map(|d| (x[d] - center[d]).powi(2)).sum();
                r2 <= radius * radius
            }
        }
    }

    /// True if the shape and the box `[lo, hi]` \[m\] share a set of positive measure
    /// (touching along a face, edge or corner does not count). Containment either way counts.
    #[inline]
    pub fn overlaps_box(&self, lo: &[f64; D], hi: &[f64; D]) -> bool {
        match self {
            Shape::Box { lo: a, hi: b } => (0..D).all(|d| a[d] < hi[d] && lo[d] < b[d]),
            Shape::Ball { center, radius } => {
                // Distance from the centre to the nearest point of the box.
                let r2: f64 = (0..D)
                    .map(|d| (center[d] - center[d].clamp(lo[d], hi[d])).powi(2))
                    .sum();
                r2 < radius * radius
            }
        }
    }
}

/// What a geometric region does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RegionKind {
    /// Tag every cell whose centre lies in the shape for refinement while the cell's level is
    /// below the region's level, so the region is refined to that level. Does not limit other
    /// criteria.
    Refine,
    /// No block that overlaps the shape may be finer than the region's level (blocks finer
    /// than that must coarsen).
    Limit,
}

/// A geometric refinement region: a shape, what it does and its level (0 = coarsest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region<const D: usize> {
    shape: Shape<D>,
    kind: RegionKind,
    level: u32,
}

impl<const D: usize> Region<D> {
    /// A region: for [`RegionKind::Refine`], `level` is the level it refines to; for
    /// [`RegionKind::Limit`], the finest level allowed in blocks overlapping it.
    ///
    /// # Errors
    /// [`TagError::InvalidParameter`] for a non-finite coordinate, a box with `hi ≤ lo` on some
    /// axis, or a ball radius that is not finite and positive.
    pub fn new(shape: Shape<D>, kind: RegionKind, level: u32) -> Result<Self, TagError> {
        shape.validate()?;
        Ok(Self { shape, kind, level })
    }

    /// The shape (coordinates in metres).
    #[inline]
    pub fn shape(&self) -> &Shape<D> {
        &self.shape
    }

    /// What the region does.
    #[inline]
    pub fn kind(&self) -> RegionKind {
        self.kind
    }

    /// The region's level (0 = coarsest).
    #[inline]
    pub fn level(&self) -> u32 {
        self.level
    }
}

/// Merges the [`RegionKind::Refine`] regions into `tags` (one per cell of `cells`, a box of
/// level `geom.level_index()`): a cell whose centre (from `geom`) lies in such a region with
/// `geom.level_index() < region.level()` is tagged [`Tag::Refine`], and one at the region's
/// level at least [`Tag::Keep`], so that a regrid does not undo the refinement the region
/// asked for. [`RegionKind::Limit`] regions act per block through [`max_level_for_block`].
///
/// # Errors
/// [`TagError::LengthMismatch`] if `tags` does not hold one tag per cell of `cells`.
pub fn tag_regions<const D: usize>(
    regions: &[Region<D>],
    geom: &LevelGeometry<D>,
    cells: &IndexBox<D>,
    tags: &mut [Tag],
) -> Result<(), TagError> {
    check_len("tag array", box_len(cells), tags.len())?;
    let level = geom.level_index();
    let active = |r: &&Region<D>| r.kind == RegionKind::Refine && level <= r.level;
    if !regions.iter().any(|r| active(&r)) {
        return Ok(());
    }
    for (k, c) in cells.cells().enumerate() {
        let x = geom.cell_center(c);
        for r in regions.iter().filter(active) {
            if r.shape.contains_point(&x) {
                merge(
                    &mut tags[k],
                    if level < r.level {
                        Tag::Refine
                    } else {
                        Tag::Keep
                    },
                );
            }
        }
    }
    Ok(())
}

/// The finest level allowed for a block of level-`geom.level_index()` cells `interior`: the
/// minimum of `default` and the levels of the [`RegionKind::Limit`] regions whose shape
/// overlaps the block's physical extent (see [`Shape::overlaps_box`]). An empty block gets
/// `default`.
pub fn max_level_for_block<const D: usize>(
    regions: &[Region<D>],
    geom: &LevelGeometry<D>,
    interior: &IndexBox<D>,
    default: u32,
) -> u32 {
    if interior.is_empty() {
        return default;
    }
    let lo = std::array::from_fn(|d| geom.face_coord(d, interior.lo()[d]));
    let hi = std::array::from_fn(|d| geom.face_coord(d, interior.hi()[d]));
    regions
        .iter()
        .filter(|r| r.kind == RegionKind::Limit && r.shape.overlaps_box(&lo, &hi))
        .map(|r| r.level)
        .fold(default, u32::min)
}

// ---------------------------------------------------------------------------------------------
// Buffer and block decision
// ---------------------------------------------------------------------------------------------

/// Widens the tags by `n` cells in every direction, diagonals included: afterwards each cell
/// holds the strongest tag within Chebyshev distance `n` (a `(2n+1)^D` cube), so both
/// refinement and hysteresis ("keep") marks spread. `tags` holds one tag per cell of `cells`
/// in its cell order; the buffer is clipped at the edge of `cells`. In place, no allocation:
/// the cube is applied one axis at a time (a max filter is separable).
///
/// A buffer of at least (regrid interval × CFL number + 2) cells keeps a feature inside the
/// refined region between regrids.
///
/// # Errors
/// [`TagError::LengthMismatch`] if `tags` does not hold one tag per cell of `cells`.
pub fn dilate_tags<const D: usize>(
    tags: &mut [Tag],
    cells: &IndexBox<D>,
    n: usize,
) -> Result<(), TagError> {
    check_len("tag array", box_len(cells), tags.len())?;
    if n == 0 || cells.is_empty() {
        return Ok(());
    }
    let shape = cells.shape();
    let mut stride = 1usize;
    for d in 0..D {
        let len = shape[d] as usize;
        let outer = stride * len;
        let pencils = tags.len() / len;
        for p in 0..pencils {
            // Pencil p along axis d starts at the p-th position with zero coordinate on d.
            let start = (p / stride) * outer + p % stride;
            dilate_pencil(tags, start, stride, len, n);
        }
        stride = outer;
    }
    Ok(())
}

/// One-dimensional max filter of radius `n` over `len` tags at `start + j·stride`, in place.
/// `last[t]` is the largest position `≤ j + n` whose *original* tag is at least `t`; position
/// `j + n` is read before position `j` is overwritten, so originals are always seen.
fn dilate_pencil(tags: &mut [Tag], start: usize, stride: usize, len: usize, n: usize) {
    const LEVELS: [Tag; 2] = [Tag::Keep, Tag::Refine];
    let mut last: [Option<usize>; 2] = [None; 2];
    let see = |last: &mut [Option<usize>; 2], pos: usize, t: Tag| {
        for (slot, level) in last.iter_mut().zip(LEVELS) {
            if t >= level {
                *slot = Some(pos);
            }
        }
    };
    for j in 0..n.min(len) {
        see(&mut last, j, tags[start + j * stride]);
    }
    for j in 0..len {
        let ahead = j + n;
        if ahead < len {
            see(&mut last, ahead, tags[start + ahead * stride]);
        }
        let lo = j.saturating_sub(n);
        let mut t = Tag::Clear;
        for (slot, level) in last.iter().zip(LEVELS) {
            if slot.is_some_and(|q| q >= lo) {
                t = level;
            }
        }
        tags[start + j * stride] = t;
    }
}

/// The refinement decision for one block.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BlockAction {
    /// Some interior cell is tagged [`Tag::Refine`] and the block is below its maximum level.
    Refine,
    /// Neither: some cell is tagged (refine at the maximum level, or keep), or a derefinement
    /// is being delayed.
    Keep,
    /// No interior cell is tagged: the block may be coarsened (if its siblings agree and 2:1
    /// balance allows).
    Derefine,
    /// The block is finer than its maximum level and must be coarsened regardless of tags.
    MustDerefine,
}

/// Reduces a block's cell tags to a decision. `tags` covers `tag_box` (e.g. the interior, or
/// the interior grown into the ghost layers before [`dilate_tags`]); only cells of `interior`
/// are consulted. With `level` the block's level and `max_level` its finest allowed level
/// (from [`max_level_for_block`]):
///
/// - `level > max_level` → [`BlockAction::MustDerefine`];
/// - any [`Tag::Refine`] and `level < max_level` → [`BlockAction::Refine`];
/// - otherwise any tag other than [`Tag::Clear`] → [`BlockAction::Keep`];
/// - otherwise → [`BlockAction::Derefine`].
///
/// # Errors
/// [`TagError::LengthMismatch`] if `tags` does not cover `tag_box`;
/// [`TagError::NotContained`] if `interior` is not inside `tag_box`.
pub fn decide_block<const D: usize>(
    tags: &[Tag],
    tag_box: &IndexBox<D>,
    interior: &IndexBox<D>,
    level: u32,
    max_level: u32,
) -> Result<BlockAction, TagError> {
    check_len("tag array", box_len(tag_box), tags.len())?;
    if !tag_box.contains_box(interior) {
        return Err(TagError::NotContained {
            inner: "interior box",
            outer: "tag box",
        });
    }
    if level > max_level {
        return Ok(BlockAction::MustDerefine);
    }
    let layout = BlockLayout::new(*tag_box, *interior)?;
    let mut strongest = Tag::Clear;
    layout.for_each(|_, i| merge(&mut strongest, tags[i]));
    Ok(match strongest {
        Tag::Refine if level < max_level => BlockAction::Refine,
        Tag::Clear => BlockAction::Derefine,
        _ => BlockAction::Keep,
    })
}

/// Hysteresis in time: passes a [`BlockAction::Derefine`] through only once it has been
/// requested at `required` consecutive regrids (as Athena++'s `derefine_count`), returning
/// [`BlockAction::Keep`] before that. `streak` is the block's counter of consecutive requests
/// (start at 0); any other action resets it and passes through unchanged
/// ([`BlockAction::MustDerefine`] is never delayed). `required ≤ 1` means no delay.
pub fn delay_derefine(action: BlockAction, streak: &mut u32, required: u32) -> BlockAction {
    if action != BlockAction::Derefine {
        *streak = 0;
        return action;
    }
    *streak = streak.saturating_add(1);
    if *streak >= required {
        BlockAction::Derefine
    } else {
        BlockAction::Keep
    }
}
