//! Reading the host's structs into owned SDK types: the pointer side of the glue.
//!
//! Every function here is `unsafe`: the caller promises that the pointers come from the host
//! under the ABI contract (valid, of the stated length, for the duration of the call). Null and
//! misaligned pointers and too-small `struct_size` values are still reported as errors.

use std::ffi::{c_char, CStr};
use std::mem::size_of;

use crate::abi::{
    FlCreateArgs, FlModel, FlParam, FlRobot, FL_COMMAND_JOINT_RATE, FL_COMMAND_JOINT_TORQUE,
    FL_PARAM_BOOL, FL_PARAM_NUMBER, FL_PARAM_NUMBER_ARRAY, FL_PARAM_STRING,
};
use crate::{CommandKind, ControllerError, Model, ParamValue, Params, RobotInfo};

/// The owned contents of `fl_create_args`, as [`CreateContext`](crate::CreateContext) borrows
/// them.
pub(crate) struct HostArgs {
    pub(crate) robot: RobotInfo,
    pub(crate) params: Params,
    pub(crate) reference_names: Vec<String>,
    pub(crate) model: Option<Model>,
}

fn error(text: String) -> ControllerError {
    ControllerError::new(text)
}

fn check_ptr<T>(ptr: *const T, len: usize, what: &str) -> Result<(), ControllerError> {
    if ptr.is_null() || !ptr.is_aligned() {
        Err(error(format!(
            "{what}: null or misaligned pointer for {len} entries"
        )))
    } else {
        Ok(())
    }
}

/// A host struct that starts with `struct_size`, after checking it covers ABI 1.0.
///
/// # Safety
/// A non-null `ptr` points to a host struct of type `T` (whose first field is the `u32`
/// `struct_size`) that stays valid and unmodified for `'a`.
pub(crate) unsafe fn sized_ref<'a, T>(ptr: *const T, what: &str) -> Result<&'a T, ControllerError> {
    check_ptr(ptr, 1, what)?;
    // SAFETY: non-null and aligned; the caller promises a struct whose first field is a u32.
    let size = unsafe { ptr.cast::<u32>().read() };
    if (size as usize) < size_of::<T>() {
        return Err(error(format!(
            "{what}: struct_size {size} is smaller than {} (ABI 1.0)",
            size_of::<T>()
        )));
    }
    // SAFETY: the host says the struct holds at least size_of::<T>() bytes; valid for 'a.
    Ok(unsafe { &*ptr })
}

/// A host struct like [`sized_ref`], for writing.
///
/// # Safety
/// As [`sized_ref`], and nothing else accesses the struct during `'a`.
pub(crate) unsafe fn sized_mut<'a, T>(
    ptr: *mut T,
    what: &str,
) -> Result<&'a mut T, ControllerError> {
    // SAFETY: the caller's promise, forwarded.
    unsafe { sized_ref(ptr.cast_const(), what)? };
    // SAFETY: checked non-null, aligned and large enough above; exclusive for 'a by contract.
    Ok(unsafe { &mut *ptr })
}

/// `len` host values at `ptr` (no pointer needed when `len` is 0).
///
/// # Safety
/// When `len > 0`, `ptr` points to `len` initialised values valid for `'a`.
pub(crate) unsafe fn slice<'a, T>(
    ptr: *const T,
    len: usize,
    what: &str,
) -> Result<&'a [T], ControllerError> {
    if len == 0 {
        return Ok(&[]);
    }
    check_ptr(ptr, len, what)?;
    // SAFETY: non-null, aligned, and by the caller's promise `len` values valid for 'a.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// `len` host-owned output values at `ptr`.
///
/// # Safety
/// As [`slice`], and nothing else accesses the buffer during `'a`.
pub(crate) unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    len: usize,
    what: &str,
) -> Result<&'a mut [T], ControllerError> {
    if len == 0 {
        return Ok(&mut []);
    }
    check_ptr(ptr.cast_const(), len, what)?;
    // SAFETY: non-null, aligned, `len` values, exclusive for 'a by the caller's promise.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// An owned copy of a NUL-terminated UTF-8 host string.
///
/// # Safety
/// A non-null `ptr` points to a NUL-terminated string valid for the call.
unsafe fn string(ptr: *const c_char, what: &str) -> Result<String, ControllerError> {
    if ptr.is_null() {
        return Err(error(format!("{what}: null string")));
    }
    // SAFETY: non-null and NUL-terminated by the caller's promise.
    let text = unsafe { CStr::from_ptr(ptr) };
    text.to_str()
        .map(str::to_owned)
        .map_err(|_| error(format!("{what}: not valid UTF-8")))
}

/// Owned copies of `n` host strings.
///
/// # Safety
/// When `n > 0`, `ptr` points to `n` pointers to NUL-terminated strings, valid for the call.
unsafe fn strings(
    ptr: *const *const c_char,
    n: usize,
    what: &str,
) -> Result<Vec<String>, ControllerError> {
    // SAFETY: the caller's promise, forwarded.
    let ptrs = unsafe { slice(ptr, n, what)? };
    ptrs.iter()
        .enumerate()
        // SAFETY: each entry is a NUL-terminated string by the caller's promise.
        .map(|(i, &p)| unsafe { string(p, &format!("{what}[{i}]")) })
        .collect()
}

