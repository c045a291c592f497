//! `forcelab sweep`: a seven-variant sweep of the beam rig under `test_faults` (two ok runs, a
//! segfault, a plugin error, an invalid negative stiffness, a hung step stopped by
//! `controller.max_step_ms` and a mode the plugin refuses), run through the built binary.
//! Checked: sweep.csv's rows and statuses, that each `runs/<id>/scene.toml` re-runs alone
//! with a byte-identical `log.csv` and the same summary (apart from wall-time fields), that
//! `--jobs 1`, `--jobs 2` and both halves of `--shard K/2` write identical logs, that
//! `--resume` skips complete variants and re-runs an incomplete one, and that an axis naming
//! an unknown key is refused at its line before anything runs. A 2 × 2 grid with a group axis
//! and a `[plot]`: its two shards merged by `forcelab sweep merge` give the unsharded
//! `results_sha256` and `sweep.csv` (wall-clock columns aside); one shard alone names the
//! missing variants; a shard of another sweep file is refused.

use forcelab_tests::{forcelab, repo_path, TempDir};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// The base scene: the beam rig holding still under `test_faults`, against the aluminium
/// block; its URDF path is relative (`../robot/beam_rig.urdf`).
const BASE: &str = r#"name = "sweep_base"
duration_s = 0.15
seed = 2

[timing]
control_rate_hz = 1000.0

[robot]
urdf = "../robot/beam_rig.urdf"
contact_links = ["tip"]

[robot.initial_q]
beam_joint = -0.2

[environment]
preset = "aluminium"
stiffness_n_m = 2.0e6
surface_point_m = [0.4, 0.0, 0.0]
surface_normal = [0.0, -1.0, 0.0]

[controller]
plugin = "test_faults"
max_step_ms = 200.0

[controller.params]
mode = "ok"
"#;

/// Zipped axes: the fault mode and the block's stiffness (zip may repeat a value).
const SWEEP: &str = r#"# seven variants, zipped
base = "base/base.toml"
combine = "zip"

[[axis]]
key = "controller.params.mode"
values = ["ok", "ok", "segfault", "error", "ok", "hang", "bogus"]

[[axis]]
key = "environment.stiffness_n_m"
values = [2.0e6, 1.0e6, 2.0e6, 2.0e6, -1.0, 2.0e6, 2.0e6]
"#;

/// The ids in variant order, and their expected statuses.
const EXPECTED: [(&str, &str); 7] = [
    ("mode-ok__stiffness_n_m-2000000", "ok"),
    ("mode-ok__stiffness_n_m-1000000", "ok"),
    ("mode-segfault__stiffness_n_m-2000000", "crashed"),
    ("mode-error__stiffness_n_m-2000000", "error"),
    ("mode-ok__stiffness_n_m--1", "invalid"),
    ("mode-hang__stiffness_n_m-2000000", "timeout"),
    ("mode-bogus__stiffness_n_m-2000000", "invalid"),
];

/// The variants that ran to a deterministic end (the crash's log ends at its last flush).
const DETERMINISTIC: [usize; 3] = [0, 1, 3];

/// A temporary directory with `robot/beam_rig.urdf`, `base/base.toml` and `sweep.toml`.
fn setup(label: &str, sweep: &str) -> (TempDir, PathBuf) {
    let dir = TempDir::new(label);
    std::fs::create_dir_all(dir.join("robot")).expect("robot/");
    std::fs::create_dir_all(dir.join("base")).expect("base/");
    std::fs::copy(
        repo_path("robots/beam_rig/beam_rig.urdf"),
        dir.join("robot/beam_rig.urdf"),
    )
    .expect("the beam rig's URDF");
    dir.write("base/base.toml", BASE);
    let sweep = dir.write("sweep.toml", sweep);
    (dir, sweep)
}

