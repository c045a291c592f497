//! Building the PI force law FMU of `tests/fixtures/fmu/` (the tests' and the bundled
//! example's): `pi_force.c` compiled with the system C compiler, packed with
//! `modelDescription.xml` into an FMI 3.0 `.fmu` archive.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The FMI platform directory of this machine under `binaries/` (`x86_64-linux`).
pub fn platform() -> String {
    let os = match std::env::consts::OS {
        "macos" => "darwin",
        other => other,
    };
    format!("{}-{os}", std::env::consts::ARCH)
}

/// Compiles `tests/fixtures/fmu/pi_force.c` with `$CC` (default `cc`) into `work_dir` and
/// packs `out` (`modelDescription.xml` and `binaries/<platform>/pi_force.<so|dylib>`). Panics
/// with the reason on failure.
pub fn build_pi_force_fmu(work_dir: &Path, out: &Path) -> PathBuf {
    let fixtures = crate::fixture("fmu");
    let so = work_dir.join("pi_force_binary");
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = Command::new(&compiler)
        .args([
            "-std=c99", "-O2", "-fPIC", "-shared", "-Wall", "-Wextra", "-Werror", "-I",
        ])
        .arg(fixtures.join("include"))
        .arg(fixtures.join("pi_force.c"))
        .arg("-o")
        .arg(&so)
        .status()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{compiler}`: {e}"));
    assert!(status.success(), "compiling pi_force.c failed: {status}");
    let file = std::fs::File::create(out)
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", out.display()));
    let mut zip = zip::ZipWriter::new(file);
    let binary = format!(
        "binaries/{}/pi_force.{}",
        platform(),
        std::env::consts::DLL_EXTENSION
    );
    let entries = [
        (
            "modelDescription.xml".to_string(),
            fixtures.join("modelDescription.xml"),
        ),
        (binary, so),
    ];
    for (name, path) in entries {
        let bytes =
            std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        zip.start_file(name, zip::write::SimpleFileOptions::default())
            .and_then(|()| zip.write_all(&bytes).map_err(Into::into))
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
    }
    zip.finish()
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
    out.to_path_buf()
}
