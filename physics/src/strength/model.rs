//! Strength models: the per-material deviatoric stress update and yield, point by point.
//!
//! Everything here works on one material in one cell and allocates nothing, so the hydro sweep
//! can call it per cell:
//!
//! 1. [`StrengthModel::strength`] gives the shear modulus G and the yield stress Y at the
//!    material's current state ([`MaterialPoint`]: density, pressure, temperature, energy,
//!    bulk modulus, plastic strain and rate, damage, phase) and its model-specific history.
//! 2. [`jaumann_trial`] advances the deviator with the hypoelastic Jaumann-rate law
//!    ṡ = 2G D′ + W s − s W over Δt, rotating with the Hughes–Winget (Cayley) incremental
//!    rotation, which is exactly orthogonal, so a rigid spin preserves every invariant to
//!    round-off.
//! 3. [`radial_return`] maps the trial deviator back to the von Mises surface (Wilkins 1964).
//! 4. [`update_deviator`] chains the three and lets the model update its history.
//!
//! **Yield convention.** Every yield stress that crosses this interface is the limit on the
//! *equivalent stress* σ_eq = √(3 J2), J2 = ½ s:s: the material is elastic while σ_eq ≤ Y.
//! A model whose parameters are given in the √J2 convention converts them when it is built
//! (see [`super::YieldConvention`]).
//!
//! **Energy.** The hydro adds the deviatoric stress power to the internal energy,
//! ρ Δe = ½(sⁿ + sⁿ⁺¹) : D Δt (see [`deviatoric_work`]). That single term already contains
//! both the elastic (stored, recoverable) shear energy and the plastic dissipation. The plastic
//! work returned by the radial return is therefore a *diagnostic* (and an input to models such
//! as crack-zone heating that redistribute it); it must not be added to the energy again.
//!
//! **Component mapping.** [`SymTensor`] is a full symmetric 3×3 tensor. In r–z the axes map as
//! x = r, y = z, and the third axis is the hoop direction: `xx` = s_rr, `yy` = s_zz,
//! `zz` = s_θθ, `xy` = s_rz, `yz` = `zx` = 0. In 2-D plane strain `zz` is the out-of-plane
//! component, which is non-zero in general: D_zz = 0 but D′_zz = −⅓ tr D. [`StressLayout`]
//! converts to and from the per-material storage order of [`crate::state::stress_components`].
//!
//! References: M. L. Wilkins (1964), "Calculation of elastic-plastic flow", Methods Comput.
//! Phys. 3, 211 (hypoelastic update and radial return); T. J. R. Hughes & J. Winget (1980),
//! "Finite rotation effects in numerical integration of rate constitutive equations arising in
//! large-deformation analysis", Int. J. Numer. Meth. Eng. 15, 1862 (incremental rotation);
//! J. K. Dienes (1979), "On the analysis of rotation and stress rate in deforming bodies",
//! Acta Mech. 32, 217 (the simple-shear solution of the Jaumann rate); J. C. Simo &
//! T. J. R. Hughes (1998), *Computational Inelasticity*, §3.3 (return mapping, dissipation);
//! O. K. Smith (1961), "Eigenvalues of a symmetric 3 × 3 matrix", Commun. ACM 4, 168.

use super::{MeltSpec, ParamError, StrengthSpec, VonMisesParams};
use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A 3×3 matrix, row-major: `m[i][j]` is row i, column j.
pub type Mat3 = [[f64; 3]; 3];

const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn matmul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}

/// A symmetric 3×3 tensor by its six independent components. The unit is the caller's: a
/// stress in Pa (the [`Deviator`] use), a strain rate in 1/s, …
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct SymTensor {
    /// xx component (r–z: rr).
    pub xx: f64,
    /// yy component (r–z: zz, the axial component).
    pub yy: f64,
    /// zz component (r–z: θθ, the hoop component; plane strain: out of plane).
    pub zz: f64,
    /// xy = yx component (r–z: rz).
    pub xy: f64,
    /// yz = zy component (zero in r–z and plane strain).
    pub yz: f64,
    /// zx = xz component (zero in r–z and plane strain).
    pub zx: f64,
}

/// Deviatoric (traceless) stress s = σ + p I, Pa, with σ positive in tension and the pressure
/// p positive in compression. A [`SymTensor`]; the functions of this module keep it traceless.
pub type Deviator = SymTensor;

impl SymTensor {
    /// All components zero.
    pub const ZERO: SymTensor = SymTensor {
        xx: 0.0,
        yy: 0.0,
        zz: 0.0,
        xy: 0.0,
        yz: 0.0,
        zx: 0.0,
    };

    /// From the six components (xx, yy, zz, xy, yz, zx).
    pub const fn new(xx: f64, yy: f64, zz: f64, xy: f64, yz: f64, zx: f64) -> Self {
        Self {
            xx,
            yy,
            zz,
            xy,
            yz,
            zx,
        }
    }

    /// Diagonal tensor diag(xx, yy, zz).
    pub const fn diagonal(xx: f64, yy: f64, zz: f64) -> Self {
        Self::new(xx, yy, zz, 0.0, 0.0, 0.0)
    }

    /// From the axisymmetric components (s_rr, s_zz, s_rz, s_θθ): x = r, y = z, zz = θθ.
    pub const fn from_rz(rr: f64, zz: f64, rz: f64, tt: f64) -> Self {
        Self::new(rr, zz, tt, rz, 0.0, 0.0)
    }

    /// The axisymmetric components [s_rr, s_zz, s_rz, s_θθ] (the inverse of [`Self::from_rz`];
    /// `yz` and `zx` are dropped).
    pub const fn to_rz(&self) -> [f64; 4] {
        [self.xx, self.yy, self.xy, self.zz]
    }

    /// The symmetric part ½(m + mᵀ) of a matrix.
    pub fn sym_of(m: &Mat3) -> Self {
        Self::new(
            m[0][0],
            m[1][1],
            m[2][2],
            0.5 * (m[0][1] + m[1][0]),
            0.5 * (m[1][2] + m[2][1]),
            0.5 * (m[2][0] + m[0][2]),
        )
    }

