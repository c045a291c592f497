//! The columns of `log.csv`: named groups of columns ([`Columns`]), and the [`Row`] they are
//! written into, one group at a time.

use forcelab_model::{JointKind, RobotModel};
use forcelab_sdk::{Channel, CommandKind};
use forcelab_units::unit_suffix;

/// One column of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column(usize);

/// A run of consecutive columns of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Group {
    /// First column.
    pub start: usize,
    /// Number of columns.
    pub len: usize,
}

impl Group {
    /// The `i`-th column of the group, if it has one.
    pub fn column(self, i: usize) -> Option<Column> {
        (i < self.len).then_some(Column(self.start + i))
    }

    fn range(self) -> std::ops::Range<usize> {
        self.start..self.start + self.len
    }
}

/// The ground-truth columns, after everything the controller saw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TruthColumns {
    /// True joint velocities (`true_qd_<joint>_rad_s`, `_m_s`).
    pub qd: Group,
    /// `true_contact_force_n`.
    pub contact_force_n: Column,
    /// `true_env_deflection_m`.
    pub env_deflection_m: Column,
    /// `true_in_contact` (0/1).
    pub in_contact: Column,
    /// `true_kinetic_energy_j`.
    pub kinetic_energy_j: Column,
    /// `true_tool_vel_m_s`.
    pub tool_velocity_m_s: Column,
    /// True positions of the `<mimic>` followers (`true_q_<follower>_rad`, `_m`; none
    /// without followers), in [`RobotModel::mimic_followers`] order.
    pub mimic_q: Group,
    /// Per scene object, `true_contact_force_<object>_n` and `true_in_contact_<object>`.
    pub object_contacts: Group,
    /// Per scene object that moves, its pose: `true_pose_<object>_x_m`, `_y_m`, `_z_m`,
    /// `_roll_rad`, `_pitch_rad`, `_yaw_rad` (world frame; roll-pitch-yaw as URDF's).
    pub object_poses: Group,
}

/// A scene object as `log.csv` logs it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoggedObject {
    /// Its name.
    pub name: String,
    /// Whether it moves (its pose is logged).
    pub moves: bool,
}

/// The pose columns' suffixes and units, in [`TruthColumns::object_poses`] order.
pub const POSE_COLUMNS: [(&str, &str); 6] = [
    ("x_m", "m"),
    ("y_m", "m"),
    ("z_m", "m"),
    ("roll_rad", "rad"),
    ("pitch_rad", "rad"),
    ("yaw_rad", "rad"),
];

/// Where each group of columns sits in a row, in column order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Columns {
    /// `time_s`.
    pub time_s: Column,
    /// Measured joint positions (`q_<joint>_rad`, `_m`).
    pub q: Group,
    /// The commands: efforts (`tau_cmd_*`), or joint rates (`rate_cmd_*`) with rate commands.
    pub command: Group,
    /// The applied (saturated) efforts (`tau_applied_*`).
    pub applied: Group,
    /// The measured wrench (`ft_fx_n` … `ft_tz_nm`).
    pub wrench: Group,
    /// `ft_sample_age_s`.
    pub wrench_age_s: Column,
    /// `force_measured_n`.
    pub force_measured_n: Column,
    /// The references (`ref_<name>`), in the scene's order.
    pub references: Group,
    /// The plugin's channels (`ctl_<name>_<unit>`), in declaration order.
    pub plugin: Group,
    /// The ground truth.
    pub truth: TruthColumns,
}

/// The channels of `log.csv` and where each group sits.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// All channels, in column order.
    pub channels: Vec<Channel>,
    /// Number of joints.
    pub n: usize,
    /// The groups of columns.
    pub columns: Columns,
}

/// Appends channels and hands back where they went.
struct Builder {
    channels: Vec<Channel>,
}

impl Builder {
    fn column(&mut self, name: &str, unit: &str) -> Column {
        self.channels.push(Channel::new(name, unit));
        Column(self.channels.len() - 1)
    }

    fn group(&mut self, channels: impl IntoIterator<Item = Channel>) -> Group {
        let start = self.channels.len();
        self.channels.extend(channels);
        Group {
            start,
            len: self.channels.len() - start,
        }
    }
}

