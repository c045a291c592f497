//! The scene's typed controller parameters, with strict checking of names and types.

use crate::param_spec::DeclView;
use crate::{ControllerError, ParamSpec};

/// The value of one scene parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A number (integers arrive as numbers too).
    Number(f64),
    /// A boolean.
    Bool(bool),
    /// A string (for keys ending in `_path`, resolved against the scene directory by the scene
    /// reader).
    Text(String),
    /// An array of numbers.
    Numbers(Vec<f64>),
}

impl ParamValue {
    /// How the value reads in an error message: "a number", "an array of 3 numbers", ...
    pub fn describe(&self) -> String {
        match self {
            Self::Number(_) => "a number".to_owned(),
            Self::Bool(_) => "a boolean".to_owned(),
            Self::Text(_) => "a string".to_owned(),
            Self::Numbers(v) => format!("an array of {} numbers", v.len()),
        }
    }
}

#[derive(Debug, Clone)]
struct Entry {
    name: String,
    value: ParamValue,
    used: bool,
}

/// The scene's `[controller.params]` for one controller.
///
/// Every getter records the name it was asked for; [`finish`](Self::finish) then rejects the
/// parameters the controller never asked for, so a typo in the scene is an error, not a default.
#[derive(Debug, Clone)]
pub struct Params {
    controller: String,
    entries: Vec<Entry>,
    known: Vec<String>,
    specs: Vec<DeclView>,
}

impl Params {
    /// Parameters of the controller named `controller` (used in error messages).
    pub fn new(
        controller: impl Into<String>,
        values: impl IntoIterator<Item = (String, ParamValue)>,
    ) -> Self {
        let entries = values
            .into_iter()
            .map(|(name, value)| Entry {
                name,
                value,
                used: false,
            })
            .collect();
        Self {
            controller: controller.into(),
            entries,
            known: Vec::new(),
            specs: Vec::new(),
        }
    }

    /// The same parameters checked against, and defaulted from, the controller's declarations
    /// ([`Controller::PARAMS`](crate::Controller::PARAMS)): the `get_*` getters read them.
    pub fn with_specs(mut self, specs: &[ParamSpec]) -> Self {
        self.declare(specs);
        self
    }

    /// Checks and defaults these parameters from `specs` from now on (see [`Self::with_specs`]).
    pub fn declare(&mut self, specs: &[ParamSpec]) {
        self.specs = specs.iter().map(ParamSpec::view).collect();
        self.known.extend(self.specs.iter().map(|s| s.name.clone()));
    }

    /// A declared parameter's value: the scene's (checked against the declaration), else the
    /// declared default; `None` when it has neither.
    pub fn get(&mut self, name: &str) -> Result<Option<ParamValue>, ControllerError> {
        let Some(i) = self.specs.iter().position(|s| s.name == name) else {
            return Err(ControllerError::new(format!(
                "parameter `{name}` is read but not declared in Controller::PARAMS"
            )));
        };
        match self.lookup(name).cloned() {
            None => Ok(self.specs[i].default_value()),
            Some(value) => match self.specs[i].check(&value) {
                Ok(()) => Ok(Some(value)),
                Err(e) => Err(ControllerError::new(format!("parameter `{name}`: {e}"))),
            },
        }
    }

    /// A declared parameter that must have a value (a default or the scene's).
    fn get_some(&mut self, name: &str) -> Result<ParamValue, ControllerError> {
        self.get(name)?.ok_or_else(|| {
            ControllerError::new(format!(
                "parameter `{name}` is required; the scene does not set it"
            ))
        })
    }

    /// A declared number.
    pub fn get_number(&mut self, name: &str) -> Result<f64, ControllerError> {
        match self.get_some(name)? {
            ParamValue::Number(x) => Ok(x),
            other => Err(Self::type_error(name, "a number", &other)),
        }
    }

    /// A declared number without a default: `None` when the scene does not set it.
    pub fn get_optional_number(&mut self, name: &str) -> Result<Option<f64>, ControllerError> {
        match self.get(name)? {
            None => Ok(None),
            Some(ParamValue::Number(x)) => Ok(Some(x)),
            Some(other) => Err(Self::type_error(name, "a number", &other)),
        }
    }

    /// A declared boolean.
    pub fn get_bool(&mut self, name: &str) -> Result<bool, ControllerError> {
        match self.get_some(name)? {
            ParamValue::Bool(b) => Ok(b),
            other => Err(Self::type_error(name, "a boolean", &other)),
        }
    }

