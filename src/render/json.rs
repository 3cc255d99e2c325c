//! The `json` renderer: a stable schema (see README), the only place that knows serde's output types.

use serde::Serialize;
use serde::ser::{SerializeMap, SerializeSeq, SerializeStruct};

use super::{Report, Shown};
use crate::algebra::{Angle, Atom, FactorView, Notation, Poly, Trig};
use crate::mechanism::{AngleValue, Mechanism};

/// The `dhomega` field: bumped only on an incompatible schema change.
pub const SCHEMA_VERSION: &str = "1";

#[derive(Serialize)]
struct Document<'a> {
    dhomega: &'static str,
    mechanism: MechanismInfo<'a>,
    frame: &'static str,
    method: &'static str,
    constants: Ordered<f64>,
    symbols: Vec<&'a str>,
    compact: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    omega: Option<Vec<LinkOmega<'a>>>,
    /// With `--acceleration`: ε = dω/dt, in the same shape as `omega`.
    #[serde(skip_serializing_if = "Option::is_none")]
    epsilon: Option<Vec<LinkOmega<'a>>>,
}

#[derive(Serialize)]
struct MechanismInfo<'a> {
    name: Option<&'a str>,
    convention: &'static str,
    links: usize,
    /// The unit of the table's lengths, when the file names one.
    #[serde(skip_serializing_if = "Option::is_none")]
    length_unit: Option<&'static str>,
    /// `[base]`, when the file gives one.
    #[serde(skip_serializing_if = "Option::is_none")]
    base: Option<PlacementInfo<'a>>,
    /// `[tool]`, when the file gives one.
    #[serde(skip_serializing_if = "Option::is_none")]
    tool: Option<PlacementInfo<'a>>,
}

/// A fixed placement: its translation as the file wrote it (numbers' decimals, symbols'
/// names) and its roll, pitch and yaw in degrees (an integer for a quarter turn, exact).
#[derive(Serialize)]
struct PlacementInfo<'a> {
    xyz: [&'a str; 3],
    rpy_degrees: [Degrees; 3],
}

/// An angle in degrees: a multiple of 90 exactly, or another number.
#[derive(Serialize)]
#[serde(untagged)]
enum Degrees {
    Quarter(i64),
    Other(f64),
}

impl<'a> PlacementInfo<'a> {
    fn of(t: &'a crate::mechanism::Transform) -> PlacementInfo<'a> {
        let [x, y, z] = t.xyz();
        let degrees = |a: &crate::mechanism::Written<AngleValue>| match a.value {
            AngleValue::QuarterTurns(k) => Degrees::Quarter(k * 90),
            // To a billionth of a degree: the file's "30deg" is 30, not 29.999999999999996.
            _ => {
                Degrees::Other((a.value.radians().unwrap_or(0.0).to_degrees() * 1e9).round() / 1e9)
            }
        };
        PlacementInfo {
            xyz: [&x.text, &y.text, &z.text],
            rpy_degrees: t.rpy().each_ref().map(degrees),
        }
    }
}

impl<'a> MechanismInfo<'a> {
    fn of(mech: &'a Mechanism) -> MechanismInfo<'a> {
        MechanismInfo {
            name: mech.name(),
            convention: mech.convention().name(),
            links: mech.len(),
            length_unit: mech.length_unit(),
            base: mech.base().map(PlacementInfo::of),
            tool: mech.tool().map(PlacementInfo::of),
        }
    }
}

/// A JSON object whose keys keep the given order.
struct Ordered<V>(Vec<(String, V)>);

impl<V: Serialize> Serialize for Ordered<V> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

#[derive(Serialize)]
struct LinkOmega<'a> {
    link: usize,
    components: Vec<Expr<'a>>,
}

/// EXPR of the schema: the Unicode text and the terms of one component. The terms are
/// serialized as they are read, so a long chain's expansion is never held twice.
struct Expr<'a> {
    shown: Shown<'a>,
    mech: &'a Mechanism,
}

impl Serialize for Expr<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut expr = s.serialize_struct("Expr", 2)?;
        expr.serialize_field(
            "text",
            &self.shown.text(Notation::Unicode, self.mech.symbols()),
        )?;
        expr.serialize_field("terms", &TermsJson(self))?;
        expr.end()
    }
}

/// The `terms` array of an [`Expr`].
struct TermsJson<'e, 'a>(&'e Expr<'a>);

