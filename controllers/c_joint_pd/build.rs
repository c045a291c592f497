//! Builds the C plugin `libc_joint_pd.so` into the cargo profile directory (next to the Rust
//! plugins and the `forcelab` binary) and `libforcelab_abi_layout.so` into `OUT_DIR` for the
//! layout test.

use std::env;
use std::path::{Path, PathBuf};
use std::process::exit;

const FLAGS: [&str; 7] = [
    "-std=c99", "-O2", "-fPIC", "-shared", "-Wall", "-Wextra", "-Werror",
];

fn env_path(key: &str) -> PathBuf {
    match env::var_os(key) {
        Some(v) => PathBuf::from(v),
        None => fail(&format!("cargo did not set {key}")),
    }
}

fn fail(message: &str) -> ! {
    eprintln!("c_joint_pd build: {message}");
    exit(1)
}

/// The shared-library file name for `stem` on the target (`lib<stem>.so` on Linux).
fn library_name(stem: &str) -> String {
    match env::var("CARGO_CFG_TARGET_OS").as_deref() {
        Ok("macos") | Ok("ios") => format!("lib{stem}.dylib"),
        Ok("windows") => format!("{stem}.dll"),
        _ => format!("lib{stem}.so"),
    }
}

fn compile(compiler: &cc::Tool, source: &Path, output: &Path) {
    let status = compiler
        .to_command()
        .args(FLAGS)
        .arg(source)
        .arg("-o")
        .arg(output)
        .status()
        .unwrap_or_else(|e| fail(&format!("cannot run the C compiler: {e}")));
    if !status.success() {
        fail(&format!("compiling {} failed ({status})", source.display()));
    }
}

fn main() {
    let manifest_dir = env_path("CARGO_MANIFEST_DIR");
    let out_dir = env_path("OUT_DIR");
    // OUT_DIR = target/<profile>/build/c_joint_pd-<hash>/out
    let profile_dir = out_dir
        .ancestors()
        .nth(3)
        .unwrap_or_else(|| fail("OUT_DIR is not target/<profile>/build/<crate>/out"));
    let plugin_source = manifest_dir.join("c_joint_pd.c");
    let layout_source = manifest_dir.join("abi_layout.c");
    let header = manifest_dir.join("../include/forcelab_controller.h");
    for path in [&plugin_source, &layout_source, &header] {
        println!("cargo:rerun-if-changed={}", path.display());
    }

    let compiler = cc::Build::new().get_compiler();
    let plugin = profile_dir.join(library_name("c_joint_pd"));
    let layout = out_dir.join(library_name("forcelab_abi_layout"));
    compile(&compiler, &plugin_source, &plugin);
    compile(&compiler, &layout_source, &layout);
    println!("cargo:rustc-env=C_JOINT_PD_SO={}", plugin.display());
    println!(
        "cargo:rustc-env=FORCELAB_ABI_LAYOUT_SO={}",
        layout.display()
    );
}
