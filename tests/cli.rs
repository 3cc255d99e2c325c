//! The real binary: stdout, stderr and exit code pinned for the commands README shows.

mod common;

use std::io::Write;
use std::process::{Command, Output, Stdio};

use pretty_assertions::assert_eq;

fn dhomega(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .current_dir(common::root())
        .args(args)
        .output()
        .unwrap()
}

/// Runs the binary with `input` on standard input.
fn dhomega_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).unwrap()
}

const FIG1: &str = "mechanisms/stepniewski-2001-fig1.toml";

#[test]
fn derive_prints_the_papers_section4_result() {
    let out = dhomega(&["derive", FIG1]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(text(&out.stderr), "");
    assert_eq!(
        text(&out.stdout),
        "Stepniewski (2001), Fig. 1: ω_ii of link i in its own frame (standard DH, 3 links, by dependence
  (20))

ω₁₁ = [0, −Θ̇₁, 0]
ω₂₂ = [−Θ̇₁ s₂, Θ̇₂, Θ̇₁ c₂]
ω₃₃ = [−Θ̇₁ s₂ c₃ + Θ̇₂ s₃, Θ̇₁ s₂ s₃ + Θ̇₂ c₃, Θ̇₁ c₂ + Θ̇₃]

where sⱼ = sin θⱼ, cⱼ = cos θⱼ, Θ̇ⱼ = dθⱼ/dt
"
    );
    // Byte-identical on a second run.
    assert_eq!(dhomega(&["derive", FIG1]).stdout, out.stdout);
}

