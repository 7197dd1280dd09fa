//! Tillotson EOS, all regions.
//!
//! With η = ρ/ρ0, μ = η − 1, z = 1/η − 1 and ω = 1 + e⁺/(E0 η²) (e⁺ = max(e, 0)):
//!
//! * compressed / cold branch: P_c = (a + b/ω) ρ e + A μ + B_c μ²;
//! * expanded hot branch: P_e = a ρ e + (b ρ e/ω + A μ e^(−βz)) e^(−αz²);
//! * regions: ρ ≥ ρ0 or e ≤ E_iv → P_c (B_c = B in compression); ρ < ρ0 and e ≥ E_cv → P_e;
//!   ρ < ρ0 and E_iv < e < E_cv → P = (1 − w) P_c + w P_e with t = (e − E_iv)/(E_cv − E_iv)
//!   and w = t (`linear`, the classical form) or w = 3t² − 2t³ (`smooth`, default). The
//!   smooth weight gives the same p at both boundaries and at the midpoint, and because
//!   w′ = 0 at t = 0 and 1 it removes the jump of ∂p/∂e (hence of c²) at E_iv and E_cv;
//! * cold expansion (ρ < ρ0 in P_c): B_c = B (`keep_b`, Melosh 1989), B_c = A (`b_equals_a`,
//!   the iSALE convention) or B_c = 0 (`zero_b`, Saito et al. 2008; Brundage 2013).
//!
//! Negative energies (advection undershoot) enter ω as zero, so ω ≥ 1 and the b/ω terms stay
//! finite; p and both derivatives remain continuous at e = 0 because ∂ω/∂e multiplies e.
//! The derivatives returned are the exact partial derivatives of the p returned, in every
//! region. At ρ = ρ0 all branches and their first derivatives coincide, so c² is continuous
//! across ρ0 in every variant.
//!
//! Temperature: Tillotson has none of its own. As in iSALE, a cold-curve reference E_c(ρ) is
//! integrated from (ρ0, 0) with dE_c/dρ = p(ρ, E_c)/ρ² (tabulated once, RK4 in ln ρ from
//! 0.01ρ0 to 10ρ0, cubic Hermite read-back, end values held outside), and
//! T = T0 + (e − E_c(ρ))/c_v.
//!
//! References: Tillotson (1962) General Atomic report GA-3216; Melosh (1989) *Impact
//! Cratering*, Appendix II; Benz & Asphaug (1999) Icarus 142, 5; Brundage (2013) Procedia
//! Eng. 58, 461.

use super::{
    require_positive, scan_density_extent, Eos, EosPoint, OdeTable, ParamError, ValidDomain,
};
use crate::units::ROOM_TEMPERATURE;
use serde::{Deserialize, Serialize};

/// Floor of c² as a fraction of A/ρ0, used only where the raw c² is not positive (cold
/// states in deep tension): c is then 1 % of √(A/ρ0).
pub const C2_FLOOR_FRACTION: f64 = 1.0e-4;

/// Tillotson energies at or above this (J/kg) are taken as a unit slip (erg/g given as J/kg).
pub const ENERGY_IMPLAUSIBLY_LARGE: f64 = 1.0e10;
/// Tillotson energies below this (J/kg) are taken as a unit slip (J/g or MJ/kg given as J/kg).
pub const ENERGY_IMPLAUSIBLY_SMALL: f64 = 1.0e4;

/// Cold-curve table: ln(ρ/ρ0) from −2 ln 10 to ln 10 in steps of ln(10)/1000.
const COLD_TABLE_PER_DECADE: usize = 1000;
const COLD_TABLE_DECADES_BELOW: usize = 2;
const COLD_TABLE_DECADES_ABOVE: usize = 1;

fn default_t0() -> f64 {
    ROOM_TEMPERATURE
}

/// Which B multiplies μ² in the cold branch for ρ < ρ0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ColdExpansion {
    /// B as in compression (Melosh 1989; miluphcuda).
    #[default]
    KeepB,
    /// B replaced by A (iSALE convention).
    BEqualsA,
    /// B = 0 (Saito et al. 2008; Brundage 2013 region IV).
    ZeroB,
}

/// Interpolation between the cold and hot branches for ρ < ρ0, E_iv < e < E_cv.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Transition {
    /// C¹ cubic Hermite weight w = 3t² − 2t³: c² continuous at E_iv and E_cv.
    #[default]
    Smooth,
    /// Classical linear weight w = t: p continuous, c² jumps at E_iv and E_cv.
    Linear,
}