impl Serialize for TermsJson<'_, '_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let Expr { shown, mech } = self.0;
        let mut terms = s.serialize_seq(Some(shown.len()))?;
        for (coef, factors) in shown.iter_terms() {
            terms.serialize_element(&TermJson {
                coef: coef.to_string(),
                factors: factors
                    .into_iter()
                    .map(|(factor, pow)| factor_json(factor, pow, mech))
                    .collect(),
            })?;
        }
        terms.end()
    }
}

#[derive(Serialize)]
struct TermJson {
    coef: String,
    factors: Vec<FactorJson>,
}

#[derive(Serialize)]
#[serde(untagged)]
enum FactorJson {
    Rate {
        #[serde(rename = "fn")]
        func: &'static str,
        joint: u32,
        pow: u32,
    },
    Trig {
        #[serde(rename = "fn")]
        func: &'static str,
        arg: String,
        pow: u32,
    },
}

fn arg_name(factor: &FactorView<'_>, mech: &Mechanism) -> String {
    match factor {
        FactorView::Atom(Atom::Trig(_, angle)) => mech.angle_name(*angle),
        FactorView::ThetaSum(_, parts) => {
            let mut out = String::new();
            for (n, (j, sign)) in parts.iter().enumerate() {
                if *sign < 0 {
                    out.push('-');
                } else if n > 0 {
                    out.push('+');
                }
                out += &format!("theta{j}");
            }
            out
        }
        FactorView::Atom(Atom::Rate(_) | Atom::Accel(_) | Atom::Sign(_)) | FactorView::Sum(_) => {
            String::new()
        }
        // A parameter or a user symbol: its ASCII name, as generated code calls it.
        FactorView::Atom(a) => crate::algebra::ascii_name(*a, mech.symbols()),
    }
}

fn factor_json(factor: FactorView<'_>, pow: u32, mech: &Mechanism) -> FactorJson {
    match factor {
        FactorView::Atom(Atom::Rate(j)) => FactorJson::Rate {
            func: "rate",
            joint: j,
            pow,
        },
        // JSON prints terms uncollected; a collected sum never reaches it.
        FactorView::Sum(_) => FactorJson::Rate {
            func: "rate",
            joint: 0,
            pow,
        },
        FactorView::Atom(Atom::Accel(j)) => FactorJson::Rate {
            func: "accel",
            joint: j,
            pow,
        },
        FactorView::Atom(Atom::Sign(j)) => FactorJson::Rate {
            func: "sign",
            joint: j,
            pow,
        },
        FactorView::Atom(Atom::Trig(t, _)) | FactorView::ThetaSum(t, _) => FactorJson::Trig {
            func: match t {
                Trig::Sin => "sin",
                Trig::Cos => "cos",
            },
            arg: arg_name(&factor, mech),
            pow,
        },
        FactorView::Atom(a) => FactorJson::Trig {
            func: match a {
                Atom::Inertia(..) => "inertia",
                Atom::FirstMoment(..) => "first_moment",
                Atom::OriginInertia(..) => "origin_inertia",
                Atom::Mass(_) => "mass",
                Atom::Com(..) => "com",
                Atom::Slide(_) => "slide",
                Atom::Gravity => "gravity",
                Atom::Symbol(_) => "symbol",
                Atom::Drive(_, p) => p.json(),
                Atom::Rate(_) | Atom::Accel(_) | Atom::Sign(_) | Atom::Trig(..) => {
                    unreachable!("rates and sines are matched above")
                }
            },
            arg: arg_name(&factor, mech),
            pow,
        },
    }
}

fn expr<'a>(p: &'a Poly, compact: bool, mech: &'a Mechanism) -> Expr<'a> {
    Expr {
        shown: Shown::of(p, compact),
        mech,
    }
}

pub fn render(report: &Report<'_>) -> String {
    let mut out = Vec::new();
    write(report, &mut out).expect("writing into memory does not fail");
    String::from_utf8(out).expect("serde_json writes UTF-8")
}

/// The radian value of every numeric angle some `arg` of `polys` names, in row order.
fn constants<'p>(mech: &Mechanism, polys: impl Iterator<Item = &'p Poly>) -> Ordered<f64> {
    let mut used: Vec<Angle> = polys
        .flat_map(Poly::atoms)
        .filter_map(|atom| match atom {
            Atom::Trig(_, angle) => Some(angle),
            _ => None,
        })
        .collect();
    used.sort();
    used.dedup();
    let used_names: Vec<String> = used.iter().map(|a| mech.angle_name(*a)).collect();
    Ordered(
        mech.constants()
            .into_iter()
            .filter(|(name, _)| used_names.contains(name))
            .collect(),
    )
}

