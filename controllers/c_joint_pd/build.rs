//! Builds the C plugin `libc_joint_pd.so` into the cargo profile directory (next to the Rust
//! plugins and the `forcelab` binary).

use c_plugin_build::{compile_shared, env_path, fail, library_name};

const WHO: &str = "c_joint_pd";

fn main() {
    let manifest_dir = env_path(WHO, "CARGO_MANIFEST_DIR");
    let out_dir = env_path(WHO, "OUT_DIR");
    // OUT_DIR = target/<profile>/build/c_joint_pd-<hash>/out
    let profile_dir = out_dir
        .ancestors()
        .nth(3)
        .unwrap_or_else(|| fail(WHO, "OUT_DIR is not target/<profile>/build/<crate>/out"));
    let header = manifest_dir.join("../include/forcelab_controller.h");
    println!("cargo:rerun-if-changed={}", header.display());
    let plugin = profile_dir.join(library_name("c_joint_pd"));
    compile_shared(WHO, &manifest_dir.join("c_joint_pd.c"), &plugin);
    println!("cargo:rustc-env=C_JOINT_PD_SO={}", plugin.display());
}
