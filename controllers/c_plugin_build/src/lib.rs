//! Build-script helper for C controller plugins: compiles a C file against
//! `controllers/include/forcelab_controller.h` into a shared library, with the flags every
//! forcelab C plugin is held to (`-std=c99 -O2 -fPIC -shared -Wall -Wextra -Werror`).
//!
//! Build scripts report failures by exiting with a message, so these functions do too.

use std::env;
use std::path::{Path, PathBuf};
use std::process::exit;

/// Compiler flags of every C plugin.
pub const FLAGS: [&str; 7] = [
    "-std=c99", "-O2", "-fPIC", "-shared", "-Wall", "-Wextra", "-Werror",
];

/// Ends the build script with `message`, prefixed by `who`.
pub fn fail(who: &str, message: &str) -> ! {
    eprintln!("{who} build: {message}");
    exit(1)
}

/// A path cargo gives the build script in the environment variable `key`.
pub fn env_path(who: &str, key: &str) -> PathBuf {
    env::var_os(key)
        .map(PathBuf::from)
        .unwrap_or_else(|| fail(who, &format!("cargo did not set {key}")))
}

/// The shared-library file name for `stem` on the target (`lib<stem>.so` on Linux).
pub fn library_name(stem: &str) -> String {
    match env::var("CARGO_CFG_TARGET_OS").as_deref() {
        Ok("macos") | Ok("ios") => format!("lib{stem}.dylib"),
        Ok("windows") => format!("{stem}.dll"),
        _ => format!("lib{stem}.so"),
    }
}

/// Compiles `source` into the shared library `output` with [`FLAGS`], and tells cargo to
/// rebuild when `source` changes.
pub fn compile_shared(who: &str, source: &Path, output: &Path) {
    println!("cargo:rerun-if-changed={}", source.display());
    let compiler = cc::Build::new().get_compiler();
    let status = compiler
        .to_command()
        .args(FLAGS)
        .arg(source)
        .arg("-o")
        .arg(output)
        .status()
        .unwrap_or_else(|e| fail(who, &format!("cannot run the C compiler: {e}")));
    if !status.success() {
        fail(
            who,
            &format!("compiling {} failed ({status})", source.display()),
        );
    }
}