    /// The full matrix.
    pub fn to_matrix(&self) -> Mat3 {
        [
            [self.xx, self.xy, self.zx],
            [self.xy, self.yy, self.yz],
            [self.zx, self.yz, self.zz],
        ]
    }

    /// Trace t_xx + t_yy + t_zz.
    pub fn trace(&self) -> f64 {
        self.xx + self.yy + self.zz
    }

    /// The deviatoric part t − ⅓ tr(t) I.
    pub fn deviatoric(&self) -> Self {
        let m = self.trace() / 3.0;
        Self {
            xx: self.xx - m,
            yy: self.yy - m,
            zz: self.zz - m,
            ..*self
        }
    }

    /// Double contraction t:u = Σ_ij t_ij u_ij (off-diagonal pairs counted twice).
    pub fn double_dot(&self, u: &SymTensor) -> f64 {
        self.xx * u.xx
            + self.yy * u.yy
            + self.zz * u.zz
            + 2.0 * (self.xy * u.xy + self.yz * u.yz + self.zx * u.zx)
    }

    /// Second invariant of the deviatoric part, J2 = ½ dev(t):dev(t), in the tensor's unit
    /// squared. Evaluated from component differences, so a small round-off trace does not
    /// enter: J2 = [(t_xx − t_yy)² + (t_yy − t_zz)² + (t_zz − t_xx)²]/6 + t_xy² + t_yz² + t_zx².
    pub fn j2(&self) -> f64 {
        let a = self.xx - self.yy;
        let b = self.yy - self.zz;
        let c = self.zz - self.xx;
        (a * a + b * b + c * c) / 6.0 + self.xy * self.xy + self.yz * self.yz + self.zx * self.zx
    }

    /// √J2, the tensor's unit (the iSALE yield measure).
    pub fn sqrt_j2(&self) -> f64 {
        self.j2().sqrt()
    }

    /// Von Mises equivalent value √(3 J2), the tensor's unit. For a stress this is the
    /// equivalent stress σ_eq that this module's yield stresses limit.
    pub fn equivalent(&self) -> f64 {
        (3.0 * self.j2()).sqrt()
    }

    /// Determinant.
    pub fn determinant(&self) -> f64 {
        self.xx * (self.yy * self.zz - self.yz * self.yz)
            - self.xy * (self.xy * self.zz - self.yz * self.zx)
            + self.zx * (self.xy * self.yz - self.yy * self.zx)
    }

    /// Third invariant of the deviatoric part, J3 = det dev(t).
    pub fn j3(&self) -> f64 {
        self.deviatoric().determinant()
    }

    /// Principal invariants [I1, I2, I3] = [tr t, ½((tr t)² − t:t), det t]. For a deviator
    /// I1 = 0, I2 = −J2 and I3 = J3.
    pub fn invariants(&self) -> [f64; 3] {
        let i1 = self.trace();
        [
            i1,
            0.5 * (i1 * i1 - self.double_dot(self)),
            self.determinant(),
        ]
    }

    /// Eigenvalues (principal values), largest first, by the closed-form trigonometric method
    /// of Smith (1961).
    pub fn eigenvalues(&self) -> [f64; 3] {
        let p1 = self.xy * self.xy + self.yz * self.yz + self.zx * self.zx;
        let q = self.trace() / 3.0;
        let dev = self.deviatoric();
        let p2 = dev.xx * dev.xx + dev.yy * dev.yy + dev.zz * dev.zz + 2.0 * p1;
        if p2 == 0.0 {
            return [q, q, q];
        }
        if p1 == 0.0 {
            let mut d = [self.xx, self.yy, self.zz];
            d.sort_by(|a, b| b.total_cmp(a));
            return d;
        }
        let p = (p2 / 6.0).sqrt();
        // det(dev/p)/2 = cos 3φ, clamped against round-off.
        let r = (0.5 * dev.determinant() / (p * p * p)).clamp(-1.0, 1.0);
        let phi = r.acos() / 3.0;
        let e1 = q + 2.0 * p * phi.cos();
        let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
        [e1, 3.0 * q - e1 - e3, e3]
    }

    /// The rotated tensor Q t Qᵀ for a rotation matrix `q`.
    pub fn rotated(&self, q: &Mat3) -> Self {
        let t = self.to_matrix();
        let qt = matmul(q, &t);
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                r[i][j] = qt[i][0] * q[j][0] + qt[i][1] * q[j][1] + qt[i][2] * q[j][2];
            }
        }
        Self::new(r[0][0], r[1][1], r[2][2], r[0][1], r[1][2], r[0][2])
    }
}

impl Add for SymTensor {
    type Output = SymTensor;
    fn add(self, u: SymTensor) -> SymTensor {
        SymTensor::new(
            self.xx + u.xx,
            self.yy + u.yy,
            self.zz + u.zz,
            self.xy + u.xy,
            self.yz + u.yz,
            self.zx + u.zx,
        )
    }
}

impl AddAssign for SymTensor {
    fn add_assign(&mut self, u: SymTensor) {
        *self = *self + u;
    }
}

impl Sub for SymTensor {
    type Output = SymTensor;
    fn sub(self, u: SymTensor) -> SymTensor {
        self + (-u)
    }
}

impl Neg for SymTensor {
    type Output = SymTensor;
    fn neg(self) -> SymTensor {
        self * -1.0
    }
}

impl Mul<f64> for SymTensor {
    type Output = SymTensor;
    fn mul(self, f: f64) -> SymTensor {
        SymTensor::new(
            self.xx * f,
            self.yy * f,
            self.zz * f,
            self.xy * f,
            self.yz * f,
            self.zx * f,
        )
    }
}

/// Storage order of the deviatoric stress components per mesh kind, matching
/// [`crate::state::stress_components`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StressLayout {
    /// 1-D planar (uniaxial strain): `s_xx`, `s_yy`, `s_zz`.
    Uniaxial,
    /// 2-D planar (plane strain): `s_xx`, `s_yy`, `s_xy`, `s_zz` (out of plane).
    PlaneStrain,
    /// 2-D axisymmetric: `s_rr`, `s_zz`, `s_rz`, `s_tt` (hoop).
    Axisymmetric,
    /// 3-D: `s_xx`, `s_yy`, `s_zz`, `s_xy`, `s_yz`, `s_zx`.
    ThreeD,
}

