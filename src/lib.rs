//! dhomega: exact closed-form angular velocities of serial mechanisms from Denavit-Hartenberg tables.

#![forbid(unsafe_code)]

pub mod algebra;
pub mod codegen;
pub mod command;
pub mod convert;
pub mod derive;
pub mod draw;
pub mod escape;
pub mod fuzzing;
pub mod library;
pub mod mechanism;
pub mod numeric;
pub mod ops;
pub mod par;
pub mod render;
pub mod urdf;
pub mod verify;
