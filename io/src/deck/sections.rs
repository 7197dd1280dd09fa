//! The sections a hydro run needs: `[mesh]`, `[boundaries]`, `[hydro]`, `[[regions]]` and
//! `[output]`, as validated SI types, and their resolution from the deck as written (defaults,
//! cross-references to materials and to the mesh dimension).
//!
//! Every check reports the key path of the value it rejects, so errors are located exactly like
//! those of deserialisation (see the parent module).

use super::input::{
    AmrInput, BoundariesInput, DiagnosticsInput, HydroInput, InflowInput, MeshInput, OutputInput,
    RawQuantity, RegionInput, SideInput,
};
use super::locate::Anchor;
use super::path::KeyPath;
use super::{Context, DeckError, DeckErrorKind, Material, Run};
use didymos_amr::CoordSys;
use didymos_physics::hydro::{Closure, HydroConfig};
use didymos_physics::shapes::{Shape, ShapeError, DEFAULT_SAMPLES};
use didymos_physics::strength::YieldAveraging;
use didymos_physics::units::{self, Dimension};
use serde::ser::SerializeStruct;
use serde::{Serialize, Serializer};

/// Largest number of cells per block per axis that the default block size uses.
pub const DEFAULT_BLOCK: i64 = 32;

/// Most materials a deck may define (the solver's per-cell material arrays are this long).
pub const MAX_MATERIALS: usize = 16;

/// Most sub-samples per axis a region may ask for (64² = 4096 evaluations per cut cell in 2-D).
pub const MAX_SAMPLES: u32 = 64;

/// The `[mesh]` section: the level-0 domain and its block layout.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mesh {
    /// Coordinate system: `"cartesian"` (default) or `"axisymmetric"` (2-D only: axis 0 is the
    /// radius r ≥ 0, axis 1 is z; volumes per radian).
    pub geometry: CoordSys,
    /// Low corner of the domain, m; one value per axis (its length is the mesh dimension).
    pub lo: Vec<f64>,
    /// High corner of the domain, m; `hi[d] > lo[d]`.
    pub hi: Vec<f64>,
    /// Level-0 cells per axis, ≥ 1.
    pub cells: Vec<i64>,
    /// Cells per block per axis; each divides the matching `cells`.
    pub block: Vec<i64>,
}

impl Mesh {
    /// Number of axes (1 or 2).
    pub fn dimension(&self) -> usize {
        self.lo.len()
    }

    /// Level-0 cell size per axis, m.
    pub fn cell_size(&self) -> Vec<f64> {
        self.lo
            .iter()
            .zip(&self.hi)
            .zip(&self.cells)
            .map(|((lo, hi), n)| (hi - lo) / *n as f64)
            .collect()
    }
}

/// Boundary condition of one side of the domain.
///
/// Deck form: a string for the plain kinds (`x_hi = "outflow"`), a table tagged
/// `type = "inflow"` for an inflow (`x_lo = { type = "inflow", material = "gas", ... }`). The
/// plain kinds may also be written as tables (`{ type = "outflow" }`).
#[derive(Clone, Debug, PartialEq)]
pub enum BoundarySide {
    /// A rigid wall or a symmetry plane; the r = 0 axis of an r–z mesh.
    Reflecting,
    /// Zero-gradient: material and waves leave freely.
    Outflow,
    /// Wraps onto the opposite side of the same axis (both sides must be periodic).
    Periodic,
    /// The medium beyond the side is the initial state there (the deck's regions at the
    /// ghost cells), which the waves leave into and which resists slow flow by its impedance
    /// (CTH's sound-speed boundary; a Lysmer–Kuhlemeyer dashpot): a half-space cut off.
    Absorbing,
    /// A prescribed state flows in.
    Inflow(InflowSpec),
}

impl BoundarySide {
    /// The kind as written in decks (`"outflow"`, `"inflow"`, ...).
    pub fn kind(&self) -> &'static str {
        match self {
            BoundarySide::Reflecting => "reflecting",
            BoundarySide::Outflow => "outflow",
            BoundarySide::Periodic => "periodic",
            BoundarySide::Absorbing => "absorbing",
            BoundarySide::Inflow(_) => "inflow",
        }
    }
}

impl Serialize for BoundarySide {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let BoundarySide::Inflow(f) = self else {
            return s.serialize_str(self.kind());
        };
        let n = 4 + [f.energy, f.temperature, f.pressure]
            .iter()
            .filter(|v| v.is_some())
            .count();
        let mut t = s.serialize_struct("inflow", n)?;
        t.serialize_field("type", "inflow")?;
        t.serialize_field("material", &f.material)?;
        t.serialize_field("density", &f.density)?;
        t.serialize_field("velocity", &f.velocity)?;
        for (key, v) in [
            ("energy", f.energy),
            ("temperature", f.temperature),
            ("pressure", f.pressure),
        ] {
            match v {
                Some(v) => t.serialize_field(key, &v)?,
                None => t.skip_field(key)?,
            }
        }
        t.end()
    }
}

/// A prescribed inflow state. At most one of `energy`, `temperature` and `pressure` is given;
/// with none, the material's EOS reference state at `density` is meant.
#[derive(Clone, Debug, PartialEq)]
pub struct InflowSpec {
    /// Name of the material flowing in (one of the deck's materials).
    pub material: String,
    /// Density, kg/m³ (default: the material's reference density).
    pub density: f64,
    /// Velocity, m/s, one component per mesh axis (zeros by default; empty only when the deck
    /// has no mesh to take the dimension from).
    pub velocity: Vec<f64>,
    /// Specific internal energy, J/kg.
    pub energy: Option<f64>,
    /// Temperature, K.
    pub temperature: Option<f64>,
    /// Pressure, Pa.
    pub pressure: Option<f64>,
}

/// The `[boundaries]` section: one condition per side. In r–z, x is r and y is z.
///
/// Every side defaults to outflow, except `x_lo` of an r–z mesh whose `lo[0]` is 0: that side is
/// the axis and is (and must be) reflecting. Sides beyond the mesh dimension are outflow and
/// unused.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BoundarySpec {
    /// Low side of axis 0 (x, or r in r–z).
    pub x_lo: BoundarySide,
    /// High side of axis 0.
    pub x_hi: BoundarySide,
    /// Low side of axis 1 (y, or z in r–z).
    pub y_lo: BoundarySide,
    /// High side of axis 1.
    pub y_hi: BoundarySide,
    /// Low side of axis 2 (3-D only).
    pub z_lo: BoundarySide,
    /// High side of axis 2 (3-D only).
    pub z_hi: BoundarySide,
}

impl Default for BoundarySpec {
    /// Outflow on every side.
    fn default() -> Self {
        Self {
            x_lo: BoundarySide::Outflow,
            x_hi: BoundarySide::Outflow,
            y_lo: BoundarySide::Outflow,
            y_hi: BoundarySide::Outflow,
            z_lo: BoundarySide::Outflow,
            z_hi: BoundarySide::Outflow,
        }
    }
}

