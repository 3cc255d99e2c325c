//! The derivation alone, for measuring its peak memory apart from printing:
//! `cargo build --release --example derive_only`, then
//! `/usr/bin/time -f '%e s %M KB' target/release/examples/derive_only 30 [--symbolic]`.
//! Time it with `dhomega derive --stats` instead: the binary tunes glibc's allocator, which
//! this example does not, and a repeated derivation here pays its page faults again.

use std::time::Instant;

use dhomega::{command, derive, mechanism};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(n) = args.first().and_then(|a| a.parse::<usize>().ok()) else {
        eprintln!("usage: derive_only N [--symbolic] [--repeat K]");
        std::process::exit(2);
    };
    let symbolic = args.iter().any(|a| a == "--symbolic");
    let repeat = args
        .iter()
        .position(|a| a == "--repeat")
        .and_then(|k| args.get(k + 1))
        .and_then(|k| k.parse::<usize>().ok())
        .unwrap_or(1);
    let text = command::chain_toml(
        n,
        if symbolic {
            None
        } else {
            Some(&[-90, 90, 90, 0])
        },
    );
    let mech = mechanism::load(text.as_bytes()).expect("a generated chain is valid");
    for _ in 0..repeat {
        let started = Instant::now();
        let omegas = derive::omegas(&mech, n, usize::MAX).expect("the chain derives");
        let seconds = started.elapsed().as_secs_f64();
        let monomials: usize = omegas.iter().flat_map(|w| w.iter().map(|p| p.len())).sum();
        println!("{n} links, {monomials} monomials, derived in {seconds:.6} s");
    }
}
