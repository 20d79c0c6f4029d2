//! The application layer at the top of the crate: what runs the scenes and writes their figures.
//!
//! [`figures`] drives every scene of the two papers (the solvers through [`crate::scenes`]) and
//! hands plain data to the writers of [`crate::report`] (CSV, PNG, VTK), which know nothing of
//! the solvers. `cargo run --release --example paper` and `--example atlas` are thin wrappers
//! around it.
pub mod figures;
