//! What a plugin told the host about itself, in words: its descriptor (name, version, ABI, the
//! declared parameters) and, once created, its channels with their roles, its routines and
//! velocity windows. Written into `manifest.json` (`plugin`) and printed by
//! `forcelab plugin info`.

use crate::controller::ControllerInstance;
use crate::error::HostError;
use crate::library::PluginLibrary;
use forcelab_sdk::{Channel, ChannelRole, DeclView, ParamKind, ParamValue};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One declared parameter (ABI 1.2 `fl_param_decl`), in words.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DeclaredParam {
    /// Name.
    pub name: String,
    /// `number`, `bool`, `string`, `number_array`, `per_joint`, `number_or_array`.
    pub kind: String,
    /// SI unit ("" when none).
    pub unit: String,
    /// Whether the scene must set it.
    pub required: bool,
    /// The default (null: required, or optional without a default).
    pub default: Option<serde_json::Value>,
    /// The range in words ("> 0", "in [0, 1]", "" for none).
    pub range: String,
    /// One-line doc.
    pub doc: String,
}

impl DeclaredParam {
    fn of(d: &DeclView) -> Self {
        Self {
            name: d.name.clone(),
            kind: d.kind.map_or("unknown", kind_name).to_string(),
            unit: d.unit.clone(),
            required: d.required,
            default: d.default_value().map(|v| json_of(&v)),
            range: d.range_text(),
            doc: d.doc.clone(),
        }
    }
}

/// The `kind` word of a declared parameter.
pub fn kind_name(kind: ParamKind) -> &'static str {
    match kind {
        ParamKind::Number => "number",
        ParamKind::Bool => "bool",
        ParamKind::Text => "string",
        ParamKind::Numbers => "number_array",
        ParamKind::PerJoint => "per_joint",
        ParamKind::NumberOrArray => "number_or_array",
    }
}

/// A parameter value as JSON (`manifest.json`, `summary.json`, `forcelab plugin info`).
pub fn json_of(v: &ParamValue) -> serde_json::Value {
    match v {
        ParamValue::Number(x) => serde_json::json!(x),
        ParamValue::Bool(b) => serde_json::json!(b),
        ParamValue::Text(s) => serde_json::json!(s),
        ParamValue::Numbers(v) => serde_json::json!(v),
    }
}

/// What the descriptor says, before any instance exists.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PluginDescriptorReport {
    /// The library.
    pub path: PathBuf,
    /// The plugin's name.
    pub name: String,
    /// The plugin's version.
    pub version: String,
    /// The controller ABI it was built against, `major.minor`.
    pub abi: String,
    /// The descriptor's `struct_size`, bytes.
    pub descriptor_size: u32,
    /// The declared parameters; null when the plugin declares none (ABI 1.0/1.1 or a null
    /// table: the scene's parameters are then passed on unchecked).
    pub params: Option<Vec<DeclaredParam>>,
    /// Whether declared parameters may change between ticks (ABI 1.3 `set_param`).
    pub set_param: bool,
}

impl PluginDescriptorReport {
    /// The report of an opened library.
    pub fn of(library: &PluginLibrary) -> Self {
        let d = library.descriptor();
        let (name, version) = library.name_and_version();
        Self {
            path: library.path().to_path_buf(),
            name,
            version,
            abi: format!("{}.{}", d.abi_major, d.abi_minor),
            descriptor_size: d.struct_size,
            params: library
                .declared_params()
                .map(|list| list.iter().map(DeclaredParam::of).collect()),
            set_param: d.set_param.is_some(),
        }
    }
}

/// Opens a plugin library (its initialisers run; no instance is created) and reports its
/// descriptor.
pub fn inspect_plugin(path: &Path) -> Result<PluginDescriptorReport, HostError> {
    PluginLibrary::open(path).map(|lib| PluginDescriptorReport::of(&lib))
}

/// The word of a channel role in `manifest.json` and `forcelab plugin info`.
pub fn role_name(role: ChannelRole) -> &'static str {
    match role {
        ChannelRole::None => "none",
        ChannelRole::Regime => "regime",
        ChannelRole::AxisForce => "axis_force",
        ChannelRole::FilteredForce => "filtered_force",
        ChannelRole::AxisVelocity => "axis_velocity",
    }
}

/// Writes channels as `{name, unit, role}` objects, the role in words ([`role_name`]).
fn channels_in_words<S: serde::Serializer>(
    channels: &[Channel],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    /// One channel as written.
    #[derive(Serialize)]
    struct InWords<'a> {
        name: &'a str,
        unit: &'a str,
        role: &'static str,
    }
    serializer.collect_seq(channels.iter().map(|c| InWords {
        name: &c.name,
        unit: &c.unit,
        role: role_name(c.role),
    }))
}

/// `manifest.json`'s `plugin`: the descriptor and what the created instance declared.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PluginReport {
    /// The descriptor.
    #[serde(flatten)]
    pub descriptor: PluginDescriptorReport,
    /// The parameters handed to create: the scene's, plus the declared defaults.
    pub params_used: BTreeMap<String, serde_json::Value>,
    /// The declared log channels, in column order, with their roles (written as `{name, unit,
    /// role}`, the role in words).
    #[serde(serialize_with = "channels_in_words")]
    pub channels: Vec<Channel>,
    /// The processor model's routines it runs every tick (ABI 1.1).
    pub routines: Vec<String>,
    /// The eq. 27 windows behind its axis-velocity channel (ABI 1.2; empty if not given).
    pub velocity_windows: Vec<f64>,
}

impl PluginReport {
    /// The report of a created instance.
    pub fn of(
        descriptor: PluginDescriptorReport,
        params: &BTreeMap<String, ParamValue>,
        instance: &ControllerInstance,
    ) -> Self {
        Self {
            descriptor,
            params_used: params
                .iter()
                .map(|(k, v)| (k.clone(), json_of(v)))
                .collect(),
            channels: instance.channels().to_vec(),
            routines: instance.routines().to_vec(),
            velocity_windows: instance.velocity_windows().to_vec(),
        }
    }
}
