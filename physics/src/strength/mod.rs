//! Strength: the deck form of a material's deviatoric (shear) response, and the models.
//!
//! This module holds the *parameter* types, their serde forms (`[materials.strength]`,
//! internally tagged by `type`) and their physical checks; [`StrengthSpec::build`] turns them
//! into a [`StrengthModel`]. The point-wise update — the hypoelastic deviatoric stress update
//! with the Jaumann rate (the r–z hoop term enters through L_θθ = v_r/r), the radial return to
//! the yield surface, the mixed-cell averages — is in [`model`].
//!
//! References: R. von Mises (1913), "Mechanik der festen Körper im plastisch-deformablen
//! Zustand", Nachr. Ges. Wiss. Göttingen, Math.-Phys. Kl., 582–592 (the yield criterion);
//! M. L. Wilkins (1964), "Calculation of elastic-plastic flow", Methods Comput. Phys. 3, 211
//! (radial return); L. D. Landau & E. M. Lifshitz, *Theory of Elasticity*, §4–5 (the relation
//! between shear modulus, bulk modulus and Poisson ratio); F. Simon & G. Glatzel (1929),
//! "Bemerkungen zur Schmelzdruckkurve", Z. anorg. allg. Chem. 178, 309 (the melting curve).
//!
//! Yield conventions differ by √3 between code families: the equivalent-stress convention
//! (CTH, Wilkins' KO) yields when √(3 J2) ≥ Y, the √J2 convention (iSALE) when √J2 ≥ Y, with
//! J2 = ½ s:s. Every von Mises parameter set says which one its `yield_stress` belongs to;
//! the built models always work in the equivalent convention.

pub mod model;

pub use model::{
    deviatoric_work, elastic_energy_density, jaumann_trial, mixed_cell_deviator,
    mixed_cell_strength, radial_return, update_deviator, update_deviator_scaled, Deviator,
    MaterialPoint, NoStrength, ReturnMap, ShearModulus, Spin, StepOutcome, Strength, StrengthModel,
    StressLayout, SymTensor, VelocityGradient, VonMises, YieldAveraging,
    STRENGTH_BEARING_MIN_FRACTION,
};

use crate::eos::ParamError;
use crate::units;
use serde::{Deserialize, Serialize};

/// Deck form of a strength model: an internally tagged enum, `type = "..."`.
///
/// `type = "none"` (the default when a material has no `[materials.strength]` table) is a
/// fluid: no deviatoric stress.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum StrengthSpec {
    /// No strength: the deviatoric stress is zero.
    #[default]
    None,
    /// Elastic–perfectly plastic with a constant von Mises yield stress.
    VonMises(VonMisesParams),
}

/// Which invariant of the deviatoric stress `s` the yield stress limits (J2 = ½ s:s).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum YieldConvention {
    /// √(3 J2) ≤ Y: Y is the uniaxial-stress yield strength (CTH, KO, classic metals work).
    #[default]
    Equivalent,
    /// √J2 ≤ Y: Y limits the square root of J2 directly (iSALE and codes that follow it).
    SqrtJ2,
}

impl YieldConvention {
    /// Factor that turns a yield stress in this convention into the equivalent-stress
    /// (√(3 J2)) limit: 1 for [`YieldConvention::Equivalent`], √3 for [`YieldConvention::SqrtJ2`].
    pub fn to_equivalent_factor(self) -> f64 {
        match self {
            YieldConvention::Equivalent => 1.0,
            YieldConvention::SqrtJ2 => 3f64.sqrt(),
        }
    }
}

/// Parameters of the von Mises (constant yield stress) model.
///
/// The elastic shear modulus is either given (`shear_modulus`) or derived from a constant
/// Poisson ratio and the EOS bulk modulus, G = 3K(1 − 2ν) / (2(1 + ν)) (iSALE's practice).
/// At least one of the two must be given; when both are, `shear_modulus` is used and
/// `poisson_ratio` is kept only as a record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VonMisesParams {
    /// Yield stress Y, Pa, in the convention named by `yield_convention`. Must be > 0.
    #[serde(with = "units::pressure")]
    pub yield_stress: f64,
    /// Poisson ratio ν, dimensionless, in the open interval (−1, 0.5).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "units::opt::dimensionless"
    )]
    pub poisson_ratio: Option<f64>,
    /// Shear modulus G, Pa. Must be > 0.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "units::opt::pressure"
    )]
    pub shear_modulus: Option<f64>,
    /// Which stress invariant `yield_stress` limits; default [`YieldConvention::Equivalent`].
    #[serde(default)]
    pub yield_convention: YieldConvention,
    /// Melt criterion: at and above the melt temperature the material has no strength.
    /// None: the model never melts (the caller may still flag a point as melted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub melt: Option<MeltSpec>,
    /// Tension the material holds where it shares a cell with the background fill (a free
    /// surface), Pa, ≥ 0 (decision note 0019). Default: the equivalent yield stress (a solid
    /// in uniaxial tension yields at Y); 0: a free-surface cell cannot pull.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "units::opt::pressure"
    )]
    pub tensile_strength: Option<f64>,
}