fn link_index(index: i32, n_links: usize, what: &str) -> Result<Option<usize>, ControllerError> {
    match usize::try_from(index) {
        Err(_) => Ok(None),
        Ok(i) if i < n_links => Ok(Some(i)),
        Ok(i) => Err(error(format!(
            "robot: {what} {i} out of range ({n_links} links)"
        ))),
    }
}

fn command_kind(kind: u32) -> Result<CommandKind, ControllerError> {
    match kind {
        FL_COMMAND_JOINT_TORQUE => Ok(CommandKind::JointTorque),
        FL_COMMAND_JOINT_RATE => Ok(CommandKind::JointRate),
        other => Err(error(format!("robot: unknown command kind {other}"))),
    }
}

/// The robot description.
///
/// # Safety
/// `ptr` is the host's `fl_robot`, valid for the call, with arrays of the stated lengths.
unsafe fn robot(ptr: *const FlRobot) -> Result<RobotInfo, ControllerError> {
    // SAFETY: the caller's promise, forwarded.
    let r = unsafe { sized_ref(ptr, "robot")? };
    let n = r.n_joints;
    // SAFETY: each limit array has n_joints entries by the caller's promise.
    let floats = |p: *const f64, what: &str| unsafe { slice(p, n, what) }.map(<[f64]>::to_vec);
    let urdf_path = if r.urdf_path.is_null() {
        String::new()
    } else {
        // SAFETY: a non-null urdf_path is NUL-terminated by the caller's promise.
        unsafe { string(r.urdf_path, "robot.urdf_path")? }
    };
    Ok(RobotInfo {
        // SAFETY: joint_names has n_joints strings by the caller's promise.
        joint_names: unsafe { strings(r.joint_names, n, "robot.joint_names")? },
        q_min: floats(r.q_min, "robot.q_min")?,
        q_max: floats(r.q_max, "robot.q_max")?,
        effort_max: floats(r.effort_max, "robot.effort_max")?,
        velocity_max: floats(r.velocity_max, "robot.velocity_max")?,
        // SAFETY: link_names has n_links strings by the caller's promise.
        link_names: unsafe { strings(r.link_names, r.n_links, "robot.link_names")? },
        tool_link: link_index(r.tool_link, r.n_links, "tool_link")?,
        sensor_link: link_index(r.sensor_link, r.n_links, "sensor_link")?,
        urdf_path,
        command_kind: command_kind(r.command_kind)?,
    })
}

/// The parameter behind the host's pointer (`set_param`, ABI 1.3).
///
/// # Safety
/// A non-null `p` is a host `fl_param` whose pointers are valid for the call.
pub(crate) unsafe fn param_ref(p: *const FlParam) -> Result<(String, ParamValue), ControllerError> {
    // SAFETY: the caller's promise; null is refused.
    let p = unsafe { p.as_ref() }.ok_or_else(|| error("set_param: null parameter".to_string()))?;
    // SAFETY: the caller's promise, forwarded.
    unsafe { param(p) }
}

/// One parameter.
///
/// # Safety
/// `p` is a host `fl_param` whose pointers are valid for the call.
unsafe fn param(p: &FlParam) -> Result<(String, ParamValue), ControllerError> {
    // SAFETY: the name is NUL-terminated by the caller's promise.
    let name = unsafe { string(p.name, "parameter name")? };
    let what = || format!("parameter `{name}`");
    let value = match p.kind {
        FL_PARAM_NUMBER => ParamValue::Number(p.number),
        FL_PARAM_BOOL => ParamValue::Bool(p.number != 0.0),
        // SAFETY: a string parameter's text is NUL-terminated by the caller's promise.
        FL_PARAM_STRING => ParamValue::Text(unsafe { string(p.text, &what())? }),
        FL_PARAM_NUMBER_ARRAY => {
            // SAFETY: an array parameter has array_len values by the caller's promise.
            let values = unsafe { slice(p.array, p.array_len, &what())? };
            ParamValue::Numbers(values.to_vec())
        }
        other => return Err(error(format!("{}: unknown kind {other}", what()))),
    };
    Ok((name, value))
}

/// The model services, if any.
///
/// # Safety
/// A non-null `ptr` is the host's `fl_model`, its services valid until destroy.
unsafe fn model(
    ptr: *const FlModel,
    n_joints: usize,
    n_links: usize,
) -> Result<Option<Model>, ControllerError> {
    if ptr.is_null() {
        return Ok(None);
    }
    // SAFETY: the caller's promise, forwarded.
    let raw = unsafe { sized_ref(ptr, "model")? };
    // SAFETY: the host keeps the services valid until destroy (ABI contract).
    Ok(Some(unsafe { Model::from_raw(*raw, n_joints, n_links) }))
}

/// Owned copies of everything `create` receives.
///
/// # Safety
/// `args` is the host's checked `fl_create_args`, its pointers valid under the ABI contract.
pub(crate) unsafe fn create_args(
    args: &FlCreateArgs,
    controller: &str,
) -> Result<HostArgs, ControllerError> {
    // SAFETY: the caller's promise, forwarded to each part.
    unsafe {
        let robot = robot(args.robot)?;
        let raw_params = slice(args.params, args.n_params, "params")?;
        let values = raw_params
            .iter()
            .map(|p| param(p))
            .collect::<Result<Vec<_>, _>>()?;
        let reference_names = strings(args.reference_names, args.n_references, "reference_names")?;
        let model = model(args.model, robot.n_joints(), robot.link_names.len())?;
        Ok(HostArgs {
            robot,
            params: Params::new(controller, values),
            reference_names,
            model,
        })
    }
}
