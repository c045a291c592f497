//! The run loop as a library (`forcelab_runtime::Simulation`), with real plugins from disk: a
//! scene advanced tick by tick writes the same `log.csv` as `forcelab run`; the channels read
//! between ticks are the log's rows; a reference set between ticks moves the controller; a
//! plugin's error mid-run ends the run with every row whole and `summary.json` saying so.

use forcelab_runtime::{RunError, RunOptions, Simulation};
use forcelab_tests::{forcelab_run, repo_path, require_plugins, Csv, TempDir};

fn open(scene: &std::path::Path, out: &std::path::Path) -> Simulation {
    require_plugins();
    let scene = forcelab_scene::load_scene(scene).expect("scene loads");
    let options = RunOptions {
        out_dir: Some(out.to_path_buf()),
        search: None,
    };
    Simulation::open(scene, &options).expect("the run opens")
}

#[test]
fn a_run_advanced_tick_by_tick_writes_the_log_of_forcelab_run() {
    let dir = TempDir::new("simulation-api-bytes");
    let scene = repo_path("scenes/demo/arm_press.toml");
    let (code, _, stderr) = forcelab_run(&scene, &dir.join("cli"));
    assert_eq!(code, Some(0), "{stderr}");

    let mut sim = open(&scene, &dir.join("lib"));
    let names: Vec<String> = sim.channel_names().map(str::to_string).collect();
    let time_column = names.iter().position(|n| n == "time_s").expect("time_s");
    let mut rows = Vec::new();
    while sim.step().expect("no error") {
        rows.push(sim.row().to_vec());
        assert_eq!(sim.ticks() as usize, rows.len());
    }
    assert!(sim.is_finished());
    assert_eq!(sim.ticks(), sim.tick_count());
    let report = sim.finish().expect("outputs written");
    assert_eq!(report.summary.status, "ok");
    assert_eq!(report.summary.control_ticks, rows.len() as u64);

    let cli = std::fs::read(dir.join("cli/log.csv")).expect("cli log");
    let lib = std::fs::read(dir.join("lib/log.csv")).expect("library log");
    assert!(
        cli == lib,
        "log.csv differs between forcelab run and Simulation"
    );
    // The rows read between ticks are the log's rows.
    let log = Csv::read(&dir.join("lib/log.csv"));
    assert_eq!(log.header, names);
    assert_eq!(log.rows.len(), rows.len());
    for (read, written) in rows.iter().zip(&log.rows) {
        assert_eq!(read[time_column], written[time_column]);
        for (a, b) in read.iter().zip(written) {
            assert!(a == b || (a.is_nan() && b.is_nan()), "{a} vs {b}");
        }
    }
    // The summaries agree but for the wall-clock keys.
    let summary = |d: &str| {
        let mut v = forcelab_tests::read_summary(&dir.join(d));
        for key in ["wall_time_s", "real_time_factor", "controller_step_wall_s"] {
            v.as_object_mut().expect("object").remove(key);
        }
        v
    };
    assert_eq!(summary("cli"), summary("lib"));
    assert!(dir.join("lib/manifest.json").is_file());
}