/// Every inertia atom of `polys` (`Iyy2`) with the file's symbol for it, or `null` where the
/// file gives none (the atom is then a parameter of its own), in atom order.
fn inertia_names<'p>(
    mech: &Mechanism,
    polys: impl Iterator<Item = &'p Poly>,
) -> Vec<(String, Option<String>)> {
    use crate::mechanism::InertiaValue;
    let mut atoms: Vec<(u32, crate::algebra::InertiaComponent)> = polys
        .flat_map(Poly::atoms)
        .filter_map(|atom| match atom {
            Atom::Inertia(j, c) => Some((j, c)),
            _ => None,
        })
        .collect();
    atoms.sort();
    atoms.dedup();
    atoms
        .into_iter()
        .map(|(j, c)| {
            let named = mech.link(j as usize).inertia.as_ref().and_then(|i| {
                match &i.entries[c as usize].value {
                    InertiaValue::Symbol(s) => Some(s.clone()),
                    InertiaValue::Negated(s) => Some(format!("-{s}")),
                    InertiaValue::Exact(_) => None,
                }
            });
            (format!("I{}{j}", c.axes()), named)
        })
        .collect()
}

/// [`render`] into `out`, term by term.
pub fn write(report: &Report<'_>, out: &mut dyn std::io::Write) -> std::io::Result<()> {
    let mech = report.mechanism;
    let constants = constants(mech, report.selected().flat_map(|(_, omega)| omega.iter()));
    let vectors: Vec<LinkOmega<'_>> = report
        .shown()
        .into_iter()
        .map(|(link, omega)| LinkOmega {
            link,
            components: omega
                .into_iter()
                .map(|shown| Expr { shown, mech })
                .collect(),
        })
        .collect();
    let (omega, epsilon) = if report.vector == super::Vector::AngularAcceleration {
        (None, Some(vectors))
    } else {
        (Some(vectors), None)
    };
    let doc = Document {
        dhomega: SCHEMA_VERSION,
        mechanism: MechanismInfo::of(mech),
        frame: report.frame.name(),
        method: report.method.name(),
        constants,
        symbols: mech.angle_symbols().collect(),
        compact: report.style.compact(),
        omega,
        epsilon,
    };
    serde_json::to_writer_pretty(&mut *out, &doc)?;
    out.write_all(b"\n")
}

#[derive(Serialize)]
struct CountJson {
    add: u64,
    mul: u64,
    div: u64,
}

impl From<&crate::ops::Count> for CountJson {
    fn from(c: &crate::ops::Count) -> Self {
        CountJson {
            add: c.add,
            mul: c.mul,
            div: c.div,
        }
    }
}

#[derive(Serialize)]
struct RouteJson {
    i: u64,
    classic: CountJson,
    #[serde(rename = "13")]
    dep13: CountJson,
    #[serde(rename = "20")]
    dep20: CountJson,
}

#[derive(Serialize)]
struct NestedJson<'a> {
    mechanism: &'a str,
    links: Vec<CountJson>,
    sin_cos: u64,
}

#[derive(Serialize)]
struct OpsJson<'a> {
    dhomega: &'static str,
    paper_table1: Vec<RouteJson>,
    paper_table2: Vec<RouteJson>,
    measured: Vec<RouteJson>,
    nested: Option<NestedJson<'a>>,
}

fn routes(rows: &[crate::ops::RouteCounts]) -> Vec<RouteJson> {
    rows.iter()
        .map(|r| RouteJson {
            i: r.i,
            classic: (&r.classic).into(),
            dep13: (&r.dep13).into(),
            dep20: (&r.dep20).into(),
        })
        .collect()
}

#[derive(Serialize)]
struct DynamicsOpsJson<'a> {
    dhomega: &'static str,
    mechanism: &'a str,
    /// Per link: the nested form's inverse_dynamics and the general dense algorithm's.
    inverse_dynamics: Vec<DynamicsLinkJson>,
    /// inverse_dynamics' values fixed for a robot, computed once by `parameters` (not in
    /// the per-link counts).
    setup: CountJson,
    gravity: CountJson,
    mass_matrix: CountJson,
    coriolis: CountJson,
    sin_cos: u64,
}

#[derive(Serialize)]
struct DynamicsLinkJson {
    link: usize,
    nested: CountJson,
    dense: CountJson,
}

