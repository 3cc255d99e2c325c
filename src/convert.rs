//! `dhomega convert`: a serial chain's table rewritten in the other DH convention, as mechanism TOML.
//!
//! Standard rows give A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i); modified rows give
//! A_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i). Since Tx and Rx commute, the same chain
//! reads either way with α and a shifted by one row. What falls off an end is a fixed
//! transform without a joint: the standard table's last Tx(a_n) Rx(α_n) (a tool frame, which
//! moves no link), or the modified table's first Rx(α_0) Tx(a_0) (a fixed base rotation,
//! which turns every base-frame vector). The output says so in a comment.

use std::fmt::Write;

use crate::algebra::{AlgebraError, Poly, Rational};
use crate::derive::{self, DeriveError, Mat3};
use crate::escape;
use crate::mechanism::InertiaValue;
use crate::mechanism::{
    AngleUnit, AngleValue, Convention, Fixed, JointKind, Length, Link, MAX_NAME_LEN, Mechanism,
    Written,
};

/// The fixed rotation that the other convention could not hold, if any.
#[derive(Clone, Debug, PartialEq)]
pub struct Converted {
    /// The mechanism file in the target convention.
    pub toml: String,
    /// Modified → standard: Rx(α_0), which turns the new base frame into the old one.
    pub base_twist: Option<Written<AngleValue>>,
    /// Twists named after their row (`alpha1`) that moved to another row and took its name
    /// (`alpha2`): the file says so in comments, and `convert` on standard error.
    pub renamed: Vec<Renamed>,
}

impl Converted {
    /// One line for standard error naming the renamed symbols (the first five), if any.
    pub fn rename_note(&self) -> Option<String> {
        if self.renamed.is_empty() {
            return None;
        }
        let mut list: Vec<String> = self
            .renamed
            .iter()
            .take(5)
            .map(|r| format!("`{}` is now `{}`", r.from, r.to))
            .collect();
        if self.renamed.len() > 5 {
            list.push(format!("and {} more", self.renamed.len() - 5));
        }
        Some(format!(
            "note: {}: a twist named after its row takes its new row's name",
            list.join(", ")
        ))
    }
}

/// A symbol the converted file writes under another name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Renamed {
    pub from: String,
    pub to: String,
}

/// A parameter as TOML: a bare number stays a number, anything else a string.
fn value_text(text: &str) -> String {
    if text.parse::<f64>().is_ok() {
        text.to_owned()
    } else {
        escape::toml_string(text)
    }
}

/// The twist's text in its new row, and the rename if it had to take the new row's name.
fn angle_text(
    angle: &Written<AngleValue>,
    from_row: usize,
    to_row: usize,
) -> (String, Option<Renamed>) {
    // A twist named after its own row (`alpha2`) is the loader's atom of that row, so it
    // follows the twist to its new row. Going to a modified table it keeps its name, which is
    // Craig's name for the twist there (standard row 1's `alpha1` is Craig's α₁ of row 2);
    // coming from one, a row-named twist takes the standard row's name.
    if let AngleValue::Symbol(name) = &angle.value
        && *name == format!("alpha{from_row}")
        && to_row < from_row
    {
        let to = format!("alpha{to_row}");
        return (
            escape::toml_string(&to),
            Some(Renamed {
                from: name.clone(),
                to,
            }),
        );
    }
    (value_text(&angle.text), None)
}

fn length_text(length: &Written<Length>) -> String {
    match &length.value {
        Length::Number(_) => length.text.clone(),
        Length::Symbol(s) => escape::toml_string(s),
    }
}

fn is_zero_length(length: &Written<Length>) -> bool {
    matches!(length.value, Length::Number(x) if x == 0.0)
}

fn describe(angle: &Written<AngleValue>, unit: AngleUnit) -> String {
    match (&angle.value, angle.text.parse::<f64>().is_ok(), unit) {
        (AngleValue::Symbol(s), ..) => s.clone(),
        (_, true, AngleUnit::Degree) => format!("{} deg", angle.text),
        (_, true, AngleUnit::Radian) => format!("{} rad", angle.text),
        _ => angle.text.clone(),
    }
}

/// An output row: the link (joint, θ, d), the length and twist text it takes, and the
/// twist's rename, if any.
type Row<'a> = (&'a Link, Written<Length>, (String, Option<Renamed>));