#[test]
fn a_reference_set_between_ticks_moves_the_press() {
    let dir = TempDir::new("simulation-api-reference");
    let scene = repo_path("scenes/demo/arm_press.toml");
    let mut sim = open(&scene, &dir.join("run"));
    // The tool is lowered onto the block by the ramp of q_j2 (0.35 -> 0.3265 rad by 1.5 s).
    assert!(sim.run_until(1.8).expect("no error"));
    assert!((sim.time_s() - 1.8).abs() < sim.scene().timing.control_period_s);
    let before_n = sim.channel("true_contact_force_n").expect("column");
    assert!(before_n > 1.0, "pressing at 1.8 s: {before_n} N");
    let held_rad = sim.channel("ref_q_j2").expect("column");
    assert!((held_rad - 0.3265).abs() < 1e-12, "{held_rad}");
    // 2 mrad further down: the joint PD presses harder.
    sim.set_reference("q_j2", held_rad - 0.002)
        .expect("the scene's reference");
    let unknown = sim.set_reference("no_such_reference", 1.0);
    assert!(
        matches!(&unknown, Err(RunError::UnknownReference { name, .. }) if name == "no_such_reference"),
        "{unknown:?}"
    );
    assert_eq!(sim.channel("no_such_column"), None);
    while sim.step().expect("no error") {}
    assert_eq!(
        sim.channel("ref_q_j2"),
        Some(held_rad - 0.002),
        "the reference holds its new value to the end"
    );
    let report = sim.finish().expect("outputs");
    assert_eq!(report.summary.status, "ok");
    let log = Csv::read(&dir.join("run/log.csv"));
    let force = log.col("true_contact_force_n");
    let last_n = force[force.len() - 1];
    assert!(
        last_n > before_n + 5.0,
        "a reference 2 mrad lower presses harder: {before_n} N -> {last_n} N"
    );
}

#[test]
fn an_error_mid_run_ends_the_run_with_its_rows_and_summary() {
    let dir = TempDir::new("simulation-api-error");
    let text = forcelab_tests::beam_scene(
        "faulty",
        0.1,
        0.0,
        "[controller]\nplugin = \"test_faults\"\n\n[controller.params]\nmode = \"error\"\nat_tick = 20\n",
    );
    let scene = dir.write("faulty.toml", &text);
    let mut sim = open(&scene, &dir.join("run"));
    let mut ticks = 0;
    let error = loop {
        match sim.step() {
            Ok(true) => ticks += 1,
            Ok(false) => panic!("the run ended without the plugin's error"),
            Err(error) => break error,
        }
    };
    assert!(matches!(error, RunError::Host(_)), "{error}");
    assert!(error.to_string().contains("tick 20"), "{error}");
    assert_eq!(ticks, 20);
    assert!(sim.is_finished());
    assert!(!sim.step().expect("a finished run does nothing"));
    let report = sim.finish().expect("outputs written");
    assert_eq!(report.summary.status, "error");
    assert_eq!(report.summary.control_ticks, 20);
    assert!(report
        .summary
        .error
        .as_deref()
        .is_some_and(|e| e.contains("tick 20")));
    let summary = forcelab_tests::read_summary(&dir.join("run"));
    assert_eq!(summary["status"], "error");
    // The 20 finished ticks are in the log, each row whole; the failed tick has none.
    let log = Csv::read(&dir.join("run/log.csv"));
    assert_eq!(log.rows.len(), 20);
    assert!(log.rows.iter().all(|r| r.len() == log.header.len()));
}

/// Mean of column `name` over the rows with `from_s <= time_s < to_s`.
fn mean_between(log: &Csv, name: &str, from_s: f64, to_s: f64) -> f64 {
    let (t, v) = (log.col("time_s"), log.col(name));
    let picked: Vec<f64> = t
        .iter()
        .zip(&v)
        .filter(|(t, _)| (from_s..to_s).contains(*t))
        .map(|(_, v)| *v)
        .collect();
    picked.iter().sum::<f64>() / picked.len() as f64
}

