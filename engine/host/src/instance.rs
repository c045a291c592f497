//! One C-ABI plugin instance: create, step and destroy through the checked descriptor.

use crate::declared_params::check_change;
use crate::error::{status_name, HostError};
use crate::library::PluginLibrary;
use crate::measurement::Measurement;
use crate::model_services::ModelServices;
use crate::storage::{CreateStorage, OneParam};
use forcelab_model::RobotModel;
use forcelab_sdk::abi::*;
use forcelab_sdk::{Channel, ChannelRole, ParamValue};
use std::collections::BTreeMap;
use std::ffi::{c_char, c_void, CStr};

/// What a run gives the host to create its controller.
pub struct InstanceSetup<'a> {
    /// The robot as the controller may know it.
    pub robot: &'a forcelab_sdk::RobotInfo,
    /// The controller's nominal model (for the model services).
    pub nominal_model: RobotModel,
    /// The scene's controller parameters.
    pub params: &'a BTreeMap<String, ParamValue>,
    /// Reference channel names, in input order.
    pub references: &'a [String],
    /// Control period, s.
    pub control_period_s: f64,
    /// The scene's seed.
    pub seed: u64,
}

/// How a successful step went.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    /// Commands are fresh.
    Ok,
    /// Commands are fresh; the plugin had something to say.
    Warning(String),
    /// The plugin discarded this tick: the previous commands are held.
    Discard(String),
}

/// A live plugin instance. Dropping it destroys the instance (unless it reported Fatal).
pub struct PluginInstance {
    instance: *mut c_void,
    channels: Vec<Channel>,
    routines: Vec<String>,
    velocity_windows: Vec<f64>,
    fatal: bool,
    plugin: String,
    n_joints: usize,
    // Kept alive for the plugin: the model table, its context and the create storage. The
    // library is declared last so its code is unmapped after the instance is destroyed.
    _model_table: Box<FlModel>,
    _services: Box<ModelServices>,
    _storage: Box<CreateStorage>,
    library: PluginLibrary,
}

impl PluginInstance {
    /// Calls the plugin's `create` and reads the channels it declares.
    pub fn create(library: PluginLibrary, setup: InstanceSetup<'_>) -> Result<Self, HostError> {
        let plugin = library.name_and_version().0;
        let storage = CreateStorage::new(setup.robot, setup.params, setup.references)?;
        let services = ModelServices::new(setup.nominal_model);
        let model_table = Box::new(services.table());
        let (params, n_params) = storage.params();
        let (reference_names, n_references) = storage.reference_names();
        let args = FlCreateArgs {
            struct_size: std::mem::size_of::<FlCreateArgs>() as u32,
            abi_major: ABI_MAJOR,
            abi_minor: ABI_MINOR,
            control_period_s: setup.control_period_s,
            seed: setup.seed,
            robot: storage.robot(),
            params,
            n_params,
            reference_names,
            n_references,
            model: &*model_table,
        };
        let mut info = FlInstanceInfo::EMPTY;
        let mut instance = std::ptr::null_mut();
        let mut message = [0 as c_char; 1024];
        let create = library.descriptor().create;
        // SAFETY: every pointer in args points into storage/services/model_table, which live
        // until the instance is destroyed; message is a writable buffer of the stated size.
        let status = unsafe {
            create(
                &args,
                &mut instance,
                &mut info,
                message.as_mut_ptr(),
                message.len(),
            )
        };
        if status != FL_OK && status != FL_WARNING {
            return Err(HostError::CreateFailed {
                plugin,
                status: status_name(status),
                message: buffer_text(&message),
            });
        }
        if instance.is_null() {
            return Err(HostError::CreateFailed {
                plugin,
                status: status_name(status),
                message: "it returned success but left *instance NULL (create must set it)".into(),
            });
        }
        // SAFETY: on success the plugin hands back n_channels declarations and n_routines
        // names that stay valid until destroy.
        let (declared, routines) = unsafe { (read_channels(&info), read_routines(&info)) };
        let n = setup.robot.joint_names.len();
        let velocity_windows = if info.velocity_windows.is_null() {
            Vec::new()
        } else {
            // SAFETY: a non-null table holds n_joints values owned by the instance (ABI 1.2).
            unsafe { std::slice::from_raw_parts(info.velocity_windows, n) }.to_vec()
        };
        let mut created = Self {
            instance,
            channels: Vec::new(),
            routines,
            velocity_windows,
            fatal: false,
            plugin,
            n_joints: n,
            _model_table: model_table,
            _services: services,
            _storage: storage,
            library,
        };
        // A refused declaration destroys the instance (Drop) before the error is returned.
        created.channels = checked_channels(&created.plugin, declared)?;
        Ok(created)
    }