impl StressLayout {
    /// The layout of a mesh with `dims` dimensions (1, 2 or 3), r–z when `axisymmetric`.
    pub fn new(dims: usize, axisymmetric: bool) -> Self {
        match (dims, axisymmetric) {
            (1, _) => StressLayout::Uniaxial,
            (2, false) => StressLayout::PlaneStrain,
            (2, true) => StressLayout::Axisymmetric,
            _ => StressLayout::ThreeD,
        }
    }

    /// Number of stored components.
    pub fn len(self) -> usize {
        match self {
            StressLayout::Uniaxial => 3,
            StressLayout::PlaneStrain | StressLayout::Axisymmetric => 4,
            StressLayout::ThreeD => 6,
        }
    }

    /// Always false: every layout stores at least three components.
    pub fn is_empty(self) -> bool {
        false
    }

    /// Reads a deviator from stored components `c` (Pa); components the layout does not store
    /// are zero, and a missing entry of a short slice reads as zero.
    pub fn load(self, c: &[f64]) -> Deviator {
        let g = |i: usize| c.get(i).copied().unwrap_or(0.0);
        match self {
            StressLayout::Uniaxial => SymTensor::diagonal(g(0), g(1), g(2)),
            StressLayout::PlaneStrain | StressLayout::Axisymmetric => {
                SymTensor::new(g(0), g(1), g(3), g(2), 0.0, 0.0)
            }
            StressLayout::ThreeD => SymTensor::new(g(0), g(1), g(2), g(3), g(4), g(5)),
        }
    }

    /// Writes the stored components of `s` (Pa) into `c`; entries beyond a short slice are
    /// skipped.
    pub fn store(self, s: &Deviator, c: &mut [f64]) {
        let vals: [f64; 6] = match self {
            StressLayout::Uniaxial => [s.xx, s.yy, s.zz, 0.0, 0.0, 0.0],
            StressLayout::PlaneStrain | StressLayout::Axisymmetric => {
                [s.xx, s.yy, s.xy, s.zz, 0.0, 0.0]
            }
            StressLayout::ThreeD => [s.xx, s.yy, s.zz, s.xy, s.yz, s.zx],
        };
        for (dst, v) in c.iter_mut().zip(vals.iter().take(self.len())) {
            *dst = *v;
        }
    }
}

/// Velocity gradient L, 1/s: `l[i][j]` = ∂v_i/∂x_j.
///
/// In r–z (x = r, y = z, third axis θ) the hoop entry is L_θθ = v_r/r; use
/// [`VelocityGradient::axisymmetric`]. Strain rate D = ½(L + Lᵀ), spin W = ½(L − Lᵀ).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct VelocityGradient {
    /// The matrix ∂v_i/∂x_j, 1/s.
    pub l: Mat3,
}

impl VelocityGradient {
    /// From the full matrix `l[i][j]` = ∂v_i/∂x_j, 1/s.
    pub const fn new(l: Mat3) -> Self {
        Self { l }
    }

