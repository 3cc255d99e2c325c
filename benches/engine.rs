//! `cargo bench`: the engine on the performance workload (a chain of revolute links in
//! standard DH, twists cycling −90°, 90°, 90°, 0°, or every twist symbolic).

use dhomega::command::{self, DeriveOptions};
use dhomega::derive;
use dhomega::mechanism::{self, Mechanism};
use dhomega::render::{Format, Style};

fn main() {
    divan::main();
}

fn chain(n: usize, symbolic: bool) -> Mechanism {
    let text = command::chain_toml(
        n,
        if symbolic {
            None
        } else {
            Some(&[-90, 90, 90, 0])
        },
    );
    mechanism::load(text.as_bytes()).expect("a generated chain is valid")
}

fn monomials(omegas: &[derive::Vec3]) -> usize {
    omegas.iter().flat_map(|w| w.iter().map(|p| p.len())).sum()
}

#[divan::bench(args = [6, 10, 20, 25], sample_count = 10)]
fn closed_form_special(bencher: divan::Bencher<'_, '_>, n: usize) {
    let mech = chain(n, false);
    bencher.bench(|| monomials(&derive::omegas(&mech, n, usize::MAX).unwrap()));
}

#[divan::bench(args = [6, 8, 10, 12], sample_count = 10)]
fn closed_form_symbolic(bencher: divan::Bencher<'_, '_>, n: usize) {
    let mech = chain(n, true);
    bencher.bench(|| monomials(&derive::omegas(&mech, n, usize::MAX).unwrap()));
}

#[divan::bench(args = [10, 1_000, 100_000], sample_count = 10)]
fn nested_form(bencher: divan::Bencher<'_, '_>, n: usize) {
    let mech = chain(n, false);
    bencher.bench(|| derive::nested(&mech, n).unwrap().statements().len());
}

#[divan::bench(args = [Format::Text, Format::Json], sample_count = 10)]
fn render_n20(bencher: divan::Bencher<'_, '_>, format: Format) {
    let mech = chain(20, false);
    let options = DeriveOptions {
        format,
        style: Style {
            folding: dhomega::render::Folding::Expanded,
            ..Style::default()
        },
        ..DeriveOptions::default()
    };
    bencher.bench(|| command::derive(&mech, &options).unwrap().len());
}

/// The shipped Panda and PUMA 560, and the same with every inertial value at full double
/// precision (benches/workloads/): the equations of motion with coefficients past 128 bits;
/// the PUMA with its drive train and without (`--no-drive-train`, issue 29's 5 %).
#[divan::bench(
    args = ["franka-panda", "franka-panda-full-precision", "puma560", "puma560-no-drive-train", "puma560-full-precision"],
    sample_count = 10
)]
fn dynamics(bencher: divan::Bencher<'_, '_>, name: &str) {
    let text = match name {
        "franka-panda" => include_str!("../mechanisms/franka-panda.toml"),
        "puma560" | "puma560-no-drive-train" => include_str!("../mechanisms/puma560.toml"),
        "franka-panda-full-precision" => {
            include_str!("workloads/franka-panda-full-precision.toml")
        }
        _ => include_str!("workloads/puma560-full-precision.toml"),
    };
    let mut mech = mechanism::load(text.as_bytes()).expect("a workload file is valid");
    if name == "puma560-no-drive-train" {
        mech = mech.without_drive_train();
    }
    bencher.bench(|| {
        derive::dynamics::lagrange(&mech, derive::DEFAULT_MAX_TERMS)
            .unwrap()
            .torque
            .len()
    });
}