#[test]
fn links_selects_a_range_and_format_ascii_uses_plain_names() {
    let out = dhomega(&["derive", FIG1, "--links", "2..3", "--format", "ascii"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    assert!(!stdout.contains("omega_1 ="), "{stdout}");
    assert!(
        stdout.contains("omega_2 = [-dtheta1*sin(theta2), dtheta2, dtheta1*cos(theta2)]\n"),
        "{stdout}"
    );
    assert!(
        stdout.contains("omega_3 = [-dtheta1*sin(theta2)*cos(theta3) + dtheta2*sin(theta3), "),
        "{stdout}"
    );
}

#[test]
fn standard_input_is_read_for_a_dash() {
    let out = dhomega_stdin(
        &["derive", "-", "--format", "json"],
        b"[[link]]\nalpha = 90\n",
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["omega"][0]["components"][1]["text"], "Θ̇₁");
}

#[test]
fn a_stdin_error_names_stdin() {
    let out = dhomega_stdin(&["derive", "-"], b"[[link]]\nalpha = yes\n");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    assert!(
        text(&out.stderr).starts_with("error: invalid TOML: "),
        "{}",
        text(&out.stderr)
    );
    assert!(
        text(&out.stderr).contains("--> <stdin>:2:9"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn output_is_written_atomically_and_left_alone_on_error() {
    let dir = std::env::temp_dir().join(format!("dhomega-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let target = dir.join("omega.json");
    let target_s = target.to_str().unwrap();
    let out = dhomega(&["derive", FIG1, "--format", "json", "-o", target_s]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(out.stdout, b"");
    let written = std::fs::read_to_string(&target).unwrap();
    assert!(written.contains("\"dhomega\": \"1\""));

    // A bad file, then a bad --links: the earlier output stays byte for byte.
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[[link]]\nalpah = 1\n").unwrap();
    let out = dhomega(&["derive", bad.to_str().unwrap(), "-o", target_s]);
    assert_eq!(out.status.code(), Some(2));
    let out2 = dhomega(&["derive", FIG1, "--links", "2..9", "-o", target_s]);
    assert_eq!(out2.status.code(), Some(2));
    assert_eq!(
        text(&out2.stderr),
        "error: invalid --links: link 9 does not exist, the mechanism has links 1..3\n"
    );
    assert_eq!(std::fs::read_to_string(&target).unwrap(), written);
    // No temporary file is left beside it.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    let mut names = names;
    names.sort();
    assert_eq!(names, ["bad.toml", "omega.json"]);

    // An output path in a missing folder is an I/O error (exit 1) and writes nothing.
    let missing = dir.join("no/such/dir/out.txt");
    let out = dhomega(&["derive", FIG1, "-o", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(out.stdout, b"");
    assert!(text(&out.stderr).starts_with(&format!("error: cannot write {}: ", missing.display())));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_file_or_a_directory_is_an_io_error() {
    let out = dhomega(&["derive", "mechanisms/no-such-arm.toml"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        "error: cannot read mechanisms/no-such-arm.toml: no such file or directory\n"
    );
    let out = dhomega(&["derive", "mechanisms"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "error: cannot read mechanisms: it is a directory, expected a mechanism file\n"
    );
    // A path through a file cannot be read (as an unreadable file cannot, even for root).
    let out = dhomega(&["derive", "mechanisms/puma560.toml/arm.toml"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        "error: cannot read mechanisms/puma560.toml/arm.toml: not a directory\n"
    );
}

#[test]
fn bad_arguments_are_usage_errors() {
    let out = dhomega(&["derive", FIG1, "--format", "yaml"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    assert!(text(&out.stderr).contains("invalid value 'yaml' for '--format <FORMAT>'"));
    let out = dhomega(&["derive", FIG1, "--links", "x"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: invalid --links \"x\": expected a link number or a range such as 2..3, 2.. or ..3\n"
    );
    let out = dhomega(&["derive"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn help_names_the_command_and_formats() {
    let out = dhomega(&["--help"]);
    assert_eq!(out.status.code(), Some(0));
    let help = text(&out.stdout);
    assert!(help.contains("derive"), "{help}");
    // The one environment variable that changes what a run does (not what it prints).
    assert!(help.contains("DHOMEGA_THREADS=N"), "{help}");
    let range = format!("1 to {}", dhomega::par::MAX_THREADS);
    assert!(
        help.contains(&range),
        "the help's range is the library's: {help}"
    );
    let out = dhomega(&["derive", "--help"]);
    let help = text(&out.stdout);
    for word in [
        "--format",
        "--links",
        "--output",
        "--max-terms",
        "text",
        "ascii",
        "json",
    ] {
        assert!(help.contains(word), "derive --help lacks {word}:\n{help}");
    }
}

#[test]
fn max_terms_stops_a_closed_form_that_grows_too_large() {
    let out = dhomega(&[
        "derive",
        "mechanisms/franka-panda.toml",
        "--max-terms",
        "50",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        "error: the closed form would grow past --max-terms 50: links before 6 hold 40 terms and link 6 needs up to 32 more\n  = help: use --form nested, whose size grows only linearly with the links, or raise --max-terms\n"
    );
}

#[test]
fn verify_passes_on_every_shipped_mechanism_and_prints_k_and_the_seed() {
    for path in common::shipped() {
        let out = dhomega(&["verify", path.to_str().unwrap(), "-k", "20", "--seed", "7"]);
        let stdout = text(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{stdout}");
        assert_eq!(text(&out.stderr), "");
        assert!(
            stdout.contains("numeric:  20 random configurations (seed 7)"),
            "{stdout}"
        );
        assert!(stdout.contains("\nverdict: ok, all "), "{stdout}");
    }
    let out = dhomega(&["verify", FIG1]);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("link 3: ω₃₃ (20) = (13) = (1)+(2), base frame ok; numeric ok"),
        "{stdout}"
    );
}

#[test]
fn eval_prints_numbers_for_a_hand_calculation() {
    let out = dhomega(&["eval", FIG1, "--theta", "0,90,0", "--rate", "1,2,3"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // θ₂ = 90°: ω₂₂ = [−Θ̇₁, Θ̇₂, 0], ω₃₃ = [−Θ̇₁, Θ̇₂, Θ̇₃].
    assert_eq!(
        text(&out.stdout),
        "ω₁₁ = [0, −1, 0]\nω₂₂ = [−1, 2, 0]\nω₃₃ = [−1, 2, 3]\n"
    );
    let out = dhomega(&["eval", FIG1, "--theta", "0,pi/2", "--rate", "1,2,3"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        "error: --theta has 2 values but the mechanism has 3 joints: give one per joint, comma-separated\n"
    );
    let out = dhomega(&["eval", FIG1, "--theta", "0,0,0", "--rate", "1,x,3"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: --rate value 2 \"x\" is not a finite number of magnitude at most 1e100\n"
    );
}

#[test]
fn the_three_methods_print_the_same_formulas() {
    for path in common::shipped() {
        let p = path.to_str().unwrap();
        let body = |method: &str| {
            let out = dhomega(&["derive", p, "--method", method]);
            assert_eq!(out.status.code(), Some(0));
            // Drop the header paragraph (one line, or two where it wraps), which names the
            // method.
            text(&out.stdout).split_once("\n\n").unwrap().1.to_owned()
        };
        let by20 = body("20");
        assert_eq!(body("13"), by20, "{p}");
        assert_eq!(body("classic"), by20, "{p}");
    }
}

#[test]
fn ops_prints_table_2_and_refuses_bad_row_counts() {
    let out = dhomega(&["ops"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("    5           525/513       315/315       57/45\n"),
        "{stdout}"
    );
    assert!(
        stdout.contains("   10         2385/2358     1305/1305      117/90\n"),
        "{stdout}"
    );
    let out = dhomega(&["ops", "--links", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: invalid --links: row 0 does not exist, ops prints tables for links 1..100\n"
    );
    // --links takes derive's RANGE: rows 3 to 4 only.
    let out = dhomega(&["ops", "--links", "3..4"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    let rows: Vec<&str> = stdout
        .lines()
        .filter(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()))
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    assert!(
        rows.iter().all(|i| ["3", "4", "5", "10"].contains(i)),
        "{stdout}"
    );
    assert!(
        rows.contains(&"3") && rows.contains(&"4") && !rows.contains(&"2"),
        "{stdout}"
    );
}

/// One line of `tests/golden/combinations.txt`: the flags, then what they gave.
fn outcome(flags: &[&str]) -> String {
    let mut args = vec!["derive", "puma560"];
    args.extend(flags);
    let out = dhomega(&args);
    let code = out.status.code().unwrap();
    let result = if code == 0 {
        let stdout = text(&out.stdout);
        let stderr = text(&out.stderr);
        // --stats reports on stderr; its time is cut off, the rest is pinned.
        let stats = match stderr.split_once(", derived in ") {
            Some((stats, _)) => format!(" [{stats}]"),
            None => {
                assert!(stderr.is_empty(), "{flags:?}: {stderr}");
                String::new()
            }
        };
        format!(
            "ok, {} lines{stats}: {}",
            stdout.lines().count(),
            stdout.lines().next().unwrap_or("")
        )
    } else {
        assert_eq!(out.stdout, b"", "{flags:?} refused but printed");
        let stderr = text(&out.stderr);
        format!("exit {code}: {}", stderr.lines().next().unwrap_or(""))
    };
    format!("{} => {result}\n", flags.join(" "))
}

/// Every quantity flag of `derive` ("" is ω).
const QUANTITIES: [&str; 8] = [
    "",
    "--acceleration",
    "--jacobian",
    "--energy",
    "--position",
    "--velocity",
    "--dynamics",
    "--regressor",
];

#[test]
fn every_combination_of_quantity_form_format_frame_and_method_is_pinned() {
    // Each line is a combination of derive's flags and either the first line of its output
    // or its refusal (exit 2, both flags named).
    let mut pinned = String::new();
    for quantity in QUANTITIES {
        for form in ["", "--form nested", "--steps"] {
            for format in ["text", "ascii", "json", "latex", "markdown"] {
                for frame in ["", "--frame base"] {
                    for method in ["", "--method 13"] {
                        for standalone in ["", "--standalone"] {
                            let flags: Vec<&str> = [quantity, form, frame, method, standalone]
                                .iter()
                                .flat_map(|f| f.split_whitespace())
                                .chain(["--format", format])
                                .collect();
                            pinned += &outcome(&flags);
                        }
                    }
                }
            }
        }
    }
    for quantity in QUANTITIES {
        for form in ["", "--form nested", "--steps"] {
            for extra in ["--links 2..3", "--no-compact", "--stats"] {
                let flags: Vec<&str> = [quantity, form, extra]
                    .iter()
                    .flat_map(|f| f.split_whitespace())
                    .collect();
                let line = outcome(&flags);
                pinned += &line;
            }
        }
    }
    for flags in [
        "--steps --form closed",
        "--acceleration --jacobian",
        "--jacobian --energy",
        "--method classic --frame base",
        "--dynamics --velocity",
        "--position --energy",
    ] {
        pinned += &outcome(&flags.split_whitespace().collect::<Vec<_>>());
    }
    common::golden(
        &common::root().join("tests/golden/combinations.txt"),
        &pinned,
    );
}

#[test]
fn a_refused_combination_is_refused_before_the_file_is_read() {
    let out = dhomega(&["derive", "no-such-file.toml", "--steps", "--jacobian"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        "error: --steps cannot be used with --jacobian: it is the recursion of ω_ii itself; drop one of them\n"
    );
}

#[test]
fn energy_with_links_prints_the_rows_and_columns_of_those_joints() {
    let out = dhomega(&["derive", "puma560", "--energy", "--links", "2..3"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    let entries: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with('M'))
        .map(|l| l.split(" = ").next().unwrap())
        .collect();
    assert_eq!(entries, ["M₂₂", "M₂₃", "M₃₃"], "{stdout}");
}

#[test]
fn output_to_a_special_file_writes_into_it_instead_of_replacing_it() {
    // A FIFO stands in for /dev/null: renaming a temporary file over it would replace it.
    let dir = std::env::temp_dir().join(format!("dhomega-fifo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("pipe");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = dhomega(&["derive", FIG1, "-o", fifo.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let received = reader.join().unwrap();
    assert!(received.contains("ω₃₃ = ["), "{received}");
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::metadata(&fifo).unwrap().file_type().is_fifo(),
        "the FIFO was replaced"
    );
    std::fs::remove_dir_all(&dir).unwrap();
    // A directory is refused.
    let out = dhomega(&["derive", FIG1, "-o", "mechanisms"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "error: cannot write mechanisms: it is a directory\n"
    );
}

/// The names in `dir`, sorted: a leftover temporary file shows up here.
fn names_in(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn output_through_a_symbolic_link_writes_the_target_and_keeps_the_link() {
    use std::os::unix::fs::symlink;
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.txt");
    std::fs::write(&target, "old").unwrap();
    let link = dir.path().join("link.txt");
    symlink("target.txt", &link).unwrap();
    let out = dhomega(&["derive", FIG1, "-o", link.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .contains("ω₃₃ = [")
    );
    // A dangling link is written through too, as the shell's `>` does.
    let dangling = dir.path().join("dangling.txt");
    symlink("new.txt", &dangling).unwrap();
    let out = dhomega(&["derive", FIG1, "-o", dangling.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        std::fs::symlink_metadata(&dangling)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(dir.path().join("new.txt"))
            .unwrap()
            .contains("ω₃₃")
    );
    assert_eq!(
        names_in(dir.path()),
        ["dangling.txt", "link.txt", "new.txt", "target.txt"]
    );
    // /dev/stdout is a link to /proc/self/fd/1, here a pipe: written in place, link kept.
    let out = dhomega(&["derive", FIG1, "-o", "/dev/stdout"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("ω₃₃ = ["));
    assert!(
        std::fs::symlink_metadata("/dev/stdout")
            .unwrap()
            .file_type()
            .is_symlink()
    );
}

#[test]
fn output_keeps_an_existing_files_permissions_and_gives_a_new_one_the_usual() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let private = dir.path().join("private.txt");
    std::fs::write(&private, "old").unwrap();
    std::fs::set_permissions(&private, std::fs::Permissions::from_mode(0o600)).unwrap();
    let out = dhomega(&["derive", FIG1, "-o", private.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let mode = |p: &std::path::Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode(&private), 0o600);
    // A new file: what any program's new file gets here (0666 less the umask), not 0600.
    let fresh = dir.path().join("fresh.txt");
    let usual = dir.path().join("usual.txt");
    std::fs::write(&usual, "").unwrap();
    let out = dhomega(&["derive", FIG1, "-o", fresh.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(mode(&fresh), mode(&usual));
    assert_eq!(
        names_in(dir.path()),
        ["fresh.txt", "private.txt", "usual.txt"]
    );
}

#[test]
fn output_onto_the_mechanism_file_itself_or_no_name_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let arm = dir.path().join("arm.toml");
    let original = std::fs::read(common::root().join(FIG1)).unwrap();
    std::fs::write(&arm, &original).unwrap();
    let arm = arm.to_str().unwrap();
    let out = dhomega(&["derive", arm, "-o", arm]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        format!(
            "error: cannot write {arm}: it is the mechanism file being read; choose another output file\n"
        )
    );
    assert_eq!(std::fs::read(arm).unwrap(), original);
    let out = dhomega(&["derive", FIG1, "-o", ""]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(text(&out.stderr), "error: -o needs a file name\n");
    assert_eq!(names_in(dir.path()), ["arm.toml"]);
}

#[test]
fn a_failed_write_leaves_no_temporary_file_and_the_old_file_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let out_file = dir.path().join("out.txt");
    std::fs::write(&out_file, "old").unwrap();
    // The derivation fails after -o was named: nothing may be written.
    let out = dhomega(&[
        "derive",
        "puma560",
        "--max-terms",
        "3",
        "-o",
        out_file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&out_file).unwrap(), "old");
    assert_eq!(names_in(dir.path()), ["out.txt"]);
}

#[test]
fn a_file_of_a_million_links_is_refused_at_once() {
    let dir = std::env::temp_dir().join(format!("dhomega-big-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.toml");
    std::fs::write(&path, "[[link]]\nalpha = 0\n".repeat(1_000_000)).unwrap();
    let started = std::time::Instant::now();
    let out = dhomega(&["derive", path.to_str().unwrap()]);
    let elapsed = started.elapsed();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    let err = text(&out.stderr);
    assert!(
        err.starts_with("error: the mechanism has more than 100000 links\n"),
        "{err}"
    );
    assert!(err.contains("big.toml:200001:1\n"), "{err}");
    // Refused before the TOML parser builds the table: well under the time a parse takes.
    assert!(elapsed < std::time::Duration::from_secs(5), "{elapsed:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_closed_form_is_printed_as_the_library_renders_it_on_stdout_and_into_a_file() {
    use dhomega::command::{self, DeriveOptions};
    use dhomega::render::{Folding, Format, Style};
    // The binary writes a closed form straight into its output; the library renders a
    // String. They must agree byte for byte, in every format, compact or not.
    let dir = std::env::temp_dir().join(format!("dhomega-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let target = dir.join("out");
    let target_s = target.to_str().unwrap();
    let formats = [
        (Format::Text, "text"),
        (Format::Ascii, "ascii"),
        (Format::Json, "json"),
        (Format::Latex, "latex"),
        (Format::Markdown, "markdown"),
    ];
    for path in common::shipped() {
        let mech = common::load_path(&path);
        let file = path.to_str().unwrap();
        for (format, name) in formats {
            for compact in [true, false] {
                let expected = command::derive(
                    &mech,
                    &DeriveOptions {
                        format,
                        style: Style {
                            folding: if compact {
                                Folding::Compact
                            } else {
                                Folding::Expanded
                            },
                            // What the binary wraps at when stdout is not a terminal.
                            wrap: dhomega::render::Wrap::columns(100),
                            // Its labels' prefix: the file's name.
                            labels: dhomega::render::LabelPrefix::from_stem(
                                path.file_stem().unwrap().to_str().unwrap(),
                            ),
                            ..Style::default()
                        },
                        ..DeriveOptions::default()
                    },
                )
                .unwrap();
                let mut args = vec!["derive", file, "--format", name];
                if !compact {
                    args.push("--no-compact");
                }
                let out = dhomega(&args);
                assert_eq!(out.status.code(), Some(0), "{args:?}");
                assert_eq!(text(&out.stdout), expected, "{args:?}");
                args.extend(["-o", target_s]);
                let out = dhomega(&args);
                assert_eq!(out.stdout, b"", "{args:?}");
                assert_eq!(
                    std::fs::read_to_string(&target).unwrap(),
                    expected,
                    "{args:?}"
                );
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(target_os = "linux")]
#[test]
fn a_write_error_while_printing_is_an_io_error() {
    // Linux's /dev/full refuses every write with ENOSPC.
    for format in ["text", "json"] {
        let out = dhomega(&["derive", FIG1, "--format", format, "-o", "/dev/full"]);
        assert_eq!(out.status.code(), Some(1));
        assert_eq!(out.stdout, b"");
        assert_eq!(
            text(&out.stderr),
            "error: cannot write /dev/full: no space left on device\n"
        );
    }
}

#[test]
fn a_reader_that_stops_early_ends_the_output_quietly() {
    use std::io::Read;
    // Far more than a pipe holds, so the binary is still writing when the reader leaves.
    let chain = dhomega(&["chain", "18"]);
    assert_eq!(chain.status.code(), Some(0));
    let mut child = Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .args(["derive", "-", "--no-compact", "--format", "ascii"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(&chain.stdout)
        .unwrap();
    let mut head = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    // The read end is dropped here.
    let out = child.wait_with_output().unwrap();
    assert_eq!(&head[..6], b"chain ");
    assert_eq!(text(&out.stderr), "");
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn convert_says_which_symbols_it_renamed() {
    // Row 1's own twist alpha1 moves to row 2 of the modified table, where alpha1 is Craig's
    // name for it: nothing is renamed.
    let file = "[[link]]\nalpha = \"alpha1\"\n[[link]]\nalpha = \"beta\"\n";
    let out = dhomega_stdin(&["convert", "-", "--to", "modified"], file.as_bytes());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(text(&out.stderr), "");
    let toml = text(&out.stdout);
    assert!(toml.ends_with("[[link]]\nalpha = \"alpha1\"\n"), "{toml}");
    // Back from a modified table whose row 2 names its twist by its row (alpha2), the twist
    // takes standard row 1's name.
    let file = "convention = \"modified\"\n[[link]]\nalpha = 0\n[[link]]\nalpha = \"alpha2\"\n[[link]]\nalpha = \"beta\"\n";
    let out = dhomega_stdin(&["convert", "-", "--to", "standard"], file.as_bytes());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stderr),
        "note: `alpha2` is now `alpha1`: a twist named after its row takes its new row's name\n"
    );
    let toml = text(&out.stdout);
    assert!(
        toml.contains("that row's name: alpha2 is now alpha1. Give the values by the new names.\n"),
        "{toml}"
    );
    assert!(
        toml.contains("alpha = \"alpha1\"  # alpha2 in the original table\n"),
        "{toml}"
    );
    // A symbol of the user's own choosing keeps its name.
    assert!(!toml.contains("beta is now"), "{toml}");
    // Craig's own names load in a modified table (alpha0 in row 1), and one name cannot be
    // two rows' twists.
    let craig =
        "convention = \"modified\"\n[[link]]\nalpha = \"alpha0\"\n[[link]]\nalpha = \"alpha1\"\n";
    let out = dhomega_stdin(&["derive", "-"], craig.as_bytes());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("ω₂₂ = [Θ̇₁ s₂ sα₁, Θ̇₁ c₂ sα₁, Θ̇₁ cα₁ + Θ̇₂]"));
    let twice =
        "convention = \"modified\"\n[[link]]\nalpha = \"alpha1\"\n[[link]]\nalpha = \"alpha1\"\n";
    let out = dhomega_stdin(&["derive", "-"], twice.as_bytes());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr)
            .starts_with("error: the name `alpha1` is reserved for the twist of row 1\n")
    );
}

/// Hostile and careless command lines (issue 12's catalogue): each must be refused with its
/// exit code and message, print nothing on standard output, and leave an `-o` file as it was.
/// `tests/golden/refusals.txt` pins them; a case's input file, if any, is given on stdin.
#[test]
fn hostile_and_careless_command_lines_are_refused_as_pinned() {
    let planar = |n| dhomega::command::chain_toml(n, Some(&[0]));
    let spatial = |n| dhomega::command::chain_toml(n, Some(&[-90, 90, 90, 0]));
    let symbolic = |n| dhomega::command::chain_toml(n, None);
    let two_symbols = "[[link]]\nalpha = \"beta\"\nd = \"L1\"\n[[link]]\nalpha = 90\n".to_owned();
    let cases: Vec<(&str, String)> = vec![
        ("verify puma560 -k 0", String::new()),
        ("verify puma560 -k 1000000", String::new()),
        ("derive /dev/zero", String::new()),
        // The bounds at work: the default --max-terms and --max-bytes are lowered so that
        // the debug build meets them quickly; README's resource table gives the defaults.
        ("derive - --frame base --max-terms 20000", planar(30)),
        ("derive - --energy --max-terms 20000", planar(400)),
        (
            "derive - --energy --format json --max-terms 20000",
            symbolic(8),
        ),
        (
            "derive - --no-compact --format json --max-bytes 1000000",
            spatial(12),
        ),
        (
            "derive - --no-compact --acceleration --max-terms 20000",
            spatial(26),
        ),
        ("convert - --to modified --max-terms 20000", symbolic(16)),
        ("codegen - --lang c --max-terms 20000", spatial(26)),
        ("codegen - --lang c --energy --max-terms 20000", symbolic(8)),
        ("codegen - --lang python --max-bytes 100000", spatial(12)),
        ("verify - --max-terms 20000", symbolic(12)),
        ("chain 3 --twists -9223372036854775808", String::new()),
        ("chain 3 --twists 90,x", String::new()),
        (
            "eval - --theta 0,0 --rate 1,1 --set gamma=1",
            two_symbols.clone(),
        ),
        (
            "eval - --theta 0,0 --rate 1,1 --set bta=1",
            two_symbols.clone(),
        ),
        (
            "eval - --theta 0,0 --rate 1,1 --set beta=1 --set beta=2",
            two_symbols.clone(),
        ),
        (
            "eval - --theta 0,0 --rate 1,1 --set beta=abc",
            two_symbols.clone(),
        ),
        (
            "eval - --theta 0,0 --rate 1,1 --set L1=long --set beta=1",
            two_symbols.clone(),
        ),
        (
            "eval - --theta 0,0 --rate 1e308,0 --set beta=1",
            two_symbols.clone(),
        ),
        ("eval - --theta 0,0 --rate 1,1", two_symbols.clone()),
    ];
    let mut pinned = String::new();
    let dir = tempfile::tempdir().unwrap();
    let kept = dir.path().join("kept.txt");
    for (args, stdin) in &cases {
        let argv: Vec<&str> = args.split_whitespace().collect();
        let out = if stdin.is_empty() {
            dhomega(&argv)
        } else {
            dhomega_stdin(&argv, stdin.as_bytes())
        };
        assert_eq!(out.stdout, b"", "{args}: printed on stdout");
        pinned += &format!(
            "$ dhomega {args}{}\nexit {}\n{}\n",
            if stdin.is_empty() { "" } else { " < input" },
            out.status.code().unwrap(),
            text(&out.stderr)
        );
        // The same with -o: an existing file stays as it was (the command writes nothing).
        if argv[0] != "chain" && argv[0] != "ops" && argv[0] != "eval" && argv[0] != "verify" {
            std::fs::write(&kept, "previous\n").unwrap();
            let mut with_o = argv.clone();
            with_o.extend(["-o", kept.to_str().unwrap()]);
            let again = if stdin.is_empty() {
                dhomega(&with_o)
            } else {
                dhomega_stdin(&with_o, stdin.as_bytes())
            };
            assert_ne!(again.status.code(), Some(0), "{args} -o succeeded");
            assert_eq!(
                std::fs::read_to_string(&kept).unwrap(),
                "previous\n",
                "{args}"
            );
        }
    }
    common::golden(&common::root().join("tests/golden/refusals.txt"), &pinned);
}

#[test]
fn eval_takes_length_symbols_and_prints_large_values_in_scientific_notation() {
    let file = "[[link]]\nalpha = \"beta\"\nd = \"L1\"\n[[link]]\nalpha = 90\n";
    let out = dhomega_stdin(
        &[
            "eval", "-", "--theta", "0,0", "--rate", "1e20,2", "--set", "beta=0", "--set",
            "L1=0.718",
        ],
        file.as_bytes(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout),
        "ω₁₁ = [0, 0, 1e20]\nω₂₂ = [0, 1e20, 0]\n"
    );
}

#[test]
fn an_interrupted_write_leaves_no_temporary_file_behind() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("chain.toml");
    std::fs::write(
        &input,
        dhomega::command::chain_toml(23, Some(&[-90, 90, 90, 0])),
    )
    .unwrap();
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    for signal in ["-INT", "-TERM"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .args(["derive", input.to_str().unwrap(), "--no-compact", "-o"])
            .arg(out_dir.join("big.txt"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Wait until the temporary file exists: the write is under way.
        let started = std::time::Instant::now();
        while names_in(&out_dir).is_empty() {
            assert!(
                started.elapsed().as_secs() < 120,
                "no temporary file appeared"
            );
            assert!(
                child.try_wait().unwrap().is_none(),
                "finished before the signal"
            );
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let killed = Command::new("kill")
            .arg(signal)
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal}");
        assert_eq!(names_in(&out_dir), Vec::<String>::new(), "{signal}");
    }
}

#[test]
fn the_nested_ascii_header_of_a_modified_table_is_ascii_throughout() {
    // Its header was once made by replacing ω_ii in the Unicode text, which also mangled the
    // formula after "by" into "omega_i = omega_ii^T = ω_{i−1,i−1}^T R_i + [0 0 Θ̇_i]".
    let out = dhomega(&[
        "derive",
        "franka-panda",
        "--form",
        "nested",
        "--format",
        "ascii",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    assert_eq!(
        stdout.lines().next().unwrap(),
        "Franka Emika Panda: omega_i = omega_ii of link i in its own frame, nested form (modified DH, 7 links, by omega_i^T = omega_(i-1)^T R_i + [0 0 dtheta_i]; 22 multiplications, 15 additions)"
    );
}

#[test]
fn codegen_and_ops_dynamics_run_on_a_shipped_arm_and_refuse_what_makes_no_sense() {
    let out = dhomega(&["codegen", "puma560", "--dynamics", "--lang", "python"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(text(&out.stderr), "");
    let code = text(&out.stdout);
    for f in [
        "def inverse_dynamics(q, qd, qdd):",
        "def mass_matrix(q):",
        "def gravity(q):",
        "def coriolis(q, qd):",
    ] {
        assert!(code.contains(f), "{f} missing:\n{code}");
    }
    assert_eq!(
        dhomega(&["codegen", "puma560", "--dynamics", "--lang", "python"]).stdout,
        out.stdout,
        "not deterministic"
    );
    let out = dhomega(&["ops", "puma560", "--dynamics"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(text(&out.stderr), "");
    let golden =
        std::fs::read_to_string(common::root().join("tests/golden/puma560.ops-dynamics.txt"))
            .unwrap();
    assert_eq!(text(&out.stdout), golden);
    let json = dhomega(&["ops", "puma560", "--dynamics", "--format", "json"]);
    assert_eq!(json.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["mechanism"], "PUMA 560 (Corke)");
    assert_eq!(v["inverse_dynamics"].as_array().unwrap().len(), 6);
    assert_eq!(v["inverse_dynamics"][5]["link"], 6);
    for (args, message) in [
        (
            &[
                "codegen",
                "puma560",
                "--dynamics",
                "--form",
                "nested",
                "--lang",
                "c",
            ][..],
            "error: the argument '--dynamics' cannot be used with '--form <FORM>'",
        ),
        (
            &[
                "codegen",
                "puma560",
                "--dynamics",
                "--energy",
                "--lang",
                "c",
            ][..],
            "error: the argument '--dynamics' cannot be used with '--energy'",
        ),
        (
            &["ops", "--dynamics"][..],
            "error: the following required arguments were not provided:\n  <FILE>",
        ),
        (
            &["ops", "puma560", "--dynamics", "--links", "3"][..],
            "error: the argument '--dynamics' cannot be used with '--links <RANGE>'",
        ),
    ] {
        let out = dhomega(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert!(
            text(&out.stderr).starts_with(message),
            "{args:?}: {}",
            text(&out.stderr)
        );
    }
}

#[test]
fn base_parameters_are_refused_for_a_symbolic_twist_with_its_name() {
    let out = dhomega(&["derive", "three-link-symbolic", "--base-parameters"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert_eq!(
        text(&out.stderr),
        "error: the base parameters need every twist a multiple of 90° and every angle a number (lengths may be symbols): sin(alpha1) is not, and a regrouping could depend on it\n"
    );
    // Symbolic lengths are taken in general position, and the heading says so.
    let out = dhomega(&["derive", "puma560-craig", "--base-parameters"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        text(&out.stdout)
            .contains("\nthe base parameters for symbolic lengths in general position"),
        "{}",
        text(&out.stdout)
    );
    let out = dhomega(&["derive", "puma560", "--base-parameters", "--frame", "base"]);
    assert_eq!(out.status.code(), Some(2));
    let out = dhomega(&["derive", "puma560", "--base-parameters", "--no-drive-train"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        text(&out.stdout).contains("\nβ₃₆ = MY₆\n"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn show_completions_man_and_json_listing_serve_an_installed_user() {
    let out = dhomega(&["show", "puma560"]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        text(&out.stdout),
        std::fs::read_to_string(common::root().join("mechanisms/puma560.toml")).unwrap()
    );
    let out = dhomega(&["show", "puma"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert!(text(&out.stderr).starts_with(
        "error: cannot read puma: no such file, and no shipped mechanism has that name\n"
    ));
    let out = dhomega(&["mechanisms", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"puma560") && names.contains(&"franka-panda"),
        "{names:?}"
    );
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let out = dhomega(&["completions", shell]);
        assert_eq!(out.status.code(), Some(0), "{shell}");
        let script = text(&out.stdout);
        assert!(
            script.contains("codegen") && script.contains("--dynamics"),
            "{shell}"
        );
    }
    let man = text(&dhomega(&["man"]).stdout);
    assert!(man.contains(".TH dhomega 1"), "{man}");
    assert!(man.contains("derive") && man.contains("codegen"), "{man}");
    // Every page dhomega(1) names, dhomega-derive(1) and the rest, is one `dhomega man`
    // prints.
    let named: Vec<&str> = man
        .lines()
        .filter_map(|l| l.strip_prefix("dhomega\\-")?.strip_suffix("(1)"))
        .filter(|name| *name != "help")
        .collect();
    assert!(named.len() >= 15, "{named:?}");
    for name in named {
        let page = text(&dhomega(&["man", name]).stdout);
        assert!(
            page.contains(&format!(".TH dhomega-{name} 1"))
                && page.contains(&format!("\\fBdhomega {name}\\fR")),
            "{name}: {page}"
        );
    }
    let derive = text(&dhomega(&["man", "derive"]).stdout);
    assert!(derive.contains("\\-\\-dynamics") && derive.contains("\\-\\-parts"));
    let out = dhomega(&["man", "deriv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert!(
        text(&out.stderr).starts_with(
            "error: invalid value 'deriv' for '[COMMAND]': expected one of derive, verify, codegen,"
        ),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn every_command_that_prints_writes_to_o_instead() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    for (args, name) in [
        (vec!["chain", "3"], "chain.toml"),
        (vec!["ops", "--links", "2..3"], "ops.txt"),
        (vec!["ops", "puma560", "--dynamics"], "ops-dynamics.txt"),
        (
            vec!["eval", FIG1, "--theta", "0,90,0", "--rate", "1,2,3"],
            "eval.txt",
        ),
        (vec!["verify", FIG1, "-k", "3"], "verify.txt"),
        (vec!["mechanisms"], "mechanisms.txt"),
        (vec!["show", "scara"], "scara.toml"),
        (vec!["completions", "bash"], "dhomega.bash"),
        (vec!["man"], "dhomega.1"),
        (vec!["derive", "puma560", "--energy"], "energy.txt"),
        (vec!["draw", "puma560"], "puma560.svg"),
        (vec!["draw", "scara", "--format", "tikz"], "scara.tex"),
        (vec!["page", "stanford-arm"], "stanford-arm.html"),
    ] {
        let path = file(name);
        let mut with_o = args.clone();
        with_o.extend(["-o", path.as_str()]);
        let direct = dhomega(&args);
        let out = dhomega(&with_o);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            text(&out.stderr)
        );
        assert!(out.stdout.is_empty(), "{args:?} printed with -o");
        assert_eq!(std::fs::read(&path).unwrap(), direct.stdout, "{args:?}");
    }
}

#[test]
fn eval_prints_json_that_reads_back_to_the_text_numbers() {
    let out = dhomega(&[
        "eval", FIG1, "--theta", "0,90,0", "--rate", "1,2,3", "--format", "json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["mechanism"], "Stepniewski (2001), Fig. 1");
    let omega: Vec<Vec<f64>> = serde_json::from_value(v["omega"].clone()).unwrap();
    assert_eq!(omega.len(), 3);
    assert_eq!(omega[2], vec![-1.0, 2.0, 3.0]);
    let zeros = "0,0,0,0,0,0";
    let out = dhomega(&[
        "eval",
        "puma560",
        "--dynamics",
        "--theta",
        zeros,
        "--rate",
        zeros,
        "--accel",
        zeros,
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let tau: Vec<f64> = serde_json::from_value(v["tau"].clone()).unwrap();
    // Robotics Toolbox's p560.gravload(qz): [0, 37.4837, 0.2489, 0, 0, 0].
    assert!(
        (tau[1] - 37.4837).abs() < 1e-4 && (tau[2] - 0.2489).abs() < 1e-4,
        "{tau:?}"
    );
    assert_eq!(v["mass_matrix"].as_array().unwrap().len(), 6);
    assert_eq!(
        v["coriolis_qd"],
        serde_json::json!([0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    );
}

#[test]
fn verify_prints_json_with_each_link_and_the_verdict() {
    let out = dhomega(&["verify", "ur5", "-k", "4", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["check"], "omega");
    assert_eq!(v["options"]["samples"], 4);
    assert_eq!(v["links"].as_array().unwrap().len(), 6);
    assert_eq!(v["passed"], true);
    assert!(
        v["links"]
            .as_array()
            .unwrap()
            .iter()
            .all(|l| l["symbolic_mismatch"].is_null())
    );
    let out = dhomega(&[
        "verify",
        "stanford-arm",
        "--dynamics",
        "-k",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["check"], "dynamics");
    assert_eq!(v["energy"], true);
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 6);
    assert!(
        joints
            .iter()
            .all(|j| j["nested"] == true && j["passed"] == true)
    );
}

#[test]
fn codegen_dynamics_functions_picks_the_functions_and_needs_dynamics() {
    let out = dhomega(&[
        "codegen",
        "puma560",
        "--dynamics",
        "--functions",
        "gravity,inverse_dynamics",
        "--lang",
        "rust",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let code = text(&out.stdout);
    let (g, t) = (
        code.find("pub fn gravity(").unwrap(),
        code.find("pub fn inverse_dynamics(").unwrap(),
    );
    assert!(g < t);
    assert!(!code.contains("pub fn coriolis(") && !code.contains("pub fn mass_matrix("));
    let out = dhomega(&[
        "codegen",
        "puma560",
        "--functions",
        "gravity",
        "--lang",
        "c",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).starts_with(
            "error: the following required arguments were not provided:\n  --dynamics"
        )
    );
    let out = dhomega(&[
        "codegen",
        "puma560",
        "--dynamics",
        "--functions",
        "gravty",
        "--lang",
        "c",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("invalid value 'gravty'"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn eval_format_ascii_prints_plain_names_and_ascii_minus_signs() {
    let out = dhomega(&[
        "eval", FIG1, "--theta", "0,90,0", "--rate", "1,-2,0.5", "--format", "ascii",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(text(&out.stderr), "");
    assert_eq!(
        text(&out.stdout),
        "omega_1 = [0, -1, 0]\nomega_2 = [-1, -2, 0]\nomega_3 = [-1, -2, 0.5]\n"
    );
    let out = dhomega(&[
        "eval",
        "puma560",
        "--theta",
        "0,0,0,0,0,0",
        "--rate",
        "0,0,0,0,0,0",
        "--dynamics",
        "--accel",
        "0,0,0,0,0,0",
        "--format",
        "ascii",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    assert!(stdout.is_ascii(), "{stdout}");
    assert!(stdout.starts_with("tau = [0, 37.4"), "{stdout}");
    assert!(stdout.contains("\nM = [["), "{stdout}");
}

/// Text wraps at 100 columns when standard output is not a terminal (`--width N` to choose,
/// 0 never): every formula line fits, continuation lines start under the first term, and the
/// wrapped text is the unwrapped text with line breaks. ASCII never wraps.
#[test]
fn text_wraps_at_the_width_and_says_the_same() {
    let columns = |s: &str| {
        s.chars()
            .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
            .count()
    };
    for args in [
        &["derive", "franka-panda"][..],
        &["derive", "puma560", "--dynamics"][..],
        &["derive", "puma560", "--energy"][..],
        &["derive", "ur5", "--velocity"][..],
    ] {
        let whole = text(&dhomega(&[args, &["--width", "0"]].concat()).stdout);
        for width in [None, Some("60")] {
            let mut full = args.to_vec();
            if let Some(w) = width {
                full.extend(["--width", w]);
            }
            let out = dhomega(&full);
            assert_eq!(out.status.code(), Some(0));
            let wrapped = text(&out.stdout);
            let limit: usize = width.map_or(100, |w| w.parse().unwrap());
            let formulas = wrapped.split("\nwhere ").next().unwrap();
            for line in formulas.lines().skip(1) {
                // A term longer than the width (none here) would stand alone on its line.
                assert!(columns(line) <= limit, "{full:?}: {line}");
            }
            assert_eq!(
                wrapped.split_whitespace().collect::<Vec<_>>(),
                whole.split_whitespace().collect::<Vec<_>>(),
                "{full:?}"
            );
            assert!(wrapped.lines().count() > whole.lines().count(), "{full:?}");
        }
    }
    let ascii = dhomega(&[
        "derive",
        "franka-panda",
        "--format",
        "ascii",
        "--width",
        "40",
    ]);
    let plain = dhomega(&["derive", "franka-panda", "--format", "ascii"]);
    assert_eq!(ascii.stdout, plain.stdout);
    let narrow = dhomega(&["derive", "puma560", "--width", "5"]);
    assert_eq!(narrow.status.code(), Some(2));
    assert!(narrow.stdout.is_empty());
    assert!(
        text(&narrow.stderr).starts_with(
            "error: invalid value '5' for '--width <N>': expected 0 (never wrap) or a number of columns from 20 to 65535"
        ),
        "{}",
        text(&narrow.stderr)
    );
}

#[test]
fn draw_writes_a_figure_and_refuses_bad_values_with_usage_errors() {
    let out = dhomega(&["draw", "puma560", "--q", "0,pi/2,-pi/2,0,0,0"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let svg = text(&out.stdout);
    assert!(svg.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"));
    assert!(svg.contains("<title>PUMA 560 (Corke): DH frames</title>"));
    assert!(svg.contains("joint variables q = (0, pi/2, -pi/2, 0, 0, 0), angles in radians"));
    let out = dhomega(&["draw", "stanford-arm", "--format", "tikz", "--view", "top"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("\\begin{tikzpicture}"));
    for (args, stderr) in [
        (
            &["draw", FIG1, "--q", "0,90"][..],
            "error: --q has 2 values but the mechanism has 3 joints: give one per joint, comma-separated\n",
        ),
        (
            &["draw", FIG1, "--q", "0,ninety,0"],
            "error: --q value 2 \"ninety\" is not a number or a numeric angle such as 90, \"pi/2\" or \"0.5rad\"\n",
        ),
        (
            &["draw", "three-link-symbolic", "--set", "alpah1=90"],
            "error: --set alpah1: the file has no symbol `alpah1`; did you mean `alpha1`?\n",
        ),
    ] {
        let out = dhomega(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(out.stdout, b"", "{args:?}");
        assert_eq!(text(&out.stderr), stderr, "{args:?}");
    }
    let long = dhomega::command::chain_toml(201, None);
    let out = dhomega_stdin(&["draw", "-"], long.as_bytes());
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        "error: draw shows at most 200 links and this mechanism has 201: a figure of a longer chain is unreadable\n"
    );
    let args = [
        "derive",
        "-",
        "--format",
        "latex",
        "--standalone",
        "--figure",
    ];
    let out = dhomega_stdin(&args, long.as_bytes());
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    assert!(text(&out.stderr).starts_with("error: draw shows at most 200 links"));
    let out = dhomega(&["derive", FIG1, "--format", "latex", "--figure"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr)
            .contains("the following required arguments were not provided:\n  --standalone"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn draw_states_the_values_it_gave_unset_symbols() {
    let file = "[[link]]\nalpha = \"beta\"\nd = \"L1\"\n[[link]]\nalpha = 90\na = \"L2\"\n";
    let out = dhomega_stdin(&["draw", "-", "--set", "L2=0.5"], file.as_bytes());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let svg = text(&out.stdout);
    assert!(
        svg.contains(">drawn with unset symbols beta = 0, L1 = 1</text>"),
        "{svg}"
    );
    let out = dhomega_stdin(&["draw", "-", "--format", "tikz"], file.as_bytes());
    assert!(text(&out.stdout).contains("% drawn with unset symbols beta = 0, L1 = 1, L2 = 1\n"));
}

#[test]
fn page_refuses_what_it_cannot_show_before_writing_anything() {
    let out = dhomega(&["page", "puma560", "--max-bytes", "1000"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        "error: the output would be about 67.6 KiB, past --max-bytes 1000 (1000 bytes)\n  = help: show fewer links' formulas with --links\n"
    );
    let out = dhomega(&["page", "puma560", "--links", "7"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: invalid --links: link 7 does not exist, the mechanism has links 1..6\n"
    );
    let long = dhomega::command::chain_toml(16, None);
    let out = dhomega_stdin(&["page", "-"], long.as_bytes());
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(out.stdout, b"");
    assert!(text(&out.stderr).ends_with("  = help: show fewer links' formulas with --links\n"));
    let out = dhomega_stdin(&["page", "-", "--links", "..3"], long.as_bytes());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let html = text(&out.stdout);
    assert!(html.contains("id=\"omega-3\"") && !html.contains("id=\"omega-4\""));
    assert!(html.contains("id=\"w16x\""), "the numbers cover every link");
}

#[test]
fn a_length_unit_reaches_the_table_headers_and_a_wrong_one_is_a_located_error() {
    let file = "length_unit = \"mm\"\n[[link]]\nalpha = 90\na = 300\n";
    let out = dhomega_stdin(&["derive", "-", "--format", "markdown"], file.as_bytes());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("| $a_i\\,[\\mathrm{mm}]$ | $d_i\\,[\\mathrm{mm}]$ |"));
    let out = dhomega_stdin(&["convert", "-", "--to", "modified"], file.as_bytes());
    assert!(text(&out.stdout).contains("\nlength_unit = \"mm\"\n"));
    let out = dhomega_stdin(
        &["derive", "-"],
        b"length_unit = \"meter\"\n[[link]]\nalpha = 0\n",
    );
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(out.stdout, b"");
    assert_eq!(
        text(&out.stderr),
        "error: unknown length_unit \"meter\": expected one of \"m\", \"cm\", \"mm\", \"in\", \"ft\"\n --> <stdin>:1:15\n  |\n1 | length_unit = \"meter\"\n  |               ^^^^^^^\n"
    );
}

/// Runs the binary with `DHOMEGA_THREADS` set to `threads`.
fn dhomega_threads(threads: &str, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dhomega"))
        .current_dir(common::root())
        .env("DHOMEGA_THREADS", threads)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn the_equations_of_motion_are_the_same_bytes_on_one_thread_or_several() {
    // The UR5 with symbolic inertial parameters is large enough that its derivation and
    // printing are spread over threads (a small mechanism stays on one).
    for (format, threads) in [
        ("text", &["2", "3"][..]),
        ("latex", &["2"]),
        ("json", &["2"]),
    ] {
        let args = [
            "derive",
            "mechanisms/ur5.toml",
            "--dynamics",
            "--format",
            format,
        ];
        let one = dhomega_threads("1", &args);
        assert_eq!(one.status.code(), Some(0), "{}", text(&one.stderr));
        assert!(one.stdout.len() > 100_000, "{format}: {}", one.stdout.len());
        for &threads in threads {
            let many = dhomega_threads(threads, &args);
            assert_eq!(many.status.code(), Some(0), "{}", text(&many.stderr));
            assert!(
                one.stdout == many.stdout,
                "{format} on {threads} threads differs"
            );
        }
    }
}

#[test]
fn a_bad_thread_count_is_a_usage_error_that_shows_the_value_escaped() {
    for bad in ["0", "17", "two", "-1", "1\n\u{1b}[2J"] {
        let out = dhomega_threads(bad, &["derive", "mechanisms/planar-3r.toml"]);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert_eq!(out.stdout, b"", "{bad:?}");
        let err = text(&out.stderr);
        assert!(
            err.starts_with("error: DHOMEGA_THREADS is `")
                && err.ends_with("`: expected a number of threads from 1 to 16\n"),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(!err.contains('\u{1b}'), "{err}");
    }
    let out = dhomega_threads(" 2 ", &["derive", "mechanisms/planar-3r.toml"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

/// Issue 26, item 4: a standard error that cannot be written loses the message, never the
/// exit code, and nothing panics (exit 101 was "failed printing to stderr").
#[test]
fn a_standard_error_that_cannot_be_written_keeps_the_exit_code() {
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    for (args, code) in [
        (&["derive", "nonexist"][..], 1),
        (&["derive", "puma560", "--stats"][..], 0),
        (&["derive", "--bogus"][..], 2),
        (
            &["derive", "tests/errors/symbol-spelled-like-pi.toml"][..],
            2,
        ),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .current_dir(common::root())
            .args(args)
            .stdout(Stdio::null())
            .stderr(full())
            .status()
            .unwrap();
        assert_eq!(out.code(), Some(code), "{args:?}");
    }
}

/// Issue 26, item 9: with standard output closed (`>&-`) every command fails with exit 1 and
/// says so, as `>/dev/full` does, instead of exiting 0 with the output lost; `-o FILE` still
/// writes its file.
#[test]
fn a_closed_standard_output_is_an_error_not_a_silent_loss() {
    for args in [
        "derive puma560",
        "derive puma560 --dynamics --format json",
        "verify puma560",
        "ops puma560",
        "eval puma560 --theta 0,0,0,0,0,0 --rate 1,1,1,1,1,1",
        "convert puma560 --to modified",
        "codegen puma560 --lang c",
        "mechanisms",
        "show puma560",
        "completions bash",
        "man",
        "chain 3",
        "draw puma560",
        "page puma560",
        "--version",
        "derive --help",
    ] {
        let out = Command::new("sh")
            .current_dir(common::root())
            .arg("-c")
            .arg(format!("exec \"$0\" {args} >&-"))
            .arg(env!("CARGO_BIN_EXE_dhomega"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args}");
        assert_eq!(
            text(&out.stderr),
            "error: cannot write standard output: it is closed\n",
            "{args}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fig1.txt");
    let out = Command::new("sh")
        .current_dir(common::root())
        .arg("-c")
        .arg("exec \"$0\" derive \"$1\" -o \"$2\" >&-")
        .args([env!("CARGO_BIN_EXE_dhomega"), FIG1, path.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        std::fs::read(&path).unwrap(),
        dhomega(&["derive", FIG1]).stdout
    );
}

/// Issue 26, item 10: a path or an argument holding terminal escapes is shown, never obeyed,
/// in every message on standard error (the program's own and the argument parser's).
#[test]
fn paths_and_arguments_with_terminal_escapes_are_shown_escaped() {
    let out = dhomega(&["derive", "x\u{1b}[31mRED\u{1b}]0;pwned\u{7}.toml"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "error: cannot read x\\u{1b}[31mRED\\u{1b}]0;pwned\\u{7}.toml: no such file or directory\n"
    );
    let out = dhomega(&["derive", "--format", "\u{1b}]0;pwned\u{7}", FIG1]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: invalid value '\\u{1b}]0;pwned\\u{7}' for '--format <FORMAT>'\n  [possible values: text, ascii, json, latex, markdown]\n\nFor more information, try '--help'.\n"
    );
    let out = dhomega(&["derive", "no\u{9b}such"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("no\\u{9b}such"),
        "{}",
        text(&out.stderr)
    );
    // A shipped name that is no name, with an escape: the suggestion line too.
    let out = dhomega(&["derive", "puma\u{1b}[2J560"]);
    assert!(!out.stderr.contains(&0x1b), "{}", text(&out.stderr));
}

/// Issue 26, item 11: stopped by SIGTERM or SIGHUP before it writes, dhomega ends as the
/// signal's default does (the shell's 143, 129), as README says; during `-o`'s write it
/// removes the temporary file and exits 130 (see `an_interrupted_write_…`).
#[cfg(unix)]
#[test]
fn a_signal_before_the_output_ends_the_run_as_the_signal_does() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("chain.toml");
    std::fs::write(
        &input,
        dhomega::command::chain_toml(23, Some(&[-90, 90, 90, 0])),
    )
    .unwrap();
    for (signal, number) in [("-TERM", 15), ("-HUP", 1)] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_dhomega"))
            .args(["derive", input.to_str().unwrap(), "--no-compact"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(100));
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before the signal"
        );
        let killed = Command::new("kill")
            .arg(signal)
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(killed.success());
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.signal(), Some(number), "{signal}");
        assert!(out.stdout.is_empty(), "{signal}: wrote before the signal");
    }
}

/// Issue 26, item 12: plain `eval` takes any finite number for a prismatic joint's `--theta`
/// entry (ω does not read it), as `--dynamics` does; and a result that overflows f64 names
/// the quantity and the entry that overflowed, not "ω of link 1".
#[test]
fn eval_takes_any_prismatic_entry_and_names_what_overflowed() {
    let plain = dhomega(&[
        "eval",
        "stanford-arm",
        "--theta",
        "0,0,1e100,0,0,0",
        "--rate",
        "1,1,1,1,1,1",
    ]);
    assert_eq!(plain.status.code(), Some(0), "{}", text(&plain.stderr));
    let zero = dhomega(&[
        "eval",
        "stanford-arm",
        "--theta",
        "0,0,0,0,0,0",
        "--rate",
        "1,1,1,1,1,1",
    ]);
    assert_eq!(plain.stdout, zero.stdout);
    let file = "[[link]]\nalpha = 90\na = \"L1\"\nmass = 1\ncom = [0.5, 0, 0]\n\
        inertia = { ixx = 1, iyy = 1, izz = 1, about = \"com\" }\n\
        [[link]]\nalpha = 0\na = 1\nmass = \"mb\"\ncom = [0.5, 0, 0]\n\
        inertia = { ixx = 1, iyy = 1, izz = 1, about = \"com\" }\n";
    let args = |sets: &[&'static str]| {
        let mut a = vec![
            "eval",
            "-",
            "--dynamics",
            "--accel",
            "0,0",
            "--theta",
            "0,0",
            "--rate",
            "1e100,1e100",
            "--set",
            "g=9.81",
        ];
        for s in sets {
            a.extend(["--set", s]);
        }
        a
    };
    let out = dhomega_stdin(&args(&["L1=1e200", "mb=1e300"]), file.as_bytes());
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: τ overflows at entry 2: the values given are too large for floating point\n"
    );
    let out = dhomega_stdin(
        &[
            "eval",
            "-",
            "--theta",
            "0,0",
            "--rate",
            "1e100,1e100",
            "--set",
            "L1=1e300",
        ],
        file.as_bytes(),
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "ω does not read L1: {}",
        text(&out.stderr)
    );
}

/// Issue 26, item 6: `verify -k` has a time budget, stated in `--help`: past it the check is
/// refused before any configuration is evaluated, with the estimate and the largest K that
/// fits; within it a large K still runs.
#[test]
fn verify_refuses_a_k_past_its_time_budget_up_front() {
    let started = std::time::Instant::now();
    let out = dhomega(&["verify", "franka-panda", "--dynamics", "-k", "100000"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert_eq!(
        text(&out.stderr),
        "error: -k 100000 would make 531472 products at each of 100000 random configurations, 5.3e10 in all (about 638 s), past verify's budget of 5.0e9 (about 60 s): use -k 9407 or fewer\n"
    );
    assert!(
        started.elapsed().as_secs() < 60,
        "refused only after {:?}",
        started.elapsed()
    );
    let out = dhomega(&["verify", FIG1, "-k", "100000"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let help = text(&dhomega(&["verify", "--help"]).stdout);
    assert!(help.contains("at most 5e9, about a minute"), "{help}");
}

/// Issue 27: inertial data as a CAD program writes it (17 significant digits) is taken
/// exactly, as the decimals written: M₁₁ = 0.1 + 1.3759035 × 0.037871393278897186² to the
/// last digit; `eval` and the generated C give its nearest double.
#[test]
fn cad_precision_values_are_exact_in_every_output() {
    let file = "[[link]]\nalpha = 0\nmass = 1.3759035\ncom = [3.7871393278897186e-2, 0, 0]\n\
        inertia = { ixx = 0.1, iyy = 0.1, izz = 1E-1, about = \"com\" }\n";
    let out = dhomega_stdin(
        &["derive", "-", "--dynamics", "--format", "ascii"],
        file.as_bytes(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("M1_1 = 0.101973379177751233566556795889388171751486\n"),
        "{stdout}"
    );
    let json = dhomega_stdin(
        &["derive", "-", "--dynamics", "--format", "json"],
        file.as_bytes(),
    );
    assert!(
        text(&json.stdout).contains("\"0.101973379177751233566556795889388171751486\"")
            || text(&json.stdout).contains("101973379177751233566556795889388171751486/"),
        "{}",
        text(&json.stdout)
    );
    let out = dhomega_stdin(
        &["codegen", "-", "--dynamics", "--lang", "c"],
        file.as_bytes(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("M[0] = 0.10197337917775123;"),
        "{}",
        text(&out.stdout)
    );
    let out = dhomega_stdin(
        &[
            "eval",
            "-",
            "--dynamics",
            "--theta",
            "0",
            "--rate",
            "0",
            "--accel",
            "1",
            "--set",
            "g=9.81",
            "--format",
            "json",
        ],
        file.as_bytes(),
    );
    assert!(
        text(&out.stdout).contains("0.10197337917775123"),
        "{}",
        text(&out.stdout)
    );
    // A number of 1001 significant digits is refused where it is written.
    let long = format!("[[link]]\nalpha = 0\nmass = 1.{}\n", "7".repeat(1000));
    let out = dhomega_stdin(&["derive", "-", "--dynamics"], long.as_bytes());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("more digits than dhomega keeps exact\n --> <stdin>:3:8"),
        "{}",
        text(&out.stderr)
    );
}

/// Issue 27: a coefficient whose nearest double is infinite is refused by the code
/// generator with the function it is in, never written as `inf`.
#[test]
fn codegen_refuses_a_coefficient_past_the_doubles() {
    let file = "[[link]]\nalpha = 90\na = 1e200\nmass = 1e200\ncom = [1e150, 0, 0]\n\
        inertia = { ixx = 1, iyy = 1, izz = 1, about = \"com\" }\n";
    let out = dhomega_stdin(
        &["codegen", "-", "--dynamics", "--lang", "c"],
        file.as_bytes(),
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let stderr = text(&out.stderr);
    assert!(
        stderr.starts_with(
            "error: inverse_dynamics: a coefficient of the generated code, 100000000000…"
        ) && stderr.contains("has no double"),
        "{stderr}"
    );
    // The exact closed form still prints it.
    let out = dhomega_stdin(
        &["derive", "-", "--dynamics", "--format", "ascii"],
        file.as_bytes(),
    );
    assert_eq!(out.status.code(), Some(0));
}

/// Issue 30, item 8: piped text wraps at 100 columns, the first line and the legend too: ω
/// and the velocities of every shipped mechanism and the PUMA's and planar 3R's equations of
/// motion, every line at most 100 columns (a combining dot takes none).
#[test]
fn every_text_line_fits_the_width_headings_and_legend_included() {
    let width = |line: &str| {
        line.chars()
            .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
            .count()
    };
    let mut runs: Vec<Vec<String>> = Vec::new();
    for path in common::shipped() {
        let p = path.to_str().unwrap().to_owned();
        runs.push(vec!["derive".into(), p.clone()]);
        runs.push(vec!["derive".into(), p, "--velocity".into()]);
    }
    for name in ["puma560", "planar-3r"] {
        runs.push(vec!["derive".into(), name.into(), "--dynamics".into()]);
    }
    for args in runs {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = dhomega(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        for line in text(&out.stdout).lines() {
            assert!(
                width(line) <= 100,
                "{args:?}: {} columns:\n{line}",
                width(line)
            );
        }
    }
}
