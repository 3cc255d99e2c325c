//! Mechanism files: TOML text to a validated Denavit-Hartenberg model, with located errors.

mod angle;
mod error;
mod load;
mod model;

pub use angle::{
    ANGLE_FORMS, AngleError, AngleErrorKind, AngleUnit, AngleValue, MAX_ANGLE_RADIANS,
    SPECIAL_TOLERANCE, Spelling, parse_angle, spell_angle,
};
pub(crate) use error::render_diagnostic;
pub use error::{LoadError, LoadErrorKind, Place};
pub(crate) use load::exact_decimal;
pub use load::load;
pub use model::{
    About, Convention, Coulomb, DriveTrain, Fixed, Inertia, InertiaValue, JointKind, Length,
    Limits, Link, MAX_LINKS, MAX_NAME_LEN, Mechanism, Motor, NameError, Slot, Transform, Written,
    placement_angle_owner, placement_index, quarter_rpy_of,
};