impl BoundarySpec {
    /// The side of `axis` (0, 1, 2), its high side when `high`; `None` for an axis beyond 2.
    pub fn side(&self, axis: usize, high: bool) -> Option<&BoundarySide> {
        match (axis, high) {
            (0, false) => Some(&self.x_lo),
            (0, true) => Some(&self.x_hi),
            (1, false) => Some(&self.y_lo),
            (1, true) => Some(&self.y_hi),
            (2, false) => Some(&self.z_lo),
            (2, true) => Some(&self.z_hi),
            _ => None,
        }
    }

    /// The side with index `k` in the order of [`SIDE_KEYS`].
    fn by_index(&self, k: usize) -> &BoundarySide {
        self.side(k / 2, k % 2 == 1).unwrap_or(&self.z_hi)
    }

    fn side_mut(&mut self, k: usize) -> &mut BoundarySide {
        match k {
            0 => &mut self.x_lo,
            1 => &mut self.x_hi,
            2 => &mut self.y_lo,
            3 => &mut self.y_hi,
            4 => &mut self.z_lo,
            _ => &mut self.z_hi,
        }
    }
}

/// Deck keys of the sides, in the order axis 0 low, axis 0 high, axis 1 low, ...
pub(crate) const SIDE_KEYS: [&str; 6] = ["x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"];

/// The `[hydro]` section: scheme and time-step settings. Every key is optional; the defaults
/// are the solver's ([`HydroConfig::default`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HydroSpec {
    /// Mixed-cell closure: `"compressibility"` (default), `"equal_strain"` or
    /// `"pressure_equilibrium"`.
    pub closure: Closure,
    /// Yield of a cell that holds a strength-bearing material and others: `"all_materials"`
    /// (default; the volume-fraction average over every material, gas and void at Y = 0) or
    /// `"strength_bearing"` (over the strength-bearing materials only), CTH-like switches for
    /// like-for-like comparisons.
    pub mixed_cell_yield: YieldAveraging,
    /// Courant number on |u| + c per direction (dimensionless), in (0, 1); default 0.45.
    pub cfl: f64,
    /// Largest relative volume change of a cell in one cycle (dimensionless), in (0, 1);
    /// default 0.2.
    pub max_volume_change: f64,
    /// Largest ratio of consecutive time steps (dimensionless), ≥ 1; default 1.1.
    pub dt_growth: f64,
    /// First time step as a fraction of the CFL step (dimensionless), in (0, 1]; default 0.1.
    pub dt_start_fraction: f64,
    /// Volume fraction below which a material is passive in a cell (dimensionless), in
    /// [0, 0.01]; default 1e-6.
    pub passive_fraction: f64,
    /// Largest sound and flow speed of the background fill, m/s (> 0). When the deck does not
    /// set it, the largest initial speed of any region; `None` (no cap) when nothing moves.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fill_speed_cap: Option<f64>,
}

impl Default for HydroSpec {
    fn default() -> Self {
        let c = HydroConfig::default();
        Self {
            closure: c.sweep.closure,
            mixed_cell_yield: c.sweep.mixed_cell_yield,
            cfl: c.cfl,
            max_volume_change: c.max_volume_change,
            dt_growth: c.dt_growth,
            dt_start_fraction: c.dt_start_fraction,
            passive_fraction: c.sweep.passive_fraction,
            fill_speed_cap: None,
        }
    }
}

/// One `[[regions]]` entry: a material painted into a shape with an initial state. Regions
/// are painted in deck order, a later one on top of earlier ones; the first usually fills the
/// whole domain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Region {
    /// Name of the material (one of the deck's materials).
    pub material: String,
    /// Where the material goes; `None` is the whole domain.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geometry: Option<Shape>,
    /// Density, kg/m³ (default: the material's reference density, written out on reading).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Velocity, m/s, one component per mesh axis (u_r, u_z in r–z). Zeros by default; empty
    /// when `radial_velocity` is given instead.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub velocity: Vec<f64>,
    /// Speed along the unit vector from `radial_origin` to the point, m/s (negative: inward, as
    /// in the Noh problem). Excludes `velocity`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radial_velocity: Option<f64>,
    /// Origin of `radial_velocity`, m, one component per mesh axis (zeros by default; on the
    /// axis in r–z). Empty when `radial_velocity` is not given.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub radial_origin: Vec<f64>,
    /// Specific internal energy, J/kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<f64>,
    /// Temperature, K.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub temperature: Option<f64>,
    /// Pressure, Pa. At most one of `energy`, `temperature`, `pressure` and `deposit_energy` is
    /// given; with none, the material's EOS reference state at `density` is meant.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure: Option<f64>,
    /// Total internal energy of the region, J in the mesh's measure: per radian in r–z, per
    /// metre of the absent axis in planar 2-D, per square metre in 1-D (a Sedov blast).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deposit_energy: Option<f64>,
    /// Sub-samples per axis for cells the shape's surface cuts, 1 to [`MAX_SAMPLES`]; default
    /// [`DEFAULT_SAMPLES`].
    pub samples: u32,
}

/// The `[output]` section.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputSpec {
    /// Output directory (default `out/<run.name>`, written out on reading).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub directory: Option<String>,
    /// Simulated time between history rows, s (default: `end_time / 200` when the run has an
    /// end time and `history_cycles` is not given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub history_interval: Option<f64>,
    /// Simulated time between plotfiles, s (default: `end_time / 20` when the run has an end
    /// time and `plot_cycles` is not given; a plotfile is also written at the start and at
    /// the end).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plot_interval: Option<f64>,
    /// Simulated time between checkpoints, s (default: `end_time / 10` when
    /// `checkpoint_cycles` is not given; one more is written at the end). The run keeps the
    /// latest in `checkpoint.ckpt`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoint_interval: Option<f64>,
    /// Cycles between history rows (a row is written when either cadence is due).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub history_cycles: Option<u64>,
    /// Cycles between plotfiles (a plotfile is written when either cadence is due).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plot_cycles: Option<u64>,
    /// Cycles between checkpoints (a checkpoint is written when either cadence is due).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoint_cycles: Option<u64>,
}

/// Largest output cadence in cycles a deck may ask for.
pub const MAX_OUTPUT_CYCLES: i64 = 1_000_000_000;

/// Number of checkpoint intervals over a run when `checkpoint_interval` is not given.
pub const DEFAULT_CHECKPOINTS: f64 = 10.0;

/// Number of plotfile intervals over a run when `plot_interval` is not given.
pub const DEFAULT_PLOTFILES: f64 = 20.0;

/// Number of history rows over a run when `history_interval` is not given.
pub const DEFAULT_HISTORY_ROWS: f64 = 200.0;

/// `mesh.block` when the deck does not give it: the largest divisor of `n` not above
/// [`DEFAULT_BLOCK`] (`min(32, n)` whenever 32 divides `n` or `n` ≤ 32).
fn default_block(n: i64) -> i64 {
    (1..=DEFAULT_BLOCK.min(n))
        .rev()
        .find(|b| n % b == 0)
        .unwrap_or(1)
}

