//! The columns of `log.csv`: which channel sits where in a row.

use crate::host::instance::PluginChannel;
use crate::recorder::{unit_suffix, Channel};
use forcelab_model::{JointKind, RobotModel};

/// Offsets of each group of columns in a row.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// All channels, in column order.
    pub channels: Vec<Channel>,
    /// Number of joints.
    pub n: usize,
    /// First column of the measured joint positions.
    pub q: usize,
    /// First column of the commanded efforts.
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
    /// Builds the column list for a robot, its references and the plugin's channels.
    pub fn new(model: &RobotModel, references: &[String], plugin: &[PluginChannel]) -> Self {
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
        per_joint(&mut channels, "tau_cmd", ("nm", "N*m"), ("n", "N"));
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

    /// Name of the commanded-effort channel of joint `i`.
    pub fn command_name(&self, i: usize) -> &str {
        &self.channels[self.tau_cmd + i].name
    }
}
