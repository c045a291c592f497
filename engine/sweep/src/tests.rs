//! Sweep files, axes, grid and zip, ranges, ids, located errors, resolution, shards, CSV.

use crate::*;
use std::path::{Path, PathBuf};

/// A minimal valid base scene with an environment and controller parameters.
const BASE: &str = r#"name = "t"
duration_s = 0.1
seed = 1

[timing]
control_rate_hz = 1000.0

[robot]
urdf = "robot.urdf"

[environment]
preset = "aluminium"
stiffness_n_m = 2.0e6
surface_point_m = [0.4, 0.0, 0.0]
surface_normal = [0.0, -1.0, 0.0]

[controller]
plugin = "joint_pd"

[controller.params]
kp_nm_rad = 20.0
table_path = "table.csv"
"#;

/// A fresh directory holding `base.toml` (BASE) and `sweep.toml` (`sweep`).
fn setup(label: &str, sweep: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("forcelab-sweep-{label}-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    std::fs::write(dir.join("scenes/base.toml"), BASE).unwrap();
    let path = dir.join("sweep.toml");
    std::fs::write(&path, sweep).unwrap();
    (dir, path)
}

/// Reads `sweep` (with `base = "scenes/base.toml"` prepended).
fn read(label: &str, sweep: &str) -> Result<Sweep, SweepError> {
    let (_, path) = setup(label, &format!("base = \"scenes/base.toml\"\n{sweep}"));
    load_sweep(&path)
}

/// The error's line, key path and message.
fn located(e: SweepError) -> (usize, String, String) {
    match e {
        SweepError::At {
            line,
            key_path,
            message,
            ..
        } => (line, key_path, message),
        other => panic!("not located: {other}"),
    }
}

fn floats(values: &[toml::Value]) -> Vec<f64> {
    values.iter().map(|v| v.as_float().unwrap()).collect()
}

#[test]
fn grid_is_the_product_last_axis_fastest() {
    let s = read(
        "grid",
        "[[axis]]\nkey = \"environment.stiffness_n_m\"\nvalues = [1e5, 1e6]\n\
         [[axis]]\nkey = \"seed\"\nseeds = 3\n",
    )
    .unwrap();
    assert_eq!(s.combine, Combine::Grid);
    assert_eq!(s.variants.len(), 6);
    let ids: Vec<&str> = s.variants.iter().map(|v| v.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "stiffness_n_m-100000__seed-0",
            "stiffness_n_m-100000__seed-1",
            "stiffness_n_m-100000__seed-2",
            "stiffness_n_m-1000000__seed-0",
            "stiffness_n_m-1000000__seed-1",
            "stiffness_n_m-1000000__seed-2",
        ]
    );
    assert_eq!(s.variants[4].index, 4);
}

#[test]
fn zip_pairs_values_and_needs_equal_lengths() {
    let axes =
        "combine = \"zip\"\n[[axis]]\nkey = \"controller.params.kp_nm_rad\"\nvalues = [10, 20]\n\
                [[axis]]\nkey = \"seed\"\nvalues = [5, 6]\n";
    let s = read("zip", axes).unwrap();
    let ids: Vec<&str> = s.variants.iter().map(|v| v.id.as_str()).collect();
    assert_eq!(ids, ["kp_nm_rad-10__seed-5", "kp_nm_rad-20__seed-6"]);
    let same = "combine = \"zip\"\n[[axis]]\nkey = \"seed\"\nvalues = [1, 2, 1]\n\
                [[axis]]\nkey = \"controller.params.kp_nm_rad\"\nvalues = [1.0, 1.0, 2.0]\n";
    let s = read("zip-same", same).unwrap();
    assert_eq!(s.variants[2].id, "seed-1__kp_nm_rad-2");
    let twice = same.replace("[1.0, 1.0, 2.0]", "[1.0, 1.0, 1.0]");
    let (_, _, message) = located(read("zip-twice", &twice).unwrap_err());
    assert!(
        message.contains("variants 0 and 2 have the same values"),
        "{message}"
    );
    let bad = "combine = \"zip\"\n[[axis]]\nkey = \"seed\"\nvalues = [1, 2]\n\
               [[axis]]\nkey = \"controller.params.kp_nm_rad\"\nvalues = [1.0]\n";
    let (line, key, message) = located(read("zip-bad", bad).unwrap_err());
    assert_eq!((line, key.as_str()), (6, "axis[1]"));
    assert!(message.contains("one length"), "{message}");
}

