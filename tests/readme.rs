//! README's examples, run (issue 14, item 8): every `dhomega` command of a ```sh block runs
//! and succeeds, and wherever README shows what a command prints (a ```text block that starts
//! with `$ dhomega …`, `# ` lines under a command, the text block right after a one-command sh
//! block, an `error:` block quoting `arm.toml`, a Python excerpt headed by its command) the
//! real binary prints exactly that.

mod common;

use std::path::Path;
use std::process::{Command, Output};

/// A fenced block: its first line's number (1-based), its language and its lines.
struct Block {
    line: usize,
    lang: String,
    body: Vec<String>,
}

fn blocks(readme: &str) -> Vec<Block> {
    let lines: Vec<&str> = readme.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let trimmed = lines[i].trim_start();
        if let Some(lang) = trimmed.strip_prefix("```")
            && !lang.is_empty()
        {
            let indent = lines[i].len() - trimmed.len();
            let start = i + 1;
            let mut body = Vec::new();
            i += 1;
            while i < lines.len() && lines[i].trim() != "```" {
                body.push(lines[i].get(indent..).unwrap_or("").to_owned());
                i += 1;
            }
            out.push(Block {
                line: start,
                lang: lang.to_owned(),
                body,
            });
        }
        i += 1;
    }
    out
}

/// The dhomega arguments of a README command line, or `None` for a line that is not one to
/// run: another program, or a synopsis with placeholders (`FILE`, `[--format …]`).
fn arguments(line: &str) -> Option<Vec<String>> {
    let command = line.split(" #").next()?.split("&&").next()?.trim();
    let rest = command
        .strip_prefix("cargo run --release -- ")
        .or_else(|| command.strip_prefix("dhomega "))?;
    let placeholder = ["FILE", "[", "|", "…", "LIST"]
        .iter()
        .any(|p| rest.contains(p));
    if placeholder {
        return None;
    }
    Some(rest.split_whitespace().map(str::to_owned).collect())
}

/// Runs dhomega in `dir`, where `mechanisms/` is the repository's.
fn run(dir: &Path, args: &[String]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn every_readme_example_runs_and_prints_what_readme_shows() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(
        common::root().join("mechanisms"),
        dir.path().join("mechanisms"),
    )
    .unwrap();
    // README's URDF examples read the test fixtures.
    std::fs::create_dir(dir.path().join("tests")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(
        common::root().join("tests/urdf"),
        dir.path().join("tests/urdf"),
    )
    .unwrap();
    let all = blocks(&readme);
    let (mut commands, mut outputs) = (0, 0);
    for (k, block) in all.iter().enumerate() {
        let at = format!("README.md:{}", block.line);
        match block.lang.as_str() {
            "sh" => {
                let runnable: Vec<(usize, Vec<String>)> = block
                    .body
                    .iter()
                    .enumerate()
                    .filter_map(|(n, l)| arguments(l).map(|a| (n, a)))
                    .collect();
                for (n, args) in &runnable {
                    let out = run(dir.path(), args);
                    commands += 1;
                    assert_eq!(
                        out.status.code(),
                        Some(0),
                        "{at}: dhomega {args:?} failed: {}",
                        text(&out.stderr)
                    );
                    // `# ` lines right under the command: what it prints.
                    let shown: Vec<&str> = block.body[n + 1..]
                        .iter()
                        .take_while(|l| l.starts_with("# "))
                        .map(|l| &l[2..])
                        .collect();
                    if !shown.is_empty() {
                        outputs += 1;
                        assert_eq!(text(&out.stdout).trim_end(), shown.join("\n"), "{at}");
                    }
                }
                // One command, then a text block: its whole output.
                if let ([(_, args)], Some(next)) = (runnable.as_slice(), all.get(k + 1))
                    && next.lang == "text"
                    && next.line == block.line + block.body.len() + 3
                    && !next.body.first().is_some_and(|l| l.starts_with("$ "))
                {
                    outputs += 1;
                    let out = run(dir.path(), args);
                    assert_eq!(
                        text(&out.stdout).trim_end(),
                        next.body.join("\n").trim_end(),
                        "README.md:{}: the output of dhomega {args:?}",
                        next.line
                    );
                }
            }
            "text" => {
                let Some(first) = block.body.first() else {
                    continue;
                };
                if let Some(args) = first.strip_prefix("$ ").and_then(arguments) {
                    outputs += 1;
                    let out = run(dir.path(), &args);
                    assert_eq!(out.status.code(), Some(0), "{at}");
                    assert_eq!(
                        text(&out.stdout).trim_end(),
                        block.body[1..].join("\n").trim_end(),
                        "{at}: the output of dhomega {args:?}"
                    );
                } else if first.starts_with("error: ") {
                    // An error quoting `arm.toml`: rebuild the file around the quoted line.
                    let Some(location) = block
                        .body
                        .iter()
                        .find_map(|l| l.trim().strip_prefix("--> arm.toml:"))
                    else {
                        continue;
                    };
                    let line: usize = location.split(':').next().unwrap().parse().unwrap();
                    let quoted = block
                        .body
                        .iter()
                        .find_map(|l| l.trim_start().strip_prefix(&format!("{line} | ")))
                        .unwrap_or_else(|| panic!("{at}: the error quotes line {line}"));
                    let mut file: Vec<String> = vec![String::new(); line];
                    file[0] = "[[link]]".to_owned();
                    file[line - 1] = quoted.to_owned();
                    std::fs::write(dir.path().join("arm.toml"), file.join("\n") + "\n").unwrap();
                    let out = run(dir.path(), &["derive".to_owned(), "arm.toml".to_owned()]);
                    outputs += 1;
                    assert_eq!(out.status.code(), Some(2), "{at}");
                    assert!(out.stdout.is_empty(), "{at}");
                    assert_eq!(text(&out.stderr).trim_end(), block.body.join("\n"), "{at}");
                }
            }
            "python" => {
                // `# dhomega codegen … (the body; …)`: the block is an excerpt of that output.
                let Some(args) = block
                    .body
                    .first()
                    .and_then(|l| l.strip_prefix("# "))
                    .and_then(|l| arguments(l.split(" (").next().unwrap_or(l)))
                else {
                    continue;
                };
                let out = run(dir.path(), &args);
                assert_eq!(out.status.code(), Some(0), "{at}");
                let printed = text(&out.stdout);
                let mut lines = printed.lines();
                for line in block.body.iter().filter(|l| !l.starts_with('#')) {
                    assert!(
                        lines.any(|p| p == line),
                        "{at}: `{line}` is not (in this order) in the output of dhomega {args:?}"
                    );
                }
                outputs += 1;
            }
            _ => {}
        }
    }
    assert!(commands >= 8, "only {commands} README commands ran");
    assert!(outputs >= 5, "only {outputs} README outputs were compared");
}
