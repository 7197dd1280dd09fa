//! Diagnostics measured on the mesh state for the history and the benchmark comparisons. They
//! read a [`Level`](crate::hydro::Level) and never change it.
//!
//! - [`crater`]: crater depth and diameter on the composite grid, by the *simple* and the
//!   *robust* finders of the Stickle et al. (2020) code comparison.
//! - [`beta`]: the momentum-enhancement factor β by the comparison's three definitions.
//! - [`stations`]: peak pressure at fixed points (the comparison's depth profiles).

pub mod beta;
pub mod crater;
pub mod stations;

pub use beta::{ejecta_above, Beta, BetaTally, Ejecta};
pub use crater::{
    crater_robust, crater_simple, CraterError, CraterSize, CraterSpec, DEFAULT_THRESHOLD,
};
pub use stations::{default_lines, Stations};
