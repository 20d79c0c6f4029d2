#![doc = include_str!("../README.md")]
//!
//! Data flow: material → element kernel → assembly → solver → scene → report.
pub mod ad;
pub mod assemble;
pub mod dynamics;
pub mod exact;
pub mod figures;
pub mod figures_creep;
pub mod figures_membrane_materials;
pub mod figures_modes;
pub mod figures_panel;
pub mod figures_scale;
pub mod figures_shell;
pub mod material;
pub mod membrane;
pub mod mesh;
pub mod model;
pub mod parts;
pub mod quadrature;
pub mod report;
pub mod scalar;
pub mod scenes;
pub mod shell;
pub mod solve;
pub mod verify;
