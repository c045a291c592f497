//! `forcelab bench sweep`: what `forcelab sweep` costs beyond its runs, and what `--jobs`
//! buys.
//!
//! Method: a sweep of `--variants` beam-rig runs (the base scene with
//! `environment.stiffness_n_m` over a log range, so that every variant is a different run) is
//! run with `--jobs 1` and `--jobs 2`, alternately, `--repeats` times each, every time as a
//! fresh `forcelab sweep` process into an empty directory, timed from its start to its exit.
//! Then its two shards are run and `forcelab sweep merge` is timed. Reported:
//! - the speed-up, median wall time with `--jobs 1` over the median with `--jobs 2`;
//! - the sweep's own overhead: (sweep wall time − Σ of its runs' process wall times
//!   `run_wall_s`) / Σ `run_wall_s`, with `--jobs 1` (spawning, resolving and hashing scenes,
//!   reading summaries, writing sweep.csv/parquet/json/png), median over repeats;
//! - the merge's wall time relative to Σ `run_wall_s`;
//! - a run's own start-up (its process wall time − its loop's `wall_time_s`: process start,
//!   URDF and plugin load, the supervised child), mean over runs, for reference.
//!
//! Every timed sweep must end with every variant `ok` and the same `results_sha256`
//! (determinism across `--jobs` and shards is checked on the way). A benchmark, not a test:
//! the figures depend on the machine and its load.

use anyhow::{bail, Context, Result};
use clap::Args;
use forcelab_sweep::SweepRecord;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// `forcelab bench sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepBenchArgs {
    /// The base scene (it needs an `[environment]` table); relative to the current directory.
    #[arg(long, default_value = "scenes/demo/beam_tap.toml")]
    pub base: PathBuf,
    /// Variants in the sweep.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(2..=10_000))]
    pub variants: u32,
    /// Timed sweeps per --jobs setting.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    pub repeats: u32,
    /// Working directory (default: a new one under the system's temporary directory, removed
    /// at the end).
    #[arg(long)]
    pub dir: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One timed `forcelab sweep`.
#[derive(Debug, Clone, Copy)]
struct Timed {
    /// The sweep process's wall time, s.
    wall_s: f64,
    /// Σ of the runs' process wall times (`run_wall_s`), s.
    runs_s: f64,
    /// Σ of the runs' loop times (`wall_time_s`), s.
    loops_s: f64,
}

/// Runs the benchmark and prints its figures.
pub fn sweep(args: &SweepBenchArgs) -> Result<()> {
    let base = std::fs::canonicalize(&args.base)
        .with_context(|| format!("the base scene {}", args.base.display()))?;
    let (dir, remove) = match &args.dir {
        Some(d) => (d.clone(), false),
        None => (
            std::env::temp_dir().join(format!("forcelab-bench-sweep-{}", std::process::id())),
            true,
        ),
    };
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let file = dir.join("sweep.toml");
    std::fs::write(&file, sweep_text(&base, args.variants))
        .with_context(|| format!("cannot write {}", file.display()))?;
    let result = measure(&file, &dir, args);
    if remove {
        // A directory left behind under the temporary directory is only disk space.
        let _ = std::fs::remove_dir_all(&dir);
    }
    let report = result?;
    if args.json {
        println!("{:#}", report);
    } else {
        print_table(&report);
    }
    Ok(())
}

/// The sweep file: `variants` stiffnesses from 1e4 to 1e7 N/m.
fn sweep_text(base: &Path, variants: u32) -> String {
    // A JSON string is a TOML basic string (the same escapes).
    let base = serde_json::Value::String(base.display().to_string());
    format!(
        "# forcelab bench sweep\nbase = {base}\n\n[[axis]]\nkey = \"environment.stiffness_n_m\"\n\
         logspace = {{ from = 1.0e4, to = 1.0e7, count = {variants} }}\n"
    )
}

/// The timed sweeps, the shards and the merge; the figures as JSON.
fn measure(file: &Path, dir: &Path, args: &SweepBenchArgs) -> Result<serde_json::Value> {
    let exe = std::env::current_exe().context("cannot find the forcelab binary")?;
    let mut by_jobs: [Vec<Timed>; 2] = [Vec::new(), Vec::new()];
    let mut results: Option<String> = None;
    for repeat in 0..args.repeats {
        for (slot, jobs) in [1u32, 2].into_iter().enumerate() {
            let out = dir.join(format!("jobs{jobs}-{repeat}"));
            let (timed, record) = timed_sweep(&exe, file, &out, &["--jobs", &jobs.to_string()])?;
            same_results(&mut results, &record, &out)?;
            by_jobs[slot].push(timed);
            // Only the newest outputs are kept: the disk is not part of the benchmark.
            let _ = std::fs::remove_dir_all(&out);
        }
    }
    let shards = dir.join("shards");
    for k in ["1/2", "2/2"] {
        timed_sweep(&exe, file, &shards, &["--shard", k, "--jobs", "2"])?;
    }
    let merged = dir.join("merged");
    let start = Instant::now();
    let status = Command::new(&exe)
        .args(["sweep", "merge"])
        .arg(&shards)
        .arg("--out")
        .arg(&merged)
        .stdout(Stdio::null())
        .status()
        .context("cannot start forcelab sweep merge")?;
    let merge_s = start.elapsed().as_secs_f64();
    if !status.success() {
        bail!("forcelab sweep merge {} failed: {status}", shards.display());
    }
    let record = SweepRecord::read(&merged.join("sweep.json")).map_err(anyhow::Error::msg)?;
    same_results(&mut results, &record, &merged)?;
    Ok(report(args, &by_jobs, merge_s, results.unwrap_or_default()))
}