/// Smallest block a default may pick for more than [`DEFAULT_BLOCK`] cells: below it the ghost
/// layers around each block cost more than its cells.
const MIN_DEFAULT_BLOCK: i64 = 4;

/// Joins `names` as "`a`, `b`".
fn quoted_list<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The index of material `name`, or an error at `path` listing the deck's materials.
fn material_index(
    ctx: &Context<'_>,
    materials: &[Material],
    name: &str,
    path: &KeyPath,
) -> Result<usize, DeckError> {
    materials
        .iter()
        .position(|m| m.name == name)
        .ok_or_else(|| {
            let known = if materials.is_empty() {
                "this deck defines no [[materials]]".to_string()
            } else {
                format!(
                    "the deck's materials are {}",
                    quoted_list(materials.iter().map(|m| m.name.as_str()))
                )
            };
            ctx.error(
                DeckErrorKind::UnknownMaterial,
                path,
                Anchor::Value,
                format!("no material named `{name}`; {known}"),
            )
        })
}

/// What the components of a vector are called, for messages.
fn component_names(coord: CoordSys, dim: usize) -> &'static str {
    match (coord, dim) {
        (CoordSys::Axisymmetric, _) => "r, z",
        (_, 1) => "x",
        (_, 2) => "x, y",
        _ => "x, y, z",
    }
}

/// Checks that the array at `path` has one element per mesh axis.
fn check_len(
    ctx: &Context<'_>,
    path: &KeyPath,
    len: usize,
    mesh: &Mesh,
    what: &str,
) -> Result<(), DeckError> {
    let dim = mesh.dimension();
    if len == dim {
        return Ok(());
    }
    Err(ctx.error(
        DeckErrorKind::Mismatch,
        path,
        Anchor::Value,
        format!(
            "expected {dim} {what} component(s), one per axis of the {dim}-D mesh ({}), got {len}",
            component_names(mesh.geometry, dim)
        ),
    ))
}

/// Reads and checks `[mesh]`.
pub(super) fn mesh(ctx: &Context<'_>, m: MeshInput) -> Result<Mesh, DeckError> {
    use DeckErrorKind as K;
    let base = KeyPath::root().key("mesh");
    let dim = m.lo.len();
    let lo_path = base.key("lo");
    match dim {
        1 | 2 => {}
        0 => {
            return Err(ctx.error(
                K::Mismatch,
                &lo_path,
                Anchor::Value,
                "expected one value per axis (1 or 2 of them), got an empty array".to_string(),
            ))
        }
        3 => {
            return Err(ctx.error(
                K::Unsupported,
                &lo_path,
                Anchor::Value,
                "3-D arrives in a later release: this build runs 1-D and 2-D meshes (planar, \
                 or axisymmetric r–z); `lo` has 3 values"
                    .to_string(),
            ))
        }
        n => {
            return Err(ctx.error(
                K::Mismatch,
                &lo_path,
                Anchor::Value,
                format!("expected one value per axis (1 or 2 of them), got {n}"),
            ))
        }
    }
    let mut lengths = vec![("hi", m.hi.len()), ("cells", m.cells.len())];
    if let Some(b) = &m.block {
        lengths.push(("block", b.len()));
    }
    for (key, len) in lengths {
        if len != dim {
            return Err(ctx.error(
                K::Mismatch,
                &base.key(key),
                Anchor::Value,
                format!("expected {dim} value(s), one per axis as `lo` has, got {len}"),
            ));
        }
    }
    if m.geometry == CoordSys::Axisymmetric && dim != 2 {
        return Err(ctx.error(
            K::Mismatch,
            &base.key("geometry"),
            Anchor::Value,
            format!(
                "an axisymmetric (r–z) mesh is 2-D (axis 0 = r, axis 1 = z), but `lo` has \
                 {dim} value(s)"
            ),
        ));
    }
    for d in 0..dim {
        if m.hi[d] <= m.lo[d] {
            return Err(ctx.value_error(
                K::Unphysical,
                &base.key("hi").index(d),
                format!(
                    "expected hi > lo along axis {d}: lo = {} m, hi = {} m",
                    m.lo[d], m.hi[d]
                ),
            ));
        }
    }
    if m.geometry == CoordSys::Axisymmetric && m.lo[0] < 0.0 {
        return Err(ctx.value_error(
            K::Unphysical,
            &lo_path.index(0),
            format!(
                "an r–z mesh must not extend below the axis: lo[0] is the radius, expected \
                 r ≥ 0 (0 puts the axis on the boundary), got {} m",
                m.lo[0]
            ),
        ));
    }
    for (d, &n) in m.cells.iter().enumerate() {
        if n < 1 {
            return Err(ctx.error(
                K::Unphysical,
                &base.key("cells").index(d),
                Anchor::Value,
                format!("expected at least 1 cell along axis {d}, got {n}"),
            ));
        }
    }
    let block = match m.block {
        Some(block) => {
            for (d, (&b, &n)) in block.iter().zip(&m.cells).enumerate() {
                let path = base.key("block").index(d);
                if b < 1 {
                    return Err(ctx.error(
                        K::Unphysical,
                        &path,
                        Anchor::Value,
                        format!("expected at least 1 cell per block along axis {d}, got {b}"),
                    ));
                }
                if n % b != 0 {
                    return Err(ctx.error(
                        K::Mismatch,
                        &path,
                        Anchor::Value,
                        format!(
                            "a block of {b} cells does not divide the {n} cells along axis {d} \
                             (mesh.cells[{d}]): the block size must divide the cell count, \
                             e.g. {}",
                            default_block_at_most(n, b)
                        ),
                    ));
                }
            }
            block
        }
        None => {
            let mut block = Vec::with_capacity(dim);
            for (d, &n) in m.cells.iter().enumerate() {
                let b = default_block(n);
                if n > DEFAULT_BLOCK && b < MIN_DEFAULT_BLOCK {
                    return Err(ctx.error(
                        K::Mismatch,
                        &base.key("cells").index(d),
                        Anchor::Value,
                        format!(
                            "the default block size is the largest divisor of the cell count \
                             up to {DEFAULT_BLOCK}, and the {n} cells along axis {d} have no \
                             divisor from {MIN_DEFAULT_BLOCK} to {DEFAULT_BLOCK}: give \
                             `mesh.block`, or a cell count with such a divisor (e.g. {})",
                            (n / DEFAULT_BLOCK + 1) * DEFAULT_BLOCK
                        ),
                    ));
                }
                block.push(b);
            }
            block
        }
    };
    Ok(Mesh {
        geometry: m.geometry,
        lo: m.lo,
        hi: m.hi,
        cells: m.cells,
        block,
    })
}

/// The largest divisor of `n` not above `b` (a suggestion for a block that does not divide).
fn default_block_at_most(n: i64, b: i64) -> i64 {
    (1..=b.min(n)).rev().find(|d| n % d == 0).unwrap_or(1)
}

