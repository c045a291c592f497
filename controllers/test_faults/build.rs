//! Compiles `src/throw.cpp` (the `cpp_exception` mode's C++ function) into a static library
//! linked into the plugin, with the C++ standard library.

fn main() {
    println!("cargo:rerun-if-changed=src/throw.cpp");
    cc::Build::new()
        .cpp(true)
        .file("src/throw.cpp")
        .flag_if_supported("-std=c++11")
        .warnings(true)
        .compile("test_faults_throw");
}
