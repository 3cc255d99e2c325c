//! `draw` puts every frame where the 4×4 transforms put it: the SVG and TikZ coordinates are
//! the numeric reference's T₀,ᵢ projected, and the pictures rsvg-convert and pdflatex render
//! show each origin's dot at that place.

mod common;

use std::path::Path;
use std::process::Command;

use common::Rng;
use dhomega::command::{DrawFormat, DrawOptions, draw};
use dhomega::draw::{Axes, View};
use dhomega::mechanism::{JointKind, Mechanism};
use dhomega::numeric::{self, Mat4, Point};

/// The screen's right and up directions of each view, written out independently of the
/// library's: isometric from (1, 1, 1), front from −y, side from +x, top from +z.
fn screen(view: View) -> [[f64; 3]; 2] {
    let (a, b) = (1.0 / 2f64.sqrt(), 1.0 / 6f64.sqrt());
    match view {
        View::Isometric => [[-a, a, 0.0], [-b, -b, 2.0 * b]],
        View::Front => [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        View::Side => [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        View::Top => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    }
}

const VIEWS: [View; 4] = [View::Isometric, View::Front, View::Side, View::Top];

/// T₀,ᵢ for i = 0..=n by products of the full 4×4 transforms, from the file's `[base]`, and
/// the tool frame of its `[tool]` last.
fn reference(mech: &Mechanism, point: &Point) -> Vec<Mat4> {
    let mut t = numeric::fixed_transform(mech, dhomega::mechanism::Fixed::Base, point);
    let mut out = vec![t];
    for row in 1..=mech.len() {
        t = numeric::mul(&t, &numeric::transform(mech, row, point));
        out.push(t);
    }
    if mech.tool().is_some() {
        out.push(numeric::mul(
            &t,
            &numeric::fixed_transform(mech, dhomega::mechanism::Fixed::Tool, point),
        ));
    }
    out
}

/// `draw`'s options for `point`: q in radians (`rad` suffix, whatever the file's unit), a
/// prismatic joint's displacement as a number, every symbol set.
fn options(mech: &Mechanism, point: &Point, view: View, format: DrawFormat) -> DrawOptions {
    let q: Vec<String> = mech
        .links()
        .iter()
        .zip(&point.q)
        .map(|(l, x)| match l.joint {
            JointKind::Revolute => format!("{x:.17}rad"),
            JointKind::Prismatic => format!("{x:.17}"),
        })
        .collect();
    let angles = numeric::angle_symbol_names(mech);
    let set = numeric::symbol_names(mech)
        .into_iter()
        .map(|name| {
            let v = point.symbol(&name);
            if angles.contains(&name) {
                format!("{name}={v:.17}rad")
            } else {
                format!("{name}={v:.17}")
            }
        })
        .collect();
    DrawOptions {
        q: Some(q.join(",")),
        set,
        view,
        axes: Axes::XYZ,
        format,
    }
}

/// The number after `key` in `text`, up to the first character that cannot be in one.
fn number_after(text: &str, key: &str) -> f64 {
    let at = text
        .find(key)
        .unwrap_or_else(|| panic!("no `{key}` in the figure"))
        + key.len();
    let digits: String = text[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | '-'))
        .collect();
    digits
        .parse()
        .unwrap_or_else(|_| panic!("`{key}` is followed by `{digits}`"))
}

/// The value of attribute `name` in the element that opens with `open`.
fn attribute(svg: &str, open: &str, name: &str) -> f64 {
    let start = svg
        .find(open)
        .unwrap_or_else(|| panic!("no `{open}` in the SVG"));
    let element = &svg[start..start + svg[start..].find('>').unwrap()];
    number_after(element, &format!(" {name}=\""))
}

/// The SVG's pixel of a base-frame point: the figure states its scale and where O₀ is.
fn svg_pixel(svg: &str, view: View, p: [f64; 3]) -> [f64; 2] {
    let scale = number_after(svg, "1 unit = ");
    let ox = number_after(svg, "base origin at (");
    let oy = number_after(svg, &format!("base origin at ({}, ", svg_word(svg)));
    let [right, up] = screen(view);
    let d = |a: [f64; 3]| a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
    [ox + scale * d(right), oy - scale * d(up)]
}

/// The text of the base origin's x coordinate (to find the y after it).
fn svg_word(svg: &str) -> String {
    let key = "base origin at (";
    let at = svg.find(key).unwrap() + key.len();
    svg[at..].chars().take_while(|c| *c != ',').collect()
}

fn column(t: &Mat4, c: usize) -> [f64; 3] {
    [t[0][c], t[1][c], t[2][c]]
}

/// Checks every origin and every axis arrow of `svg` against the reference frames.
fn check_svg(svg: &str, frames: &[Mat4], tool: bool, view: View, what: &str) {
    let length = axis_length(frames);
    for (k, t) in frames.iter().enumerate() {
        // The tool frame is named t.
        let i = if tool && k + 1 == frames.len() {
            "t".to_owned()
        } else {
            k.to_string()
        };
        let o = column(t, 3);
        let expected = svg_pixel(svg, view, o);
        let open = format!("<circle id=\"O{i}\"");
        let got = [attribute(svg, &open, "cx"), attribute(svg, &open, "cy")];
        for k in 0..2 {
            assert!(
                (got[k] - expected[k]).abs() < 0.006,
                "{what}: O{i} is drawn at {got:?}, the 4×4 transforms put it at {expected:?}"
            );
        }
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            let d = column(t, axis);
            let tip: [f64; 3] = std::array::from_fn(|k| o[k] + length * d[k]);
            let expected = svg_pixel(svg, view, tip);
            let open = format!("<line id=\"{name}{i}\"");
            let got = [attribute(svg, &open, "x2"), attribute(svg, &open, "y2")];
            for k in 0..2 {
                assert!(
                    (got[k] - expected[k]).abs() < 0.006,
                    "{what}: {name}{i}'s tip is drawn at {got:?}, the 4×4 transforms put it at {expected:?}"
                );
            }
        }
    }
}

