//! Throughput of a full run: the DD Arm II pressing the aluminium block (`scenes/demo/arm_press.toml`:
//! 300 Hz control, 34 physics steps of 98 µs per tick, joint_pd plugin loaded from disk, log
//! written). Criterion reports physics steps per second; real-time factor = steps/s × dt.
//!
//! Needs the plugins: `cargo build --release --workspace` first.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use forcelab_runtime::{run_scene, Quiet, RunOptions};
use std::path::PathBuf;

fn scene_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/demo/arm_press.toml")
}

fn arm_press(c: &mut Criterion) {
    let mut scene = match forcelab_scene::load_scene(&scene_path()) {
        Ok(s) => s,
        Err(e) => panic!("cannot load the bench scene: {e}"),
    };
    // The whole 2 s scene per iteration: 0.8 s of approach in free space, then contact.
    scene.duration_s = 2.0;
    let out = std::env::temp_dir().join(format!("forcelab-bench-{}", std::process::id()));
    let options = RunOptions {
        out_dir: Some(out.clone()),
        search: None,
    };
    let steps = (scene.duration_s / scene.timing.physics_dt_s).round() as u64;
    let mut group = c.benchmark_group("arm_press");
    group.sample_size(10);
    group.throughput(Throughput::Elements(steps));
    group.bench_function("run_2s_300hz_dt98us", |b| {
        b.iter(|| match run_scene(&scene, &options, &mut Quiet) {
            Ok(report) => report.summary.physics_steps,
            Err(e) => panic!("bench run failed (build the plugins with `cargo build --release --workspace`): {e}"),
        })
    });
    group.finish();
    let _ = std::fs::remove_dir_all(out);
}

// criterion_group! defines an undocumented `pub fn benches`.
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(benches, arm_press);
}
criterion_main!(group::benches);