impl VonMisesParams {
    /// Yield limit on the equivalent stress √(3 J2), Pa, whatever convention Y was given in.
    pub fn equivalent_yield_stress(&self) -> f64 {
        self.yield_stress * self.yield_convention.to_equivalent_factor()
    }

    /// Shear modulus G, Pa: the given `shear_modulus`, or else 3K(1 − 2ν)/(2(1 + ν)) from the
    /// Poisson ratio and the bulk modulus `bulk_modulus` (K, Pa) supplied by the EOS.
    /// Returns `None` only for a parameter set that fails [`StrengthSpec::validate`].
    pub fn shear_modulus_for(&self, bulk_modulus: f64) -> Option<f64> {
        match (self.shear_modulus, self.poisson_ratio) {
            (Some(g), _) => Some(g),
            (None, Some(nu)) => Some(shear_from_bulk(bulk_modulus, nu)),
            (None, None) => None,
        }
    }

    fn validate(&self) -> Result<(), ParamError> {
        if !(self.yield_stress.is_finite() && self.yield_stress > 0.0) {
            return Err(ParamError::new(
                "yield_stress",
                format!(
                    "expected a yield stress > 0 (a pressure, e.g. \"275 MPa\"), got {} Pa",
                    self.yield_stress
                ),
            ));
        }
        if let Some(nu) = self.poisson_ratio {
            if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
                return Err(ParamError::new(
                    "poisson_ratio",
                    format!("expected a Poisson ratio in the open interval (-1, 0.5), got {nu}"),
                ));
            }
        }
        if let Some(g) = self.shear_modulus {
            if !(g.is_finite() && g > 0.0) {
                return Err(ParamError::new(
                    "shear_modulus",
                    format!(
                        "expected a shear modulus > 0 (a pressure, e.g. \"26 GPa\"), got {g} Pa"
                    ),
                ));
            }
        }
        if self.poisson_ratio.is_none() && self.shear_modulus.is_none() {
            return Err(ParamError::new(
                "poisson_ratio",
                "von_mises needs `poisson_ratio` (in (-1, 0.5)) or `shear_modulus` \
                 (a pressure > 0), or both",
            ));
        }
        if let Some(t) = self.tensile_strength {
            if !(t.is_finite() && t >= 0.0) {
                return Err(ParamError::new(
                    "tensile_strength",
                    format!(
                        "expected a tensile strength >= 0 (a pressure, e.g. \"50 MPa\"; 0: \
                         a free surface cannot pull), got {t} Pa"
                    ),
                ));
            }
        }
        if let Some(m) = &self.melt {
            m.validate()?;
        }
        Ok(())
    }
}

/// Deck form of a melt criterion (`melt = { type = "simon", ... }` in a strength table).
/// At and above the melt temperature a material has no strength (G = 0, Y = 0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum MeltSpec {
    /// Simon melting curve T_m(p) = T_m0 (1 + p/a)^(1/c).
    Simon(SimonMelt),
}

impl MeltSpec {
    /// Melt temperature at pressure `pressure` (Pa, positive in compression), K.
    pub fn melt_temperature(&self, pressure: f64) -> f64 {
        match self {
            MeltSpec::Simon(s) => s.melt_temperature(pressure),
        }
    }

    /// True when temperature `temperature` (K) is at or above the melt temperature at
    /// `pressure` (Pa). A NaN temperature counts as melted (no strength on bad data).
    pub fn is_melted(&self, pressure: f64, temperature: f64) -> bool {
        !matches!(
            temperature.partial_cmp(&self.melt_temperature(pressure)),
            Some(std::cmp::Ordering::Less)
        )
    }

    /// Checks the parameters; `ParamError::field` is relative to the strength table
    /// (`"melt.t_m0"`, ...).
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            MeltSpec::Simon(s) => s.validate(),
        }
    }
}

/// Simon melting curve T_m(p) = T_m0 (1 + p/a)^(1/c) (Simon & Glatzel 1929; the form and
/// parameter names of iSALE's TMELT0, ASIMON, CSIMON).
///
/// For p ≤ −a the bracket is taken as zero (T_m = 0: no solid can exist at such a tension),
/// which keeps the curve defined for every pressure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimonMelt {
    /// Zero-pressure melt temperature T_m0, K. Must be > 0.
    #[serde(with = "units::temperature")]
    pub t_m0: f64,
    /// Simon pressure a, Pa. Must be > 0.
    #[serde(with = "units::pressure")]
    pub a: f64,
    /// Simon exponent c, dimensionless. Must be > 0.
    #[serde(with = "units::dimensionless")]
    pub c: f64,
}

impl SimonMelt {
    /// Aluminium: T_m0 = 933 K, a = 6.0 GPa, c = 3.0, the Simon constants of the iSALE
    /// aluminium-impactor inputs of Raducan et al. (2019), Icarus 329, 282 (T_m0 is the melting
    /// point of pure Al, 933.5 K; the Al-6061 solidus and liquidus are lower, ≈ 855 K and
    /// ≈ 925 K).
    pub const ALUMINIUM: SimonMelt = SimonMelt {
        t_m0: 933.0,
        a: 6.0e9,
        c: 3.0,
    };

