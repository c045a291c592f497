//! Builds the C++ plugin `libcpp_joint_pd.so` into the cargo profile directory (next to the
//! Rust plugins and the `forcelab` binary), and checks that `forcelab_controller.hpp` compiles
//! as C++11 (`cxx11_check.cpp`).

use c_plugin_build::{check_cpp11, compile_shared_cpp, env_path, library_name, profile_dir};

const WHO: &str = "cpp_joint_pd";

fn main() {
    let manifest_dir = env_path(WHO, "CARGO_MANIFEST_DIR");
    let profile_dir = profile_dir(WHO);
    let include = manifest_dir.join("../include");
    for header in ["forcelab_controller.h", "forcelab_controller.hpp"] {
        println!("cargo:rerun-if-changed={}", include.join(header).display());
    }
    check_cpp11(WHO, &manifest_dir.join("cxx11_check.cpp"), &include);
    let plugin = profile_dir.join(library_name("cpp_joint_pd"));
    compile_shared_cpp(
        WHO,
        &manifest_dir.join("cpp_joint_pd.cpp"),
        &include,
        &plugin,
    );
    println!("cargo:rustc-env=CPP_JOINT_PD_SO={}", plugin.display());
}
