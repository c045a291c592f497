//! One FMU controller: unpack, check, instantiate and initialise; then one `fmi3DoStep` per
//! control tick; `fmi3Terminate` and `fmi3FreeInstance` on drop.

use super::archive::Unpacked;
use super::binding::{self, Api, LogSink};
use super::mapping::{map, MappingInput, Source};
use super::model_description::ModelDescription;
use super::FmuError;
use crate::error::HostError;
use crate::instance::StepOutcome;
use crate::measurement::Measurement;
use forcelab_scene::Scene;
use forcelab_sdk::Channel;
use std::ffi::CString;
use std::path::{Path, PathBuf};

/// What a run gives the host to open its FMU.
pub struct FmuSetup<'a> {
    /// The `.fmu` file.
    pub fmu: &'a Path,
    /// The scene: `[controller.fmu]`, `[controller.params]`, the command kind; mapping errors
    /// are located in it.
    pub scene: &'a Scene,
    /// The robot's actuated joints, in command order.
    pub joints: &'a [String],
    /// Reference channel names, in input order.
    pub references: &'a [String],
    /// Control period (the communication step size), s.
    pub control_period_s: f64,
    /// The run's duration (the FMU's stop time), s.
    pub stop_time_s: f64,
}

/// A live FMU instance in step mode. Dropping it terminates and frees the instance.
pub struct FmuInstance {
    instance: binding::Instance,
    api: Api,
    name: String,
    version: String,
    sources: Vec<Source>,
    input_vrs: Vec<u32>,
    input_values: Vec<f64>,
    command_vrs: Vec<u32>,
    channels: Vec<Channel>,
    channel_vrs: Vec<u32>,
    control_period_s: f64,
    /// In step mode (initialisation done), so `fmi3Terminate` is allowed.
    stepping: bool,
    /// A call returned Error: the instance is only freed.
    failed: bool,
    /// A call returned Fatal: the instance is not called again.
    fatal: bool,
    // The logger's environment: boxed so its address stays fixed while the instance lives.
    sink: Box<LogSink>,
    // Declared last, in this order: the binary is unloaded after the instance is freed, and
    // its directory is removed after that.
    _library: libloading::Library,
    _unpacked: Unpacked,
}

/// The platform directory under `binaries/` (FMI 3.0 §2.5.1.1): `x86_64-linux`...
fn platform_tuple() -> String {
    let os = match std::env::consts::OS {
        "macos" => "darwin",
        other => other,
    };
    format!("{}-{os}", std::env::consts::ARCH)
}

fn binary_error(fmu: &Path, message: String) -> HostError {
    HostError::Fmu(FmuError::Binary {
        fmu: fmu.to_path_buf(),
        message,
    })
}

/// Reads and parses `modelDescription.xml` of the unpacked FMU.
fn read_description(fmu: &Path, dir: &Path) -> Result<ModelDescription, FmuError> {
    let refused = |line, message| FmuError::ModelDescription {
        fmu: fmu.to_path_buf(),
        line,
        message,
    };
    let cap = forcelab_files::Cap::new("a modelDescription.xml", 64 << 20);
    let xml = forcelab_files::read_text(&dir.join("modelDescription.xml"), cap)
        .map_err(|e| refused(None, format!("cannot read it: {e}")))?;
    ModelDescription::parse(&xml).map_err(|e| refused(e.line, e.message))
}

/// The FMU's binary for this platform.
fn binary_path(fmu: &Path, dir: &Path, identifier: &str) -> Result<PathBuf, HostError> {
    let platform = platform_tuple();
    let relative = format!(
        "binaries/{platform}/{identifier}.{}",
        std::env::consts::DLL_EXTENSION
    );
    let path = dir.join(&relative);
    if path.is_file() {
        return Ok(path);
    }
    let found: Vec<String> = std::fs::read_dir(dir.join("binaries"))
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    Err(binary_error(
        fmu,
        format!(
            "it has no binary for this platform, {relative} (binaries/ holds: {})",
            if found.is_empty() {
                "nothing".into()
            } else {
                found.join(", ")
            }
        ),
    ))
}

fn cstring(what: &'static str, value: &str) -> Result<CString, HostError> {
    CString::new(value).map_err(|_| HostError::NulInString {
        what,
        value: value.to_string(),
    })
}