/// Why a table has no exact file in the other convention.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConvertError {
    /// The placement that cannot take the transform falling off the table's end.
    pub which: Fixed,
    /// What that transform is (`alpha_0 = 30deg`), and why it cannot.
    pub why: String,
}

impl std::fmt::Display for ConvertError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the file's [{}] cannot take the fixed transform the other convention moves into it: {}",
            self.which.key(),
            self.why
        )
    }
}

impl std::error::Error for ConvertError {}

/// One entry of a folded placement's translation: an exact number or a lone symbol.
#[derive(Clone, Debug, PartialEq)]
enum Term {
    Number(Rational),
    Symbol(String),
}

impl Term {
    fn of(length: &Written<Length>) -> Option<Term> {
        match &length.value {
            Length::Number(x) if *x == 0.0 => Some(Term::Number(Rational::ZERO)),
            Length::Number(_) => crate::mechanism::exact_decimal(&length.text).map(Term::Number),
            Length::Symbol(name) => Some(Term::Symbol(name.clone())),
        }
    }

    fn is_zero(&self) -> bool {
        matches!(self, Term::Number(r) if r.is_zero())
    }

    /// k·self for k in {0, ±1}: `None` for a negated symbol, which a length cannot be.
    fn times(&self, k: i64) -> Option<Term> {
        match (self, k) {
            (_, 0) => Some(Term::Number(Rational::ZERO)),
            (t, 1) => Some(t.clone()),
            (Term::Number(r), _) => Rational::ZERO.checked_sub(r.clone()).ok().map(Term::Number),
            (Term::Symbol(_), _) => None,
        }
    }

    fn plus(&self, other: &Term) -> Option<Term> {
        match (self, other) {
            (Term::Number(a), Term::Number(b)) => a.checked_add(b.clone()).ok().map(Term::Number),
            (t, z) | (z, t) if z.is_zero() => Some(t.clone()),
            _ => None,
        }
    }

    fn text(&self) -> Option<String> {
        match self {
            Term::Number(r) => r.decimal_text(),
            Term::Symbol(name) => Some(escape::toml_string(name)),
        }
    }
}

/// A fixed placement being folded: a signed permutation and a translation.
#[derive(Clone, Debug, PartialEq)]
struct Fold {
    rotation: [[i64; 3]; 3],
    xyz: [Term; 3],
}

impl Fold {
    fn identity() -> Fold {
        Fold {
            rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            xyz: std::array::from_fn(|_| Term::Number(Rational::ZERO)),
        }
    }

    /// `None` for a rotation that is not of quarter turns, or a length a sum cannot take.
    fn of(t: &crate::mechanism::Transform) -> Option<Fold> {
        let [x, y, z] = t.xyz();
        Some(Fold {
            rotation: t.quarter_rotation()?.map(|row| row.map(i64::from)),
            xyz: [Term::of(x)?, Term::of(y)?, Term::of(z)?],
        })
    }

    /// Rx(α) with the shift a along x (Rx(α) Tx(a) and Tx(a) Rx(α) are the same transform).
    fn twist(alpha: &Written<AngleValue>, a: &Written<Length>) -> Option<Fold> {
        Some(Fold {
            rotation: quarter_rx(alpha)?,
            xyz: [
                Term::of(a)?,
                Term::Number(Rational::ZERO),
                Term::Number(Rational::ZERO),
            ],
        })
    }

    /// self · other.
    fn then(&self, other: &Fold) -> Option<Fold> {
        let (r, t) = (&self.rotation, &self.xyz);
        let rotation = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| r[i][k] * other.rotation[k][j]).sum())
        });
        let mut xyz = t.clone();
        for (i, entry) in xyz.iter_mut().enumerate() {
            for (k, o) in other.xyz.iter().enumerate() {
                *entry = entry.plus(&o.times(r[i][k])?)?;
            }
        }
        Some(Fold { rotation, xyz })
    }

    /// The file's `[key]` table, or nothing for the identity.
    fn toml(&self, key: &str) -> Option<String> {
        if *self == Fold::identity() {
            return Some(String::new());
        }
        let rpy = crate::mechanism::quarter_rpy_of(self.rotation.map(|row| row.map(|e| e as i8)))?;
        let [x, y, z] = [
            self.xyz[0].text()?,
            self.xyz[1].text()?,
            self.xyz[2].text()?,
        ];
        Some(format!(
            "\n[{key}]\nxyz = [{x}, {y}, {z}]\nrpy = [\"{}deg\", \"{}deg\", \"{}deg\"]\n",
            rpy[0] * 90,
            rpy[1] * 90,
            rpy[2] * 90
        ))
    }
}

