//! The bad-input catalogue: every `tests/errors/*.toml` run through the real binary must
//! fail with exit code 2, print nothing on stdout, and print exactly `<name>.stderr`.

mod common;

use std::process::Command;

#[test]
fn every_malformed_file_gets_its_pinned_located_error() {
    let dir = common::root().join("tests/errors");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 30, "the catalogue shrank to {}", cases.len());
    for case in cases {
        let name = case.file_name().unwrap().to_str().unwrap().to_owned();
        let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .current_dir(&dir)
            .args(["derive", &name])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{name}: exit code");
        assert!(out.stdout.is_empty(), "{name}: stdout must stay empty");
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert!(
            stderr.starts_with("error: ") && stderr.contains(&format!("--> {name}:")),
            "{name}: expected a located error, got\n{stderr}"
        );
        common::golden(&case.with_extension("stderr"), &stderr);
        // With --output, an existing file is left exactly as it was.
        let out_path =
            std::env::temp_dir().join(format!("dhomega-errors-{}.txt", std::process::id()));
        std::fs::write(&out_path, "previous contents\n").unwrap();
        let again = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .current_dir(&dir)
            .args(["derive", &name, "-o", out_path.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(again.status.code(), Some(2), "{name} with -o");
        assert_eq!(
            std::fs::read_to_string(&out_path).unwrap(),
            "previous contents\n",
            "{name}: -o file touched"
        );
        std::fs::remove_file(&out_path).unwrap();
    }
}

/// Inputs too big to keep as files: a 1 MiB string and inline tables nested 100 000 deep.
#[test]
fn huge_strings_and_deep_nesting_are_located_errors() {
    let dir = std::env::temp_dir().join(format!("dhomega-huge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text, expected) in [
        (
            "huge-string.toml",
            format!("[[link]]\nalpha = \"{}\"\n", "x".repeat(1 << 20)),
            "error: `alpha` in [[link]] 1: a symbol name of 1048576 characters is too long, expected at most 64\n --> huge-string.toml:2:10\n",
        ),
        (
            "two-megabyte-line.toml",
            format!("[[link]]\nalpha = 0\nd = 1 {}\n", "y".repeat(2 << 20)),
            "error: invalid TOML: ",
        ),
        (
            "deep-inline-tables.toml",
            format!(
                "[[link]]\nalpha = 0\nx = {}{}\n",
                "{ a = ".repeat(100_000),
                "}".repeat(100_000)
            ),
            "error: invalid TOML: ",
        ),
    ] {
        std::fs::write(dir.join(name), &text).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .current_dir(&dir)
            .args(["derive", name])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{name}");
        assert!(out.stdout.is_empty());
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert!(
            stderr.starts_with(expected),
            "{name}:\n{}",
            &stderr[..stderr.len().min(400)]
        );
        assert!(
            stderr.contains(&format!("--> {name}:")),
            "{name}: no location"
        );
        // The source line is shown as a window around the error, never whole.
        assert!(
            stderr.len() < 2_000,
            "{name}: {} bytes of stderr",
            stderr.len()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
