//! One directional sweep on a pencil of cells: a Lagrangian step followed by a remap back to
//! the Eulerian cells.
//!
//! The scheme is the cell-centred Lagrange + remap Godunov method (Benson 1992, Comput. Methods
//! Appl. Mech. Eng. 99, 235; the RAGE/PPMLR lineage, Colella & Woodward 1984 J. Comput. Phys.
//! 54, 174): limited linear reconstruction with a Hancock half-step predictor in Lagrangian form
//! (van Leer 1979; Toro 2009 §14.4), the two-shock Riemann solver of Dukowicz (1985) returning
//! the face velocity and pressure, an exactly conservative Lagrangian update of momentum and
//! total energy, a mixed-cell closure sharing the volume change among materials, and a remap of
//! per-material volume, mass and energy through the swept face volumes, with interface
//! reconstruction in mixed donor cells (Youngs 1982). Kinetic energy lost by the momentum remap
//! is returned to the materials as heat, so total energy is conserved to round-off.
//!
//! The kernel is one-dimensional and knows nothing of blocks: the caller gathers a pencil
//! (a line of cells with `NG` ghosts at each end) along the sweep direction, calls [`sweep`],
//! and scatters the interior cells back. Geometry enters only through the face positions, a
//! transverse cross-section factor and whether the sweep is radial (r–z). In a radial sweep
//! the cell averages are placed at the r-weighted centroids for the reconstruction (slopes
//! from centroid spacings, face and slab values extrapolated from the centroid), which
//! reproduces linear profiles exactly next to the axis, and the Hancock predictor includes the
//! geometric divergence u/r (Blondin & Lufkin 1993, Astrophys. J. Suppl. 88, 589, for the
//! curvilinear reconstruction).

use super::closure::{partition, Closure, ClosureMaterial};
use super::riemann::{two_shock, FaceState};
use crate::eos::{Eos, EosPoint};
use crate::interface::{onion_skin_1d, onion_skin_2d, Axis, Face, Slab, CENTRE};
use crate::strength::{
    update_deviator_scaled, Deviator, MaterialPoint, StrengthModel, StressLayout, VelocityGradient,
    YieldAveraging, STRENGTH_BEARING_MIN_FRACTION,
};

/// Ghost cells at each end of a pencil. The remap flux through face k depends on cells
/// k−4..k+3 (donors, their Lagrangian slopes, the faces those need, and the predictor slopes of
/// those faces' cells), so with four layers both blocks sharing a face compute its flux from
/// identical data and conservation holds across block faces (decision note 0007).
pub const NG: usize = 4;

/// What the sweep needs of each material.
#[derive(Debug)]
pub struct SweepMaterial<'a> {
    /// The equation of state.
    pub eos: &'a dyn Eos,
    /// Shock slope dU_s/du_p used by the two-shock Riemann solver (dimensionless).
    pub shock_slope: f64,
    /// Pressure floor, Pa (0 for gases; −∞ for solids until a tensile-failure model sets one).
    pub p_min: f64,
    /// The background fill: in a cell it shares with other materials it receives no share of
    /// the cell's dissipation (see [`deposit_by_mass`]).
    pub background: bool,
    /// Lowest specific internal energy the material is kept at, J/kg (−∞: none). The
    /// background fill is kept at or above its initial temperature; the energy this adds is
    /// counted in [`SweepStats::floor_energy`].
    pub e_floor: f64,
    /// Strength model (`None`: a fluid, no deviatoric stress).
    pub strength: Option<&'a dyn StrengthModel>,
    /// The tension the material holds in a cell it shares with the fill, Pa (≥ 0; the
    /// model's [`StrengthModel::tensile_strength`], 0 without strength).
    pub tensile_strength: f64,
}

/// Tunable numbers of the sweep.
#[derive(Clone, Copy, Debug)]
pub struct SweepParams {
    /// Mixed-cell closure.
    pub closure: Closure,
    /// Volume fraction below which a material is passive in a cell: it follows the cell's strain
    /// and carries mass and energy but contributes no pressure (avoids EOS calls on
    /// ill-conditioned slivers; nothing is deleted, so mass is conserved exactly).
    pub passive_fraction: f64,
    /// Largest speed of the background fill, m/s (∞: none): its sound speed is capped there in
    /// every cell, and the flow speed of cells that hold nothing but fill (see
    /// [`SweepStats::cap_energy`] and decision note 0010).
    pub fill_speed_cap: f64,
    /// Yield of a mixed cell: averaged over all its materials (each material returns to its
    /// own Y) or over its strength-bearing ones (each returns to Y/φ); decision note 0021.
    pub mixed_cell_yield: YieldAveraging,
}

impl Default for SweepParams {
    fn default() -> Self {
        Self {
            closure: Closure::Compressibility,
            passive_fraction: 1.0e-6,
            fill_speed_cap: f64::INFINITY,
            mixed_cell_yield: YieldAveraging::AllMaterials,
        }
    }
}

/// A line of cells along the sweep direction, with `NG` ghosts at each end. Extensive
/// quantities are per cell (per radian in r–z).
#[derive(Clone, Debug, Default)]
pub struct Pencil {
    /// Number of cells including ghosts.
    pub n: usize,
    /// Number of materials.
    pub nmat: usize,
    /// Number of transverse momentum components (D − 1).
    pub ntrans: usize,
    /// Number of advected per-material intensive fields (stress, plastic strain, damage,
    /// distension, ...), transported with the material's mass.
    pub nextra: usize,
    /// Whether the sweep is along r in r–z (volumes ∝ r²/2, face areas ∝ r).
    pub radial: bool,
    /// Transverse factor: cell volume = cross × (g(x_hi) − g(x_lo)), g = x or x²/2.
    pub cross: f64,
    /// Cell width across the sweep (for interface reconstruction), m.
    pub depth: f64,
    /// Eulerian face positions, n + 1, m.
    pub xf: Vec<f64>,
    /// Momentum along the sweep, kg m/s.
    pub mom_n: Vec<f64>,
    /// Transverse momenta, `ntrans × n` (component-major), kg m/s.
    pub mom_t: Vec<f64>,
    /// Material volumes, `nmat × n` (material-major), m³.
    pub vol: Vec<f64>,
    /// Material masses, `nmat × n`, kg.
    pub mass: Vec<f64>,
    /// Material internal energies, `nmat × n`, J.
    pub ie: Vec<f64>,
    /// Advected intensive fields, `nmat × nextra × n`.
    pub extra: Vec<f64>,
    /// Mesh dimension (1, 2 or 3): selects the interface reconstruction.
    pub dims: usize,
    /// Mesh axis of the sweep (0 … dims − 1): the tensor axis of the normal stress component.
    pub dir: usize,
    /// Layout of the deviatoric stress components at the start of the advected fields, when
    /// the materials carry them (`None`: no strength in this run).
    pub stress: Option<StressLayout>,
    /// Whether the low / high end face of the interior (face `NG` / `n − NG`) is a reflecting
    /// domain boundary: a wall, whose face velocity is zero. The mirror ghost makes it zero
    /// by symmetry in planar geometry; beyond an r boundary away from the axis the mirror
    /// ring is larger than the cell it mirrors, so the symmetry is only approximate there.
    pub wall: [bool; 2],
    /// For mixed cells: each material's volume fractions of the 3×3 neighbourhood in the
    /// sweep frame (index 3j + i, i along the sweep), `nmat × n`; unused in pure cells.
    pub frac_blocks: Vec<[f64; 9]>,
    /// Scratch (kept to avoid allocation per sweep).
    scratch: Scratch,
}

#[derive(Clone, Debug, Default)]
struct Scratch {
    rho: Vec<f64>,
    u: Vec<f64>,
    p: Vec<f64>,
    c: Vec<f64>,
    s: Vec<f64>,
    // Pressure floor of each cell: the highest floor among its active materials, Pa.
    floor: Vec<f64>,
    du: Vec<f64>,
    dp: Vec<f64>,
    ustar: Vec<f64>,
    pstar: Vec<f64>,
    xl: Vec<f64>,
    vol_l: Vec<f64>,
    pm: Vec<f64>,
    stiff: Vec<f64>,
    dpde: Vec<f64>,
    dpdr: Vec<f64>,
    active: Vec<bool>,
    rho_m: Vec<f64>,
    e_m: Vec<f64>,
    eos_out: Vec<EosPoint>,
    // remap fluxes per face: per material volume, mass, energy, extras; momentum; KE
    f_vol: Vec<f64>,
    f_mass: Vec<f64>,
    f_ie: Vec<f64>,
    f_extra: Vec<f64>,
    f_mom_n: Vec<f64>,
    f_mom_t: Vec<f64>,
    f_ke: Vec<f64>,
    ke_l: Vec<f64>,
    drho: Vec<f64>,
    de: Vec<f64>,
    dut: Vec<f64>,
    // Reconstruction geometry per cell: centroid, spacing factors of the left and right
    // differences, and the offsets of the low and high faces from the centroid (in widths).
    cen: Vec<f64>,
    gl: Vec<f64>,
    gr: Vec<f64>,
    off_lo: Vec<f64>,
    off_hi: Vec<f64>,
    // Strength: per cell, the cell deviator's normal component along the sweep, its hoop
    // component, its shear components (sweep axis, transverse axis t; `ntrans × n`) and the
    // volume fraction of strength-bearing material and that material's mean shear modulus
    // (Pa); per face, the shear traction and the transverse velocity (`ntrans × (n + 1)`).
    s_nn: Vec<f64>,
    s_hoop: Vec<f64>,
    phi: Vec<f64>,
    z_shear: Vec<f64>,
    s_nt: Vec<f64>,
    tau: Vec<f64>,
    v_face: Vec<f64>,
}