#[test]
fn linspace_and_logspace_hit_both_endpoints() {
    let s = read(
        "ranges",
        "[[axis]]\nkey = \"controller.params.kp_nm_rad\"\nlinspace = { from = 0.1, to = 0.7, count = 4 }\n\
         [[axis]]\nkey = \"environment.stiffness_n_m\"\nlogspace = { from = 1e3, to = 1e7, count = 5 }\n",
    )
    .unwrap();
    let lin = floats(&s.axes[0].values);
    assert_eq!(lin.len(), 4);
    assert_eq!((lin[0], lin[3]), (0.1, 0.7));
    assert_eq!(
        (lin[1], lin[2]),
        (0.3, 0.5),
        "rounded to 15 significant digits"
    );
    let log = floats(&s.axes[1].values);
    assert_eq!((log[0], log[4]), (1e3, 1e7));
    assert_eq!(log, [1e3, 1e4, 1e5, 1e6, 1e7]);
    let ids: Vec<&str> = s.variants.iter().take(3).map(|v| v.id.as_str()).collect();
    assert_eq!(ids[1], "kp_nm_rad-0.1__stiffness_n_m-10000");
    let one = read(
        "one",
        "[[axis]]\nkey = \"seed\"\nlinspace = { from = 2, to = 9, count = 1 }\n",
    )
    .unwrap();
    assert_eq!(floats(&one.axes[0].values), [2.0]);
    let (line, _, message) = located(
        read(
            "log0",
            "[[axis]]\nkey = \"seed\"\nlogspace = { from = 0, to = 9, count = 3 }\n",
        )
        .unwrap_err(),
    );
    assert_eq!(line, 4);
    assert!(message.contains("from > 0"), "{message}");
}

#[test]
fn ids_are_stable_and_independent_of_other_values() {
    let a = read(
        "ids-a",
        "[[axis]]\nkey = \"environment.preset\"\nvalues = [\"aluminium\", \"soft spring\"]\n\
         [[axis]]\nkey = \"seed\"\nvalues = [7]\n",
    )
    .unwrap();
    let b = read(
        "ids-b",
        "[[axis]]\nkey = \"environment.preset\"\nvalues = [\"soft spring\"]\n\
         [[axis]]\nkey = \"seed\"\nvalues = [3, 7]\n",
    )
    .unwrap();
    assert_eq!(a.variants[0].id, "preset-aluminium__seed-7");
    // A value that had to be changed to fit gets a hash of the exact values.
    let spring = &a.variants[1].id;
    assert!(
        spring.starts_with("preset-soft_spring__seed-7-h"),
        "{spring}"
    );
    assert_eq!(spring, &b.variants[1].id);
    // Axes sharing a last part are named by their whole key.
    let c = read(
        "ids-c",
        "[[axis]]\nkey = \"environment.stiffness_n_m\"\nvalues = [1.0]\n\
         [[axis]]\nkey = \"robot.sensor.stiffness_n_m\"\nvalues = [[1.0, 2.0, 3.0]]\n",
    );
    let c = c.unwrap();
    assert!(c.variants[0]
        .id
        .starts_with("environment.stiffness_n_m-1__robot.sensor.stiffness_n_m-1_2_3-h"));
    assert_eq!(read("ids-none", "").unwrap().variants[0].id, "base");
}

#[test]
fn an_unknown_key_is_located_at_the_axis() {
    let (line, key, message) = located(
        read(
            "unknown",
            "\n[[axis]]\nkey = \"environment.stifness_n_m\"\nvalues = [1.0, 2.0]\n",
        )
        .unwrap_err(),
    );
    assert_eq!(line, 4);
    assert_eq!(key, "environment.stifness_n_m");
    assert!(message.contains("not a scene key"), "{message}");
    assert!(message.contains("unknown key `stifness_n_m`"), "{message}");
    let shown = read(
        "unknown-shown",
        "[[axis]]\nkey = \"timing.rate_hz\"\nvalues = [1.0]\n",
    )
    .unwrap_err()
    .to_string();
    assert!(
        shown.contains("sweep.toml:3:7: `timing.rate_hz`: not a scene key"),
        "{shown}"
    );
    // A documented optional key absent from the base scene is accepted.
    read(
        "optional",
        "[[axis]]\nkey = \"environment.d0_m\"\nvalues = [0.001]\n",
    )
    .unwrap();
}