/// `forcelab sweep SWEEP --out OUT --quiet` and `extra`; returns (exit code, stdout, stderr).
fn sweep(file: &Path, out: &Path, extra: &[&str]) -> (Option<i32>, String, String) {
    let mut args: Vec<&OsStr> = vec![
        OsStr::new("sweep"),
        file.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--quiet"),
    ];
    args.extend(extra.iter().map(OsStr::new));
    let o = forcelab(&args);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The bytes of `runs/<id>/log.csv` under `out`.
fn log(out: &Path, id: &str) -> Vec<u8> {
    let path = out.join("runs").join(id).join("log.csv");
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `summary.json` without its wall-time fields.
fn summary(dir: &Path) -> serde_json::Value {
    let mut s = forcelab_tests::read_summary(dir);
    for key in ["wall_time_s", "real_time_factor", "controller_step_wall_s"] {
        s.as_object_mut().expect("an object").remove(key);
    }
    s
}

/// A CSV file of text cells (quoted cells may hold commas and doubled quotes).
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Self {
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines().map(cells);
        let header = lines.next().expect("a header line");
        let rows: Vec<Vec<String>> = lines.collect();
        assert!(rows.iter().all(|r| r.len() == header.len()), "{text}");
        Self { header, rows }
    }
}

/// The cells of one CSV line.
fn cells(line: &str) -> Vec<String> {
    let (mut out, mut cell, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cell)),
            _ => cell.push(c),
        }
    }
    out.push(cell);
    out
}

/// The cells of column `name`.
fn column(csv: &Table, name: &str) -> Vec<String> {
    let i = csv
        .header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}: {:?}", csv.header));
    csv.rows.iter().map(|r| r[i].clone()).collect()
}

