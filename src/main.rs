//! The `dhomega` command line: the clap definitions, and dispatch to [`dhomega::command`].

use std::process::ExitCode;

use clap::{ArgGroup, CommandFactory, Parser, Subcommand, ValueEnum};
use dhomega::codegen::{Form as CodeForm, Lang};
use dhomega::command::{
    self, CodegenOptions, CodegenQuantity, DeriveOptions, DrawFormat, DrawOptions, Error,
    EvalFormat, EvalOptions, Form, Quantity, output,
};
use dhomega::derive::{DEFAULT_MAX_TERMS, Method};
use dhomega::draw::{Axes, View};
use dhomega::mechanism::Convention;
use dhomega::render::{
    Collect, Columns, Document, Ems, Folding, Format, Frame, LabelPrefix, Letters, Style, Wrap,
};
use dhomega::verify::VerifyOptions;

/// Exact closed-form kinematics and dynamics of serial mechanisms.
///
/// dhomega reads a Denavit-Hartenberg table from a TOML file and prints, for
/// every link i, ω_ii (the link's angular velocity in its own frame) as exact
/// expressions in the sines and cosines of the joint angles and the joint
/// rates, by Stepniewski's dependence (20); and from the same recursions the
/// positions, velocities, Jacobians and the equations of motion, as formulas,
/// LaTeX, JSON or code.
#[derive(Parser)]
#[command(
    name = "dhomega",
    version,
    propagate_version = true,
    // Plain text, so that a usage error can be escaped for the terminal as a whole
    // (`clap_exit`), the user's own words included.
    styles = clap::builder::Styles::plain(),
    after_help = "Environment:\n  DHOMEGA_THREADS=N  threads for a derivation and its printing, 1 to 16 (default: the cores\n                     this process may use); the output is the same bytes on any number of threads"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// `derive --help`'s last section: the drive train's keys, units and conventions.
