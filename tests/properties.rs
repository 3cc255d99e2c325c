//! Property tests (proptest): random mechanisms of 1–12 links, both conventions, revolute and
//! prismatic joints, special, numeric and symbolic angles, offsets.

mod common;

use dhomega::command::{self, DeriveOptions};
use dhomega::derive::{self, DEFAULT_MAX_TERMS, Method};
use dhomega::mechanism::{self, Mechanism};
use dhomega::numeric;
use dhomega::render::{Format, Style};
use proptest::prelude::*;

#[derive(Clone, Debug)]
enum AngleChoice {
    QuarterTurns(i8),
    Degrees(f64),
    OwnSymbol,
    Shared,
}

fn angle() -> impl Strategy<Value = AngleChoice> {
    prop_oneof![
        4 => (-4i8..=4).prop_map(AngleChoice::QuarterTurns),
        2 => (-179.0f64..179.0).prop_map(AngleChoice::Degrees),
        1 => Just(AngleChoice::OwnSymbol),
        1 => Just(AngleChoice::Shared),
    ]
}

#[derive(Clone, Debug)]
struct LinkChoice {
    prismatic: bool,
    alpha: AngleChoice,
    theta: Option<AngleChoice>,
    a: f64,
}

fn link() -> impl Strategy<Value = LinkChoice> {
    (
        prop::bool::weighted(0.25),
        angle(),
        prop::option::of(angle()),
        -1.0f64..1.0,
    )
        .prop_map(|(prismatic, alpha, theta, a)| LinkChoice {
            prismatic,
            alpha,
            theta,
            a,
        })
}

fn file(links: &[LinkChoice], modified: bool) -> String {
    let mut text = format!(
        "convention = \"{}\"\n",
        if modified { "modified" } else { "standard" }
    );
    for (n, l) in links.iter().enumerate() {
        let j = n + 1;
        let show = |a: &AngleChoice, own: &str, shared: &str| match a {
            AngleChoice::QuarterTurns(k) => format!("{}", 90 * i32::from(*k)),
            AngleChoice::Degrees(d) => format!("{d:?}"),
            AngleChoice::OwnSymbol => format!("\"{own}\""),
            AngleChoice::Shared => format!("\"{shared}\""),
        };
        text += "[[link]]\n";
        if l.prismatic {
            text += "joint = \"prismatic\"\n";
        }
        text += &format!(
            "alpha = {}\na = {:?}\n",
            show(&l.alpha, &format!("alpha{j}"), "beta"),
            l.a
        );
        let own_theta = if l.prismatic {
            format!("theta{j}")
        } else {
            format!("off{j}")
        };
        match (&l.theta, l.prismatic) {
            (Some(t), _) => text += &format!("theta = {}\n", show(t, &own_theta, "gamma")),
            (None, true) => text += "theta = 0\n",
            (None, false) => {}
        }
    }
    text
}

fn mechanism(links: &[LinkChoice], modified: bool) -> Mechanism {
    let text = file(links, modified);
    mechanism::load(text.as_bytes())
        .unwrap_or_else(|e| panic!("{}\n{text}", e.render("<prop>", text.as_bytes())))
}

