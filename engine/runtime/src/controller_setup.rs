//! The run's controller: the scene's plugin found, opened, checked and created (a C-ABI
//! library, or an FMU for a path ending in `.fmu`), or a controller a program gave.

use crate::error::RunError;
use crate::options::GivenController;
use crate::outputs::sha256_file;
use crate::setup::Prepared;
use forcelab_host::declared_params::checked_params;
use forcelab_host::{
    ControllerInstance, FmuInstance, FmuSetup, InstanceSetup, PluginDescriptorReport,
    PluginInstance, PluginLibrary, PluginReport, PluginSearch,
};
use forcelab_scene::Scene;
use std::path::{Path, PathBuf};

/// Which plugin a run uses.
pub(crate) struct PluginIdentity {
    /// The library or FMU (empty for a [`GivenController`]).
    pub path: PathBuf,
    /// SHA-256 of that file (empty for a [`GivenController`]).
    pub sha256: String,
    /// Its name.
    pub name: String,
    /// Its version.
    pub version: String,
    /// What it declared.
    pub report: PluginReport,
}

/// Finds, opens and checks the scene's plugin (a library, or an FMU for a path ending in
/// `.fmu`) and creates its instance.
pub(crate) fn open_controller(
    scene: &Scene,
    prepared: &Prepared,
    search: &PluginSearch,
) -> Result<(ControllerInstance, PluginIdentity), RunError> {
    if let Some(class) = &scene.controller.python {
        return Err(RunError::Scene(scene.error_at(
            "controller.python",
            format!(
                "`{}:{}` is a Python controller, run by the Python package: \
                 `python -m forcelab run SCENE` or `forcelab.run(SCENE)` (the forcelab binary \
                 has no Python interpreter)",
                class.module, class.class
            ),
        )));
    }
    // A plugin not found, or a path that is no file, is cited at the key that named it.
    let path = search
        .resolve(&scene.controller.plugin)
        .map_err(|e| RunError::Scene(scene.error_at("controller.plugin", e.to_string())))?;
    let n = prepared.robot.joint_names.len();
    let (descriptor, params, instance) = if is_fmu(&path) {
        let fmu = FmuInstance::open(FmuSetup {
            fmu: &path,
            scene,
            joints: &prepared.robot.joint_names,
            references: &prepared.references,
            control_period_s: scene.timing.control_period_s,
            stop_time_s: scene.duration_s,
        })?;
        let (name, version) = fmu.name_and_version();
        let descriptor = PluginDescriptorReport {
            path: path.clone(),
            name,
            version,
            abi: "FMI 3.0".into(),
            descriptor_size: 0,
            params: None,
            set_param: false,
        };
        let params = scene.controller.params.clone();
        (
            descriptor,
            params,
            ControllerInstance::new(Box::new(fmu), n),
        )
    } else {
        let library = PluginLibrary::open(&path)?;
        let descriptor = PluginDescriptorReport::of(&library);
        let params = checked_params(
            scene,
            library.declared_params(),
            &descriptor.name,
            prepared.robot.joint_names.len(),
        )?;
        let plugin = PluginInstance::create(
            library,
            InstanceSetup {
                robot: &prepared.robot,
                nominal_model: prepared.nominal.clone(),
                params: &params,
                references: &prepared.references,
                control_period_s: scene.timing.control_period_s,
                seed: scene.seed,
            },
        )?;
        (
            descriptor,
            params,
            ControllerInstance::new(Box::new(plugin), n),
        )
    };
    let report = PluginReport::of(descriptor, &params, &instance);
    let (name, version) = (
        report.descriptor.name.clone(),
        report.descriptor.version.clone(),
    );
    Ok((
        instance,
        PluginIdentity {
            sha256: sha256_file(&path)?,
            path,
            name,
            version,
            report,
        },
    ))
}

/// Whether the plugin file is an FMU (its extension is `.fmu`, in any case).
fn is_fmu(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"))
}

/// The instance and identity of a controller a program gave: no library or file, its
/// declarations as its backend states them, the scene's parameters as its parameters.
pub(crate) fn given_controller(
    scene: &Scene,
    prepared: &Prepared,
    given: GivenController,
) -> (ControllerInstance, PluginIdentity) {
    let instance = ControllerInstance::new(given.backend, prepared.robot.joint_names.len());
    let descriptor = PluginDescriptorReport {
        path: PathBuf::new(),
        name: given.name.clone(),
        version: given.version.clone(),
        abi: "library".into(),
        descriptor_size: 0,
        params: None,
        set_param: false,
    };
    let report = PluginReport::of(descriptor, &scene.controller.params, &instance);
    let identity = PluginIdentity {
        path: PathBuf::new(),
        sha256: String::new(),
        name: given.name,
        version: given.version,
        report,
    };
    (instance, identity)
}
