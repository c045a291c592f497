//! Tests of the export glue, acting as a host: build the ABI structs, call the generated
//! `extern "C"` entry points directly.

use std::ffi::{c_char, c_void, CStr, CString};
use std::mem::size_of;
use std::ptr;

use forcelab_sdk::abi::*;
use forcelab_sdk::export::{c_str, descriptor, Descriptor, Plugin};
use forcelab_sdk::{
    Channel, Controller, ControllerError, CreateContext, Model, StepInput, StepOutput, StepStatus,
};

/// Commands `gain · tick + g(q)[j]`; panics at tick 17 when `panic_at_17`; warns at tick 3,
/// discards at tick 4.
struct Probe {
    gain: f64,
    panic_at_17: bool,
    model: Option<Model>,
    gravity: Vec<f64>,
    resets: u32,
}

impl Controller for Probe {
    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        let gain = ctx.params().number_or("gain", 1.0)?;
        let panic_at_17 = ctx.params().bool_or("panic_at_17", false)?;
        if ctx.params().bool_or("panic_in_create", false)? {
            panic!("create blew up");
        }
        ctx.params().finish()?;
        Ok(Self {
            gain,
            panic_at_17,
            model: ctx.model(),
            gravity: vec![0.0; ctx.robot().n_joints()],
            resets: 0,
        })
    }

    fn channels(&self) -> Vec<Channel> {
        vec![Channel::new("tick", ""), Channel::new("resets", "")]
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        let tick = input.tick();
        if self.panic_at_17 && tick == 17 {
            panic!("boom at {tick}");
        }
        if let Some(model) = self.model {
            model.gravity(input.q(), &mut self.gravity)?;
        }
        for (c, g) in output.commands().iter_mut().zip(&self.gravity) {
            *c = self.gain * tick as f64 + g;
        }
        output.channels()[0] = tick as f64;
        output.channels()[1] = f64::from(self.resets);
        Ok(match tick {
            3 => StepStatus::Warning("tick 3 is odd".into()),
            4 => StepStatus::Discard("tick 4 is useless".into()),
            _ => StepStatus::Ok,
        })
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        self.resets += 1;
        Ok(())
    }
}

struct ProbePlugin;
impl Plugin for ProbePlugin {
    type Controller = Probe;
    const NAME: &'static CStr = c_str("probe\0");
    const VERSION: &'static CStr = c_str("0.1.0\0");
}
static DESCRIPTOR: Descriptor = descriptor::<ProbePlugin>();

fn d() -> &'static FlDescriptor {
    DESCRIPTOR.raw()
}

/// Fake gravity service: g(q) = 2·q.
unsafe extern "C" fn gravity(_: *mut c_void, q: *const f64, tau: *mut f64) -> FlStatus {
    for j in 0..2 {
        // SAFETY: the SDK passes n_joints = 2 entries.
        unsafe { *tau.add(j) = 2.0 * *q.add(j) };
    }
    FL_OK
}

/// A two-joint robot, its parameters and model, owned for the test.
struct Host {
    _joint_names: Vec<CString>,
    joint_ptrs: Vec<*const c_char>,
    limits: Vec<f64>,
    link_ptrs: Vec<*const c_char>,
    _link_names: Vec<CString>,
    _param_text: Vec<CString>,
    params: Vec<FlParam>,
    model: FlModel,
    robot: FlRobot,
    args: FlCreateArgs,
}

enum Value {
    Number(f64),
    Bool(bool),
    Text(&'static str),
}

impl Host {
    fn new(params: &[(&str, Value)]) -> Box<Self> {
        let joint_names: Vec<CString> = ["j0", "j1"]
            .iter()
            .map(|s| CString::new(*s).expect("no NUL"))
            .collect();
        let link_names: Vec<CString> = ["base", "tcp"]
            .iter()
            .map(|s| CString::new(*s).expect("no NUL"))
            .collect();
        let mut param_text = Vec::new();
        let raw_params = params
            .iter()
            .map(|(name, value)| {
                let name = CString::new(*name).expect("no NUL");
                let mut p = FlParam {
                    name: name.as_ptr(),
                    kind: FL_PARAM_NUMBER,
                    number: 0.0,
                    text: ptr::null(),
                    array: ptr::null(),
                    array_len: 0,
                };
                match value {
                    Value::Number(x) => p.number = *x,
                    Value::Bool(b) => (p.kind, p.number) = (FL_PARAM_BOOL, f64::from(u8::from(*b))),
                    Value::Text(s) => {
                        let text = CString::new(*s).expect("no NUL");
                        (p.kind, p.text) = (FL_PARAM_STRING, text.as_ptr());
                        param_text.push(text);
                    }
                }
                param_text.push(name);
                p
            })
            .collect();
        let mut host = Box::new(Self {
            joint_ptrs: joint_names.iter().map(|s| s.as_ptr()).collect(),
            _joint_names: joint_names,
            limits: vec![1.0, 1.0],
            link_ptrs: link_names.iter().map(|s| s.as_ptr()).collect(),
            _link_names: link_names,
            _param_text: param_text,
            params: raw_params,
            model: FlModel {
                gravity,
                ..FlModel::UNAVAILABLE
            },
            // SAFETY: FlRobot is a plain C struct (integers, floats, raw pointers): all-zero is
            // a valid value, overwritten below.
            robot: unsafe { std::mem::zeroed() },
            // SAFETY: FlCreateArgs is a plain C struct as well; filled in below.
            args: unsafe { std::mem::zeroed() },
        });
        host.robot = FlRobot {
            struct_size: size_of::<FlRobot>() as u32,
            command_kind: FL_COMMAND_JOINT_TORQUE,
            n_joints: 2,
            joint_names: host.joint_ptrs.as_ptr(),
            q_min: host.limits.as_ptr(),
            q_max: host.limits.as_ptr(),
            effort_max: host.limits.as_ptr(),
            velocity_max: host.limits.as_ptr(),
            n_links: 2,
            link_names: host.link_ptrs.as_ptr(),
            tool_link: 1,
            sensor_link: -1,
            urdf_path: c"robot.urdf".as_ptr(),
        };
        host.args = FlCreateArgs {
            struct_size: size_of::<FlCreateArgs>() as u32,
            abi_major: ABI_MAJOR,
            abi_minor: ABI_MINOR,
            control_period_s: 0.001,
            seed: 7,
            robot: &host.robot,
            params: host.params.as_ptr(),
            n_params: host.params.len(),
            reference_names: ptr::null(),
            n_references: 0,
            model: &host.model,
        };
        host
    }

