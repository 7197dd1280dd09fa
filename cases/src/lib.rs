//! The `didymos` package: built-in benchmark cases, the run driver, convergence studies,
//! plotting of time series and material curves, and the command line.

pub mod benchmark;
pub mod catalog;
pub mod cli;
pub mod error;
pub mod fieldplot;
pub mod hugoniot_cmd;
pub mod impact;
pub mod plot;
pub mod run;

pub use error::CommandError;