/// `fmi3InstantiateCoSimulation` of the unpacked FMU in `dir`: its `resources/` as the
/// resource path when it has one. A NULL instance is a creation failure with the FMU's messages.
///
/// # Safety
/// As [`Api::instantiate`]: the library of `api` stays loaded and `sink` in place until the
/// instance is freed.
unsafe fn instantiate(
    api: &Api,
    description: &ModelDescription,
    dir: &Path,
    logging_on: bool,
    sink: &LogSink,
) -> Result<binding::Instance, HostError> {
    let name = cstring("the FMU's modelIdentifier", &description.model_identifier)?;
    let token = cstring(
        "the FMU's instantiationToken",
        &description.instantiation_token,
    )?;
    let resources = dir.join("resources");
    let resource_path = if resources.is_dir() {
        let path = format!("{}/", resources.display());
        Some(cstring("the FMU's resource path", &path)?)
    } else {
        None
    };
    // SAFETY: caller contract.
    let instance =
        unsafe { api.instantiate(&name, &token, resource_path.as_deref(), logging_on, sink) };
    if instance.is_null() {
        return Err(HostError::CreateFailed {
            plugin: description.model_name.clone(),
            status: "NULL",
            message: format!("fmi3InstantiateCoSimulation returned NULL: {}", sink.take()),
        });
    }
    Ok(instance)
}

impl FmuInstance {
    /// Unpacks and checks the FMU, instantiates it, sets the scene's parameters during
    /// initialisation and leaves it in step mode at t = 0.
    pub fn open(setup: FmuSetup<'_>) -> Result<Self, HostError> {
        let fmu = setup.fmu;
        let unpacked = Unpacked::extract(fmu)?;
        let description = read_description(fmu, unpacked.dir())?;
        let mapping = map(&MappingInput {
            scene: setup.scene,
            fmu,
            description: &description,
            joints: setup.joints,
            references: setup.references,
        })?;
        let binary = binary_path(fmu, unpacked.dir(), &description.model_identifier)?;
        let (api, library) = Api::load(&binary).map_err(|m| binary_error(fmu, m))?;
        let sink = Box::<LogSink>::default();
        let logging_on = setup.scene.controller.fmu.logging;
        // SAFETY: `library` is alive (it moves into the instance below, which frees the FMU
        // instance before unloading it), and `sink` is boxed and kept beside the instance.
        let instance =
            unsafe { instantiate(&api, &description, unpacked.dir(), logging_on, &sink) }?;
        let (sources, input_vrs): (Vec<_>, Vec<_>) = mapping.inputs.into_iter().unzip();
        let (channels, channel_vrs): (Vec<_>, Vec<_>) = mapping.channels.into_iter().unzip();
        let mut created = Self {
            instance,
            api,
            name: description.model_name.clone(),
            version: description.version.clone(),
            input_values: vec![0.0; sources.len()],
            sources,
            input_vrs,
            command_vrs: mapping.commands,
            channels,
            channel_vrs,
            control_period_s: setup.control_period_s,
            stepping: false,
            failed: false,
            fatal: false,
            sink,
            _library: library,
            _unpacked: unpacked,
        };
        // A failure here frees the instance (Drop) before the error is returned.
        created.initialise(&mapping.params, setup.stop_time_s)?;
        Ok(created)
    }

    /// Initialisation mode: parameters set, then step mode.
    fn initialise(&mut self, params: &[(u32, f64)], stop_time_s: f64) -> Result<(), HostError> {
        let (vrs, values): (Vec<u32>, Vec<f64>) = params.iter().copied().unzip();
        // SAFETY: the instance is live and the library loaded (both owned by self).
        let status = unsafe {
            self.api
                .enter_initialization_mode(self.instance, stop_time_s)
        };
        self.created("fmi3EnterInitializationMode", status)?;
        if !vrs.is_empty() {
            // SAFETY: as above; the slices are the parameters' references and values.
            let status = unsafe { self.api.set_float64(self.instance, &vrs, &values) };
            self.created("fmi3SetFloat64 (parameters)", status)?;
        }
        // SAFETY: as above.
        let status = unsafe { self.api.exit_initialization_mode(self.instance) };
        self.created("fmi3ExitInitializationMode", status)?;
        self.stepping = true;
        Ok(())
    }

    /// An initialisation call's status: Error or Fatal fails the creation.
    fn created(&mut self, call: &str, status: binding::Status) -> Result<(), HostError> {
        if status < binding::ERROR {
            return Ok(());
        }
        self.mark(status);
        Err(HostError::CreateFailed {
            plugin: self.name.clone(),
            status: binding::status_name(status),
            message: format!(
                "{call} returned {}: {}",
                binding::status_name(status),
                self.sink.take()
            ),
        })
    }

    fn mark(&mut self, status: binding::Status) {
        self.failed |= status >= binding::ERROR;
        self.fatal |= status >= binding::FATAL;
    }

