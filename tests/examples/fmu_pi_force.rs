//! Builds the PI force law FMU of `tests/fixtures/fmu/` (Volpe & Khosla eq. 3 in C, FMI 3.0
//! co-simulation) into `out/fmu/pi_force.fmu`, the plugin of the bundled example
//! `scenes/demo/fmu_pi_force.toml`:
//!
//! ```sh
//! cargo run --release -p forcelab-tests --example fmu_pi_force
//! ./target/release/forcelab run scenes/demo/fmu_pi_force.toml
//! ```
//!
//! Needs a C compiler (`$CC`, default `cc`).

use forcelab_tests::fmu::build_pi_force_fmu;
use forcelab_tests::repo_path;

fn main() {
    let dir = repo_path("out/fmu");
    std::fs::create_dir_all(&dir)
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
    let fmu = build_pi_force_fmu(&dir, &dir.join("pi_force.fmu"));
    // The compiled binary is inside the archive now.
    let _ = std::fs::remove_file(dir.join("pi_force_binary"));
    println!("{}", fmu.display());
}