    /// Uniaxial strain along x: only ∂v_x/∂x (1/s).
    pub const fn uniaxial(dvx_dx: f64) -> Self {
        Self::new([[dvx_dx, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    }

    /// Plane strain in x–y (all 1/s); no out-of-plane velocity.
    pub const fn plane(dvx_dx: f64, dvx_dy: f64, dvy_dx: f64, dvy_dy: f64) -> Self {
        Self::new([
            [dvx_dx, dvx_dy, 0.0],
            [dvy_dx, dvy_dy, 0.0],
            [0.0, 0.0, 0.0],
        ])
    }

    /// Axisymmetric r–z without swirl (all 1/s): x = r, y = z, third axis θ with
    /// L_θθ = v_r/r (use ∂v_r/∂r on the axis, where v_r/r → ∂v_r/∂r).
    pub const fn axisymmetric(
        dvr_dr: f64,
        dvr_dz: f64,
        dvz_dr: f64,
        dvz_dz: f64,
        vr_over_r: f64,
    ) -> Self {
        Self::new([
            [dvr_dr, dvr_dz, 0.0],
            [dvz_dr, dvz_dz, 0.0],
            [0.0, 0.0, vr_over_r],
        ])
    }

    /// Strain rate D = ½(L + Lᵀ), 1/s.
    pub fn strain_rate(&self) -> SymTensor {
        SymTensor::sym_of(&self.l)
    }

    /// Dilatation rate tr D = ∇·v, 1/s.
    pub fn dilatation_rate(&self) -> f64 {
        self.l[0][0] + self.l[1][1] + self.l[2][2]
    }

    /// Deviatoric strain rate D′ = D − ⅓ tr(D) I, 1/s.
    pub fn deviatoric_strain_rate(&self) -> SymTensor {
        self.strain_rate().deviatoric()
    }

    /// Spin W = ½(L − Lᵀ), 1/s.
    pub fn spin(&self) -> Spin {
        let l = &self.l;
        Spin {
            xy: 0.5 * (l[0][1] - l[1][0]),
            yz: 0.5 * (l[1][2] - l[2][1]),
            zx: 0.5 * (l[2][0] - l[0][2]),
        }
    }
}

/// Spin tensor W (skew), 1/s, by its three independent components W_xy = −W_yx,
/// W_yz = −W_zy, W_zx = −W_xz. In r–z only `xy` = ½(∂v_r/∂z − ∂v_z/∂r) is non-zero.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Spin {
    /// W_xy, 1/s.
    pub xy: f64,
    /// W_yz, 1/s.
    pub yz: f64,
    /// W_zx, 1/s.
    pub zx: f64,
}

impl Spin {
    /// True when all components are zero (no rotation to apply).
    pub fn is_zero(&self) -> bool {
        self.xy == 0.0 && self.yz == 0.0 && self.zx == 0.0
    }

    /// The skew matrix W, 1/s.
    pub fn matrix(&self) -> Mat3 {
        [
            [0.0, self.xy, -self.zx],
            [-self.xy, 0.0, self.yz],
            [self.zx, -self.yz, 0.0],
        ]
    }

    /// Hughes–Winget incremental rotation over `dt` (s): the Cayley transform
    /// Q = (I − ½ΔtW)⁻¹(I + ½ΔtW) = I + 2(A + A²)/(1 + |a|²), A = ½ΔtW with axial vector a.
    /// Q is orthogonal to round-off for any Δt and agrees with exp(WΔt) to second order; it
    /// turns by 2 atan(|ω|Δt/2) instead of |ω|Δt about the spin axis.
    pub fn cayley(&self, dt: f64) -> Mat3 {
        let h = 0.5 * dt;
        let a = [
            [0.0, h * self.xy, -h * self.zx],
            [-h * self.xy, 0.0, h * self.yz],
            [h * self.zx, -h * self.yz, 0.0],
        ];
        let a2 = matmul(&a, &a);
        let norm2 = h * h * (self.xy * self.xy + self.yz * self.yz + self.zx * self.zx);
        let f = 2.0 / (1.0 + norm2);
        let mut q = IDENTITY;
        for i in 0..3 {
            for j in 0..3 {
                q[i][j] += f * (a[i][j] + a2[i][j]);
            }
        }
        q
    }
}

/// Elastic trial deviator of the hypoelastic Jaumann-rate law ṡ = 2G D′ + W s − s W over `dt`
/// (s), from `s` (Pa), the velocity gradient `l` and the shear modulus `shear_modulus` (G, Pa).
///
/// Integration: s* = Q (sⁿ + G D′Δt) Qᵀ + G D′Δt with the Hughes–Winget rotation Q
/// ([`Spin::cayley`]). Splitting the strain increment 2G D′Δt half before and half after the
/// rotation makes the step second-order accurate for constant L (the commutator term
/// ½Δt²[W, 2G D′] of the exact solution is reproduced), and the exactly orthogonal Q preserves
/// J2, J3 and the eigenvalues under pure spin to round-off. The result is made traceless.
pub fn jaumann_trial(s: &Deviator, l: &VelocityGradient, shear_modulus: f64, dt: f64) -> Deviator {
    let half = l.deviatoric_strain_rate() * (shear_modulus * dt);
    let spin = l.spin();
    let rotated = if spin.is_zero() {
        *s + half
    } else {
        (*s + half).rotated(&spin.cayley(dt))
    };
    (rotated + half).deviatoric()
}

/// Result of a radial return ([`radial_return`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReturnMap {
    /// Deviator on or inside the yield surface, Pa.
    pub stress: Deviator,
    /// Equivalent stress √(3 J2) of the trial deviator, Pa.
    pub trial_equivalent: f64,
    /// Equivalent plastic strain increment Δε̄_p = (σ*_eq − Y)/(3G), dimensionless; zero when
    /// elastic. The measure is ε̄_p = ∫ √(⅔ ε̇ᵖ:ε̇ᵖ) dt.
    pub plastic_strain_increment: f64,
    /// Plastic work dissipated in the step per unit volume, J/m³: sⁿ⁺¹ : Δεᵖ with
    /// Δεᵖ = (s* − sⁿ⁺¹)/(2G), which equals Y Δε̄_p. A diagnostic: it is already part of the
    /// deviatoric stress power the hydro adds to the internal energy.
    pub plastic_work: f64,
    /// True when the trial state lay outside the yield surface.
    pub yielded: bool,
}

/// Radial return of the trial deviator `trial` (Pa) to the von Mises surface
/// √(3 J2) = Y (Wilkins 1964): if σ*_eq = √(3 J2*) > Y, s = (Y/σ*_eq) s*.
///
/// `yield_stress` is Y in the equivalent-stress convention (Pa; a negative or NaN value is
/// taken as zero), `shear_modulus` the G (Pa) used for the trial. For elastic–perfectly plastic
/// von Mises flow with an associated flow rule the return is exact (the flow direction does
/// not change during the step). The plastic strain increment is (σ*_eq − Y)/(3G) (zero if
/// G ≤ 0) and the dissipated work Y Δε̄_p.
pub fn radial_return(trial: &Deviator, yield_stress: f64, shear_modulus: f64) -> ReturnMap {
    let y = if yield_stress > 0.0 {
        yield_stress
    } else {
        0.0
    };
    let eq = trial.equivalent();
    if eq <= y {
        return ReturnMap {
            stress: *trial,
            trial_equivalent: eq,
            plastic_strain_increment: 0.0,
            plastic_work: 0.0,
            yielded: false,
        };
    }
    let stress = if y > 0.0 {
        *trial * (y / eq)
    } else {
        SymTensor::ZERO
    };
    let dep = if shear_modulus > 0.0 {
        (eq - y) / (3.0 * shear_modulus)
    } else {
        0.0
    };
    ReturnMap {
        stress,
        trial_equivalent: eq,
        plastic_strain_increment: dep,
        plastic_work: y * dep,
        yielded: true,
    }
}

/// Deviatoric stress work per unit volume over a step, J/m³: ½(sⁿ + sⁿ⁺¹) : D Δt with the
/// strain rate `strain_rate` (D, 1/s) and `dt` (s). This is the term the hydro adds to ρ e
/// (so the internal energy carries the elastic shear energy and the plastic dissipation);
/// it equals ½(sⁿ + sⁿ⁺¹) : D′ Δt because s is traceless.
pub fn deviatoric_work(
    s_old: &Deviator,
    s_new: &Deviator,
    strain_rate: &SymTensor,
    dt: f64,
) -> f64 {
    0.5 * (*s_old + *s_new).double_dot(strain_rate) * dt
}

/// Elastic shear strain energy per unit volume, J/m³: s:s/(4G) = J2/(2G) for the deviator `s`
/// (Pa) and shear modulus `shear_modulus` (G, Pa); zero if G ≤ 0.
pub fn elastic_energy_density(s: &Deviator, shear_modulus: f64) -> f64 {
    if shear_modulus > 0.0 {
        s.j2() / (2.0 * shear_modulus)
    } else {
        0.0
    }
}

/// State of one material in one cell, as a strength model sees it. All SI.
///
/// The caller fills it after the EOS call of the current step (pressure and temperature of the
/// current step, as iSALE does); the yield stress is evaluated once per step from it
/// (explicit in ε̄_p and its rate, which are the values at the start of the step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialPoint {
    /// Material density ρ, kg/m³.
    pub density: f64,
    /// Pressure p, Pa (positive in compression).
    pub pressure: f64,
    /// Temperature T, K.
    pub temperature: f64,
    /// Specific internal energy e, J/kg.
    pub specific_energy: f64,
    /// Bulk modulus K = ρ c² from the EOS, Pa (models that derive G from a Poisson ratio use it).
    pub bulk_modulus: f64,
    /// Equivalent plastic strain ε̄_p, dimensionless.
    pub plastic_strain: f64,
    /// Equivalent plastic strain rate, 1/s (from the previous step).
    pub plastic_strain_rate: f64,
    /// Damage D, dimensionless in [0, 1] (0 intact).
    pub damage: f64,
    /// Set by the caller when it already knows the material is liquid or vapour (a phase flag
    /// from the EOS, a vapour density threshold): the model then returns no strength whatever
    /// its own melt criterion says.
    pub melted: bool,
}

