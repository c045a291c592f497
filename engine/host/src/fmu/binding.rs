//! The FMI 3.0 functions forcelab calls, loaded from the FMU's binary, and the logger callback.
//! Types follow `fmi3FunctionTypes.h` and `fmi3PlatformTypes.h` (tests/fixtures/fmu/include/).

use std::ffi::{c_char, c_int, c_void, CStr};
use std::path::Path;
use std::sync::Mutex;

/// `fmi3Instance`.
pub type Instance = *mut c_void;
/// `fmi3ValueReference`.
pub type ValueReference = u32;
/// `fmi3Status` (a C enum).
pub type Status = c_int;

// forcelab's status codes are FMI's (forcelab_controller.h), so the host's names serve both.
pub use crate::error::status_name;
pub use forcelab_sdk::abi::{
    FL_DISCARD as DISCARD, FL_ERROR as ERROR, FL_FATAL as FATAL, FL_OK as OK, FL_WARNING as WARNING,
};

/// `fmi3LogMessageCallback`.
type LogMessage = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);

/// `fmi3InstantiateCoSimulationTYPE`.
type InstantiateCoSimulation = unsafe extern "C" fn(
    instance_name: *const c_char,
    instantiation_token: *const c_char,
    resource_path: *const c_char,
    visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    early_return_allowed: bool,
    required_intermediate_variables: *const ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: Option<LogMessage>,
    intermediate_update: *const c_void,
) -> Instance;
/// `fmi3FreeInstanceTYPE`.
type FreeInstance = unsafe extern "C" fn(Instance);
/// `fmi3EnterInitializationModeTYPE`.
type EnterInitializationMode = unsafe extern "C" fn(Instance, bool, f64, f64, bool, f64) -> Status;
/// `fmi3ExitInitializationModeTYPE` and `fmi3TerminateTYPE`.
type InstanceCall = unsafe extern "C" fn(Instance) -> Status;
/// `fmi3SetFloat64TYPE`.
type SetFloat64 =
    unsafe extern "C" fn(Instance, *const ValueReference, usize, *const f64, usize) -> Status;
/// `fmi3GetFloat64TYPE`.
type GetFloat64 =
    unsafe extern "C" fn(Instance, *const ValueReference, usize, *mut f64, usize) -> Status;
/// `fmi3DoStepTYPE`.
type DoStep = unsafe extern "C" fn(
    Instance,
    f64,
    f64,
    bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64,
) -> Status;

/// The FMI functions of one loaded binary. Declared before the library it came from in every
/// struct that holds both, so the pointers never outlive the code.
#[derive(Clone, Copy)]
pub struct Api {
    instantiate: InstantiateCoSimulation,
    free_instance: FreeInstance,
    enter_initialization_mode: EnterInitializationMode,
    exit_initialization_mode: InstanceCall,
    terminate: InstanceCall,
    set_float64: SetFloat64,
    get_float64: GetFloat64,
    do_step: DoStep,
}

/// What a `fmi3DoStep` call answered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepAnswer {
    /// Its status.
    pub status: Status,
    /// `terminateSimulation`.
    pub terminate: bool,
}

/// Looks one function up. `T` must be the function's type from the FMI headers.
///
/// # Safety
/// `T` is a function pointer type matching the symbol's C declaration.
unsafe fn symbol<T: Copy>(library: &libloading::Library, name: &str) -> Result<T, String> {
    // SAFETY: caller contract on `T`; the value is copied out while `library` is alive and the
    // caller keeps the library loaded as long as it uses the pointer.
    unsafe { library.get::<T>(name.as_bytes()) }
        .map(|s| *s)
        .map_err(|_| format!("its binary does not export `{name}`"))
}

