//! c_joint_pd: builds the plain-C example controller `c_joint_pd.c` into `libc_joint_pd.so`,
//! next to the Rust plugins in the cargo profile directory (see `build.rs`). The source is
//! what `forcelab new-controller c_joint_pd --lang c` writes with its own law between the
//! `<law>` markers (`tests/tests/new_controller.rs` checks the rest against the template).
//!
//! Its tests drive the built C plugin through its descriptor. (The header is checked against
//! the Rust mirror by `controllers/sdk/abi_check`.)

/// File name of the C plugin in the profile directory (`target/<profile>/`).
pub const LIBRARY_FILE_NAME: &str = "libc_joint_pd.so";

#[cfg(test)]
mod plugin_tests {
    use std::ffi::{c_char, c_void, CStr};
    use std::mem::size_of;
    use std::ptr;

    use forcelab_sdk::abi::*;

    /// Fake gravity: g(q) = 3·q for 2 joints.
    unsafe extern "C" fn gravity(_: *mut c_void, q: *const f64, tau: *mut f64) -> FlStatus {
        for j in 0..2 {
            // SAFETY: the plugin passes 2-entry buffers.
            unsafe { *tau.add(j) = 3.0 * *q.add(j) };
        }
        FL_OK
    }
    const MODEL: FlModel = FlModel {
        gravity,
        ..FlModel::UNAVAILABLE
    };

    fn descriptor(lib: &libloading::Library) -> FlDescriptor {
        // SAFETY: the symbol has the ABI's signature and returns a static table.
        unsafe {
            let f: libloading::Symbol<FlDescriptorFn> = lib
                .get(DESCRIPTOR_SYMBOL.as_bytes())
                .expect("descriptor symbol");
            *f()
        }
    }

    /// Creates a 2-joint instance with these number parameters; Err carries the message.
    fn create(
        d: &FlDescriptor,
        params: &[(&CStr, f64)],
        model: Option<&FlModel>,
    ) -> Result<(*mut c_void, FlInstanceInfo), String> {
        let names = [c"j0".as_ptr(), c"j1".as_ptr()];
        let limits = [1.0; 2];
        let robot = FlRobot {
            struct_size: size_of::<FlRobot>() as u32,
            command_kind: FL_COMMAND_JOINT_TORQUE,
            n_joints: 2,
            joint_names: names.as_ptr(),
            q_min: limits.as_ptr(),
            q_max: limits.as_ptr(),
            effort_max: limits.as_ptr(),
            velocity_max: limits.as_ptr(),
            n_links: 0,
            link_names: ptr::null(),
            tool_link: -1,
            sensor_link: -1,
            urdf_path: c"robot.urdf".as_ptr(),
        };
        let raw: Vec<FlParam> = params
            .iter()
            .map(|(name, number)| FlParam {
                name: name.as_ptr(),
                kind: FL_PARAM_NUMBER,
                number: *number,
                text: ptr::null(),
                array: ptr::null(),
                array_len: 0,
            })
            .collect();
        let args = FlCreateArgs {
            struct_size: size_of::<FlCreateArgs>() as u32,
            abi_major: ABI_MAJOR,
            abi_minor: ABI_MINOR,
            control_period_s: 0.5,
            seed: 0,
            robot: &robot,
            params: raw.as_ptr(),
            n_params: raw.len(),
            reference_names: ptr::null(),
            n_references: 0,
            model: model.map_or(ptr::null(), |m| m as *const FlModel),
        };
        let mut info = FlInstanceInfo::EMPTY;
        let mut instance = ptr::null_mut();
        let mut message = [0 as c_char; 128];
        // SAFETY: every pointer is valid for the call.
        let status = unsafe {
            (d.create)(
                &args,
                &mut instance,
                &mut info,
                message.as_mut_ptr(),
                message.len(),
            )
        };
        if status == FL_OK {
            Ok((instance, info))
        } else {
            // SAFETY: the plugin NUL-terminates within the capacity.
            Err(unsafe { CStr::from_ptr(message.as_ptr()) }
                .to_string_lossy()
                .into_owned())
        }
    }

    fn step(d: &FlDescriptor, instance: *mut c_void, tick: u64, q: [f64; 2]) -> ([f64; 2], f64) {
        let inputs = FlInputs {
            struct_size: size_of::<FlInputs>() as u32,
            wrench_valid: 0,
            tick,
            time_s: tick as f64 * 0.5,
            q: q.as_ptr(),
            n_joints: 2,
            wrench: [0.0; 6],
            references: ptr::null(),
            n_references: 0,
            qd_est: ptr::null(),
            wrench_age_s: 0.0,
            gauges_valid: 0,
            reserved: 0,
            gauges: [0.0; 8],
        };
        let (mut commands, mut channel) = ([0.0; 2], [0.0]);
        let mut outputs = FlOutputs {
            commands: commands.as_mut_ptr(),
            n_commands: 2,
            channels: channel.as_mut_ptr(),
            n_channels: 1,
        };
        // SAFETY: a live instance and valid buffers.
        assert_eq!(unsafe { (d.step)(instance, &inputs, &mut outputs) }, FL_OK);
        (commands, channel[0])
    }

    #[test]
    fn c_plugin_runs_pd_with_gravity_and_reports_errors() {
        // SAFETY: our own C plugin; it has no initialisers.
        let lib = unsafe { libloading::Library::new(env!("C_JOINT_PD_SO")) }.expect("load plugin");
        let d = descriptor(&lib);
        // SAFETY: a static C string.
        assert_eq!(unsafe { CStr::from_ptr(d.name) }, c"c_joint_pd");

        let (instance, info) =
            create(&d, &[(c"kp", 10.0), (c"kd", 1.0)], Some(&MODEL)).expect("create");
        assert_eq!(info.n_channels, 1);
        // SAFETY: the channel table is valid until destroy.
        assert_eq!(unsafe { CStr::from_ptr((*info.channels).name) }, c"q_err_0");
        assert_eq!(step(&d, instance, 0, [1.0, 2.0]), ([3.0, 6.0], 0.0));
        // Moved by +0.5 in 0.5 s: qd = 1 rad/s. tau = 10·(−0.5) − 1·1 + 3·q.
        assert_eq!(
            step(&d, instance, 1, [1.5, 2.5]),
            ([-6.0 + 4.5, -6.0 + 7.5], -0.5)
        );
        // SAFETY: a live instance, destroyed once.
        unsafe { (d.destroy)(instance) };

        // The host checks names against PARAMS and passes every default, so create only
        // finds a parameter missing when called without the host.
        assert_eq!(
            create(&d, &[(c"kp", 1.0)], Some(&MODEL)).err().as_deref(),
            Some("kp and kd: expected a number each")
        );
        let err = create(&d, &[], None).err().unwrap_or_default();
        assert!(err.contains("needs the host's model services"), "{err}");
    }
}
