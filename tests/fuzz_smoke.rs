//! A short fuzz smoke run inside `cargo test`: the fuzz targets' entry points on the kept seeds
//! (`fuzz/seeds/`) and on thousands of seeded mutations of them (truncations, byte flips,
//! insertions, splices). None may panic. The long runs use libFuzzer (see fuzz/README.md).

mod common;

use common::Rng;

fn seeds(target: &str) -> Vec<Vec<u8>> {
    let dir = common::root().join("fuzz/seeds").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|_| panic!("{} is missing", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

fn mutate(input: &[u8], other: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut out = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = out.len().max(1) as u64;
        match rng.below(5) {
            0 => out.truncate(rng.below(len) as usize),
            1 if !out.is_empty() => {
                let at = rng.below(len) as usize % out.len();
                out[at] ^= 1 << rng.below(8);
            }
            2 => {
                let at = rng.below(len + 1) as usize % (out.len() + 1);
                let bytes: &[u8] = match rng.below(6) {
                    0 => b"\"",
                    1 => b"[[link]]\n",
                    2 => b"= [",
                    3 => b"\xff",
                    4 => b"1e308",
                    _ => b"\n",
                };
                out.splice(at..at, bytes.iter().copied());
            }
            3 if !other.is_empty() => {
                let cut = rng.below(other.len() as u64) as usize;
                out.extend_from_slice(&other[cut..]);
            }
            _ => out.reverse(),
        }
    }
    out
}

fn smoke(target: &str, run: fn(&[u8]), executions: usize) {
    let seeds = seeds(target);
    assert!(!seeds.is_empty());
    let mut rng = Rng(0xF022);
    for s in &seeds {
        run(s);
    }
    for n in 0..executions {
        let a = &seeds[n % seeds.len()];
        let b = &seeds[rng.below(seeds.len() as u64) as usize];
        run(&mutate(a, b, &mut rng));
    }
}

#[test]
fn loader_survives_mutated_files() {
    smoke("load", dhomega::fuzzing::load_bytes, 20_000);
}

#[test]
fn angle_parser_survives_mutated_strings() {
    smoke("angle", dhomega::fuzzing::angle_text, 20_000);
}

#[test]
fn derivation_and_printers_survive_mutated_files() {
    smoke("derive", dhomega::fuzzing::derive_bytes, 3_000);
}

#[test]
fn every_accepted_combination_survives_mutated_files() {
    smoke("derive", dhomega::fuzzing::every_quantity, 4_000);
}

#[test]
fn generated_code_stays_well_formed_on_mutated_files() {
    smoke("derive", dhomega::fuzzing::codegen_bytes, 2_000);
}

#[test]
fn convert_survives_mutated_files_and_its_output_loads() {
    smoke("derive", dhomega::fuzzing::convert_bytes, 600);
}

#[test]
fn eval_survives_mutated_files_and_arguments() {
    smoke("eval", dhomega::fuzzing::eval_bytes, 3_000);
}

#[test]
fn the_output_writer_leaves_one_whole_file_or_nothing() {
    smoke("output", dhomega::fuzzing::output_bytes, 1_000);
}

#[test]
fn import_survives_mutated_urdfs_and_its_output_loads() {
    smoke("import", dhomega::fuzzing::import_bytes, 1_500);
}

#[test]
fn export_survives_mutated_files_and_its_urdf_reads_back() {
    smoke("derive", dhomega::fuzzing::export_bytes, 1_000);
}
