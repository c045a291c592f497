//! A run driven from a program, tick by tick: Volpe & Khosla's Fig. 13 (integral force
//! control, `scenes/volpe/integral_force.toml`) with its integral gain doubled at 1 s.
//!
//!     cargo build --release --workspace
//!     cargo run --release -p forcelab-runtime --example step_by_step [OUT_DIR]
//!
//! The plugin (`explicit_force`) is found beside the example's binary, in `target/release`.

use forcelab_runtime::{RunOptions, Simulation};
use forcelab_sdk::ParamValue;
use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = forcelab_scene::load_scene(&root.join("scenes/volpe/integral_force.toml"))?;
    let out_dir = std::env::args()
        .nth(1)
        .map_or_else(|| root.join("out/step_by_step"), PathBuf::from);
    let options = RunOptions {
        out_dir: Some(out_dir),
        ..RunOptions::default()
    };
    let mut sim = Simulation::open(scene, &options)?;

    // Free motion, the approach in position mode, then 10 N of force control.
    sim.run_until(1.0)?;
    let force = |sim: &Simulation| sim.channel("force_measured_n").unwrap_or(f64::NAN);
    println!("t = {:.3} s: measured {:.2} N", sim.time_s(), force(&sim));

    // Twice the integral gain from the next tick on (bumpless: K_fi·∫e is kept).
    sim.set_param("kfi_1_s", ParamValue::Number(45.0))?;
    while sim.run_until(sim.time_s() + 0.25)? {
        println!("t = {:.3} s: measured {:.2} N", sim.time_s(), force(&sim));
    }

    let report = sim.finish()?;
    let s = &report.summary;
    println!(
        "{}: {} ticks, final force {:.2} N, outputs in {}",
        s.status,
        s.control_ticks,
        s.force.final_force_n.unwrap_or(f64::NAN),
        report.out_dir.display()
    );
    Ok(())
}
