//! Builds the fixture libraries of the plugin-loading tests into `OUT_DIR`: a plugin with the
//! wrong ABI version (`tests/fixtures/wrong_abi.c`) and a library without the descriptor symbol
//! (`tests/fixtures/no_symbol.c`). Their paths reach the tests as `FORCELAB_TEST_WRONG_ABI_SO`
//! and `FORCELAB_TEST_NO_SYMBOL_SO`.

use std::env;
use std::path::{Path, PathBuf};
use std::process::exit;

const FLAGS: [&str; 7] = [
    "-std=c99", "-O2", "-fPIC", "-shared", "-Wall", "-Wextra", "-Werror",
];

fn fail(message: &str) -> ! {
    eprintln!("forcelab-tests build: {message}");
    exit(1)
}

fn env_path(key: &str) -> PathBuf {
    env::var_os(key)
        .map(PathBuf::from)
        .unwrap_or_else(|| fail(&format!("cargo did not set {key}")))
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
    let header = manifest_dir.join("../controllers/include/forcelab_controller.h");
    println!("cargo:rerun-if-changed={}", header.display());
    let compiler = cc::Build::new().get_compiler();
    for (stem, var) in [
        ("wrong_abi", "FORCELAB_TEST_WRONG_ABI_SO"),
        ("no_symbol", "FORCELAB_TEST_NO_SYMBOL_SO"),
    ] {
        let source = manifest_dir.join("fixtures").join(format!("{stem}.c"));
        println!("cargo:rerun-if-changed={}", source.display());
        let output = out_dir.join(library_name(&format!("forcelab_test_{stem}")));
        compile(&compiler, &source, &output);
        println!("cargo:rustc-env={var}={}", output.display());
    }
}