    /// A declared boolean without a default: `None` when the scene does not set it.
    pub fn get_optional_bool(&mut self, name: &str) -> Result<Option<bool>, ControllerError> {
        match self.get(name)? {
            None => Ok(None),
            Some(ParamValue::Bool(b)) => Ok(Some(b)),
            Some(other) => Err(Self::type_error(name, "a boolean", &other)),
        }
    }

    /// A declared string.
    pub fn get_text(&mut self, name: &str) -> Result<String, ControllerError> {
        self.get_optional_text(name)?.ok_or_else(|| {
            ControllerError::new(format!(
                "parameter `{name}` is required; the scene does not set it"
            ))
        })
    }

    /// A declared string without a default: `None` when the scene does not set it.
    pub fn get_optional_text(&mut self, name: &str) -> Result<Option<String>, ControllerError> {
        match self.get(name)? {
            None => Ok(None),
            Some(ParamValue::Text(s)) => Ok(Some(s)),
            Some(other) => Err(Self::type_error(name, "a string", &other)),
        }
    }

    /// A declared array of numbers.
    pub fn get_numbers(&mut self, name: &str) -> Result<Vec<f64>, ControllerError> {
        match self.get_some(name)? {
            ParamValue::Numbers(v) => Ok(v),
            other => Err(Self::type_error(name, "an array of numbers", &other)),
        }
    }

    /// A declared per-joint parameter for `n` joints: a number broadcasts, an array must have
    /// `n` values.
    pub fn get_joints(&mut self, name: &str, n: usize) -> Result<Vec<f64>, ControllerError> {
        let value = self.get_some(name)?;
        Self::broadcast(name, value, n)
    }

    /// A declared number-or-array parameter as `n` values (x y z gains: `n = 3`): a number
    /// broadcasts, an array must have `n` values; `None` when it has no value (no default and
    /// not set by the scene).
    pub fn get_vector(
        &mut self,
        name: &str,
        n: usize,
    ) -> Result<Option<Vec<f64>>, ControllerError> {
        self.get(name)?
            .map(|value| Self::broadcast(name, value, n))
            .transpose()
    }

    /// `n` copies of a number, or an array of exactly `n` numbers.
    fn broadcast(name: &str, value: ParamValue, n: usize) -> Result<Vec<f64>, ControllerError> {
        match value {
            ParamValue::Number(x) => Ok(vec![x; n]),
            ParamValue::Numbers(v) if v.len() == n => Ok(v),
            other => {
                let expected = format!("a number or an array of {n} numbers");
                Err(Self::type_error(name, &expected, &other))
            }
        }
    }

    /// The controller these parameters are for.
    pub fn controller(&self) -> &str {
        &self.controller
    }

    /// Records `name` as known and returns its value, if the scene sets it.
    fn lookup(&mut self, name: &str) -> Option<&ParamValue> {
        if !self.known.iter().any(|k| k == name) {
            self.known.push(name.to_owned());
        }
        let mut found = None;
        for (i, entry) in self.entries.iter_mut().enumerate() {
            if entry.name == name {
                entry.used = true;
                found = found.or(Some(i));
            }
        }
        found.map(|i| &self.entries[i].value)
    }

    /// The error "parameter `name`: expected {expected}, found {value}".
    fn type_error(name: &str, expected: &str, value: &ParamValue) -> ControllerError {
        ControllerError::new(format!(
            "parameter `{name}`: expected {expected}, found {}",
            value.describe()
        ))
    }

    /// A number parameter, `None` if the scene does not set it.
    pub fn number(&mut self, name: &str) -> Result<Option<f64>, ControllerError> {
        match self.lookup(name) {
            None => Ok(None),
            Some(ParamValue::Number(x)) => Ok(Some(*x)),
            Some(other) => Err(Self::type_error(name, "a number", other)),
        }
    }

    /// A number parameter, `default` if the scene does not set it.
    pub fn number_or(&mut self, name: &str, default: f64) -> Result<f64, ControllerError> {
        Ok(self.number(name)?.unwrap_or(default))
    }

    /// A finite number parameter, `default` if the scene does not set it.
    pub fn finite_or(&mut self, name: &str, default: f64) -> Result<f64, ControllerError> {
        self.checked_or(name, default, "a finite number", f64::is_finite)
    }

