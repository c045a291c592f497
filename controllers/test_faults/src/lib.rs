//! test_faults: a fault-injection controller plugin. It exists for forcelab's end-to-end tests
//! (`tests/tests/bad_input.rs`) and is not a controller anyone should run a robot with.
//!
//! Until tick `at_tick` it commands the gravity torques g(q) from the host's model services (so
//! the robot holds still where the model is right), or zero torques without model services. From
//! tick `at_tick` on it misbehaves according to `mode`:
//!
//! | `mode` | at and after `at_tick` |
//! | --- | --- |
//! | `"ok"` (default) | nothing: keeps commanding g(q) |
//! | `"panic"` | panics in `step` (the SDK glue turns it into `FL_ERROR`) |
//! | `"nan"` | commands NaN on joint `joint` |
//! | `"error"` | returns `FL_ERROR` with a message |
//! | `"fatal"` | returns `FL_FATAL` with a message |
//! | `"warn"` | returns `FL_WARNING` with a message (the run goes on) |
//! | `"discard"` | writes `1e3` into every command, then returns `FL_DISCARD` (the host must hold the previous commands) |
//! | `"blowup"` | commands `blowup_nm` (default 1e12) on joint `joint` |
//!
//! Parameters: `mode` (string), `at_tick` (whole number ≥ 0, default 10), `joint` (index of the
//! joint in command order, default 0), `blowup_nm` (number, default 1e12). Log channel:
//! `faulty` (0 before `at_tick`, 1 from then on).

use forcelab_sdk::{
    export_controller, Channel, Controller, ControllerError, CreateContext, Model, StepInput,
    StepOutput, StepStatus,
};

/// What the plugin does from `at_tick` on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Behaves.
    Ok,
    /// Panics in step.
    Panic,
    /// Commands NaN.
    Nan,
    /// Returns `FL_ERROR`.
    Error,
    /// Returns `FL_FATAL`.
    Fatal,
    /// Returns `FL_WARNING`.
    Warn,
    /// Returns `FL_DISCARD` after scribbling over the commands.
    Discard,
    /// Commands a huge torque.
    Blowup,
}

impl Mode {
    /// The mode named by parameter `mode`.
    pub fn parse(name: &str) -> Result<Self, ControllerError> {
        Ok(match name {
            "ok" => Self::Ok,
            "panic" => Self::Panic,
            "nan" => Self::Nan,
            "error" => Self::Error,
            "fatal" => Self::Fatal,
            "warn" => Self::Warn,
            "discard" => Self::Discard,
            "blowup" => Self::Blowup,
            other => {
                return Err(ControllerError::new(format!(
                    "parameter `mode`: expected one of ok, panic, nan, error, fatal, warn, discard, blowup; found \"{other}\""
                )))
            }
        })
    }
}

/// The fault-injection controller.
pub struct TestFaults {
    mode: Mode,
    at_tick: u64,
    joint: usize,
    blowup_nm: f64,
    model: Option<Model>,
    gravity_nm: Vec<f64>,
}

/// A whole, non-negative number parameter.
fn whole(ctx: &mut CreateContext<'_>, name: &str, default: f64) -> Result<u64, ControllerError> {
    let value = ctx.params().number_or(name, default)?;
    if value.fract() == 0.0 && (0.0..=1e15).contains(&value) {
        Ok(value as u64)
    } else {
        Err(ControllerError::new(format!(
            "parameter `{name}`: expected a whole number >= 0, found {value}"
        )))
    }
}