    /// The FMU's `modelName` and `version` (empty if it declares none).
    pub fn name_and_version(&self) -> (String, String) {
        (self.name.clone(), self.version.clone())
    }

    /// The logged outputs, as plugin channels.
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }

    /// One control tick: inputs set, `fmi3DoStep` from the tick's time over the control
    /// period, commands (one per joint) and logged outputs (one per channel) read into the
    /// caller's buffers.
    pub fn step(
        &mut self,
        input: &Measurement<'_>,
        commands: &mut [f64],
        channels: &mut [f64],
    ) -> Result<StepOutcome, HostError> {
        let (tick, time_s) = (input.tick, input.time_s);
        self.fill_inputs(input);
        // Messages of earlier ticks that answered OK are not this tick's.
        self.sink.clear();
        let worst = if self.failed {
            Err(("fmi3DoStep", "Error (earlier)"))
        } else {
            self.exchange(time_s, commands, channels)
        };
        let worst = worst.map_err(|(call, status)| HostError::CallFailed {
            plugin: self.name.clone(),
            call,
            status,
            tick,
            time_s,
            message: self.sink.take(),
        })?;
        Ok(match worst {
            binding::OK => StepOutcome::Ok,
            binding::WARNING => StepOutcome::Warning(self.sink.take()),
            _ => StepOutcome::Discard(self.sink.take()),
        })
    }

    /// Set, step, get: the worst status of the calls (Discard from `fmi3DoStep` reads no
    /// outputs), or the call that failed and its status.
    fn exchange(
        &mut self,
        time_s: f64,
        commands: &mut [f64],
        channels: &mut [f64],
    ) -> Result<binding::Status, (&'static str, &'static str)> {
        let mut worst = binding::OK;
        if !self.input_vrs.is_empty() {
            // SAFETY: the instance is live in step mode and the library loaded (both owned by
            // self); the references and values have equal lengths.
            let status = unsafe {
                self.api
                    .set_float64(self.instance, &self.input_vrs, &self.input_values)
            };
            self.check(status, &mut worst)
                .map_err(|s| ("fmi3SetFloat64", s))?;
        }
        // SAFETY: as above.
        let answer = unsafe {
            self.api
                .do_step(self.instance, time_s, self.control_period_s)
        };
        self.check(answer.status, &mut worst)
            .map_err(|s| ("fmi3DoStep", s))?;
        if answer.terminate {
            self.failed = true;
            return Err(("fmi3DoStep", "terminateSimulation = true"));
        }
        if answer.status == binding::DISCARD {
            return Ok(worst);
        }
        // SAFETY: as above; one command per reference.
        let status = unsafe {
            self.api
                .get_float64(self.instance, &self.command_vrs, commands)
        };
        self.check(status, &mut worst)
            .map_err(|s| ("fmi3GetFloat64", s))?;
        if !self.channel_vrs.is_empty() {
            // SAFETY: as above; one channel value per reference.
            let status = unsafe {
                self.api
                    .get_float64(self.instance, &self.channel_vrs, channels)
            };
            self.check(status, &mut worst)
                .map_err(|s| ("fmi3GetFloat64", s))?;
        }
        Ok(worst)
    }

    /// Folds a call's status into `worst`; Error and Fatal (and unknown codes) fail with the
    /// status's name.
    fn check(
        &mut self,
        status: binding::Status,
        worst: &mut binding::Status,
    ) -> Result<(), &'static str> {
        match status {
            binding::OK | binding::WARNING | binding::DISCARD => {
                *worst = (*worst).max(status);
                Ok(())
            }
            other => {
                self.mark(other.max(binding::ERROR));
                Err(binding::status_name(other))
            }
        }
    }

    /// The input values of this tick, in mapping order.
    fn fill_inputs(&mut self, input: &Measurement<'_>) {
        let wrench = input.wrench.map_or([0.0; 6], |w| w.to_array());
        for (value, source) in self.input_values.iter_mut().zip(&self.sources) {
            *value = match *source {
                Source::Q(i) => input.q.get(i).copied().unwrap_or(f64::NAN),
                Source::Wrench(i) => wrench[i],
                Source::WrenchValid => f64::from(u8::from(input.wrench.is_some())),
                Source::Reference(i) => input.references.get(i).copied().unwrap_or(f64::NAN),
            };
        }
    }
}

impl Drop for FmuInstance {
    fn drop(&mut self) {
        if self.fatal {
            return;
        }
        // SAFETY: the instance is live and the library loaded; Terminate only in step mode
        // after no Error, FreeInstance once, and nothing after it.
        unsafe {
            if self.stepping && !self.failed {
                self.api.terminate(self.instance);
            }
            self.api.free_instance(self.instance);
        }
    }
}