impl Layout {
    /// Builds the column list for a robot, its references, the plugin's channels, what its
    /// commands are (`tau_cmd_<joint>_nm`/`_n`, or `rate_cmd_<joint>_rad_s`/`_m_s` for rates)
    /// and the scene's objects.
    pub fn new(
        model: &RobotModel,
        references: &[String],
        plugin: &[Channel],
        command: CommandKind,
        objects: &[LoggedObject],
    ) -> Self {
        let joints: Vec<(&str, bool)> = model
            .moving_joints()
            .map(|j| (j.name.as_str(), j.kind == JointKind::Prismatic))
            .collect();
        let per_joint = |prefix: &str, rot: (&str, &str), lin: (&str, &str)| {
            joints
                .iter()
                .map(|(name, prismatic)| {
                    let (suffix, unit) = if *prismatic { lin } else { rot };
                    Channel::new(format!("{prefix}_{name}_{suffix}"), unit)
                })
                .collect::<Vec<_>>()
        };
        let mut b = Builder {
            channels: Vec::new(),
        };
        let time_s = b.column("time_s", "s");
        let q = b.group(per_joint("q", ("rad", "rad"), ("m", "m")));
        let command = b.group(match command {
            CommandKind::JointTorque => per_joint("tau_cmd", ("nm", "N*m"), ("n", "N")),
            CommandKind::JointRate => per_joint("rate_cmd", ("rad_s", "rad/s"), ("m_s", "m/s")),
        });
        let applied = b.group(per_joint("tau_applied", ("nm", "N*m"), ("n", "N")));
        let forces = ["fx", "fy", "fz"].map(|a| Channel::new(format!("ft_{a}_n"), "N"));
        let torques = ["tx", "ty", "tz"].map(|a| Channel::new(format!("ft_{a}_nm"), "N*m"));
        let wrench = b.group(forces.into_iter().chain(torques));
        let wrench_age_s = b.column("ft_sample_age_s", "s");
        let force_measured_n = b.column("force_measured_n", "N");
        let references = b.group(
            references
                .iter()
                .map(|r| Channel::new(format!("ref_{r}"), "")),
        );
        let plugin = b.group(plugin.iter().map(|c| {
            Channel::new(
                format!("ctl_{}{}", c.name, unit_suffix(&c.unit)),
                c.unit.clone(),
            )
        }));
        let truth = TruthColumns {
            qd: b.group(per_joint("true_qd", ("rad_s", "rad/s"), ("m_s", "m/s"))),
            contact_force_n: b.column("true_contact_force_n", "N"),
            env_deflection_m: b.column("true_env_deflection_m", "m"),
            in_contact: b.column("true_in_contact", ""),
            kinetic_energy_j: b.column("true_kinetic_energy_j", "J"),
            tool_velocity_m_s: b.column("true_tool_vel_m_s", "m/s"),
            mimic_q: b.group(model.mimic_followers().map(|j| match j.kind {
                JointKind::Prismatic => Channel::new(format!("true_q_{}_m", j.name), "m"),
                _ => Channel::new(format!("true_q_{}_rad", j.name), "rad"),
            })),
            object_contacts: b.group(objects.iter().flat_map(|o| {
                [
                    Channel::new(format!("true_contact_force_{}_n", o.name), "N"),
                    Channel::new(format!("true_in_contact_{}", o.name), ""),
                ]
            })),
            object_poses: b.group(objects.iter().filter(|o| o.moves).flat_map(|o| {
                POSE_COLUMNS.map(|(suffix, unit)| {
                    Channel::new(format!("true_pose_{}_{suffix}", o.name), unit)
                })
            })),
        };
        Self {
            channels: b.channels,
            n: joints.len(),
            columns: Columns {
                time_s,
                q,
                command,
                applied,
                wrench,
                wrench_age_s,
                force_measured_n,
                references,
                plugin,
                truth,
            },
        }
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.channels.len()
    }

    /// The channels of `group`.
    pub fn group_channels(&self, group: Group) -> &[Channel] {
        self.channels.get(group.range()).unwrap_or(&[])
    }

    #[cfg(test)]
    /// Column of the plugin channel called `name` (full column name), if the plugin has it.
    pub fn plugin_column(&self, name: &str) -> Option<Column> {
        let g = self.columns.plugin;
        let i = self.group_channels(g).iter().position(|c| c.name == name)?;
        g.column(i)
    }

    /// Column of the reference channel `name` (`ref_<name>`), if the scene has it.
    pub fn reference(&self, name: &str) -> Option<Column> {
        let g = self.columns.references;
        let i = self
            .group_channels(g)
            .iter()
            .position(|c| c.name.strip_prefix("ref_") == Some(name))?;
        g.column(i)
    }