impl MaterialPoint {
    /// A point with density `density` (kg/m³), pressure `pressure` (Pa), temperature
    /// `temperature` (K), specific energy `specific_energy` (J/kg) and bulk modulus
    /// `bulk_modulus` (Pa); no plastic strain, no damage, not flagged melted.
    pub const fn new(
        density: f64,
        pressure: f64,
        temperature: f64,
        specific_energy: f64,
        bulk_modulus: f64,
    ) -> Self {
        Self {
            density,
            pressure,
            temperature,
            specific_energy,
            bulk_modulus,
            plastic_strain: 0.0,
            plastic_strain_rate: 0.0,
            damage: 0.0,
            melted: false,
        }
    }
}

/// Elastic shear modulus and yield stress of a material at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strength {
    /// Shear modulus G, Pa. Zero: no elastic shear response (fluid, melt, vapour).
    pub shear_modulus: f64,
    /// Yield stress Y, Pa, limit on the equivalent stress √(3 J2).
    pub yield_stress: f64,
}

impl Strength {
    /// No strength: G = 0, Y = 0. The update sets the deviator to zero.
    pub const NONE: Strength = Strength {
        shear_modulus: 0.0,
        yield_stress: 0.0,
    };

    /// True when the material has no elastic shear response (G not > 0): the update zeroes the
    /// deviator and reports no plastic strain.
    pub fn is_fluid(&self) -> bool {
        !matches!(
            self.shear_modulus.partial_cmp(&0.0),
            Some(std::cmp::Ordering::Greater)
        )
    }

    /// True when the material carries deviatoric stress at this point (G > 0 and Y > 0):
    /// "strength-bearing" for [`YieldAveraging::StrengthBearing`].
    pub fn bears_strength(&self) -> bool {
        self.shear_modulus > 0.0 && self.yield_stress > 0.0
    }
}

/// A strength model: shear modulus and yield stress of a material as functions of its state.
///
/// Yield stresses are always in the equivalent-stress convention (√(3 J2) ≤ Y). Models keep
/// per-material history variables of their own (beyond the ε̄_p, rate and damage every
/// material carries) in a slice of length [`StrengthModel::history_len`], named by
/// [`StrengthModel::history_names`], advected with the material's mass by the hydro.
pub trait StrengthModel: Send + Sync + std::fmt::Debug {
    /// Model name as written in decks (`"none"`, `"von_mises"`, ...).
    fn model(&self) -> &'static str;

    /// Shear modulus (Pa) and yield stress (Pa, equivalent convention) at `point` with the
    /// model's `history`. [`Strength::NONE`] when the material cannot carry shear there (melt,
    /// vapour, a fluid model).
    fn strength(&self, point: &MaterialPoint, history: &[f64]) -> Strength;

    /// Shear modulus G, Pa (the `shear_modulus` of [`StrengthModel::strength`]).
    fn shear_modulus(&self, point: &MaterialPoint, history: &[f64]) -> f64 {
        self.strength(point, history).shear_modulus
    }

    /// Yield stress Y, Pa, equivalent convention (the `yield_stress` of
    /// [`StrengthModel::strength`]).
    fn yield_stress(&self, point: &MaterialPoint, history: &[f64]) -> f64 {
        self.strength(point, history).yield_stress
    }

    /// The tension, Pa (≥ 0), the material holds where it shares a cell with a material that
    /// cannot take tension (the background fill at a free surface): the hydro lets such a cell
    /// pull on its neighbours that hold the solid down to −tensile_strength, where without
    /// strength it cannot pull at all. 0 (the default): no tension there. A spall or damage
    /// model sets its own.
    fn tensile_strength(&self) -> f64 {
        0.0
    }

    /// Melt temperature at pressure `pressure` (Pa), K, if the model has a melt criterion.
    fn melt_temperature(&self, pressure: f64) -> Option<f64> {
        let _ = pressure;
        None
    }

    /// True for a model that never carries shear (the hydro may skip the update).
    fn is_fluid(&self) -> bool {
        false
    }

    /// Names of the model's own history variables, in storage order.
    fn history_names(&self) -> &'static [&'static str] {
        &[]
    }

    /// Number of the model's own history variables.
    fn history_len(&self) -> usize {
        self.history_names().len()
    }

    /// Initial values of the history variables (default: all zero).
    fn initial_history(&self, history: &mut [f64]) {
        history.fill(0.0);
    }

    /// Advances the history variables after the stress update of a step of `dt` (s) at
    /// `point`, given the step's outcome (plastic strain increment, plastic work, ...).
    /// Default: nothing to do.
    fn advance_history(
        &self,
        point: &MaterialPoint,
        step: &StepOutcome,
        dt: f64,
        history: &mut [f64],
    ) {
        let _ = (point, step, dt, history);
    }
}

/// What one call of [`update_deviator`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutcome {
    /// G and Y used in the step (Pa; Y in the equivalent convention).
    pub strength: Strength,
    /// Equivalent stress √(3 J2) of the elastic trial, Pa.
    pub trial_equivalent: f64,
    /// Equivalent plastic strain increment, dimensionless (the caller adds it to ε̄_p).
    pub plastic_strain_increment: f64,
    /// Equivalent plastic strain rate Δε̄_p/Δt, 1/s (zero for Δt ≤ 0).
    pub plastic_strain_rate: f64,
    /// Plastic work dissipated per unit volume, J/m³. Diagnostic only: already contained in
    /// the deviatoric stress power ½(sⁿ + sⁿ⁺¹):D Δt the hydro adds to the internal energy.
    pub plastic_work: f64,
    /// True when the return was active.
    pub yielded: bool,
}