/// Fluxes through one face over the sweep, from the left cell to the right cell. Used for the
/// boundary budgets and, under AMR, for flux correction at coarse–fine faces.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceFlux {
    /// Material volume, m³, per material.
    pub vol: Vec<f64>,
    /// Material mass, kg, per material.
    pub mass: Vec<f64>,
    /// Internal energy advected, J, per material.
    pub ie: Vec<f64>,
    /// Kinetic energy advected, J.
    pub ke: f64,
    /// Momentum along the sweep advected plus the impulse of the face pressure, kg m/s.
    pub mom_n: f64,
    /// Transverse momenta advected, kg m/s.
    pub mom_t: Vec<f64>,
    /// Work of the face pressure, J (p* u* A Δt).
    pub work: f64,
    /// Advected history fields times mass, per material and field (`m × nextra + x`), in the
    /// fields' units times kg.
    pub extra: Vec<f64>,
}

/// Diagnostics of one sweep.
#[derive(Clone, Copy, Debug, Default)]
pub struct SweepStats {
    /// Largest |ΔV/V| of a Lagrangian cell.
    pub max_volume_change: f64,
    /// The pencil cell (ghosts included) where it is.
    pub max_volume_change_cell: usize,
    /// Energy added to interior cells by the materials' energy floors, J (per radian in r–z).
    pub floor_energy: f64,
    /// Energy removed from interior cells by the fill's speed caps, J.
    pub cap_energy: f64,
    /// Momentum removed from interior cells by the fill's flow-speed cap and its velocity
    /// bound in the Lagrangian step, kg m/s, in the pencil's frame: along the sweep, then the
    /// transverse components in order.
    pub cap_momentum: [f64; 3],
    /// Plastic work of the interior cells' stress updates, J (per radian in r–z); already in
    /// the internal energy.
    pub plastic_work: f64,
}

/// A sweep that cannot continue: the state went non-physical.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A Lagrangian cell turned inside out (the time step was too large for the flow).
    #[error("pencil cell {cell}: Lagrangian volume {volume:e} m^3 is not positive (time step too large)")]
    Tangled {
        /// Cell index within the pencil (ghosts included).
        cell: usize,
        /// The volume.
        volume: f64,
    },
    /// A material state is NaN or negative.
    #[error("pencil cell {cell}, material {material}: {what}")]
    BadState {
        /// Cell index within the pencil (ghosts included).
        cell: usize,
        /// Material index.
        material: usize,
        /// Description with values.
        what: String,
    },
}

impl Pencil {
    /// An empty pencil for `nmat` materials, `ntrans` transverse momenta and `nextra` advected
    /// fields; call [`Pencil::resize`] before filling.
    pub fn new(nmat: usize, ntrans: usize, nextra: usize) -> Self {
        Self {
            nmat,
            ntrans,
            nextra,
            ..Default::default()
        }
    }

    /// Sizes all arrays for `n` cells (ghosts included); contents are unspecified.
    pub fn resize(&mut self, n: usize) {
        let (m, t, x) = (self.nmat, self.ntrans, self.nextra);
        self.n = n;
        self.xf.resize(n + 1, 0.0);
        self.mom_n.resize(n, 0.0);
        self.mom_t.resize(t * n, 0.0);
        self.vol.resize(m * n, 0.0);
        self.mass.resize(m * n, 0.0);
        self.ie.resize(m * n, 0.0);
        self.extra.resize(m * x * n, 0.0);
        self.frac_blocks.resize(m * n, [0.0; 9]);
        let s = &mut self.scratch;
        for v in [
            &mut s.rho,
            &mut s.u,
            &mut s.p,
            &mut s.c,
            &mut s.s,
            &mut s.floor,
            &mut s.du,
            &mut s.dp,
            &mut s.vol_l,
            &mut s.ke_l,
            &mut s.f_ke,
            &mut s.f_mom_n,
            &mut s.cen,
            &mut s.gl,
            &mut s.gr,
            &mut s.off_lo,
            &mut s.off_hi,
        ] {
            v.resize(n + 1, 0.0);
        }
        s.ustar.resize(n + 1, 0.0);
        s.pstar.resize(n + 1, 0.0);
        s.xl.resize(n + 1, 0.0);
        for v in [
            &mut s.pm,
            &mut s.stiff,
            &mut s.dpde,
            &mut s.dpdr,
            &mut s.rho_m,
            &mut s.e_m,
            &mut s.drho,
            &mut s.de,
        ] {
            v.resize(m * n, 0.0);
        }
        s.active.resize(m * n, false);
        s.eos_out.resize(n, EosPoint::default());
        s.f_vol.resize(m * (n + 1), 0.0);
        s.f_mass.resize(m * (n + 1), 0.0);
        s.f_ie.resize(m * (n + 1), 0.0);
        s.f_extra.resize(m * x * (n + 1), 0.0);
        s.f_mom_t.resize(t * (n + 1), 0.0);
        s.dut.resize(t * n, 0.0);
        for v in [&mut s.s_nn, &mut s.s_hoop, &mut s.phi, &mut s.z_shear] {
            v.resize(n, 0.0);
        }
        s.s_nt.resize(t * n, 0.0);
        s.tau.resize(t * (n + 1), 0.0);
        s.v_face.resize(t * (n + 1), 0.0);
    }

    /// Volume between positions a < b, m³. In r–z, (b − a)(a + b)/2 rather than the
    /// difference of squares, which cancels far from the axis.
    #[inline]
    fn vol_between(&self, a: f64, b: f64) -> f64 {
        if self.radial {
            // |a + b|: ghost cells mirrored across the axis keep positive volumes.
            self.cross * (b - a) * 0.5 * (a + b).abs()
        } else {
            self.cross * (b - a)
        }
    }

    /// Face area at position x, m².
    #[inline]
    fn area(&self, x: f64) -> f64 {
        if self.radial {
            self.cross * x.abs()
        } else {
            self.cross
        }
    }

    /// Eulerian volume of cell i, m³.
    #[inline]
    pub fn cell_volume(&self, i: usize) -> f64 {
        self.vol_between(self.xf[i], self.xf[i + 1])
    }

    /// Flux through face `k` (left face of cell k) recorded by the last sweep.
    pub fn face_flux(&self, k: usize, dt: f64) -> FaceFlux {
        self.face_flux_impl(k, dt)
    }

    /// The mass advected through face `k` (of `2..=n-2`) per material into `mass` (kg), and
    /// the momentum along the sweep it carries, kg m/s (no pressure impulse): what crosses
    /// an interior plane.
    pub fn advected_through(&self, k: usize, mass: &mut [f64]) -> f64 {
        let n = self.n + 1;
        for (j, m) in mass.iter_mut().enumerate().take(self.nmat) {
            *m = self.scratch.f_mass[j * n + k];
        }
        self.scratch.f_mom_n[k]
    }

    fn face_flux_impl(&self, k: usize, dt: f64) -> FaceFlux {
        let (m, n) = (self.nmat, self.n + 1);
        let s = &self.scratch;
        let xm = self.xf[k] + 0.5 * s.ustar[k] * dt;
        let a = self.area(xm);
        FaceFlux {
            vol: (0..m).map(|j| s.f_vol[j * n + k]).collect(),
            mass: (0..m).map(|j| s.f_mass[j * n + k]).collect(),
            ie: (0..m).map(|j| s.f_ie[j * n + k]).collect(),
            ke: s.f_ke[k],
            mom_n: s.f_mom_n[k] + dt * a * s.pstar[k],
            // The shear traction τ (tension positive) pushes the right cell along +t: the
            // momentum and energy it carries from left to right are −τ A Δt and −τ v A Δt.
            mom_t: (0..self.ntrans)
                .map(|t| s.f_mom_t[t * n + k] - dt * a * s.tau[t * n + k])
                .collect(),
            work: dt * a * s.pstar[k] * s.ustar[k]
                - (0..self.ntrans)
                    .map(|t| dt * a * s.tau[t * n + k] * s.v_face[t * n + k])
                    .sum::<f64>(),
            extra: (0..m * self.nextra).map(|q| s.f_extra[q * n + k]).collect(),
        }
    }
}

