//! The multi-material hydro scheme: a cell-centred, directionally split Lagrange + remap
//! Godunov method with CTH-style mixed cells.
//!
//! - [`sweep`]: the one-dimensional Lagrange + remap kernel on a pencil of cells;
//! - [`riemann`]: the two-shock Riemann solver (Dukowicz 1985);
//! - [`closure`]: mixed-cell volume-change closures;
//! - [`boundary`]: boundary conditions and boundary budgets;
//! - [`level`]: the scheme on a mesh of fixed-size blocks, uniform or on several refinement
//!   levels (cross-level ghost filling, coarse–fine flux correction, regrid), rayon over blocks;
//! - [`adapt`]: tagging criteria and the block tree that drive the refinement.
//!
//! References: Benson (1992) Comput. Methods Appl. Mech. Eng. 99, 235 (Lagrange + remap
//! hydrocodes, mixed cells); Colella & Woodward (1984) J. Comput. Phys. 54, 174 (Lagrangian
//! remap Godunov); Dukowicz (1985) J. Comput. Phys. 61, 119; Youngs (1982) in *Numerical
//! Methods for Fluid Dynamics* (interface reconstruction); van Leer (1979) J. Comput. Phys. 32,
//! 101 (limited reconstruction).

pub mod adapt;
pub mod boundary;
pub mod closure;
pub mod level;
pub mod riemann;
pub mod sweep;

pub use adapt::{
    Adaptor, AdaptorSnapshot, AmrConfig, Criterion, RegionShape, RegionSpec, TagField,
};
pub use boundary::{
    Boundaries, Boundary, BoundaryBudget, InflowFunction, InflowState, PlaneBudget, SideBudget,
};
pub use closure::Closure;
pub use level::{
    BlockSnapshot, BlockState, DtLimit, HydroConfig, Level, LevelSnapshot, MaterialModel,
    PhaseTimes, RestoreError, StepError, Totals,
};
pub use sweep::{Pencil, SweepParams};
