//! Owned C representations of what `create` receives: strings, arrays and the structs that
//! point into them. Built once per run; the pointers stay valid because nothing here is
//! mutated after construction and the storage is boxed by the instance.

use crate::error::HostError;
use forcelab_sdk::abi::*;
use forcelab_sdk::{CommandKind, ParamValue, RobotInfo};
use std::collections::BTreeMap;
use std::ffi::{c_char, CString};

/// Everything `fl_create_args` points to, except the model services.
pub struct CreateStorage {
    _strings: Vec<CString>,
    _joint_names: Vec<*const c_char>,
    _link_names: Vec<*const c_char>,
    reference_names: Vec<*const c_char>,
    _limits: [Vec<f64>; 4],
    _arrays: Vec<Vec<f64>>,
    params: Vec<FlParam>,
    robot: FlRobot,
}

fn cstring(what: &'static str, value: &str) -> Result<CString, HostError> {
    CString::new(value).map_err(|_| HostError::NulInString {
        what,
        value: value.to_string(),
    })
}

fn index(i: Option<usize>) -> i32 {
    i.and_then(|v| i32::try_from(v).ok()).unwrap_or(-1)
}

impl CreateStorage {
    /// Builds the C view of the robot, the parameters and the reference names.
    pub fn new(
        robot: &RobotInfo,
        params: &BTreeMap<String, ParamValue>,
        references: &[String],
    ) -> Result<Box<Self>, HostError> {
        let mut strings = Vec::new();
        let mut ptrs = |what, names: &[String]| -> Result<Vec<*const c_char>, HostError> {
            names
                .iter()
                .map(|n| {
                    let c = cstring(what, n)?;
                    let p = c.as_ptr();
                    strings.push(c);
                    Ok(p)
                })
                .collect()
        };
        let joint_names = ptrs("joint name", &robot.joint_names)?;
        let link_names = ptrs("link name", &robot.link_names)?;
        let reference_names = ptrs("reference name", references)?;
        let urdf = cstring("URDF path", &robot.urdf_path)?;
        let urdf_ptr = urdf.as_ptr();
        strings.push(urdf);
        let (params, arrays) = build_params(params, &mut strings)?;
        let limits = [
            robot.q_min.clone(),
            robot.q_max.clone(),
            robot.effort_max.clone(),
            robot.velocity_max.clone(),
        ];
        let fl_robot = FlRobot {
            struct_size: std::mem::size_of::<FlRobot>() as u32,
            command_kind: match robot.command_kind {
                CommandKind::JointTorque => FL_COMMAND_JOINT_TORQUE,
                CommandKind::JointRate => FL_COMMAND_JOINT_RATE,
            },
            n_joints: robot.joint_names.len(),
            joint_names: joint_names.as_ptr(),
            q_min: limits[0].as_ptr(),
            q_max: limits[1].as_ptr(),
            effort_max: limits[2].as_ptr(),
            velocity_max: limits[3].as_ptr(),
            n_links: robot.link_names.len(),
            link_names: link_names.as_ptr(),
            tool_link: index(robot.tool_link),
            sensor_link: index(robot.sensor_link),
            urdf_path: urdf_ptr,
        };
        Ok(Box::new(Self {
            _strings: strings,
            _joint_names: joint_names,
            _link_names: link_names,
            reference_names,
            _limits: limits,
            _arrays: arrays,
            params,
            robot: fl_robot,
        }))
    }

    /// The robot struct.
    pub fn robot(&self) -> *const FlRobot {
        &self.robot
    }

    /// The parameters and their count.
    pub fn params(&self) -> (*const FlParam, usize) {
        (self.params.as_ptr(), self.params.len())
    }

    /// The reference names and their count.
    pub fn reference_names(&self) -> (*const *const c_char, usize) {
        (self.reference_names.as_ptr(), self.reference_names.len())
    }
}

/// One parameter in its C form, for `set_param` (ABI 1.3): the `fl_param` and what it points to.
pub struct OneParam {
    params: Vec<FlParam>,
    _strings: Vec<CString>,
    _arrays: Vec<Vec<f64>>,
}

impl OneParam {
    /// `name` = `value` as the plugin reads it.
    pub fn new(name: &str, value: &ParamValue) -> Result<Self, HostError> {
        let mut strings = Vec::new();
        let one = BTreeMap::from([(name.to_string(), value.clone())]);
        let (params, arrays) = build_params(&one, &mut strings)?;
        Ok(Self {
            params,
            _strings: strings,
            _arrays: arrays,
        })
    }

    /// The `fl_param`, valid while `self` lives.
    pub fn as_ptr(&self) -> *const FlParam {
        self.params.as_ptr()
    }
}

type BuiltParams = (Vec<FlParam>, Vec<Vec<f64>>);

fn build_params(
    params: &BTreeMap<String, ParamValue>,
    strings: &mut Vec<CString>,
) -> Result<BuiltParams, HostError> {
    let mut out = Vec::with_capacity(params.len());
    let mut arrays = Vec::new();
    for (name, value) in params {
        let key = cstring("parameter name", name)?;
        let mut p = FlParam {
            name: key.as_ptr(),
            kind: FL_PARAM_NUMBER,
            number: 0.0,
            text: std::ptr::null(),
            array: std::ptr::null(),
            array_len: 0,
        };
        strings.push(key);
        match value {
            ParamValue::Number(v) => p.number = *v,
            ParamValue::Bool(b) => {
                p.kind = FL_PARAM_BOOL;
                p.number = f64::from(u8::from(*b));
            }
            ParamValue::Text(t) => {
                let c = cstring("parameter value", t)?;
                p.kind = FL_PARAM_STRING;
                p.text = c.as_ptr();
                strings.push(c);
            }
            ParamValue::Numbers(v) => {
                p.kind = FL_PARAM_NUMBER_ARRAY;
                p.array = v.as_ptr();
                p.array_len = v.len();
                arrays.push(v.clone());
                // Point at the stored copy, whose heap buffer never moves.
                if let Some(stored) = arrays.last() {
                    p.array = stored.as_ptr();
                }
            }
        }
        out.push(p);
    }
    Ok((out, arrays))
}