impl Api {
    /// Loads the binary at `path` and finds every function forcelab calls.
    pub fn load(path: &Path) -> Result<(Self, libloading::Library), String> {
        // SAFETY: loading a library runs its initialisers; an FMU named by the user's scene is
        // trusted code, like a controller plugin.
        let library = unsafe { libloading::Library::new(path) }
            .map_err(|e| format!("cannot load its binary {}: {e}", path.display()))?;
        // SAFETY: each type is the one `fmi3FunctionTypes.h` declares for the name.
        let api = unsafe {
            Self {
                instantiate: symbol(&library, "fmi3InstantiateCoSimulation")?,
                free_instance: symbol(&library, "fmi3FreeInstance")?,
                enter_initialization_mode: symbol(&library, "fmi3EnterInitializationMode")?,
                exit_initialization_mode: symbol(&library, "fmi3ExitInitializationMode")?,
                terminate: symbol(&library, "fmi3Terminate")?,
                set_float64: symbol(&library, "fmi3SetFloat64")?,
                get_float64: symbol(&library, "fmi3GetFloat64")?,
                do_step: symbol(&library, "fmi3DoStep")?,
            }
        };
        Ok((api, library))
    }

    /// `fmi3InstantiateCoSimulation` without event mode, early return or intermediate
    /// updates; the logger writes into `sink`. Null when the FMU refuses.
    ///
    /// # Safety
    /// The library this came from is still loaded (as for every method), and `sink` stays
    /// where it is until the instance is freed.
    pub unsafe fn instantiate(
        &self,
        name: &CStr,
        token: &CStr,
        resource_path: Option<&CStr>,
        logging_on: bool,
        sink: &LogSink,
    ) -> Instance {
        let environment = std::ptr::from_ref(sink).cast_mut().cast::<c_void>();
        // SAFETY: caller contract; the strings are NUL-terminated and live for the call (the
        // FMU copies what it keeps); `log_message` only reads `sink` through a shared reference.
        unsafe {
            (self.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                resource_path.map_or(std::ptr::null(), CStr::as_ptr),
                false,
                logging_on,
                false,
                false,
                std::ptr::null(),
                0,
                environment,
                Some(log_message),
                std::ptr::null(),
            )
        }
    }

    /// `fmi3EnterInitializationMode` with no tolerance, start 0 s and the given stop time.
    ///
    /// # Safety
    /// The library is still loaded; `instance` came from [`Api::instantiate`] and was not
    /// freed.
    pub unsafe fn enter_initialization_mode(&self, instance: Instance, stop_time_s: f64) -> Status {
        // SAFETY: caller contract.
        unsafe { (self.enter_initialization_mode)(instance, false, 0.0, 0.0, true, stop_time_s) }
    }

    /// `fmi3ExitInitializationMode`.
    ///
    /// # Safety
    /// As [`Api::enter_initialization_mode`].
    pub unsafe fn exit_initialization_mode(&self, instance: Instance) -> Status {
        // SAFETY: caller contract.
        unsafe { (self.exit_initialization_mode)(instance) }
    }

    /// `fmi3SetFloat64` of scalars: one value per reference.
    ///
    /// # Safety
    /// As [`Api::enter_initialization_mode`].
    pub unsafe fn set_float64(
        &self,
        instance: Instance,
        vrs: &[ValueReference],
        values: &[f64],
    ) -> Status {
        let n = vrs.len().min(values.len());
        // SAFETY: caller contract; both arrays hold at least `n` elements for the call.
        unsafe { (self.set_float64)(instance, vrs.as_ptr(), n, values.as_ptr(), n) }
    }

    /// `fmi3GetFloat64` of scalars into `values`.
    ///
    /// # Safety
    /// As [`Api::enter_initialization_mode`].
    pub unsafe fn get_float64(
        &self,
        instance: Instance,
        vrs: &[ValueReference],
        values: &mut [f64],
    ) -> Status {
        let n = vrs.len().min(values.len());
        // SAFETY: caller contract; `values` is writable for `n` elements during the call.
        unsafe { (self.get_float64)(instance, vrs.as_ptr(), n, values.as_mut_ptr(), n) }
    }

    /// `fmi3DoStep` from `time_s` over `step_s`.
    ///
    /// # Safety
    /// As [`Api::enter_initialization_mode`].
    pub unsafe fn do_step(&self, instance: Instance, time_s: f64, step_s: f64) -> StepAnswer {
        let (mut event, mut terminate, mut early) = (false, false, false);
        let mut last_time_s = time_s;
        // SAFETY: caller contract; the out-pointers point at locals live for the call.
        let status = unsafe {
            (self.do_step)(
                instance,
                time_s,
                step_s,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last_time_s,
            )
        };
        StepAnswer { status, terminate }
    }