/// The arrows' length the figure promises: a quarter of the origins' largest coordinate
/// span, or 1 when they all coincide.
fn axis_length(frames: &[Mat4]) -> f64 {
    let span = (0..3)
        .map(|k| {
            let values = frames.iter().map(|t| t[k][3]);
            values.clone().fold(f64::MIN, f64::max) - values.fold(f64::MAX, f64::min)
        })
        .fold(0.0, f64::max);
    if span > 0.0 { span / 4.0 } else { 1.0 }
}

/// The shipped mechanisms and random ones (both conventions, prismatic joints, symbols), each
/// at seeded random configurations.
fn cases() -> Vec<(String, Mechanism, Point)> {
    let mut rng = Rng(0xd4a3);
    let mut out = Vec::new();
    for path in common::shipped() {
        let mech = common::load_path(&path);
        for k in 0..3 {
            let point = common::random_point(&mech, &mut rng);
            out.push((format!("{} #{k}", path.display()), mech.clone(), point));
        }
    }
    for k in 0..40 {
        let mut text = common::random_file(&mut rng);
        // A third of them placed by a `[base]` and a `[tool]`.
        if k % 3 == 0 {
            text += &common::random_placements(&mut rng);
        }
        let mech = common::load_str(&text);
        let point = common::random_point(&mech, &mut rng);
        out.push((format!("random #{k}:\n{text}"), mech, point));
    }
    out
}

#[test]
fn svg_frames_are_the_4x4_transforms_projected_in_every_view() {
    for (what, mech, point) in cases() {
        let frames = reference(&mech, &point);
        for view in VIEWS {
            let svg = draw(&mech, &options(&mech, &point, view, DrawFormat::Svg))
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            check_svg(
                &svg,
                &frames,
                mech.tool().is_some(),
                view,
                &format!("{what} ({view:?})"),
            );
        }
    }
}

/// `\coordinate (Oi) at (x,y);` of the TikZ figure.
fn tikz_origin(tex: &str, i: usize) -> [f64; 2] {
    let key = format!("\\coordinate (O{i}) at (");
    let x = number_after(tex, &key);
    let at = tex.find(&key).unwrap() + key.len();
    let comma = tex[at..].find(',').unwrap();
    [x, number_after(&tex[at + comma..], ",")]
}

#[test]
fn tikz_origins_are_the_4x4_transforms_projected_in_every_view() {
    for (what, mech, point) in cases() {
        let frames = reference(&mech, &point);
        for view in VIEWS {
            let tex = draw(&mech, &options(&mech, &point, view, DrawFormat::Tikz))
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            let scale = number_after(&tex, "1 unit = ");
            let [right, up] = screen(view);
            for (i, t) in frames.iter().enumerate() {
                let o = column(t, 3);
                let d = |a: [f64; 3]| a[0] * o[0] + a[1] * o[1] + a[2] * o[2];
                let expected = [scale * d(right), scale * d(up)];
                let got = tikz_origin(&tex, i);
                for k in 0..2 {
                    assert!(
                        (got[k] - expected[k]).abs() < 6e-5,
                        "{what} ({view:?}): O{i} is at {got:?} cm, the 4×4 transforms put it at {expected:?}"
                    );
                }
            }
        }
    }
}