/// Deck parameters of [`Tillotson`]. Energies are specific energies, J/kg.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TillotsonParams {
    /// Reference density ρ0, kg/m³.
    #[serde(with = "crate::units::density")]
    pub rho0: f64,
    /// Linear bulk coefficient A, Pa.
    #[serde(with = "crate::units::pressure")]
    pub bulk_a: f64,
    /// Quadratic coefficient B, Pa.
    #[serde(with = "crate::units::pressure")]
    pub bulk_b: f64,
    /// E0 in ω = 1 + e/(E0 η²), J/kg.
    #[serde(with = "crate::units::specific_energy")]
    pub e0: f64,
    /// Energy of incipient vaporisation E_iv, J/kg.
    #[serde(with = "crate::units::specific_energy")]
    pub e_iv: f64,
    /// Energy of complete vaporisation E_cv, J/kg.
    #[serde(with = "crate::units::specific_energy")]
    pub e_cv: f64,
    /// Tillotson a, dimensionless.
    #[serde(with = "crate::units::dimensionless")]
    pub a: f64,
    /// Tillotson b, dimensionless.
    #[serde(with = "crate::units::dimensionless")]
    pub b: f64,
    /// Expansion exponent α (in e^(−α z²)), dimensionless.
    #[serde(with = "crate::units::dimensionless")]
    pub till_alpha: f64,
    /// Expansion exponent β (in e^(−β z)), dimensionless.
    #[serde(with = "crate::units::dimensionless")]
    pub till_beta: f64,
    /// Specific heat at constant volume c_v, J/(kg K) (temperature only).
    #[serde(with = "crate::units::specific_heat")]
    pub cv: f64,
    /// Reference temperature T0 at (ρ0, e = 0), K (default 293.15 K).
    #[serde(default = "default_t0", with = "crate::units::temperature")]
    pub t0: f64,
    /// Cold-branch B for ρ < ρ0 (default `keep_b`).
    #[serde(default)]
    pub cold_expansion: ColdExpansion,
    /// Interpolation between branches (default `smooth`).
    #[serde(default)]
    pub transition: Transition,
}

fn require_nonnegative(field: &'static str, v: f64, what: &str) -> Result<(), ParamError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format!("{what} must be zero or positive, got {v}"),
        ))
    }
}

fn plausible_energy(field: &'static str, v: f64, what: &str) -> Result<(), ParamError> {
    if v >= ENERGY_IMPLAUSIBLY_LARGE {
        Err(ParamError::new(
            field,
            format!(
                "{what} = {v:e} J/kg is implausibly large (Tillotson energies are of order 1e6 to \
                 1e9 J/kg): probably a unit slip, e.g. erg/g given as J/kg (4.87e12 erg/g is \
                 4.87e8 J/kg); write the unit, e.g. \"487 MJ/kg\""
            ),
        ))
    } else if v < ENERGY_IMPLAUSIBLY_SMALL {
        Err(ParamError::new(
            field,
            format!(
                "{what} = {v:e} J/kg is implausibly small (Tillotson energies are of order 1e6 to \
                 1e9 J/kg): probably a unit slip, e.g. MJ/kg or J/g given as J/kg; write the \
                 unit, e.g. \"4.72e3 J/g\" or \"4.72 MJ/kg\""
            ),
        ))
    } else {
        Ok(())
    }
}

impl TillotsonParams {
    /// Checks positive ρ0, A, E0, c_v, T0; non-negative B, a, b, α, β; E_iv < E_cv; and
    /// rejects energy magnitudes that indicate a unit slip (≥ 1e10 J/kg or < 1e4 J/kg).
    pub fn validate(&self) -> Result<(), ParamError> {
        require_positive("rho0", self.rho0, "reference density")?;
        require_positive("bulk_a", self.bulk_a, "bulk coefficient A")?;
        require_nonnegative("bulk_b", self.bulk_b, "coefficient B")?;
        require_positive("e0", self.e0, "energy E0")?;
        require_positive("e_iv", self.e_iv, "incipient vaporisation energy E_iv")?;
        require_positive("e_cv", self.e_cv, "complete vaporisation energy E_cv")?;
        plausible_energy("e0", self.e0, "E0")?;
        plausible_energy("e_iv", self.e_iv, "E_iv")?;
        plausible_energy("e_cv", self.e_cv, "E_cv")?;
        if self.e_iv >= self.e_cv {
            return Err(ParamError::new(
                "e_iv",
                format!(
                    "incipient vaporisation energy E_iv ({:e} J/kg) must be below complete \
                     vaporisation energy E_cv ({:e} J/kg)",
                    self.e_iv, self.e_cv
                ),
            ));
        }
        require_nonnegative("a", self.a, "Tillotson a")?;
        require_nonnegative("b", self.b, "Tillotson b")?;
        require_nonnegative("till_alpha", self.till_alpha, "Tillotson α")?;
        require_nonnegative("till_beta", self.till_beta, "Tillotson β")?;
        require_positive("cv", self.cv, "specific heat c_v")?;
        require_positive("t0", self.t0, "reference temperature")
    }
}