    /// `fmi3Terminate`.
    ///
    /// # Safety
    /// As [`Api::enter_initialization_mode`].
    pub unsafe fn terminate(&self, instance: Instance) -> Status {
        // SAFETY: caller contract.
        unsafe { (self.terminate)(instance) }
    }

    /// `fmi3FreeInstance`.
    ///
    /// # Safety
    /// As [`Api::enter_initialization_mode`]; the instance is not used afterwards.
    pub unsafe fn free_instance(&self, instance: Instance) {
        // SAFETY: caller contract.
        unsafe { (self.free_instance)(instance) }
    }
}

/// Most messages kept between two takes (the FMU's later ones are counted, not kept).
const MAX_MESSAGES: usize = 16;
/// Longest message kept, bytes.
const MAX_MESSAGE_BYTES: usize = 1000;

/// Where the logger callback puts the FMU's messages until the host takes them.
#[derive(Debug, Default)]
pub struct LogSink {
    messages: Mutex<(Vec<String>, usize)>,
}

impl LogSink {
    fn push(&self, status: Status, category: String, message: String) {
        let Ok(mut guard) = self.messages.lock() else {
            return;
        };
        let (kept, dropped) = &mut *guard;
        if kept.len() >= MAX_MESSAGES {
            *dropped += 1;
            return;
        }
        let mut text = format!(
            "[{}{}] {message}",
            status_name(status),
            if category.is_empty() {
                String::new()
            } else {
                format!(", {category}")
            }
        );
        if text.len() > MAX_MESSAGE_BYTES {
            let mut end = MAX_MESSAGE_BYTES;
            while !text.is_char_boundary(end) {
                end -= 1;
            }
            text.truncate(end);
            text.push('…');
        }
        kept.push(text);
    }

    /// Forgets the messages logged so far.
    pub fn clear(&self) {
        if let Ok(mut guard) = self.messages.lock() {
            guard.0.clear();
            guard.1 = 0;
        }
    }

    /// The messages logged since the last take, joined with `; ` (empty if none).
    pub fn take(&self) -> String {
        let Ok(mut guard) = self.messages.lock() else {
            return String::new();
        };
        let (kept, dropped) = &mut *guard;
        let mut text = kept.join("; ");
        if *dropped > 0 {
            text.push_str(&format!("; and {dropped} more message(s)"));
        }
        kept.clear();
        *dropped = 0;
        text
    }
}

/// NUL-terminated FMU string, lossy; empty for null.
///
/// # Safety
/// A non-null `p` is NUL-terminated and valid for the call.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: caller contract.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The `fmi3LogMessageCallback` handed to every instance: the environment is its [`LogSink`].
unsafe extern "C" fn log_message(
    environment: *mut c_void,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // No panic may cross into the FMU's C code.
    let _ = std::panic::catch_unwind(|| {
        if environment.is_null() {
            return;
        }
        // SAFETY: the environment is the instance's boxed LogSink (see `Api::instantiate`),
        // alive while the instance is; the strings are the FMU's NUL-terminated arguments.
        let (sink, category, message) = unsafe {
            (
                &*environment.cast_const().cast::<LogSink>(),
                text(category),
                text(message),
            )
        };
        sink.push(status, category, message);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_logger_collects_bounded_messages() {
        let sink = LogSink::default();
        let env = std::ptr::from_ref(&sink).cast_mut().cast::<c_void>();
        let category = c"logStatusError";
        let message = c"division by zero";
        // SAFETY: the environment is a live LogSink, the strings are NUL-terminated.
        unsafe { log_message(env, ERROR, category.as_ptr(), message.as_ptr()) };
        assert_eq!(sink.take(), "[Error, logStatusError] division by zero");
        assert_eq!(sink.take(), "");
        for _ in 0..MAX_MESSAGES + 3 {
            // SAFETY: as above; a null category is allowed.
            unsafe { log_message(env, WARNING, std::ptr::null(), message.as_ptr()) };
        }
        let text = sink.take();
        assert_eq!(
            text.matches("[Warning] division by zero").count(),
            MAX_MESSAGES
        );
        assert!(text.ends_with("; and 3 more message(s)"), "{text}");
        // SAFETY: as above.
        unsafe { log_message(env, OK, category.as_ptr(), message.as_ptr()) };
        sink.clear();
        assert_eq!(sink.take(), "");
    }
}
