//! The integration tests of `didymos-cases` in one test binary (one build and link for
//! all of them); each module is one topic.
mod benchmark_cases;
mod benchmark_tools;
mod cli;
mod decks;
mod impact_strength;
mod restart;