/// A random polynomial in sin and cos of θ₁, θ₂, a rate and a twist, with powers up to 4.
fn trig_poly() -> impl Strategy<Value = dhomega::algebra::Poly> {
    use dhomega::algebra::{Angle, Atom, Poly, Rational};
    let atoms = [
        Atom::sin(Angle::Theta(1)),
        Atom::cos(Angle::Theta(1)),
        Atom::sin(Angle::Theta(2)),
        Atom::cos(Angle::Theta(2)),
        Atom::cos(Angle::Alpha(2)),
        Atom::Rate(1),
    ];
    prop::collection::vec((-5i64..=5, prop::collection::vec(0u32..=4, 6)), 0..12).prop_map(
        move |terms| {
            let mut p = Poly::zero();
            for (coef, pows) in terms {
                let factors: Vec<(Atom, u32)> = atoms.iter().copied().zip(pows).collect();
                p = p
                    .add(&Poly::monomial(Rational::int(coef), &factors).unwrap())
                    .unwrap();
            }
            p
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// The normal form rewrites each cos^p x as cos^(p mod 2) x · (1 − sin² x)^(p div 2): the
    /// same polynomial as those products give, term by term (powers up to 9, so that
    /// (1 − s²)⁴ and several angles in one term are exercised).
    #[test]
    fn the_normal_form_is_cos_squared_rewritten_by_products(terms in prop::collection::vec((-5i64..=5, prop::collection::vec(0u32..=9, 4)), 0..8)) {
        use dhomega::algebra::{Angle, Atom, Poly, Rational};
        let atoms = [Atom::cos(Angle::Theta(1)), Atom::sin(Angle::Theta(1)), Atom::cos(Angle::Alpha(2)), Atom::cos(Angle::Theta(3))];
        let mut p = Poly::zero();
        let mut by_products = Poly::zero();
        for (coef, pows) in terms {
            let factors: Vec<(Atom, u32)> = atoms.iter().copied().zip(pows.iter().copied()).collect();
            p = p.add(&Poly::monomial(Rational::int(coef), &factors).unwrap()).unwrap();
            let mut term = Poly::monomial(Rational::int(coef), &[]).unwrap();
            for (atom, pow) in factors {
                match atom {
                    Atom::Trig(_, angle) if atom == Atom::cos(angle) => {
                        let one_minus = Poly::one().sub(&Poly::monomial(Rational::ONE, &[(Atom::sin(angle), 2)]).unwrap()).unwrap();
                        term = term.mul(&Poly::monomial(Rational::ONE, &[(atom, pow % 2)]).unwrap()).unwrap();
                        term = term.mul(&one_minus.pow(pow / 2).unwrap()).unwrap();
                    }
                    _ => term = term.mul(&Poly::monomial(Rational::ONE, &[(atom, pow)]).unwrap()).unwrap(),
                }
            }
            by_products = by_products.add(&term).unwrap();
        }
        prop_assert_eq!(p.normal_form().unwrap(), by_products);
    }

    /// The derivative taken straight into normal form is the derivative's normal form.
    #[test]
    fn the_normal_form_derivative_is_the_derivatives_normal_form(p in trig_poly(), j in 1u32..=3) {
        let p = p.normal_form().unwrap();
        prop_assert_eq!(
            p.partial_theta_normal(j).unwrap(),
            p.partial_theta(j).unwrap().normal_form().unwrap()
        );
    }

    #[test]
    fn symbolic_omega_equals_the_4x4_computation(links in prop::collection::vec(link(), 1..=12), modified: bool, seed: u64) {
        let mech = mechanism(&links, modified);
        let omegas = derive::omegas(&mech, mech.len(), DEFAULT_MAX_TERMS).unwrap();
        let mut rng = common::Rng(seed);
        let point = numeric::random_point(&mech, &mut rng);
        let reference = numeric::omegas_classic(&mech, &point);
        for (w, r) in omegas.iter().zip(&reference) {
            for c in 0..3 {
                let v = w[c].eval(|a| point.atom(&mech, a));
                prop_assert!((v - r[c]).abs() < 1e-8 * (1.0 + r[c].abs()), "{v} vs {}", r[c]);
            }
        }
    }

    #[test]
    fn the_three_routes_agree_in_normal_form(links in prop::collection::vec(link(), 1..=6), modified: bool) {
        let mech = mechanism(&links, modified);
        let n = mech.len();
        let by20: Vec<_> = derive::omegas(&mech, n, DEFAULT_MAX_TERMS).unwrap().into_iter().map(|w| w.map(|p| p.normal_form().unwrap())).collect();
        prop_assert_eq!(&derive::omegas_by(Method::Dependence13, &mech, n, DEFAULT_MAX_TERMS).unwrap(), &by20);
        prop_assert_eq!(&derive::omegas_by(Method::Classic, &mech, n, DEFAULT_MAX_TERMS).unwrap(), &by20);
    }

    #[test]
    fn compact_and_expanded_forms_agree(links in prop::collection::vec(link(), 1..=8), modified: bool) {
        let mech = mechanism(&links, modified);
        for w in derive::omegas(&mech, mech.len(), DEFAULT_MAX_TERMS).unwrap() {
            for p in &w {
                let compact = dhomega::algebra::Compact::new(p).unwrap();
                prop_assert!(compact.expand().unwrap().trig_eq(p).unwrap());
            }
        }
    }

    #[test]
    fn json_parses_and_output_is_byte_identical_across_runs(links in prop::collection::vec(link(), 1..=8), modified: bool) {
        let mech = mechanism(&links, modified);
        for format in Format::ALL {
            let options = DeriveOptions { format, style: Style::default(), ..DeriveOptions::default() };
            let first = command::derive(&mech, &options).unwrap();
            let again = command::derive(&mechanism(&links, modified), &options).unwrap();
            prop_assert_eq!(&first, &again);
            if format == Format::Json {
                let doc: serde_json::Value = serde_json::from_str(&first).unwrap();
                prop_assert_eq!(doc["omega"].as_array().unwrap().len(), mech.len());
            }
        }
    }
}

/// A symbol name from the alphabet of the names dhomega prints itself (theta, alpha, pi, s,
/// c, q, qd, tau, G, M, m, omega, …) with an index written as the printers write one, and
/// some plain or Greek names beside them.
fn generated_alphabet_name() -> impl Strategy<Value = String> {
    const HEADS: &[&str] = &[
        "theta", "alpha", "pi", "s", "c", "S", "C", "q", "qd", "qdd", "tau", "G", "M", "T", "V",
        "m", "xc", "yc", "zc", "Ixx", "Iyz", "MX", "XX", "YZ", "d", "dd", "ddd", "dtheta",
        "ddtheta", "omega", "epsilon", "beta", "g", "phi", "L", "J", "Theta", "salpha",
    ];
    const INDEXES: &[&str] = &["", "1", "2", "3", "_1", "_2", "12", "1_2", "0_3", "_", "x"];
    (0..HEADS.len(), 0..INDEXES.len()).prop_map(|(h, i)| format!("{}{}", HEADS[h], INDEXES[i]))
}

/// Every spelling dhomega gives an atom or a label of its own, for `links` joints, in
/// `notation`: what a user symbol that prints bare must never print as.
fn generated_spellings(mech: &Mechanism, notation: dhomega::algebra::Notation) -> Vec<String> {
    use dhomega::algebra::{Angle, Atom, Axis, InertiaComponent, Trig, write_atom};
    use dhomega::render::Preset;
    use dhomega::render::sheet::Name;
    let symbols = mech.symbols();
    let preset = Preset::new(notation);
    let n = mech.len() as u32;
    let mut atoms = vec![Atom::Gravity];
    for j in 1..=n {
        atoms.extend([Atom::Rate(j), Atom::Accel(j), Atom::Mass(j)]);
        if mech.link(j as usize).joint == mechanism::JointKind::Prismatic {
            atoms.push(Atom::Slide(j));
        }
        for axis in Axis::ALL {
            atoms.extend([Atom::Com(j, axis), Atom::FirstMoment(j, axis)]);
        }
        for c in InertiaComponent::ALL {
            atoms.extend([Atom::Inertia(j, c), Atom::OriginInertia(j, c)]);
        }
        for t in [Trig::Sin, Trig::Cos] {
            atoms.extend([
                Atom::Trig(t, Angle::Theta(j)),
                Atom::Trig(t, Angle::Alpha(j)),
            ]);
        }
    }
    let mut out: Vec<String> = atoms
        .into_iter()
        .map(|a| {
            let mut s = String::new();
            write_atom(&mut s, a, notation, symbols).unwrap();
            s
        })
        .collect();
    out.push(preset.greek("pi"));
    for j in 1..=n as usize {
        out.extend([preset.theta(j), preset.alpha(j), preset.rate(j)]);
        out.extend([Name::Gravity(j), Name::Torque(j), Name::Base(j)].map(|x| preset.name(x)));
        for k in 1..=n as usize {
            out.extend([Name::Mass(j, k), Name::Coriolis(j, k)].map(|x| preset.name(x)));
        }
    }
    out.extend([Name::Kinetic, Name::Potential].map(|x| preset.name(x)));
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Issue 26, item 1: a symbol that stands for a quantity (a length, a mass, a centre of
    /// mass, an inertia component) is either refused with a located error or, in every
    /// notation, printed unlike every atom and label dhomega prints of its own.
    #[test]
    fn a_quantity_symbol_never_prints_as_a_generated_name(
        names in prop::collection::vec(generated_alphabet_name(), 3),
        prismatic: bool,
    ) {
        use dhomega::algebra::{Atom, Notation, write_atom};
        let text = format!(
            "[[link]]\nalpha = 90\na = \"{}\"\nmass = \"{}\"\ncom = [\"{}\", 0, 0]\n\
             inertia = {{ ixx = 1, iyy = 1, izz = 1, about = \"com\" }}\n\
             [[link]]\njoint = \"{}\"\nalpha = 0\ntheta = 0\na = 1\n",
            names[0], names[1], names[2], if prismatic { "prismatic" } else { "revolute" },
        );
        let Ok(mech) = mechanism::load(text.as_bytes()) else {
            return Ok(());
        };
        for notation in [Notation::Unicode, Notation::Ascii, Notation::Latex, Notation::UnicodeQ] {
            let generated = generated_spellings(&mech, notation);
            let mut seen: Vec<(String, &str)> = Vec::new();
            for name in &names {
                let k = mech.symbols().index(name).unwrap();
                let mut printed = String::new();
                write_atom(&mut printed, Atom::Symbol(k), notation, mech.symbols()).unwrap();
                prop_assert!(
                    !generated.contains(&printed),
                    "`{}` prints as {} in {:?}, as dhomega's own name does", name, printed, notation
                );
                if let Some((_, other)) = seen.iter().find(|(p, o)| *p == printed && o != name) {
                    prop_assert!(false, "`{}` and `{}` both print {} in {:?}", name, other, printed, notation);
                }
                seen.push((printed, name));
            }
        }
    }
}