/// Centroid of the cell [a, b], m: the midpoint, or in a radial sweep the r-weighted centroid
/// (2/3)(a² + ab + b²)/(a + b) — where a volume (or mass) average sits, so that a linear
/// profile through the cell averages is reproduced exactly near the axis (a cell touching the
/// axis has its centroid at 2/3 of its width, not 1/2).
#[inline]
fn centroid(radial: bool, a: f64, b: f64) -> f64 {
    let s = a + b;
    if radial && s != 0.0 {
        (2.0 / 3.0) * (a * a + a * b + b * b) / s
    } else {
        0.5 * s
    }
}

/// Fills the reconstruction geometry for the cells of faces `x` (n + 1 positions): centroids,
/// the factors that turn the differences to the left and right neighbours into differences
/// per cell width (h/(c_i − c_{i−1}), h/(c_{i+1} − c_i)), and the face offsets from the
/// centroid in widths. On a uniform planar line the factors are exactly 1 and the offsets
/// exactly ∓½, so the planar reconstruction is the plain one.
fn reconstruction_geometry(radial: bool, x: &[f64], s: &mut Scratch, n: usize) {
    if !radial {
        for i in 0..n {
            s.gl[i] = 1.0;
            s.gr[i] = 1.0;
            s.off_lo[i] = -0.5;
            s.off_hi[i] = 0.5;
        }
        return;
    }
    for i in 0..n {
        s.cen[i] = centroid(true, x[i], x[i + 1]);
    }
    for i in 0..n {
        let h = x[i + 1] - x[i];
        let c = s.cen[i];
        s.off_lo[i] = (x[i] - c) / h;
        s.off_hi[i] = (x[i + 1] - c) / h;
        s.gl[i] = if i > 0 { h / (c - s.cen[i - 1]) } else { 1.0 };
        s.gr[i] = if i + 1 < n {
            h / (s.cen[i + 1] - c)
        } else {
            1.0
        };
    }
}

#[inline]
fn van_leer(a: f64, b: f64) -> f64 {
    if a * b > 0.0 {
        2.0 * a * b / (a + b)
    } else {
        0.0
    }
}

/// Evaluates the EOS of every material in every cell of the pencil and the cell mixture
/// state; fills `scratch.{rho,u,p,c,s,pm,stiff,dpde,active}`.
fn primitives(
    pc: &mut Pencil,
    mats: &[SweepMaterial],
    params: &SweepParams,
    stats: &mut SweepStats,
) {
    let (n, nm) = (pc.n, pc.nmat);
    if params.fill_speed_cap.is_finite() {
        fill_caps(pc, mats, params, stats);
    }
    for i in 0..n {
        pc.scratch.rho[i] = 0.0;
    }
    for (m, mat) in mats.iter().enumerate() {
        let rho0 = mat.eos.reference_density();
        let e0 = mat.eos.reference_energy();
        for i in 0..n {
            let v = pc.cell_volume(i);
            let k = m * n + i;
            let (vm, mm) = (pc.vol[k], pc.mass[k]);
            let act = vm > params.passive_fraction * v && mm > 0.0;
            pc.scratch.active[k] = act;
            if act {
                pc.scratch.rho_m[k] = mm / vm;
                pc.scratch.e_m[k] = pc.ie[k] / mm;
            } else {
                pc.scratch.rho_m[k] = rho0;
                pc.scratch.e_m[k] = e0;
            }
        }
        let (rho_s, e_s, out) = (
            &pc.scratch.rho_m[m * n..(m + 1) * n],
            &pc.scratch.e_m[m * n..(m + 1) * n],
            &mut pc.scratch.eos_out[..n],
        );
        mat.eos.evaluate_slice(rho_s, e_s, out);
        for i in 0..n {
            let k = m * n + i;
            let pt = pc.scratch.eos_out[i];
            pc.scratch.pm[k] = pt.p.max(mat.p_min);
            pc.scratch.stiff[k] = (pc.scratch.rho_m[k] * pt.c2).max(1e-300);
            pc.scratch.dpde[k] = pt.dp_de;
            pc.scratch.dpdr[k] = pt.dp_drho;
        }
    }
    for i in 0..n {
        let v = pc.cell_volume(i);
        let (mut mass, mut vact, mut pv, mut mc2, mut ms, mut mact) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        // A cell that holds a material which cannot take tension (a gas) cannot pull: the
        // materials sharing it are held at that floor too. A solid sliver stretched in a
        // cell with the fill otherwise reports tensions of 10¹¹ Pa and more. A solid with
        // strength holds its tensile strength there (the largest among those present): at
        // a free surface it is bonded to the solid below, and a surface layer that cannot
        // pull expands without resistance, foams and tangles (decision note 0019). The
        // faces onto cells of nothing but the fill still cannot pull (their floor is 0).
        let mut floor = f64::NEG_INFINITY;
        let mut tension = 0.0f64;
        for (m, mat) in mats.iter().enumerate().take(nm) {
            if pc.scratch.active[m * n + i] {
                floor = floor.max(mat.p_min);
                tension = tension.max(mat.tensile_strength);
            }
        }
        if tension > 0.0 {
            floor = floor.min(-tension);
        }
        for (m, mat) in mats.iter().enumerate().take(nm) {
            let k = m * n + i;
            mass += pc.mass[k];
            if pc.scratch.active[k] {
                let vm = pc.vol[k];
                vact += vm;
                pc.scratch.pm[k] = pc.scratch.pm[k].max(floor);
                pv += vm * pc.scratch.pm[k];
                let c2 = pc.scratch.stiff[k] / pc.scratch.rho_m[k];
                mc2 += pc.mass[k] * c2;
                ms += pc.mass[k] * mat.shock_slope;
                mact += pc.mass[k];
            }
        }
        let s = &mut pc.scratch;
        s.rho[i] = mass / v;
        s.u[i] = if mass > 0.0 { pc.mom_n[i] / mass } else { 0.0 };
        s.p[i] = if vact > 0.0 { pv / vact } else { 0.0 };
        s.c[i] = if mact > 0.0 { (mc2 / mact).sqrt() } else { 0.0 };
        s.s[i] = if mact > 0.0 { ms / mact } else { 1.0 };
        s.floor[i] = floor;
    }
}

/// Component (a, b) of a symmetric tensor, axes 0 = x (r), 1 = y (z), 2 = z (θ).
#[inline]
fn component(s: &Deviator, a: usize, b: usize) -> f64 {
    match (a.min(b), a.max(b)) {
        (0, 0) => s.xx,
        (1, 1) => s.yy,
        (2, 2) => s.zz,
        (0, 1) => s.xy,
        (1, 2) => s.yz,
        _ => s.zx,
    }
}

/// Mesh axis of transverse momentum component `t` of a sweep along `dir`.
#[inline]
fn transverse_axis(dir: usize, t: usize) -> usize {
    if t < dir {
        t
    } else {
        t + 1
    }
}

/// The material point of material `m` in cell `i` for its strength model, from the
/// primitives of this sweep. The temperature is evaluated only for a model with a melt
/// criterion.
fn material_point(
    pc: &Pencil,
    mat: &SweepMaterial,
    model: &dyn StrengthModel,
    m: usize,
    i: usize,
) -> MaterialPoint {
    let n = pc.n;
    let k = m * n + i;
    let s = &pc.scratch;
    let (rho, e, p) = (s.rho_m[k], s.e_m[k], s.pm[k]);
    let t = if model.melt_temperature(p).is_some() {
        mat.eos.temperature(rho, e)
    } else {
        0.0
    };
    let mut pt = MaterialPoint::new(rho, p, t, e, s.stiff[k]);
    if let Some(layout) = pc.stress {
        pt.plastic_strain = pc.extra[(m * pc.nextra + layout.len()) * n + i];
    }
    pt
}