/// `dhomega ops FILE --dynamics --format json`.
pub fn dynamics_ops_json(name: &str, c: &crate::ops::DynamicsCounts) -> String {
    let doc = DynamicsOpsJson {
        dhomega: SCHEMA_VERSION,
        mechanism: name,
        inverse_dynamics: c
            .inverse_dynamics
            .iter()
            .zip(&c.dense)
            .enumerate()
            .map(|(i, (a, b))| DynamicsLinkJson {
                link: i + 1,
                nested: a.into(),
                dense: b.into(),
            })
            .collect(),
        setup: (&c.setup).into(),
        gravity: (&c.gravity).into(),
        mass_matrix: (&c.mass_matrix).into(),
        coriolis: (&c.coriolis).into(),
        sin_cos: c.sin_cos,
    };
    let mut out = serde_json::to_string_pretty(&doc)
        .expect("the document holds only strings, numbers and arrays");
    out.push('\n');
    out
}

/// `dhomega ops --format json`.
pub fn ops_json(report: &super::OpsReport<'_>) -> String {
    let doc = OpsJson {
        dhomega: SCHEMA_VERSION,
        paper_table1: routes(&report.paper),
        paper_table2: routes(&report.table2),
        measured: routes(&report.measured),
        nested: report
            .nested
            .as_ref()
            .map(|(name, links, trig)| NestedJson {
                mechanism: name,
                links: links.iter().map(CountJson::from).collect(),
                sin_cos: *trig,
            }),
    };
    let mut out = serde_json::to_string_pretty(&doc)
        .expect("the document holds only strings, numbers and arrays");
    out.push('\n');
    out
}

#[derive(Serialize)]
struct JacobianJson<'a> {
    link: usize,
    /// The angular rows: ω = rows · q̇ (the Jacobian's rows 4 to 6).
    rows: Vec<Vec<Expr<'a>>>,
    /// The linear rows: the velocity of the frame origin = linear · q̇ (rows 1 to 3).
    linear: Vec<Vec<Expr<'a>>>,
}

#[derive(Serialize)]
struct JacobianDocument<'a> {
    dhomega: &'static str,
    mechanism: MechanismInfo<'a>,
    frame: &'static str,
    method: &'static str,
    constants: Ordered<f64>,
    symbols: Vec<&'a str>,
    compact: bool,
    jacobian: Vec<JacobianJson<'a>>,
}

/// `derive --jacobian --format json`: rows of EXPR, one entry per joint.
pub fn jacobian(report: &Report<'_>, jacobians: &super::Jacobians) -> String {
    let mech = report.mechanism;
    let doc = JacobianDocument {
        dhomega: SCHEMA_VERSION,
        mechanism: MechanismInfo::of(mech),
        frame: report.frame.name(),
        method: report.method.name(),
        constants: constants(
            mech,
            jacobians.iter().flat_map(|(_, rows)| rows.iter().flatten()),
        ),
        // The linear rows hold lengths too: the angles' symbols, then the others they use.
        symbols: used_symbols(
            mech,
            jacobians.iter().flat_map(|(_, rows)| rows.iter().flatten()),
        ),
        compact: report.style.compact(),
        jacobian: jacobians
            .iter()
            .map(|(i, rows)| JacobianJson {
                link: *i,
                linear: rows[..3]
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|p| expr(p, report.style.compact(), mech))
                            .collect()
                    })
                    .collect(),
                rows: rows[3..]
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|p| expr(p, report.style.compact(), mech))
                            .collect()
                    })
                    .collect(),
            })
            .collect(),
    };
    let mut out = serde_json::to_string_pretty(&doc)
        .expect("the document holds only strings, numbers and arrays");
    out.push('\n');
    out
}

#[derive(Serialize)]
struct MassEntry<'a> {
    row: usize,
    col: usize,
    expr: Expr<'a>,
}

#[derive(Serialize)]
struct EnergyDocument<'a> {
    dhomega: &'static str,
    mechanism: MechanismInfo<'a>,
    constants: Ordered<f64>,
    symbols: Vec<&'a str>,
    /// Each inertia atom's symbol in the file, or null where the file gives none.
    inertia: Ordered<Option<String>>,
    compact: bool,
    /// T_rot = ½ Σ_jk M_jk Θ̇_j Θ̇_k; the entries j ≤ k of the symmetric M, zeros left out.
    mass_matrix: Vec<MassEntry<'a>>,
}

