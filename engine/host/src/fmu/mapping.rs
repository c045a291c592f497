//! The scene's `[controller.fmu]` and `[controller.params]` checked against the FMU's
//! variables: which value reference each signal goes to or comes from.

use super::model_description::{Causality, ModelDescription, Variable};
use super::FmuError;
use forcelab_scene::Scene;
use forcelab_sdk::{Channel, CommandKind, ParamValue};
use std::collections::BTreeMap;
use std::path::Path;

/// Where an FMU input's value comes from each tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The measured position of joint `i`.
    Q(usize),
    /// Wrench component `i` (`fx fy fz tx ty tz`, N and N·m; 0 when no valid wrench).
    Wrench(usize),
    /// 1 when the wrench is valid, else 0.
    WrenchValid,
    /// Reference channel `i`, in input order.
    Reference(usize),
}

/// Every value reference the host uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    /// The inputs set before each step.
    pub inputs: Vec<(Source, u32)>,
    /// One output per joint, in joint order.
    pub commands: Vec<u32>,
    /// The outputs logged as plugin channels.
    pub channels: Vec<(Channel, u32)>,
    /// The parameters set during initialisation.
    pub params: Vec<(u32, f64)>,
}

/// The default wrench input names, in wrench order.
pub const WRENCH_NAMES: [&str; 6] = ["fx", "fy", "fz", "tx", "ty", "tz"];

/// What the mapping is checked against.
pub struct MappingInput<'a> {
    /// The scene (its mapping, parameters and command kind; errors are located in it).
    pub scene: &'a Scene,
    /// The `.fmu` file, for messages.
    pub fmu: &'a Path,
    /// The FMU's description.
    pub description: &'a ModelDescription,
    /// The robot's actuated joints, in command order.
    pub joints: &'a [String],
    /// The reference channel names, in input order.
    pub references: &'a [String],
}

impl MappingInput<'_> {
    fn error(&self, key: &str, message: String) -> FmuError {
        FmuError::Scene(self.scene.error_at(key, message))
    }

    /// The variable `name` as `what` needs it (causality among `allowed`, a scalar Float64);
    /// a missing one is an error at `key`.
    fn require(
        &self,
        name: &str,
        allowed: &[Causality],
        key: &str,
        what: &str,
    ) -> Result<&Variable, FmuError> {
        let Some(v) = self.description.variable(name) else {
            return Err(self.error(
                key,
                format!(
                    "FMU {} has no variable `{name}` ({what})",
                    self.fmu.display()
                ),
            ));
        };
        self.check(v, allowed, key, what)?;
        Ok(v)
    }

    /// `name` if the FMU has it (checked as [`Self::require`]), else `None`.
    fn optional(
        &self,
        name: &str,
        allowed: &[Causality],
        key: &str,
        what: &str,
    ) -> Result<Option<u32>, FmuError> {
        match self.description.variable(name) {
            None => Ok(None),
            Some(v) => self
                .check(v, allowed, key, what)
                .map(|()| Some(v.value_reference)),
        }
    }

    fn check(
        &self,
        v: &Variable,
        allowed: &[Causality],
        key: &str,
        what: &str,
    ) -> Result<(), FmuError> {
        let fmu = self.fmu.display();
        if !allowed.contains(&v.causality) {
            let wanted: Vec<&str> = allowed.iter().map(|c| c.name()).collect();
            return Err(self.error(
                key,
                format!(
                    "FMU {fmu} variable `{}` ({what}) has causality `{}`; it must be `{}`",
                    v.name,
                    v.causality.name(),
                    wanted.join("` or `")
                ),
            ));
        }
        if !v.is_scalar_float64() {
            let kind = if v.is_array {
                format!("a {} array", v.type_name)
            } else {
                format!("a {}", v.type_name)
            };
            return Err(self.error(
                key,
                format!(
                    "FMU {fmu} variable `{}` ({what}) is {kind}: forcelab maps scalar Float64 variables only",
                    v.name
                ),
            ));
        }
        Ok(())
    }

    /// Each key of `controller.fmu.<table>` must be one of `known`.
    fn known_keys(
        &self,
        table: &str,
        explicit: &BTreeMap<String, String>,
        known: &[String],
        what: &str,
    ) -> Result<(), FmuError> {
        match explicit.keys().find(|k| !known.contains(k)) {
            None => Ok(()),
            Some(k) => Err(self.error(
                &format!("controller.fmu.{table}.{k}"),
                format!("there is no {what} `{k}`; the {what}s are: {}", list(known)),
            )),
        }
    }
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "(none)".into()
    } else {
        names.join(", ")
    }
}