    /// The column called `name`, if the log has it.
    pub fn column_named(&self, name: &str) -> Option<Column> {
        self.channels
            .iter()
            .position(|c| c.name == name)
            .map(Column)
    }

    /// Name of the command channel of joint `i` (empty for a joint the robot lacks).
    pub fn command_name(&self, i: usize) -> &str {
        self.group_channels(self.columns.command)
            .get(i)
            .map_or("", |c| c.name.as_str())
    }
}

/// One row of `log.csv` being filled, a group of columns at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    values: Vec<f64>,
}

impl Row {
    /// A row of `layout`'s width, all zeros.
    pub fn new(layout: &Layout) -> Self {
        Self {
            values: vec![0.0; layout.width()],
        }
    }

    /// Sets one column.
    pub fn set(&mut self, column: Column, value: f64) {
        if let Some(v) = self.values.get_mut(column.0) {
            *v = value;
        }
    }

    /// Sets the columns of `group` from `values` (one per column).
    pub fn set_group(&mut self, group: Group, values: &[f64]) {
        debug_assert_eq!(group.len, values.len());
        if let Some(slots) = self.values.get_mut(group.range()) {
            for (slot, v) in slots.iter_mut().zip(values) {
                *slot = *v;
            }
        }
    }

    /// The value of one column.
    pub fn get(&self, column: Column) -> f64 {
        self.values.get(column.0).copied().unwrap_or(f64::NAN)
    }

    /// The values of `group`.
    pub fn group(&self, group: Group) -> &[f64] {
        self.values.get(group.range()).unwrap_or(&[])
    }

    /// All values, in column order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    //! A small layout for the tests of the parts that read rows.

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

    /// The layout of the two-joint robot with `references` and the plugin channels `plugin`.
    pub(crate) fn two_joint_layout(
        references: &[String],
        plugin: &[Channel],
        command: CommandKind,
    ) -> Layout {
        let model = parse_urdf(URDF, Path::new("two.urdf"), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{e}"))
            .model;
        Layout::new(&model, references, plugin, command, &[])
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::two_joint_layout;
    use super::*;

    fn layout(command: CommandKind) -> Layout {
        two_joint_layout(&[], &[], command)
    }

    fn command_columns(l: &Layout) -> Vec<(&str, &str)> {
        l.group_channels(l.columns.command)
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
        assert_eq!(
            rate.group_channels(rate.columns.applied)[0].name,
            "tau_applied_hinge_nm"
        );
        assert_eq!(rate.width(), torque.width());
    }

    #[test]
    fn groups_are_named_and_rows_are_written_by_group() {
        let plugin = [Channel::new("MezXVel", "m/s")];
        let l = two_joint_layout(&["force_n".into()], &plugin, CommandKind::JointTorque);
        let names: Vec<&str> = l.channels.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "time_s",
                "q_hinge_rad",
                "q_slide_m",
                "tau_cmd_hinge_nm",
                "tau_cmd_slide_n",
                "tau_applied_hinge_nm",
                "tau_applied_slide_n",
                "ft_fx_n",
                "ft_fy_n",
                "ft_fz_n",
                "ft_tx_nm",
                "ft_ty_nm",
                "ft_tz_nm",
                "ft_sample_age_s",
                "force_measured_n",
                "ref_force_n",
                "ctl_MezXVel_m_s",
                "true_qd_hinge_rad_s",
                "true_qd_slide_m_s",
                "true_contact_force_n",
                "true_env_deflection_m",
                "true_in_contact",
                "true_kinetic_energy_j",
                "true_tool_vel_m_s",
            ]
        );
        let reference = l.reference("force_n").expect("reference");
        let velocity = l.plugin_column("ctl_MezXVel_m_s").expect("channel");
        assert_eq!(l.reference("force"), None);
        assert_eq!(l.plugin_column("MezXVel"), None);
        let mut row = Row::new(&l);
        row.set_group(l.columns.truth.qd, &[1.0, 2.0]);
        row.set(l.columns.truth.tool_velocity_m_s, 3.0);
        row.set(reference, 4.0);
        assert_eq!(row.group(l.columns.truth.qd), [1.0, 2.0]);
        assert_eq!(row.get(velocity), 0.0);
        assert_eq!(row.values()[15], 4.0);
        assert_eq!(row.values()[17..19], [1.0, 2.0]);
        assert_eq!(row.values()[23], 3.0);
        assert_eq!(l.columns.plugin.column(1), None);
    }
}
