//! The export glue: the static descriptor and generic `extern "C"` entry points.
//!
//! [`export_controller!`](crate::export_controller) is all a plugin needs; the items here are
//! public so the macro (and tests that act as a host) can reach them.
//!
//! Every entry point catches panics: a panic becomes `FL_ERROR` with the message
//! `panic in step (tick 17): <payload>`, and the instance then only accepts destroy. This needs
//! the default `panic = "unwind"`; a plugin built with `panic = "abort"` aborts the host.

use std::any::Any;
use std::ffi::{c_char, c_void, CStr, CString};
use std::mem::size_of;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::abi::{
    FlChannel, FlCreateArgs, FlDescriptor, FlInputs, FlInstanceInfo, FlOutputs, FlParam, FlStatus,
    ABI_MAJOR, ABI_MINOR, FL_DISCARD, FL_ERROR, FL_FATAL, FL_OK, FL_WARNING,
};
use crate::host;
use crate::{
    Channel, Controller, ControllerError, CreateContext, StepInput, StepOutput, StepStatus,
};

/// What the export macro knows about a plugin: its controller type, name and version.
pub trait Plugin {
    /// The exported controller.
    type Controller: Controller;
    /// Plugin name (the macro uses `CARGO_PKG_NAME`).
    const NAME: &'static CStr;
    /// Plugin version (the macro uses `CARGO_PKG_VERSION`).
    const VERSION: &'static CStr;
}

/// The static entry table of a plugin, shareable between threads.
#[repr(transparent)]
#[derive(Debug)]
pub struct Descriptor(FlDescriptor);

// SAFETY: a Descriptor is never mutated and only points to 'static data (the name and version
// strings) and to functions, so sharing it between threads is sound.
unsafe impl Sync for Descriptor {}

impl Descriptor {
    /// The pointer `forcelab_controller_descriptor` returns.
    pub const fn as_ptr(&self) -> *const FlDescriptor {
        &self.0
    }

    /// The entry table.
    pub const fn raw(&self) -> &FlDescriptor {
        &self.0
    }
}