/// The name mapped for `item` in `explicit`, with its key, else the default and the
/// `controller.plugin` key (where a default that does not fit is reported).
fn chosen(
    explicit: &BTreeMap<String, String>,
    table: &str,
    item: &str,
    default: String,
) -> (String, String, bool) {
    match explicit.get(item) {
        Some(name) => (name.clone(), format!("controller.fmu.{table}.{item}"), true),
        None => (default, "controller.plugin".into(), false),
    }
}

/// Checks the scene's mapping and parameters against the FMU and returns the value references.
pub fn map(input: &MappingInput<'_>) -> Result<Mapping, FmuError> {
    let m = &input.scene.controller.fmu;
    input.known_keys("q", &m.q, input.joints, "joint")?;
    input.known_keys("commands", &m.commands, input.joints, "joint")?;
    input.known_keys(
        "references",
        &m.references,
        input.references,
        "reference channel",
    )?;
    let inputs = inputs(input)?;
    let command_prefix = match input.scene.controller.command {
        CommandKind::JointTorque => "tau",
        CommandKind::JointRate => "rate",
    };
    let mut commands = Vec::with_capacity(input.joints.len());
    for joint in input.joints {
        let (name, key, _) = chosen(
            &m.commands,
            "commands",
            joint,
            format!("{command_prefix}_{joint}"),
        );
        let what = format!(
            "the command of joint `{joint}`; map another with controller.fmu.commands.{joint}"
        );
        commands.push(
            input
                .require(&name, &[Causality::Output], &key, &what)?
                .value_reference,
        );
    }
    Ok(Mapping {
        channels: channels(input, &commands)?,
        params: params(input)?,
        inputs,
        commands,
    })
}

/// q, wrench, wrench validity and references: explicit names must exist, defaults are mapped
/// where the FMU has them.
fn inputs(input: &MappingInput<'_>) -> Result<Vec<(Source, u32)>, FmuError> {
    let m = &input.scene.controller.fmu;
    let mut out = Vec::new();
    let input_only = [Causality::Input];
    let mut add =
        |source, name: &str, key: &str, explicit: bool, what: &str| -> Result<(), FmuError> {
            let vr = if explicit {
                Some(input.require(name, &input_only, key, what)?.value_reference)
            } else {
                input.optional(name, &input_only, key, what)?
            };
            if let Some(vr) = vr {
                out.push((source, vr));
            }
            Ok(())
        };
    for (i, joint) in input.joints.iter().enumerate() {
        let (name, key, explicit) = chosen(&m.q, "q", joint, format!("q_{joint}"));
        add(
            Source::Q(i),
            &name,
            &key,
            explicit,
            &format!("the position of joint `{joint}`"),
        )?;
    }
    for (i, default) in WRENCH_NAMES.iter().enumerate() {
        let (name, key, explicit) = match &m.wrench {
            Some(names) => (
                names[i].clone(),
                format!("controller.fmu.wrench[{i}]"),
                true,
            ),
            None => ((*default).to_string(), "controller.plugin".into(), false),
        };
        add(
            Source::Wrench(i),
            &name,
            &key,
            explicit,
            &format!("wrench component {default}"),
        )?;
    }
    let (name, key, explicit) = match &m.wrench_valid {
        Some(name) => (
            name.clone(),
            "controller.fmu.wrench_valid".to_string(),
            true,
        ),
        None => (
            "wrench_valid".to_string(),
            "controller.plugin".into(),
            false,
        ),
    };
    add(
        Source::WrenchValid,
        &name,
        &key,
        explicit,
        "the wrench's validity",
    )?;
    for (i, reference) in input.references.iter().enumerate() {
        let (name, key, explicit) = chosen(
            &m.references,
            "references",
            reference,
            format!("ref_{reference}"),
        );
        add(
            Source::Reference(i),
            &name,
            &key,
            explicit,
            &format!("reference `{reference}`"),
        )?;
    }
    Ok(out)
}

