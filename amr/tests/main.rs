//! The integration tests of `didymos-amr` in one test binary (one build and link for
//! all of them); each module is one topic.
mod box_algebra;
mod geometry_metrics;
mod tagging_criteria;
mod transfer_ops;
mod tree_balance;