/// The cell deviators of this sweep (volume-fraction-weighted sums of the materials'
/// deviatoric stresses, the mixed-cell rule of CTH and iSALE): the normal component along the
/// sweep enters the Riemann problem as p − s_nn, so that the faces carry the normal stress;
/// the shear components give the face tractions on the transverse momenta (only between two
/// cells that both hold strength-bearing material: a gas or void neighbour is a free surface);
/// the sound speed becomes the longitudinal one, c² + (4/3) G/ρ, mass-weighted.
fn strength_state(pc: &mut Pencil, mats: &[SweepMaterial], dt: f64) {
    let (n, nm, nt, nx) = (pc.n, pc.nmat, pc.ntrans, pc.nextra);
    let Some(layout) = pc.stress else {
        return;
    };
    let nc = layout.len();
    let dir = pc.dir;
    let mut comp = [0.0f64; 6];
    for i in 0..n {
        let v = pc.cell_volume(i);
        let (mut snn, mut shoop, mut phi) = (0.0, 0.0, 0.0);
        let mut snt = [0.0f64; 2];
        let (mut mg, mut mass) = (0.0, 0.0);
        let mut gv = 0.0;
        for (m, mat) in mats.iter().enumerate().take(nm) {
            let k = m * n + i;
            mass += pc.mass[k];
            let Some(model) = mat.strength else {
                continue;
            };
            if !pc.scratch.active[k] {
                continue;
            }
            let pt = material_point(pc, mat, model, m, i);
            let g = model.shear_modulus(&pt, &[]);
            if g.is_nan() || g <= 0.0 {
                continue;
            }
            for (q, c) in comp.iter_mut().enumerate().take(nc) {
                *c = pc.extra[(m * nx + q) * n + i];
            }
            let s = layout.load(&comp[..nc]);
            let f = pc.vol[k] / v;
            snn += f * component(&s, dir, dir);
            shoop += f * s.zz;
            for (t, st) in snt.iter_mut().enumerate().take(nt) {
                *st += f * component(&s, dir, transverse_axis(dir, t));
            }
            phi += f;
            mg += pc.mass[k] * g / pc.scratch.rho_m[k];
            gv += f * g;
        }
        let sc = &mut pc.scratch;
        sc.s_nn[i] = snn;
        sc.s_hoop[i] = shoop;
        sc.phi[i] = phi;
        // Ĝ, the strength-bearing material's mean shear modulus.
        sc.z_shear[i] = if phi > 0.0 { gv / phi } else { 0.0 };
        for t in 0..nt {
            sc.s_nt[t * n + i] = snt[t];
        }
        sc.p[i] -= snn;
        if mass > 0.0 && mg > 0.0 {
            sc.c[i] = (sc.c[i] * sc.c[i] + 4.0 / 3.0 * mg / mass).sqrt();
        }
    }
    let nf = n + 1;
    for t in 0..nt {
        for k in 1..n {
            let vel = |c: usize| {
                let m: f64 = (0..nm).map(|q| pc.mass[q * n + c]).sum();
                if m > 0.0 {
                    pc.mom_t[t * n + c] / m
                } else {
                    0.0
                }
            };
            let (vl, vr) = (vel(k - 1), vel(k));
            let mass_of = |c: usize| -> f64 { (0..nm).map(|q| pc.mass[q * n + c]).sum() };
            let rho_f =
                0.5 * (mass_of(k - 1) / pc.cell_volume(k - 1) + mass_of(k) / pc.cell_volume(k));
            let h = 0.5 * (pc.xf[k + 1] - pc.xf[k - 1]);
            let sc = &mut pc.scratch;
            let (pl, pr) = (sc.phi[k - 1], sc.phi[k]);
            let g_f = 0.5 * (sc.z_shear[k - 1] + sc.z_shear[k]);
            if pl > 0.0 && pr > 0.0 && g_f > 0.0 {
                // The shear wave (ρ ∂v/∂t = ∂τ/∂x, ∂τ/∂t = G ∂v/∂x) by the two-step
                // Lax–Wendroff (Richtmyer) face values at the half step: with the centred
                // means alone the explicit update is unstable (it grew into row-by-row
                // stripes in an impact run); the half-step terms make it second order and
                // damp the odd–even mode. The traction acts over the share of the face where
                // solid meets solid, at most the smaller strength-bearing volume fraction:
                // the plain mean would put half the solid's traction on a cell holding a
                // sliver of solid in gas, accelerating and heating that sliver without bound.
                let (tl, tr) = (sc.s_nt[t * n + k - 1] / pl, sc.s_nt[t * n + k] / pr);
                let tau = 0.5 * (tl + tr) + 0.5 * dt * g_f * (vr - vl) / h;
                sc.tau[t * nf + k] = pl.min(pr) * tau;
                let (fl, fr) = (sc.s_nt[t * n + k - 1], sc.s_nt[t * n + k]);
                sc.v_face[t * nf + k] = if rho_f > 0.0 {
                    // ρ ∂v/∂t = ∂τ/∂x, and in a radial sweep (1/r) ∂(rτ)/∂r = ∂τ/∂r + τ/r
                    // (on the axis 2 ∂τ/∂r): without the geometric part the predictor is
                    // first order in r–z, worst next to the axis.
                    let mut force = (fr - fl) / h;
                    if pc.radial {
                        let r_f = pc.xf[k];
                        force += if r_f.abs() > 1e-9 * h {
                            0.5 * (fl + fr) / r_f
                        } else {
                            (fr - fl) / h
                        };
                    }
                    0.5 * (vl + vr) + 0.5 * dt * force / rho_f
                } else {
                    0.5 * (vl + vr)
                };
            } else {
                sc.tau[t * nf + k] = 0.0;
                sc.v_face[t * nf + k] = 0.5 * (vl + vr);
            }
        }
        pc.scratch.tau[t * nf] = 0.0;
        pc.scratch.tau[t * nf + n] = 0.0;
    }
}

/// Advances the deviatoric stress of every strength-bearing material in cell `i` over the
/// sweep: the velocity gradient's column along the sweep axis (∂u/∂x per material from the
/// cell's normal strain rate and its share `dvm` (m³) of the Lagrangian volume change,
/// ∂v_t/∂x from the transverse face velocities) and, in a radial sweep, the hoop rate
/// (`rates` = (cell rate, hoop rate), 1/s); the Jaumann trial and the radial return of the
/// material's model ([`update_deviator_scaled`], to Y or, averaged over the strength-bearing
/// materials, to Y/φ); the equivalent plastic strain accumulated. The deviatoric work is
/// already in the internal energy (the face tractions' work less the kinetic energy); the
/// plastic work is part of it and is not added again.
fn update_stresses(
    pc: &mut Pencil,
    mats: &[SweepMaterial],
    i: usize,
    (cell_rate, hoop): (f64, f64),
    dvm: &[f64],
    dt: f64,
    yield_averaging: YieldAveraging,
) -> f64 {
    let (n, nm, nt, nx) = (pc.n, pc.nmat, pc.ntrans, pc.nextra);
    let Some(layout) = pc.stress else {
        return 0.0;
    };
    let nc = layout.len();
    let dir = pc.dir;
    let h = pc.xf[i + 1] - pc.xf[i];
    let mut l = [[0.0f64; 3]; 3];
    let nf = n + 1;
    for t in 0..nt {
        let e = transverse_axis(dir, t);
        l[e][dir] = (pc.scratch.v_face[t * nf + i + 1] - pc.scratch.v_face[t * nf + i]) / h;
    }
    if pc.radial {
        l[2][2] = hoop;
    }
    let mut comp = [0.0f64; 6];
    let mut work = 0.0;
    for (m, mat) in mats.iter().enumerate().take(nm) {
        let Some(model) = mat.strength else {
            continue;
        };
        let k = m * n + i;
        let v_old = pc.vol[k] - dvm[m];
        if !pc.scratch.active[k] || v_old <= 0.0 {
            continue;
        }
        // The normal strain rate of the material: in a pure cell the cell's, (u_r − u_l)/Δx.
        // In a cell shared with gas it depends on how the two lie: side by side across the
        // sweep (a sheet along it) both stretch with the cell; one after the other along the
        // sweep the gas takes the change, as the closure shares it. Without the interface's
        // orientation at hand the two are blended by the solid's volume fraction φ: a sliver
        // follows its own volume change (the cell's rate, mostly the gas's, would work it
        // plastically at yield and heat it without bound), a nearly full cell the cell's.
        let own = if pc.radial {
            (pc.vol[k] / v_old).ln() / dt - hoop
        } else {
            dvm[m] / (v_old * dt)
        };
        let phi = pc.scratch.phi[i];
        l[dir][dir] = phi * cell_rate + (1.0 - phi) * own;
        let grad = VelocityGradient::new(l);
        let pt = material_point(pc, mat, model, m, i);
        for (q, c) in comp.iter_mut().enumerate().take(nc) {
            *c = pc.extra[(m * nx + q) * n + i];
        }
        let mut s = layout.load(&comp[..nc]);
        // Averaged over the strength-bearing materials, the cell deviator φ s may reach Y:
        // the material returns to Y/φ (1 in a cell of nothing but strength-bearing material),
        // with φ at least STRENGTH_BEARING_MIN_FRACTION so a sliver is not held at Y/φ → ∞.
        let scale = if yield_averaging == YieldAveraging::StrengthBearing && phi > 0.0 {
            1.0 / phi.max(STRENGTH_BEARING_MIN_FRACTION)
        } else {
            1.0
        };
        let out = update_deviator_scaled(model, &pt, &mut [], &grad, dt, &mut s, scale);
        layout.store(&s, &mut comp[..nc]);
        for (q, c) in comp.iter().enumerate().take(nc) {
            pc.extra[(m * nx + q) * n + i] = *c;
        }
        if nx > nc {
            pc.extra[(m * nx + nc) * n + i] += out.plastic_strain_increment;
        }
        work += out.plastic_work * pc.vol[k];
    }
    work
}

