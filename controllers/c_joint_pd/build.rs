//! Builds the C plugin `libc_joint_pd.so` into the cargo profile directory (next to the Rust
//! plugins and the `forcelab` binary), with the flags of the Makefile `forcelab new-controller
//! --lang c` writes and `-I controllers/include`.

use c_plugin_build::{compile_c_plugin, env_path, library_name, profile_dir};

const WHO: &str = "c_joint_pd";

fn main() {
    let manifest_dir = env_path(WHO, "CARGO_MANIFEST_DIR");
    let profile_dir = profile_dir(WHO);
    let include = manifest_dir.join("../include");
    let header = include.join("forcelab_controller.h");
    println!("cargo:rerun-if-changed={}", header.display());
    let plugin = profile_dir.join(library_name("c_joint_pd"));
    compile_c_plugin(WHO, &manifest_dir.join("c_joint_pd.c"), &include, &plugin);
    println!("cargo:rustc-env=C_JOINT_PD_SO={}", plugin.display());
}