/// The point-wise strength update of one material over a step `dt` (s): evaluates G and Y
/// with `model` at `point`, advances the deviator `s` (Pa) in place with the Jaumann-rate
/// trial ([`jaumann_trial`]) under the velocity gradient `l` and returns it to the yield
/// surface ([`radial_return`]); then lets the model advance its `history`.
///
/// With no strength ([`Strength::is_fluid`]) the deviator is set to zero and no plastic
/// strain is reported. Allocation-free; the caller accumulates ε̄_p and stores the rate.
pub fn update_deviator<M: StrengthModel + ?Sized>(
    model: &M,
    point: &MaterialPoint,
    history: &mut [f64],
    l: &VelocityGradient,
    dt: f64,
    s: &mut Deviator,
) -> StepOutcome {
    update_deviator_scaled(model, point, history, l, dt, s, 1.0)
}

/// [`update_deviator`] with the yield stress multiplied by `yield_scale` (dimensionless, ≥ 1)
/// in the return: in a mixed cell averaged over its strength-bearing materials
/// ([`YieldAveraging::StrengthBearing`]) a material returns to Y/φ, φ the cell's
/// strength-bearing volume fraction (at least [`STRENGTH_BEARING_MIN_FRACTION`]), so that the
/// cell deviator Σ f s can reach Y. The reported strength is the model's.
pub fn update_deviator_scaled<M: StrengthModel + ?Sized>(
    model: &M,
    point: &MaterialPoint,
    history: &mut [f64],
    l: &VelocityGradient,
    dt: f64,
    s: &mut Deviator,
    yield_scale: f64,
) -> StepOutcome {
    let strength = model.strength(point, history);
    let out = if strength.is_fluid() {
        *s = SymTensor::ZERO;
        StepOutcome {
            strength: Strength::NONE,
            trial_equivalent: 0.0,
            plastic_strain_increment: 0.0,
            plastic_strain_rate: 0.0,
            plastic_work: 0.0,
            yielded: false,
        }
    } else {
        let trial = jaumann_trial(s, l, strength.shear_modulus, dt);
        let ret = radial_return(
            &trial,
            strength.yield_stress * yield_scale,
            strength.shear_modulus,
        );
        *s = ret.stress;
        StepOutcome {
            strength,
            trial_equivalent: ret.trial_equivalent,
            plastic_strain_increment: ret.plastic_strain_increment,
            plastic_strain_rate: if dt > 0.0 {
                ret.plastic_strain_increment / dt
            } else {
                0.0
            },
            plastic_work: ret.plastic_work,
            yielded: ret.yielded,
        }
    };
    model.advance_history(point, &out, dt, history);
    out
}

/// How a mixed cell's yield stress is averaged (CTH-like switches, for like-for-like
/// comparisons with codes that average; deck key `hydro.mixed_cell_yield`, decision note 0021).
///
/// Both are volume-fraction averages; they differ in which materials enter:
/// `Σ f_m Y_m / Σ f_m` over the chosen set. Materials without strength (gas, void, melt) count
/// with Y = 0 in [`YieldAveraging::AllMaterials`], so interface cells are weakened in
/// proportion to their non-solid volume; [`YieldAveraging::StrengthBearing`] leaves them out.
/// With per-material deviators the first is what each material's own return to its Y gives
/// (the cell deviator Σ f s is then bounded by Σ f Y); the second returns each material to
/// Y/max(φ, [`STRENGTH_BEARING_MIN_FRACTION`]) instead ([`update_deviator_scaled`]).
/// [`mixed_cell_strength`] gives the averages of a single cell deviator, for G as well as Y.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum YieldAveraging {
    /// Average over every material in the cell (the default).
    #[default]
    AllMaterials,
    /// Average over the materials that bear strength at this point (G > 0 and Y > 0).
    StrengthBearing,
}

/// Smallest strength-bearing volume fraction φ the [`YieldAveraging::StrengthBearing`]
/// renormalisation divides by (dimensionless): a material returns to Y/max(φ, this). A solid
/// sliver in a gas cell holding Y/φ, unbounded as φ → 0, with the inertia of the sliver tangled
/// a cell of Case 1a′ at 5 cppr (decision note 0021); from half-full cells down the cell's
/// deviator bound falls in proportion to φ, as with the all-materials average, and it is
/// continuous in φ.
pub const STRENGTH_BEARING_MIN_FRACTION: f64 = 0.5;

/// Volume-fraction-weighted cell deviator Σ_m f_m s_m, Pa, from the materials' volume fractions
/// `fractions` (dimensionless, f_m = V_m/V) and deviators `stresses` (Pa). Materials without
/// strength carry s = 0 and so contribute nothing. Pairs beyond the shorter slice are ignored.
pub fn mixed_cell_deviator(fractions: &[f64], stresses: &[Deviator]) -> Deviator {
    let mut s = SymTensor::ZERO;
    for (&f, sm) in fractions.iter().zip(stresses) {
        s += *sm * f;
    }
    s
}

/// Cell shear modulus and yield stress (Pa) of a mixed cell from the materials' volume
/// fractions `fractions` and point strengths `strengths`, averaged as `averaging` says.
/// [`Strength::NONE`] when no material enters the average.
pub fn mixed_cell_strength(
    fractions: &[f64],
    strengths: &[Strength],
    averaging: YieldAveraging,
) -> Strength {
    let (mut w, mut g, mut y) = (0.0, 0.0, 0.0);
    for (&f, st) in fractions.iter().zip(strengths) {
        let bearing = st.bears_strength();
        if averaging == YieldAveraging::StrengthBearing && !bearing {
            continue;
        }
        w += f;
        if bearing {
            g += f * st.shear_modulus;
            y += f * st.yield_stress;
        }
    }
    if w > 0.0 && g > 0.0 {
        Strength {
            shear_modulus: g / w,
            yield_stress: y / w,
        }
    } else {
        Strength::NONE
    }
}