/// The RGB pixel at (x, y) of a PNG file.
fn pixel(png: &Path, x: f64, y: f64) -> [u8; 3] {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let (px, py) = (x.floor() as usize, y.floor() as usize);
    assert!(
        px < info.width as usize && py < info.height as usize,
        "({x}, {y}) is outside the {}×{} picture",
        info.width,
        info.height
    );
    let at = (py * info.width as usize + px) * channels;
    match channels {
        1 | 2 => [buf[at]; 3],
        _ => [buf[at], buf[at + 1], buf[at + 2]],
    }
}

fn is_black(rgb: [u8; 3]) -> bool {
    rgb.iter().all(|&c| c < 40)
}

fn run(program: &str, args: &[&str], dir: &Path) {
    let out = Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("{program} could not run: {e}"));
    assert!(
        out.status.success(),
        "{program} {args:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Configurations of real arms to look at, and a mechanism whose name tries to break out of
/// the SVG's `<title>` and the TikZ comment.
fn pictures() -> Vec<(String, Mechanism, Point)> {
    let mut rng = Rng(0x5e6);
    let mut out: Vec<(String, Mechanism, Point)> =
        ["puma560", "stanford-arm", "puma560-craig", "ur5"]
            .iter()
            .map(|name| {
                let mech =
                    common::load_path(&common::root().join(format!("mechanisms/{name}.toml")));
                let point = common::random_point(&mech, &mut rng);
                ((*name).to_owned(), mech, point)
            })
            .collect();
    let hostile = "name = \"</title><script>alert(1)</script> & \\\\end{tikzpicture} %\"\n\
        convention = \"standard\"\n\
        [[link]]\nalpha = 90\na = 1\nd = \"L1\"\n\
        [[link]]\nalpha = 0\na = 2\nd = 0\ntheta = 0\njoint = \"prismatic\"\n";
    let mech = common::load_str(hostile);
    let point = common::random_point(&mech, &mut rng);
    out.push(("hostile".to_owned(), mech, point));
    out
}

#[test]
fn svg_renders_with_every_origin_dot_where_the_transforms_put_it() {
    if !common::consumer("rsvg-convert", "librsvg2-bin", "the rendered SVG figures") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (name, mech, point) in pictures() {
        let svg = draw(
            &mech,
            &options(&mech, &point, View::Isometric, DrawFormat::Svg),
        )
        .unwrap();
        assert!(
            !svg.contains("<script"),
            "{name}: a name reached the SVG as markup"
        );
        std::fs::write(dir.path().join(format!("{name}.svg")), &svg).unwrap();
        // rsvg-convert refuses a file that is not well-formed XML.
        run(
            "rsvg-convert",
            &["-o", &format!("{name}.png"), &format!("{name}.svg")],
            dir.path(),
        );
        let png = dir.path().join(format!("{name}.png"));
        for (i, t) in reference(&mech, &point).iter().enumerate() {
            let [x, y] = svg_pixel(&svg, View::Isometric, column(t, 3));
            assert!(
                is_black(pixel(&png, x, y)),
                "{name}: the rendered picture has no origin dot for O{i} at ({x:.1}, {y:.1})"
            );
        }
        // And away from the drawing (the top right corner) the picture is white.
        assert_eq!(pixel(&png, 2.0, 2.0), [255, 255, 255], "{name}");
    }
}

#[test]
fn tikz_compiles_with_tikz_only_and_draws_every_origin_where_the_transforms_put_it() {
    if !common::consumer("pdflatex", "texlive-latex-base", "the TikZ figures")
        || !common::tex_file("tikz.sty", "texlive-pictures", "the TikZ figures")
        || !common::consumer("pdftoppm", "poppler-utils", "the TikZ figures")
    {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    const DPI: f64 = 200.0;
    for (name, mech, point) in pictures() {
        let tex = draw(
            &mech,
            &options(&mech, &point, View::Isometric, DrawFormat::Tikz),
        )
        .unwrap();
        let bbox_key = "\\useasboundingbox (";
        let x0 = number_after(&tex, bbox_key);
        let rest = &tex[tex.find(bbox_key).unwrap()..];
        let y0 = number_after(rest, ",");
        let rest = &rest[rest.find(") rectangle (").unwrap()..];
        let x1 = number_after(rest, ") rectangle (");
        let y1 = number_after(&rest[rest.find(',').unwrap()..], ",");
        std::fs::write(dir.path().join(format!("{name}-figure.tex")), &tex).unwrap();
        // A page exactly the picture's bounding box, so that a point's pixel follows from
        // its coordinates.
        let document = format!(
            "\\documentclass{{article}}\n\\usepackage{{tikz}}\n\
             \\usepackage[paperwidth={}cm,paperheight={}cm,margin=0cm]{{geometry}}\n\
             \\pagestyle{{empty}}\n\\begin{{document}}\n\\noindent\\input{{{name}-figure.tex}}\n\\end{{document}}\n",
            x1 - x0,
            y1 - y0
        );
        std::fs::write(dir.path().join(format!("{name}.tex")), document).unwrap();
        run(
            "pdflatex",
            &[
                "-interaction=nonstopmode",
                "-halt-on-error",
                &format!("{name}.tex"),
            ],
            dir.path(),
        );
        run(
            "pdftoppm",
            &[
                "-r",
                "200",
                "-png",
                "-singlefile",
                &format!("{name}.pdf"),
                &name,
            ],
            dir.path(),
        );
        let png = dir.path().join(format!("{name}.png"));
        for i in 0..=mech.len() {
            let [x, y] = tikz_origin(&tex, i);
            let px = (x - x0) / 2.54 * DPI;
            let py = (y1 - y) / 2.54 * DPI;
            assert!(
                is_black(pixel(&png, px, py)),
                "{name}: the compiled picture has no origin dot for O{i} at ({px:.1}, {py:.1}) px"
            );
        }
    }
}

#[test]
fn figures_are_deterministic_and_pinned() {
    for (name, format, ext) in [
        ("puma560", DrawFormat::Svg, "svg"),
        ("stanford-arm", DrawFormat::Tikz, "tex"),
        ("three-link-symbolic", DrawFormat::Svg, "svg"),
    ] {
        let mech = common::load_path(&common::root().join(format!("mechanisms/{name}.toml")));
        let options = DrawOptions {
            q: None,
            set: Vec::new(),
            view: View::Isometric,
            axes: Axes::XZ,
            format,
        };
        let first = draw(&mech, &options).unwrap();
        assert_eq!(first, draw(&mech, &options).unwrap(), "{name}");
        common::golden(
            &common::root().join(format!("tests/golden/draw/{name}.{ext}")),
            &first,
        );
    }
}

#[test]
fn readmes_picture_is_what_draw_prints_today() {
    let mech = common::load_path(&common::root().join("mechanisms/puma560.toml"));
    let options = DrawOptions {
        q: Some("0,pi/2,-pi/2,0,0,0".to_owned()),
        set: Vec::new(),
        view: View::Isometric,
        axes: Axes::XZ,
        format: DrawFormat::Svg,
    };
    common::golden(
        &common::root().join("docs/puma560.svg"),
        &draw(&mech, &options).unwrap(),
    );
}

#[test]
fn generated_frames_run_in_node_and_are_the_4x4_transforms() {
    if !common::consumer(
        "node",
        "nodejs",
        "generated_frames_run_in_node_and_are_the_4x4_transforms",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let cases = cases();
    let mut script = String::new();
    for (k, (_, mech, point)) in cases.iter().enumerate() {
        let frames = dhomega::codegen::frames_javascript(mech).unwrap();
        std::fs::write(dir.path().join(format!("f{k}.js")), &frames.code).unwrap();
        let mut args = vec![format!("{:?}", point.q)];
        args.extend(
            frames
                .params
                .iter()
                .map(|p| format!("{:?}", point.symbol(&p.symbol))),
        );
        script += &format!(
            "console.log(JSON.stringify(require('./f{k}.js').frames({})));\n",
            args.join(", ")
        );
    }
    let out = Command::new("node")
        .current_dir(dir.path())
        .args(["-e", &script])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), cases.len());
    for ((what, mech, point), line) in cases.iter().zip(lines) {
        let got: Vec<Vec<f64>> = serde_json::from_str(line).unwrap();
        let expected = reference(mech, point);
        assert_eq!(got.len(), expected.len(), "{what}");
        for (i, (g, t)) in got.iter().zip(&expected).enumerate() {
            let want = [
                t[0][0], t[0][1], t[0][2], t[1][0], t[1][1], t[1][2], t[2][0], t[2][1], t[2][2],
                t[0][3], t[1][3], t[2][3],
            ];
            for (a, b) in g.iter().zip(want) {
                assert!(
                    (a - b).abs() < 1e-12 * (1.0 + b.abs()),
                    "{what}: frame {i} from the generated JavaScript is {g:?}, the 4×4 transforms give {want:?}"
                );
            }
        }
    }
}