/// `coulomb = Fs` or `coulomb = [positive, negative]`, as the file wrote it.
fn write_coulomb(out: &mut String, coulomb: Option<&crate::mechanism::Coulomb>) {
    use std::fmt::Write;
    match coulomb {
        Some(crate::mechanism::Coulomb::Symmetric(fs)) => {
            let _ = writeln!(out, "coulomb = {}", value_text(&fs.text));
        }
        Some(crate::mechanism::Coulomb::Directed { positive, negative }) => {
            let _ = writeln!(
                out,
                "coulomb = [{}, {}]",
                value_text(&positive.text),
                value_text(&negative.text)
            );
        }
        None => {}
    }
}

/// Rx(α) for a twist of quarter turns, entries 0 and ±1; `None` for any other twist.
fn quarter_rx(alpha: &Written<AngleValue>) -> Option<[[i64; 3]; 3]> {
    let AngleValue::QuarterTurns(k) = alpha.value else {
        return None;
    };
    let (s, c) = match k.rem_euclid(4) {
        0 => (0, 1),
        1 => (1, 0),
        2 => (0, -1),
        _ => (-1, 0),
    };
    Some([[1, 0, 0], [0, c, -s], [0, s, c]])
}

/// The file's `[base]` or `[tool]` with the fixed transform `f` folded in (B f for the base,
/// f T for the tool), as TOML; refused where a length would become a sum or a negated
/// symbol (`what` names the transform).
fn fold_into(
    mech: &Mechanism,
    which: Fixed,
    f: &Fold,
    what: impl Fn() -> String,
) -> Result<String, ConvertError> {
    if let Some(t) = mech.placement(which)
        && t.quarter_rotation().is_none()
    {
        // A rotation kept as its angles composes only with a translation after it: the
        // tool's Tx(a) T.
        return match which {
            _ if *f == Fold::identity() => {
                Ok(verbatim(t, which, t.xyz().each_ref().map(length_text)))
            }
            Fixed::Tool if f.rotation == Fold::identity().rotation => {
                let moved: Option<Vec<String>> = (0..3)
                    .map(|i| Term::of(&t.xyz()[i])?.plus(&f.xyz[i])?.text())
                    .collect();
                moved
                    .map(|xyz| verbatim(t, which, [xyz[0].clone(), xyz[1].clone(), xyz[2].clone()]))
                    .ok_or_else(|| ConvertError {
                        which,
                        why: format!(
                            "{} would make a length of it a sum or a negated symbol",
                            what()
                        ),
                    })
            }
            _ => Err(ConvertError {
                which,
                why: format!(
                    "{} would have to compose with a rotation of other than quarter turns, which is kept as its angles",
                    what()
                ),
            }),
        };
    }
    let old = mech
        .placement(which)
        .map_or(Some(Fold::identity()), Fold::of);
    old.and_then(|p| match which {
        Fixed::Base => p.then(f),
        Fixed::Tool => f.then(&p),
    })
    .and_then(|p| p.toml(which.key()))
    .ok_or_else(|| ConvertError {
        which,
        why: format!(
            "{} would make a length of it a sum or a negated symbol",
            what()
        ),
    })
}

/// A placement as the file gave it, rewritten (a copy); one turned by other than quarter
/// turns keeps the file's words.
fn copied(mech: &Mechanism, which: Fixed) -> Option<String> {
    mech.placement(which).map(|t| {
        Fold::of(t)
            .and_then(|f| f.toml(which.key()))
            .unwrap_or_else(|| verbatim(t, which, t.xyz().each_ref().map(length_text)))
    })
}

/// `[which]` with the translation `xyz` (TOML values) and `t`'s angles as the file wrote them.
fn verbatim(t: &crate::mechanism::Transform, which: Fixed, xyz: [String; 3]) -> String {
    let [x, y, z] = xyz;
    let [r, p, w] = t.rpy().each_ref().map(|a| value_text(&a.text));
    format!(
        "\n[{}]\nxyz = [{x}, {y}, {z}]\nrpy = [{r}, {p}, {w}]\n",
        which.key()
    )
}