const DRIVE_TRAIN_HELP: &str = "\
The drive train (optional, per [[link]]; --dynamics, --regressor, --base-parameters):
  joint side, Khalil's (OpenSYMORO's) Ia, Fv, Fs, each a number or a symbol:
    rotor_inertia = 0.3          Ia, kg m² (the file's units): on M's diagonal
    viscous = \"fv1\"              Fv, N m s/rad (N s/m for a prismatic joint): Fv q̇
    coulomb = [0.5, -0.25]       Fs sgn(q̇), or [Fs+ while q̇ > 0, Fs- while q̇ < 0]
  or motor side, numbers exactly as Robotics Toolbox's Link gives them (the PUMA 560's joint 1):
    [link.motor]
    inertia = 200e-6             Jm, kg m², the motor's rotor
    gear = -62.6111              G, the motor's rate over the joint's (default 1)
    viscous = 1.48e-3            B, N m s/rad, motor side
    coulomb = [0.395, -0.435]    Tc = [Tc+, Tc-], N m, motor side (or one number)
  converted exactly: Ia = G² Jm, Fv = G² B, Fs = |G| Tc. τ = M q̈ + C q̇ + G + F(q̇), with
  F = Fv q̇ + Fs(q̇) and sgn(0) = 0: Coulomb friction is 0 at rest. --no-drive-train leaves
  the drive train out (the rigid bodies alone, as Pinocchio's rnea computes them).";

#[derive(Subcommand)]
enum Command {
    /// Derive ω_ii of every link of a mechanism file (or ε, Jacobians, positions, velocities,
    /// the equations of motion).
    ///
    /// Example: dhomega derive mechanisms/stepniewski-2001-fig1.toml
    #[command(group(ArgGroup::new("quantity").args(["acceleration", "jacobian", "energy", "position", "velocity", "dynamics", "regressor", "base_parameters"])))]
    #[command(after_long_help = DRIVE_TRAIN_HELP)]
    Derive {
        /// The mechanism file (TOML), a shipped mechanism's name (see `dhomega mechanisms`), or - for standard input.
        file: String,
        /// Output format.
        #[arg(short, long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Links to print: 3, 2..3, 2.. or ..3 (inclusive, 1-based).
        #[arg(long, value_name = "RANGE")]
        links: Option<String>,
        /// Wrap text output at N columns (0: never) [default: the terminal's width, or 100 when
        /// standard output is not a terminal]. ASCII, LaTeX, Markdown and JSON never wrap.
        #[arg(long, value_name = "N", value_parser = parse_width)]
        width: Option<u16>,
        /// The rigid bodies' model alone: leave out the file's drive train (rotor_inertia,
        /// viscous, coulomb, [link.motor]), as Pinocchio's rnea computes it.
        #[arg(long)]
        no_drive_train: bool,
        /// Write to FILE instead of standard output (atomically: nothing is left on error).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
        /// Stop when the closed form exceeds this many terms in all.
        #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_TERMS)]
        max_terms: usize,
        /// The dependence that derives ω_ii (all give the same result in normal form).
        #[arg(short, long, value_enum, default_value_t = Method::Dependence20)]
        method: Method,
        /// The frame: ω_ii in link frame i, or ω_i in the immobile base frame (dependence (6)).
        #[arg(long, value_enum, default_value_t = Frame::Link)]
        frame: Frame,
        /// Symbols: the paper's Θ̇_i, s_i, c_i, or the robotics style q̇_i, S_i, C_i.
        #[arg(long, value_enum, default_value_t = NotationArg::Paper)]
        notation: NotationArg,
        /// With --format latex: a complete document (title, DH table, every ω_ii, legend).
        #[arg(long)]
        standalone: bool,
        /// With --standalone: a TikZ figure of the frames at q = 0 after the DH table (as
        /// `dhomega draw FILE --format tikz` draws it; the document then needs tikz).
        #[arg(long, requires = "standalone")]
        figure: bool,
        /// Print every component fully expanded: no angle sums such as s₂₃ = sin(θ₂ + θ₃).
        #[arg(long)]
        no_compact: bool,
        /// Print every term on its own: no gathered sums such as −(Θ̇₂ + Θ̇₃) s₄ (ASCII and
        /// JSON never gather).
        #[arg(long)]
        no_collect: bool,
        /// The closed form (every component fully expanded), the nested form (the recursion
        /// as named intermediate quantities, linear in the number of links), or the steps.
        #[arg(long, value_enum, default_value_t = Form::Closed)]
        form: Form,
        /// Stop when a closed form would print more than this many bytes (estimated first).
        #[arg(long, value_name = "N", default_value_t = command::DEFAULT_MAX_BYTES)]
        max_bytes: u64,
        /// Report the derivation's time and monomial count on standard error.
        #[arg(long)]
        stats: bool,
        /// Print the rotational kinetic energy T_rot = ½ Σ ω_iiᵀ I_i ω_ii as the mass matrix
        /// entries M_jk (inertia from [link.inertia], symbolic where the file gives none);
        /// --dynamics gives the whole model, masses and gravity included.
        #[arg(long)]
        energy: bool,
        /// Print the angular accelerations ε_ii = dω_ii/dt, with joint accelerations Θ̈_j as atoms.
        #[arg(long)]
        acceleration: bool,
        /// Print the angular Jacobians: the 3×n matrix J_i with ω_ii = J_i Θ̇ (or ω_i with --frame base).
        #[arg(long)]
        jacobian: bool,
        /// Print the positions: A_i (rotation block and translation), T_0,i's rotation, the
        /// origins p_i and the centres of mass p̄_i in the base frame.
        #[arg(long)]
        position: bool,
        /// Print the linear velocities of every frame origin (v_ii) and centre of mass (v̄_ii),
        /// in the link frames by the recursion of dependence (20), or with --frame base.
        #[arg(long)]
        velocity: bool,
        /// Print the equations of motion by Lagrange's equations: the mass matrix M, the
        /// Coriolis matrix C (Christoffel symbols), the gravity vector G and τ = M q̈ + C q̇ + G
        /// by reference to them; T, V and τ expanded with --parts (masses, centres of mass and
        /// inertias from the file, symbolic where it gives none).
        /// A joint's drive train (rotor_inertia, viscous, coulomb, or [link.motor]'s Robotics
        /// Toolbox Jm, G, B, Tc) adds Ia to M's diagonal and F(q̇) = Fv q̇ + Fs sgn(q̇) to τ.
        #[arg(long)]
        dynamics: bool,
        /// With --dynamics: the parts to print, from M, C, G, F, tau, T and V (or all), separated
        /// by commas [default: M,C,G,F in text, LaTeX and Markdown, what a paper prints, with
        /// τ = M q̈ + C q̇ + G + F by reference to them; all in ASCII and JSON]
        #[arg(long, value_name = "LIST", value_parser = parse_parts)]
        parts: Option<command::Parts>,
        /// LaTeX labels start eq:PREFIX: (eq:puma560:M-2-3), so that two mechanisms' equations
        /// can share a paper [default: the file's name without .toml, or a shipped
        /// mechanism's name; none for standard input]
        #[arg(long, value_name = "PREFIX", value_parser = parse_label_prefix)]
        label_prefix: Option<LabelPrefix>,
        /// Break LaTeX and Markdown lines for a page of N columns, 1 or 2: a fragment's for
        /// any one- or two-column article (32.5 or 22.9 em), a standalone document's for its
        /// own page, which --columns 2 sets in two columns [default: 1]
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u8).range(1..=2), conflicts_with = "line_width")]
        columns: Option<u8>,
        /// Break LaTeX and Markdown lines at this width: the document's \columnwidth, such as
        /// 252pt or 25.2em (pt, mm, cm and in at a 10 pt body font); a standalone document's
        /// page takes it as its text width
        #[arg(long, value_name = "WIDTH", value_parser = parse_line_width)]
        line_width: Option<Ems>,
        /// Print every coefficient rounded to N significant digits, 1 to 17 (the first line and
        /// the legend say so) [default: exact]; with --position, --velocity, --dynamics,
        /// --regressor and --base-parameters, in every format but JSON
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=17))]
        digits: Option<u32>,
        /// Print the regressor Y(q, q̇, q̈) of τ = Y π: τ is linear in each link's ten
        /// barycentric parameters π (inertia about the frame origin XX…ZZ, first moment MX, MY,
        /// MZ, mass m), whatever the file gives for them, and in each driven joint's Ia, Fv, Fs.
        #[arg(long)]
        regressor: bool,
        /// Print the base parameters: the fewest combinations β of the barycentric parameters
        /// that τ depends on (found by exact elimination on the regressor's columns; needs
        /// twists in multiples of 90°; symbolic lengths are taken in general position), and the
        /// base regressor of τ = Y_b β.
        #[arg(long)]
        base_parameters: bool,
        /// Show the recursion step by step, as the paper's Section 4 does: B_i, the row
        /// vector (ω_{i−1,i−1} + ω_{i,i−1})ᵀ, the product and the result (= --form steps).
        #[arg(long, conflicts_with = "form")]
        steps: bool,
    },
    /// Prove the routes (20), (13) and (1)+(2) equal and check ω against the full 4×4 transforms.
    ///
    /// Exit code 0 when every link agrees, 1 on any disagreement (the first is shown).
    Verify {
        /// The mechanism file (TOML), a shipped mechanism's name (see `dhomega mechanisms`), or - for standard input.
        file: String,
        /// Random configurations for the numeric check (1 to 100000), within verify's time budget: K times the products evaluated at each configuration at most 5e9, about a minute; past it verify refuses at once and names the largest K that fits.
        #[arg(short = 'k', long, value_name = "K", default_value_t = 100,
              value_parser = clap::value_parser!(u32).range(1..=100_000))]
        samples: u32,
        /// Seed of the random configurations.
        #[arg(long, default_value_t = 2001)]
        seed: u64,
        /// Stop when a route's closed form exceeds this many terms in all.
        #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_TERMS)]
        max_terms: usize,
        /// Check the equations of motion instead of ω: τ by Lagrange against Newton–Euler,
        /// Ṁ − 2C skew, and M, C q̇, G, τ against the full 4×4 transforms.
        #[arg(long, conflicts_with = "urdf")]
        dynamics: bool,
        /// FILE is a URDF: check its import (the table `dhomega import` writes) against the
        /// URDF itself: the tip's frame by the URDF's transforms, M, G, C q̇ and τ by composite
        /// rigid bodies and Newton–Euler on its frames and inertias.
        #[arg(long)]
        urdf: bool,
        /// With --urdf: the chain's first link (default: the URDF's root).
        #[arg(long, value_name = "LINK", requires = "urdf")]
        base: Option<String>,
        /// With --urdf: the chain's last link (default: the one tip below the base).
        #[arg(long, value_name = "LINK", requires = "urdf")]
        tip: Option<String>,
        /// With --urdf: the imported table's convention.
        #[arg(long, value_enum, value_name = "CONVENTION", requires = "urdf")]
        convention: Option<Convention>,
        /// Output format.
        #[arg(short, long, value_enum, default_value_t = OpsFormat::Text)]
        format: OpsFormat,
        /// The rigid bodies' model alone: leave out the file's drive train (rotor_inertia,
        /// viscous, coulomb, [link.motor]), as Pinocchio's rnea computes it.
        #[arg(long)]
        no_drive_train: bool,
        /// Write the report to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Generate a function that returns every ω_ii, in C, Python, Rust, MATLAB/Octave or JavaScript.
    ///
    /// The function takes the joint variables q (radians; a prismatic joint's entry is
    /// unused) and rates qd, adds the file's offsets itself, and takes each symbol of the
    /// file as a named parameter. Example: dhomega codegen mechanisms/puma560.toml --lang python
    Codegen {
        /// The mechanism file (TOML), a shipped mechanism's name (see `dhomega mechanisms`), or - for standard input.
        file: String,
        /// Target language.
        #[arg(short, long, value_enum)]
        lang: Lang,
        /// Evaluate the closed form, or the nested form (linear in the number of links).
        #[arg(long, value_enum, default_value_t = CodeForm::Closed)]
        form: CodeForm,
        /// Links to return: 3, 2..3, 2.. or ..3 (inclusive, 1-based).
        #[arg(long, value_name = "RANGE")]
        links: Option<String>,
        /// The rigid bodies' model alone: leave out the file's drive train (rotor_inertia,
        /// viscous, coulomb, [link.motor]), as Pinocchio's rnea computes it.
        #[arg(long)]
        no_drive_train: bool,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
        /// Stop when the closed form exceeds this many terms in all.
        #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_TERMS)]
        max_terms: usize,
        /// Stop when the code would take more than this many bytes (estimated first).
        #[arg(long, value_name = "N", default_value_t = command::DEFAULT_MAX_BYTES)]
        max_bytes: u64,
        /// Generate energy(q, qd, …), the rotational kinetic energy, instead of ω.
        #[arg(long)]
        energy: bool,
        /// Generate the equations of motion instead of ω: inverse_dynamics(q, qd, qdd, …),
        /// mass_matrix(q, …), gravity(q, …) and coriolis(q, qd, …) (and friction(qd, …) with a
        /// drive train), from the recursive
        /// Newton–Euler algorithm as straight-line code (MATLAB: static methods of a
        /// classdef `dynamics`). With symbols in the file, parameters(…) computes once what
        /// is fixed for a robot, and the functions take its result par after their arrays.
        #[arg(long, conflicts_with_all = ["energy", "form", "links"])]
        dynamics: bool,
        /// With --dynamics, only these functions, comma-separated, in this order (a long
        /// chain's inverse_dynamics grows linearly, its coriolis as the cube of the links).
        #[arg(
            long,
            value_enum,
            value_delimiter = ',',
            value_name = "LIST",
            requires = "dynamics"
        )]
        functions: Vec<DynFunction>,
    },
    /// Rewrite a table in the other DH convention (checked: base-frame ω is unchanged).
    ///
    /// Example: dhomega convert puma560 --to modified
    Convert {
        /// The mechanism file (TOML), a shipped mechanism's name, or - for standard input.
        file: String,
        /// The target convention.
        #[arg(long, value_enum)]
        to: Convention,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
        /// Stop the check (both tables' base-frame ω) past this many terms in all.
        #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_TERMS)]
        max_terms: usize,
    },
    /// Read a URDF's serial chain as a mechanism file: its standard DH table and inertial
    /// data, checked before it is printed (the tip moves as the URDF says).
    ///
    /// Example: dhomega import ur5.urdf -o ur5.toml
    Import {
        /// The URDF file, or - for standard input (expand a xacro file with xacro first).
        file: String,
        /// The chain's first link (default: the URDF's root).
        #[arg(long, value_name = "LINK")]
        base: Option<String>,
        /// The chain's last link (default: the one tip below the base).
        #[arg(long, value_name = "LINK")]
        tip: Option<String>,
        /// The table's convention: standard (Rz Tz Tx Rx) or modified (Craig's Rx Tx Rz Tz).
        #[arg(long, value_enum, default_value_t = Convention::Standard)]
        convention: Convention,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Write a mechanism as a URDF (the ROS robot description that Pinocchio, RViz and
    /// Robotics Toolbox read): a link and a joint per DH row, the file's inertial data, lengths
    /// in metres; read back and checked against the table before it is printed.
    ///
    /// Example: dhomega export puma560 -o puma560.urdf
    Export {
        /// The mechanism file (TOML), a shipped mechanism's name, or - for standard input.
        file: String,
        /// Output format.
        #[arg(short, long, value_enum, default_value_t = ExportFormatArg::Urdf)]
        format: ExportFormatArg,
        /// The rigid bodies' model alone: leave out the file's drive train (rotor_inertia,
        /// viscous, coulomb, [link.motor]), as Pinocchio's rnea computes it.
        #[arg(long)]
        no_drive_train: bool,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// List the shipped mechanisms; a name works wherever a FILE does (a path wins).
    ///
    /// Example: dhomega derive puma560
    Mechanisms {
        /// Output format.
        #[arg(short, long, value_enum, default_value_t = OpsFormat::Text)]
        format: OpsFormat,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Print a shipped mechanism's file, comments and sources included: a template to edit.
    ///
    /// Example: dhomega show puma560 > my-arm.toml
    Show {
        /// The shipped mechanism's name (see `dhomega mechanisms`).
        name: String,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Print a completion script for a shell.
    ///
    /// Example: dhomega completions bash > ~/.local/share/bash-completion/completions/dhomega
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Print the manual page (roff), generated from this help: dhomega(1), or a command's
    /// own page, dhomega-COMMAND(1), which dhomega(1) names.
    ///
    /// Example: dhomega man > dhomega.1 && dhomega man derive > dhomega-derive.1 && man ./dhomega-derive.1
    Man {
        /// A command whose page to print (derive, codegen, …) [default: dhomega(1)].
        #[arg(value_name = "COMMAND", value_parser = parse_command_name)]
        command: Option<String>,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Print the mechanism file of a benchmark chain, so anyone can rerun the workload.
    ///
    /// Example: dhomega chain 25 > chain25.toml && dhomega derive chain25.toml --no-compact --stats
    Chain {
        /// Number of links.
        n: usize,
        /// Twists in whole degrees, cycled along the chain.
        #[arg(long, value_name = "LIST", allow_hyphen_values = true, default_value = None)]
        twists: Option<String>,
        /// Every twist symbolic (alpha1, alpha2, …) instead.
        #[arg(long)]
        symbolic: bool,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Operation counts: the paper's Tables 1 and 2, counts measured in dhomega's own
    /// implementation of each route, and the nested form's counts of FILE.
    Ops {
        /// A mechanism file whose nested form to count (optional).
        file: Option<String>,
        /// Rows of Tables 1 and the measured counts, as derive's --links: 3, 2..5, 2.. or ..8
        /// (inclusive, 1-based, at most 100) [default: 1..10].
        #[arg(long, value_name = "RANGE")]
        links: Option<String>,
        /// Output format.
        #[arg(short, long, value_enum, default_value_t = OpsFormat::Text)]
        format: OpsFormat,
        /// Count the generated equations of motion of FILE instead (inverse_dynamics link by
        /// link beside the general Newton–Euler algorithm on dense data; gravity,
        /// mass_matrix, coriolis in all).
        #[arg(long, requires = "file", conflicts_with = "links")]
        dynamics: bool,
        /// Stop when the generated program exceeds this many products (with --dynamics).
        #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_TERMS, requires = "dynamics")]
        max_terms: usize,
        /// The rigid bodies' model alone: leave out the file's drive train (rotor_inertia,
        /// viscous, coulomb, [link.motor]), as Pinocchio's rnea computes it.
        #[arg(long)]
        no_drive_train: bool,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Draw the mechanism's DH frames at a configuration, as SVG or TikZ.
    ///
    /// Each link is a segment between frame origins; each frame shows its x and z axes (z_i is
    /// a joint's axis), labelled, with the joints numbered. Symbolic lengths are drawn as 1 and
    /// symbolic angles as 0 unless --set gives them; the legend says which.
    ///
    /// Example: dhomega draw puma560 --q 0,pi/2,-pi/2,0,0,0 -o puma.svg
    Draw {
        /// The mechanism file (TOML), a shipped mechanism's name (see `dhomega mechanisms`), or - for standard input.
        file: String,
        /// Joint variables, one per joint, comma-separated, in the file's angle unit (offsets
        /// are added; a prismatic joint's is its displacement) [default: all 0].
        #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
        q: Option<String>,
        /// The value of a symbol of the file (an angle in the file's unit, or a length).
        #[arg(long, value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// The direction the mechanism is seen from (orthographic).
        #[arg(long, value_enum, default_value_t = ViewArg::Isometric)]
        view: ViewArg,
        /// Draw each frame's y axis too.
        #[arg(long)]
        y_axes: bool,
        /// Output format.
        #[arg(short, long, value_enum, default_value_t = DrawFormatArg::Svg)]
        format: DrawFormatArg,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Write the teaching page: one self-contained HTML file that works offline.
    ///
    /// It holds the DH table, a drawing of the frames with one slider per joint, every ω_ii and
    /// the steps of dependence (20) as MathML, and a panel of ω_ii's numbers at the sliders'
    /// configuration, computed by the code `codegen --lang javascript` generates.
    ///
    /// Example: dhomega page puma560 -o puma560.html
    Page {
        /// The mechanism file (TOML), a shipped mechanism's name (see `dhomega mechanisms`), or - for standard input.
        file: String,
        /// Links whose formulas to show: 3, 2..3, 2.. or ..3 (the drawing and the numbers show every link).
        #[arg(long, value_name = "RANGE")]
        links: Option<String>,
        /// Stop when the page would take more than this many bytes.
        #[arg(long, value_name = "N", default_value_t = dhomega::render::page::MAX_PAGE_BYTES)]
        max_bytes: u64,
        /// The rigid bodies' model alone: leave out the file's drive train (rotor_inertia,
        /// viscous, coulomb, [link.motor]), as Pinocchio's rnea computes it.
        #[arg(long)]
        no_drive_train: bool,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
    /// Evaluate every ω_ii numerically, to check a hand calculation.
    ///
    /// Example: dhomega eval mechanisms/stepniewski-2001-fig1.toml --theta 0,90,0 --rate 1,0,0
    Eval {
        /// The mechanism file (TOML), a shipped mechanism's name (see `dhomega mechanisms`), or - for standard input.
        file: String,
        /// Joint variables, one per joint, comma-separated, in the file's angle unit
        /// (offsets are added; a prismatic joint's entry is accepted and unused).
        #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
        theta: String,
        /// Joint rates, one per joint, comma-separated.
        #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
        rate: String,
        /// The value of a symbol of the file (an angle in the file's unit, or a length).
        #[arg(long, value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Print τ, G, C q̇ and M at the configuration instead of ω (a prismatic joint's
        /// --theta entry is then its displacement; every symbol and generated parameter such
        /// as m3 or g needs a --set).
        #[arg(long, requires = "accel")]
        dynamics: bool,
        /// Joint accelerations, one per joint, comma-separated (with --dynamics).
        #[arg(
            long,
            value_name = "LIST",
            allow_hyphen_values = true,
            requires = "dynamics"
        )]
        accel: Option<String>,
        /// Output format.
        #[arg(short, long, value_enum, default_value_t = EvalFormatArg::Text)]
        format: EvalFormatArg,
        /// The rigid bodies' model alone: leave out the file's drive train (rotor_inertia,
        /// viscous, coulomb, [link.motor]), as Pinocchio's rnea computes it.
        #[arg(long)]
        no_drive_train: bool,
        /// Write to FILE instead of standard output (atomically).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
}

/// A function of `codegen --dynamics`.
#[derive(Clone, Copy, ValueEnum)]
enum DynFunction {
    /// tau(q, qd, qdd)
    #[value(name = "inverse_dynamics")]
    InverseDynamics,
    /// M(q)
    #[value(name = "mass_matrix")]
    MassMatrix,
    /// G(q)
    Gravity,
    /// C(q, qd), the Christoffel matrix
    Coriolis,
    /// C(q, qd) qd, one run of the recursion
    #[value(name = "velocity_terms")]
    VelocityTerms,
}

impl DynFunction {
    fn function(self) -> dhomega::derive::rnea::Function {
        use dhomega::derive::rnea::Function;
        match self {
            DynFunction::InverseDynamics => Function::InverseDynamics,
            DynFunction::MassMatrix => Function::MassMatrix,
            DynFunction::Gravity => Function::Gravity,
            DynFunction::Coriolis => Function::Coriolis,
            DynFunction::VelocityTerms => Function::VelocityTerms,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum ViewArg {
    /// From (1, 1, 1): z₀ up, x₀ to the lower left, y₀ to the lower right
    Isometric,
    /// From −y₀: x₀ to the right, z₀ up
    Front,
    /// From +x₀: y₀ to the right, z₀ up
    Side,
    /// From +z₀: x₀ to the right, y₀ up
    Top,
}

#[derive(Clone, Copy, ValueEnum)]
enum DrawFormatArg {
    /// A standalone SVG file with a title and a legend
    Svg,
    /// A tikzpicture for \input into a LaTeX document (needs the tikz package only)
    Tikz,
}

#[derive(Clone, Copy, ValueEnum)]
enum EvalFormatArg {
    /// The paper's notation: ω₁₁ = [0, −1, 0]
    Text,
    /// Plain ASCII with ASCII minus signs: omega_1 = [0, -1, 0], M = [[…], …]
    Ascii,
    /// Numbers that read back to the same f64
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum ExportFormatArg {
    /// URDF, the ROS robot description (XML)
    Urdf,
}

#[derive(Clone, Copy, ValueEnum)]
enum OpsFormat {
    Text,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum NotationArg {
    /// Θ̇_i, s_i, c_i, as in the paper
    Paper,
    /// q̇_i, S_i, C_i, the common robotics style
    Q,
}

/// The mechanism as loaded, or with `--no-drive-train` its rigid bodies alone.
fn drive_train(
    mech: dhomega::mechanism::Mechanism,
    leave_out: bool,
) -> dhomega::mechanism::Mechanism {
    if leave_out {
        mech.without_drive_train()
    } else {
        mech
    }
}

fn run(cli: Cli) -> Result<ExitCode, Error> {
    match cli.command {
        Command::Derive {
            file,
            no_drive_train,
            format,
            links,
            width,
            output,
            max_terms,
            method,
            frame,
            steps,
            notation,
            standalone,
            figure,
            no_compact,
            no_collect,
            form,
            max_bytes,
            stats,
            jacobian,
            acceleration,
            energy,
            position,
            velocity,
            dynamics,
            parts,
            label_prefix,
            columns,
            line_width,
            digits,
            regressor,
            base_parameters,
        } => {
            let quantity = if acceleration {
                Quantity::AngularAcceleration
            } else if jacobian {
                Quantity::Jacobian
            } else if energy {
                Quantity::MassMatrix
            } else if position {
                Quantity::Position
            } else if velocity {
                Quantity::Velocity
            } else if dynamics {
                Quantity::Dynamics
            } else if regressor {
                Quantity::Regressor
            } else if base_parameters {
                Quantity::BaseParameters
            } else {
                Quantity::AngularVelocity
            };
            let options = DeriveOptions {
                quantity,
                form: if steps { Form::Steps } else { form },
                format,
                links,
                max_terms,
                method,
                frame,
                style: Style {
                    letters: match notation {
                        NotationArg::Paper => Letters::Paper,
                        NotationArg::Q => Letters::Robotics,
                    },
                    document: match (standalone, figure) {
                        (true, true) => Document::StandaloneWithFigure,
                        (true, false) => Document::Standalone,
                        (false, _) => Document::Equations,
                    },
                    collect: if no_collect {
                        Collect::Off
                    } else {
                        Collect::Rates
                    },
                    folding: if no_compact {
                        Folding::Expanded
                    } else {
                        Folding::Compact
                    },
                    wrap: Wrap::columns(width.unwrap_or_else(|| text_width(output.is_some()))),
                    labels: label_prefix.or_else(|| default_label_prefix(&file)),
                    digits,
                    columns: match (columns, line_width) {
                        (_, Some(w)) => Columns::Width(w),
                        (Some(2), None) => Columns::Two,
                        _ => Columns::One,
                    },
                },
                max_bytes,
                parts: parts.unwrap_or_default(),
            };
            options.check().map_err(Error::Conflict)?;
            let mech = drive_train(command::load_mechanism(&file)?, no_drive_train);
            let derived = command::derive_output(&mech, &options)?;
            if stats {
                warn(&derived.stats().line());
            }
            output::emit(output.as_deref(), Some(&file), |w| derived.write_to(w))?;
        }
        Command::Codegen {
            file,
            no_drive_train,
            lang,
            form,
            links,
            output,
            max_terms,
            max_bytes,
            energy,
            dynamics,
            functions,
        } => {
            let options = CodegenOptions {
                functions: functions.iter().map(|f| f.function()).collect(),
                lang,
                quantity: if dynamics {
                    CodegenQuantity::Dynamics
                } else if energy {
                    CodegenQuantity::Energy
                } else {
                    CodegenQuantity::AngularVelocity
                },
                form,
                links,
                max_terms,
                max_bytes,
            };
            options.check().map_err(Error::Conflict)?;
            let mech = drive_train(command::load_mechanism(&file)?, no_drive_train);
            let text = command::codegen(&mech, &options)?;
            output::emit_text(output.as_deref(), Some(&file), &text)?;
        }
        Command::Convert {
            file,
            to,
            output,
            max_terms,
        } => {
            let mech = command::load_mechanism(&file)?;
            let converted = command::convert(&mech, to, max_terms)?;
            output::emit_text(output.as_deref(), Some(&file), &converted.toml)?;
            if let Some(note) = converted.rename_note() {
                warn(&format!("{note}\n"));
            }
        }
        Command::Export {
            file,
            no_drive_train,
            format,
            output,
        } => {
            let (mech, source) = command::load_mechanism_and_source(&file)?;
            let mech = drive_train(mech, no_drive_train);
            let shown = command::shown(&file);
            let ExportFormatArg::Urdf = format;
            let text = command::export_from(&mech, shown, &source, command::ExportFormat::Urdf)?;
            output::emit_text(output.as_deref(), Some(&file), &text)?;
        }
        Command::Import {
            file,
            base,
            tip,
            convention,
            output,
        } => {
            let source = command::read_input(&file)?;
            let shown = command::shown(&file);
            let options = command::ImportOptions {
                base,
                tip,
                convention,
            };
            let text = command::import(shown, &source, &options)?;
            output::emit_text(output.as_deref(), Some(&file), &text)?;
        }
        Command::Mechanisms { format, output } => {
            let text = command::list_mechanisms(matches!(format, OpsFormat::Json))?;
            output::emit_text(output.as_deref(), None, &text)?
        }
        Command::Show { name, output } => {
            let text = command::show(&name)?;
            output::emit_text(output.as_deref(), None, &text)?
        }
        Command::Completions { shell, output } => {
            let mut out = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "dhomega", &mut out);
            output::emit_text(output.as_deref(), None, &String::from_utf8_lossy(&out))?
        }
        Command::Man { command, output } => {
            let mut out = Vec::new();
            let page = match &command {
                None => Cli::command(),
                // The names come from the same definitions (`command_names`).
                Some(name) => Cli::command()
                    .find_subcommand(name)
                    .cloned()
                    .ok_or(Error::Internal(
                        "man: a command the parser accepted is missing",
                    ))?
                    .display_name(format!("dhomega-{name}"))
                    .bin_name(format!("dhomega {name}"))
                    .version(env!("CARGO_PKG_VERSION")),
            };
            clap_mangen::Man::new(page)
                .render(&mut out)
                .map_err(|error| Error::Write {
                    path: "standard output".into(),
                    error,
                })?;
            output::emit_text(output.as_deref(), None, &String::from_utf8_lossy(&out))?
        }
        Command::Chain {
            n,
            twists,
            symbolic,
            output,
        } => output::emit_text(
            output.as_deref(),
            None,
            &command::chain(n, twists.as_deref(), symbolic)?,
        )?,
        Command::Ops {
            file,
            no_drive_train,
            links,
            format,
            dynamics,
            max_terms,
            output,
        } => {
            let mech = file
                .as_deref()
                .map(command::load_mechanism)
                .transpose()?
                .map(|m| drive_train(m, no_drive_train));
            let json = matches!(format, OpsFormat::Json);
            let text = match (&mech, dynamics) {
                (Some(m), true) => command::ops_dynamics(m, max_terms, json)?,
                _ => command::ops(mech.as_ref(), links.as_deref(), json)?,
            };
            output::emit_text(output.as_deref(), file.as_deref(), &text)?;
        }
        Command::Draw {
            file,
            q,
            set,
            view,
            y_axes,
            format,
            output,
        } => {
            let mech = command::load_mechanism(&file)?;
            let text = command::draw(
                &mech,
                &DrawOptions {
                    q,
                    set,
                    view: match view {
                        ViewArg::Isometric => View::Isometric,
                        ViewArg::Front => View::Front,
                        ViewArg::Side => View::Side,
                        ViewArg::Top => View::Top,
                    },
                    axes: if y_axes { Axes::XYZ } else { Axes::XZ },
                    format: match format {
                        DrawFormatArg::Svg => DrawFormat::Svg,
                        DrawFormatArg::Tikz => DrawFormat::Tikz,
                    },
                },
            )?;
            output::emit_text(output.as_deref(), Some(&file), &text)?;
        }
        Command::Page {
            file,
            no_drive_train,
            links,
            max_bytes,
            output,
        } => {
            let mech = drive_train(command::load_mechanism(&file)?, no_drive_train);
            let text = command::page(&mech, links.as_deref(), max_bytes)?;
            output::emit_text(output.as_deref(), Some(&file), &text)?;
        }
        Command::Eval {
            file,
            no_drive_train,
            theta,
            rate,
            set,
            dynamics: _,
            accel,
            format,
            output,
        } => {
            let mech = drive_train(command::load_mechanism(&file)?, no_drive_train);
            let text = command::eval(
                &mech,
                &EvalOptions {
                    theta,
                    rate,
                    set,
                    accel,
                    format: match format {
                        EvalFormatArg::Text => EvalFormat::Text,
                        EvalFormatArg::Ascii => EvalFormat::Ascii,
                        EvalFormatArg::Json => EvalFormat::Json,
                    },
                },
            )?;
            output::emit_text(output.as_deref(), Some(&file), &text)?;
        }
        Command::Verify {
            file,
            no_drive_train,
            samples,
            seed,
            max_terms,
            dynamics,
            urdf,
            base,
            tip,
            convention,
            format,
            output,
        } => {
            let json = matches!(format, OpsFormat::Json);
            let (text, passed) = if urdf {
                let source = command::read_input(&file)?;
                let shown = command::shown(&file);
                command::verify_import(
                    shown,
                    &source,
                    &command::ImportOptions {
                        base,
                        tip,
                        convention: convention.unwrap_or_default(),
                    },
                    samples as usize,
                    seed,
                    json,
                )?
            } else {
                let mech = drive_train(command::load_mechanism(&file)?, no_drive_train);
                let options = VerifyOptions {
                    samples: samples as usize,
                    seed,
                    max_terms,
                    ..VerifyOptions::default()
                };
                if dynamics {
                    command::verify_dynamics(&mech, options, json)?
                } else {
                    command::verify(&mech, options, json)?
                }
            };
            output::emit_text(output.as_deref(), Some(&file), &text)?;
            if !passed {
                return Ok(ExitCode::from(1));
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Large closed forms allocate and free many big buffers. glibc serves each one above its
/// mmap threshold (128 KiB) with a fresh mmap and returns it with munmap, so freed memory is
/// paid for again in page faults. Keeping big blocks in the heap lets freed ones be reused.
/// That was a third of the derivation time with flat polynomials. Front-coded ones allocate
/// far less: it saves a few percent on a first derivation, and half of a repeated one.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn tune_allocator() {
    // SAFETY: mallopt only changes glibc's allocation thresholds; it is called before any
    // other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 30);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
        libc::mallopt(libc::M_TOP_PAD, 64 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn tune_allocator() {}

/// What each helper thread does first: leave the core of the thread that starts the helpers
/// (the calling one), for the other cores this process may use. A new thread is queued on its parent's core, and an
/// idle core of a virtual machine can take milliseconds to come back; without this a helper
/// may share the main thread's core for a whole run (measured: one run in three on two
/// cores), and the derivation is no faster than on one.
#[cfg(target_os = "linux")]
fn helper_start() -> Option<dhomega::par::Init> {
    // SAFETY: sched_getcpu reads no memory of ours.
    let home = usize::try_from(unsafe { libc::sched_getcpu() }).ok()?;
    Some(Box::new(move || {
        // SAFETY: the cpu_set_t lives on this stack frame for both calls, and CPU_ISSET and
        // CPU_CLR are given a core below CPU_SETSIZE.
        unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            let size = size_of::<libc::cpu_set_t>();
            if home >= libc::CPU_SETSIZE as usize
                || libc::sched_getaffinity(0, size, &mut set) != 0
                || !libc::CPU_ISSET(home, &set)
            {
                return;
            }
            libc::CPU_CLR(home, &mut set);
            if libc::CPU_COUNT(&set) > 0 {
                libc::sched_setaffinity(0, size, &set);
            }
        }
    }))
}

#[cfg(not(target_os = "linux"))]
fn helper_start() -> Option<dhomega::par::Init> {
    None
}

/// `DHOMEGA_THREADS`: how many threads a derivation and its printing use (the output is the
/// same bytes whatever the number); unset, as many as the cores this process may use.
fn threads() -> Result<(), Error> {
    let Some(value) = std::env::var_os("DHOMEGA_THREADS") else {
        return Ok(());
    };
    let text = value.to_string_lossy();
    match text.trim().parse::<std::num::NonZeroUsize>() {
        Ok(n) if n.get() <= dhomega::par::MAX_THREADS => {
            dhomega::par::set_threads(n);
            Ok(())
        }
        _ => Err(Error::Threads(text.into_owned())),
    }
}

/// A command `dhomega man COMMAND` prints a page of: one of dhomega's own.
fn parse_command_name(text: &str) -> Result<String, String> {
    let cli = Cli::command();
    let names: Vec<&str> = cli
        .get_subcommands()
        .map(|c| c.get_name())
        .filter(|n| *n != "help")
        .collect();
    if names.contains(&text) {
        Ok(text.to_owned())
    } else {
        Err(format!("expected one of {}", names.join(", ")))
    }
}

/// `--line-width`: a length with its unit.
fn parse_line_width(text: &str) -> Result<Ems, String> {
    Ems::parse(text).map_err(|e| e.to_string())
}

/// `--label-prefix`: letters, digits, `.`, `_` or `-`.
fn parse_label_prefix(text: &str) -> Result<LabelPrefix, String> {
    LabelPrefix::new(text).map_err(|e| e.to_string())
}

/// The labels' prefix without `--label-prefix`: the file's stem (`puma560` for
/// `mechanisms/puma560.toml` or the shipped `puma560`); none for standard input.
fn default_label_prefix(file: &str) -> Option<LabelPrefix> {
    if file == "-" {
        return None;
    }
    let stem = std::path::Path::new(file).file_stem()?.to_str()?;
    LabelPrefix::from_stem(stem)
}

/// `--parts`: a comma-separated list of the equations of motion's parts.
fn parse_parts(text: &str) -> Result<command::Parts, String> {
    command::Parts::parse(text).map_err(|e| e.to_string())
}

/// `--width`: 0 (never wrap) or a width a formula line can use, 20 to 65535 columns.
fn parse_width(text: &str) -> Result<u16, String> {
    match text.trim().parse::<u16>() {
        Ok(n) if n == 0 || n >= 20 => Ok(n),
        _ => Err("expected 0 (never wrap) or a number of columns from 20 to 65535".to_owned()),
    }
}

/// The width text wraps at without --width: the terminal's, when standard output is one and
/// `-o` does not send the text elsewhere; else 100 columns.
fn text_width(to_file: bool) -> u16 {
    use std::io::IsTerminal;
    const NOT_A_TERMINAL: u16 = 100;
    if to_file || !std::io::stdout().is_terminal() {
        return NOT_A_TERMINAL;
    }
    let from_env = std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.parse::<u16>().ok());
    from_env
        .or_else(terminal_columns)
        .filter(|&c| c >= 20)
        .unwrap_or(NOT_A_TERMINAL)
}

#[cfg(unix)]
fn terminal_columns() -> Option<u16> {
    // SAFETY: TIOCGWINSZ fills a winsize, which lives on this stack frame for the call.
    let mut size: libc::winsize = unsafe { std::mem::zeroed() };
    let ok = unsafe { libc::ioctl(libc::STDOUT_FILENO, libc::TIOCGWINSZ, &mut size) } == 0;
    (ok && size.ws_col > 0).then_some(size.ws_col)
}

#[cfg(not(unix))]
fn terminal_columns() -> Option<u16> {
    None
}

/// The system allocator, with one change: an allocation that fails ends the process with a
/// message and exit 1 (the run needed more memory than the machine gives it, typically after
/// `--max-terms` or `--max-bytes` was raised far past its default) instead of the abort
/// (exit 134) Rust's default handler gives. A pending `-o` temporary file is removed first.
#[cfg(unix)]
struct OutOfMemoryExits;

// SAFETY: every call is forwarded to `System` unchanged; only a null result is acted on, and
// then the process ends without returning.
#[cfg(unix)]
unsafe impl std::alloc::GlobalAlloc for OutOfMemoryExits {
    #[inline]
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        // SAFETY: the caller's contract is System's.
        let p = unsafe { std::alloc::System.alloc(layout) };
        if p.is_null() {
            out_of_memory(layout.size());
        }
        p
    }

    #[inline]
    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        // SAFETY: as for alloc.
        let p = unsafe { std::alloc::System.alloc_zeroed(layout) };
        if p.is_null() {
            out_of_memory(layout.size());
        }
        p
    }

    #[inline]
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        // SAFETY: `ptr` came from this allocator, that is from System, with `layout`.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }

    #[inline]
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, size: usize) -> *mut u8 {
        // SAFETY: as for dealloc.
        let p = unsafe { std::alloc::System.realloc(ptr, layout, size) };
        if p.is_null() {
            out_of_memory(size);
        }
        p
    }
}

#[cfg(unix)]
#[global_allocator]
static ALLOCATOR: OutOfMemoryExits = OutOfMemoryExits;

/// Ends the process after an allocation of `size` bytes failed. It allocates nothing itself:
/// the message is formatted into a buffer on the stack and written with one `write`.
#[cfg(unix)]
#[cold]
fn out_of_memory(size: usize) -> ! {
    use std::fmt::Write as _;
    use std::sync::atomic::{AtomicBool, Ordering};
    static ENDING: AtomicBool = AtomicBool::new(false);
    struct Buffer {
        bytes: [u8; 400],
        len: usize,
    }
    impl std::fmt::Write for Buffer {
        fn write_str(&mut self, s: &str) -> std::fmt::Result {
            let end = (self.len + s.len()).min(self.bytes.len());
            self.bytes[self.len..end].copy_from_slice(&s.as_bytes()[..end - self.len]);
            self.len = end;
            Ok(())
        }
    }
    if !ENDING.swap(true, Ordering::SeqCst) {
        output::remove_pending_now();
        let mut message = Buffer {
            bytes: [0; 400],
            len: 0,
        };
        let _ = write!(
            message,
            "error: out of memory: an allocation of {size} bytes ({:.1} GiB) failed; this job needs more memory than the machine gives it\n  = help: lower --max-terms or --max-bytes (at their defaults every command fits in 2 GiB), or print fewer links (--links)\n",
            size as f64 / (1u64 << 30) as f64
        );
        // SAFETY: the buffer lives on this stack frame for the call.
        unsafe {
            libc::write(
                libc::STDERR_FILENO,
                message.bytes.as_ptr().cast(),
                message.len,
            );
        }
    }
    // SAFETY: _exit ends the process at once, running nothing that could allocate.
    unsafe { libc::_exit(1) }
}

/// Whether the process started with its standard output closed (`dhomega … >&-`). Rust's
/// runtime puts /dev/null on a closed standard descriptor before `main`, which would swallow
/// the result with exit 0; this runs earlier, as the loader runs the `.init_array`, and sees
/// the descriptor as the shell left it.
#[cfg(target_os = "linux")]
static STDOUT_CLOSED_AT_START: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".init_array")]
static RECORD_CLOSED_STDOUT: extern "C" fn() = {
    extern "C" fn record() {
        // SAFETY: F_GETFD reads the descriptor's flags and touches no memory of ours.
        if unsafe { libc::fcntl(libc::STDOUT_FILENO, libc::F_GETFD) } == -1 {
            STDOUT_CLOSED_AT_START.store(true, std::sync::atomic::Ordering::SeqCst);
        }
    }
    record
};

/// Tells the output module that standard output was closed at the start, so that writing
/// the result there fails with exit 1 instead of vanishing.
fn note_closed_stdout() {
    #[cfg(target_os = "linux")]
    if STDOUT_CLOSED_AT_START.load(std::sync::atomic::Ordering::SeqCst) {
        output::standard_output_was_closed();
    }
}

/// Writes `text` to standard error as a terminal shows it safely ([`dhomega::escape::terminal`]).
/// A standard error that cannot be written (`2>/dev/full`, closed) loses the message, never
/// the exit code: nothing here panics.
fn warn(text: &str) {
    use std::io::Write;
    let _ = std::io::stderr()
        .lock()
        .write_all(dhomega::escape::terminal(text).as_bytes());
}

fn main() -> ExitCode {
    tune_allocator();
    note_closed_stdout();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(e),
    };
    dhomega::par::on_helper_start(helper_start);
    match threads().and_then(|()| run(cli)) {
        Ok(code) => code,
        Err(e) => {
            warn(&e.render());
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// What clap's own `exit` does, without its panics and raw echoes: `--help` and `--version`
/// go to standard output (exit 0, or 1 with a message when it cannot be written); a usage
/// error goes to standard error, escaped, with exit 2.
fn clap_exit(e: clap::Error) -> ExitCode {
    use std::io::Write;
    let text = e.render().ansi().to_string();
    if e.use_stderr() {
        warn(&text);
        return ExitCode::from(2);
    }
    let written = output::stdout_open().and_then(|()| {
        let mut out = std::io::stdout().lock();
        out.write_all(text.as_bytes()).and_then(|()| out.flush())
    });
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(error) => {
            let e = Error::Write {
                path: "standard output".into(),
                error,
            };
            warn(&e.render());
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