impl Controller for TestFaults {
    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        let mode = Mode::parse(&ctx.params().string_or("mode", "ok")?)?;
        let at_tick = whole(ctx, "at_tick", 10.0)?;
        let n = ctx.robot().joint_names.len();
        let joint = usize::try_from(whole(ctx, "joint", 0.0)?).unwrap_or(usize::MAX);
        if joint >= n {
            return Err(ControllerError::new(format!(
                "parameter `joint`: the robot has {n} joints, found index {joint}"
            )));
        }
        let blowup_nm = ctx.params().number_or("blowup_nm", 1e12)?;
        ctx.params().finish()?;
        Ok(Self {
            mode,
            at_tick,
            joint,
            blowup_nm,
            model: ctx.model(),
            gravity_nm: vec![0.0; n],
        })
    }

    fn channels(&self) -> Vec<Channel> {
        vec![Channel::new("faulty", "")]
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        let tick = input.tick();
        let faulty = tick >= self.at_tick;
        output.channels()[0] = f64::from(u8::from(faulty));
        match self.model {
            Some(model) => model.gravity(input.q(), &mut self.gravity_nm)?,
            None => self.gravity_nm.fill(0.0),
        }
        output.commands().copy_from_slice(&self.gravity_nm);
        if !faulty {
            return Ok(StepStatus::Ok);
        }
        match self.mode {
            Mode::Ok => Ok(StepStatus::Ok),
            Mode::Panic => panic!("test_faults: deliberate panic at tick {tick}"),
            Mode::Nan => {
                output.commands()[self.joint] = f64::NAN;
                Ok(StepStatus::Ok)
            }
            Mode::Error => Err(ControllerError::new(format!(
                "test_faults: deliberate error at tick {tick}"
            ))),
            Mode::Fatal => Err(ControllerError::fatal(format!(
                "test_faults: deliberate fatal error at tick {tick}"
            ))),
            Mode::Warn => Ok(StepStatus::Warning(format!(
                "test_faults: deliberate warning at tick {tick}"
            ))),
            Mode::Discard => {
                output.commands().fill(1e3);
                Ok(StepStatus::Discard(format!(
                    "test_faults: deliberate discard at tick {tick}"
                )))
            }
            Mode::Blowup => {
                output.commands()[self.joint] = self.blowup_nm;
                Ok(StepStatus::Ok)
            }
        }
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        Ok(())
    }
}

export_controller!(TestFaults);

#[cfg(test)]
mod tests {
    use super::*;
    use forcelab_sdk::{ParamValue, Params, RobotInfo};

    fn create(values: Vec<(&str, ParamValue)>) -> Result<TestFaults, ControllerError> {
        let robot = RobotInfo::with_joints(&["a", "b"]);
        let mut params = Params::new(
            "test_faults",
            values.into_iter().map(|(k, v)| (k.to_owned(), v)),
        );
        TestFaults::create(&mut CreateContext::new(0.01, 0, &robot, &mut params, &[]))
    }

    fn step(tf: &mut TestFaults, tick: u64) -> (Result<StepStatus, ControllerError>, [f64; 2]) {
        let (mut tau, mut ch) = ([0.0; 2], [0.0]);
        let input = StepInput::new(tick, tick as f64 * 0.01, &[0.0; 2], None, &[]);
        let status = tf.step(&input, &mut StepOutput::new(&mut tau, &mut ch));
        (status, tau)
    }

    #[test]
    fn misbehaves_from_at_tick_on() {
        let mut tf = create(vec![
            ("mode", ParamValue::Text("nan".into())),
            ("at_tick", ParamValue::Number(2.0)),
            ("joint", ParamValue::Number(1.0)),
        ])
        .expect("create");
        assert_eq!(step(&mut tf, 1), (Ok(StepStatus::Ok), [0.0, 0.0]));
        let (status, tau) = step(&mut tf, 2);
        assert_eq!(status, Ok(StepStatus::Ok));
        assert!(tau[0] == 0.0 && tau[1].is_nan(), "{tau:?}");

        let mut tf = create(vec![("mode", ParamValue::Text("fatal".into()))]).expect("create");
        let (status, _) = step(&mut tf, 10);
        assert!(status.expect_err("fatal").is_fatal());
    }

    #[test]
    fn rejects_bad_parameters() {
        let msg = |v| create(v).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(msg(vec![("mode", ParamValue::Text("boom".into()))]).contains("expected one of"));
        assert!(msg(vec![("at_tick", ParamValue::Number(1.5))]).contains("whole number"));
        assert!(msg(vec![("joint", ParamValue::Number(2.0))]).contains("has 2 joints"));
        assert!(msg(vec![("x", ParamValue::Number(2.0))]).contains("unknown parameter `x`"));
    }
}