/// Rewrites `mech` in convention `to`; `to` equal to the file's convention is a copy. The
/// fixed transform that falls off an end (the standard table's last Tx(a_n) Rx(α_n), the
/// modified table's first Rx(α_0) Tx(a_0)) goes into `[tool]` or `[base]` when its twist is a
/// quarter turn; otherwise a comment says what it was, and a file that already has that
/// placement is refused.
pub fn convert(mech: &Mechanism, to: Convention) -> Result<Converted, ConvertError> {
    let n = mech.len();
    let links = mech.links();
    let unit = mech.angle_unit();
    let zero_length = Written {
        value: Length::Number(0.0),
        text: "0".to_owned(),
    };
    // `[base]` and `[tool]` as the output writes them: copies unless a transform is folded in.
    let mut base = copied(mech, Fixed::Base);
    let mut tool = copied(mech, Fixed::Tool);
    // Row i of the output takes joint, θ, d from row i and α, a from `source(i)`.
    let (rows, note, base_twist): (Vec<Row<'_>>, String, Option<Written<AngleValue>>) = match (
        mech.convention(),
        to,
    ) {
        (from, to) if from == to => (
            links
                .iter()
                .enumerate()
                .map(|(i, l)| (l, l.a.clone(), angle_text(&l.alpha, i + 1, i + 1)))
                .collect(),
            String::new(),
            None,
        ),
        (Convention::Standard, Convention::Modified) => {
            let rows = (0..n)
                .map(|i| {
                    if i == 0 {
                        (&links[0], zero_length.clone(), ("0".to_owned(), None))
                    } else {
                        let prev = &links[i - 1];
                        (&links[i], prev.a.clone(), angle_text(&prev.alpha, i, i + 1))
                    }
                })
                .collect();
            let last = &links[n - 1];
            let note = if last.alpha.value.is_zero() && is_zero_length(&last.a) {
                String::new()
            } else if let Some(f) = Fold::twist(&last.alpha, &last.a) {
                let folded = fold_into(mech, Fixed::Tool, &f, || {
                    format!("Tx(a_{n}) Rx(alpha_{n}) with a_{n} = {}", last.a.text)
                })?;
                tool = Some(folded);
                format!(
                    "# The standard table's last row also held a_{n} = {} and alpha_{n} = {}: a fixed\n# tool transform Tx(a_{n}) Rx(alpha_{n}) after frame {n}, which [tool] now holds.\n",
                    last.a.text,
                    describe(&last.alpha, unit)
                )
            } else if mech.tool().is_some() {
                return Err(ConvertError {
                    which: Fixed::Tool,
                    why: format!(
                        "Tx(a_{n}) Rx(alpha_{n}) with alpha_{n} = {}, not a quarter turn, which a [tool] cannot hold",
                        describe(&last.alpha, unit)
                    ),
                });
            } else {
                format!(
                    "# The standard table's last row also held a_{n} = {} and alpha_{n} = {}: a fixed\n# tool transform Tx(a_{n}) Rx(alpha_{n}) after frame {n}. It moves no link, so no\n# angular velocity changes; add it to your tool frame.\n",
                    last.a.text,
                    describe(&last.alpha, unit)
                )
            };
            (rows, note, None)
        }
        (Convention::Modified, Convention::Standard) => {
            let rows = (0..n)
                .map(|i| {
                    if i + 1 < n {
                        let next = &links[i + 1];
                        (
                            &links[i],
                            next.a.clone(),
                            angle_text(&next.alpha, i + 2, i + 1),
                        )
                    } else {
                        (&links[i], zero_length.clone(), ("0".to_owned(), None))
                    }
                })
                .collect();
            let first = &links[0];
            let needs_base = !(first.alpha.value.is_zero() && is_zero_length(&first.a));
            let folded = if needs_base {
                Fold::twist(&first.alpha, &first.a)
            } else {
                None
            };
            if let Some(f) = folded {
                let b = fold_into(mech, Fixed::Base, &f, || {
                    format!("Rx(alpha_0) Tx(a_0) with a_0 = {}", first.a.text)
                })?;
                base = Some(b);
                let note = format!(
                    "# The modified table's first row also held alpha_0 = {} and a_0 = {}: a fixed base\n# transform Rx(alpha_0) Tx(a_0) before joint 1, which [base] now holds.\n",
                    describe(&first.alpha, unit),
                    first.a.text
                );
                (rows, note, None)
            } else {
                if needs_base && mech.base().is_some() {
                    return Err(ConvertError {
                        which: Fixed::Base,
                        why: format!(
                            "Rx(alpha_0) Tx(a_0) with alpha_0 = {}, not a quarter turn, which a [base] cannot hold",
                            describe(&first.alpha, unit)
                        ),
                    });
                }
                let note = if needs_base {
                    format!(
                        "# The modified table's first row also held alpha_0 = {} and a_0 = {}: a fixed base\n# transform Rx(alpha_0) Tx(a_0) before joint 1. This file's base frame is the frame after\n# it: turn its base-frame vectors by Rx(alpha_0) to get the original's.\n",
                        describe(&first.alpha, unit),
                        first.a.text
                    )
                } else {
                    String::new()
                };
                (
                    rows,
                    note,
                    (!first.alpha.value.is_zero()).then(|| first.alpha.clone()),
                )
            }
        }
        _ => unreachable!("two conventions"),
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Converted by dhomega {} from {} DH to {} DH (dhomega convert).",
        env!("CARGO_PKG_VERSION"),
        mech.convention().name(),
        to.name()
    );
    out += &note;
    let renamed: Vec<Renamed> = rows.iter().filter_map(|(_, _, (_, r))| r.clone()).collect();
    if !renamed.is_empty() {
        let list: Vec<String> = renamed
            .iter()
            .map(|r| format!("{} is now {}", r.from, r.to))
            .collect();
        let _ = writeln!(
            out,
            "# Renamed: a twist named after its row moves with the twist to its new row and takes\n# that row's name: {}. Give the values by the new names.",
            list.join(", ")
        );
    }
    if let Some(name) = mech.name() {
        let _ = writeln!(
            out,
            "name = {}",
            escape::toml_string(&converted_name(name, mech.convention(), to))
        );
    }
    let _ = writeln!(out, "convention = \"{}\"", to.name());
    if let Some(g) = mech.gravity() {
        if base_twist.is_none() {
            // The base frame is shared: gravity is the same vector.
            let _ = writeln!(
                out,
                "gravity = [{}]",
                g.iter()
                    .map(|c| value_text(&c.text))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        } else {
            // The new base is the old one after Rx(α₀) Tx(a₀): gravity turns by Rx(α₀)ᵀ.
            let turned = Step::exact(&links[0].alpha, &zero_length, Direction::ToStandard)
                .and_then(|step| step.point(g));
            match turned {
                Some(g) => {
                    let _ = writeln!(out, "gravity = [{}]", g.join(", "));
                }
                None => {
                    out += "# gravity left out: it is in the original's base frame, which this file's base frame\n# turns by Rx(alpha_0), and the result is not exact numbers; turn it before adding it here.\n"
                }
            }
        }
    }
    let _ = writeln!(
        out,
        "angle_unit = \"{}\"",
        match unit {
            AngleUnit::Degree => "degree",
            AngleUnit::Radian => "radian",
        }
    );
    if let Some(u) = mech.length_unit() {
        let _ = writeln!(out, "length_unit = \"{u}\"");
    }
    for table in base.iter().chain(&tool) {
        out += table;
    }
    for (idx, (link, a, (alpha, rename))) in rows.iter().enumerate() {
        out += "\n[[link]]\n";
        if link.joint == JointKind::Prismatic {
            out += "joint = \"prismatic\"\n";
        }
        match rename {
            Some(r) => {
                let _ = writeln!(out, "alpha = {alpha}  # {} in the original table", r.from);
            }
            None => {
                let _ = writeln!(out, "alpha = {alpha}");
            }
        }
        if !is_zero_length(a) {
            let _ = writeln!(out, "a = {}", length_text(a));
        }
        if !is_zero_length(&link.d) {
            let _ = writeln!(out, "d = {}", length_text(&link.d));
        }
        if link.joint == JointKind::Prismatic || !link.theta.value.is_zero() {
            let _ = writeln!(out, "theta = {}", value_text(&link.theta.text));
        }
        if let Some(limits) = &link.limits {
            // The joint's range belongs to its variable, the same in either convention.
            let [lower, upper] = &limits.text;
            let _ = writeln!(
                out,
                "limits = [{}, {}]",
                value_text(lower),
                value_text(upper)
            );
        }
        if let Some(mass) = &link.mass {
            // A mass belongs to the body, whatever frame describes it.
            let _ = writeln!(out, "mass = {}", value_text(&mass.text));
        }
        // A drive train belongs to the joint, as its variable does: the joint side's keys
        // here, the motor side's table after the link's others.
        let drive = link.drive.as_ref();
        if let Some(d) = drive.filter(|d| d.motor.is_none()) {
            for (key, w) in [("rotor_inertia", &d.rotor_inertia), ("viscous", &d.viscous)] {
                if let Some(w) = w {
                    let _ = writeln!(out, "{key} = {}", value_text(&w.text));
                }
            }
            write_coulomb(&mut out, d.coulomb.as_ref());
        }
        // The step between this body's frame in the two conventions, when it is exact: the
        // standard frame i is Craig's frame i moved by Tx(a_i) Rx(α_i), with the standard row's
        // a_i and α_i (the original row's going to modified, the new row's coming from it).
        let step = match (mech.convention(), to) {
            (from, to) if from == to => Some(Step::identity()),
            (Convention::Standard, _) => Step::exact(&link.alpha, &link.a, Direction::ToModified),
            // Body idx's standard twist is the next body's modified one (zero past the end).
            _ => Step::exact(
                rows.get(idx + 1)
                    .map_or(&*ZERO_TWIST, |(next, _, _)| &next.alpha),
                a,
                Direction::ToStandard,
            ),
        };
        match (&link.com, &step) {
            (Some(com), Some(step)) => match step.point(com) {
                Some(c) => {
                    let _ = writeln!(out, "com = [{}]", c.join(", "));
                }
                None => out += COM_LEFT_OUT,
            },
            (Some(_), None) => out += COM_LEFT_OUT,
            (None, _) => {}
        }
        match (&link.inertia, &step) {
            (Some(inertia), Some(step))
                if inertia.about == crate::mechanism::About::CentreOfMass || step.is_identity() =>
            {
                match step.tensor(inertia) {
                    Some(entries) => {
                        out += "[link.inertia]\n";
                        for (value, key) in entries
                            .iter()
                            .zip(["ixx", "iyy", "izz", "ixy", "ixz", "iyz"])
                        {
                            let _ = writeln!(out, "{key} = {value}");
                        }
                        if mech.has_inertial_data()
                            || inertia.about == crate::mechanism::About::CentreOfMass
                        {
                            let _ = writeln!(out, "about = \"{}\"", inertia.about.word());
                        }
                    }
                    None => out += INERTIA_LEFT_OUT,
                }
            }
            (Some(_), _) => out += INERTIA_LEFT_OUT,
            (None, _) => {}
        }
        if let Some(m) = drive.and_then(|d| d.motor.as_ref()) {
            out += "[link.motor]\n";
            for (key, w) in [
                ("inertia", m.inertia.as_ref()),
                ("gear", Some(&m.gear)),
                ("viscous", m.viscous.as_ref()),
            ] {
                if let Some(w) = w {
                    let _ = writeln!(out, "{key} = {}", value_text(&w.text));
                }
            }
            write_coulomb(&mut out, m.coulomb.as_ref());
        }
    }
    Ok(Converted {
        toml: out,
        base_twist,
        renamed,
    })
}

const COM_LEFT_OUT: &str = "# com left out: it is in this link's frame of the original convention, which\n# this convention turns by Rx(alpha) and moves by a, and the result is not exact\n# numbers (a symbolic or non-right twist, or a symbolic a); transform it before adding it here.\n";
const INERTIA_LEFT_OUT: &str = "# [link.inertia] left out: it is in this link's frame of the original convention,\n# which this convention turns by Rx(alpha) and moves by a, and the result is not exact\n# numbers (a symbolic or non-right twist, or a tensor about the frame origin); transform it\n# before adding it here.\n";

/// The converted file's name: the name with ` (modified DH)` (or standard) after it, so that
/// both files can be told apart. A name that already ends with its own table's suffix got it
/// from an earlier conversion and goes back to what it was (a round trip keeps the name); a
/// suffix that would take the name past [`MAX_NAME_LEN`] characters is left off, since the
/// file's `convention` says it anyway.
fn converted_name(name: &str, from: Convention, to: Convention) -> String {
    if from == to {
        return name.to_owned();
    }
    if let Some(original) = name.strip_suffix(&format!(" ({} DH)", from.name())) {
        return original.to_owned();
    }
    let suffixed = format!("{name} ({} DH)", to.name());
    if suffixed.chars().count() > MAX_NAME_LEN {
        return name.to_owned();
    }
    suffixed
}

static ZERO_TWIST: std::sync::LazyLock<Written<AngleValue>> =
    std::sync::LazyLock::new(|| Written {
        value: AngleValue::QuarterTurns(0),
        text: "0".into(),
    });

/// Which way a point or tensor moves between a body's two frames.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Direction {
    /// From the standard frame i to Craig's: p ↦ [a, 0, 0] + Rx(α) p.
    ToModified,
    /// From Craig's frame i to the standard one: p ↦ Rx(α)ᵀ (p − [a, 0, 0]).
    ToStandard,
}

