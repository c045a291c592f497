//! Builds the fixture libraries of the plugin-loading tests into `OUT_DIR`: a plugin with the
//! wrong ABI version (`tests/fixtures/wrong_abi.c`), a library without the descriptor symbol
//! (`tests/fixtures/no_symbol.c`) and one that exports it under its C++-mangled name
//! (`tests/fixtures/cpp_mangled.c`), and a C plugin declaring forbidden log channels
//! (`tests/fixtures/bad_channel.c`), one whose descriptor function returns NULL
//! (`null_descriptor.c`), one whose create fails silently (`silent_create.c`), and the C joint
//! PD as built against ABI 1.0, 1.1 and 1.2 with those versions' frozen headers
//! (`tests/fixtures/abi_1_0/`, `abi_1_1/`, `abi_1_2/`). Their paths reach the tests as
//! `FORCELAB_TEST_<NAME>_SO` (`WRONG_ABI`, `NO_SYMBOL`, `CPP_MANGLED`, `BAD_CHANNEL`,
//! `NULL_DESCRIPTOR`, `SILENT_CREATE`, `ABI_1_0`, `ABI_1_1`, `ABI_1_2`).

use c_plugin_build::{compile_shared, env_path, library_name};

const WHO: &str = "forcelab-tests";

fn main() {
    let manifest_dir = env_path(WHO, "CARGO_MANIFEST_DIR");
    let out_dir = env_path(WHO, "OUT_DIR");
    let header = manifest_dir.join("../controllers/include/forcelab_controller.h");
    println!("cargo:rerun-if-changed={}", header.display());
    for (stem, var) in [
        ("wrong_abi", "FORCELAB_TEST_WRONG_ABI_SO"),
        ("no_symbol", "FORCELAB_TEST_NO_SYMBOL_SO"),
        ("cpp_mangled", "FORCELAB_TEST_CPP_MANGLED_SO"),
        ("bad_channel", "FORCELAB_TEST_BAD_CHANNEL_SO"),
        ("null_descriptor", "FORCELAB_TEST_NULL_DESCRIPTOR_SO"),
        ("silent_create", "FORCELAB_TEST_SILENT_CREATE_SO"),
        ("abi_1_0/c_joint_pd", "FORCELAB_TEST_ABI_1_0_SO"),
        ("abi_1_1/c_joint_pd", "FORCELAB_TEST_ABI_1_1_SO"),
        ("abi_1_2/c_joint_pd", "FORCELAB_TEST_ABI_1_2_SO"),
    ] {
        let source = manifest_dir.join("fixtures").join(format!("{stem}.c"));
        let lib = stem.replace('/', "_");
        let output = out_dir.join(library_name(&format!("forcelab_test_{lib}")));
        compile_shared(WHO, &source, &output);
        println!("cargo:rustc-env={var}={}", output.display());
    }
}