    /// A finite number ≥ 0, `default` if the scene does not set it.
    pub fn non_negative_or(&mut self, name: &str, default: f64) -> Result<f64, ControllerError> {
        self.checked_or(name, default, "a finite number >= 0", |x| {
            x.is_finite() && x >= 0.0
        })
    }

    /// A finite number > 0, `default` if the scene does not set it.
    pub fn positive_or(&mut self, name: &str, default: f64) -> Result<f64, ControllerError> {
        self.checked_or(name, default, "a finite number > 0", |x| {
            x.is_finite() && x > 0.0
        })
    }

    fn checked_or(
        &mut self,
        name: &str,
        default: f64,
        expected: &str,
        ok: impl Fn(f64) -> bool,
    ) -> Result<f64, ControllerError> {
        let x = self.number_or(name, default)?;
        if ok(x) {
            Ok(x)
        } else {
            Err(ControllerError::new(format!(
                "parameter `{name}`: expected {expected}, found {x}"
            )))
        }
    }

    /// One value per joint: a scalar broadcasts to all `n`, an array must have `n` entries;
    /// `default` for every joint if the scene does not set it.
    pub fn per_joint(
        &mut self,
        name: &str,
        n: usize,
        default: f64,
    ) -> Result<Vec<f64>, ControllerError> {
        match self.lookup(name) {
            None => Ok(vec![default; n]),
            Some(ParamValue::Number(x)) => Ok(vec![*x; n]),
            Some(ParamValue::Numbers(v)) if v.len() == n => Ok(v.clone()),
            Some(other) => {
                let expected = format!("a number or an array of {n} numbers");
                Err(Self::type_error(name, &expected, other))
            }
        }
    }

    /// An array-of-numbers parameter, `None` if the scene does not set it.
    pub fn numbers(&mut self, name: &str) -> Result<Option<Vec<f64>>, ControllerError> {
        match self.lookup(name) {
            None => Ok(None),
            Some(ParamValue::Numbers(v)) => Ok(Some(v.clone())),
            Some(other) => Err(Self::type_error(name, "an array of numbers", other)),
        }
    }

    /// A boolean parameter, `None` if the scene does not set it.
    pub fn bool(&mut self, name: &str) -> Result<Option<bool>, ControllerError> {
        match self.lookup(name) {
            None => Ok(None),
            Some(ParamValue::Bool(b)) => Ok(Some(*b)),
            Some(other) => Err(Self::type_error(name, "a boolean", other)),
        }
    }

    /// A boolean parameter, `default` if the scene does not set it.
    pub fn bool_or(&mut self, name: &str, default: bool) -> Result<bool, ControllerError> {
        Ok(self.bool(name)?.unwrap_or(default))
    }

    /// A string parameter, `None` if the scene does not set it.
    pub fn string(&mut self, name: &str) -> Result<Option<String>, ControllerError> {
        match self.lookup(name) {
            None => Ok(None),
            Some(ParamValue::Text(s)) => Ok(Some(s.clone())),
            Some(other) => Err(Self::type_error(name, "a string", other)),
        }
    }

    /// A string parameter, `default` if the scene does not set it.
    pub fn string_or(&mut self, name: &str, default: &str) -> Result<String, ControllerError> {
        Ok(self.string(name)?.unwrap_or_else(|| default.to_owned()))
    }