/// Tillotson EOS (see the module documentation for the regions).
#[derive(Clone, Debug)]
pub struct Tillotson {
    params: TillotsonParams,
    /// B used in the cold branch for ρ < ρ0, Pa.
    b_cold: f64,
    /// 1 / (E_cv − E_iv), kg/J.
    inv_de: f64,
    c2_floor: f64,
    /// E_c against ln(ρ/ρ0), J/kg.
    cold: OdeTable,
    domain: ValidDomain,
}

/// (p, ∂p/∂ρ, ∂p/∂e).
type Branch = (f64, f64, f64);

impl Tillotson {
    /// Builds the model, tabulates the cold curve and finds the valid domain. Call
    /// [`TillotsonParams::validate`] first ([`super::EosSpec::build`] does).
    pub fn new(params: TillotsonParams) -> Self {
        let b_cold = match params.cold_expansion {
            ColdExpansion::KeepB => params.bulk_b,
            ColdExpansion::BEqualsA => params.bulk_a,
            ColdExpansion::ZeroB => 0.0,
        };
        let c2_ref = params.bulk_a / params.rho0;
        // The tables and the domain need the pressure model itself: start with placeholders
        // and fill them in below.
        let mut m = Self {
            b_cold,
            inv_de: 1.0 / (params.e_cv - params.e_iv),
            c2_floor: C2_FLOOR_FRACTION * c2_ref,
            cold: OdeTable::integrate(0.0, 1.0, 1, 0, 0.0, |_, _| 0.0),
            domain: ValidDomain {
                rho_min: params.rho0,
                rho_max: params.rho0,
                e_min: 0.0,
                e_max: 0.0,
            },
            params,
        };
        let h = std::f64::consts::LN_10 / COLD_TABLE_PER_DECADE as f64;
        let below = COLD_TABLE_DECADES_BELOW * COLD_TABLE_PER_DECADE;
        let n = below + COLD_TABLE_DECADES_ABOVE * COLD_TABLE_PER_DECADE;
        let rho0 = m.params.rho0;
        // dE_c/d(ln ρ) = p/ρ.
        m.cold = OdeTable::integrate(-(below as f64) * h, h, n, below, 0.0, |x, e| {
            let rho = rho0 * x.exp();
            m.raw(rho, e).0 / rho
        });

        let (e_iv, e_cv) = (m.params.e_iv, m.params.e_cv);
        let e_min = -0.01 * e_iv;
        let e_max = 10.0 * e_cv;
        let mut energies = vec![e_min, 0.0];
        energies.extend(
            [e_iv, e_cv]
                .iter()
                .flat_map(|&x| [x * (1.0 - 1e-9), x * (1.0 + 1e-9)]),
        );
        energies.extend((0..=64).map(|i| e_min + (e_max - e_min) * i as f64 / 64.0));
        energies.extend((0..=24).map(|i| 1.0e3 * (e_max / 1.0e3).powf(i as f64 / 24.0)));
        let (rho_min, rho_max) = scan_density_extent(
            |rho, e| m.raw_c2(rho, e),
            rho0,
            (0.05 * rho0, 10.0 * rho0),
            600,
            &energies,
            m.c2_floor,
        );
        m.domain = ValidDomain {
            rho_min,
            rho_max,
            e_min,
            e_max,
        };
        m
    }

    /// The parameters the model was built from.
    pub fn params(&self) -> &TillotsonParams {
        &self.params
    }

    /// Cold-curve (isentrope through (ρ0, 0)) energy E_c(ρ), J/kg, at ρ kg/m³.
    pub fn cold_energy(&self, rho: f64) -> f64 {
        self.cold.eval((rho / self.params.rho0).ln())
    }

    /// ω and q = ω − 1 at (η, e), with negative e entering as zero.
    #[inline]
    fn omega(&self, eta: f64, e: f64) -> (f64, f64) {
        let q = e.max(0.0) / (self.params.e0 * eta * eta);
        (1.0 + q, q)
    }

    /// Cold / compressed branch with quadratic coefficient `bc`.
    #[inline]
    fn compressed(&self, rho: f64, e: f64, bc: f64) -> Branch {
        let p = &self.params;
        let eta = rho / p.rho0;
        let mu = eta - 1.0;
        let (w, q) = self.omega(eta, e);
        let pr = p.a + p.b / w;
        // e ∂ω/∂e = q and ρ ∂ω/∂ρ = −2q (both zero for e ≤ 0).
        (
            pr * rho * e + p.bulk_a * mu + bc * mu * mu,
            pr * e + 2.0 * p.b * e * q / (w * w) + (p.bulk_a + 2.0 * bc * mu) / p.rho0,
            rho * (p.a + p.b / (w * w)),
        )
    }