#[test]
fn malformed_sweep_files_are_located() {
    let (line, _, message) = located(read("typo", "[[axis]]\nkye = \"seed\"\n").unwrap_err());
    assert_eq!(line, 3);
    assert!(message.contains("kye"), "{message}");
    let (line, key, message) =
        located(read("two", "[[axis]]\nkey = \"seed\"\nseeds = 2\nvalues = [1]\n").unwrap_err());
    assert_eq!((line, key.as_str()), (2, "axis[0]"));
    assert!(message.contains("exactly one of"), "{message}");
    let (line, _, message) =
        located(read("repeat", "[[axis]]\nkey = \"seed\"\nvalues = [1, 2, 1]\n").unwrap_err());
    assert_eq!(line, 2);
    assert!(message.contains("repeats"), "{message}");
    let (line, key, _) = located(read("combine", "combine = \"star\"\n").unwrap_err());
    assert_eq!((line, key.as_str()), (2, "combine"));
    let (_, path) = setup("nobase", "base = \"missing.toml\"\n");
    let (line, key, _) = located(load_sweep(&path).unwrap_err());
    assert_eq!((line, key.as_str()), (1, "base"));
}

#[test]
fn resolved_scenes_set_the_values_and_run_from_anywhere() {
    let s = read(
        "resolve",
        "[[axis]]\nkey = \"environment.stiffness_n_m\"\nvalues = [5e5, -1.0]\n",
    )
    .unwrap();
    let dir = std::fs::canonicalize(s.base_paths[0].parent().unwrap()).unwrap();
    let elsewhere = Path::new("/nonexistent/runs/x/scene.toml");
    let text = s.resolve(&s.variants[0], elsewhere).unwrap();
    let scene = forcelab_scene::parse_scene(&text, elsewhere).unwrap();
    assert_eq!(scene.environment.unwrap().material.stiffness_n_m, 5e5);
    assert_eq!(scene.robot.urdf, dir.join("robot.urdf"));
    let table = scene.controller.params.get("table_path");
    let want = dir.join("table.csv").to_string_lossy().into_owned();
    assert_eq!(table, Some(&forcelab_scene::ParamValue::Text(want)));
    assert_eq!(scene.seed, 1);
    // A negative stiffness makes that variant invalid, with the scene's error.
    let e = s.resolve(&s.variants[1], elsewhere).unwrap_err();
    assert_eq!(e.key_path, "environment.stiffness_n_m");
    // The same variant resolves to the same text.
    assert_eq!(s.resolve(&s.variants[0], elsewhere).unwrap(), text);
}

#[test]
fn shards_cover_every_variant_exactly_once() {
    let s = read("shards", "[[axis]]\nkey = \"seed\"\nseeds = 11\n").unwrap();
    for n in 1..=4 {
        let mut seen = vec![0; s.variants.len()];
        for k in 1..=n {
            let shard: Shard = format!("{k}/{n}").parse().unwrap();
            for v in shard.select(&s.variants) {
                seen[v.index] += 1;
                assert_eq!(v.index % n, k - 1);
            }
        }
        assert!(seen.iter().all(|c| *c == 1), "{n}: {seen:?}");
    }
    for bad in ["0/3", "4/3", "1", "a/b", "1/0"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
}

#[test]
fn csv_has_a_row_per_variant_and_the_scalar_summary_keys() {
    let s = read("csv", "[[axis]]\nkey = \"seed\"\nvalues = [1, 2]\n").unwrap();
    let mut summary = serde_json::Map::new();
    summary.insert("status".into(), "ok".into());
    summary.insert("peak_contact_force_n".into(), 2.5.into());
    summary.insert("first_contact_time_s".into(), serde_json::Value::Null);
    summary.insert("processor".into(), serde_json::json!({"a": 1}));
    let rows = vec![
        SweepRow {
            variant: s.variants[0].clone(),
            status: "ok".into(),
            error: String::new(),
            run_wall_s: Some(0.5),
            summary,
        },
        SweepRow {
            variant: s.variants[1].clone(),
            status: "invalid".into(),
            error: "x.toml:3:1: bad, \"very\"".into(),
            run_wall_s: None,
            summary: serde_json::Map::new(),
        },
    ];
    let path = s.file.with_file_name("sweep.csv");
    write_csv(&path, &s.axes, &rows).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text,
        "id,seed,status,error,run_wall_s,first_contact_time_s,peak_contact_force_n,processor.a\n\
         seed-1,1,ok,,0.5,,2.5,1\n\
         seed-2,2,invalid,\"x.toml:3:1: bad, \"\"very\"\"\",,,,\n"
    );
}

