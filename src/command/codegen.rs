//! `dhomega codegen`: the source of one function, in C, Python, Rust or MATLAB/Octave.

use super::{Conflict, Error, NESTED_OR_MORE, budget, selected_links};
use crate::codegen::{Form, Lang};
use crate::derive::DeriveError;
use crate::mechanism::Mechanism;

/// What the generated function returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CodegenQuantity {
    /// `omega(q, qd, …)`: every selected ω_ii.
    AngularVelocity,
    /// `energy(q, qd, …)`: the rotational kinetic energy of the whole chain.
    Energy,
    /// `inverse_dynamics`, `mass_matrix`, `gravity` and `coriolis`: the equations of motion.
    Dynamics,
}

/// Options of `dhomega codegen`.
pub struct CodegenOptions {
    pub lang: Lang,
    pub quantity: CodegenQuantity,
    pub form: Form,
    pub links: Option<String>,
    pub max_terms: usize,
    /// The most bytes the code may take (estimated before it is written).
    pub max_bytes: u64,
    /// With `--dynamics`: which functions, in order (all four when empty).
    pub functions: Vec<crate::derive::rnea::Function>,
}

impl CodegenOptions {
    /// Refuses combinations that make no sense, before any work.
    pub fn check(&self) -> Result<(), Conflict> {
        if self.quantity == CodegenQuantity::Energy {
            if self.form == Form::Nested {
                return Err(Conflict {
                    option: "--energy",
                    with: "--form nested",
                    why: "the energy is generated from its closed form only",
                });
            }
            if self.links.is_some() {
                return Err(Conflict {
                    option: "--energy",
                    with: "--links",
                    why: "the energy is one number for the whole chain",
                });
            }
        }
        Ok(())
    }
}

/// Runs `codegen`: the source of one function returning ω_ii of the chosen links (or the energy).
pub fn codegen(mech: &Mechanism, options: &CodegenOptions) -> Result<String, Error> {
    options.check().map_err(Error::Conflict)?;
    let links = selected_links(options.links.as_deref(), mech)?;
    // What to do past the term budget, and past the byte budget.
    let too_large = |terms: &'static str, bytes: &'static str| {
        move |e: DeriveError| match e {
            DeriveError::OutputTooLarge { estimate, limit } => Error::TooMuchOutput {
                estimate,
                limit,
                help: bytes,
            },
            other => budget(terms)(other),
        }
    };
    match options.quantity {
        CodegenQuantity::Dynamics => {
            let defaults = crate::codegen::default_functions(mech);
            let which = if options.functions.is_empty() {
                &defaults[..]
            } else {
                &options.functions[..]
            };
            crate::codegen::generate_dynamics_of(mech, options.lang, which, options.max_terms)
                .map_err(budget(
                    "raise --max-terms, or ask for fewer functions with --functions (inverse_dynamics grows linearly)",
                ))
        }
        CodegenQuantity::Energy => crate::codegen::generate_energy_within(
            mech,
            options.lang,
            options.max_terms,
            options.max_bytes,
        )
        .map_err(too_large(
            "raise --max-terms; the energy has no nested form yet",
            "raise --max-bytes; the energy has no nested form yet",
        )),
        CodegenQuantity::AngularVelocity => crate::codegen::generate_within(
            mech,
            options.lang,
            options.form,
            links,
            options.max_terms,
            options.max_bytes,
        )
        .map_err(too_large(
            NESTED_OR_MORE,
            "use --form nested, whose size grows only linearly with the links, or raise --max-bytes",
        )),
    }
}