/// Reads and checks `[boundaries]` against the mesh (when there is one) and the materials.
pub(super) fn boundaries(
    ctx: &Context<'_>,
    input: BoundariesInput,
    mesh: Option<&Mesh>,
    materials: &[Material],
) -> Result<BoundarySpec, DeckError> {
    use DeckErrorKind as K;
    let base = KeyPath::root().key("boundaries");
    let rz = mesh.is_some_and(|m| m.geometry == CoordSys::Axisymmetric);
    let axis_on_boundary = rz && mesh.is_some_and(|m| m.lo[0] == 0.0);
    let mut spec = BoundarySpec::default();
    if axis_on_boundary {
        spec.x_lo = BoundarySide::Reflecting;
    }
    let mut given = [false; 6];
    for (k, side) in input.into_sides().into_iter().enumerate() {
        let Some(side) = side else { continue };
        let path = base.key(SIDE_KEYS[k]);
        let axis = k / 2;
        if let Some(m) = mesh {
            let dim = m.dimension();
            if axis >= dim {
                return Err(ctx.error(
                    K::Conflict,
                    &path,
                    Anchor::Key,
                    format!(
                        "the mesh is {dim}-D, so it has no `{}` side; its sides are {}",
                        SIDE_KEYS[k],
                        quoted_list(SIDE_KEYS[..2 * dim].iter().copied())
                    ),
                ));
            }
        }
        given[k] = true;
        *spec.side_mut(k) = match side {
            SideInput::Reflecting => BoundarySide::Reflecting,
            SideInput::Outflow => BoundarySide::Outflow,
            SideInput::Periodic => BoundarySide::Periodic,
            SideInput::Absorbing => BoundarySide::Absorbing,
            SideInput::Inflow(f) => BoundarySide::Inflow(inflow(ctx, &path, f, mesh, materials)?),
        };
    }
    if axis_on_boundary && spec.x_lo != BoundarySide::Reflecting {
        return Err(ctx.error(
            K::Conflict,
            &base.key("x_lo"),
            Anchor::Value,
            format!(
                "`x_lo` is the r = 0 axis of this r–z mesh (mesh.lo[0] = 0) and must be \
                 \"reflecting\", got \"{}\"",
                spec.x_lo.kind()
            ),
        ));
    }
    let naxes = mesh.map_or(3, Mesh::dimension);
    for axis in 0..naxes {
        let (lo, hi) = (2 * axis, 2 * axis + 1);
        let lo_p = *spec.by_index(lo) == BoundarySide::Periodic;
        let hi_p = *spec.by_index(hi) == BoundarySide::Periodic;
        if rz && axis == 0 && (lo_p || hi_p) {
            let k = if lo_p { lo } else { hi };
            return Err(ctx.error(
                K::Conflict,
                &base.key(SIDE_KEYS[k]),
                Anchor::Value,
                "the radius of an r–z mesh cannot be periodic".to_string(),
            ));
        }
        if lo_p != hi_p {
            let (k, other) = if lo_p { (lo, hi) } else { (hi, lo) };
            let other_kind = spec.by_index(other).kind();
            let how = if given[other] { "is" } else { "defaults to" };
            return Err(ctx.error(
                K::Mismatch,
                &base.key(SIDE_KEYS[k]),
                Anchor::Value,
                format!(
                    "a periodic `{}` needs `{} = \"periodic\"` too (the two sides wrap onto \
                     each other), but `{}` {how} \"{other_kind}\"",
                    SIDE_KEYS[k], SIDE_KEYS[other], SIDE_KEYS[other]
                ),
            ));
        }
    }
    Ok(spec)
}

/// Checks that at most one of the thermodynamic-state keys is given; `keys` are in deck-schema
/// order, with whether each is present.
fn at_most_one_state(
    ctx: &Context<'_>,
    base: &KeyPath,
    keys: &[(&'static str, bool)],
) -> Result<(), DeckError> {
    let mut present = keys.iter().filter(|(_, given)| *given).map(|(k, _)| *k);
    if let (Some(first), Some(second)) = (present.next(), present.next()) {
        return Err(ctx.error(
            DeckErrorKind::Conflict,
            &base.key(second),
            Anchor::Key,
            format!(
                "give at most one of {} (they all fix the thermodynamic state): `{first}` is \
                 already given",
                quoted_list(keys.iter().map(|(k, _)| *k))
            ),
        ));
    }
    Ok(())
}

/// Checks that a quantity, if given, is positive; `unit` is its SI unit for the message.
fn positive(
    ctx: &Context<'_>,
    path: &KeyPath,
    v: Option<f64>,
    what: &str,
    unit: &str,
) -> Result<(), DeckError> {
    match v {
        // Values are finite here (the unit adapters reject the rest).
        Some(t) if t <= 0.0 => Err(ctx.value_error(
            DeckErrorKind::Unphysical,
            path,
            format!("expected {what} > 0, got {t} {unit}"),
        )),
        _ => Ok(()),
    }
}

fn inflow(
    ctx: &Context<'_>,
    base: &KeyPath,
    f: InflowInput,
    mesh: Option<&Mesh>,
    materials: &[Material],
) -> Result<InflowSpec, DeckError> {
    let mat = material_index(ctx, materials, &f.material, &base.key("material"))?;
    positive(ctx, &base.key("density"), f.density, "a density", "kg/m^3")?;
    let density = f
        .density
        .unwrap_or_else(|| materials[mat].eos.reference_density());
    let velocity = match (f.velocity, mesh) {
        (Some(v), Some(m)) => {
            check_len(ctx, &base.key("velocity"), v.len(), m, "velocity")?;
            v
        }
        (Some(v), None) => {
            if v.is_empty() || v.len() > 3 {
                return Err(ctx.error(
                    DeckErrorKind::Mismatch,
                    &base.key("velocity"),
                    Anchor::Value,
                    format!("expected 1 to 3 velocity components, got {}", v.len()),
                ));
            }
            v
        }
        (None, Some(m)) => vec![0.0; m.dimension()],
        (None, None) => Vec::new(),
    };
    at_most_one_state(
        ctx,
        base,
        &[
            ("energy", f.energy.is_some()),
            ("temperature", f.temperature.is_some()),
            ("pressure", f.pressure.is_some()),
        ],
    )?;
    positive(
        ctx,
        &base.key("temperature"),
        f.temperature,
        "a temperature",
        "K",
    )?;
    Ok(InflowSpec {
        material: f.material,
        density,
        velocity,
        energy: f.energy,
        temperature: f.temperature,
        pressure: f.pressure,
    })
}

/// Reads and checks `[hydro]`; absent keys take the solver's defaults.
pub(super) fn hydro(ctx: &Context<'_>, h: HydroInput) -> Result<HydroSpec, DeckError> {
    let d = HydroSpec::default();
    let spec = HydroSpec {
        closure: h.closure.unwrap_or(d.closure),
        mixed_cell_yield: h.mixed_cell_yield.unwrap_or(d.mixed_cell_yield),
        cfl: h.cfl.unwrap_or(d.cfl),
        max_volume_change: h.max_volume_change.unwrap_or(d.max_volume_change),
        dt_growth: h.dt_growth.unwrap_or(d.dt_growth),
        dt_start_fraction: h.dt_start_fraction.unwrap_or(d.dt_start_fraction),
        passive_fraction: h.passive_fraction.unwrap_or(d.passive_fraction),
        fill_speed_cap: h.fill_speed_cap,
    };
    let open = |v: f64| v > 0.0 && v < 1.0;
    let cap = spec.fill_speed_cap.unwrap_or(1.0);
    let checks: [(&str, bool, &str, f64); 6] = [
        (
            "cfl",
            open(spec.cfl),
            "a Courant number in (0, 1)",
            spec.cfl,
        ),
        (
            "max_volume_change",
            open(spec.max_volume_change),
            "a relative volume change in (0, 1)",
            spec.max_volume_change,
        ),
        (
            "dt_growth",
            spec.dt_growth >= 1.0,
            "a time-step growth factor ≥ 1",
            spec.dt_growth,
        ),
        (
            "dt_start_fraction",
            spec.dt_start_fraction > 0.0 && spec.dt_start_fraction <= 1.0,
            "a fraction of the CFL step in (0, 1]",
            spec.dt_start_fraction,
        ),
        (
            "passive_fraction",
            (0.0..=0.01).contains(&spec.passive_fraction),
            "a volume fraction in [0, 0.01]",
            spec.passive_fraction,
        ),
        (
            "fill_speed_cap",
            cap > 0.0 && cap.is_finite(),
            "a speed > 0",
            cap,
        ),
    ];
    let base = KeyPath::root().key("hydro");
    for (key, ok, what, v) in checks {
        if !ok {
            return Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &base.key(key),
                format!("expected {what}, got {v}"),
            ));
        }
    }
    Ok(spec)
}