/// Runs `forcelab sweep FILE --out OUT --quiet EXTRA` and times it; every variant must end ok.
fn timed_sweep(
    exe: &Path,
    file: &Path,
    out: &Path,
    extra: &[&str],
) -> Result<(Timed, SweepRecord)> {
    let start = Instant::now();
    let output = Command::new(exe)
        .arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .args(extra)
        .stdin(Stdio::null())
        .output()
        .context("cannot start forcelab sweep")?;
    let wall_s = start.elapsed().as_secs_f64();
    if !output.status.success() {
        bail!(
            "forcelab sweep {} {} failed ({}): {}",
            file.display(),
            extra.join(" "),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    let name = match extra.iter().position(|a| *a == "--shard") {
        Some(i) => {
            let shard = extra
                .get(i + 1)
                .copied()
                .unwrap_or_default()
                .replace('/', "-of-");
            format!("sweep.shard-{shard}.json")
        }
        None => "sweep.json".into(),
    };
    let record = SweepRecord::read(&out.join(name)).map_err(anyhow::Error::msg)?;
    let sum = |key: &str| -> f64 {
        record
            .rows
            .iter()
            .filter_map(|r| r.summary.get(key).and_then(serde_json::Value::as_f64))
            .sum()
    };
    let runs_s = record.rows.iter().filter_map(|r| r.run_wall_s).sum();
    let timed = Timed {
        wall_s,
        runs_s,
        loops_s: sum("wall_time_s"),
    };
    Ok((timed, record))
}

/// Checks that `record` (a whole sweep) has the results seen before, if any.
fn same_results(seen: &mut Option<String>, record: &SweepRecord, out: &Path) -> Result<()> {
    if record.shard.is_some() {
        return Ok(());
    }
    match seen {
        Some(s) if *s != record.results_sha256 => bail!(
            "{}: results_sha256 {} differs from an earlier sweep's {s}: the runs are not deterministic",
            out.display(),
            record.results_sha256
        ),
        Some(_) => Ok(()),
        None => {
            *seen = Some(record.results_sha256.clone());
            Ok(())
        }
    }
}

/// The median of `values` (not empty).
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => values[n / 2],
        _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
    }
}

/// The figures.
fn report(
    args: &SweepBenchArgs,
    by_jobs: &[Vec<Timed>; 2],
    merge_s: f64,
    results_sha256: String,
) -> serde_json::Value {
    let wall = |t: &[Timed]| median(t.iter().map(|t| t.wall_s).collect());
    let (one, two) = (wall(&by_jobs[0]), wall(&by_jobs[1]));
    let overhead = median(
        by_jobs[0]
            .iter()
            .map(|t| (t.wall_s - t.runs_s) / t.runs_s)
            .collect(),
    );
    let runs_s = median(by_jobs[0].iter().map(|t| t.runs_s).collect());
    let loops_s = median(by_jobs[0].iter().map(|t| t.loops_s).collect());
    let variants = f64::from(args.variants);
    serde_json::json!({
        "base": args.base.display().to_string(),
        "variants": args.variants,
        "repeats": args.repeats,
        "cores": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        "jobs1_wall_s": one,
        "jobs2_wall_s": two,
        "speedup_jobs2": one / two,
        "runs_wall_s_sum": runs_s,
        "sweep_overhead_rel": overhead,
        "merge_wall_s": merge_s,
        "merge_rel": merge_s / runs_s,
        "run_startup_s_mean": (runs_s - loops_s) / variants,
        "results_sha256": results_sha256,
        "jobs1_wall_s_all": by_jobs[0].iter().map(|t| t.wall_s).collect::<Vec<_>>(),
        "jobs2_wall_s_all": by_jobs[1].iter().map(|t| t.wall_s).collect::<Vec<_>>(),
    })
}

/// Prints the figures as a table.
fn print_table(r: &serde_json::Value) {
    let f = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
    println!(
        "forcelab bench sweep: {} variants of {}, {} repeats, {} cores",
        r["variants"], r["base"], r["repeats"], r["cores"]
    );
    println!("  --jobs 1          {:>8.2} s (median)", f("jobs1_wall_s"));
    println!("  --jobs 2          {:>8.2} s (median)", f("jobs2_wall_s"));
    println!("  speed-up          {:>8.2} ×", f("speedup_jobs2"));
    println!(
        "  Σ run_wall_s      {:>8.2} s (--jobs 1, median)",
        f("runs_wall_s_sum")
    );
    println!(
        "  sweep overhead    {:>8.2} % of the runs' time (--jobs 1)",
        100.0 * f("sweep_overhead_rel")
    );
    println!(
        "  merge of 2 shards {:>8.3} s ({:.2} % of the runs' time)",
        f("merge_wall_s"),
        100.0 * f("merge_rel")
    );
    println!(
        "  a run's start-up  {:>8.3} s (process wall − loop wall, mean)",
        f("run_startup_s_mean")
    );
    println!(
        "  results_sha256    {}",
        r["results_sha256"].as_str().unwrap_or_default()
    );
}
