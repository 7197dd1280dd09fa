//! didymos-amr: the block-structured adaptive mesh. It knows nothing about materials: index
//! space, geometry (planar 1-D/2-D/3-D and axisymmetric r–z metrics), and — as the AMR work
//! lands — block storage, the block tree with 2:1 balance, ghost exchange and regridding.

pub mod geometry;
pub mod index;
pub mod tagging;
pub mod transfer;
pub mod tree;

pub use geometry::{CoordSys, Geometry};
pub use index::{IndexBox, IntVect};