/// The deck key (relative to the shape table) an error of [`Shape::validate`] belongs to.
fn shape_field(e: &ShapeError) -> Option<&'static str> {
    match e {
        ShapeError::NonFinite { field }
        | ShapeError::NonPositive { field, .. }
        | ShapeError::ZeroDirection { field, .. } => Some(field),
        ShapeError::EmptyBox { .. } => Some("hi"),
        _ => None,
    }
}

/// Checks a region's shape for the mesh it is painted on: its own parameters, and the
/// conditions that depend on the dimension (a box non-empty and a half-space normal non-zero in
/// the mesh's coordinates).
fn check_shape(
    ctx: &Context<'_>,
    base: &KeyPath,
    shape: &Shape,
    dim: usize,
) -> Result<(), DeckError> {
    let dims_check = || -> Result<(), ShapeError> {
        shape.validate()?;
        match shape {
            Shape::Box { lo, hi } => {
                for axis in 0..dim {
                    if lo[axis] >= hi[axis] {
                        return Err(ShapeError::EmptyBox {
                            axis,
                            lo: lo[axis],
                            hi: hi[axis],
                        });
                    }
                }
                Ok(())
            }
            Shape::HalfSpace { normal, .. } if normal[..dim].iter().all(|v| *v == 0.0) => {
                Err(ShapeError::ZeroDirection {
                    field: "normal",
                    value: *normal,
                    dims: dim,
                })
            }
            _ => Ok(()),
        }
    };
    let Err(e) = dims_check() else {
        return Ok(());
    };
    let path = match (shape_field(&e), &e) {
        (Some(field), ShapeError::EmptyBox { axis, .. }) => {
            let element = base.key(field).index(*axis);
            if ctx.current_node(&element).is_some() {
                element
            } else {
                base.key(field)
            }
        }
        (Some(field), _) => base.key(field),
        (None, _) => base.clone(),
    };
    Err(ctx.value_error(DeckErrorKind::Unphysical, &path, e.to_string()))
}

/// Reads and checks `[[regions]]` against the mesh and the materials.
pub(super) fn regions(
    ctx: &Context<'_>,
    inputs: Vec<RegionInput>,
    mesh: Option<&Mesh>,
    materials: &[Material],
) -> Result<Vec<Region>, DeckError> {
    use DeckErrorKind as K;
    let Some(mesh) = mesh else {
        if inputs.is_empty() {
            return Ok(Vec::new());
        }
        return Err(ctx.error(
            K::MissingKey,
            &KeyPath::root().key("mesh"),
            Anchor::Parent,
            "[[regions]] are painted onto a mesh, and this deck has no [mesh] section".to_string(),
        ));
    };
    if inputs.is_empty() {
        return Err(ctx.error(
            K::MissingKey,
            &KeyPath::root().key("regions"),
            Anchor::Parent,
            "a run on a mesh needs at least one [[regions]] entry (the first usually fills the \
             domain with the background material)"
                .to_string(),
        ));
    }
    let dim = mesh.dimension();
    let rz = mesh.geometry == CoordSys::Axisymmetric;
    let mut out = Vec::with_capacity(inputs.len());
    for (i, r) in inputs.into_iter().enumerate() {
        let base = KeyPath::root().key("regions").index(i);
        let mat = material_index(ctx, materials, &r.material, &base.key("material"))?;
        if let Some(shape) = &r.geometry {
            check_shape(ctx, &base.key("geometry"), shape, dim)?;
        }
        positive(ctx, &base.key("density"), r.density, "a density", "kg/m^3")?;
        let density = r
            .density
            .unwrap_or_else(|| materials[mat].eos.reference_density());

        if let Some(v) = &r.velocity {
            check_len(ctx, &base.key("velocity"), v.len(), mesh, "velocity")?;
            if r.radial_velocity.is_some() {
                return Err(ctx.error(
                    K::Conflict,
                    &base.key("radial_velocity"),
                    Anchor::Key,
                    "give either `velocity` or `radial_velocity`, not both".to_string(),
                ));
            }
        }
        let radial_origin = match (&r.radial_origin, r.radial_velocity) {
            (Some(_), None) => {
                return Err(ctx.error(
                    K::Conflict,
                    &base.key("radial_origin"),
                    Anchor::Key,
                    "`radial_origin` goes only with `radial_velocity`".to_string(),
                ))
            }
            (Some(o), Some(_)) => {
                let path = base.key("radial_origin");
                check_len(ctx, &path, o.len(), mesh, "radial_origin")?;
                if rz && o[0] != 0.0 {
                    return Err(ctx.value_error(
                        K::Unphysical,
                        &path.index(0),
                        format!(
                            "in r–z the radial origin must lie on the axis (r = 0): about a \
                             point off the axis the flow would be a ring, not spherical; got \
                             r = {} m",
                            o[0]
                        ),
                    ));
                }
                o.clone()
            }
            (None, Some(_)) => vec![0.0; dim],
            (None, None) => Vec::new(),
        };
        let velocity = match (r.velocity, r.radial_velocity) {
            (Some(v), _) => v,
            (None, Some(_)) => Vec::new(),
            (None, None) => vec![0.0; dim],
        };

        at_most_one_state(
            ctx,
            &base,
            &[
                ("energy", r.energy.is_some()),
                ("temperature", r.temperature.is_some()),
                ("pressure", r.pressure.is_some()),
                ("deposit_energy", r.deposit_energy.is_some()),
            ],
        )?;
        positive(
            ctx,
            &base.key("temperature"),
            r.temperature,
            "a temperature",
            "K",
        )?;
        let deposit_energy = match &r.deposit_energy {
            Some(raw) => {
                let path = base.key("deposit_energy");
                let e = energy_in_measure(ctx, &path, raw, mesh)?;
                if e <= 0.0 {
                    return Err(ctx.value_error(
                        K::Unphysical,
                        &path,
                        format!(
                            "expected a deposited energy > 0, got {e} {}",
                            energy_unit(mesh)
                        ),
                    ));
                }
                Some(e)
            }
            None => None,
        };
        let samples = match r.samples {
            None => DEFAULT_SAMPLES,
            Some(s) => match u32::try_from(s) {
                Ok(s) if (1..=MAX_SAMPLES).contains(&s) => s,
                _ => {
                    return Err(ctx.error(
                        K::Unphysical,
                        &base.key("samples"),
                        Anchor::Value,
                        format!("expected 1 to {MAX_SAMPLES} sub-samples per axis, got {s}"),
                    ))
                }
            },
        };
        out.push(Region {
            material: r.material,
            geometry: r.geometry,
            density: Some(density),
            velocity,
            radial_velocity: r.radial_velocity,
            radial_origin,
            energy: r.energy,
            temperature: r.temperature,
            pressure: r.pressure,
            deposit_energy,
            samples,
        });
    }
    Ok(out)
}