    /// Calls create: the status, the instance, the info and the message.
    fn create(&self, capacity: usize) -> (FlStatus, *mut c_void, FlInstanceInfo, String) {
        let mut instance = ptr::null_mut();
        let mut info = FlInstanceInfo::EMPTY;
        let mut message = vec![b'#' as c_char; capacity.max(1)];
        // SAFETY: all pointers are valid for the call.
        let status = unsafe {
            (d().create)(
                &self.args,
                &mut instance,
                &mut info,
                message.as_mut_ptr(),
                capacity,
            )
        };
        // SAFETY: the glue NUL-terminates within capacity.
        let text = unsafe { CStr::from_ptr(message.as_ptr()) }
            .to_string_lossy()
            .into_owned();
        (
            status,
            instance,
            info,
            if status == FL_OK { String::new() } else { text },
        )
    }
}

/// One step: the status, the commands, the channels and the message.
fn step(instance: *mut c_void, tick: u64) -> (FlStatus, [f64; 2], [f64; 2], String) {
    let q = [0.5, -0.25];
    let inputs = FlInputs {
        struct_size: size_of::<FlInputs>() as u32,
        wrench_valid: 0,
        tick,
        time_s: tick as f64 * 0.001,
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
    let (mut commands, mut channels) = ([9.0; 2], [9.0; 2]);
    let mut outputs = FlOutputs {
        commands: commands.as_mut_ptr(),
        n_commands: 2,
        channels: channels.as_mut_ptr(),
        n_channels: 2,
    };
    // SAFETY: a live instance and valid buffers.
    let status = unsafe { (d().step)(instance, &inputs, &mut outputs) };
    (status, commands, channels, message(instance))
}

fn message(instance: *mut c_void) -> String {
    // SAFETY: a live instance; the message is NUL-terminated.
    unsafe { CStr::from_ptr((d().message)(instance)) }
        .to_string_lossy()
        .into_owned()
}

#[test]
fn descriptor_names_the_plugin() {
    let d = d();
    assert_eq!(d.struct_size as usize, size_of::<FlDescriptor>());
    assert_eq!((d.abi_major, d.abi_minor), (ABI_MAJOR, ABI_MINOR));
    // SAFETY: 'static C strings.
    unsafe {
        assert_eq!(CStr::from_ptr(d.name), c"probe");
        assert_eq!(CStr::from_ptr(d.version), c"0.1.0");
    }
}

#[test]
fn lifecycle_steps_with_gravity_and_statuses() {
    let host = Host::new(&[("gain", Value::Number(10.0))]);
    let (status, instance, info, _) = host.create(256);
    assert_eq!(status, FL_OK);
    assert_eq!(info.n_channels, 2);
    // SAFETY: the channel table is valid until destroy.
    let first = unsafe { CStr::from_ptr((*info.channels).name) };
    assert_eq!(first, c"tick");

    let (status, commands, channels, msg) = step(instance, 2);
    assert_eq!((status, msg.as_str()), (FL_OK, ""));
    assert_eq!(commands, [20.0 + 1.0, 20.0 - 0.5]);
    assert_eq!(channels, [2.0, 0.0]);
    assert_eq!(step(instance, 3).0, FL_WARNING);
    assert_eq!(message(instance), "tick 3 is odd");
    assert_eq!(step(instance, 4).0, FL_DISCARD);
    assert_eq!(message(instance), "tick 4 is useless");
    assert_eq!(step(instance, 5).3, "", "an OK step clears the message");

    // SAFETY: a live instance.
    assert_eq!(unsafe { (d().reset)(instance) }, FL_OK);
    assert_eq!(step(instance, 0).2, [0.0, 1.0]);
    // SAFETY: a live instance, destroyed once.
    unsafe { (d().destroy)(instance) };
}

#[test]
fn unknown_parameter_is_an_error_with_a_message() {
    let host = Host::new(&[("gian", Value::Number(1.0))]);
    let (status, instance, _, msg) = host.create(256);
    assert_eq!(status, FL_ERROR);
    assert!(instance.is_null());
    assert_eq!(
        msg,
        "unknown parameter `gian` for controller probe (known: gain, panic_at_17, panic_in_create)"
    );
}

#[test]
fn wrong_type_is_an_error_and_messages_are_truncated() {
    let host = Host::new(&[("gain", Value::Text("high"))]);
    let (status, _, _, msg) = host.create(256);
    assert_eq!(status, FL_ERROR);
    assert_eq!(msg, "parameter `gain`: expected a number, found a string");
    let (status, _, _, msg) = host.create(10);
    assert_eq!((status, msg.as_str()), (FL_ERROR, "parameter"));
}

#[test]
fn create_checks_struct_size_and_abi_major() {
    let mut host = Host::new(&[]);
    host.args.abi_major = 2;
    let (status, _, _, msg) = host.create(256);
    assert_eq!(status, FL_ERROR);
    assert!(msg.contains(&format!("host ABI 2.{ABI_MINOR}")), "{msg}");
    host.args.abi_major = ABI_MAJOR;
    host.args.struct_size = 8;
    let (status, _, _, msg) = host.create(256);
    assert_eq!(status, FL_ERROR);
    assert!(
        msg.starts_with("create args: struct_size 8 is smaller than"),
        "{msg}"
    );
}

#[test]
fn panic_in_step_is_an_error_and_the_instance_then_only_accepts_destroy() {
    let host = Host::new(&[("panic_at_17", Value::Bool(true))]);
    let (status, instance, _, _) = host.create(256);
    assert_eq!(status, FL_OK);
    assert_eq!(step(instance, 16).0, FL_OK);
    let (status, _, _, msg) = step(instance, 17);
    assert_eq!(status, FL_ERROR);
    assert_eq!(msg, "panic in step (tick 17): boom at 17");
    let (status, _, _, msg) = step(instance, 18);
    assert_eq!(status, FL_ERROR);
    assert!(msg.contains("only destroy is accepted"), "{msg}");
    // SAFETY: a live instance.
    assert_eq!(unsafe { (d().reset)(instance) }, FL_ERROR);
    // SAFETY: a live instance, destroyed once.
    unsafe { (d().destroy)(instance) };
}

#[test]
fn panic_in_create_is_an_error() {
    let host = Host::new(&[("panic_in_create", Value::Bool(true))]);
    let (status, instance, _, msg) = host.create(256);
    assert_eq!(
        (status, msg.as_str()),
        (FL_ERROR, "panic in create: create blew up")
    );
    assert!(instance.is_null());
}

#[test]
fn step_checks_the_sizes_it_was_created_for() {
    let host = Host::new(&[]);
    let (_, instance, _, _) = host.create(256);
    let q = [0.0; 3];
    let inputs = FlInputs {
        struct_size: size_of::<FlInputs>() as u32,
        wrench_valid: 0,
        tick: 0,
        time_s: 0.0,
        q: q.as_ptr(),
        n_joints: 3,
        wrench: [0.0; 6],
        references: ptr::null(),
        n_references: 0,
        qd_est: ptr::null(),
        wrench_age_s: 0.0,
        gauges_valid: 0,
        reserved: 0,
        gauges: [0.0; 8],
    };
    let mut buf = [0.0; 3];
    let mut outputs = FlOutputs {
        commands: buf.as_mut_ptr(),
        n_commands: 3,
        channels: ptr::null_mut(),
        n_channels: 0,
    };
    // SAFETY: a live instance and valid buffers.
    let status = unsafe { (d().step)(instance, &inputs, &mut outputs) };
    assert_eq!(status, FL_ERROR);
    assert_eq!(
        message(instance),
        "step: inputs.n_joints is 3, the instance was created for 2"
    );
    // SAFETY: a live instance, destroyed once.
    unsafe { (d().destroy)(instance) };
}

#[test]
fn a_failing_model_service_is_an_error_of_step() {
    let mut host = Host::new(&[]);
    host.model.gravity = FlModel::UNAVAILABLE.gravity;
    host.args.model = &host.model;
    let (status, instance, _, _) = host.create(256);
    assert_eq!(status, FL_OK);
    let (status, _, _, msg) = step(instance, 1);
    assert_eq!(status, FL_ERROR);
    assert_eq!(msg, "model service `gravity` failed (status 3)");
    // SAFETY: a live instance, destroyed once.
    unsafe { (d().destroy)(instance) };
}
