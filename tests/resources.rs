//! Every command driven at its bound, at default settings: each must end, with the exit code
//! the bound gives, and its peak memory (the child's maximum resident set, from `wait4`) must
//! stay under 2 GiB. README's "Resources" table states the same bounds. Linux starts a child's
//! count at its parent's size when it forks, so the figure is an upper bound: it never hides
//! what a command uses.
//!
//! The refusals at a bound are cheap and always run. The largest inputs each command still
//! accepts take minutes in a debug build, so they run against the binary named by
//! DHOMEGA_RESOURCE_BIN (`.ci/run` builds the release binary and sets it); without it they
//! say NOT RUN on standard error.
#![cfg(target_os = "linux")]

mod common;

use std::io::Write;
use std::process::{Command, Stdio};
use std::time::Instant;

use dhomega::command::chain_toml;

/// The ceiling on every command's peak memory.
const MAX_RSS_KB: i64 = 2 << 20;

struct Run {
    code: i32,
    peak_kb: i64,
    seconds: f64,
}

/// Runs `bin` with `args` (stdin from `input`), waits for it with `wait4`, and returns its
/// exit code and peak resident set.
fn run(bin: &str, args: &[&str], input: Option<&str>) -> Run {
    let started = Instant::now();
    let mut child = Command::new(bin)
        .current_dir(common::root())
        .args(args)
        .stdin(if input.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    if let Some(text) = input {
        let mut stdin = child.stdin.take().unwrap();
        // A command may refuse before reading all of it.
        let _ = stdin.write_all(text.as_bytes());
    }
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value, and wait4 writes only into the two
    // locals it is given, for a child of this process that nothing else waits for.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid, "wait4 failed for {args:?}");
    // Dropping a Child neither waits for nor kills it; wait4 above reaped it.
    drop(child);
    Run {
        code: if libc::WIFEXITED(status) {
            libc::WEXITSTATUS(status)
        } else {
            -libc::WTERMSIG(status)
        },
        peak_kb: usage.ru_maxrss,
        seconds: started.elapsed().as_secs_f64(),
    }
}

/// One command at its bound: the arguments, the input on stdin, and the exit code expected.
struct Case {
    what: &'static str,
    args: Vec<String>,
    input: Option<String>,
    code: i32,
}

fn case(what: &'static str, args: &str, input: Option<String>, code: i32) -> Case {
    Case {
        what,
        args: args.split_whitespace().map(str::to_owned).collect(),
        input,
        code,
    }
}

fn check(bin: &str, cases: &[Case]) {
    for c in cases {
        let args: Vec<&str> = c.args.iter().map(String::as_str).collect();
        let r = run(bin, &args, c.input.as_deref());
        let _ = writeln!(
            std::io::stderr().lock(),
            "resources: {}: exit {}, {:.2} s, {} MB",
            c.what,
            r.code,
            r.seconds,
            r.peak_kb / 1024
        );
        assert_eq!(r.code, c.code, "{}: exit code", c.what);
        assert!(
            r.peak_kb < MAX_RSS_KB,
            "{}: peak memory {} MB, the ceiling is 2048 MB",
            c.what,
            r.peak_kb / 1024
        );
    }
}

fn spatial(n: usize) -> Option<String> {
    Some(chain_toml(n, Some(&[-90, 90, 90, 0])))
}

fn planar(n: usize) -> Option<String> {
    Some(chain_toml(n, Some(&[0])))
}

fn symbolic(n: usize) -> Option<String> {
    Some(chain_toml(n, None))
}

/// A spatial arm with lengths (a = 0.25, d = 0.5) and no inertial data: the dynamics'
/// workload, every link with ten symbolic parameters.
fn arm(n: usize) -> Option<String> {
    let mut text = String::from("name = \"arm\"\n");
    for i in 0..n {
        let twist = [-90, 90, 90, 0][i % 4];
        text += &format!("[[link]]\nalpha = {twist}\na = 0.25\nd = 0.5\n");
    }
    Some(text)
}

/// [`arm`] with gravity and each link's mass, centre of mass and inertia.
fn massive_arm(n: usize) -> Option<String> {
    let mut text = String::from("name = \"arm\"\ngravity = [0, 0, -9.81]\n");
    for i in 0..n {
        let twist = [-90, 90, 37, 0][i % 4];
        text += &format!(
            "[[link]]\nalpha = {twist}\na = 0.25\nd = 0.5\nmass = 1.5\ncom = [0.1, 0, 0.02]\n\
             inertia = {{ ixx = 1, iyy = 0.8, izz = 0.6, about = \"com\" }}\n"
        );
    }
    Some(text)
}

/// A URDF chain of `n` revolute joints, each child with an inertial, the axes skew.
fn urdf_chain(n: usize) -> Option<String> {
    let mut xml = String::from("<robot name=\"long\"><link name=\"l0\"/>\n");
    for k in 1..=n {
        xml += &format!(
            "<link name=\"l{k}\"><inertial><origin xyz=\"0.01 0.02 0.03\"/><mass value=\"1.5\"/>\
             <inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\
             <joint name=\"j{k}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{k}\"/>\
             <origin xyz=\"0.1 0.05 0.1\" rpy=\"0.{} 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n",
            k - 1,
            k % 9 + 1
        );
    }
    Some(xml + "</robot>\n")
}

#[test]
fn every_command_is_refused_at_its_bound_within_the_memory_ceiling() {
    let bin = env!("CARGO_BIN_EXE_dhomega");
    check(
        bin,
        &[
            case("input past 64 MiB", "derive /dev/zero", None, 2),
            case(
                "65 MiB of NULs on standard input",
                "derive -",
                Some("\0".repeat(65 << 20)),
                2,
            ),
            case("ω past --max-terms", "derive -", spatial(28), 1),
            case(
                "JSON past --max-bytes",
                "derive - --format json",
                spatial(25),
                1,
            ),
            case(
                "ε past --max-terms",
                "derive - --acceleration",
                spatial(28),
                1,
            ),
            case(
                "mass matrix past --max-terms",
                "derive - --energy",
                planar(1000),
                1,
            ),
            case(
                "codegen past --max-bytes",
                "codegen - --lang c",
                symbolic(15),
                1,
            ),
            case(
                "energy code past --max-terms",
                "codegen - --lang c --energy",
                symbolic(8),
                1,
            ),
            case("verify past --max-terms", "verify -", spatial(28), 1),
            case(
                "dynamics past --max-terms",
                "derive - --dynamics",
                arm(10),
                1,
            ),
            case(
                "regressor past --max-terms",
                "derive - --regressor",
                arm(10),
                1,
            ),
            case(
                "verify --dynamics past --max-terms",
                "verify - --dynamics",
                arm(10),
                1,
            ),
            case(
                "positions past --max-terms",
                "derive - --position",
                arm(24),
                1,
            ),
            case(
                "velocities past --max-terms",
                "derive - --velocity",
                arm(24),
                1,
            ),
            case(
                "codegen --dynamics past --max-terms",
                "codegen - --lang c --dynamics",
                arm(60),
                1,
            ),
            case(
                "ops --dynamics past --max-terms",
                "ops - --dynamics",
                arm(60),
                1,
            ),
            case(
                "codegen --dynamics of a 4000-link arm",
                "codegen - --lang c --dynamics --max-terms 100000000",
                arm(4000),
                1,
            ),
            case("chain at its largest", "chain 100000", None, 0),
            case("chain past its largest", "chain 100001", None, 2),
            case("ops at its largest", "ops --links 1..100", None, 0),
            case("draw at its largest", "draw -", spatial(200), 0),
            case("draw past its largest", "draw -", spatial(201), 2),
            case("page past --max-bytes", "page -", spatial(16), 1),
            case("page at its largest", "page - --links ..3", spatial(200), 0),
            case("page past its largest", "page -", spatial(201), 2),
            case("import past 1000 joints", "import -", urdf_chain(1001), 2),
            case("export past 1000 joints", "export -", arm(1001), 2),
            case(
                "verify --urdf past its budget",
                "verify --urdf - -k 100000",
                urdf_chain(200),
                1,
            ),
        ],
    );
}

#[test]
fn the_largest_accepted_inputs_stay_within_the_memory_ceiling() {
    let Some(bin) = std::env::var_os("DHOMEGA_RESOURCE_BIN") else {
        let _ = writeln!(
            std::io::stderr().lock(),
            "\n*** NOT RUN: the_largest_accepted_inputs_stay_within_the_memory_ceiling: \
             set DHOMEGA_RESOURCE_BIN to a release dhomega (as .ci/run does) to run it. ***"
        );
        return;
    };
    let bin = bin.to_str().expect("a UTF-8 path").to_owned();
    let many = "0,".repeat(29_999) + "0";
    check(
        &bin,
        &[
            case("the largest ω closed form", "derive -", spatial(27), 0),
            case(
                "its steps (refused past --max-bytes)",
                "derive - --steps",
                spatial(27),
                1,
            ),
            case("the steps of 26 links", "derive - --steps", spatial(26), 0),
            case("its Jacobians", "derive - --jacobian", spatial(25), 0),
            case("a symbolic chain", "derive -", symbolic(14), 0),
            case(
                "base frame past --max-terms",
                "derive - --frame base",
                planar(30),
                1,
            ),
            case(
                "the nested form of 100 000 links",
                "derive - --form nested",
                spatial(100_000),
                0,
            ),
            case("closed-form C", "codegen - --lang c", spatial(27), 0),
            case(
                "closed-form Python",
                "codegen - --lang python",
                symbolic(14),
                0,
            ),
            case(
                "nested C of 100 000 links",
                "codegen - --lang c --form nested",
                symbolic(100_000),
                0,
            ),
            case(
                "convert past --max-terms",
                "convert - --to modified",
                spatial(100_000),
                1,
            ),
            case("ops of 100 000 links", "ops -", spatial(100_000), 0),
            case("the dynamics of 8 links", "derive - --dynamics", arm(8), 0),
            case(
                "the regressor of 8 links",
                "derive - --regressor",
                arm(8),
                0,
            ),
            case("positions of 20 links", "derive - --position", arm(20), 0),
            case("velocities of 20 links", "derive - --velocity", arm(20), 0),
            case("import of 1000 joints", "import -", urdf_chain(1000), 0),
            case("export of 1000 joints", "export -", massive_arm(1000), 0),
            case(
                "eval of 30 000 links",
                &format!("eval - --theta {many} --rate {many}"),
                spatial(30_000),
                0,
            ),
        ],
    );
}

#[test]
fn the_measurement_sees_what_a_child_allocates() {
    // The checks above are only as good as the measurement: reading /dev/zero fills its
    // 64 MiB buffer, and that must show, so a child past 2 GiB would too.
    let bin = env!("CARGO_BIN_EXE_dhomega");
    let r = run(bin, &["derive", "/dev/zero"], None);
    assert!(r.peak_kb > 60 * 1024, "peak {} KB", r.peak_kb);
}

/// Issue 26, item 5: a user who raises `--max-bytes` (or `--max-terms`) past what memory
/// holds gets a clean error when an allocation fails, exit 1 with the size that could not be
/// had, not an abort (exit 134); nothing reaches standard output, and `-o` leaves no file.
#[test]
fn memory_that_runs_out_after_a_raised_limit_is_a_clean_error() {
    use std::os::unix::process::CommandExt;
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("chain-7.toml");
    std::fs::write(&input, chain_toml(7, Some(&[-90, 90, 90, 0]))).unwrap();
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    let target = out_dir.join("tau.json");
    for to_file in [false, true] {
        let mut command = Command::new(env!("CARGO_BIN_EXE_dhomega"));
        command.args([
            "derive",
            input.to_str().unwrap(),
            "--dynamics",
            "--format",
            "json",
            // Expanded: folded, its JSON would fit in the limit.
            "--no-compact",
            "--max-bytes",
            "100000000000",
        ]);
        if to_file {
            command.arg("-o").arg(&target);
        }
        // SAFETY: setrlimit is async-signal-safe and touches only the struct on this frame.
        unsafe {
            command.pre_exec(|| {
                let limit = libc::rlimit {
                    rlim_cur: 400 << 20,
                    rlim_max: 400 << 20,
                };
                if libc::setrlimit(libc::RLIMIT_AS, &limit) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let out = command.output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(out.stdout.is_empty());
        assert!(
            stderr.starts_with("error: out of memory: an allocation of ")
                && stderr.contains(" bytes (")
                && stderr.ends_with("or print fewer links (--links)\n"),
            "{stderr}"
        );
        let left: Vec<_> = std::fs::read_dir(&out_dir).unwrap().collect();
        assert!(left.is_empty(), "-o left {left:?}");
    }
}
