//! torque_playback: applies a joint-command table read once at create: joint torques, or,
//! in a scene with `command = "rate"`, joint rates for the rate servo (the table's values are
//! the commands as the scene's actuators take them).
//!
//! Parameters: `table_path` (CSV, resolved by the host relative to the scene file) and
//! `interpolation` (`"linear"`, the default, or `"zoh"`). The CSV has a header
//! `time_s,<joint>,<joint>,...` (columns matched to the robot's joints by name, every joint
//! needed, no extra columns) and rows of numbers in strictly increasing time. Before the first
//! row the first row applies, after the last the last holds. Log channel: `table_row` (index of
//! the row in use).

#![forbid(unsafe_code)]

mod table;

use forcelab_sdk::{
    export_controller, Channel, Controller, ControllerError, CreateContext, ParamSpec, StepInput,
    StepOutput, StepStatus,
};

/// The parameters `torque_playback` accepts (ABI 1.2 declarations).
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::optional_text(
        c"table_path",
        c"CSV of joint commands: time_s, then one column per joint (relative to the scene)",
    )
    .required(),
    ParamSpec::text(
        c"interpolation",
        c"linear",
        c"linear, or zoh (each row held until the next)",
    ),
];

pub use table::{Interpolation, Table};

/// The torque playback controller.
pub struct TorquePlayback {
    table: Table,
    mode: Interpolation,
    /// Row search start, kept between steps.
    cursor: usize,
}

/// Reads the table at `path`: a regular file (a FIFO, device or directory is refused before
/// reading) of at most [`forcelab_files::Cap::TABLE`] (64 MiB).
fn read_table(path: &str, joints: &[String]) -> Result<Table, ControllerError> {
    let text = forcelab_files::read_text(std::path::Path::new(path), forcelab_files::Cap::TABLE)
        .map_err(|e| ControllerError::new(format!("cannot read torque table `{path}`: {e}")))?;
    Table::parse(&text, path, joints)
}

impl Controller for TorquePlayback {
    const PARAMS: Option<&'static [ParamSpec]> = Some(PARAMS);

    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        let path = ctx.params().get_text("table_path")?;
        let mode = Interpolation::parse(&ctx.params().get_text("interpolation")?)?;
        ctx.params().finish()?;
        Ok(Self {
            table: read_table(&path, &ctx.robot().joint_names)?,
            mode,
            cursor: 0,
        })
    }

    fn channels(&self) -> Vec<Channel> {
        vec![Channel::new("table_row", "")]
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        let row = self.table.sample(
            self.mode,
            &mut self.cursor,
            input.time_s(),
            output.commands(),
        );
        output.channels()[0] = row as f64;
        Ok(StepStatus::Ok)
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        self.cursor = 0;
        Ok(())
    }
}

export_controller!(TorquePlayback);

#[cfg(test)]
mod tests {
    use forcelab_sdk::{ParamValue, Params, RobotInfo};

    use super::*;

    fn create(path: &str, mode: Option<&str>) -> Result<TorquePlayback, ControllerError> {
        let robot = RobotInfo::with_joints(&["j1", "j2"]);
        let mut values = vec![("table_path".to_owned(), ParamValue::Text(path.into()))];
        if let Some(m) = mode {
            values.push(("interpolation".to_owned(), ParamValue::Text(m.into())));
        }
        let mut params = Params::new("torque_playback", values).with_specs(PARAMS);
        TorquePlayback::create(&mut CreateContext::new(0.1, 0, &robot, &mut params, &[]))
    }

    fn temp_csv(name: &str, text: &str) -> String {
        let path = std::env::temp_dir().join(format!("{name}-{}.csv", std::process::id()));
        std::fs::write(&path, text).unwrap();
        path.to_string_lossy().into_owned()
    }

    #[test]
    fn plays_a_table_from_a_file() {
        let path = temp_csv("forcelab-tp", "time_s,j2,j1\n0.1,2,1\n0.3,4,3\n");
        let mut tp = create(&path, Some("zoh")).unwrap();
        let (mut tau, mut row) = ([0.0; 2], [0.0]);
        for (tick, expected_tau, expected_row) in [(0, [1.0, 2.0], 0.0), (3, [3.0, 4.0], 1.0)] {
            let input = StepInput::new(tick, tick as f64 * 0.1, &[0.0; 2], None, &[]);
            let status = tp.step(&input, &mut StepOutput::new(&mut tau, &mut row));
            assert_eq!(status, Ok(StepStatus::Ok));
            assert_eq!((tau, row[0]), (expected_tau, expected_row));
        }
        std::fs::remove_file(&path).unwrap();
    }

    #[test]
    fn reports_missing_files_and_bad_modes() {
        let err = create("/nonexistent/t.csv", None)
            .err()
            .unwrap()
            .to_string();
        assert!(
            err.starts_with("cannot read torque table `/nonexistent/t.csv`"),
            "{err}"
        );
        #[cfg(unix)]
        {
            let err = create("/dev/zero", None).err().unwrap().to_string();
            assert_eq!(
                err,
                "cannot read torque table `/dev/zero`: it is a character device, not a regular file"
            );
        }
        let err = create("x.csv", Some("cubic")).err().unwrap().to_string();
        assert!(err.contains("expected \"linear\" or \"zoh\""), "{err}");
        let mut params = Params::new("torque_playback", []).with_specs(PARAMS);
        let robot = RobotInfo::with_joints(&["j1"]);
        let err = TorquePlayback::create(&mut CreateContext::new(0.1, 0, &robot, &mut params, &[]))
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("`table_path` is required"), "{err}");
    }
}