    /// The channels the plugin declared, with their roles.
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }

    /// The eq. 27 windows (one per joint) behind the axis-velocity channel (ABI 1.2), empty
    /// if the plugin did not say.
    pub fn velocity_windows(&self) -> &[f64] {
        &self.velocity_windows
    }

    /// The cost-table routines the plugin declared it runs every tick (ABI 1.1).
    pub fn routines(&self) -> &[String] {
        &self.routines
    }

    /// The model-service routines the plugin used since the last call (and clears them).
    pub fn take_service_charges(&self) -> crate::model_services::ServiceUse {
        self._services.take_use()
    }

    /// Runs one control tick on its measurements: the plugin writes `commands` (one per
    /// joint) and `channels` (one per declared channel).
    pub fn step(
        &mut self,
        input: &Measurement<'_>,
        commands: &mut [f64],
        channels: &mut [f64],
    ) -> Result<StepOutcome, HostError> {
        let (tick, time_s) = (input.tick, input.time_s);
        let inputs = FlInputs {
            struct_size: std::mem::size_of::<FlInputs>() as u32,
            wrench_valid: u32::from(input.wrench.is_some()),
            tick,
            time_s,
            q: input.q.as_ptr(),
            n_joints: input.q.len(),
            wrench: input.wrench.map_or([0.0; 6], |w| w.to_array()),
            references: input.references.as_ptr(),
            n_references: input.references.len(),
            qd_est: input.qd_est.map_or(std::ptr::null(), <[f64]>::as_ptr),
            wrench_age_s: input.wrench_age_s,
            gauges_valid: u32::from(input.gauges.is_some()),
            reserved: 0,
            gauges: input.gauges.unwrap_or([0.0; 8]),
        };
        let mut outputs = FlOutputs {
            commands: commands.as_mut_ptr(),
            n_commands: commands.len(),
            channels: channels.as_mut_ptr(),
            n_channels: channels.len(),
        };
        let step = self.library.descriptor().step;
        // SAFETY: inputs point at live host buffers of the stated lengths for this call;
        // outputs at host-owned buffers of the stated lengths; instance came from create.
        let status = unsafe { step(self.instance, &inputs, &mut outputs) };
        match status {
            FL_OK => Ok(StepOutcome::Ok),
            FL_WARNING => Ok(StepOutcome::Warning(self.message())),
            FL_DISCARD => Ok(StepOutcome::Discard(self.message())),
            other => Err(self.failure(other, "step", tick, time_s)),
        }
    }

    /// Changes declared parameter `name` to `value` before tick `tick` (ABI 1.3 `set_param`),
    /// once it passes the checks the scene's value passed. A plugin's Error (or Warning, or
    /// Discard) refuses it; Fatal ends the instance.
    pub fn set_param(
        &mut self,
        name: &str,
        value: &ParamValue,
        tick: u64,
        time_s: f64,
    ) -> Result<(), HostError> {
        let refused = |plugin: &str, reason: String| HostError::ParamRefused {
            controller: plugin.to_string(),
            name: name.to_string(),
            reason,
        };
        let descriptor = self.library.descriptor();
        let Some(set) = descriptor.set_param else {
            let reason = format!(
                "its library (ABI {}.{}) has no set_param, so no parameter can change during a run",
                descriptor.abi_major, descriptor.abi_minor
            );
            return Err(refused(&self.plugin, reason));
        };
        let declared = self.library.declared_params();
        check_change(declared, name, value, &self.plugin, self.n_joints)
            .map_err(|reason| refused(&self.plugin, reason))?;
        let param = OneParam::new(name, value)?;
        // SAFETY: instance came from create and is not Fatal (no call runs after Fatal: a
        // Fatal step ends the run); param points at storage that lives for the call.
        let status = unsafe { set(self.instance, param.as_ptr()) };
        match status {
            FL_OK => Ok(()),
            FL_FATAL => Err(self.failure(status, "set_param", tick, time_s)),
            _ => Err(refused(&self.plugin, self.message())),
        }
    }

    fn failure(
        &mut self,
        status: FlStatus,
        call: &'static str,
        tick: u64,
        time_s: f64,
    ) -> HostError {
        self.fatal |= status == FL_FATAL;
        // After Fatal only `message` may still be called (see the header).
        let message = self.message();
        HostError::CallFailed {
            plugin: self.plugin.clone(),
            call,
            status: status_name(status),
            tick,
            time_s,
            message,
        }
    }

    /// The plugin's last message.
    fn message(&self) -> String {
        let message = self.library.descriptor().message;
        // SAFETY: instance is live; the returned string is valid until the next call on it.
        let ptr = unsafe { message(self.instance) };
        if ptr.is_null() {
            return String::new();
        }
        // SAFETY: the plugin returns a NUL-terminated string (checked non-null above).
        unsafe { CStr::from_ptr(ptr) }
            .to_string_lossy()
            .into_owned()
    }
}