/// SI unit of an energy in the mesh's measure, for messages.
fn energy_unit(mesh: &Mesh) -> &'static str {
    match (mesh.geometry, mesh.dimension()) {
        (CoordSys::Axisymmetric, _) => "J (per radian)",
        (_, 1) => "J/m^2",
        (_, 2) => "J/m",
        _ => "J",
    }
}

/// An energy in the mesh's measure: J per radian in r–z, J per metre of the absent axis in
/// planar 2-D, J per square metre in 1-D. A plain number is taken as SI; a string's unit must
/// have the matching dimension.
fn energy_in_measure(
    ctx: &Context<'_>,
    path: &KeyPath,
    raw: &RawQuantity,
    mesh: &Mesh,
) -> Result<f64, DeckError> {
    use DeckErrorKind as K;
    let text = match raw {
        RawQuantity::Number(v) => return Ok(*v),
        RawQuantity::Text(t) => t,
    };
    let planar_missing = match mesh.geometry {
        CoordSys::Axisymmetric => 0,
        CoordSys::Cartesian => 3 - mesh.dimension() as i8,
    };
    let expected = Dimension::new(1, 2 - planar_missing, -2, 0);
    let (what, example) = match (mesh.geometry, mesh.dimension()) {
        (CoordSys::Axisymmetric, _) => (
            "an energy per radian (J; in r–z the mesh's volumes are per radian, so divide a \
             total by 2π)",
            "\"1 MJ\"",
        ),
        (_, 1) => ("an energy per unit area (J/m^2, in 1-D)", "\"1 MJ/m^2\""),
        _ => (
            "an energy per unit length (J/m, in planar 2-D)",
            "\"1 MJ/m\"",
        ),
    };
    let Some((value, unit)) = split_number(text) else {
        return Err(ctx.error(
            K::WrongType,
            path,
            Anchor::Value,
            format!(
                "expected a number, optionally followed by a unit: `{text}` does not start with \
                 a number"
            ),
        ));
    };
    let (factor, dim) = units::parse_unit(unit)
        .map_err(|e| ctx.error(K::UnknownUnit, path, Anchor::Value, e.to_string()))?;
    if dim != expected {
        return Err(ctx.error(
            K::WrongUnit,
            path,
            Anchor::Value,
            format!(
                "`{}` is a {dim} quantity, but {what} is expected (for example {example}, or a \
                 plain number in {})",
                text.trim(),
                energy_unit(mesh)
            ),
        ));
    }
    let v = value * factor;
    if !v.is_finite() {
        return Err(ctx.error(
            K::Unphysical,
            path,
            Anchor::Value,
            format!("expected a finite energy, got `{text}`"),
        ));
    }
    Ok(v)
}

/// Splits `"5 MJ"` or `"5MJ/m"` into the number and the unit expression: the longest prefix
/// that reads as a number.
fn split_number(text: &str) -> Option<(f64, &str)> {
    let t = text.trim();
    t.char_indices()
        .map(|(i, _)| i)
        .chain(std::iter::once(t.len()))
        .filter(|&i| i > 0)
        .rev()
        .find_map(|i| t[..i].parse::<f64>().ok().map(|v| (v, i)))
        .map(|(v, i)| (v, t[i..].trim()))
}

