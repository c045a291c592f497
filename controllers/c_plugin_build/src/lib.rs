//! Build-script helper for C and C++ controller plugins: compiles a C file against
//! `controllers/include/forcelab_controller.h` (or a C++ file against
//! `forcelab_controller.hpp`) into a shared library, with the flags every forcelab plugin is
//! held to, the flags of the Makefile `forcelab new-controller` writes ([`C_PLUGIN_FLAGS`],
//! [`CXX_FLAGS`]: `-O2 -fPIC -shared -fvisibility=hidden -Wall -Wextra -Werror -pedantic`, C99
//! or C++17). The test fixtures, some written against the ABI 1.0 header that has no
//! `FL_EXPORT`, are built with [`FLAGS`] (default visibility, no `-pedantic`).
//!
//! Build scripts report failures by exiting with a message, so these functions do too.

#![forbid(unsafe_code)]

use std::env;
use std::path::{Path, PathBuf};
use std::process::{exit, Command};

/// Compiler flags of the C test fixtures ([`compile_shared`]): every symbol exported.
pub const FLAGS: [&str; 7] = [
    "-std=c99", "-O2", "-fPIC", "-shared", "-Wall", "-Wextra", "-Werror",
];

/// Compiler flags of every C plugin ([`compile_c_plugin`]), as in the Makefile of
/// `forcelab new-controller --lang c`: only the `FL_EXPORT` descriptor symbol is exported.
pub const C_PLUGIN_FLAGS: [&str; 9] = [
    "-std=c99",
    "-O2",
    "-fPIC",
    "-shared",
    "-fvisibility=hidden",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
];

/// Compiler flags of every C++ plugin, as in the Makefile of `forcelab new-controller --lang
/// cpp`: only the `FL_EXPORT` descriptor symbol is exported.
pub const CXX_FLAGS: [&str; 9] = [
    "-std=c++17",
    "-O2",
    "-fPIC",
    "-shared",
    "-fvisibility=hidden",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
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

/// The cargo profile directory (`target/<profile>`, next to the `forcelab` binary and the Rust
/// plugins), from the build script's `OUT_DIR` = `target/<profile>/build/<crate>-<hash>/out`.
pub fn profile_dir(who: &str) -> PathBuf {
    let out_dir = env_path(who, "OUT_DIR");
    out_dir
        .ancestors()
        .nth(3)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| fail(who, "OUT_DIR is not target/<profile>/build/<crate>/out"))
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
    let compiler = cc::Build::new().get_compiler();
    run(who, compiler.to_command().args(FLAGS), source, output);
}

/// Compiles the C plugin `source` into the shared library `output` with [`C_PLUGIN_FLAGS`] and
/// `-I include_dir`, and tells cargo to rebuild when `source` changes.
pub fn compile_c_plugin(who: &str, source: &Path, include_dir: &Path, output: &Path) {
    let compiler = cc::Build::new().get_compiler();
    let mut command = compiler.to_command();
    command.args(C_PLUGIN_FLAGS).arg("-I").arg(include_dir);
    run(who, &mut command, source, output);
}

/// Compiles the C++ `source` into the shared library `output` with [`CXX_FLAGS`] and
/// `-I include_dir`, and tells cargo to rebuild when `source` changes.
pub fn compile_shared_cpp(who: &str, source: &Path, include_dir: &Path, output: &Path) {
    let compiler = cc::Build::new().cpp(true).get_compiler();
    let mut command = compiler.to_command();
    command.args(CXX_FLAGS).arg("-I").arg(include_dir);
    run(who, &mut command, source, output);
}

/// Checks that the C++ `source` compiles as C++11 (`-std=c++11 -fsyntax-only`, warnings as
/// errors) with `-I include_dir`.
pub fn check_cpp11(who: &str, source: &Path, include_dir: &Path) {
    println!("cargo:rerun-if-changed={}", source.display());
    let compiler = cc::Build::new().cpp(true).get_compiler();
    let status = compiler
        .to_command()
        .args([
            "-std=c++11",
            "-fsyntax-only",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
        ])
        .arg("-I")
        .arg(include_dir)
        .arg(source)
        .status()
        .unwrap_or_else(|e| fail(who, &format!("cannot run the C++ compiler: {e}")));
    if !status.success() {
        fail(
            who,
            &format!("{} is not valid C++11 ({status})", source.display()),
        );
    }
}

/// Runs `command source -o output`.
fn run(who: &str, command: &mut Command, source: &Path, output: &Path) {
    println!("cargo:rerun-if-changed={}", source.display());
    let status = command
        .arg(source)
        .arg("-o")
        .arg(output)
        .status()
        .unwrap_or_else(|e| fail(who, &format!("cannot run the compiler: {e}")));
    if !status.success() {
        fail(
            who,
            &format!("compiling {} failed ({status})", source.display()),
        );
    }
}
