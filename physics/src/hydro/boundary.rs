//! Physical boundary conditions and the budget of what crosses the domain boundary.
//!
//! Ghost cells beyond a boundary are filled by mirroring (reflecting walls and the r = 0
//! axis: normal momentum changes sign), by copying the nearest interior cell (outflow:
//! zero-gradient, waves leave with little reflection), by wrapping (periodic) or with a
//! prescribed state (inflow). The budget counts, per material, the mass and internal energy
//! advected out, and for the cell mixture the momentum (advected plus the impulse of the face
//! pressure), kinetic energy and pressure work, so that "initial = current + left" closes to
//! round-off; the β diagnostics need the momentum that left.

use super::sweep::FaceFlux;
use serde::{Deserialize, Serialize};

/// A prescribed inflow state (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InflowState {
    /// Index of the material flowing in.
    pub material: usize,
    /// Density, kg/m³.
    pub density: f64,
    /// Specific internal energy, J/kg.
    pub energy: f64,
    /// Velocity, m/s (components beyond the mesh dimension ignored).
    pub velocity: [f64; 3],
}

/// The state of every inflow ghost cell as a function of where and when: `(axis, hi, x, t)`
/// gives the state beyond the high (`hi = true`) or low side of `axis` at the ghost cell
/// centre `x` (m) and time `t` (s). Installed with
/// [`Level::set_inflow_function`](super::Level::set_inflow_function), it replaces the fixed
/// states of the [`Boundary::Inflow`] sides: a drive that changes in time, or an exact
/// solution imposed at the edge of a verification problem (e.g. the converging inflow of Noh's
/// problem, whose density grows in time and whose direction varies along the edge).
pub struct InflowFunction<const D: usize>(
    #[allow(clippy::type_complexity)]
    pub  Box<dyn Fn(usize, bool, [f64; D], f64) -> InflowState + Send + Sync>,
);

impl<const D: usize> std::fmt::Debug for InflowFunction<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("InflowFunction(..)")
    }
}

/// Boundary condition of one side of the domain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Boundary {
    /// Mirror: a rigid wall, or the symmetry axis r = 0.
    Reflecting,
    /// Zero-gradient: material and waves leave freely.
    Outflow,
    /// Wraps to the opposite side (must be set on both sides).
    Periodic,
    /// A prescribed state flows in.
    Inflow(InflowState),
    /// The far field beyond the side is a given medium (the state installed with
    /// [`Level::set_far_field_function`](super::Level::set_far_field_function), typically the
    /// initial state there at rest): the boundary faces solve the Riemann problem against it,
    /// so waves leave (to the extent the medium's impedance matches) and a slow flow out of or
    /// into the domain meets the medium's resistance, p* − p∞ ≈ ρc u*, instead of the free
    /// passage of [`Boundary::Outflow`]. Material may flow either way; both are counted in the
    /// boundary budget. CTH's sound-speed boundary and the viscous boundary of Lysmer &
    /// Kuhlemeyer (1969, J. Eng. Mech. Div. ASCE 95, 859) do the same for a half-space cut off.
    Absorbing,
}

/// Boundary conditions of all sides: `lo[d]`, `hi[d]` for each axis d.
#[derive(Clone, Debug, PartialEq)]
pub struct Boundaries<const D: usize> {
    /// Low side of each axis.
    pub lo: [Boundary; D],
    /// High side of each axis.
    pub hi: [Boundary; D],
}

impl<const D: usize> Boundaries<D> {
    /// The same condition on every side.
    pub fn all(b: Boundary) -> Self {
        Self {
            lo: std::array::from_fn(|_| b.clone()),
            hi: std::array::from_fn(|_| b.clone()),
        }
    }
}

/// What has left the domain through its boundary (negative: came in).
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct BoundaryBudget {
    /// Mass out per material, kg; less what the coarse–fine correction made when it emptied a
    /// material it had drained below zero (booked as an inflow, so the closure stays exact).
    pub mass: Vec<f64>,
    /// Internal energy advected out per material, J.
    pub internal: Vec<f64>,
    /// Kinetic energy advected out, J.
    pub kinetic: f64,
    /// Work done by the material inside on the boundary (p* u* A Δt summed), J.
    pub work: f64,
    /// Momentum out per axis (advected plus face-pressure impulse), kg m/s.
    pub momentum: Vec<f64>,
    /// Energy added inside the domain to the background fill by its temperature floor, less
    /// what its speed caps removed, J. Not a boundary flux, but like one it is what the
    /// interior totals alone do not account for.
    pub fill_energy: f64,
    /// Momentum added inside the domain by the fill's flow-speed cap, per axis, kg m/s.
    pub fill_momentum: Vec<f64>,
    /// Plastic work done inside the domain, J. Not a boundary flux and not to be added to any
    /// budget: it is part of the internal energy, kept apart for the energy accounting.
    pub plastic_work: f64,
    /// The mass and momentum out per side: entry 2d is the low side of axis d, 2d + 1 the high.
    pub sides: Vec<SideBudget>,
    /// The mass and momentum out through the parts of the boundary above a plane, when one is
    /// set ([`BoundaryBudget::set_plane`]): what ejecta carry out of the mesh, for the
    /// momentum-enhancement factor. Its momentum is that of the materials other than the
    /// background fill: each face's momentum flux times the non-fill share of its mass flux.
    pub above: Option<PlaneBudget>,
    /// What crossed an interior plane upwards (mass per material; momentum of the materials
    /// other than the background fill), when one is set ([`BoundaryBudget::set_crossing`]):
    /// each face of the plane counts only in the steps in which mass moves up through it, so
    /// material that falls back is not taken off again, as a tracer counted when it first
    /// reaches the plane is not. The plane is taken at the face of each level nearest to it.
    pub crossing: Option<PlaneBudget>,
}