/// Reads and checks `[output]`, filling in the directory and the history interval.
pub(super) fn output(
    ctx: &Context<'_>,
    o: OutputInput,
    run: &Run,
) -> Result<OutputSpec, DeckError> {
    let base = KeyPath::root().key("output");
    if let Some(dir) = &o.directory {
        if dir.trim().is_empty() {
            return Err(ctx.error(
                DeckErrorKind::WrongType,
                &base.key("directory"),
                Anchor::Value,
                "expected a non-empty directory name".to_string(),
            ));
        }
    }
    positive(
        ctx,
        &base.key("history_interval"),
        o.history_interval,
        "an interval",
        "s",
    )?;
    positive(
        ctx,
        &base.key("plot_interval"),
        o.plot_interval,
        "an interval",
        "s",
    )?;
    positive(
        ctx,
        &base.key("checkpoint_interval"),
        o.checkpoint_interval,
        "an interval",
        "s",
    )?;
    let cycles = |key: &str, v: Option<i64>| -> Result<Option<u64>, DeckError> {
        match v {
            Some(n) if !(1..=MAX_OUTPUT_CYCLES).contains(&n) => Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &base.key(key),
                format!("expected a number of cycles from 1 to {MAX_OUTPUT_CYCLES}, got {n}"),
            )),
            v => Ok(v.map(|n| n as u64)),
        }
    };
    let history_cycles = cycles("history_cycles", o.history_cycles)?;
    let plot_cycles = cycles("plot_cycles", o.plot_cycles)?;
    let checkpoint_cycles = cycles("checkpoint_cycles", o.checkpoint_cycles)?;
    // A cadence in cycles alone replaces the default cadence in time; both given, either
    // one that is due writes.
    let default_time = |given: Option<f64>, by_cycles: Option<u64>, n: f64| {
        given.or_else(|| {
            by_cycles
                .is_none()
                .then_some(run.end_time.map(|t| t / n))
                .flatten()
        })
    };
    Ok(OutputSpec {
        directory: Some(o.directory.unwrap_or_else(|| format!("out/{}", run.name))),
        history_interval: default_time(o.history_interval, history_cycles, DEFAULT_HISTORY_ROWS),
        plot_interval: default_time(o.plot_interval, plot_cycles, DEFAULT_PLOTFILES),
        checkpoint_interval: default_time(
            o.checkpoint_interval,
            checkpoint_cycles,
            DEFAULT_CHECKPOINTS,
        ),
        history_cycles,
        plot_cycles,
        checkpoint_cycles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_blocks_divide_the_cells() {
        // min(32, n) when 32 divides n or n ≤ 32; otherwise the largest divisor below 32.
        assert_eq!(default_block(64), 32);
        assert_eq!(default_block(20), 20);
        assert_eq!(default_block(1), 1);
        assert_eq!(default_block(100), 25);
        assert_eq!(default_block(96), 32);
        assert_eq!(default_block(37), 1);
        assert_eq!(default_block_at_most(64, 30), 16);
    }

    #[test]
    fn numbers_split_from_units() {
        assert_eq!(split_number("5 MJ"), Some((5.0, "MJ")));
        assert_eq!(split_number("2.5e3J/m"), Some((2500.0, "J/m")));
        assert_eq!(split_number(" 7 "), Some((7.0, "")));
        assert_eq!(split_number("MJ"), None);
    }
}

/// The `[amr]` section: adaptive refinement of the block mesh. Absent: no refinement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AmrSpec {
    /// Levels above the base mesh, 0 to 6 (0: a uniform mesh); default 0. The finest cell is
    /// the base cell over 2^max_level.
    pub max_level: u32,
    /// Cycles between regrids, ≥ 1; default 4.
    pub regrid_interval: u64,
    /// Cells by which tags are widened, 0 to 3; default 2.
    pub buffer: u32,
    /// Materials whose presence refines (default: none).
    pub refine_materials: Vec<String>,
    /// Refine at material interfaces; default true.
    pub interfaces: bool,
    /// Löhner estimator threshold on density and pressure above which a cell refines, in
    /// (0, 1]; default 0.8 (1 turns the shock criterion off).
    pub lohner_refine: f64,
    /// Löhner threshold below which a cell may coarsen, in [0, lohner_refine]; default 0.2.
    pub lohner_derefine: f64,
    /// Fields the shock criteria evaluate: `"density"`, `"pressure"`; default density.
    pub fields: Vec<String>,
    /// Refine cells holding more than one material; default false.
    pub mixed_cells: bool,
    /// Normalised-gradient threshold above which a cell refines, dimensionless; default off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gradient_refine: Option<f64>,
    /// Normalised-gradient threshold below which a cell may coarsen; default half the refine
    /// threshold.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gradient_derefine: Option<f64>,
    /// Highest level the shock criteria (Löhner, gradient) refine to, 0 to `max_level`;
    /// default `max_level`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shock_level: Option<u32>,
    /// Geometric regions.
    pub regions: Vec<AmrRegion>,
}

/// One `[[amr.regions]]` entry: a box (`lo`, `hi`, m) or a ball (`center`, m; `radius`, m)
/// that refines to `level` (`kind = "refine"`) or limits blocks overlapping it to `level`
/// (`kind = "limit"`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AmrRegion {
    /// `"refine"` or `"limit"`.
    pub kind: String,
    /// Level.
    pub level: u32,
    /// Low box corner, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lo: Option<Vec<f64>>,
    /// High box corner, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hi: Option<Vec<f64>>,
    /// Ball centre, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub center: Option<Vec<f64>>,
    /// Ball radius, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
}

impl Default for AmrSpec {
    fn default() -> Self {
        Self {
            max_level: 0,
            regrid_interval: 4,
            buffer: 2,
            refine_materials: Vec::new(),
            interfaces: true,
            lohner_refine: 0.8,
            lohner_derefine: 0.2,
            fields: vec!["density".into()],
            mixed_cells: false,
            gradient_refine: None,
            gradient_derefine: None,
            shock_level: None,
            regions: Vec::new(),
        }
    }
}

/// Reads and checks `[amr]`.
pub(super) fn amr(
    ctx: &Context<'_>,
    a: AmrInput,
    materials: &[Material],
) -> Result<AmrSpec, DeckError> {
    let d = AmrSpec::default();
    let base = KeyPath::root().key("amr");
    let int = |key: &str, v: Option<i64>, lo: i64, hi: i64, default: i64| {
        let v = v.unwrap_or(default);
        if v < lo || v > hi {
            return Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &base.key(key),
                format!("expected an integer from {lo} to {hi}, got {v}"),
            ));
        }
        Ok(v)
    };
    let max_level = int("max_level", a.max_level, 0, 6, d.max_level as i64)? as u32;
    let regrid_interval = int(
        "regrid_interval",
        a.regrid_interval,
        1,
        1_000_000,
        d.regrid_interval as i64,
    )? as u64;
    let buffer = int("buffer", a.buffer, 0, 3, d.buffer as i64)? as u32;
    let refine_materials = a.refine_materials.unwrap_or_default();
    for (k, name) in refine_materials.iter().enumerate() {
        if !materials.iter().any(|m| &m.name == name) {
            let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
            return Err(ctx.value_error(
                DeckErrorKind::UnknownMaterial,
                &base.key("refine_materials").index(k),
                format!("no material named `{name}`; the deck has {names:?}"),
            ));
        }
    }
    let lohner_refine = a.lohner_refine.unwrap_or(d.lohner_refine);
    let lohner_derefine = a.lohner_derefine.unwrap_or(d.lohner_derefine);
    if !(lohner_refine > 0.0 && lohner_refine <= 1.0) {
        return Err(ctx.value_error(
            DeckErrorKind::Unphysical,
            &base.key("lohner_refine"),
            format!("expected a threshold in (0, 1], got {lohner_refine}"),
        ));
    }
    if !(lohner_derefine >= 0.0 && lohner_derefine <= lohner_refine) {
        return Err(ctx.value_error(
            DeckErrorKind::Unphysical,
            &base.key("lohner_derefine"),
            format!("expected a threshold in [0, lohner_refine = {lohner_refine}], got {lohner_derefine}"),
        ));
    }
    let fields = a.fields.unwrap_or(d.fields);
    for (k, f) in fields.iter().enumerate() {
        if f != "density" && f != "pressure" {
            return Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &base.key("fields").index(k),
                format!("expected \"density\" or \"pressure\", got \"{f}\""),
            ));
        }
    }
    let gradient = match (a.gradient_refine, a.gradient_derefine) {
        (None, None) => None,
        (Some(r), dr) => {
            let dr = dr.unwrap_or(0.5 * r);
            if !(r > 0.0 && r.is_finite()) {
                return Err(ctx.value_error(
                    DeckErrorKind::Unphysical,
                    &base.key("gradient_refine"),
                    format!("expected a threshold > 0, got {r}"),
                ));
            }
            if !(dr >= 0.0 && dr <= r) {
                return Err(ctx.value_error(
                    DeckErrorKind::Unphysical,
                    &base.key("gradient_derefine"),
                    format!("expected a threshold in [0, gradient_refine = {r}], got {dr}"),
                ));
            }
            Some((r, dr))
        }
        (None, Some(_)) => {
            return Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &base.key("gradient_derefine"),
                "gradient_derefine needs gradient_refine".to_string(),
            ))
        }
    };
    let mut regions = Vec::with_capacity(a.regions.len());
    for (k, r) in a.regions.into_iter().enumerate() {
        let at = base.key("regions").index(k);
        if r.kind != "refine" && r.kind != "limit" {
            return Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &at.key("kind"),
                format!("expected \"refine\" or \"limit\", got \"{}\"", r.kind),
            ));
        }
        if r.level < 0 || r.level > max_level as i64 {
            return Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &at.key("level"),
                format!(
                    "expected a level from 0 to max_level = {max_level}, got {}",
                    r.level
                ),
            ));
        }
        let (lo, hi, center, radius) = match (r.lo, r.hi, r.center, r.radius) {
            (Some(lo), Some(hi), None, None) => {
                if lo.len() != hi.len() || lo.iter().zip(&hi).any(|(a, b)| b <= a) {
                    return Err(ctx.value_error(
                        DeckErrorKind::Unphysical,
                        &at.key("hi"),
                        "expected a corner above `lo` on every axis".to_string(),
                    ));
                }
                (Some(lo), Some(hi), None, None)
            }
            (None, None, Some(c), Some(radius)) => {
                if !(radius > 0.0 && radius.is_finite()) {
                    return Err(ctx.value_error(
                        DeckErrorKind::Unphysical,
                        &at.key("radius"),
                        format!("expected a length > 0, got {radius} m"),
                    ));
                }
                (None, None, Some(c), Some(radius))
            }
            _ => {
                return Err(ctx.value_error(
                    DeckErrorKind::Unphysical,
                    &at,
                    "expected a box (`lo` and `hi`) or a ball (`center` and `radius`)".to_string(),
                ))
            }
        };
        regions.push(AmrRegion {
            kind: r.kind,
            level: r.level as u32,
            lo,
            hi,
            center,
            radius,
        });
    }
    let shock_level = match a.shock_level {
        Some(l) => Some(int("shock_level", Some(l), 0, max_level as i64, 0)? as u32),
        None => None,
    };
    Ok(AmrSpec {
        shock_level,
        max_level,
        regrid_interval,
        buffer,
        refine_materials,
        interfaces: a.interfaces.unwrap_or(d.interfaces),
        lohner_refine,
        lohner_derefine,
        fields,
        mixed_cells: a.mixed_cells.unwrap_or(d.mixed_cells),
        gradient_refine: gradient.map(|g| g.0),
        gradient_derefine: gradient.map(|g| g.1),
        regions,
    })
}

