//! didymos-io: decks (TOML with unit strings, `--set` overrides, resolved decks), and the
//! file formats written by runs.

pub mod atomic;
pub mod checkpoint;
pub mod deck;
pub mod h5table;
pub mod plotfile;

pub use deck::{Deck, DeckError};
