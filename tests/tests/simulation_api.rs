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
