//! The momentum-enhancement factor β and the ejecta it comes from, by the three definitions of
//! the Stickle et al. (2020) code comparison, reported separately:
//!
//! - **boundary flux** (RAGE, PAGOSA; CTH's sum of the material above the surface): the upward
//!   momentum of the material above the pre-impact surface that moves upwards, plus the
//!   momentum that left the mesh through the parts of its boundary above the surface, counted
//!   exactly from the boundary fluxes ([`BoundaryBudget::above`]);
//! - **CTH's lost-mass variant**: the same material above the surface, plus the mass that left
//!   the mesh above the surface times the 90th-percentile upward speed of the ejecta when it
//!   left (accumulated by [`BetaTally::record`] between samples);
//! - **plane crossing** (iSALE's tracer definition done on the grid): the upward momentum
//!   carried through a plane one projectile radius above the surface, each crossing counted
//!   once and never taken off ([`BoundaryBudget::crossing`]).
//!
//! In each, β = 1 + p_ejecta / p_impactor, with p_impactor the magnitude of the impactor's
//! momentum along the impact axis (the target takes the impactor's momentum plus the recoil of
//! the ejecta). Momenta and masses are per radian in r–z; β is a ratio and does not depend on
//! that. The background fill is never ejecta.
//!
//! Reference: Stickle, A. M. et al. (2020), Benchmarking impact hydrocodes in the strength
//! regime, Icarus 338, 113446, §3 (how the codes measured β); Holsapple & Housen (2012) for
//! β = 1 + p_ejecta/p_impactor.

use crate::hydro::{BoundaryBudget, Level};

/// Material above the pre-impact surface moving upwards, at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ejecta {
    /// Mass of the non-fill material above the surface moving upwards, kg (per radian in r–z).
    pub mass: f64,
    /// Its upward momentum, kg m/s (per radian in r–z).
    pub momentum: f64,
    /// The 90th-percentile upward speed of that material by mass, m/s (0 without ejecta).
    pub v90: f64,
}

/// Sums the ejecta of `lvl`: in every cell whose centre lies above `surface` (m, along the
/// last axis, the impact axis) and whose velocity points upwards, the non-fill materials'
/// share by mass of the cell's upward momentum. `scratch` holds (speed, mass) pairs between
/// calls, so that the percentile needs no allocation once it has grown.
pub fn ejecta_above<const D: usize>(
    lvl: &Level<D>,
    surface: f64,
    scratch: &mut Vec<(f64, f64)>,
) -> Ejecta {
    let z = D - 1;
    let nm = lvl.nmat();
    scratch.clear();
    let mut out = Ejecta::default();
    for b in &lvl.blocks {
        let n = b.ncell();
        for c in b.interior.cells() {
            let x = lvl.geom.cell_center(b.level, c);
            if x[z] <= surface {
                continue;
            }
            let i = b.index(c);
            let p = b.mom[z * n + i];
            if p <= 0.0 {
                continue;
            }
            let (mut all, mut solid) = (0.0, 0.0);
            for m in 0..nm {
                let mm = b.mass[m * n + i];
                all += mm;
                if !lvl.materials[m].background {
                    solid += mm;
                }
            }
            if solid <= 0.0 || all <= 0.0 {
                continue;
            }
            out.mass += solid;
            out.momentum += p * solid / all;
            scratch.push((p / all, solid));
        }
    }
    out.v90 = mass_percentile(scratch, 0.9);
    out
}

/// The speed below which a fraction `q` of the mass moves, from (speed, mass) pairs (sorted
/// in place); 0 for no mass.
fn mass_percentile(pairs: &mut [(f64, f64)], q: f64) -> f64 {
    let total: f64 = pairs.iter().map(|p| p.1).sum();
    if total <= 0.0 {
        return 0.0;
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut acc = 0.0;
    for &(v, m) in pairs.iter() {
        acc += m;
        if acc >= q * total {
            return v;
        }
    }
    pairs.last().map_or(0.0, |p| p.0)
}

/// The three β of one instant and the ejecta they rest on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Beta {
    /// Ejecta above the surface now.
    pub ejecta: Ejecta,
    /// Non-fill mass that has left the mesh above the surface, kg.
    pub mass_out: f64,
    /// Upward momentum of the non-fill materials that has left the mesh above the surface
    /// (advected plus the face-pressure impulse on them), kg m/s.
    pub momentum_out: f64,
    /// β by the ejecta above the surface plus the boundary flux, dimensionless.
    pub boundary_flux: f64,
    /// β by the ejecta above the surface plus the lost mass times the 90th-percentile speed.
    pub cth_v90: f64,
    /// β by the upward momentum that crossed the plane one projectile radius up.
    pub plane_crossing: f64,
    /// Non-fill mass that crossed that plane upwards, kg.
    pub plane_mass: f64,
}

