//! The columns of `log.csv`: which channel sits where in a row.

use crate::host::instance::PluginChannel;
use crate::recorder::{unit_suffix, Channel};
use forcelab_model::{JointKind, RobotModel};
use forcelab_sdk::CommandKind;

/// Offsets of each group of columns in a row.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// All channels, in column order.
    pub channels: Vec<Channel>,
    /// Number of joints.
    pub n: usize,
    /// First column of the measured joint positions.
    pub q: usize,
    /// First column of the commands: efforts (`tau_cmd_*`), or joint rates (`rate_cmd_*`) with
    /// rate commands.
    pub tau_cmd: usize,
    /// First column of the applied (saturated) efforts.
    pub tau_applied: usize,
    /// First column of the measured wrench (6 columns, then the sample age).
    pub wrench: usize,
    /// Column of the measured normal force.
    pub force_measured: usize,
    /// First column of the references.
    pub refs: usize,
    /// First column of the plugin's channels.
    pub plugin: usize,
    /// First column of the ground truth.
    pub truth: usize,
}

/// Names of the ground-truth columns after the true joint velocities.
const TRUTH_TAIL: [(&str, &str); 5] = [
    ("true_contact_force_n", "N"),
    ("true_env_deflection_m", "m"),
    ("true_in_contact", ""),
    ("true_kinetic_energy_j", "J"),
    ("true_tool_vel_m_s", "m/s"),
];

/// Name of the plugin channel holding the controller's measured Cartesian velocity along its
/// force axis, compared with `true_tool_vel_m_s` by [`crate::metrics`].
pub const MEASURED_AXIS_VELOCITY: &str = "ctl_MezXVel_m_s";

impl Layout {
    /// Builds the column list for a robot, its references, the plugin's channels and what its
    /// commands are (`tau_cmd_<joint>_nm`/`_n`, or `rate_cmd_<joint>_rad_s`/`_m_s` for rates).
    pub fn new(
        model: &RobotModel,
        references: &[String],
        plugin: &[PluginChannel],
        command: CommandKind,
    ) -> Self {
        let joints: Vec<(&str, bool)> = model
            .moving_joints()
            .map(|j| (j.name.as_str(), j.kind == JointKind::Prismatic))
            .collect();
        let n = joints.len();
        let mut channels = vec![Channel::new("time_s", "s")];
        let per_joint =
            |channels: &mut Vec<Channel>, prefix: &str, rot: (&str, &str), lin: (&str, &str)| {
                for (name, prismatic) in &joints {
                    let (suffix, unit) = if *prismatic { lin } else { rot };
                    channels.push(Channel::new(format!("{prefix}_{name}_{suffix}"), unit));
                }
            };
        let q = channels.len();
        per_joint(&mut channels, "q", ("rad", "rad"), ("m", "m"));
        let tau_cmd = channels.len();
        match command {
            CommandKind::JointTorque => {
                per_joint(&mut channels, "tau_cmd", ("nm", "N*m"), ("n", "N"));
            }
            CommandKind::JointRate => {
                per_joint(
                    &mut channels,
                    "rate_cmd",
                    ("rad_s", "rad/s"),
                    ("m_s", "m/s"),
                );
            }
        }
        let tau_applied = channels.len();
        per_joint(&mut channels, "tau_applied", ("nm", "N*m"), ("n", "N"));
        let wrench = channels.len();
        for axis in ["fx", "fy", "fz"] {
            channels.push(Channel::new(format!("ft_{axis}_n"), "N"));
        }
        for axis in ["tx", "ty", "tz"] {
            channels.push(Channel::new(format!("ft_{axis}_nm"), "N*m"));
        }
        channels.push(Channel::new("ft_sample_age_s", "s"));
        let force_measured = channels.len();
        channels.push(Channel::new("force_measured_n", "N"));
        let refs = channels.len();
        channels.extend(
            references
                .iter()
                .map(|r| Channel::new(format!("ref_{r}"), "")),
        );
        let plugin_start = channels.len();
        channels.extend(plugin.iter().map(|c| {
            Channel::new(
                format!("ctl_{}{}", c.name, unit_suffix(&c.unit)),
                c.unit.clone(),
            )
        }));
        let truth = channels.len();
        per_joint(&mut channels, "true_qd", ("rad_s", "rad/s"), ("m_s", "m/s"));
        channels.extend(TRUTH_TAIL.iter().map(|(n, u)| Channel::new(*n, *u)));
        Self {
            channels,
            n,
            q,
            tau_cmd,
            tau_applied,
            wrench,
            force_measured,
            refs,
            plugin: plugin_start,
            truth,
        }
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.channels.len()
    }

    /// Column of the plugin channel called `name` (full column name), if the plugin has it.
    pub fn plugin_column(&self, name: &str) -> Option<usize> {
        (self.plugin..self.truth).find(|&i| self.channels[i].name == name)
    }

    /// Name of the command channel of joint `i`.
    pub fn command_name(&self, i: usize) -> &str {
        &self.channels[self.tau_cmd + i].name
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcelab_model::{parse_urdf, LoadOptions};
    use std::path::Path;

    /// A base with one revolute and one prismatic joint.
    const URDF: &str = r#"<robot name="two">
  <link name="base"/>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="slider"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="arm"/><child link="slider"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>"#;

    fn layout(command: CommandKind) -> Layout {
        let model = parse_urdf(URDF, Path::new("two.urdf"), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{e}"))
            .model;
        Layout::new(&model, &[], &[], command)
    }

    fn command_columns(l: &Layout) -> Vec<(&str, &str)> {
        l.channels[l.tau_cmd..l.tau_cmd + l.n]
            .iter()
            .map(|c| (c.name.as_str(), c.unit.as_str()))
            .collect()
    }

    #[test]
    fn command_columns_follow_the_command_kind() {
        let torque = layout(CommandKind::JointTorque);
        assert_eq!(
            command_columns(&torque),
            [("tau_cmd_hinge_nm", "N*m"), ("tau_cmd_slide_n", "N")]
        );
        let rate = layout(CommandKind::JointRate);
        assert_eq!(
            command_columns(&rate),
            [
                ("rate_cmd_hinge_rad_s", "rad/s"),
                ("rate_cmd_slide_m_s", "m/s")
            ]
        );
        assert_eq!(rate.command_name(1), "rate_cmd_slide_m_s");
        // The applied efforts stay efforts: the servo's torques.
        assert_eq!(rate.channels[rate.tau_applied].name, "tau_applied_hinge_nm");
        assert_eq!(rate.width(), torque.width());
    }
}