    /// Melt temperature at pressure `pressure` (Pa), K.
    pub fn melt_temperature(&self, pressure: f64) -> f64 {
        let base = (1.0 + pressure / self.a).max(0.0);
        self.t_m0 * base.powf(1.0 / self.c)
    }

    fn validate(&self) -> Result<(), ParamError> {
        let checks = [
            (
                "melt.t_m0",
                self.t_m0,
                "a melt temperature > 0 (e.g. \"933 K\")",
            ),
            ("melt.a", self.a, "a Simon pressure > 0 (e.g. \"6 GPa\")"),
            ("melt.c", self.c, "a Simon exponent > 0 (e.g. 3)"),
        ];
        for (field, v, what) in checks {
            if !(v.is_finite() && v > 0.0) {
                return Err(ParamError::new(field, format!("expected {what}, got {v}")));
            }
        }
        Ok(())
    }
}

/// Shear modulus G = 3K(1 − 2ν) / (2(1 + ν)), Pa, of an isotropic elastic solid with bulk
/// modulus `k` (Pa) and Poisson ratio `nu` (Landau & Lifshitz §5).
pub fn shear_from_bulk(k: f64, nu: f64) -> f64 {
    3.0 * k * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu))
}

impl StrengthSpec {
    /// Model name as written in decks (`"none"`, `"von_mises"`).
    pub fn model(&self) -> &'static str {
        match self {
            StrengthSpec::None => "none",
            StrengthSpec::VonMises(_) => "von_mises",
        }
    }

    /// Checks the parameters for physical sense. `ParamError::field` is the key relative to
    /// the strength table.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            StrengthSpec::None => Ok(()),
            StrengthSpec::VonMises(p) => p.validate(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vm(y: f64, nu: Option<f64>, g: Option<f64>) -> VonMisesParams {
        VonMisesParams {
            yield_stress: y,
            poisson_ratio: nu,
            shear_modulus: g,
            yield_convention: YieldConvention::Equivalent,
            melt: None,
            tensile_strength: None,
        }
    }

    #[test]
    fn validation_names_the_field_and_the_bound() {
        let ok = StrengthSpec::VonMises(vm(2.75e8, Some(0.33), None));
        assert_eq!(ok.validate(), Ok(()));
        assert_eq!(StrengthSpec::None.validate(), Ok(()));

        let cases = [
            (vm(0.0, Some(0.33), None), "yield_stress", "> 0"),
            (vm(-1.0, Some(0.33), None), "yield_stress", "> 0"),
            (vm(2.75e8, Some(0.5), None), "poisson_ratio", "(-1, 0.5)"),
            (vm(2.75e8, Some(-1.0), None), "poisson_ratio", "(-1, 0.5)"),
            (vm(2.75e8, None, Some(0.0)), "shear_modulus", "> 0"),
            (vm(2.75e8, None, None), "poisson_ratio", "or both"),
            (
                VonMisesParams {
                    tensile_strength: Some(-1.0),
                    ..vm(2.75e8, Some(0.33), None)
                },
                "tensile_strength",
                ">= 0",
            ),
        ];
        for (p, field, bound) in cases {
            let e = StrengthSpec::VonMises(p.clone()).validate().unwrap_err();
            assert_eq!(e.field, field, "{p:?}");
            assert!(e.message.contains(bound), "{p:?}: {e}");
        }
    }

    // √(3 J2) ≤ Y versus √J2 ≤ Y: the same numerical Y is √3 times stronger in the √J2
    // convention (exact).
    #[test]
    fn yield_convention_factor_is_sqrt3() {
        let mut p = vm(1.0e8, Some(0.3), None);
        assert_eq!(p.equivalent_yield_stress(), 1.0e8);
        p.yield_convention = YieldConvention::SqrtJ2;
        let want = 1.0e8 * 3f64.sqrt();
        assert!((p.equivalent_yield_stress() - want).abs() <= 1e-15 * want);
    }

    // Isotropic elasticity (Landau & Lifshitz §5): ν = 1/4 gives G = 3K/5 exactly, ν = 0
    // gives G = 3K/2; and ν = (3K − 2G)/(2(3K + G)) inverts the relation.
    #[test]
    fn shear_modulus_from_poisson_ratio() {
        let k = 7.6e10;
        assert!((shear_from_bulk(k, 0.25) - 0.6 * k).abs() <= 1e-15 * k);
        assert!((shear_from_bulk(k, 0.0) - 1.5 * k).abs() <= 1e-15 * k);
        let g = shear_from_bulk(k, 0.33);
        let nu = (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g));
        assert!((nu - 0.33).abs() < 1e-14, "{nu}");

        let derived = vm(1.0, Some(0.25), None)
            .shear_modulus_for(k)
            .unwrap_or(f64::NAN);
        assert!((derived - 0.6 * k).abs() <= 1e-15 * k, "{derived}");
        assert_eq!(
            vm(1.0, Some(0.25), Some(2.6e10)).shear_modulus_for(k),
            Some(2.6e10)
        );
        assert_eq!(vm(1.0, None, None).shear_modulus_for(k), None);
    }
}
