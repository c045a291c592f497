//! cpp_joint_pd: builds the C++ example controller `cpp_joint_pd.cpp` (written on the
//! header-only helper `controllers/include/forcelab_controller.hpp`) into
//! `libcpp_joint_pd.so`, next to the Rust plugins in the cargo profile directory (see
//! `build.rs`), and checks that the helper compiles as C++11.
//!
//! Its test reads the built plugin's descriptor; `tests/tests/cpp_plugin.rs` runs it on the
//! DD Arm II (`scenes/examples/cpp_joint_pd.toml`) and checks that an exception thrown in step
//! ends the run with its `what()`.

/// File name of the C++ plugin in the profile directory (`target/<profile>/`).
pub const LIBRARY_FILE_NAME: &str = "libcpp_joint_pd.so";

#[cfg(test)]
mod plugin_tests {
    use std::ffi::CStr;

    use forcelab_sdk::abi::*;
    use forcelab_sdk::{DeclView, ParamKind, ParamValue};

    #[test]
    fn the_descriptor_declares_the_class_params_table() {
        // SAFETY: our own C++ plugin; its static initialisers only build the descriptor.
        let lib =
            unsafe { libloading::Library::new(env!("CPP_JOINT_PD_SO")) }.expect("load plugin");
        // SAFETY: the symbol has the ABI's signature and returns a static table.
        let d = unsafe {
            let f: libloading::Symbol<FlDescriptorFn> = lib
                .get(DESCRIPTOR_SYMBOL.as_bytes())
                .expect("descriptor symbol");
            *f()
        };
        assert_eq!(d.struct_size as usize, std::mem::size_of::<FlDescriptor>());
        assert_eq!((d.abi_major, d.abi_minor), (ABI_MAJOR, ABI_MINOR));
        // SAFETY: static C strings of the plugin.
        let (name, version) = unsafe { (CStr::from_ptr(d.name), CStr::from_ptr(d.version)) };
        assert_eq!((name, version), (c"cpp_joint_pd", c"0.1.0"));
        assert_eq!(d.n_params, 4);
        // SAFETY: the table has n_params entries of valid declarations, static in the library.
        let decls: Vec<DeclView> = unsafe { std::slice::from_raw_parts(d.params, d.n_params) }
            .iter()
            .map(|p| unsafe { DeclView::of(p) })
            .collect();
        let names: Vec<&str> = decls.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "kp_nm_rad",
                "kd_nm_s_rad",
                "gravity_compensation",
                "fail_at_tick"
            ]
        );
        assert_eq!(decls[0].kind, Some(ParamKind::PerJoint));
        assert_eq!((decls[0].min, decls[0].max), (0.0, f64::INFINITY));
        assert_eq!(decls[2].default_value(), Some(ParamValue::Bool(true)));
        assert_eq!(
            decls[3].default_value(),
            None,
            "fail_at_tick has no default"
        );
        // Only the descriptor symbol is exported (-fvisibility=hidden).
        // SAFETY: looking a symbol up does not call it.
        let glue = unsafe {
            lib.get::<unsafe extern "C" fn()>(b"_ZN8forcelab6detail4GlueI7JointPdE7destroyEPv")
        };
        assert!(glue.is_err(), "the C++ glue is not exported");
    }
}
