//! Supervised runs: `forcelab run` (and `check`) do the simulation in a child process and
//! survive whatever the plugin does. Each fault of the `test_faults` plugin
//! (`controllers/test_faults`) is run through the built binary, and each test asserts the exit
//! status, `summary.json`'s status and error text, that `log.csv` parses with every row whole,
//! and that `plot.png` exists. Covered: a segfault in `create` (run and check) and in `step`,
//! abort, `exit(0)`, `exit(3)`, a C++ exception, a stack overflow, a 100 GB allocation, a hung
//! step (`controller.max_step_ms`, `--timeout`), a `create` that never returns, a slow step, the wall-clock limits
//! (`--timeout`, `safety.max_wall_s`), SIGINT and SIGTERM sent to a real run, a second SIGINT
//! while a step hangs, the exit statuses of errors and bad input, and `--in-process`.
//!
//! Every row of a tick the plugin returned from reaches the file before its next step, so a
//! crash at tick 300 leaves exactly 300 rows, however fast the run; the hangs start early
//! (tick 20) and the signals go once the log holds those rows, so that no test races the
//! machine's speed.

use forcelab_tests::{
    beam_scene, binary_path, read_summary, repo_root, require_plugins, Csv, TempDir,
};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The beam rig at 1 kHz for `duration_s` under `test_faults` with `params` (lines of
/// `[controller.params]`); `controller` goes into `[controller]`, `tail` after the params.
fn scene(duration_s: f64, controller: &str, params: &str, tail: &str) -> String {
    beam_scene(
        "supervised",
        duration_s,
        0.0,
        &format!(
            "[controller]\nplugin = \"test_faults\"\n{controller}\n\n[controller.params]\n{params}\n\n{tail}"
        ),
    )
}

/// A fault at tick 300 (unpaced: the rows before it are kept however fast the run goes).
fn fault(mode: &str, extra: &str) -> String {
    scene(
        2.0,
        "",
        &format!("mode = \"{mode}\"\nat_tick = 300\n{extra}"),
        "",
    )
}

/// A step that hangs from tick 20, the steps before it paced at 1 ms.
fn hang(controller: &str, duration_s: f64) -> String {
    scene(
        duration_s,
        controller,
        "mode = \"hang\"\nat_tick = 20\npace_ms = 1.0",
        "",
    )
}

/// Waits until `out/log.csv` holds at least `rows` rows.
fn wait_for_rows(out: &Path, rows: usize) {
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let lines = std::fs::read(out.join("log.csv"))
            .map(|t| t.iter().filter(|&&b| b == b'\n').count())
            .unwrap_or(0);
        if lines > rows {
            return;
        }
        assert!(
            Instant::now() < deadline,
            "log.csv never reached {rows} rows"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// What one command did.
struct Ran {
    code: Option<i32>,
    signal: Option<i32>,
    stdout: String,
    stderr: String,
    out: PathBuf,
}

impl Ran {
    fn of(output: &Output, out: PathBuf) -> Self {
        use std::os::unix::process::ExitStatusExt;
        Self {
            code: output.status.code(),
            signal: output.status.signal(),
            stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
            out,
        }
    }
}

/// The `forcelab` command with `args`, run from the repository root.
fn command(args: &[&std::ffi::OsStr]) -> Command {
    require_plugins();
    let mut command = Command::new(binary_path());
    command
        .args(args)
        .current_dir(repo_root())
        .env_remove("FORCELAB_PLUGIN_PATH")
        .env_remove("FORCELAB_IN_PROCESS");
    command
}

/// `forcelab run SCENE --out DIR/out --quiet ARGS...` on `text`.
fn run(dir: &TempDir, text: &str, args: &[&str]) -> Ran {
    let (scene, out) = (dir.write("scene.toml", text), dir.join("out"));
    let mut all = vec![
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ];
    all.extend(args.iter().map(std::ffi::OsStr::new));
    let output = command(&all)
        .output()
        .unwrap_or_else(|e| panic!("cannot run forcelab: {e}"));
    Ran::of(&output, out)
}

/// Asserts the exit status, the summary's status and the parts of its error (which stderr
/// carries too), a whole `log.csv` and a `plot.png`; returns the summary and the log.
fn assert_end(ran: &Ran, code: i32, status: &str, parts: &[&str]) -> (serde_json::Value, Csv) {
    assert_eq!(ran.code, Some(code), "exit status; stderr:\n{}", ran.stderr);
    let summary = read_summary(&ran.out);
    assert_eq!(summary["status"], status, "{summary}");
    let error = summary["error"].as_str().unwrap_or_default();
    for part in parts {
        assert!(
            error.contains(part),
            "summary error lacks `{part}`: {error}"
        );
        assert!(
            ran.stderr.contains(part),
            "stderr lacks `{part}`:\n{}",
            ran.stderr
        );
    }
    let log = assert_whole_log(&ran.out);
    assert!(
        ran.out.join("plot.png").is_file(),
        "no plot.png; stderr:\n{}",
        ran.stderr
    );
    (summary, log)
}

/// `log.csv` ends with a newline and every row has a number per column (`Csv::read` checks).
fn assert_whole_log(out: &Path) -> Csv {
    let text = std::fs::read(out.join("log.csv")).expect("log.csv");
    assert_eq!(text.last(), Some(&b'\n'), "log.csv ends in a torn row");
    let log = Csv::log(out);
    assert!(!log.rows.is_empty(), "log.csv has no rows");
    log
}

/// The number in `after tick N` of an error.
fn tick_named(error: &str) -> u64 {
    let rest = error
        .split("after tick ")
        .nth(1)
        .unwrap_or_else(|| panic!("no `after tick` in: {error}"));
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().unwrap_or_else(|e| panic!("{error}: {e}"))
}

/// A crash at tick 300 in step: exit 3, status crashed, the signal or exit status and the
/// plugin named with the last row (tick 299, the summary agreeing), all 300 rows kept whole.
fn assert_crash_in_step(mode: &str, extra: &str, parts: &[&str]) -> Ran {
    let dir = TempDir::new(mode);
    let ran = run(&dir, &fault(mode, extra), &[]);
    let mut all = vec!["controller `test_faults`", "libtest_faults"];
    all.extend_from_slice(parts);
    let (summary, log) = assert_end(&ran, 3, "crashed", &all);
    let error = summary["error"].as_str().unwrap_or_default();
    assert_eq!(tick_named(error), 299, "{error}");
    assert!(error.contains("the last row of log.csv"), "{error}");
    assert_eq!(log.rows.len(), 300, "every tick before the fault at 300");
    assert_eq!(summary["control_ticks"], 300, "{summary}");
    let time_s = summary["sim_time_s"].as_f64().unwrap_or(f64::NAN);
    assert!((time_s - 0.3).abs() < 1e-9, "{summary}");
    ran
}

// ---- crashes --------------------------------------------------------------------------------

#[test]
fn segfault_in_step_is_a_crash_that_keeps_whole_rows() {
    assert_crash_in_step("segfault", "", &["SIGSEGV", "invalid memory access"]);
}

#[test]
fn abort_in_step_is_a_crash() {
    assert_crash_in_step("abort", "", &["SIGABRT"]);
}

#[test]
fn exit_0_from_the_plugin_is_a_crash_not_success() {
    assert_crash_in_step(
        "exit",
        "",
        &["exited with status 0 before the run finished", "exit()"],
    );
}

#[test]
fn exit_3_from_the_plugin_is_a_crash() {
    assert_crash_in_step("exit", "exit_code = 3", &["exited with status 3"]);
}

// With forcelab's stderr not a terminal (as here), the error quotes the runtime's last words.

#[test]
fn a_cpp_exception_through_the_abi_is_a_crash() {
    assert_crash_in_step(
        "cpp_exception",
        "",
        &[
            "SIGABRT",
            "it said: fatal runtime error: Rust cannot catch foreign exceptions",
        ],
    );
}

#[test]
fn a_stack_overflow_is_a_crash() {
    assert_crash_in_step(
        "stack_overflow",
        "",
        &["SIGABRT", "has overflowed its stack"],
    );
}

#[test]
fn a_100_gb_allocation_is_a_crash() {
    assert_crash_in_step(
        "huge_alloc",
        "",
        &["SIGABRT", "memory allocation of 100000000000 bytes failed"],
    );
}

#[test]
fn a_create_that_never_returns_is_stopped_at_the_setup_deadline() {
    let dir = TempDir::new("hang_create");
    let text = scene(1.0, "", "mode = \"hang\"\nin_create = true", "");
    let started = Instant::now();
    let ran = run(&dir, &text, &[]);
    let waited = started.elapsed();
    assert_eq!(ran.code, Some(4), "{}", ran.stderr);
    // 30 s (SETUP_DEADLINE_MIN, above the default 10 s step deadline) + the 1 s grace.
    assert!(waited >= Duration::from_secs(31), "{waited:?}");
    let summary = read_summary(&ran.out);
    assert_eq!(summary["status"], "timeout");
    let error = summary["error"].as_str().unwrap_or_default();
    for part in [
        "controller `test_faults`",
        "did not finish the run's setup",
        "within 30 s",
        "SIGKILL",
    ] {
        assert!(error.contains(part), "`{part}` not in: {error}");
    }
}

#[test]
fn segfault_in_create_is_a_crash_of_run_and_of_check() {
    let dir = TempDir::new("segfault_create");
    let text = scene(1.0, "", "mode = \"segfault\"\nin_create = true", "");
    let ran = run(&dir, &text, &[]);
    assert_eq!(ran.code, Some(3), "{}", ran.stderr);
    let summary = read_summary(&ran.out);
    assert_eq!(summary["status"], "crashed");
    let error = summary["error"].as_str().unwrap_or_default();
    for part in [
        "SIGSEGV",
        "controller `test_faults`",
        "libtest_faults",
        "while setting the run up",
    ] {
        assert!(error.contains(part), "`{part}` not in: {error}");
    }
    // The plugin died before the run began: no log to keep, none to plot.
    assert!(!ran.out.join("log.csv").exists() && !ran.out.join("plot.png").exists());
    // Named by its path in the scene, it is still named by its descriptor's name.
    let lib = forcelab_tests::profile_dir().join(forcelab_tests::plugin_file("test_faults"));
    let by_path = text.replace(
        "plugin = \"test_faults\"",
        &format!("plugin = {:?}", lib.display().to_string()),
    );
    let ran = run(&dir, &by_path, &[]);
    let error = read_summary(&ran.out)["error"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert!(
        error.contains(&format!("controller `test_faults` ({})", lib.display())),
        "{error}"
    );

    let scene = dir.join("scene.toml");
    let output = command(&["check".as_ref(), scene.as_os_str()])
        .output()
        .expect("forcelab check");
    let check = Ran::of(&output, PathBuf::new());
    assert_eq!(check.code, Some(3), "check survives: {}", check.stderr);
    assert!(
        check.stderr.contains("check of") && check.stderr.contains("SIGSEGV"),
        "{}",
        check.stderr
    );
}

// ---- watchdogs ------------------------------------------------------------------------------

#[test]
fn a_hung_step_is_killed_after_max_step_ms_and_the_grace() {
    let dir = TempDir::new("hang");
    let text = hang("max_step_ms = 50", 2.0);
    let started = Instant::now();
    let ran = run(&dir, &text, &[]);
    let (summary, _) = assert_end(
        &ran,
        4,
        "timeout",
        &[
            "controller `test_faults`",
            "did not return from step",
            "controller.max_step_ms = 50 ms + 1 s grace",
            "after tick 19",
            "killed with SIGKILL",
        ],
    );
    assert_eq!(
        tick_named(summary["error"].as_str().unwrap_or_default()),
        19
    );
    assert_eq!(summary["control_ticks"], 20);
    assert!(started.elapsed() < Duration::from_secs(20));
}

#[test]
fn a_hung_step_without_any_limit_is_killed_at_the_default_deadline() {
    let dir = TempDir::new("hang_default");
    let started = Instant::now();
    let ran = run(&dir, &hang("", 2.0), &[]);
    let (summary, log) = assert_end(
        &ran,
        4,
        "timeout",
        &[
            "did not return from step",
            "the default step deadline 10 s, the larger of 10 s and 1000 control periods",
            "killed with SIGKILL",
            "after tick 19",
        ],
    );
    assert_eq!(log.rows.len(), 20);
    assert_eq!(summary["control_ticks"], 20);
    let manifest = forcelab_tests::read_manifest(&ran.out);
    assert_eq!(manifest["step_deadline_s"], 10.0);
    assert!(started.elapsed() >= Duration::from_secs(10));
}

#[test]
fn a_slow_step_ends_the_run_with_timeout_at_its_tick() {
    let dir = TempDir::new("slow");
    let text = scene(
        2.0,
        "max_step_ms = 30",
        "mode = \"slow\"\nat_tick = 300\nslow_ms = 100",
        "",
    );
    let ran = run(&dir, &text, &[]);
    let (summary, log) = assert_end(
        &ran,
        4,
        "timeout",
        &[
            "timeout at tick 300 (t = 0.300000 s)",
            "controller `test_faults`",
            "over controller.max_step_ms = 30 ms",
        ],
    );
    // The child stopped by itself: its summary is whole and its log has ticks 0..=299.
    assert_eq!(summary["control_ticks"], 300);
    assert_eq!(log.rows.len(), 300);
}

#[test]
fn wall_clock_limits_stop_the_run_at_a_tick() {
    let dir = TempDir::new("wall");
    let long = scene(30.0, "", "pace_ms = 1.0", "");
    let ran = run(&dir, &long, &["--timeout", "0.5"]);
    let (summary, log) = assert_end(
        &ran,
        4,
        "timeout",
        &["the run reached its wall-clock limit --timeout 0.5 s"],
    );
    assert_eq!(summary["control_ticks"], log.rows.len());

    let with_limit = scene(30.0, "", "pace_ms = 1.0", "[safety]\nmax_wall_s = 0.3\n");
    let ran = run(&dir, &with_limit, &[]);
    let (summary, log) = assert_end(&ran, 4, "timeout", &["over safety.max_wall_s = 0.3 s"]);
    assert_eq!(summary["control_ticks"], log.rows.len());
}

#[test]
fn timeout_kills_a_hung_step_without_max_step_ms() {
    let dir = TempDir::new("timeout_hang");
    let ran = run(&dir, &hang("", 2.0), &["--timeout", "0.5"]);
    assert_end(
        &ran,
        4,
        "timeout",
        &["did not stop within 2 s of its wall-clock limit --timeout 0.5 s"],
    );
}

// ---- signals --------------------------------------------------------------------------------

/// Starts `forcelab run` on `text` and returns once the run has begun (its manifest is
/// written) and gone on for `after`.
fn start_run(dir: &TempDir, text: &str, after: Duration) -> (Child, PathBuf) {
    let (scene, out) = (dir.write("scene.toml", text), dir.join("out"));
    let child = command(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .expect("forcelab run");
    let deadline = Instant::now() + Duration::from_secs(20);
    while !out.join("manifest.json").exists() {
        assert!(Instant::now() < deadline, "the run never started");
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(after);
    (child, out)
}

fn send(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
}

/// SIGINT or SIGTERM to a running `forcelab run`: the run stops at the next tick, writes
/// everything, and exits 128 + the signal.
fn interrupt(signal: &str, code: i32) {
    let dir = TempDir::new(signal);
    let (child, out) = start_run(
        &dir,
        &scene(30.0, "", "pace_ms = 1.0", ""),
        Duration::from_millis(300),
    );
    send(&child, signal);
    let output = child.wait_with_output().expect("wait");
    let ran = Ran::of(&output, out);
    let (summary, log) = assert_end(
        &ran,
        code,
        "interrupted",
        &[&format!("interrupted by SIG{signal}")],
    );
    let time_s = summary["sim_time_s"].as_f64().unwrap_or(f64::NAN);
    assert!(time_s > 0.0 && time_s < 30.0, "{summary}");
    assert_eq!(summary["stopped_early"], true);
    // The child flushed its whole log: one row per tick run.
    assert_eq!(summary["control_ticks"], log.rows.len());
}

#[test]
fn sigint_stops_a_run_at_the_next_tick() {
    interrupt("INT", 130);
}

#[test]
fn sigterm_stops_a_run_at_the_next_tick() {
    interrupt("TERM", 143);
}

#[test]
fn a_second_sigint_kills_a_hung_run_and_keeps_whole_rows() {
    let dir = TempDir::new("second_sigint");
    // The step hangs from tick 20; the first SIGINT cannot be obeyed.
    let (child, out) = start_run(&dir, &hang("", 30.0), Duration::ZERO);
    wait_for_rows(&out, 20);
    send(&child, "INT");
    std::thread::sleep(Duration::from_millis(300));
    send(&child, "INT");
    let output = child.wait_with_output().expect("wait");
    let ran = Ran::of(&output, out);
    let (summary, _) = assert_end(
        &ran,
        130,
        "interrupted",
        &["interrupted by SIGINT, then killed with SIGKILL at a second signal"],
    );
    assert_eq!(
        tick_named(summary["error"].as_str().unwrap_or_default()),
        19
    );
}

#[test]
fn sigterm_to_a_hung_run_ends_it_after_the_grace_with_its_rows() {
    let dir = TempDir::new("term_hung");
    // What `timeout 60 forcelab run` does to a step that never returns.
    let (child, out) = start_run(&dir, &hang("", 30.0), Duration::ZERO);
    wait_for_rows(&out, 20);
    let sent = Instant::now();
    send(&child, "TERM");
    let output = child.wait_with_output().expect("wait");
    let waited = sent.elapsed();
    let ran = Ran::of(&output, out);
    let (summary, log) = assert_end(
        &ran,
        143,
        "interrupted",
        &[
            "interrupted by SIGTERM",
            "did not reach the end of its tick within 2 s",
            "killed with SIGKILL",
            "after tick 19",
        ],
    );
    assert_eq!(log.rows.len(), 20);
    assert_eq!(summary["control_ticks"], 20);
    assert!(
        waited >= Duration::from_secs(2) && waited < Duration::from_secs(15),
        "{waited:?}"
    );
}

// ---- exit statuses and the in-process mode ----------------------------------------------------

#[test]
fn exit_statuses_tell_errors_from_bad_input() {
    let dir = TempDir::new("statuses");
    let error = run(&dir, &fault("error", ""), &[]);
    let (summary, _) = assert_end(&error, 1, "error", &["deliberate error at tick 300"]);
    assert_eq!(summary["control_ticks"], 300);
    let bad = run(&dir, &scene(1.0, "no_such_key = 1", "", ""), &[]);
    assert_eq!(bad.code, Some(2), "{}", bad.stderr);
    assert!(
        bad.stderr.contains("controller.no_such_key"),
        "{}",
        bad.stderr
    );
    let ok = run(&dir, &scene(0.05, "", "", ""), &[]);
    assert_eq!(ok.code, Some(0), "{}", ok.stderr);
    assert!(ok.stdout.contains("simulated in"), "{}", ok.stdout);
    assert!(
        !ok.stdout.contains('\u{1f}'),
        "reports stay between the processes"
    );
}

#[test]
fn a_report_lost_on_a_full_standard_output_is_a_failure() {
    let full = Path::new("/dev/full");
    if !full.exists() {
        return;
    }
    let dir = TempDir::new("dev_full");
    let scene = dir.write("scene.toml", &scene(0.05, "", "", ""));
    for in_process in [false, true] {
        let mut cmd = command(&["check".as_ref(), scene.as_os_str()]);
        if in_process {
            cmd.arg("--in-process");
        }
        let out = cmd
            .stdout(std::fs::File::create(full).expect("/dev/full"))
            .output()
            .expect("forcelab check");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(1),
            "in-process {in_process}: {stderr}"
        );
        assert!(
            stderr.contains("cannot write to standard output: No space left on device"),
            "{stderr}"
        );
    }
}

#[test]
fn in_process_keeps_a_single_process() {
    let dir = TempDir::new("in_process");
    // The child's checks work in-process too...
    let slow = scene(
        1.0,
        "max_step_ms = 30",
        "mode = \"slow\"\nat_tick = 20\nslow_ms = 100",
        "",
    );
    let ran = run(&dir, &slow, &["--in-process"]);
    assert_end(&ran, 4, "timeout", &["timeout at tick 20"]);
    // ...but nothing survives a crash: the segfault ends forcelab itself, as under gdb.
    let scene_path = dir.write(
        "crash.toml",
        &fault("segfault", "").replace("pace_ms = 1.0", ""),
    );
    let out = dir.join("crash_out");
    let output = command(&[
        "run".as_ref(),
        scene_path.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ])
    .env("FORCELAB_IN_PROCESS", "1")
    .output()
    .expect("forcelab run");
    let ran = Ran::of(&output, out);
    assert_eq!(
        ran.signal,
        Some(11),
        "killed by SIGSEGV: {:?} {}",
        ran.code,
        ran.stderr
    );
    assert!(!ran.out.join("summary.json").exists());
}

// ---- the runtime's side, through the library ------------------------------------------------

/// Stops the run after `after` ticks with `cause`; counts the hooks it sees.
struct Interrupter {
    after: u64,
    ticks: u64,
    cause: forcelab_runtime::Interruption,
    started: Option<String>,
    finished: Option<forcelab_runtime::RunStatus>,
}

impl forcelab_runtime::RunObserver for Interrupter {
    fn started(&mut self, manifest: &forcelab_runtime::Manifest) {
        self.started = Some(manifest.plugin_name.clone());
    }
    fn progress(&mut self, _sim_time_s: f64, _duration_s: f64) {
        self.ticks += 1;
    }
    fn should_stop(&self) -> bool {
        self.ticks >= self.after
    }
    fn finished(&mut self, summary: &forcelab_runtime::Summary) {
        self.finished = Some(summary.status);
    }
    fn interruption(&self) -> Option<forcelab_runtime::Interruption> {
        Some(self.cause.clone())
    }
}

#[test]
fn an_observers_interruption_ends_the_run_with_its_status() {
    use forcelab_runtime::{Interruption, RunError, RunStatus};
    let dir = TempDir::new("library");
    for (name, cause, status) in [
        (
            "signal",
            Interruption::Signal("SIGTERM".into()),
            RunStatus::Interrupted,
        ),
        (
            "limit",
            Interruption::Timeout("a test's limit".into()),
            RunStatus::Timeout,
        ),
    ] {
        let mut observer = Interrupter {
            after: 5,
            ticks: 0,
            cause,
            started: None,
            finished: None,
        };
        let text = scene(1.0, "", "", "");
        let result = forcelab_tests::run_scene_text(&dir, name, &text, &mut observer);
        match (&result, status) {
            (
                Err(RunError::Interrupted {
                    signal,
                    ticks,
                    time_s,
                }),
                RunStatus::Interrupted,
            ) => {
                assert_eq!((signal.as_str(), *ticks), ("SIGTERM", 5));
                assert!((time_s - 5e-3).abs() < 1e-12, "{time_s}");
            }
            (Err(RunError::Timeout { tick, what, .. }), RunStatus::Timeout) => {
                assert_eq!((*tick, what.as_str()), (4, "a test's limit"));
            }
            _ => panic!("{name}: {result:?}"),
        }
        assert_eq!(result.as_ref().err().map(RunError::status), Some(status));
        assert_eq!(observer.started.as_deref(), Some("test_faults"));
        assert_eq!(observer.finished, Some(status));
        let summary = read_summary(&dir.join(name));
        assert_eq!(summary["status"], status.as_str());
        assert_eq!(summary["stopped_early"], true);
        assert_eq!(Csv::log(&dir.join(name)).rows.len(), 5);
    }
}