#[test]
fn resume_needs_the_same_scene_and_a_final_summary() {
    let (dir, _) = setup("resume", "");
    let run = dir.join("run");
    std::fs::create_dir_all(&run).unwrap();
    std::fs::write(run.join("scene.toml"), "a").unwrap();
    assert!(!is_complete(&run, "a"), "no summary yet");
    std::fs::write(run.join("summary.json"), r#"{"status":"interrupted"}"#).unwrap();
    assert!(!is_complete(&run, "a"));
    std::fs::write(run.join("summary.json"), r#"{"status":"crashed"}"#).unwrap();
    assert!(is_complete(&run, "a"));
    assert!(!is_complete(&run, "b"), "another scene");
    let manifest = format!(r#"{{"scene_sha256":"{}"}}"#, sha256_hex(b"a"));
    std::fs::write(run.join("manifest.json"), manifest).unwrap();
    assert!(is_complete(&run, "a"));
    std::fs::write(run.join("manifest.json"), r#"{"scene_sha256":"00"}"#).unwrap();
    assert!(!is_complete(&run, "a"));
}

#[test]
fn the_bundled_sweep_reads() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../sweeps/beam_stiffness.toml");
    let s = load_sweep(&path).unwrap();
    assert_eq!(s.variants.len(), 12);
    assert_eq!(s.variants[11].id, "stiffness_n_m-10000000__kp_nm_rad-40");
    for v in &s.variants {
        s.resolve(v, &std::env::temp_dir().join("x/scene.toml"))
            .unwrap();
    }
}

/// A row of `variant` that ended `status`, with `summary`.
fn row(variant: &Variant, status: &str, summary: serde_json::Value) -> SweepRow {
    SweepRow {
        variant: variant.clone(),
        status: status.into(),
        error: String::new(),
        run_wall_s: Some(0.25),
        summary: summary.as_object().cloned().unwrap_or_default(),
    }
}

#[test]
fn a_group_axis_sets_its_keys_together_under_its_labels() {
    let s = read(
        "group",
        r#"[[axis]]
name = "material"
keys = ["environment.preset", "environment.stiffness_n_m"]
labels = ["hard", "soft"]
values = [["aluminium", 2.0e6], ["soft_spring", 7.5]]

[[axis]]
key = "seed"
values = [1, 2]
"#,
    )
    .unwrap();
    let ids: Vec<&str> = s.variants.iter().map(|v| v.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "material-hard__seed-1",
            "material-hard__seed-2",
            "material-soft__seed-1",
            "material-soft__seed-2"
        ]
    );
    assert_eq!(s.variants[2].positions, [1, 0]);
    let text = s
        .resolve(&s.variants[2], Path::new("/x/scene.toml"))
        .unwrap();
    let doc: toml::Table = text.parse().unwrap();
    let env = doc["environment"].as_table().unwrap();
    assert_eq!(env["preset"].as_str(), Some("soft_spring"));
    assert_eq!(env["stiffness_n_m"].as_float(), Some(7.5));

    let short = read(
        "group-short",
        "[[axis]]\nname = \"m\"\nkeys = [\"environment.preset\", \"seed\"]\nvalues = [[\"aluminium\"]]\n",
    )
    .unwrap_err();
    let (line, key, message) = located(short);
    assert_eq!((line, key.as_str()), (5, "axis[0].values"));
    assert!(message.contains("not an array of 2 items"), "{message}");
    let labels = read(
        "group-labels",
        "[[axis]]\nname = \"m\"\nkeys = [\"seed\"]\nlabels = [\"a\"]\nvalues = [[1], [2]]\n",
    )
    .unwrap_err();
    assert!(located(labels).2.contains("1 labels for 2 values"));
    let unknown = read(
        "group-unknown",
        "[[axis]]\nname = \"m\"\nkeys = [\"environment.stifness_n_m\"]\nvalues = [[1.0]]\n",
    )
    .unwrap_err();
    let (_, key, message) = located(unknown);
    assert_eq!(key, "environment.stifness_n_m");
    assert!(message.contains("not a scene key"), "{message}");
}

#[test]
fn a_base_axis_chooses_among_base_scenes() {
    let (dir, path) = setup(
        "base-axis",
        "[[axis]]\nkey = \"base\"\nvalues = [\"scenes/base.toml\", \"scenes/other.toml\"]\n\n\
         [[axis]]\nkey = \"environment.stiffness_n_m\"\nvalues = [1.0e6]\n",
    );
    std::fs::write(
        dir.join("scenes/other.toml"),
        BASE.replace("name = \"t\"", "name = \"other\""),
    )
    .unwrap();
    let s = load_sweep(&path).unwrap();
    assert_eq!(s.base_paths.len(), 2);
    let ids: Vec<&str> = s.variants.iter().map(|v| v.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "base-base__stiffness_n_m-1000000",
            "base-other__stiffness_n_m-1000000"
        ]
    );
    let names: Vec<String> = s
        .variants
        .iter()
        .map(|v| {
            let doc: toml::Table = s.resolve(v, &dir.join("x.toml")).unwrap().parse().unwrap();
            assert_eq!(doc["environment"]["stiffness_n_m"].as_float(), Some(1.0e6));
            doc["name"].as_str().unwrap().to_string()
        })
        .collect();
    assert_eq!(names, ["t", "other"]);

    let (_, both) = setup(
        "base-both",
        "base = \"scenes/base.toml\"\n[[axis]]\nkey = \"base\"\nvalues = [\"scenes/base.toml\"]\n",
    );
    assert!(located(load_sweep(&both).unwrap_err())
        .2
        .contains("not both"));
    let (_, missing) = setup(
        "base-missing",
        "[[axis]]\nkey = \"base\"\nvalues = [\"scenes/nope.toml\"]\n",
    );
    let (line, _, message) = located(load_sweep(&missing).unwrap_err());
    assert_eq!(line, 3);
    assert!(message.contains("cannot read the base scene"), "{message}");
}

#[test]
fn plot_tables_are_checked_against_the_axes() {
    let axes = "[[axis]]\nkey = \"seed\"\nvalues = [1, 2]\n[[axis]]\nkey = \"controller.params.kp_nm_rad\"\nvalues = [1.0, 2.0]\n";
    let ok = read("plot-ok", &format!("{axes}[plot]\nkind = \"heatmap\"\nmetric = \"final_force_n\"\nx = \"seed\"\ny = \"controller.params.kp_nm_rad\"\n")).unwrap();
    let spec = ok.plot.as_ref().unwrap();
    assert_eq!(
        (spec.kind, spec.metrics.as_slice()),
        (PlotKind::Heatmap, ["final_force_n".to_string()].as_slice())
    );
    for (plot, key, words) in [
        (
            "metric = \"m\"\nx = \"kp\"\n",
            "plot.x",
            "`kp` is not an axis of this sweep (axes: seed, controller.params.kp_nm_rad)",
        ),
        (
            "kind = \"heatmap\"\nmetric = \"m\"\nx = \"seed\"\n",
            "plot.y",
            "a heat map needs `y`",
        ),
        (
            "metric = \"m\"\nmetrics = [\"n\"]\nx = \"seed\"\n",
            "plot",
            "give `metric`",
        ),
        (
            "metric = \"m\"\nx = \"seed\"\ny = \"seed\"\n",
            "plot",
            "different axes",
        ),
        (
            "kind = \"bars\"\nmetric = \"m\"\nx = \"seed\"\n",
            "plot.kind",
            "unknown kind `bars`",
        ),
    ] {
        let e = read("plot-bad", &format!("{axes}[plot]\n{plot}")).unwrap_err();
        let (line, k, message) = located(e);
        assert!(line >= 8, "{line}");
        assert_eq!(k, key, "{plot}");
        assert!(message.contains(words), "{message}");
    }
}

/// A 2 × 2 grid's record with rows for the variants at `take`.
fn record_of(s: &Sweep, take: &[usize], shard: Option<Shard>) -> SweepRecord {
    let rows: Vec<SweepRow> = take
        .iter()
        .map(|&i| {
            let v = &s.variants[i];
            let summary = serde_json::json!({
                "status": "ok",
                "final_force_n": 4.0 + i as f64 * 0.5,
                "contact_losses": i,
                "wall_time_s": 0.1 * (i + 1) as f64,
                "processor": {"feasible": i % 2 == 0, "processors": [{"name": "MC3200", "max_utilisation": 0.5}]},
            });
            row(v, "ok", summary)
        })
        .collect();
    SweepRecord::new(s, shard, &rows)
}

/// A 2 × 2 sweep with a heat map.
const GRID: &str = "[[axis]]\nkey = \"seed\"\nvalues = [1, 2]\n[[axis]]\nkey = \"controller.params.kp_nm_rad\"\nvalues = [1.0, 2.0]\n\
[plot]\nkind = \"heatmap\"\nmetrics = [\"final_force_n\", \"processor.feasible\"]\nx = \"seed\"\ny = \"controller.params.kp_nm_rad\"\n";

#[test]
fn outputs_are_one_table_as_csv_parquet_and_a_record_with_its_plot() {
    use arrow_array::{Array, BooleanArray, Float64Array, Int64Array, StringArray};
    let s = read("outputs", GRID).unwrap();
    let record = record_of(&s, &[0, 1, 2, 3], None);
    let dir = s.file.with_file_name("out");
    std::fs::create_dir_all(&dir).unwrap();
    let outputs = write_outputs(&dir, "sweep", &record).unwrap();
    let png = outputs.plot.clone().unwrap().unwrap();
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);

    let csv = std::fs::read_to_string(&outputs.csv).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "id,seed,controller.params.kp_nm_rad,status,error,run_wall_s,contact_losses,final_force_n,\
         processor.feasible,processor.processors.MC3200.max_utilisation,wall_time_s"
    );
    assert_eq!(
        csv.lines().nth(4).unwrap(),
        "seed-2__kp_nm_rad-2,2,2,ok,,0.25,3,5.5,false,0.5,0.4"
    );

    let file = std::fs::File::open(&outputs.parquet).unwrap();
    let reader = ::parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let batches: Vec<_> = reader.map(Result::unwrap).collect();
    assert_eq!(batches.len(), 1);
    let b = &batches[0];
    assert_eq!(b.num_rows(), 4);
    let col = |name: &str| {
        b.column_by_name(name)
            .unwrap_or_else(|| panic!("no {name}"))
    };
    let ids = col("id").as_any().downcast_ref::<StringArray>().unwrap();
    assert_eq!(ids.value(3), "seed-2__kp_nm_rad-2");
    let seeds = col("seed").as_any().downcast_ref::<Int64Array>().unwrap();
    assert_eq!(seeds.value(2), 2);
    let force = col("final_force_n")
        .as_any()
        .downcast_ref::<Float64Array>()
        .unwrap();
    assert_eq!(force.value(3), 5.5);
    let feasible = col("processor.feasible")
        .as_any()
        .downcast_ref::<BooleanArray>()
        .unwrap();
    assert!(feasible.value(0) && !feasible.value(1));
    let errors = col("error").as_any().downcast_ref::<StringArray>().unwrap();
    assert_eq!(errors.value(0), "");
    assert_eq!(col("run_wall_s").null_count(), 0);

    let back = SweepRecord::read(&outputs.record).unwrap();
    assert_eq!(back, record);
    assert_eq!(back.counts.ok, 4);
    assert_eq!(back.results_sha256.len(), 64);
}

