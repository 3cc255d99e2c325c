//! `page`: the teaching page, one self-contained HTML file.

use super::{Error, selected_links};
use crate::codegen::{self, Form, Lang};
use crate::derive::{self, DEFAULT_MAX_TERMS};
use crate::mechanism::Mechanism;
use crate::numeric::Point;
use crate::render::page::{self, Page, PageDynamics, PageError};

/// The page of `mech`, with the formulas of `links` (all by default) and the live drawing and
/// numbers of every link.
pub fn page(mech: &Mechanism, links: Option<&str>, max_bytes: u64) -> Result<String, Error> {
    if mech.len() > crate::draw::MAX_DRAW_LINKS {
        return Err(Error::Draw(crate::draw::DrawError::TooManyLinks(
            mech.len(),
        )));
    }
    let range = selected_links(links, mech)?;
    let n = mech.len();
    let budget = super::budget("show fewer links' formulas with --links");
    // The steps hold each ω_ii: the formulas need no derivation of their own.
    let steps = derive::steps(mech, *range.end(), DEFAULT_MAX_TERMS).map_err(&budget)?;
    let steps: Vec<derive::Step> = steps
        .into_iter()
        .filter(|s| range.contains(&s.link))
        .collect();
    let omega_js = codegen::generate(
        mech,
        Lang::JavaScript,
        Form::Nested,
        1..=n,
        DEFAULT_MAX_TERMS,
    )
    .map_err(Error::Derive)?;
    let omega_params: Vec<String> = codegen::parameters(mech, Form::Nested, 1..=n)
        .map_err(Error::Derive)?
        .into_iter()
        .map(|p| p.symbol)
        .collect();
    let frames = codegen::frames_javascript(mech).map_err(Error::Derive)?;
    let frames_params: Vec<String> = frames.params.iter().map(|p| p.symbol.clone()).collect();
    // Every symbol starts where `draw` draws it: an angle at 0, a length at 1.
    let mut point = Point {
        q: vec![0.0; n],
        rates: vec![0.0; n],
        ..Default::default()
    };
    crate::draw::fill_defaults(mech, &mut point);
    let angles = crate::numeric::angle_symbol_names(mech);
    let mut symbols: Vec<(String, f64, bool)> = Vec::new();
    for name in omega_params.iter().chain(&frames_params) {
        if !symbols.iter().any(|(s, _, _)| s == name) {
            symbols.push((name.clone(), point.symbol(name), angles.contains(name)));
        }
    }
    // The reach: every link's offset |t_i| (the same at every angle) and the sliders' travel;
    // the drawing starts at 60 % of it and zooms out only when a pose needs more.
    let placed = crate::draw::frames(mech, &point).map_err(Error::Derive)?;
    let span: f64 = placed
        .windows(2)
        .map(|w| {
            let d: Vec<f64> = (0..3).map(|k| w[1].origin[k] - w[0].origin[k]).collect();
            d.iter().map(|x| x * x).sum::<f64>().sqrt()
        })
        .sum();
    let slide_range = if span > 0.0 { span / 2.0 } else { 1.0 };
    let prismatic = mech
        .links()
        .iter()
        .filter(|l| l.joint == crate::mechanism::JointKind::Prismatic)
        .count();
    let reach = span + prismatic as f64 * slide_range;
    let reach = if reach > 0.0 { reach } else { 1.0 };
    if !reach.is_finite() {
        return Err(Error::Draw(crate::draw::DrawError::Overflow));
    }
    // The equations of motion, when the file gives inertial data: τ, G and (for arms short
    // enough to show it) M from the generated Newton–Euler programs, G(q) as formulas.
    let mass = mech.len() <= page::MASS_TABLE_LINKS;
    let mut which = vec![
        derive::rnea::Function::InverseDynamics,
        derive::rnea::Function::Gravity,
    ];
    if mass {
        which.push(derive::rnea::Function::MassMatrix);
    }
    let friction = mech.has_drive_train();
    if friction {
        which.push(derive::rnea::Function::Friction);
    }
    let dynamics = if mech.has_inertial_data() {
        let (js, signature) =
            codegen::generate_dynamics_signed_of(mech, Lang::JavaScript, &which, DEFAULT_MAX_TERMS)
                .map_err(&budget)?;
        let setup = signature.setup.is_some();
        let params: Vec<String> = signature.parameters.into_iter().map(|p| p.symbol).collect();
        // Past the budget the page shows G's numbers without its formulas.
        let gravity = match derive::dynamics::lagrange(mech, DEFAULT_MAX_TERMS) {
            Ok(d) => Some(d.gravity),
            Err(derive::DeriveError::TooManyTerms { .. }) => None,
            Err(e) => return Err(budget(e)),
        };
        Some((js, params, setup, gravity))
    } else {
        None
    };
    if let Some((_, params, _, _)) = &dynamics {
        // A parameter the file leaves out starts at 1 (g at 9.81).
        for name in params {
            if !symbols.iter().any(|(s, _, _)| s == name) {
                let value = if point.symbols.contains_key(name) {
                    point.symbol(name)
                } else if name == "g" {
                    9.81
                } else {
                    1.0
                };
                symbols.push((name.clone(), value, angles.contains(name)));
            }
        }
    }
    page::page(&Page {
        mechanism: mech,
        steps: &steps,
        omega_js: &omega_js,
        omega_params,
        frames_js: &frames.code,
        frames_params,
        symbols,
        reach: 0.6 * reach,
        axis_length: reach / 6.0,
        slide_range,
        max_bytes,
        dynamics: dynamics
            .as_ref()
            .map(|(js, params, setup, gravity)| PageDynamics {
                js,
                params: params.clone(),
                setup: *setup,
                mass,
                friction,
                gravity: gravity.as_deref(),
            }),
    })
    .map_err(|e| match e {
        PageError::TooLarge(bytes) => Error::TooMuchOutput {
            estimate: bytes,
            limit: max_bytes,
            help: "show fewer links' formulas with --links",
        },
        other => Error::Page(other),
    })
}