/// The channel name of a variable: its name with every character outside `[A-Za-z0-9_]`
/// made `_`; its unit where that is a valid channel unit, else none.
fn channel_of(v: &Variable) -> Channel {
    let name = Channel::sanitize(&v.name);
    let unit = v
        .unit
        .clone()
        .filter(|u| {
            u.chars()
                .all(|c| c.is_ascii_graphic() && c != ',' && c != '"')
        })
        .unwrap_or_default();
    Channel::new(name, unit)
}

/// The logged outputs: `controller.fmu.log`, else every scalar Float64 output that is no
/// command.
fn channels(input: &MappingInput<'_>, commands: &[u32]) -> Result<Vec<(Channel, u32)>, FmuError> {
    match &input.scene.controller.fmu.log {
        Some(names) => names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let key = format!("controller.fmu.log[{i}]");
                let v = input.require(
                    name,
                    &[Causality::Output, Causality::Local],
                    &key,
                    "a logged channel",
                )?;
                Ok((channel_of(v), v.value_reference))
            })
            .collect(),
        None => Ok(input
            .description
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.is_scalar_float64())
            .filter(|v| !commands.contains(&v.value_reference))
            .map(|v| (channel_of(v), v.value_reference))
            .collect()),
    }
}

/// `[controller.params]`: each a number for a scalar Float64 parameter, within its min/max.
fn params(input: &MappingInput<'_>) -> Result<Vec<(u32, f64)>, FmuError> {
    let fmu = input.fmu.display();
    let names: Vec<String> = input
        .description
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name.clone())
        .collect();
    let mut out = Vec::new();
    for (name, value) in &input.scene.controller.params {
        let key = format!("controller.params.{name}");
        let Some(v) = input
            .description
            .variable(name)
            .filter(|v| v.causality == Causality::Parameter)
        else {
            return Err(input.error(
                &key,
                format!(
                    "FMU {fmu} has no parameter `{name}`; its parameters are: {}",
                    list(&names)
                ),
            ));
        };
        input.check(v, &[Causality::Parameter], &key, "a parameter")?;
        let ParamValue::Number(x) = value else {
            return Err(input.error(
                &key,
                format!("FMU {fmu} parameter `{name}` is a Float64: give a number"),
            ));
        };
        let below = v.min.is_some_and(|min| *x < min);
        let above = v.max.is_some_and(|max| *x > max);
        if below || above {
            let bound = |b: Option<f64>| b.map_or("none".to_string(), |b| b.to_string());
            return Err(input.error(
                &key,
                format!(
                    "{x} is out of range: FMU {fmu} declares min = {}, max = {} for `{name}`",
                    bound(v.min),
                    bound(v.max)
                ),
            ));
        }
        out.push((v.value_reference, *x));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <Float64 name="k" valueReference="1" causality="parameter" start="1" min="0" max="2"/>
    <Float64 name="q_j1" valueReference="2" causality="input"/>
    <Float64 name="fz" valueReference="3" causality="input"/>
    <Float64 name="wrench_valid" valueReference="4" causality="input"/>
    <Float64 name="ref_f" valueReference="5" causality="input"/>
    <Float64 name="tau_j1" valueReference="6" causality="output" unit="N*m"/>
    <Float64 name="pi.state[1]" valueReference="7" causality="output" unit="N s"/>
    <Int32 name="mode" valueReference="8" causality="output"/>
    <Float64 name="rate_j1" valueReference="9" causality="output"/>
  </ModelVariables>
</fmiModelDescription>"#;

    fn mapped(tail: &str) -> Result<Mapping, FmuError> {
        let text = format!(
            "name = \"t\"\nduration_s = 1.0\n[timing]\ncontrol_rate_hz = 100.0\n[robot]\n\
             urdf = \"r.urdf\"\n[controller]\nplugin = \"m.fmu\"\n{tail}"
        );
        let scene = forcelab_scene::parse_scene(&text, Path::new("s.toml")).unwrap();
        let description = ModelDescription::parse(XML).unwrap();
        map(&MappingInput {
            scene: &scene,
            fmu: Path::new("m.fmu"),
            description: &description,
            joints: &["j1".to_string()],
            references: &["f".to_string()],
        })
    }

    #[test]
    fn defaults_map_what_the_fmu_has() {
        let m = mapped("[controller.params]\nk = 1.5\n").unwrap();
        assert_eq!(
            m.inputs,
            vec![
                (Source::Q(0), 2),
                (Source::Wrench(2), 3),
                (Source::WrenchValid, 4),
                (Source::Reference(0), 5)
            ]
        );
        assert_eq!(m.commands, vec![6]);
        assert_eq!(m.params, vec![(1, 1.5)]);
        // Every other scalar Float64 output is logged: the Int32 is not, `rate_j1` is (it is
        // no command with torque commands); names and units made channel-safe.
        let channels: Vec<(&str, &str, u32)> = m
            .channels
            .iter()
            .map(|(c, vr)| (c.name.as_str(), c.unit.as_str(), *vr))
            .collect();
        assert_eq!(channels, vec![("pi_state_1_", "", 7), ("rate_j1", "", 9)]);
    }

    #[test]
    fn rate_commands_and_explicit_names() {
        let m = mapped(
            "command = \"rate\"\n[controller.fmu]\nq = { j1 = \"fz\" }\nlog = [\"tau_j1\"]\n",
        )
        .unwrap();
        assert_eq!(m.commands, vec![9]);
        assert_eq!(m.inputs[0], (Source::Q(0), 3));
        assert_eq!(m.channels[0].0.name, "tau_j1");
        assert_eq!(m.channels[0].0.unit, "N*m");
    }

    #[test]
    fn refuses_what_does_not_fit() {
        let text = |r: Result<Mapping, FmuError>| r.unwrap_err().to_string();
        let e = text(mapped("[controller.fmu]\ncommands = { j1 = \"mode\" }\n"));
        assert!(
            e.contains("`controller.fmu.commands.j1`: FMU m.fmu variable `mode`"),
            "{e}"
        );
        assert!(
            e.contains("is a Int32: forcelab maps scalar Float64 variables only"),
            "{e}"
        );
        let e = text(mapped("[controller.fmu]\nlog = [\"k\"]\n"));
        assert!(
            e.contains("has causality `parameter`; it must be `output` or `local`"),
            "{e}"
        );
        let e = text(mapped("[controller.fmu]\nreferences = { g = \"ref_f\" }\n"));
        assert!(
            e.contains("there is no reference channel `g`; the reference channels are: f"),
            "{e}"
        );
        let e = text(mapped("[controller.params]\nk = true\n"));
        assert!(
            e.contains("parameter `k` is a Float64: give a number"),
            "{e}"
        );
        let e = text(mapped("[controller.params]\nk = 3\n"));
        assert!(
            e.contains("s.toml:10:5: `controller.params.k`: 3 is out of range"),
            "{e}"
        );
    }
}