    /// Expanded hot branch.
    #[inline]
    fn expanded(&self, rho: f64, e: f64) -> Branch {
        let p = &self.params;
        let eta = rho / p.rho0;
        let mu = eta - 1.0;
        let z = 1.0 / eta - 1.0;
        let (w, q) = self.omega(eta, e);
        let x = (-p.till_alpha * z * z).exp();
        let y = (-p.till_beta * z).exp();
        // dz/dρ = −(1 + z)/ρ.
        let dz = (1.0 + z) / rho;
        let inner = p.b * rho * e / w + p.bulk_a * mu * y;
        let d_inner = p.b * e * (w + 2.0 * q) / (w * w)
            + p.bulk_a * y / p.rho0
            + p.bulk_a * mu * y * p.till_beta * dz;
        (
            p.a * rho * e + inner * x,
            p.a * e + x * (d_inner + inner * 2.0 * p.till_alpha * z * dz),
            rho * (p.a + p.b * x / (w * w)),
        )
    }

    /// p, ∂p/∂ρ, ∂p/∂e in the region that (ρ, e) falls in.
    #[inline]
    fn raw(&self, rho: f64, e: f64) -> Branch {
        let p = &self.params;
        if rho >= p.rho0 {
            return self.compressed(rho, e, p.bulk_b);
        }
        if e <= p.e_iv {
            return self.compressed(rho, e, self.b_cold);
        }
        if e >= p.e_cv {
            return self.expanded(rho, e);
        }
        let t = (e - p.e_iv) * self.inv_de;
        let (w, dw) = match p.transition {
            Transition::Linear => (t, self.inv_de),
            Transition::Smooth => (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t) * self.inv_de),
        };
        let (pc, pc_r, pc_e) = self.compressed(rho, e, self.b_cold);
        let (pe, pe_r, pe_e) = self.expanded(rho, e);
        (
            pc + w * (pe - pc),
            pc_r + w * (pe_r - pc_r),
            pc_e + w * (pe_e - pc_e) + dw * (pe - pc),
        )
    }

    #[inline]
    fn raw_c2(&self, rho: f64, e: f64) -> f64 {
        let (p, pr, pe) = self.raw(rho, e);
        pr + p / (rho * rho) * pe
    }
}

impl Eos for Tillotson {
    fn model(&self) -> &'static str {
        "tillotson"
    }

    fn reference_density(&self) -> f64 {
        self.params.rho0
    }

    fn reference_energy(&self) -> f64 {
        0.0
    }

    fn evaluate(&self, rho: f64, e: f64) -> EosPoint {
        let (p, dp_drho, dp_de) = self.raw(rho, e);
        // c² = ∂p/∂ρ|_e + (p/ρ²) ∂p/∂e. In the expanded branch the exponential factors make
        // ∂p/∂ρ|_e negative for hot, strongly expanded states, and c² falls to a few m/s while
        // p stays at 10⁸ Pa; the release speed p/(ρc) of such a state (a vapour sliver in the
        // fill) then reaches tens of km/s and collapses the time step. The sound speed takes
        // ∂p/∂ρ|_e at no less than 0, so c² is at least the thermal part (decision note 0023).
        let thermal = p / (rho * rho) * dp_de;
        let raw = dp_drho.max(0.0) + thermal;
        EosPoint {
            p,
            c2: if raw > 0.0 { raw } else { self.c2_floor },
            dp_drho,
            dp_de,
        }
    }

    fn pressure(&self, rho: f64, e: f64) -> f64 {
        self.raw(rho, e).0
    }

    /// T = T0 + (e − E_c(ρ))/c_v, K (not clamped: e below the cold curve gives T < T0).
    fn temperature(&self, rho: f64, e: f64) -> f64 {
        self.params.t0 + (e - self.cold_energy(rho)) / self.params.cv
    }

    fn energy_at_temperature(&self, rho: f64, t: f64) -> f64 {
        self.cold_energy(rho) + self.params.cv * (t - self.params.t0)
    }

    fn specific_heat(&self) -> f64 {
        self.params.cv
    }

    /// e ∈ [−0.01 E_iv, 10 E_cv]; the density interval is found at construction by scanning
    /// outward from ρ0 (to 0.05ρ0 and 10ρ0, steps of about 0.5 % below and 0.4 % above ρ0)
    /// for the raw c² to stay above the floor (1e-4 A/ρ0) on a grid of energies that includes
    /// both sides of E_iv and E_cv, backed off one step. The lower bound is set by the cold
    /// branch in tension (about 0.76ρ0 for the aluminium and basalt sets of the library).
    fn valid_domain(&self) -> ValidDomain {
        self.domain
    }
}
