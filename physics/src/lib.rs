//! didymos-physics: units, materials, equations of state, strength, the multi-material state
//! and the hydro scheme. No I/O lives here; decks are read by `didymos-io` into the parameter
//! types defined in this crate.
//!
//! All quantities are SI: kg, m, s, K (pressure Pa, specific energy J/kg, density kg/m³).

pub mod diag;
pub mod eos;
pub mod exact;
pub mod hugoniot;
pub mod hydro;
pub mod interface;
pub mod materials;
pub mod shapes;
pub mod state;
pub mod strength;
pub mod units;

pub use eos::{Eos, EosPoint, EosSpec};