/// Mass and momentum that left through part of the boundary (negative: came in).
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct SideBudget {
    /// Mass per material, kg.
    pub mass: Vec<f64>,
    /// Momentum per axis (advected plus face-pressure impulse), kg m/s.
    pub momentum: Vec<f64>,
}

impl SideBudget {
    fn new(nmat: usize, dims: usize) -> Self {
        Self {
            mass: vec![0.0; nmat],
            momentum: vec![0.0; dims],
        }
    }

    /// As [`SideBudget::add`], the momentum scaled by the non-fill share of the mass flux.
    fn add_share(&mut self, s: f64, d: usize, f: &FaceFlux, fill: &[bool]) {
        let all: f64 = f.mass.iter().sum();
        let solid: f64 = f
            .mass
            .iter()
            .enumerate()
            .filter(|(m, _)| !fill.get(*m).copied().unwrap_or(false))
            .map(|(_, x)| x)
            .sum();
        let share = if all != 0.0 { solid / all } else { 0.0 };
        for (a, b) in self.mass.iter_mut().zip(&f.mass) {
            *a += s * b;
        }
        self.momentum[d] += s * share * f.mom_n;
        let mut t = 0;
        for e in 0..self.momentum.len() {
            if e != d {
                self.momentum[e] += s * share * f.mom_t[t];
                t += 1;
            }
        }
    }

    fn add(&mut self, s: f64, d: usize, f: &FaceFlux) {
        for (a, b) in self.mass.iter_mut().zip(&f.mass) {
            *a += s * b;
        }
        self.momentum[d] += s * f.mom_n;
        let mut t = 0;
        for e in 0..self.momentum.len() {
            if e != d {
                self.momentum[e] += s * f.mom_t[t];
                t += 1;
            }
        }
    }
}

/// The boundary faces whose centre lies above `height` (m) along `axis` (a face normal to
/// `axis` on its high side always does), and what left through them.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct PlaneBudget {
    /// The axis normal to the plane (the impact axis: 1 in r–z and 2-D, 2 in 3-D).
    pub axis: usize,
    /// The plane's coordinate along `axis`, m.
    pub height: f64,
    /// What left above the plane.
    pub out: SideBudget,
    /// Per material, whether it is the background fill (its momentum is not counted).
    #[serde(default)]
    pub fill: Vec<bool>,
}

impl BoundaryBudget {
    /// An empty budget for `nmat` materials and `dims` axes.
    pub fn new(nmat: usize, dims: usize) -> Self {
        Self {
            mass: vec![0.0; nmat],
            internal: vec![0.0; nmat],
            kinetic: 0.0,
            work: 0.0,
            momentum: vec![0.0; dims],
            fill_energy: 0.0,
            fill_momentum: vec![0.0; dims],
            plastic_work: 0.0,
            sides: vec![SideBudget::new(nmat, dims); 2 * dims],
            above: None,
            crossing: None,
        }
    }

    /// Starts counting what crosses the interior plane `x[axis] = height` (m) upwards.
    pub fn set_crossing(&mut self, axis: usize, height: f64) {
        self.crossing = Some(PlaneBudget {
            axis,
            height,
            out: SideBudget::new(self.mass.len(), self.momentum.len()),
            fill: Vec::new(),
        });
    }

    /// Starts counting what leaves above the plane `x[axis] = height` (m) from now on; `fill`
    /// marks the background-fill materials, whose momentum is left out.
    pub fn set_plane(&mut self, axis: usize, height: f64, fill: &[bool]) {
        self.above = Some(PlaneBudget {
            axis,
            height,
            out: SideBudget::new(self.mass.len(), self.momentum.len()),
            fill: fill.to_vec(),
        });
    }

    /// Adds the flux of a boundary face normal to axis `d`; `hi` is true on the high side,
    /// where a positive (left-to-right) flux leaves the domain. `centre` is the face's centre
    /// (m; its axis-`d` entry the boundary's coordinate).
    pub fn add_face(&mut self, d: usize, hi: bool, centre: &[f64], f: &FaceFlux) {
        let s = if hi { 1.0 } else { -1.0 };
        self.sides[2 * d + hi as usize].add(s, d, f);
        if let Some(pl) = self.above.as_mut() {
            if centre[pl.axis] > pl.height {
                pl.out.add_share(s, d, f, &pl.fill);
            }
        }
        for (a, b) in self.mass.iter_mut().zip(&f.mass) {
            *a += s * b;
        }
        for (a, b) in self.internal.iter_mut().zip(&f.ie) {
            *a += s * b;
        }
        self.kinetic += s * f.ke;
        self.work += s * f.work;
        let dims = self.momentum.len();
        self.momentum[d] += s * f.mom_n;
        let mut t = 0;
        for e in 0..dims {
            if e != d {
                self.momentum[e] += s * f.mom_t[t];
                t += 1;
            }
        }
    }

    /// Total energy that left, J.
    pub fn energy(&self) -> f64 {
        self.internal.iter().sum::<f64>() + self.kinetic + self.work
    }
}