    /// Rejects every parameter the scene sets but the controller never asked for:
    /// "unknown parameter `kpp` for controller joint_pd (known: kp_nm_rad, kd_nm_s_rad)".
    pub fn finish(&mut self) -> Result<(), ControllerError> {
        let declared = |name: &str| self.specs.iter().any(|s| s.name == name);
        let unknown: Vec<String> = self
            .entries
            .iter()
            .filter(|e| !e.used && !declared(&e.name))
            .map(|e| format!("`{}`", e.name))
            .collect();
        if unknown.is_empty() {
            return Ok(());
        }
        let noun = if unknown.len() == 1 {
            "parameter"
        } else {
            "parameters"
        };
        let known = if self.known.is_empty() {
            "none".to_owned()
        } else {
            self.known.join(", ")
        };
        Err(ControllerError::new(format!(
            "unknown {noun} {} for controller {} (known: {known})",
            unknown.join(", "),
            self.controller
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(values: Vec<(&str, ParamValue)>) -> Params {
        Params::new(
            "joint_pd",
            values.into_iter().map(|(k, v)| (k.to_owned(), v)),
        )
    }

    #[test]
    fn per_joint_broadcasts_a_scalar_and_checks_array_length() {
        let mut p = params(vec![
            ("kp", ParamValue::Number(3.0)),
            ("kd", ParamValue::Numbers(vec![1.0, 2.0])),
            ("s", ParamValue::Text("x".into())),
        ]);
        assert_eq!(p.per_joint("kp", 3, 0.0), Ok(vec![3.0; 3]));
        assert_eq!(p.per_joint("absent", 2, 7.0), Ok(vec![7.0; 2]));
        assert_eq!(
            p.per_joint("kd", 3, 0.0).map_err(|e| e.to_string()),
            Err("parameter `kd`: expected a number or an array of 3 numbers, found an array of 2 numbers".into())
        );
        assert_eq!(
            p.per_joint("s", 6, 0.0).map_err(|e| e.to_string()),
            Err("parameter `s`: expected a number or an array of 6 numbers, found a string".into())
        );
    }

    #[test]
    fn finish_names_unknown_and_known_parameters() {
        let mut p = params(vec![
            ("kp_nm_rad", ParamValue::Number(1.0)),
            ("kpp", ParamValue::Number(1.0)),
        ]);
        assert_eq!(p.number_or("kp_nm_rad", 0.0), Ok(1.0));
        assert_eq!(p.bool_or("gravity_compensation", true), Ok(true));
        let err = p.finish().map_err(|e| e.to_string());
        assert_eq!(
            err,
            Err("unknown parameter `kpp` for controller joint_pd (known: kp_nm_rad, gravity_compensation)".into())
        );
    }

    #[test]
    fn getters_check_types() {
        let mut p = params(vec![
            ("flag", ParamValue::Bool(true)),
            ("name", ParamValue::Text("zoh".into())),
        ]);
        assert_eq!(p.string_or("name", "linear"), Ok("zoh".into()));
        assert_eq!(p.bool("flag"), Ok(Some(true)));
        assert!(p.number("flag").is_err());
        assert!(p.numbers("name").is_err());
        assert_eq!(p.finish(), Ok(()));
    }

    #[test]
    fn checked_numbers_reject_out_of_range_values() {
        let mut p = params(vec![
            ("zero", ParamValue::Number(0.0)),
            ("neg", ParamValue::Number(-1.0)),
            ("nan", ParamValue::Number(f64::NAN)),
        ]);
        assert_eq!(p.non_negative_or("zero", 1.0), Ok(0.0));
        assert_eq!(
            p.positive_or("zero", 1.0).map_err(|e| e.to_string()),
            Err("parameter `zero`: expected a finite number > 0, found 0".into())
        );
        assert!(p.non_negative_or("neg", 1.0).is_err());
        assert!(p.finite_or("nan", 1.0).is_err());
        assert_eq!(p.positive_or("absent", 2.5), Ok(2.5));
    }

    #[test]
    fn declared_getters_read_the_scene_else_the_default() {
        const SPECS: &[ParamSpec] = &[
            ParamSpec::number_or_array(c"k_n_m", c"N/m", 400.0, c"").at_least(0.0),
            ParamSpec::number_or_array(c"lambda_kg", c"kg", f64::NAN, c""),
            ParamSpec::optional_flag(c"feedforward", c""),
            ParamSpec::per_joint(c"kp", c"", 2.0, c""),
        ];
        let mut p =
            params(vec![("k_n_m", ParamValue::Numbers(vec![1.0, 2.0, 3.0]))]).with_specs(SPECS);
        assert_eq!(p.get_vector("k_n_m", 3), Ok(Some(vec![1.0, 2.0, 3.0])));
        assert!(p.get_vector("k_n_m", 2).is_err());
        assert_eq!(p.get_vector("lambda_kg", 3), Ok(None));
        assert_eq!(p.get_optional_bool("feedforward"), Ok(None));
        assert_eq!(p.get_joints("kp", 2), Ok(vec![2.0; 2]));
        assert!(p.get_number("undeclared").is_err());
        assert_eq!(p.finish(), Ok(()));
        let mut p = params(vec![
            ("k_n_m", ParamValue::Number(-1.0)),
            ("feedforward", ParamValue::Bool(true)),
        ])
        .with_specs(SPECS);
        assert_eq!(
            p.get_vector("k_n_m", 3).map_err(|e| e.to_string()),
            Err("parameter `k_n_m`: expected a value >= 0, found -1".into())
        );
        assert_eq!(p.get_optional_bool("feedforward"), Ok(Some(true)));
    }
}