/// `text` (which must end in a NUL and have no other) as a C string, at compile time.
pub const fn c_str(text: &'static str) -> &'static CStr {
    match CStr::from_bytes_with_nul(text.as_bytes()) {
        Ok(s) => s,
        Err(_) => panic!("plugin name and version must be NUL-terminated with no inner NUL"),
    }
}

/// The entry table of plugin `P`: the glue functions monomorphised for its controller.
pub const fn descriptor<P: Plugin>() -> Descriptor {
    Descriptor(FlDescriptor {
        struct_size: size_of::<FlDescriptor>() as u32,
        abi_major: ABI_MAJOR,
        abi_minor: ABI_MINOR,
        name: P::NAME.as_ptr(),
        version: P::VERSION.as_ptr(),
        create: create::<P>,
        step: step::<P::Controller>,
        reset: reset::<P::Controller>,
        destroy: destroy::<P::Controller>,
        message: message::<P::Controller>,
        params: match P::Controller::PARAMS {
            Some(specs) => crate::ParamSpec::table(specs),
            None => std::ptr::null(),
        },
        n_params: match P::Controller::PARAMS {
            Some(specs) => specs.len(),
            None => 0,
        },
        set_param: Some(set_param::<P::Controller>),
    })
}

/// Sizes the instance checks every step against.
#[derive(Debug, Clone, Copy)]
struct Shape {
    n_joints: usize,
    n_references: usize,
    n_channels: usize,
}

impl Shape {
    fn check(&self, inputs: &FlInputs, outputs: &FlOutputs) -> Result<(), ControllerError> {
        let counts = [
            ("inputs.n_joints", inputs.n_joints, self.n_joints),
            ("outputs.n_commands", outputs.n_commands, self.n_joints),
            (
                "inputs.n_references",
                inputs.n_references,
                self.n_references,
            ),
            ("outputs.n_channels", outputs.n_channels, self.n_channels),
        ];
        match counts.iter().find(|(_, got, want)| got != want) {
            None => Ok(()),
            Some((what, got, want)) => Err(ControllerError::new(format!(
                "step: {what} is {got}, the instance was created for {want}"
            ))),
        }
    }
}

/// One live instance: the controller and everything handed to the host.
struct Instance<C> {
    controller: C,
    shape: Shape,
    /// Owns the strings `channel_table` points into.
    _channel_text: Vec<(CString, CString)>,
    channel_table: Vec<FlChannel>,
    /// Owns the strings `routine_table` points into.
    _routine_text: Vec<CString>,
    routine_table: Vec<*const c_char>,
    /// ABI 1.2: the channels' roles, parallel to `channel_table`.
    role_table: Vec<u32>,
    /// ABI 1.2: the joint windows behind the axis-velocity channel (n_joints or empty).
    velocity_windows: Vec<f64>,
    /// The last message, always NUL-terminated; reused so that OK steps do not allocate.
    message: Vec<u8>,
    /// Why the instance refuses further calls (a panic or a fatal error), if it does.
    broken: Option<String>,
}

fn channel_strings(channels: &[Channel]) -> Result<Vec<(CString, CString)>, ControllerError> {
    let bad = |c: &Channel, why: &str| {
        ControllerError::new(format!("channel `{}` (unit `{}`): {why}", c.name, c.unit))
    };
    let mut out = Vec::with_capacity(channels.len());
    for (i, c) in channels.iter().enumerate() {
        if !Channel::is_valid_name(&c.name) {
            return Err(bad(c, "the name must match [A-Za-z0-9_]+"));
        }
        if channels[..i].iter().any(|o| o.name == c.name) {
            return Err(bad(c, "declared twice"));
        }
        let unit = CString::new(c.unit.as_str()).map_err(|_| bad(c, "NUL in the unit"))?;
        let name = CString::new(c.name.as_str()).map_err(|_| bad(c, "NUL in the name"))?;
        out.push((name, unit));
    }
    Ok(out)
}

impl<C: Controller> Instance<C> {
    fn new(controller: C, n_joints: usize, n_references: usize) -> Result<Self, ControllerError> {
        let channels = controller.channels();
        let text = channel_strings(&channels)?;
        let role_table = channels.iter().map(|c| c.role.code()).collect();
        let velocity_windows = controller.velocity_windows();
        if !velocity_windows.is_empty() && velocity_windows.len() != n_joints {
            return Err(ControllerError::new(format!(
                "velocity_windows: {} values for {n_joints} joints",
                velocity_windows.len()
            )));
        }
        let channel_table = text
            .iter()
            .map(|(name, unit)| FlChannel {
                name: name.as_ptr(),
                unit: unit.as_ptr(),
            })
            .collect();
        let routine_text = controller
            .routines()
            .into_iter()
            .map(|r| {
                CString::new(r.as_str())
                    .map_err(|_| ControllerError::new(format!("routine `{r}`: NUL in the name")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let routine_table = routine_text.iter().map(|r| r.as_ptr()).collect();
        let mut message = Vec::with_capacity(256);
        message.push(0);
        Ok(Self {
            controller,
            shape: Shape {
                n_joints,
                n_references,
                n_channels: text.len(),
            },
            _channel_text: text,
            channel_table,
            _routine_text: routine_text,
            routine_table,
            role_table,
            velocity_windows,
            message,
            broken: None,
        })
    }

    fn set_message(&mut self, text: &str) {
        self.message.clear();
        self.message
            .extend(text.bytes().map(|b| if b == 0 { b'?' } else { b }));
        self.message.push(0);
    }

    /// `FL_ERROR` if an earlier panic or fatal error broke the instance.
    fn refuse(&mut self, call: &str) -> Option<FlStatus> {
        let reason = self.broken.clone()?;
        self.set_message(&format!(
            "{call} refused: the instance is unusable after {reason}; only destroy is accepted"
        ));
        Some(FL_ERROR)
    }

    fn poison(&mut self, reason: String) -> FlStatus {
        self.set_message(&reason);
        self.broken = Some(reason);
        FL_ERROR
    }

    fn report(&mut self, result: Result<StepStatus, ControllerError>) -> FlStatus {
        match result {
            Ok(StepStatus::Ok) => {
                self.set_message("");
                FL_OK
            }
            Ok(StepStatus::Warning(text)) => {
                self.set_message(&text);
                FL_WARNING
            }
            Ok(StepStatus::Discard(text)) => {
                self.set_message(&text);
                FL_DISCARD
            }
            Err(e) if e.is_fatal() => {
                self.poison(format!("fatal error: {e}"));
                FL_FATAL
            }
            Err(e) => {
                self.set_message(e.message());
                e.status()
            }
        }
    }

    /// # Safety
    /// `inputs` and `outputs` are the host's, valid for the call (ABI contract).
    unsafe fn step_body(
        &mut self,
        inputs: *const FlInputs,
        outputs: *mut FlOutputs,
        tick: &mut u64,
    ) -> Result<StepStatus, ControllerError> {
        // SAFETY: the host's inputs, valid for the call; checked for null and size.
        let inputs = unsafe { host::sized_ref(inputs, "step inputs")? };
        *tick = inputs.tick;
        // SAFETY: the host's outputs, valid and exclusive for the call (fl_outputs has no
        // struct_size); checked for null.
        let outputs = unsafe { outputs.as_mut() }
            .ok_or_else(|| ControllerError::new("step: null outputs"))?;
        self.shape.check(inputs, outputs)?;
        // SAFETY: the counts match the shape; the host's buffers hold that many values for the
        // call, and the two output buffers do not overlap (ABI contract).
        let (q, references, commands, channels) = unsafe {
            (
                host::slice(inputs.q, inputs.n_joints, "inputs.q")?,
                host::slice(inputs.references, inputs.n_references, "inputs.references")?,
                host::slice_mut(outputs.commands, outputs.n_commands, "outputs.commands")?,
                host::slice_mut(outputs.channels, outputs.n_channels, "outputs.channels")?,
            )
        };
        let wrench = (inputs.wrench_valid != 0).then_some(&inputs.wrench);
        let gauges = (inputs.gauges_valid != 0).then_some(&inputs.gauges);
        let qd_est = if inputs.qd_est.is_null() {
            None
        } else {
            // SAFETY: a non-null qd_est has n_joints values for the call (ABI 1.1 contract).
            Some(unsafe { host::slice(inputs.qd_est, inputs.n_joints, "inputs.qd_est")? })
        };
        let input = StepInput::new(inputs.tick, inputs.time_s, q, wrench, references).with_sensing(
            qd_est,
            inputs.wrench_age_s,
            gauges,
        );
        let mut output = StepOutput::new(commands, channels);
        self.controller.step(&input, &mut output)
    }

    /// # Safety
    /// As [`step_body`](Self::step_body).
    unsafe fn step(&mut self, inputs: *const FlInputs, outputs: *mut FlOutputs) -> FlStatus {
        if let Some(status) = self.refuse("step") {
            return status;
        }
        let mut tick = 0;
        // SAFETY: the caller's promise, forwarded.
        let result = catch_unwind(AssertUnwindSafe(|| unsafe {
            self.step_body(inputs, outputs, &mut tick)
        }));
        match result {
            Ok(result) => self.report(result),
            Err(payload) => self.poison(format!(
                "panic in step (tick {tick}): {}",
                panic_text(&*payload)
            )),
        }
    }

    /// # Safety
    /// `param` is the host's `fl_param`, its pointers valid for the call.
    unsafe fn set_param(&mut self, param: *const FlParam) -> FlStatus {
        if let Some(status) = self.refuse("set_param") {
            return status;
        }
        // SAFETY: the caller's promise, forwarded.
        let result = catch_unwind(AssertUnwindSafe(|| unsafe {
            let (name, value) = host::param_ref(param)?;
            self.controller.set_param(&name, &value)
        }));
        match result {
            Ok(result) => self.report(result.map(|()| StepStatus::Ok)),
            Err(payload) => self.poison(format!("panic in set_param: {}", panic_text(&*payload))),
        }
    }

    fn reset(&mut self) -> FlStatus {
        if let Some(status) = self.refuse("reset") {
            return status;
        }
        match catch_unwind(AssertUnwindSafe(|| self.controller.reset())) {
            Ok(result) => self.report(result.map(|()| StepStatus::Ok)),
            Err(payload) => self.poison(format!("panic in reset: {}", panic_text(&*payload))),
        }
    }
}

/// The text of a panic payload (`&str` or `String`, as `panic!` makes them).
fn panic_text(payload: &(dyn Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(panic payload is not a string)")
}

/// The outermost guard of every entry point: no unwinding ever crosses the C boundary.
fn guard<R>(fallback: R, body: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// Writes `text` into the host's buffer, truncated at a character boundary and NUL-terminated.
///
/// # Safety
/// A non-null `buffer` has room for `capacity` bytes.
unsafe fn write_message(buffer: *mut c_char, capacity: usize, text: &str) {
    if buffer.is_null() || capacity == 0 {
        return;
    }
    let mut len = text.len().min(capacity - 1);
    while !text.is_char_boundary(len) {
        len -= 1;
    }
    // SAFETY: buffer has capacity > len bytes; text has len bytes; they cannot overlap (text
    // is the plugin's own string).
    unsafe {
        std::ptr::copy_nonoverlapping(text.as_ptr().cast::<c_char>(), buffer, len);
        buffer.add(len).write(0);
    }
}

/// # Safety
/// The host's `create` arguments under the ABI contract.
unsafe fn create_body<P: Plugin>(
    args: *const FlCreateArgs,
    instance: *mut *mut c_void,
    info: *mut FlInstanceInfo,
) -> Result<(), ControllerError> {
    if instance.is_null() {
        return Err(ControllerError::new("create: null instance pointer"));
    }
    // SAFETY: the host's args, valid for the call; checked for null and size.
    let args = unsafe { host::sized_ref(args, "create args")? };
    if args.abi_major != ABI_MAJOR {
        return Err(ControllerError::new(format!(
            "host ABI {}.{} is not compatible with the plugin's ABI {ABI_MAJOR}.{ABI_MINOR}",
            args.abi_major, args.abi_minor
        )));
    }
    let name = P::NAME.to_str().unwrap_or("controller");
    // SAFETY: the args' pointers are valid under the ABI contract.
    let mut host_args = unsafe { host::create_args(args, name)? };
    if let Some(specs) = P::Controller::PARAMS {
        host_args.params.declare(specs);
    }
    let controller = {
        let mut ctx = CreateContext::new(
            args.control_period_s,
            args.seed,
            &host_args.robot,
            &mut host_args.params,
            &host_args.reference_names,
        )
        .with_model(host_args.model);
        P::Controller::create(&mut ctx)?
    };
    host_args.params.finish()?;
    let boxed = Box::new(Instance::new(
        controller,
        host_args.robot.n_joints(),
        host_args.reference_names.len(),
    )?);
    // SAFETY: the host's info, exclusive for the call; checked for null and size.
    let info = unsafe { host::sized_mut(info, "instance info")? };
    info.channels = boxed.channel_table.as_ptr();
    info.n_channels = boxed.channel_table.len();
    info.routines = boxed.routine_table.as_ptr();
    info.n_routines = boxed.routine_table.len();
    info.channel_roles = boxed.role_table.as_ptr();
    info.velocity_windows = if boxed.velocity_windows.is_empty() {
        std::ptr::null()
    } else {
        boxed.velocity_windows.as_ptr()
    };
    // SAFETY: instance is a non-null out-pointer of the host, valid for the call.
    unsafe { instance.write(Box::into_raw(boxed).cast()) };
    Ok(())
}

unsafe extern "C" fn create<P: Plugin>(
    args: *const FlCreateArgs,
    instance: *mut *mut c_void,
    info: *mut FlInstanceInfo,
    message: *mut c_char,
    message_capacity: usize,
) -> FlStatus {
    guard(FL_ERROR, || {
        // SAFETY: the host's arguments under the ABI contract, forwarded.
        let result = catch_unwind(AssertUnwindSafe(|| unsafe {
            create_body::<P>(args, instance, info)
        }));
        let error = match result {
            Ok(Ok(())) => return FL_OK,
            Ok(Err(e)) => e,
            Err(payload) => {
                ControllerError::new(format!("panic in create: {}", panic_text(&*payload)))
            }
        };
        // SAFETY: message has room for message_capacity bytes (ABI contract).
        unsafe { write_message(message, message_capacity, error.message()) };
        error.status()
    })
}

/// The instance behind a host handle.
///
/// # Safety
/// A non-null `instance` was returned by `create::<P>` for this `C` and not yet destroyed, and
/// no other call on it runs at the same time (ABI contract).
unsafe fn instance_mut<'a, C>(instance: *mut c_void) -> Option<&'a mut Instance<C>> {
    // SAFETY: the caller's promise.
    unsafe { instance.cast::<Instance<C>>().as_mut() }
}

unsafe extern "C" fn step<C: Controller>(
    instance: *mut c_void,
    inputs: *const FlInputs,
    outputs: *mut FlOutputs,
) -> FlStatus {
    guard(FL_ERROR, || {
        // SAFETY: the host's handle and buffers under the ABI contract.
        unsafe { instance_mut::<C>(instance).map_or(FL_ERROR, |i| i.step(inputs, outputs)) }
    })
}

unsafe extern "C" fn reset<C: Controller>(instance: *mut c_void) -> FlStatus {
    guard(FL_ERROR, || {
        // SAFETY: the host's handle under the ABI contract.
        unsafe { instance_mut::<C>(instance).map_or(FL_ERROR, Instance::reset) }
    })
}

unsafe extern "C" fn set_param<C: Controller>(
    instance: *mut c_void,
    param: *const FlParam,
) -> FlStatus {
    guard(FL_ERROR, || {
        // SAFETY: the host's handle and parameter under the ABI contract.
        unsafe { instance_mut::<C>(instance).map_or(FL_ERROR, |i| i.set_param(param)) }
    })
}

unsafe extern "C" fn destroy<C: Controller>(instance: *mut c_void) {
    guard((), || {
        if !instance.is_null() {
            // SAFETY: the handle came from Box::into_raw in create and the host destroys it once.
            drop(unsafe { Box::from_raw(instance.cast::<Instance<C>>()) });
        }
    });
}

unsafe extern "C" fn message<C: Controller>(instance: *mut c_void) -> *const c_char {
    const EMPTY: &CStr = c"";
    guard(EMPTY.as_ptr(), || {
        // SAFETY: the host's handle under the ABI contract.
        match unsafe { instance_mut::<C>(instance) } {
            Some(i) => i.message.as_ptr().cast(),
            None => EMPTY.as_ptr(),
        }
    })
}