/// Adds `amount` (J) to the internal energies of cell `i` in proportion to mass: among the
/// materials other than the background fill that hold more than the passive fraction of the
/// cell, when there are any, otherwise among all. The amount is the cell's dissipation (shock
/// heating, the remap's kinetic-energy discrepancy) plus the difference between the work of
/// the face pressures and the materials' own p dV work. Where a solid at tens of GPa shares a
/// cell with the fill gas that difference is of the order of the solid's specific energy; an
/// equal share per kilogram would drive the gas, whose own energy is orders of magnitude
/// smaller, to negative energy, which is what a trace of gas must not do. The host material
/// takes it instead, which keeps total energy exact.
fn deposit_by_mass(
    pc: &mut Pencil,
    mats: &[SweepMaterial],
    params: &SweepParams,
    i: usize,
    amount: f64,
) {
    let n = pc.n;
    let v = pc.cell_volume(i);
    let host = |m: usize| {
        let k = m * n + i;
        !mats[m].background && pc.vol[k] > params.passive_fraction * v && pc.mass[k] > 0.0
    };
    let host_mass: f64 = (0..pc.nmat)
        .filter(|&m| host(m))
        .map(|m| pc.mass[m * n + i])
        .sum();
    if host_mass > 0.0 {
        for m in 0..pc.nmat {
            if host(m) {
                let k = m * n + i;
                pc.ie[k] += amount * pc.mass[k] / host_mass;
            }
        }
        return;
    }
    let mass: f64 = (0..pc.nmat).map(|m| pc.mass[m * n + i]).sum();
    if mass > 0.0 {
        for m in 0..pc.nmat {
            let k = m * n + i;
            pc.ie[k] += amount * pc.mass[k] / mass;
        }
    }
}

/// The background fill's speed caps, applied to the pencil's state at the start of the sweep
/// (ghosts included, so a ghost sees exactly what its owning block's pencil does): its sound
/// speed is held at or below the cap by scaling its specific energy down (c² ∝ e at fixed ρ
/// for an ideal gas), and in a cell whose only active material is the fill the flow speed is
/// held at or below the cap by scaling the momentum. What is removed from interior cells is
/// counted in `stats`. Shock-heated, fast wisps of the fill would otherwise set the time step
/// of the whole run, or move so far in one step that their cells tangle.
fn fill_caps(
    pc: &mut Pencil,
    mats: &[SweepMaterial],
    params: &SweepParams,
    stats: &mut SweepStats,
) {
    let (n, nt) = (pc.n, pc.ntrans);
    let cap2 = params.fill_speed_cap * params.fill_speed_cap;
    for i in 0..n {
        let v = pc.cell_volume(i);
        let interior = i >= NG && i < n - NG;
        let mut host = false;
        let mut mass = 0.0;
        for (m, mat) in mats.iter().enumerate() {
            let k = m * n + i;
            let (vm, mm) = (pc.vol[k], pc.mass[k]);
            mass += mm;
            let active = vm > params.passive_fraction * v && mm > 0.0;
            if !mat.background {
                host |= active;
                continue;
            }
            if !active {
                continue;
            }
            let e = pc.ie[k] / mm;
            let c2 = mat.eos.evaluate(mm / vm, e).c2;
            if c2 > cap2 && e > 0.0 {
                let scaled = pc.ie[k] * cap2 / c2;
                if interior {
                    stats.cap_energy += pc.ie[k] - scaled;
                }
                pc.ie[k] = scaled;
            }
        }
        if host || mass <= 0.0 {
            continue;
        }
        let mut p2 = pc.mom_n[i] * pc.mom_n[i];
        for t in 0..nt {
            p2 += pc.mom_t[t * n + i] * pc.mom_t[t * n + i];
        }
        let u2 = p2 / (mass * mass);
        if u2 > cap2 {
            let f = (cap2 / u2).sqrt();
            if interior {
                stats.cap_energy += 0.5 * p2 / mass * (1.0 - f * f);
                stats.cap_momentum[0] += pc.mom_n[i] * (1.0 - f);
                for t in 0..nt {
                    stats.cap_momentum[1 + t] += pc.mom_t[t * n + i] * (1.0 - f);
                }
            }
            pc.mom_n[i] *= f;
            for t in 0..nt {
                pc.mom_t[t * n + i] *= f;
            }
        }
    }
}

/// Raises each material of cell `i` with mass to its energy floor; returns the energy added, J.
fn apply_floors(pc: &mut Pencil, mats: &[SweepMaterial], i: usize) -> f64 {
    let n = pc.n;
    let mut added = 0.0;
    for (m, mat) in mats.iter().enumerate() {
        let k = m * n + i;
        let floor = pc.mass[k] * mat.e_floor;
        if pc.mass[k] > 0.0 && pc.ie[k] < floor {
            added += floor - pc.ie[k];
            pc.ie[k] = floor;
        }
    }
    added
}

/// Work done on a material of volume `v` (m³) and mass `m` (kg) whose volume changes by `dv`
/// at pressure `p` with (∂p/∂ρ)_e `dpdr` and (∂p/∂e)_ρ `dpde`: W = −½(p + p')ΔV with the end
/// pressure p' linearised in the density and energy changes and solved for, J. In a mixed cell
/// the closure can give a trace material a volume change that is a large multiple of its own
/// volume (a gas film next to an expanding solid); the explicit −p ΔV then overshoots the
/// adiabat and drives the energy negative, where this form stays positive (for an ideal gas
/// e'/e > 0 for any expansion, and for compressions to the closure's 5 % floor). Where the
/// linearisation is unusable (the denominator not well positive) it falls back to −p ΔV.
#[inline]
fn material_work(v: f64, m: f64, dv: f64, p: f64, dpdr: f64, dpde: f64) -> f64 {
    let explicit = -p * dv;
    let v1 = v + dv;
    if !(v > 0.0 && m > 0.0 && v1 > 0.0) {
        return explicit;
    }
    let drho = m / v1 - m / v;
    let denom = 1.0 + 0.5 * dpde * dv / m;
    if !(denom > 0.25 && denom.is_finite()) {
        return explicit;
    }
    let w = -dv * (p + 0.5 * dpdr * drho) / denom;
    if w.is_finite() {
        w
    } else {
        explicit
    }
}

/// Whether cell `i` holds nothing but the background fill (among its active materials).
fn fill_only(pc: &Pencil, mats: &[SweepMaterial], i: usize) -> bool {
    let n = pc.n;
    (0..pc.nmat).all(|m| mats[m].background || !pc.scratch.active[m * n + i])
}

fn is_mixed(pc: &Pencil, i: usize) -> bool {
    let n = pc.n;
    (0..pc.nmat)
        .filter(|&m| pc.scratch.active[m * n + i])
        .count()
        > 1
}

