//! test_faults: a fault-injection controller plugin. It exists for forcelab's end-to-end tests
//! (`tests/tests/bad_input.rs`, `tests/tests/supervised.rs`) and is not a controller anyone
//! should run a robot with.
//!
//! Until tick `at_tick` it commands the gravity torques g(q) from the host's model services (so
//! the robot holds still where the model is right), or zero torques without model services. From
//! tick `at_tick` on it misbehaves according to `mode` (the process-killing modes, from
//! `segfault` on, do so in `create` instead with `in_create = true`):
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
//! | `"slow"` | sleeps `slow_ms` (default 200) in every step, then behaves (for `controller.max_step_ms`) |
//! | `"segfault"` | writes to address 16: SIGSEGV |
//! | `"abort"` | `std::process::abort()`: SIGABRT |
//! | `"exit"` | `std::process::exit(exit_code)` (default 0): the process ends without a signal |
//! | `"hang"` | an infinite loop: the step never returns |
//! | `"cpp_exception"` | calls C++ (`src/throw.cpp`, built by `build.rs` with the `cc` crate) that throws `std::runtime_error` through the C ABI; the SDK glue's `catch_unwind` cannot catch a foreign exception, so the process aborts: SIGABRT |
//! | `"stack_overflow"` | unbounded recursion, 4 KiB a frame: Rust's guard-page handler reports it and aborts (SIGABRT) |
//! | `"huge_alloc"` | asks for 100 GB (`Vec::with_capacity`): the allocator refuses and Rust aborts (SIGABRT); where the kernel overcommits and it succeeds, returns `FL_ERROR` saying so |
//!
//! Parameters: [`PARAMS`] (`mode`, `at_tick`, `joint`, `blowup_nm`, `slow_ms`, `pace_ms`,
//! `exit_code`, `in_create`, with defaults and ranges). Log channel: `faulty` (0 before
//! `at_tick`, 1 from then on).

use forcelab_sdk::{
    export_controller, Channel, Controller, ControllerError, CreateContext, Model, ParamSpec,
    StepInput, StepOutput, StepStatus,
};

/// The parameters `test_faults` accepts (ABI 1.2 declarations).
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::text(c"mode", c"ok", c"the fault (see the table of modes)"),
    ParamSpec::number(c"at_tick", c"", 10.0, c"first faulty tick, a whole number").range(0.0, 1e15),
    ParamSpec::number(
        c"joint",
        c"",
        0.0,
        c"index of the joint (command order) the nan and blowup modes command",
    )
    .range(0.0, 1e15),
    ParamSpec::number(c"blowup_nm", c"N*m", 1e12, c"the blowup mode's command"),
    ParamSpec::number(
        c"slow_ms",
        c"ms",
        200.0,
        c"the slow mode's sleep in every step",
    )
    .at_least(0.0),
    ParamSpec::number(
        c"pace_ms",
        c"ms",
        0.0,
        c"sleep in every step before at_tick (so the log has flushed rows before the fault)",
    )
    .at_least(0.0),
    ParamSpec::number(
        c"exit_code",
        c"",
        0.0,
        c"the exit mode's status, a whole number",
    )
    .range(0.0, 255.0),
    ParamSpec::flag(
        c"in_create",
        false,
        c"strike in create (only the modes from segfault on)",
    ),
];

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
    /// Sleeps in every step.
    Slow,
    /// Writes to an invalid address.
    Segfault,
    /// Aborts the process.
    Abort,
    /// Exits the process.
    Exit,
    /// Never returns.
    Hang,
    /// Throws a C++ exception through the C ABI.
    CppException,
    /// Overflows the stack.
    StackOverflow,
    /// Allocates 100 GB.
    HugeAlloc,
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
            "slow" => Self::Slow,
            "segfault" => Self::Segfault,
            "abort" => Self::Abort,
            "exit" => Self::Exit,
            "hang" => Self::Hang,
            "cpp_exception" => Self::CppException,
            "stack_overflow" => Self::StackOverflow,
            "huge_alloc" => Self::HugeAlloc,
            other => {
                return Err(ControllerError::new(format!(
                    "parameter `mode`: expected one of ok, panic, nan, error, fatal, warn, discard, blowup, slow, segfault, abort, exit, hang, cpp_exception, stack_overflow, huge_alloc; found \"{other}\""
                )))
            }
        })
    }

    /// Whether the mode ends the process (or never returns), and so may strike in `create`.
    pub fn kills_the_process(self) -> bool {
        matches!(
            self,
            Self::Segfault
                | Self::Abort
                | Self::Exit
                | Self::Hang
                | Self::CppException
                | Self::StackOverflow
                | Self::HugeAlloc
        )
    }
}

extern "C-unwind" {
    /// `src/throw.cpp`: throws `std::runtime_error` naming `tick`.
    fn test_faults_throw(tick: u64);
}