/// The exact step between a body's frames: a quarter-turn Rx(α) and a numeric shift a.
struct Step {
    /// Rx(α) for α = k·90°: the entries are 0 or ±1.
    rotation: [[i64; 3]; 3],
    shift: Rational,
    direction: Direction,
}

impl Step {
    fn identity() -> Step {
        Step {
            rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            shift: Rational::ZERO,
            direction: Direction::ToModified,
        }
    }

    fn is_identity(&self) -> bool {
        self.shift.is_zero() && self.rotation == [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    }

    fn exact(
        alpha: &Written<AngleValue>,
        a: &Written<Length>,
        direction: Direction,
    ) -> Option<Step> {
        let rotation = quarter_rx(alpha)?;
        let shift = match &a.value {
            Length::Number(x) if *x == 0.0 => Rational::ZERO,
            Length::Number(_) => crate::mechanism::exact_decimal(&a.text)?,
            Length::Symbol(_) => return None,
        };
        Some(Step {
            rotation,
            shift,
            direction,
        })
    }

    /// The matrix applied to vectors: Rx(α), or Rx(α)ᵀ going to standard.
    fn matrix(&self) -> [[i64; 3]; 3] {
        match self.direction {
            Direction::ToModified => self.rotation,
            Direction::ToStandard => {
                let r = self.rotation;
                std::array::from_fn(|i| std::array::from_fn(|j| r[j][i]))
            }
        }
    }

    /// A centre of mass in the other frame, as TOML values; `None` unless every entry is a number.
    fn point(&self, com: &[Written<InertiaValue>; 3]) -> Option<[String; 3]> {
        let mut p: [Rational; 3] = Default::default();
        for (x, c) in p.iter_mut().zip(com) {
            *x = match &c.value {
                InertiaValue::Exact(r) => r.clone(),
                _ if self.is_identity() => return Some(com.clone().map(|c| value_text(&c.text))),
                _ => return None,
            };
        }
        if self.direction == Direction::ToStandard {
            p[0] = p[0].checked_sub(self.shift.clone()).ok()?;
        }
        let m = self.matrix();
        let mut out = [Rational::ZERO; 3];
        for (i, o) in out.iter_mut().enumerate() {
            for (j, x) in p.iter().enumerate() {
                *o = o
                    .checked_add(x.checked_mul(Rational::int(m[i][j])).ok()?)
                    .ok()?;
            }
        }
        if self.direction == Direction::ToModified {
            out[0] = out[0].checked_add(self.shift.clone()).ok()?;
        }
        let [x, y, z] = out.map(number_text);
        Some([x?, y?, z?])
    }

    /// An inertia tensor in the other frame's axes: M I Mᵀ; `None` unless every entry is a
    /// number (a tensor about the centre of mass does not move with the origin).
    fn tensor(&self, inertia: &crate::mechanism::Inertia) -> Option<[String; 6]> {
        use crate::algebra::InertiaComponent;
        if self.is_identity() {
            return Some(inertia.entries.clone().map(|e| value_text(&e.text)));
        }
        let mut t: [[Rational; 3]; 3] = Default::default();
        for (k, comp) in InertiaComponent::ALL.iter().enumerate() {
            let InertiaValue::Exact(v) = inertia.entries[k].value.clone() else {
                return None;
            };
            let (r, c) = comp.position();
            t[r][c] = v.clone();
            t[c][r] = v;
        }
        let m = self.matrix();
        let mut out: [[Rational; 3]; 3] = Default::default();
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    for l in 0..3 {
                        let w = m[i][k] * m[j][l];
                        if w != 0 {
                            out[i][j] = out[i][j]
                                .checked_add(t[k][l].checked_mul(Rational::int(w)).ok()?)
                                .ok()?;
                        }
                    }
                }
            }
        }
        let texts = InertiaComponent::ALL.map(|comp| {
            let (r, c) = comp.position();
            number_text(out[r][c].clone())
        });
        if texts.iter().any(Option::is_none) {
            return None;
        }
        Some(texts.map(Option::unwrap_or_default))
    }
}