/// `derive --energy --format json`.
pub fn energy(report: &Report<'_>, m: &[Vec<Poly>]) -> String {
    let mech = report.mechanism;
    let mut entries = Vec::new();
    for (row, col, p) in super::energy::entries(report, m) {
        entries.push(MassEntry {
            row,
            col,
            expr: expr(p, report.style.compact(), mech),
        });
    }
    let shown = || super::energy::entries(report, m).map(|(_, _, p)| p);
    let doc = EnergyDocument {
        dhomega: SCHEMA_VERSION,
        mechanism: MechanismInfo::of(mech),
        constants: constants(mech, shown()),
        // An inertia component the file names is that symbol (`J2`), listed here.
        symbols: used_symbols(mech, shown()),
        inertia: Ordered(inertia_names(mech, shown())),
        compact: report.style.compact(),
        mass_matrix: entries,
    };
    let mut out = serde_json::to_string_pretty(&doc)
        .expect("the document holds only strings, numbers and arrays");
    out.push('\n');
    out
}

#[derive(Serialize)]
#[serde(untagged)]
enum SheetValue<'a> {
    Scalar(Expr<'a>),
    Vector(Vec<Expr<'a>>),
    Matrix(Vec<Vec<Expr<'a>>>),
}

#[derive(Serialize)]
struct SheetEntry<'a> {
    /// The entry's ASCII label: `M1_2`, `p3`, `R0_3`.
    name: String,
    value: SheetValue<'a>,
}

#[derive(Serialize)]
struct SheetSection<'a> {
    key: &'static str,
    /// What the section holds, in the ASCII names (with what it assumes, such as symbolic
    /// lengths in general position for the base parameters).
    heading: &'static str,
    entries: Vec<SheetEntry<'a>>,
}

#[derive(Serialize)]
struct SheetDocument<'a> {
    dhomega: &'static str,
    mechanism: MechanismInfo<'a>,
    quantity: &'static str,
    constants: Ordered<f64>,
    /// Every user symbol: angles first, then lengths and inertial parameters.
    symbols: Vec<&'a str>,
    compact: bool,
    sections: Vec<SheetSection<'a>>,
}

/// A position, velocity or dynamics document as JSON.
pub fn sheet(sheet: &super::sheet::Sheet<'_>) -> String {
    use super::sheet::Shape;
    let mech = sheet.mechanism;
    let compact = sheet.style.compact();
    let ascii = super::Preset::new(Notation::Ascii);
    let doc = SheetDocument {
        dhomega: SCHEMA_VERSION,
        mechanism: MechanismInfo::of(mech),
        quantity: sheet.quantity,
        constants: constants(mech, sheet.polys().into_iter()),
        symbols: mech.symbols().iter().collect(),
        compact,
        sections: sheet
            .sections
            .iter()
            .zip(sheet.map_items(|_, item| {
                SheetEntry {
                    name: ascii.name(item.name),
                    value: match item.shape {
                        Shape::Scalar(p) => SheetValue::Scalar(expr(p, compact, mech)),
                        Shape::Vector(v) => {
                            SheetValue::Vector(v.iter().map(|p| expr(p, compact, mech)).collect())
                        }
                        Shape::Matrix(m) => SheetValue::Matrix(
                            m.iter()
                                .map(|row| row.iter().map(|p| expr(p, compact, mech)).collect())
                                .collect(),
                        ),
                    },
                }
            }))
            .map(|(s, entries)| SheetSection {
                key: s.key,
                heading: s.heading_ascii,
                entries,
            })
            .collect(),
    };
    let mut out = serde_json::to_string_pretty(&doc)
        .expect("the document holds only strings, numbers and arrays");
    out.push('\n');
    out
}

/// The angle symbols, then every other symbol of the file that `polys` use, in table order.
fn used_symbols<'m, 'p>(
    mech: &'m Mechanism,
    polys: impl Iterator<Item = &'p Poly>,
) -> Vec<&'m str> {
    let mut used: Vec<u32> = polys
        .flat_map(Poly::atoms)
        .filter_map(|atom| match atom {
            Atom::Symbol(k) => Some(k),
            _ => None,
        })
        .collect();
    used.sort_unstable();
    used.dedup();
    let mut out: Vec<&str> = mech.angle_symbols().collect();
    for k in used {
        if let Some(name) = mech.symbols().name(k)
            && !out.contains(&name)
        {
            out.push(name);
        }
    }
    out
}