#[test]
fn a_sweep_runs_every_variant_and_records_each_outcome() {
    let (dir, file) = setup("sweep", SWEEP);
    let a = dir.join("a");
    let (code, stdout, stderr) = sweep(&file, &a, &["--jobs", "2"]);
    assert_eq!(code, Some(1), "not every variant is ok\n{stdout}\n{stderr}");
    assert!(stdout.contains("7 variants: 6 ran, 0 skipped"), "{stdout}");
    let csv = Table::read(&a.join("sweep.csv"));
    let ids = column(&csv, "id");
    let statuses = column(&csv, "status");
    let want: Vec<(&str, &str)> = EXPECTED.to_vec();
    let got: Vec<(&str, &str)> = ids
        .iter()
        .map(String::as_str)
        .zip(statuses.iter().map(String::as_str))
        .collect();
    assert_eq!(got, want);
    let errors = column(&csv, "error");
    assert!(errors[0].is_empty() && errors[1].is_empty(), "{errors:?}");
    assert!(errors[2].contains("SIGSEGV"), "{}", errors[2]);
    assert!(!errors[3].is_empty());
    assert!(
        errors[4].contains("environment.stiffness_n_m"),
        "{}",
        errors[4]
    );
    assert_eq!(
        column(&csv, "environment.stiffness_n_m")[1],
        "1000000",
        "axis columns carry the values"
    );
    assert!(column(&csv, "peak_contact_force_n")[0]
        .parse::<f64>()
        .is_ok());
    assert!(column(&csv, "run_wall_s")[0].parse::<f64>().unwrap() > 0.0);
    assert!(a
        .join("runs")
        .join(EXPECTED[4].0)
        .join("scene.toml")
        .is_file());

    // Every resolved scene re-runs alone, from another directory, to the same log.
    let alone = dir.join("alone");
    for i in DETERMINISTIC {
        let id = EXPECTED[i].0;
        let scene = a.join("runs").join(id).join("scene.toml");
        let out = alone.join(id);
        let o = forcelab(&[
            OsStr::new("run"),
            scene.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
            OsStr::new("--quiet"),
        ]);
        let want = if EXPECTED[i].1 == "ok" { 0 } else { 1 };
        assert_eq!(
            o.status.code(),
            Some(want),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(
            std::fs::read(out.join("log.csv")).unwrap(),
            log(&a, id),
            "{id}"
        );
        assert_eq!(summary(&out), summary(&a.join("runs").join(id)), "{id}");
    }

    // --jobs 1, and the two shards, give the same logs.
    let b = dir.join("b");
    assert_eq!(sweep(&file, &b, &["--jobs", "1"]).0, Some(1));
    let shards = dir.join("shards");
    let (_, one, _) = sweep(&file, &shards, &["--shard", "1/2"]);
    let (_, two, _) = sweep(&file, &shards, &["--shard", "2/2"]);
    assert!(
        one.contains("4 variants") && two.contains("3 variants"),
        "{one}\n{two}"
    );
    let first = Table::read(&shards.join("sweep.shard-1-of-2.csv"));
    assert_eq!(
        column(&first, "id"),
        [EXPECTED[0].0, EXPECTED[2].0, EXPECTED[4].0, EXPECTED[6].0]
    );
    for i in DETERMINISTIC {
        let id = EXPECTED[i].0;
        assert_eq!(log(&b, id), log(&a, id), "--jobs 1 vs --jobs 2: {id}");
        assert_eq!(log(&shards, id), log(&a, id), "shard vs whole: {id}");
        assert_eq!(
            summary(&b.join("runs").join(id)),
            summary(&a.join("runs").join(id))
        );
    }

    // --resume skips what is complete and re-runs what is not.
    let (code, stdout, _) = sweep(&file, &a, &["--resume"]);
    assert_eq!(code, Some(1));
    assert!(stdout.contains("7 variants: 0 ran, 6 skipped"), "{stdout}");
    let resumed = Table::read(&a.join("sweep.csv"));
    assert_eq!(column(&resumed, "status"), statuses);
    assert_eq!(column(&resumed, "error"), errors);
    assert!(column(&resumed, "run_wall_s")[0].parse::<f64>().is_ok());
    std::fs::remove_file(a.join("runs").join(EXPECTED[1].0).join("summary.json")).unwrap();
    let (_, stdout, _) = sweep(&file, &a, &["--resume"]);
    assert!(stdout.contains("7 variants: 1 ran, 5 skipped"), "{stdout}");
    assert_eq!(log(&a, EXPECTED[1].0), log(&b, EXPECTED[1].0));
}

#[test]
fn an_axis_naming_an_unknown_key_is_refused_before_anything_runs() {
    let bad = SWEEP.replace("environment.stiffness_n_m", "environment.stifness_n_m");
    let (dir, file) = setup("sweep-unknown", &bad);
    let out = dir.join("out");
    let (code, stdout, stderr) = sweep(&file, &out, &[]);
    assert_eq!(code, Some(2), "{stdout}\n{stderr}");
    assert!(
        stderr.contains("sweep.toml:10:7: `environment.stifness_n_m`: not a scene key"),
        "{stderr}"
    );
    assert!(!out.exists(), "nothing ran");
}

/// A 2 × 2 grid of runs that all end ok: a group axis (the block's material: preset,
/// stiffness and damping together) × the seed, with a heat map of two summary keys.
const GRID: &str = r#"base = "base/base.toml"

[[axis]]
name = "material"
keys = ["environment.preset", "environment.stiffness_n_m", "environment.damping_n_s_m"]
labels = ["hard", "soft"]
values = [["aluminium", 2.0e6, 20.0], ["soft_spring", 7.5, 0.05]]

[[axis]]
key = "seed"
values = [3, 4]

[plot]
kind = "heatmap"
metrics = ["physics_steps", "peak_contact_force_n"]
x = "seed"
y = "material"
"#;

/// `results_sha256` of the record `sweep*.json` at `path`.
fn results_sha256(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let record: serde_json::Value = serde_json::from_str(&text).expect("a JSON record");
    record["results_sha256"]
        .as_str()
        .expect("results_sha256")
        .to_string()
}

/// `sweep.csv` without the wall-clock columns.
fn results_csv(path: &Path) -> Vec<Vec<String>> {
    let t = Table::read(path);
    let keep: Vec<usize> = (0..t.header.len())
        .filter(|&i| !forcelab_sweep::WALL_COLUMNS.contains(&t.header[i].as_str()))
        .collect();
    std::iter::once(&t.header)
        .chain(&t.rows)
        .map(|r| keep.iter().map(|&i| r[i].clone()).collect())
        .collect()
}

#[test]
fn two_shards_merged_equal_the_unsharded_sweep() {
    let (dir, file) = setup("sweep-merge", GRID);
    let whole = dir.join("whole");
    let (code, stdout, stderr) = sweep(&file, &whole, &["--jobs", "2"]);
    assert_eq!(code, Some(0), "{stdout}\n{stderr}");
    for name in ["sweep.csv", "sweep.parquet", "sweep.json", "sweep.png"] {
        assert!(whole.join(name).is_file(), "{name}");
    }
    let csv = Table::read(&whole.join("sweep.csv"));
    assert_eq!(
        column(&csv, "id"),
        [
            "material-hard__seed-3",
            "material-hard__seed-4",
            "material-soft__seed-3",
            "material-soft__seed-4"
        ]
    );
    assert_eq!(column(&csv, "material"), ["hard", "hard", "soft", "soft"]);
    let scene =
        std::fs::read_to_string(whole.join("runs/material-soft__seed-3/scene.toml")).unwrap();
    assert!(
        scene.contains("soft_spring") && scene.contains("7.5"),
        "{scene}"
    );
    let peaks: Vec<f64> = column(&csv, "peak_contact_force_n")
        .iter()
        .map(|c| c.parse().unwrap())
        .collect();
    assert!(
        peaks.iter().all(|p| p.is_finite() && *p >= 0.0),
        "{peaks:?}"
    );

    let shards = dir.join("shards");
    for k in ["1/2", "2/2"] {
        let (code, stdout, stderr) = sweep(&file, &shards, &["--shard", k, "--jobs", "1"]);
        assert_eq!(code, Some(0), "{stdout}\n{stderr}");
    }
    assert!(!shards.join("sweep.png").exists(), "shards draw no plot");
    let merged = dir.join("merged");
    let o = forcelab(&[
        OsStr::new("sweep"),
        OsStr::new("merge"),
        shards.as_os_str(),
        OsStr::new("--out"),
        merged.as_os_str(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout.contains("merged 2 records: 4 of 4 variants; 4 ok"),
        "{stdout}"
    );
    assert_eq!(
        results_sha256(&merged.join("sweep.json")),
        results_sha256(&whole.join("sweep.json"))
    );
    assert_eq!(
        results_csv(&merged.join("sweep.csv")),
        results_csv(&whole.join("sweep.csv"))
    );
    assert!(merged.join("sweep.png").is_file() && merged.join("sweep.parquet").is_file());

    // One shard alone: the missing variants are named, exit status 1.
    let half = dir.join("half");
    std::fs::create_dir_all(&half).unwrap();
    std::fs::copy(
        shards.join("sweep.shard-1-of-2.json"),
        half.join("sweep.shard-1-of-2.json"),
    )
    .unwrap();
    let o = forcelab(&[OsStr::new("sweep"), OsStr::new("merge"), half.as_os_str()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("missing: material-hard__seed-4 (no shard has it)"),
        "{stderr}"
    );
    assert!(
        stderr.contains("missing: material-soft__seed-4"),
        "{stderr}"
    );

    // A shard of another sweep file is refused and nothing is written.
    let (other_dir, other) = setup("sweep-merge-other", &GRID.replace("[3, 4]", "[3, 5]"));
    let foreign = other_dir.join("out");
    assert_eq!(sweep(&other, &foreign, &["--shard", "2/2"]).0, Some(0));
    let mixed = dir.join("mixed");
    let o = forcelab(&[
        OsStr::new("sweep"),
        OsStr::new("merge"),
        shards.as_os_str(),
        foreign.as_os_str(),
        OsStr::new("--out"),
        mixed.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("are of different sweeps"), "{stderr}");
    assert!(!mixed.join("sweep.csv").exists());
}