/// The `[diagnostics]` section: the impact diagnostics of the history (crater by both
/// finders, β by its three definitions, ejected mass). Absent: the history has none of them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiagnosticsSpec {
    /// The pre-impact target surface along the impact axis (the last mesh axis, z), m. The
    /// impact runs along −z.
    pub surface: f64,
    /// The materials that make up the target (the crater is the cavity in them).
    pub target: Vec<String>,
    /// Target volume fraction (of a cell's part below the surface) at which a cell counts as
    /// filled, in (0, 1); default 0.5.
    pub threshold: f64,
    /// Height above the surface of the plane whose upward crossings give the plane-crossing
    /// β, m (default: the volume-equivalent sphere radius of the impactor, all non-target
    /// non-fill material at the start; written out on reading only when given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ejecta_plane: Option<f64>,
    /// Peak-pressure stations, one point (m, one coordinate per mesh axis) each (default: ten
    /// points 0.5–5 cm below the impact point on the axis and ten on the 45° line, as in the
    /// code comparison; written out on reading only when given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stations: Option<Vec<Vec<f64>>>,
}

/// Reads and checks `[diagnostics]`.
pub(super) fn diagnostics(
    ctx: &Context<'_>,
    d: Option<DiagnosticsInput>,
    mesh: Option<&Mesh>,
    materials: &[Material],
) -> Result<Option<DiagnosticsSpec>, DeckError> {
    let Some(d) = d else {
        return Ok(None);
    };
    let base = KeyPath::root().key("diagnostics");
    if d.target.is_empty() {
        return Err(ctx.value_error(
            DeckErrorKind::Unphysical,
            &base.key("target"),
            "expected at least one target material".to_string(),
        ));
    }
    for (k, name) in d.target.iter().enumerate() {
        match materials.iter().find(|m| &m.name == name) {
            None => {
                let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
                return Err(ctx.value_error(
                    DeckErrorKind::UnknownMaterial,
                    &base.key("target").index(k),
                    format!("no material named `{name}`; the deck has {names:?}"),
                ));
            }
            Some(m) if m.background => {
                return Err(ctx.value_error(
                    DeckErrorKind::Unphysical,
                    &base.key("target").index(k),
                    format!("`{name}` is the background fill, which cannot be the target"),
                ));
            }
            Some(_) => {}
        }
    }
    let threshold = d.threshold.unwrap_or(0.5);
    if !(threshold > 0.0 && threshold < 1.0) {
        return Err(ctx.value_error(
            DeckErrorKind::Unphysical,
            &base.key("threshold"),
            format!("expected a volume fraction in (0, 1), got {threshold}"),
        ));
    }
    if let Some(h) = d.ejecta_plane {
        if h.is_nan() || h <= 0.0 {
            return Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &base.key("ejecta_plane"),
                format!("expected a height above the surface > 0 m, got {h} m"),
            ));
        }
    }
    if let Some(mesh) = mesh {
        let z = mesh.lo.len() - 1;
        if !(d.surface > mesh.lo[z] && d.surface < mesh.hi[z]) {
            return Err(ctx.value_error(
                DeckErrorKind::Unphysical,
                &base.key("surface"),
                format!(
                    "expected a height inside the mesh, {} to {} m along its last axis, got {} m",
                    mesh.lo[z], mesh.hi[z], d.surface
                ),
            ));
        }
    }
    let stations = match d.stations {
        None => None,
        Some(points) => {
            let dims = mesh.map_or(0, |m| m.lo.len());
            let mut out = Vec::with_capacity(points.len());
            for (k, p) in points.into_iter().enumerate() {
                if dims > 0 && p.0.len() != dims {
                    return Err(ctx.value_error(
                        DeckErrorKind::WrongType,
                        &base.key("stations").index(k),
                        format!(
                            "expected a point with {dims} coordinates (one per mesh axis), got {}",
                            p.0.len()
                        ),
                    ));
                }
                out.push(p.0);
            }
            Some(out)
        }
    };
    Ok(Some(DiagnosticsSpec {
        surface: d.surface,
        target: d.target,
        threshold,
        ejecta_plane: d.ejecta_plane,
        stations,
    }))
}
