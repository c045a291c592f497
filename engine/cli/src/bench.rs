//! `forcelab bench routines`: times the host implementations of the routines of Volpe &
//! Khosla's Fig. 3 (`forcelab_devices::routines::RoutineKernels` on the DD Arm II) and sets
//! them beside the MC3200 times of the paper.
//!
//! Method: per routine, a warm-up, then [`BATCHES`] batches of calls; each batch is timed
//! with `Instant` and long enough (at least [`BATCH_S`]) that the clock's resolution does not
//! matter; the figure is the median over batches of the time per call. Inputs are a fixed
//! moving pose, perturbed between calls so that nothing is constant-folded. A benchmark, not
//! a test: the numbers depend on the machine and its load.

use anyhow::{Context, Result};
use forcelab_devices::processor::CostTable;
use forcelab_devices::routines::{KernelGains, Routine, RoutineKernels};
use forcelab_model::{parse_urdf, LoadOptions};
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

/// The DD Arm II URDF, built in (primitive shapes only, no meshes to resolve).
const DD_ARM_II_URDF: &str = include_str!("../../../robots/dd_arm_ii/dd_arm_ii.urdf");

/// Timed batches per routine.
const BATCHES: usize = 31;

/// Shortest batch, s.
const BATCH_S: f64 = 0.002;

/// One row of the table.
#[derive(Debug, Clone)]
struct Row {
    routine: &'static str,
    host_ns_per_call: f64,
    mc3200_us: f64,
    speedup: f64,
}

/// Times every routine and prints the table (or JSON).
pub fn routines(json: bool) -> Result<()> {
    let mut kernels = dd_arm_kernels()?;
    let table = CostTable::default();
    let mut rows = Vec::with_capacity(Routine::ALL.len());
    for routine in Routine::ALL {
        let ns = time_routine(&mut kernels, routine);
        let mc3200_us = table
            .cost_us(routine.name())
            .with_context(|| format!("routine `{}`", routine.name()))?;
        rows.push(Row {
            routine: routine.name(),
            host_ns_per_call: ns,
            mc3200_us,
            speedup: mc3200_us * 1e3 / ns,
        });
    }
    if json {
        let rows: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "routine": r.routine,
                    "host_ns_per_call": r.host_ns_per_call,
                    "mc3200_us": r.mc3200_us,
                    "speedup": r.speedup,
                })
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print_table(&rows);
    }
    Ok(())
}

fn dd_arm_kernels() -> Result<RoutineKernels> {
    let path = Path::new("robots/dd_arm_ii/dd_arm_ii.urdf");
    let model = parse_urdf(DD_ARM_II_URDF, path, &LoadOptions::default())
        .context("the built-in DD Arm II URDF")?
        .model;
    let mut kernels = RoutineKernels::new(model, "tcp", "end_effector", KernelGains::default())
        .context("routine kernels for the DD Arm II")?;
    let state = kernels.state_mut();
    state.q = [0.1, 0.35, -1.2, 0.2, 0.6, -0.3];
    state.qd = [0.1, -0.2, 0.3, 0.0, 0.1, 0.2];
    state.q_c = [0.12, 0.33, -1.18, 0.2, 0.62, -0.3];
    state.gauges = [120.0, -80.0, 45.0, 300.0, -12.0, 60.0, -220.0, 15.0];
    Ok(kernels)
}

/// Median time per call of `routine`, ns.
fn time_routine(kernels: &mut RoutineKernels, routine: Routine) -> f64 {
    let calls = calls_per_batch(kernels, routine);
    let mut per_call: Vec<f64> = (0..BATCHES)
        .map(|_| batch(kernels, routine, calls).as_secs_f64() * 1e9 / calls as f64)
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[BATCHES / 2]
}

/// Doubles the batch from 16 calls until one lasts [`BATCH_S`] (this is also the warm-up).
fn calls_per_batch(kernels: &mut RoutineKernels, routine: Routine) -> u64 {
    let mut calls = 16;
    while batch(kernels, routine, calls).as_secs_f64() < BATCH_S && calls < 1 << 30 {
        calls *= 2;
    }
    calls
}

fn batch(kernels: &mut RoutineKernels, routine: Routine, calls: u64) -> Duration {
    let start = Instant::now();
    for i in 0..calls {
        kernels.state_mut().q[0] = 0.1 + 1e-9 * (i & 1023) as f64;
        black_box(kernels.run(black_box(routine)));
    }
    start.elapsed()
}

fn print_table(rows: &[Row]) {
    println!("Volpe & Khosla Fig. 3 routines: this machine (median of {BATCHES} warm batches) vs the MC3200");
    println!(
        "{:<12} {:>14} {:>12} {:>10}",
        "routine", "host ns/call", "MC3200 µs", "speed-up"
    );
    for r in rows {
        println!(
            "{:<12} {:>14.1} {:>12.0} {:>9.0}×",
            r.routine, r.host_ns_per_call, r.mc3200_us, r.speedup
        );
    }
}