/// Performs one sweep of time step `dt` (s). On return, the interior cells `NG..n-NG` hold the
/// remapped state and the face fluxes of faces `NG..=n-NG` are available through
/// [`Pencil::face_flux`]; the ghost cells hold no meaningful state.
///
/// Each stage works only on the cells the interior depends on, which with the second-order
/// stencils of both the predictor and the remap is everything but the outermost ghost layers:
/// the interior needs the fluxes of faces `NG..=n-NG` (and face `NG-1`, for what its donor has
/// already given through it), their donors' remap slopes, hence the Lagrangian state of cells
/// `NG-2..n-NG+2`, hence the face solutions of faces `NG-2..=n-NG+2`, the predictor slopes of
/// cells `NG-3..n-NG+3` and the primitives of all cells.
pub fn sweep(
    pc: &mut Pencil,
    mats: &[SweepMaterial],
    params: &SweepParams,
    dt: f64,
) -> Result<SweepStats, SweepError> {
    let (n, nm, nt, nx) = (pc.n, pc.nmat, pc.ntrans, pc.nextra);
    debug_assert!(n > 2 * NG && mats.len() == nm);
    let mut stats = SweepStats::default();
    primitives(pc, mats, params, &mut stats);
    let strong = pc.stress.is_some() && mats.iter().any(|m| m.strength.is_some());
    if strong {
        strength_state(pc, mats, dt);
    } else {
        pc.scratch.tau.iter_mut().for_each(|t| *t = 0.0);
    }

    // --- Reconstruction and Hancock predictor (cells 1..n-1). ---
    for i in 0..n {
        pc.scratch.du[i] = 0.0;
        pc.scratch.dp[i] = 0.0;
    }
    reconstruction_geometry(pc.radial, &pc.xf, &mut pc.scratch, n);
    for i in 1..n - 1 {
        // Mixed cells and cells of nothing but the fill stay first order. The fill between
        // two dense cells sees their pressure difference as its gradient; over its tiny
        // density the predictor's −(∂p/∂x)/ρ would give it a face velocity of thousands of
        // km/s (the shear-stressed crater floor of an impact with strength did).
        if is_mixed(pc, i) || fill_only(pc, mats, i) {
            continue;
        }
        let s = &mut pc.scratch;
        let (gl, gr) = (s.gl[i], s.gr[i]);
        s.du[i] = van_leer((s.u[i] - s.u[i - 1]) * gl, (s.u[i + 1] - s.u[i]) * gr);
        s.dp[i] = van_leer((s.p[i] - s.p[i - 1]) * gl, (s.p[i + 1] - s.p[i]) * gr);
    }
    // Face k lies between cells k-1 and k.
    for k in NG - 2..=n - NG + 2 {
        let (l, r) = (k - 1, k);
        let s = &pc.scratch;
        // `side` +1: the cell's high face; −1: its low face.
        let state = |i: usize, side: f64| -> FaceState {
            let h = pc.xf[i + 1] - pc.xf[i];
            let rho = s.rho[i].max(1e-300);
            let c2 = s.c[i] * s.c[i];
            // Half-step evolution of the reconstructed state (Lagrangian form): ρ du/dt =
            // −∂p/∂x, dp/dt = −ρc² ∇·u, where the divergence of a radial sweep holds the
            // geometric part u/r̄ (r̄ the cell's centroid; a ghost mirrored across the axis has
            // −r̄ and −u, the same ratio).
            let mut div = s.du[i] / h;
            // With strength `p` is p − s_nn, whose rate is −(K + 4G/3) ∂u/∂r − (K − 2G/3) u/r
            // in a radial sweep (ρc² = K + 4G/3 there): the geometric part is softer by 2G.
            let mut geo = 0.0;
            if pc.radial {
                geo = s.u[i] / s.cen[i];
            }
            let off = if side > 0.0 { s.off_hi[i] } else { s.off_lo[i] };
            let mut ut = -(s.dp[i] / h) / rho;
            if strong && pc.radial {
                // ρ ∂u_r/∂t = ∂σ_rr/∂r + (σ_rr − σ_θθ)/r: the deviatoric part of the hoop
                // source, (s_rr − s_θθ)/r̄ (the pressure's cancels against the area change).
                // Without it the half-step face states are first order in a radial sweep
                // (the r–z Bessel modes measure it).
                ut += (s.s_nn[i] - s.s_hoop[i]) / (rho * s.cen[i]);
            }
            let pt = if strong && geo != 0.0 {
                div += geo;
                -rho * c2 * div + 2.0 * s.phi[i] * s.z_shear[i] * geo
            } else {
                div += geo;
                -rho * c2 * div
            };
            FaceState {
                rho: s.rho[i],
                u: s.u[i] + off * s.du[i] + 0.5 * dt * ut,
                // Not below the cell's floor unless the cell itself is: with strength a solid
                // neighbour's p − s_nn can be a tension, and the limited slope of a gas cell
                // between two such cells would otherwise give the gas a face tension, which
                // its near-zero impedance turns into a face speed of tens of km/s.
                p: (s.p[i] + off * s.dp[i] + 0.5 * dt * pt).max(s.p[i].min(s.floor[i])),
                c: s.c[i],
                s: s.s[i],
            }
        };
        // A reflecting wall faces the mirror image of the inner cell's face state. The ghost
        // cell holds the mirrored cell, but its own half-step evolution is not the mirror
        // image where the geometry is not symmetric about the wall (the r-dependent sources of
        // a radial sweep at an outer wall): that gave the wall cell a first-order error.
        let mirror = |f: FaceState| FaceState { u: -f.u, ..f };
        let (left, right) = if pc.wall[0] && k == NG {
            let r_state = state(r, -1.0);
            (mirror(r_state), r_state)
        } else if pc.wall[1] && k == n - NG {
            let l_state = state(l, 1.0);
            (l_state, mirror(l_state))
        } else {
            (state(l, 1.0), state(r, -1.0))
        };
        let (us, ps) = two_shock(&left, &right);
        let floor = s.floor[l].max(s.floor[r]);
        pc.scratch.ustar[k] = us;
        // A face next to a material that cannot take tension (a gas: floor 0) cannot pull:
        // the linearised rarefaction of the two-shock solver would otherwise return a negative
        // pressure where a solid runs away from the gas behind it, and that tension would drag
        // the gas along, doing negative work on it. With p* at the floor the sides separate:
        // u* is then the impedance-weighted mean of the two sides' release velocities (the
        // unclamped linear solution), which the much stiffer side dominates.
        pc.scratch.pstar[k] = ps.max(floor);
    }
    if pc.wall[0] {
        pc.scratch.ustar[NG] = 0.0;
    }
    if pc.wall[1] {
        pc.scratch.ustar[n - NG] = 0.0;
    }

    // --- Lagrangian step (cells 1..n-2). ---
    for k in 1..n {
        pc.scratch.xl[k] = pc.xf[k] + pc.scratch.ustar[k] * dt;
    }
    let mut cm = [ClosureMaterial::default(); 16];
    let mut dvm = [0.0f64; 16];
    for i in NG - 2..n - NG + 2 {
        let v = pc.cell_volume(i);
        let vl = pc.vol_between(pc.scratch.xl[i], pc.scratch.xl[i + 1]);
        if vl.is_nan() || vl <= 0.0 {
            return Err(SweepError::Tangled {
                cell: i,
                volume: vl,
            });
        }
        // Ghost cells are some other block's interior (or a mirror): only the interior counts.
        if i >= NG && i < n - NG {
            let change = ((vl - v) / v).abs();
            if change > stats.max_volume_change {
                stats.max_volume_change = change;
                stats.max_volume_change_cell = i;
            }
        }
        pc.scratch.vol_l[i] = vl;
        let (ul, ur) = (pc.scratch.ustar[i], pc.scratch.ustar[i + 1]);
        let (pl, pr) = (pc.scratch.pstar[i], pc.scratch.pstar[i + 1]);
        let al = pc.area(pc.xf[i] + 0.5 * ul * dt);
        let ar = pc.area(pc.xf[i + 1] + 0.5 * ur * dt);
        let mass: f64 = (0..nm).map(|m| pc.mass[m * n + i]).sum();
        let ie0: f64 = (0..nm).map(|m| pc.ie[m * n + i]).sum();
        if mass <= 0.0 {
            continue;
        }
        let p_old = pc.mom_n[i];
        let mut p_new = p_old - dt * (ar * pr - al * pl);
        if pc.radial {
            // Hoop term: ∫ p dA over the r-faces' difference (the p/r source of the r-momentum).
            // With strength the faces carry σ_rr (p* is then p − s_rr) and the hoop stress is
            // σ_θθ = −p + s_θθ; `p` holds p − s_rr, so p − s_θθ = p + s_rr − s_θθ.
            // The pressure is taken at the half step, as the faces' p* is: with the
            // start-of-step value a uniform stress field leaves a net outward force of order
            // (cΔt/r)² per step, which doubles the axis velocity of a homologous expansion.
            let s = &pc.scratch;
            let h = pc.xf[i + 1] - pc.xf[i];
            let (dudr, u_r) = (s.du[i] / h, s.u[i] / s.cen[i]);
            let rc2 = s.rho[i] * s.c[i] * s.c[i];
            let sigma_half = if strong {
                // p − s_θθ at the half step: with K + 4G/3 = ρc_L² and G the cell's modulus
                // (the volume-fraction-weighted sum that moves the cell deviator),
                // d(p − s_θθ)/dt = −(K − 2G/3) ∂u/∂r − (K + 4G/3) u/r. Advancing it with
                // ρc_L² ∇·u instead, as for p − s_rr, errs by G Δt ∂u/∂r, which the hoop
                // term's 1/r magnifies next to the axis.
                let g = s.phi[i] * s.z_shear[i];
                s.p[i] + s.s_nn[i] - s.s_hoop[i] - 0.5 * dt * ((rc2 - 2.0 * g) * dudr + rc2 * u_r)
            } else {
                s.p[i] - 0.5 * dt * rc2 * (dudr + u_r)
            };
            p_new += dt * sigma_half * (ar - al);
        }
        // Shear tractions on the transverse momenta, and their work.
        let mut shear_work = 0.0;
        let mut dke_t = 0.0;
        if strong {
            let nf = n + 1;
            for t in 0..nt {
                let (tl, tr) = (pc.scratch.tau[t * nf + i], pc.scratch.tau[t * nf + i + 1]);
                if tl == 0.0 && tr == 0.0 {
                    continue;
                }
                let (vl, vr) = (
                    pc.scratch.v_face[t * nf + i],
                    pc.scratch.v_face[t * nf + i + 1],
                );
                let q_old = pc.mom_t[t * n + i];
                let q_new = q_old + dt * (ar * tr - al * tl);
                shear_work += dt * (ar * tr * vr - al * tl * vl);
                dke_t += 0.5 * (q_new * q_new - q_old * q_old) / mass;
                pc.mom_t[t * n + i] = q_new;
            }
        }
        if fill_only(pc, mats, i) {
            // A cell of nothing but the fill, light next to the dense materials, must not be
            // flung by the face pressures its neighbours set: its new velocity stays within
            // those of its faces and its own (what a Godunov step gives within its CFL limit,
            // which the fill's sound speed does not take part in). The kinetic energy this
            // takes off stays as heat; the momentum is counted.
            let u_old = p_old / mass;
            let lo = u_old.min(ul).min(ur);
            let hi = u_old.max(ul).max(ur);
            let clamped = (p_new / mass).clamp(lo, hi) * mass;
            if i >= NG && i < n - NG {
                stats.cap_momentum[0] += p_new - clamped;
            }
            p_new = clamped;
        }
        let e_tot_old = ie0 + 0.5 * p_old * p_old / mass;
        let e_tot_new = e_tot_old - dt * (ar * pr * ur - al * pl * ul) + shear_work;
        let d_ie = e_tot_new - 0.5 * p_new * p_new / mass - ie0 - dke_t;
        pc.mom_n[i] = p_new;
        // Share the volume change among materials.
        let dv = vl - v;
        for m in 0..nm {
            let k = m * n + i;
            cm[m] = ClosureMaterial {
                vol: pc.vol[k],
                mass: pc.mass[k],
                p: pc.scratch.pm[k],
                stiffness: pc.scratch.stiff[k],
                dp_de: pc.scratch.dpde[k],
                active: pc.scratch.active[k],
            };
        }
        partition(params.closure, &cm[..nm], dv, &mut dvm[..nm]);
        // Reversible work per material (trapezoidal, see `material_work`); passive slivers do
        // none. The remainder (shock dissipation and the difference between the face work and
        // the materials' own) is deposited by mass.
        let mut w_sum = 0.0;
        for m in 0..nm {
            let k = m * n + i;
            let w = if pc.scratch.active[k] {
                material_work(
                    pc.vol[k],
                    pc.mass[k],
                    dvm[m],
                    pc.scratch.pm[k],
                    pc.scratch.dpdr[k],
                    pc.scratch.dpde[k],
                )
            } else {
                0.0
            };
            pc.ie[k] += w;
            w_sum += w;
            pc.vol[k] += dvm[m];
        }
        deposit_by_mass(pc, mats, params, i, d_ie - w_sum);
        let added = apply_floors(pc, mats, i);
        if i >= NG && i < n - NG {
            stats.floor_energy += added;
        }
        if strong {
            // The hoop rate u_r/r as the cell's volumetric rate less ∂u_r/∂r: exact for a
            // homologous flow in every cell, the one on the axis included (the mean u/r̄ of
            // the face velocities gives 3/4 of it there).
            let hoop = if pc.radial {
                (vl / v).ln() / dt - (ur - ul) / (pc.xf[i + 1] - pc.xf[i])
            } else {
                0.0
            };
            let w = update_stresses(
                pc,
                mats,
                i,
                ((ur - ul) / (pc.xf[i + 1] - pc.xf[i]), hoop),
                &dvm[..nm],
                dt,
                params.mixed_cell_yield,
            );
            if i >= NG && i < n - NG {
                stats.plastic_work += w;
            }
        }
    }

    // --- Remap. Slopes of the Lagrangian state for donors NG-1..n-NG+1 (pure cells only). ---
    for i in NG - 2..n - NG + 2 {
        let mass: f64 = (0..nm).map(|m| pc.mass[m * n + i]).sum();
        pc.scratch.u[i] = if mass > 0.0 { pc.mom_n[i] / mass } else { 0.0 };
        let mut ke = if mass > 0.0 {
            0.5 * pc.mom_n[i] * pc.mom_n[i] / mass
        } else {
            0.0
        };
        for t in 0..nt {
            let pt = pc.mom_t[t * n + i];
            if mass > 0.0 {
                ke += 0.5 * pt * pt / mass;
            }
        }
        pc.scratch.ke_l[i] = ke;
        for m in 0..nm {
            let k = m * n + i;
            let (vm, mm) = (pc.vol[k], pc.mass[k]);
            pc.scratch.rho_m[k] = if vm > 0.0 { mm / vm } else { 0.0 };
            pc.scratch.e_m[k] = if mm > 0.0 { pc.ie[k] / mm } else { 0.0 };
        }
    }
    for i in 0..n {
        pc.scratch.du[i] = 0.0;
        for t in 0..nt {
            pc.scratch.dut[t * n + i] = 0.0;
        }
        for m in 0..nm {
            pc.scratch.drho[m * n + i] = 0.0;
            pc.scratch.de[m * n + i] = 0.0;
        }
    }
    // Reconstruction geometry of the Lagrangian cells (the end faces stay put: only cells
    // 1..n-1 enter the slopes below).
    pc.scratch.xl[0] = pc.xf[0];
    pc.scratch.xl[n] = pc.xf[n];
    let xl = std::mem::take(&mut pc.scratch.xl);
    reconstruction_geometry(pc.radial, &xl, &mut pc.scratch, n);
    pc.scratch.xl = xl;
    for i in NG - 1..n - NG + 1 {
        let s = &mut pc.scratch;
        let (gl, gr) = (s.gl[i], s.gr[i]);
        s.du[i] = van_leer((s.u[i] - s.u[i - 1]) * gl, (s.u[i + 1] - s.u[i]) * gr);
        for t in 0..nt {
            let q = |j: usize| {
                let mass: f64 = (0..nm).map(|m| pc.mass[m * n + j]).sum();
                if mass > 0.0 {
                    pc.mom_t[t * n + j] / mass
                } else {
                    0.0
                }
            };
            s.dut[t * n + i] = van_leer((q(i) - q(i - 1)) * gl, (q(i + 1) - q(i)) * gr);
        }
        // Density and energy slopes only where the donor and both neighbours are the same
        // single material: across interfaces the remap stays first order in ρ_m and e_m.
        let pure = |j: usize| -> Option<usize> {
            let mut found = None;
            for m in 0..nm {
                if s.active[m * n + j] {
                    if found.is_some() {
                        return None;
                    }
                    found = Some(m);
                }
            }
            found
        };
        if let (Some(a), Some(b), Some(c)) = (pure(i - 1), pure(i), pure(i + 1)) {
            if a == b && b == c {
                let k = b * n + i;
                s.drho[k] = van_leer(
                    (s.rho_m[k] - s.rho_m[k - 1]) * gl,
                    (s.rho_m[k + 1] - s.rho_m[k]) * gr,
                );
                s.de[k] = van_leer(
                    (s.e_m[k] - s.e_m[k - 1]) * gl,
                    (s.e_m[k + 1] - s.e_m[k]) * gr,
                );
            }
        }
    }

    // Fluxes through faces NG-1..=n-NG. A donor that expanded past both its faces gives a slab
    // to each neighbour: faces are taken in order, so what its low face took (material volume
    // and mass) is remembered and is not available to its high face (face NG-1 is computed
    // for that record of cell NG only).
    let nf = n + 1;
    let mut taken_from = usize::MAX;
    let mut taken_v = [0.0f64; 16];
    let mut taken_m = [0.0f64; 16];
    for k in NG - 1..=n - NG {
        let (x0, x1) = (pc.xf[k], pc.scratch.xl[k]);
        let dvol = pc.vol_between(x0.min(x1), x0.max(x1));
        let sign = if x1 >= x0 { 1.0 } else { -1.0 };
        let d = if x1 >= x0 { k - 1 } else { k };
        // Slab position within the donor (fractions of its Lagrangian width).
        let (dl, dr) = (pc.scratch.xl[d], pc.scratch.xl[d + 1]);
        let w = dr - dl;
        let (from, to) = if d == k - 1 {
            (((x0 - dl) / w).clamp(0.0, 1.0), 1.0)
        } else {
            (0.0, ((x0 - dl) / w).clamp(0.0, 1.0))
        };
        // Slab centroid offset from the donor's centroid, in donor widths.
        let xi = if pc.radial {
            (centroid(true, x0.min(x1), x0.max(x1)) - pc.scratch.cen[d]) / w
        } else {
            0.5 * (from + to) - 0.5
        };
        if dvol > pc.scratch.vol_l[d] {
            return Err(SweepError::Tangled {
                cell: d,
                volume: pc.scratch.vol_l[d] - dvol,
            });
        }
        if taken_from != d {
            taken_v[..nm].fill(0.0);
            taken_m[..nm].fill(0.0);
        }
        let mut avail = [0.0f64; 16];
        let mut dv_m = [0.0f64; 16];
        let mut present = 0;
        let mut only = 0;
        for m in 0..nm {
            avail[m] = (pc.vol[m * n + d] - taken_v[m]).max(0.0);
            if avail[m] > 0.0 {
                present += 1;
                only = m;
            }
        }
        if present <= 1 {
            dv_m[only] = dvol;
        } else {
            // Youngs PLIC, onion skin in material order, on the Lagrangian donor: neighbours'
            // fractions from the start of the sweep, the donor's own from its Lagrangian state.
            let vl = pc.scratch.vol_l[d];
            let mut blocks = [[0.0f64; 9]; 16];
            for m in 0..nm {
                blocks[m] = pc.frac_blocks[m * n + d];
                blocks[m][CENTRE] = pc.vol[m * n + d] / vl;
            }
            let face = if d == k - 1 { Face::High } else { Face::Low };
            let thickness = (x1 - x0).abs().min(w);
            let r = match pc.dims {
                1 => {
                    let mut b3 = [[0.0f64; 3]; 16];
                    for m in 0..nm {
                        b3[m] = [blocks[m][3], blocks[m][4], blocks[m][5]];
                    }
                    onion_skin_1d(
                        &b3[..nm],
                        &avail[..nm],
                        w,
                        face,
                        thickness,
                        dvol,
                        &mut dv_m[..nm],
                    )
                }
                2 => onion_skin_2d(
                    &blocks[..nm],
                    &avail[..nm],
                    w,
                    pc.depth,
                    Slab {
                        axis: Axis::X,
                        face,
                        thickness,
                    },
                    dvol,
                    &mut dv_m[..nm],
                ),
                _ => {
                    // 3-D reconstruction is not implemented yet: share by volume fraction.
                    let total: f64 = avail[..nm].iter().sum();
                    for m in 0..nm {
                        dv_m[m] = dvol * avail[m] / total;
                    }
                    Ok(())
                }
            };
            if let Err(e) = r {
                return Err(SweepError::BadState {
                    cell: d,
                    material: 0,
                    what: format!("interface reconstruction failed: {e}"),
                });
            }
        }
        // Mass the donor's other face has already taken this sweep.
        let prior: f64 = if taken_from == d {
            taken_m[..nm].iter().sum()
        } else {
            0.0
        };
        let mut fm_tot = 0.0;
        for m in 0..nm {
            let kd = m * n + d;
            let rho_slab = (pc.scratch.rho_m[kd] + pc.scratch.drho[kd] * xi).max(0.0);
            let e_slab = pc.scratch.e_m[kd] + pc.scratch.de[kd] * xi;
            let dm = (dv_m[m] * rho_slab).min((pc.mass[kd] - taken_m[m]).max(0.0));
            if d == k {
                taken_v[m] = dv_m[m];
                taken_m[m] = dm;
            }
            let kf = m * nf + k;
            pc.scratch.f_vol[kf] = sign * dv_m[m];
            pc.scratch.f_mass[kf] = sign * dm;
            pc.scratch.f_ie[kf] = sign * dm * e_slab;
            for x in 0..nx {
                let ke = (m * nx + x) * n + d;
                pc.scratch.f_extra[(m * nx + x) * nf + k] = sign * dm * pc.extra[ke];
            }
            fm_tot += dm;
        }
        taken_from = if d == k { k } else { usize::MAX };
        // The slab's velocity departs from the donor's mean by at most (what stays) / (what
        // goes) times the slope's departure, so the velocity of what stays in the donor moves
        // no further from the mean than the slope does: a donor that gives up nearly all its
        // mass (a light fill cell that expanded) would otherwise keep a momentum residue on a
        // vanishing mass, i.e. an unbounded velocity.
        let mass_d: f64 = (0..nm).map(|m| pc.mass[m * n + d]).sum();
        let stays = (mass_d - prior - fm_tot).max(0.0);
        let xi_u = if fm_tot > stays {
            xi * stays / fm_tot
        } else {
            xi
        };
        let u_slab = pc.scratch.u[d] + pc.scratch.du[d] * xi_u;
        pc.scratch.f_mom_n[k] = sign * fm_tot * u_slab;
        let mut ke = 0.5 * fm_tot * u_slab * u_slab;
        for t in 0..nt {
            let ut = if mass_d > 0.0 {
                pc.mom_t[t * n + d] / mass_d
            } else {
                0.0
            } + pc.scratch.dut[t * n + d] * xi_u;
            pc.scratch.f_mom_t[t * nf + k] = sign * fm_tot * ut;
            ke += 0.5 * fm_tot * ut * ut;
        }
        pc.scratch.f_ke[k] = sign * ke;
    }

    // Apply to the interior.
    for i in NG..n - NG {
        let (kl, kr) = (i, i + 1);
        let s = &pc.scratch;
        let mut mass = 0.0;
        for m in 0..nm {
            let k = m * n + i;
            pc.vol[k] += s.f_vol[m * nf + kl] - s.f_vol[m * nf + kr];
            let m_old = pc.mass[k];
            let m_new = m_old + s.f_mass[m * nf + kl] - s.f_mass[m * nf + kr];
            for x in 0..nx {
                let ke = (m * nx + x) * n + i;
                let kf = (m * nx + x) * nf;
                let q = pc.extra[ke] * m_old + s.f_extra[kf + kl] - s.f_extra[kf + kr];
                pc.extra[ke] = if m_new > 0.0 { q / m_new } else { 0.0 };
            }
            pc.mass[k] = m_new;
            pc.ie[k] += s.f_ie[m * nf + kl] - s.f_ie[m * nf + kr];
            mass += m_new;
        }
        pc.mom_n[i] += s.f_mom_n[kl] - s.f_mom_n[kr];
        for t in 0..nt {
            pc.mom_t[t * n + i] += s.f_mom_t[t * nf + kl] - s.f_mom_t[t * nf + kr];
        }
        // Kinetic energy the fluxes carried in, minus what the remapped momentum holds: the
        // remap's dissipation, returned to the materials as heat (by mass).
        let ke_carried = s.ke_l[i] + s.f_ke[kl] - s.f_ke[kr];
        let mut ke_new = 0.0;
        if mass > 0.0 {
            ke_new = 0.5 * pc.mom_n[i] * pc.mom_n[i] / mass;
            for t in 0..nt {
                let pt = pc.mom_t[t * n + i];
                ke_new += 0.5 * pt * pt / mass;
            }
        }
        if mass > 0.0 {
            deposit_by_mass(pc, mats, params, i, ke_carried - ke_new);
        }
        let added = apply_floors(pc, mats, i);
        if i >= NG && i < n - NG {
            stats.floor_energy += added;
        }
        // Volumes: the fluxes close the Eulerian volume to round-off; remove that residue.
        let v = pc.cell_volume(i);
        let vsum: f64 = (0..nm).map(|m| pc.vol[m * n + i].max(0.0)).sum();
        for m in 0..nm {
            let k = m * n + i;
            pc.vol[k] = if vsum > 0.0 {
                pc.vol[k].max(0.0) * v / vsum
            } else {
                0.0
            };
            if pc.mass[k] < 0.0 || !pc.mass[k].is_finite() || !pc.ie[k].is_finite() {
                return Err(SweepError::BadState {
                    cell: i,
                    material: m,
                    what: format!(
                        "mass {:e} kg, internal energy {:e} J after the remap",
                        pc.mass[k], pc.ie[k]
                    ),
                });
            }
        }
    }
    Ok(stats)
}