/// How a model obtains its shear modulus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShearModulus {
    /// A constant G, Pa.
    Constant(f64),
    /// From a constant Poisson ratio ν and the EOS bulk modulus K of the point:
    /// G = 3K(1 − 2ν)/(2(1 + ν)) (iSALE's practice).
    PoissonRatio(f64),
}

impl ShearModulus {
    /// G, Pa, given the bulk modulus `bulk_modulus` (K, Pa). Not > 0 for K ≤ 0 with a Poisson
    /// ratio, which the caller treats as no strength.
    pub fn at(&self, bulk_modulus: f64) -> f64 {
        match *self {
            ShearModulus::Constant(g) => g,
            ShearModulus::PoissonRatio(nu) => super::shear_from_bulk(bulk_modulus, nu),
        }
    }
}

/// A fluid: no deviatoric stress ([`StrengthSpec::None`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct NoStrength;

impl StrengthModel for NoStrength {
    fn model(&self) -> &'static str {
        "none"
    }
    fn strength(&self, _point: &MaterialPoint, _history: &[f64]) -> Strength {
        Strength::NONE
    }
    fn is_fluid(&self) -> bool {
        true
    }
}

/// Elastic–perfectly plastic von Mises model: constant yield stress, G constant or from the
/// Poisson ratio, zero strength when melted (von Mises 1913; Wilkins 1964).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VonMises {
    yield_stress: f64,
    shear: ShearModulus,
    melt: Option<MeltSpec>,
    /// Tension held at a free surface, Pa.
    tensile: f64,
}

impl VonMises {
    /// A model with yield stress `yield_stress` (Pa, **equivalent convention** √(3 J2) ≤ Y),
    /// shear modulus rule `shear` and optional melt criterion `melt`.
    pub fn new(
        yield_stress: f64,
        shear: ShearModulus,
        melt: Option<MeltSpec>,
    ) -> Result<Self, ParamError> {
        let params = VonMisesParams {
            yield_stress,
            poisson_ratio: match shear {
                ShearModulus::PoissonRatio(nu) => Some(nu),
                ShearModulus::Constant(_) => None,
            },
            shear_modulus: match shear {
                ShearModulus::Constant(g) => Some(g),
                ShearModulus::PoissonRatio(_) => None,
            },
            yield_convention: super::YieldConvention::Equivalent,
            melt,
            tensile_strength: None,
        };
        Self::from_params(&params)
    }

    /// The model of a deck parameter set (validated here); Y is converted to the equivalent
    /// convention and a given shear modulus takes precedence over the Poisson ratio.
    pub fn from_params(p: &VonMisesParams) -> Result<Self, ParamError> {
        p.validate()?;
        let shear = match (p.shear_modulus, p.poisson_ratio) {
            (Some(g), _) => ShearModulus::Constant(g),
            (None, Some(nu)) => ShearModulus::PoissonRatio(nu),
            (None, None) => {
                return Err(ParamError::new(
                    "poisson_ratio",
                    "von_mises needs `poisson_ratio` or `shear_modulus`",
                ))
            }
        };
        Ok(Self {
            yield_stress: p.equivalent_yield_stress(),
            shear,
            melt: p.melt,
            tensile: p
                .tensile_strength
                .unwrap_or_else(|| p.equivalent_yield_stress()),
        })
    }

    /// Yield stress, Pa, equivalent convention.
    pub fn equivalent_yield_stress(&self) -> f64 {
        self.yield_stress
    }

    /// The shear modulus rule.
    pub fn shear(&self) -> ShearModulus {
        self.shear
    }

    /// The melt criterion, if any.
    pub fn melt(&self) -> Option<MeltSpec> {
        self.melt
    }
}

impl StrengthModel for VonMises {
    fn model(&self) -> &'static str {
        "von_mises"
    }

    /// The deck's `tensile_strength`, by default the yield stress: von Mises bounds the
    /// stress difference, not the mean stress, and the benchmark prescribes no tensile
    /// strength; a solid in uniaxial tension yields at Y (decision note 0019).
    fn tensile_strength(&self) -> f64 {
        self.tensile
    }

    fn strength(&self, point: &MaterialPoint, _history: &[f64]) -> Strength {
        if point.melted
            || self
                .melt
                .is_some_and(|m| m.is_melted(point.pressure, point.temperature))
        {
            return Strength::NONE;
        }
        let g = self.shear.at(point.bulk_modulus);
        if g > 0.0 && g.is_finite() {
            Strength {
                shear_modulus: g,
                yield_stress: self.yield_stress,
            }
        } else {
            Strength::NONE
        }
    }

    fn melt_temperature(&self, pressure: f64) -> Option<f64> {
        self.melt.map(|m| m.melt_temperature(pressure))
    }
}