/// An exact rational as a TOML number, when it is a decimal (every value made from a file's
/// decimals by right-angle turns and shifts is); `None` for one no decimal writes exactly.
fn number_text(r: Rational) -> Option<String> {
    r.decimal_text()
}

/// Rx(α) as a block of exact or atomic entries (for the base-frame comparison).
fn rx(mech: &Mechanism, twist: &Written<AngleValue>) -> Result<Mat3, AlgebraError> {
    let sc = match &twist.value {
        AngleValue::QuarterTurns(k) => crate::algebra::SinCos::quarter_turns(*k),
        _ => mech.sin_cos(crate::mechanism::Slot::Alpha(1))?,
    };
    let one = Poly::constant(Rational::ONE);
    Ok([
        [one, Poly::zero(), Poly::zero()],
        [Poly::zero(), sc.cos.clone(), sc.sin.neg()?],
        [Poly::zero(), sc.sin, sc.cos],
    ])
}

/// `true` when every link's base-frame ω of `original` and `converted` are the same
/// function, in the engine's normal form (after the base rotation the conversion noted).
pub fn same_base_omegas(
    original: &Mechanism,
    converted: &Mechanism,
    base_twist: Option<&Written<AngleValue>>,
    max_terms: usize,
) -> Result<bool, DeriveError> {
    let n = original.len();
    if converted.len() != n {
        return Ok(false);
    }
    let a = derive::omegas_base(original, n, max_terms)?;
    let b = derive::omegas_base(converted, n, max_terms)?;
    let turn = match base_twist {
        Some(t) => Some(rx(original, t)?),
        None => None,
    };
    for (wa, wb) in a.iter().zip(&b) {
        // Name the converted atoms as the original does, then undo the base rotation.
        let renamed = [
            rename_alpha_atoms(&wb[0], original, converted)?,
            rename_alpha_atoms(&wb[1], original, converted)?,
            rename_alpha_atoms(&wb[2], original, converted)?,
        ];
        let wb = match &turn {
            Some(r) => derive::mat_vec(r, &renamed)?,
            None => renamed,
        };
        for c in 0..3 {
            if !wa[c].trig_eq(&wb[c])? {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// The converted file names a row's numeric or symbolic twist after its new row; map those
/// atoms back to the original's rows so the two sets of formulas can be compared.
fn rename_alpha_atoms(
    p: &Poly,
    original: &Mechanism,
    converted: &Mechanism,
) -> Result<Poly, AlgebraError> {
    use crate::algebra::{Angle, Atom};
    let shift: i64 = match (original.convention(), converted.convention()) {
        (Convention::Standard, Convention::Modified) => -1,
        (Convention::Modified, Convention::Standard) => 1,
        _ => 0,
    };
    let terms: Vec<(Rational, Vec<(Atom, u32)>)> = p
        .terms()
        .map(|t| {
            let factors = t
                .factors()
                .map(|(atom, pow)| match atom {
                    Atom::Trig(f, Angle::Alpha(j)) => (
                        Atom::Trig(f, Angle::Alpha((i64::from(j) + shift) as u32)),
                        pow,
                    ),
                    Atom::Trig(f, Angle::Symbol(k)) => {
                        let name = converted.symbols().name(k).unwrap_or("");
                        let k = original.symbols().index(name).unwrap_or(k);
                        (Atom::Trig(f, Angle::Symbol(k)), pow)
                    }
                    other => (other, pow),
                })
                .collect();
            (t.coef(), factors)
        })
        .collect();
    Poly::from_terms(terms.iter().map(|(c, f)| (c.clone(), f.as_slice())))
}
