//! The integration tests of `didymos-io` in one test binary (one build and link for
//! all of them); each module is one topic.
mod checkpoint;
mod deck_errors;
mod deck_overrides;
mod deck_resolved;
mod deck_run_sections;
mod plotfile;