impl StrengthSpec {
    /// Validates the parameters and builds the model.
    pub fn build(&self) -> Result<Box<dyn StrengthModel>, ParamError> {
        self.validate()?;
        Ok(match self {
            StrengthSpec::None => Box::new(NoStrength),
            StrengthSpec::VonMises(p) => Box::new(VonMises::from_params(p)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strength::{SimonMelt, YieldConvention};

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }

    const S: SymTensor = SymTensor::new(3.0, -1.0, -2.0, 0.5, -0.25, 0.75);

    // J2 from component differences equals ½ s:s for a traceless tensor (identity, exact to
    // round-off), and √(3 J2) of uniaxial stress diag(σ, 0, 0) is |σ| (definition).
    #[test]
    fn invariants_of_a_deviator() {
        let s = S.deviatoric();
        assert!(s.trace().abs() < 1e-15);
        assert!(rel(s.j2(), 0.5 * s.double_dot(&s)) < 1e-15);
        assert!(rel(SymTensor::diagonal(-7.0, 0.0, 0.0).equivalent(), 7.0) < 1e-15);
        let [i1, i2, i3] = s.invariants();
        assert!(i1.abs() < 1e-15);
        assert!(rel(-i2, s.j2()) < 1e-14);
        assert!(rel(i3, s.j3()) < 1e-14);
    }

    // Eigenvalues: their sum, pairwise products and product are I1, I2, I3 (Vieta), to 1e-13;
    // a diagonal tensor returns its sorted diagonal exactly.
    #[test]
    fn eigenvalues_reproduce_invariants() {
        let [a, b, c] = S.eigenvalues();
        assert!(a >= b && b >= c);
        let [i1, i2, i3] = S.invariants();
        assert!((a + b + c - i1).abs() < 1e-13);
        assert!((a * b + b * c + c * a - i2).abs() < 1e-13);
        assert!((a * b * c - i3).abs() < 1e-13);
        assert_eq!(
            SymTensor::diagonal(1.0, 3.0, -2.0).eigenvalues(),
            [3.0, 1.0, -2.0]
        );
    }

    // The Cayley rotation is orthogonal to round-off (QQᵀ = I within 1e-15) and turns a plane
    // rotation by 2 atan(ωΔt/2) (closed form of the Cayley transform).
    #[test]
    fn cayley_is_orthogonal() {
        let w = Spin {
            xy: 0.3,
            yz: -1.1,
            zx: 0.7,
        };
        let q = w.cayley(0.9);
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..3).map(|k| q[i][k] * q[j][k]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((d - want).abs() < 1e-15, "{i}{j} {d}");
            }
        }
        let q = Spin {
            xy: 0.4,
            ..Spin::default()
        }
        .cayley(0.5);
        let theta = 2.0 * (0.4f64 * 0.5 / 2.0).atan();
        assert!((q[0][0] - theta.cos()).abs() < 1e-15);
        assert!((q[0][1] - theta.sin()).abs() < 1e-15);
    }

    // Storage round trip for every layout, and the r–z mapping x = r, y = z, zz = θθ, xy = rz.
    #[test]
    fn layouts_round_trip() {
        for (dims, axi) in [(1, false), (2, false), (2, true), (3, false)] {
            let layout = StressLayout::new(dims, axi);
            assert_eq!(
                layout.len(),
                crate::state::stress_components(dims, axi).len()
            );
            let mut c = [0.0; 6];
            let s = match layout {
                StressLayout::Uniaxial => SymTensor::diagonal(2.0, -1.0, -1.0),
                StressLayout::ThreeD => S,
                _ => SymTensor::new(1.0, 2.0, -3.0, 4.0, 0.0, 0.0),
            };
            layout.store(&s, &mut c);
            assert_eq!(layout.load(&c[..layout.len()]), s);
        }
        let s = SymTensor::from_rz(1.0, 2.0, 3.0, -3.0);
        assert_eq!((s.xx, s.yy, s.xy, s.zz), (1.0, 2.0, 3.0, -3.0));
        assert_eq!(s.to_rz(), [1.0, 2.0, 3.0, -3.0]);
        let mut c = [0.0; 4];
        StressLayout::Axisymmetric.store(&s, &mut c);
        assert_eq!(c, s.to_rz());
    }

    // Mixed cell with half Al (G = 26 GPa, Y = 0.3 GPa), a quarter melted Al and a quarter gas:
    // all-materials average halves G and Y; strength-bearing average keeps them (hand sums).
    #[test]
    fn mixed_cell_averages() {
        let al = Strength {
            shear_modulus: 26e9,
            yield_stress: 0.3e9,
        };
        let f = [0.5, 0.25, 0.25];
        let st = [al, Strength::NONE, Strength::NONE];
        let all = mixed_cell_strength(&f, &st, YieldAveraging::AllMaterials);
        assert!(rel(all.shear_modulus, 13e9) < 1e-15 && rel(all.yield_stress, 0.15e9) < 1e-15);
        let sb = mixed_cell_strength(&f, &st, YieldAveraging::StrengthBearing);
        assert!(rel(sb.shear_modulus, 26e9) < 1e-15 && rel(sb.yield_stress, 0.3e9) < 1e-15);
        let none = mixed_cell_strength(&f, &[Strength::NONE; 3], YieldAveraging::AllMaterials);
        assert_eq!(none, Strength::NONE);

        let s1 = SymTensor::diagonal(2.0, -1.0, -1.0);
        let s = mixed_cell_deviator(&f, &[s1, SymTensor::ZERO, SymTensor::ZERO]);
        assert_eq!(s, SymTensor::diagonal(1.0, -0.5, -0.5));
    }

    // Builder: `none` gives a fluid; von Mises in the √J2 convention becomes √3·Y in the
    // equivalent convention; G from ν = 0.25 is 3K/5 (Landau & Lifshitz §5); Simon melt
    // zeroes strength at and above T_m(p) = 933 K at p = 0; bad melt parameters are refused
    // with the field named.
    #[test]
    fn builder() {
        let fluid = StrengthSpec::None.build().unwrap();
        assert!(fluid.is_fluid() && fluid.model() == "none");
        let pt = MaterialPoint::new(2703.0, 0.0, 300.0, 0.0, 7.5e10);
        assert_eq!(fluid.strength(&pt, &[]), Strength::NONE);

        let p = VonMisesParams {
            yield_stress: 1.0e8,
            poisson_ratio: Some(0.25),
            shear_modulus: None,
            yield_convention: YieldConvention::SqrtJ2,
            melt: Some(MeltSpec::Simon(SimonMelt::ALUMINIUM)),
            tensile_strength: None,
        };
        let m = StrengthSpec::VonMises(p.clone()).build().unwrap();
        assert_eq!(m.model(), "von_mises");
        assert_eq!(m.history_len(), 0);
        let st = m.strength(&pt, &[]);
        assert!(rel(st.yield_stress, 1.0e8 * 3f64.sqrt()) < 1e-15);
        assert!(rel(st.shear_modulus, 0.6 * 7.5e10) < 1e-15);
        assert_eq!(m.melt_temperature(0.0), Some(933.0));
        let hot = MaterialPoint {
            temperature: 933.0,
            ..pt
        };
        assert_eq!(m.strength(&hot, &[]), Strength::NONE);
        let flagged = MaterialPoint { melted: true, ..pt };
        assert_eq!(m.strength(&flagged, &[]), Strength::NONE);

        let mut bad = p;
        bad.melt = Some(MeltSpec::Simon(SimonMelt {
            c: 0.0,
            ..SimonMelt::ALUMINIUM
        }));
        let e = StrengthSpec::VonMises(bad).build().unwrap_err();
        assert_eq!(e.field, "melt.c");
    }
}