#[test]
fn a_declared_parameter_set_between_ticks_changes_the_law_from_that_tick() {
    use forcelab_runtime::HostError;
    use forcelab_sdk::ParamValue;
    let dir = TempDir::new("simulation-api-param");
    let scene = repo_path("scenes/volpe/integral_force.toml");
    // Fig. 13's integral control holds 10 N; at 1.0 s the program doubles K_fi.
    let mut base = open(&scene, &dir.join("base"));
    while base.step().expect("no error") {}
    let base_report = base.finish().expect("outputs");
    assert!(base_report.summary.param_changes.is_empty());

    let mut sim = open(&scene, &dir.join("tuned"));
    assert!(sim.run_until(1.0).expect("no error"));
    let tick = sim.ticks();
    sim.set_param("kfi_1_s", ParamValue::Number(45.0))
        .expect("a gain may change");
    // Refusals change nothing and the run goes on.
    let refused = |r: Result<(), RunError>| match r {
        Err(RunError::Host(HostError::ParamRefused { reason, .. })) => reason,
        other => panic!("expected a refusal, got {other:?}"),
    };
    let why = refused(sim.set_param("kfi_1s", ParamValue::Number(1.0)));
    assert!(why.contains("did you mean `kfi_1_s`"), "{why}");
    let why = refused(sim.set_param("kfi_1_s", ParamValue::Number(-1.0)));
    assert!(why.contains(">= 0"), "{why}");
    let why = refused(sim.set_param("mode", ParamValue::Text("proportional".into())));
    assert!(why.contains("fixed at create"), "{why}");
    while sim.step().expect("no error") {}
    let report = sim.finish().expect("outputs");
    assert_eq!(report.summary.status, "ok");
    let changes = &report.summary.param_changes;
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert_eq!(
        (changes[0].tick, changes[0].name.as_str()),
        (tick, "kfi_1_s")
    );
    let summary = forcelab_tests::read_summary(&dir.join("tuned"));
    assert_eq!(summary["param_changes"][0]["value"], 45.0);
    assert_eq!(summary["param_changes"][0]["tick"], tick);

    let (base_log, tuned_log) = (
        Csv::read(&dir.join("base/log.csv")),
        Csv::read(&dir.join("tuned/log.csv")),
    );
    // The header and the ticks before the change are the untouched run's, byte for byte.
    let text = |d: &str| std::fs::read_to_string(dir.join(d).join("log.csv")).expect("log");
    let (base_text, tuned_text) = (text("base"), text("tuned"));
    let lines_before = 1 + tick as usize;
    let same = base_text
        .lines()
        .zip(tuned_text.lines())
        .take_while(|(a, b)| a == b)
        .count();
    assert_eq!(
        same, lines_before,
        "the first differing line is the change's tick"
    );
    // After the 10 N -> 20 N step at 1.3 s, twice K_fi reaches 20 N sooner.
    let (base_n, tuned_n) = (
        mean_between(&base_log, "force_measured_n", 1.3, 1.4),
        mean_between(&tuned_log, "force_measured_n", 1.3, 1.4),
    );
    assert!(
        tuned_n > base_n + 0.5,
        "K_fi 22.5 -> 45 1/s: mean force over 1.3-1.4 s {base_n:.2} N -> {tuned_n:.2} N"
    );
    let final_n = mean_between(&tuned_log, "force_measured_n", 2.3, 2.5);
    assert!((final_n - 20.0).abs() < 1.0, "held {final_n:.2} N");
}

#[test]
fn a_plugin_without_set_param_refuses_parameter_changes() {
    use forcelab_runtime::HostError;
    use forcelab_sdk::ParamValue;
    let dir = TempDir::new("simulation-api-no-set-param");
    // arm_press on the C joint PD (ABI 1.3, its descriptor's set_param NULL).
    let text = std::fs::read_to_string(repo_path("scenes/demo/arm_press.toml")).expect("scene");
    let head = text.split("[controller]").next().expect("head");
    let urdf = repo_path("robots/dd_arm_ii/dd_arm_ii.urdf");
    let head = head.replace(
        "../../robots/dd_arm_ii/dd_arm_ii.urdf",
        &urdf.to_string_lossy(),
    );
    let scene = dir.write(
        "c_hold.toml",
        &format!(
            "{head}[controller]\nplugin = \"c_joint_pd\"\n\n[controller.params]\nkp = 300.0\n"
        ),
    );
    let mut sim = open(&scene, &dir.join("run"));
    assert!(sim.step().expect("no error"));
    match sim.set_param("kp", ParamValue::Number(10.0)) {
        Err(RunError::Host(HostError::ParamRefused { reason, .. })) => {
            assert!(reason.contains("has no set_param"), "{reason}")
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    assert!(sim.step().expect("the run goes on"));
}