/// Running state of the β measures over a run: the lost-mass momentum of CTH's variant is
/// accumulated from sample to sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BetaTally {
    /// Magnitude of the impactor's momentum along the impact axis, kg m/s (> 0).
    pub impactor_momentum: f64,
    /// The pre-impact surface, m along the impact axis.
    pub surface: f64,
    /// Mass lost above the surface at the last sample, kg.
    last_mass_out: f64,
    /// Σ (lost mass since the previous sample) × v90 at the sample, kg m/s.
    lost_momentum: f64,
    /// v90 at the last sample with ejecta, m/s.
    last_v90: f64,
    scratch: Vec<(f64, f64)>,
}

impl BetaTally {
    /// The running state a checkpoint must keep: mass lost at the last sample (kg), the
    /// accumulated lost-mass momentum (kg m/s), the last ejecta v90 (m/s).
    pub fn state(&self) -> [f64; 3] {
        [self.last_mass_out, self.lost_momentum, self.last_v90]
    }

    /// Restores [`BetaTally::state`].
    pub fn set_state(&mut self, s: [f64; 3]) {
        [self.last_mass_out, self.lost_momentum, self.last_v90] = s;
    }

    /// A tally for an impactor of momentum `impactor_momentum` (kg m/s, its magnitude) onto a
    /// surface at `surface` (m).
    pub fn new(impactor_momentum: f64, surface: f64) -> Self {
        Self {
            impactor_momentum,
            surface,
            ..Self::default()
        }
    }

    /// Measures β now. `budget` must have its plane above the surface
    /// ([`BoundaryBudget::set_plane`]) and, for the plane-crossing β, its crossing plane set
    /// ([`BoundaryBudget::set_crossing`]); without them those parts count as zero.
    pub fn record<const D: usize>(&mut self, lvl: &Level<D>, budget: &BoundaryBudget) -> Beta {
        let z = D - 1;
        let ejecta = ejecta_above(lvl, self.surface, &mut self.scratch);
        let (mass_out, momentum_out) = budget.above.as_ref().map_or((0.0, 0.0), |pl| {
            let m: f64 = (0..lvl.nmat())
                .filter(|&m| !lvl.materials[m].background)
                .map(|m| pl.out.mass[m])
                .sum();
            (m, pl.out.momentum[z])
        });
        // CTH: mass lost since the last sample leaves at the ejecta's 90th-percentile speed;
        // when none is left above the surface, at the speed of the last sample that had some
        // (the mass that left was part of those ejecta).
        if ejecta.mass > 0.0 {
            self.last_v90 = ejecta.v90;
        }
        let lost = mass_out - self.last_mass_out;
        if lost > 0.0 {
            self.lost_momentum += lost * self.last_v90;
        }
        self.last_mass_out = self.last_mass_out.max(mass_out);
        let (plane_mass, plane_momentum) = budget.crossing.as_ref().map_or((0.0, 0.0), |c| {
            let m: f64 = (0..lvl.nmat())
                .filter(|&m| !lvl.materials[m].background)
                .map(|m| c.out.mass[m])
                .sum();
            (m, c.out.momentum[z])
        });
        let p = self.impactor_momentum;
        Beta {
            ejecta,
            mass_out,
            momentum_out,
            boundary_flux: 1.0 + (ejecta.momentum + momentum_out) / p,
            cth_v90: 1.0 + (ejecta.momentum + self.lost_momentum) / p,
            plane_crossing: 1.0 + plane_momentum / p,
            plane_mass,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_by_mass() {
        // Masses 1, 1, 8 at speeds 3, 1, 2: 90 % of the 10 kg is reached at speed 2 (cumulative
        // 1, 9 → 9 ≥ 9 at the second of the sorted speeds 1, 2, 3).
        let mut p = vec![(3.0, 1.0), (1.0, 1.0), (2.0, 8.0)];
        assert_eq!(mass_percentile(&mut p, 0.9), 2.0);
        assert_eq!(mass_percentile(&mut [], 0.9), 0.0);
    }
}