#[test]
fn a_plot_of_a_metric_no_variant_has_is_reported_and_the_tables_are_written() {
    let s = read(
        "plot-missing",
        &GRID.replace("processor.feasible", "no_such_key"),
    )
    .unwrap();
    let dir = s.file.with_file_name("out");
    std::fs::create_dir_all(&dir).unwrap();
    let outputs = write_outputs(&dir, "sweep", &record_of(&s, &[0, 1, 2, 3], None)).unwrap();
    let e = outputs.plot.unwrap().unwrap_err();
    assert!(
        e.contains("metric `no_such_key`") && e.contains("final_force_n"),
        "{e}"
    );
    assert!(outputs.csv.is_file() && outputs.parquet.is_file());
}

#[test]
fn merged_shards_equal_the_whole_sweep_and_missing_variants_are_listed() {
    let s = read("merge", GRID).unwrap();
    let whole = record_of(&s, &[0, 1, 2, 3], None);
    let dir = s.file.with_file_name("shards");
    std::fs::create_dir_all(&dir).unwrap();
    let mut paths = Vec::new();
    for k in 1..=2 {
        let shard: Shard = format!("{k}/2").parse().unwrap();
        let take: Vec<usize> = shard.select(&s.variants).iter().map(|v| v.index).collect();
        let out = write_outputs(
            &dir,
            &format!("sweep.shard-{k}-of-2"),
            &record_of(&s, &take, Some(shard)),
        )
        .unwrap();
        assert!(out.plot.is_none(), "a shard draws no plot");
        paths.push(out.record);
    }
    assert_eq!(record_files(&dir).unwrap(), paths);
    let merged = merge_records(&paths).unwrap();
    assert_eq!(merged.results_sha256, whole.results_sha256);
    assert_eq!(merged.rows, whole.rows);
    assert!(merged.missing.is_empty() && merged.shard.is_none());

    // An earlier merge's sweep.json in the same directory comes after the shards, so a shard
    // rerun since (here: its first variant now failed) wins over the stale merged rows.
    let shard_1 = std::fs::read(&paths[0]).unwrap();
    let mut rerun = record_of(&s, &[0, 2], Some("1/2".parse().unwrap()));
    rerun.rows[0].status = "failed".into();
    std::fs::write(&paths[0], serde_json::to_string(&rerun).unwrap()).unwrap();
    let stale = write_outputs(&dir, "sweep", &whole).unwrap();
    let with_stale = record_files(&dir).unwrap();
    assert_eq!(
        with_stale,
        [paths[0].clone(), paths[1].clone(), stale.record]
    );
    let remerged = merge_records(&with_stale).unwrap();
    assert_eq!(remerged.rows[0].status, "failed");
    assert_eq!(remerged.counts.variants, 4);
    std::fs::write(&paths[0], shard_1).unwrap();

    let partial = merge_records(&paths[..1]).unwrap();
    assert_eq!(
        partial.missing,
        [s.variants[1].id.clone(), s.variants[3].id.clone()]
    );
    assert_eq!(partial.counts.variants, 2);

    let other = read("merge-other", &GRID.replace("[1.0, 2.0]", "[1.0, 3.0]")).unwrap();
    let other_dir = other.file.with_file_name("out");
    std::fs::create_dir_all(&other_dir).unwrap();
    let foreign = write_outputs(&other_dir, "sweep", &record_of(&other, &[0], None)).unwrap();
    let e = merge_records(&[paths[0].clone(), foreign.record]).unwrap_err();
    assert!(matches!(e, MergeError::DifferentSweeps { .. }), "{e}");
    assert!(e.to_string().contains("different sweeps"), "{e}");
    assert!(matches!(
        record_files(&s.file.with_file_name("scenes")),
        Err(MergeError::NoRecords { .. })
    ));
}

#[test]
fn every_bundled_sweep_reads_and_resolves() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let files = [
        ("sweeps/beam_stiffness.toml", 12),
        ("scenes/jic/sweeps/offset_environment.toml", 81),
        ("scenes/volpe/sweeps/force_gains.toml", 36),
        ("scenes/volpe/sweeps/force_gains_pd.toml", 30),
        ("scenes/volpe/sweeps/control_rate.toml", 30),
    ];
    for (file, count) in files {
        let s = load_sweep(&root.join(file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.variants.len(), count, "{file}");
        assert!(
            file.starts_with("sweeps/") || s.plot.is_some(),
            "{file} has a [plot]"
        );
        for v in &s.variants {
            s.resolve(v, &std::env::temp_dir().join("x/scene.toml"))
                .unwrap_or_else(|e| panic!("{file}: {}: {e}", v.id));
        }
    }
}