impl Drop for PluginInstance {
    fn drop(&mut self) {
        if !self.fatal {
            let destroy = self.library.descriptor().destroy;
            // SAFETY: instance came from create; after Fatal the plugin is not called again.
            unsafe { destroy(self.instance) };
        }
    }
}

fn buffer_text(buffer: &[c_char]) -> String {
    let bytes: Vec<u8> = buffer
        .iter()
        .take_while(|c| **c != 0)
        .map(|c| *c as u8)
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// NUL-terminated plugin string, lossy.
///
/// # Safety
/// A non-null `p` is NUL-terminated and valid for the call.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: caller contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Copies the plugin's routine names (ABI 1.1).
///
/// # Safety
/// `info.routines` must point at `info.n_routines` NUL-terminated strings, or be null.
unsafe fn read_routines(info: &FlInstanceInfo) -> Vec<String> {
    if info.routines.is_null() {
        return Vec::new();
    }
    // SAFETY: caller contract.
    let names = unsafe { std::slice::from_raw_parts(info.routines, info.n_routines) };
    // SAFETY: caller contract: each name is NUL-terminated.
    names.iter().map(|p| unsafe { text(*p) }).collect()
}

/// The plugin's declarations (each with its role code) as checked channels, each with its
/// role; the first declaration that breaks a rule of [`channel_role`] is an error.
fn checked_channels(
    plugin: &str,
    declared: Vec<(Channel, u32)>,
) -> Result<Vec<Channel>, HostError> {
    let mut channels = Vec::with_capacity(declared.len());
    for (index, (channel, code)) in declared.into_iter().enumerate() {
        match channel_role(&channel, code, &channels) {
            Ok(role) => channels.push(channel.with_role(role)),
            Err(reason) => {
                return Err(HostError::BadChannel {
                    plugin: plugin.to_string(),
                    index,
                    name: channel.name,
                    unit: channel.unit,
                    reason,
                })
            }
        }
    }
    Ok(channels)
}

/// The role of `channel`, declared with role `code` after the channels `before`, or why the
/// header's rules refuse it: a name of `[A-Za-z0-9_]+`, a unit of printable ASCII without `,`
/// or `"` (`N`, `m/s`, `N*s`; the column suffix is made from it), no name twice (each becomes
/// the `log.csv` column `ctl_<name>_<unit>`), a known role code, no role but `none` twice.
fn channel_role(channel: &Channel, code: u32, before: &[Channel]) -> Result<ChannelRole, String> {
    let word = |s: &str| s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    let unit_ok = |s: &str| {
        s.chars()
            .all(|c| c.is_ascii_graphic() && c != ',' && c != '"')
    };
    if channel.name.is_empty() {
        return Err("an empty name".into());
    }
    if !word(&channel.name) {
        return Err("a name with a character outside [A-Za-z0-9_]".into());
    }
    if !unit_ok(&channel.unit) {
        return Err(
            "a unit with a space, comma, quote or a character outside printable ASCII".into(),
        );
    }
    if before.iter().any(|o| o.name == channel.name) {
        return Err("a name declared twice".into());
    }
    let role =
        ChannelRole::from_code(code).ok_or_else(|| format!("an unknown role code {code}"))?;
    if role != ChannelRole::None && before.iter().any(|o| o.role == role) {
        return Err(format!("role {code} given to a second channel"));
    }
    Ok(role)
}

/// Copies the plugin's channel declarations, each with its role code (unchecked: see
/// [`checked_channels`]).
///
/// # Safety
/// `info.channels` must point at `info.n_channels` declarations with NUL-terminated strings.
unsafe fn read_channels(info: &FlInstanceInfo) -> Vec<(Channel, u32)> {
    if info.channels.is_null() {
        return Vec::new();
    }
    // SAFETY: caller contract.
    let decls = unsafe { std::slice::from_raw_parts(info.channels, info.n_channels) };
    let roles = if info.channel_roles.is_null() {
        &[][..]
    } else {
        // SAFETY: caller contract: a non-null role table has n_channels entries (ABI 1.2).
        unsafe { std::slice::from_raw_parts(info.channel_roles, info.n_channels) }
    };
    decls
        .iter()
        .enumerate()
        .map(|(i, d)| {
            // SAFETY: caller contract: NUL-terminated strings owned by the instance.
            let name = unsafe { text(d.name) };
            // SAFETY: as above.
            let unit = unsafe { text(d.unit) };
            let code = roles.get(i).copied().unwrap_or(FL_ROLE_NONE);
            (Channel::new(name, unit), code)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channels(list: &[(&str, &str)]) -> Vec<(Channel, u32)> {
        list.iter()
            .map(|(name, unit)| (Channel::new(*name, *unit), FL_ROLE_NONE))
            .collect()
    }

    #[test]
    fn declared_channels_follow_the_header() {
        let ok = channels(&[
            ("MezForc", "N"),
            ("v_hat", "m/s"),
            ("xi", "N*s"),
            ("regime", ""),
        ]);
        assert!(checked_channels("p", ok).is_ok());
        for (list, index, words) in [
            (
                vec![("a", "N"), ("bad-name", "rad")],
                1,
                "outside [A-Za-z0-9_]",
            ),
            (vec![("", "N")], 0, "an empty name"),
            (vec![("a", "N"), ("a", "m")], 1, "declared twice"),
            (vec![("a", "N, m")], 0, "a unit with a space, comma"),
        ] {
            let e = checked_channels("p", channels(&list)).unwrap_err();
            assert!(
                matches!(&e, HostError::BadChannel { index: i, .. } if *i == index),
                "{e}"
            );
            assert!(e.to_string().contains(words), "{e}");
            assert!(
                e.to_string()
                    .starts_with("controller `p` declares log channel"),
                "{e}"
            );
        }
    }

    #[test]
    fn declared_roles_are_known_and_given_once() {
        let with_codes = |codes: &[u32]| -> Vec<(Channel, u32)> {
            let names = ["a", "b", "c"];
            names
                .iter()
                .zip(codes)
                .map(|(n, c)| (Channel::new(*n, "N"), *c))
                .collect()
        };
        let checked = checked_channels(
            "p",
            with_codes(&[FL_ROLE_REGIME, FL_ROLE_NONE, FL_ROLE_NONE]),
        )
        .expect("one role each, none twice");
        let roles: Vec<ChannelRole> = checked.iter().map(|c| c.role).collect();
        assert_eq!(
            roles,
            [ChannelRole::Regime, ChannelRole::None, ChannelRole::None]
        );
        for (codes, index, words) in [
            (
                vec![FL_ROLE_NONE, FL_ROLE_COUNT],
                1,
                "an unknown role code 5",
            ),
            (
                vec![FL_ROLE_REGIME, FL_ROLE_REGIME],
                1,
                "role 1 given to a second channel",
            ),
        ] {
            let e = checked_channels("p", with_codes(&codes)).unwrap_err();
            assert!(
                matches!(&e, HostError::BadChannel { index: i, .. } if *i == index),
                "{e}"
            );
            assert!(e.to_string().contains(words), "{e}");
        }
    }
}