/// Does what a process-killing `mode` does (see the module doc); returns only from
/// `huge_alloc` when the allocation succeeded, and for the other modes.
fn strike(mode: Mode, exit_code: i32, tick: u64) -> Result<(), ControllerError> {
    match mode {
        Mode::Segfault => {
            let address = std::ptr::without_provenance_mut::<u8>(16);
            // SAFETY: deliberately unsound: this write to an unmapped address (the first page
            // is never mapped) is the mode's SIGSEGV; being volatile, it is not optimised away.
            unsafe { address.write_volatile(1) };
            Ok(())
        }
        Mode::Abort => std::process::abort(),
        Mode::Exit => std::process::exit(exit_code),
        Mode::Hang => loop {
            std::hint::spin_loop();
        },
        Mode::CppException => {
            // SAFETY: the function takes a number and unwinds with a C++ exception, which an
            // `extern "C-unwind"` import may; the Rust frames above cannot catch it, and the
            // process aborts, which is what this mode is for.
            unsafe { test_faults_throw(tick) };
            Ok(())
        }
        Mode::StackOverflow => {
            std::hint::black_box(overflow(0));
            Ok(())
        }
        Mode::HugeAlloc => {
            let block: Vec<u8> = Vec::with_capacity(HUGE_ALLOC_BYTES);
            std::hint::black_box(&block);
            Err(ControllerError::new(format!(
                "test_faults: the {HUGE_ALLOC_BYTES}-byte allocation succeeded (the kernel overcommits memory)"
            )))
        }
        _ => Ok(()),
    }
}

/// The size of `huge_alloc`'s allocation: 100 GB.
const HUGE_ALLOC_BYTES: usize = 100_000_000_000;

/// Recurses until the stack is gone (4 KiB a frame; the addition after the call keeps it
/// from becoming a loop).
#[allow(unconditional_recursion)]
fn overflow(depth: u64) -> u64 {
    let frame = [depth; 512];
    std::hint::black_box(&frame);
    overflow(depth + 1) + std::hint::black_box(frame[0])
}

/// The fault-injection controller.
pub struct TestFaults {
    mode: Mode,
    at_tick: u64,
    joint: usize,
    blowup_nm: f64,
    slow: std::time::Duration,
    pace: std::time::Duration,
    exit_code: i32,
    model: Option<Model>,
    gravity_nm: Vec<f64>,
}

/// A whole-number parameter (its range, within 0..=1e15, is declared in [`PARAMS`]).
fn whole(ctx: &mut CreateContext<'_>, name: &str) -> Result<u64, ControllerError> {
    let value = ctx.params().get_number(name)?;
    if value.fract() == 0.0 {
        Ok(value as u64)
    } else {
        Err(ControllerError::new(format!(
            "parameter `{name}`: expected a whole number, found {value}"
        )))
    }
}

impl Controller for TestFaults {
    const PARAMS: Option<&'static [ParamSpec]> = Some(PARAMS);

    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        let mode = Mode::parse(&ctx.params().get_text("mode")?)?;
        let at_tick = whole(ctx, "at_tick")?;
        let n = ctx.robot().joint_names.len();
        let joint = usize::try_from(whole(ctx, "joint")?).unwrap_or(usize::MAX);
        if joint >= n {
            return Err(ControllerError::new(format!(
                "parameter `joint`: the robot has {n} joints, found index {joint}"
            )));
        }
        let blowup_nm = ctx.params().get_number("blowup_nm")?;
        let slow_ms = ctx.params().get_number("slow_ms")?;
        let pace_ms = ctx.params().get_number("pace_ms")?;
        // Declared in 0..=255.
        let exit_code = i32::try_from(whole(ctx, "exit_code")?).unwrap_or(i32::MAX);
        let in_create = ctx.params().get_bool("in_create")?;
        ctx.params().finish()?;
        if in_create {
            if !mode.kills_the_process() {
                return Err(ControllerError::new(
                    "parameter `in_create`: only for the modes segfault, abort, exit, hang, cpp_exception, stack_overflow and huge_alloc",
                ));
            }
            strike(mode, exit_code, 0)?;
        }
        Ok(Self {
            mode,
            at_tick,
            joint,
            blowup_nm,
            slow: std::time::Duration::from_secs_f64(slow_ms / 1e3),
            pace: std::time::Duration::from_secs_f64(pace_ms / 1e3),
            exit_code,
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
            if !self.pace.is_zero() {
                std::thread::sleep(self.pace);
            }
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
            Mode::Slow => {
                std::thread::sleep(self.slow);
                Ok(StepStatus::Ok)
            }
            mode => strike(mode, self.exit_code, tick).map(|()| StepStatus::Ok),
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
        )
        .with_specs(PARAMS);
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
        assert!(msg(vec![("exit_code", ParamValue::Number(256.0))]).contains("in [0, 255]"));
        let nan_in_create = vec![
            ("mode", ParamValue::Text("nan".into())),
            ("in_create", ParamValue::Bool(true)),
        ];
        assert!(msg(nan_in_create).contains("only for the modes"));
    }
}
