//! What a controller knows about the robot.

/// What the commands of a controller mean (the scene's `controller.command`: `"torque"` or
/// `"rate"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CommandKind {
    /// Joint torques, N·m (revolute) or N (prismatic).
    JointTorque,
    /// Joint rates to a rate servo, rad/s or m/s.
    JointRate,
}

/// The robot as the controller may know it: its actuated joints in command order, their limits
/// and the links of the nominal model.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotInfo {
    /// Names of the actuated joints, in command order.
    pub joint_names: Vec<String>,
    /// Lower joint limits, rad or m (−∞ where unlimited).
    pub q_min: Vec<f64>,
    /// Upper joint limits, rad or m (+∞ where unlimited).
    pub q_max: Vec<f64>,
    /// Effort limits, N·m or N.
    pub effort_max: Vec<f64>,
    /// Velocity limits, rad/s or m/s.
    pub velocity_max: Vec<f64>,
    /// Links of the nominal model, indexed as in the model services.
    pub link_names: Vec<String>,
    /// Index of the tool frame (e.g. "tcp") in `link_names`, if any.
    pub tool_link: Option<usize>,
    /// Index of the F/T sensor frame in `link_names`, if any.
    pub sensor_link: Option<usize>,
    /// The URDF the nominal model was loaded from.
    pub urdf_path: String,
    /// What the commands mean.
    pub command_kind: CommandKind,
}

impl RobotInfo {
    /// Number of actuated joints (= length of `q` and of the commands).
    pub fn n_joints(&self) -> usize {
        self.joint_names.len()
    }

    /// A robot with these joints, unlimited, no links, joint-torque commands: for unit tests.
    pub fn with_joints(joint_names: &[&str]) -> Self {
        let n = joint_names.len();
        Self {
            joint_names: joint_names.iter().map(|s| (*s).to_owned()).collect(),
            q_min: vec![f64::NEG_INFINITY; n],
            q_max: vec![f64::INFINITY; n],
            effort_max: vec![f64::INFINITY; n],
            velocity_max: vec![f64::INFINITY; n],
            link_names: Vec::new(),
            tool_link: None,
            sensor_link: None,
            urdf_path: String::new(),
            command_kind: CommandKind::JointTorque,
        }
    }
}
