//! Declared parameters (ABI 1.2): what a controller accepts in `[controller.params]`, with kind,
//! unit, default, range and a one-line doc, in one static table the host reads before create.
//!
//! A Rust controller lists its parameters once, in [`Controller::PARAMS`](crate::Controller::PARAMS);
//! the export glue hands that table to the host as `fl_descriptor.params`, and
//! [`Params::get`](crate::Params::get) reads values (the scene's, else the declared default)
//! from it, so a name, default or bound is written in one place.
//!
//! ```
//! use forcelab_sdk::ParamSpec;
//!
//! const PARAMS: &[ParamSpec] = &[
//!     ParamSpec::number(c"kp_n_m", c"N/m", 2000.0, c"Cartesian stiffness").at_least(0.0),
//!     ParamSpec::per_joint(c"kd_nm_s_rad", c"N*m*s/rad", 20.0, c"joint damping").above(0.0),
//!     ParamSpec::flag(c"feedforward", true, c"feed the reference force forward"),
//!     ParamSpec::text(c"frame", c"world", c"frame of force_axis: world or tool"),
//!     ParamSpec::numbers(c"force_axis", c"", &[0.0, 0.0, -1.0], c"force direction"),
//!     ParamSpec::number(c"mass_kg", c"kg", f64::NAN, c"tool mass").required(),
//! ];
//! assert_eq!(PARAMS[0].name(), "kp_n_m");
//! ```

use std::ffi::{c_char, CStr};

use crate::abi::{
    FlParamDecl, FL_PARAM_BOOL, FL_PARAM_MAX_EXCLUSIVE, FL_PARAM_MIN_EXCLUSIVE, FL_PARAM_NUMBER,
    FL_PARAM_NUMBER_ARRAY, FL_PARAM_NUMBER_OR_ARRAY, FL_PARAM_PER_JOINT, FL_PARAM_REQUIRED,
    FL_PARAM_STRING,
};
use crate::ParamValue;

/// The kind of a declared parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// A number (TOML integers included).
    Number,
    /// A boolean.
    Bool,
    /// A string.
    Text,
    /// An array of numbers.
    Numbers,
    /// A number (for every joint) or an array of one per joint.
    PerJoint,
    /// A number or an array of numbers of any length, which the plugin checks (x y z gains).
    NumberOrArray,
}

impl ParamKind {
    /// The kind of an ABI code, `None` for an unknown one.
    pub fn from_code(code: u32) -> Option<Self> {
        match code {
            FL_PARAM_NUMBER => Some(Self::Number),
            FL_PARAM_BOOL => Some(Self::Bool),
            FL_PARAM_STRING => Some(Self::Text),
            FL_PARAM_NUMBER_ARRAY => Some(Self::Numbers),
            FL_PARAM_PER_JOINT => Some(Self::PerJoint),
            FL_PARAM_NUMBER_OR_ARRAY => Some(Self::NumberOrArray),
            _ => None,
        }
    }

    /// How the kind reads in a message: "a number", "a boolean", ...
    pub fn describe(self) -> &'static str {
        match self {
            Self::Number => "a number",
            Self::Bool => "a boolean",
            Self::Text => "a string",
            Self::Numbers => "an array of numbers",
            Self::PerJoint => "a number or an array of one per joint",
            Self::NumberOrArray => "a number or an array of numbers",
        }
    }

    /// Whether a value of this shape is of the kind.
    fn admits(self, value: &ParamValue) -> bool {
        matches!(
            (self, value),
            (Self::Number, ParamValue::Number(_))
                | (Self::Bool, ParamValue::Bool(_))
                | (Self::Text, ParamValue::Text(_))
                | (Self::Numbers, ParamValue::Numbers(_))
                | (
                    Self::PerJoint | Self::NumberOrArray,
                    ParamValue::Number(_) | ParamValue::Numbers(_)
                )
        )
    }
}

/// One declared parameter: the ABI's `fl_param_decl`, built in `const` context.
#[repr(transparent)]
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec(FlParamDecl);

// SAFETY: a ParamSpec is immutable and its pointers come from `&'static CStr` and
// `&'static [f64]` (the const constructors take nothing else), so sharing it is sound.
unsafe impl Sync for ParamSpec {}
// SAFETY: as for Sync: only pointers to immutable 'static data.
unsafe impl Send for ParamSpec {}

const fn decl(
    name: &'static CStr,
    kind: u32,
    unit: &'static CStr,
    doc: &'static CStr,
) -> FlParamDecl {
    FlParamDecl {
        name: name.as_ptr(),
        kind,
        flags: 0,
        unit: unit.as_ptr(),
        doc: doc.as_ptr(),
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        default_number: f64::NAN,
        default_text: std::ptr::null(),
        default_array: std::ptr::null(),
        default_array_len: 0,
    }
}

impl ParamSpec {
    /// A number with a default (NaN: optional without a default).
    pub const fn number(
        name: &'static CStr,
        unit: &'static CStr,
        default: f64,
        doc: &'static CStr,
    ) -> Self {
        let mut d = decl(name, FL_PARAM_NUMBER, unit, doc);
        d.default_number = default;
        Self(d)
    }

    /// A number or one per joint, with one default for every joint.
    pub const fn per_joint(
        name: &'static CStr,
        unit: &'static CStr,
        default: f64,
        doc: &'static CStr,
    ) -> Self {
        let mut d = decl(name, FL_PARAM_PER_JOINT, unit, doc);
        d.default_number = default;
        Self(d)
    }

    /// A number or an array of numbers of any length (the plugin checks the length), with one
    /// default (NaN: optional without a default).
    pub const fn number_or_array(
        name: &'static CStr,
        unit: &'static CStr,
        default: f64,
        doc: &'static CStr,
    ) -> Self {
        let mut d = decl(name, FL_PARAM_NUMBER_OR_ARRAY, unit, doc);
        d.default_number = default;
        Self(d)
    }

    /// A number or an array of numbers of any length, with an array as the default.
    pub const fn number_or_array_of(
        name: &'static CStr,
        unit: &'static CStr,
        default: &'static [f64],
        doc: &'static CStr,
    ) -> Self {
        let mut d = decl(name, FL_PARAM_NUMBER_OR_ARRAY, unit, doc);
        d.default_array = default.as_ptr();
        d.default_array_len = default.len();
        Self(d)
    }

    /// An array of numbers with a default (empty: optional without a default).
    pub const fn numbers(
        name: &'static CStr,
        unit: &'static CStr,
        default: &'static [f64],
        doc: &'static CStr,
    ) -> Self {
        let mut d = decl(name, FL_PARAM_NUMBER_ARRAY, unit, doc);
        if !default.is_empty() {
            d.default_array = default.as_ptr();
            d.default_array_len = default.len();
        }
        Self(d)
    }

    /// A boolean with a default.
    pub const fn flag(name: &'static CStr, default: bool, doc: &'static CStr) -> Self {
        let mut d = decl(name, FL_PARAM_BOOL, c"", doc);
        d.default_number = if default { 1.0 } else { 0.0 };
        Self(d)
    }

    /// A boolean without a default: passed only when the scene sets it (the controller picks
    /// the default, e.g. from another parameter).
    pub const fn optional_flag(name: &'static CStr, doc: &'static CStr) -> Self {
        Self(decl(name, FL_PARAM_BOOL, c"", doc))
    }

    /// A string with a default.
    pub const fn text(name: &'static CStr, default: &'static CStr, doc: &'static CStr) -> Self {
        let mut d = decl(name, FL_PARAM_STRING, c"", doc);
        d.default_text = default.as_ptr();
        Self(d)
    }

    /// A string without a default: passed only when the scene sets it.
    pub const fn optional_text(name: &'static CStr, doc: &'static CStr) -> Self {
        Self(decl(name, FL_PARAM_STRING, c"", doc))
    }

    /// The scene must set it (any default is dropped).
    pub const fn required(mut self) -> Self {
        self.0.flags |= FL_PARAM_REQUIRED;
        self.0.default_number = f64::NAN;
        self.0.default_text = std::ptr::null();
        self.0.default_array = std::ptr::null();
        self.0.default_array_len = 0;
        self
    }

    /// Values must be ≥ `min`.
    pub const fn at_least(mut self, min: f64) -> Self {
        self.0.min = min;
        self.0.flags &= !FL_PARAM_MIN_EXCLUSIVE;
        self
    }

    /// Values must be > `min`.
    pub const fn above(mut self, min: f64) -> Self {
        self.0.min = min;
        self.0.flags |= FL_PARAM_MIN_EXCLUSIVE;
        self
    }

    /// Values must be ≤ `max`.
    pub const fn at_most(mut self, max: f64) -> Self {
        self.0.max = max;
        self.0.flags &= !FL_PARAM_MAX_EXCLUSIVE;
        self
    }

    /// Values must be < `max`.
    pub const fn below(mut self, max: f64) -> Self {
        self.0.max = max;
        self.0.flags |= FL_PARAM_MAX_EXCLUSIVE;
        self
    }

    /// Values must lie in `[min, max]`.
    pub const fn range(self, min: f64, max: f64) -> Self {
        self.at_least(min).at_most(max)
    }

    /// The C declaration.
    pub const fn raw(&self) -> &FlParamDecl {
        &self.0
    }

    /// A table of declarations as the ABI's pointer.
    pub const fn table(specs: &'static [ParamSpec]) -> *const FlParamDecl {
        // ParamSpec is repr(transparent) over FlParamDecl.
        specs.as_ptr().cast()
    }

    /// The parameter's name.
    pub fn name(&self) -> &'static str {
        text_of(self.0.name)
    }

    /// The kind (`None` for an unknown code, which the SDK never builds).
    pub fn kind(&self) -> Option<ParamKind> {
        ParamKind::from_code(self.0.kind)
    }

    /// The one-line doc.
    pub fn doc(&self) -> &'static str {
        text_of(self.0.doc)
    }

    /// The unit.
    pub fn unit(&self) -> &'static str {
        text_of(self.0.unit)
    }

    /// The default value, `None` for a required parameter or one without a default.
    pub fn default_value(&self) -> Option<ParamValue> {
        self.view().default_value()
    }

    /// The declaration read into owned values.
    pub fn view(&self) -> DeclView {
        // SAFETY: the SDK's constructors only store pointers to 'static C strings and slices.
        unsafe { DeclView::of(&self.0) }
    }
}

/// The `&'static str` of a pointer a [`ParamSpec`] holds (from a `&'static CStr`).
fn text_of(ptr: *const c_char) -> &'static str {
    if ptr.is_null() {
        return "";
    }
    // SAFETY: ParamSpec pointers come from `&'static CStr` (see the constructors).
    unsafe { CStr::from_ptr(ptr) }.to_str().unwrap_or("")
}

/// A declaration read into owned Rust values: the host reads a plugin's table into these,
/// the SDK its own [`ParamSpec`]s. One checker serves both.
#[derive(Debug, Clone, PartialEq)]
pub struct DeclView {
    /// Name.
    pub name: String,
    /// Kind (`None`: an unknown code, reported by the host).
    pub kind: Option<ParamKind>,
    /// The raw kind code.
    pub kind_code: u32,
    /// The scene must set it.
    pub required: bool,
    /// Unit.
    pub unit: String,
    /// One-line doc.
    pub doc: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Whether `min` is excluded.
    pub min_exclusive: bool,
    /// Whether `max` is excluded.
    pub max_exclusive: bool,
    /// The default number (NaN: none).
    pub default_number: f64,
    /// The default string.
    pub default_text: Option<String>,
    /// The default array.
    pub default_array: Option<Vec<f64>>,
}

/// A string from a plugin pointer (lossy), "" for null.
///
/// # Safety
/// A non-null `ptr` points at a NUL-terminated string.
unsafe fn owned(ptr: *const c_char) -> String {
    if ptr.is_null() {
        return String::new();
    }
    // SAFETY: caller contract.
    unsafe { CStr::from_ptr(ptr) }
        .to_string_lossy()
        .into_owned()
}

impl DeclView {
    /// Reads a C declaration.
    ///
    /// # Safety
    /// Non-null pointers of `d` point at NUL-terminated strings and at `default_array_len`
    /// doubles (the ABI contract of `fl_param_decl`).
    pub unsafe fn of(d: &FlParamDecl) -> Self {
        let default_array = (!d.default_array.is_null()).then(|| {
            // SAFETY: caller contract: default_array_len doubles.
            unsafe { std::slice::from_raw_parts(d.default_array, d.default_array_len) }.to_vec()
        });
        let [name, unit, doc, default_text] = [d.name, d.unit, d.doc, d.default_text].map(|p| {
            // SAFETY: caller contract: each string is NUL-terminated or null.
            unsafe { owned(p) }
        });
        Self {
            name,
            kind: ParamKind::from_code(d.kind),
            kind_code: d.kind,
            required: d.flags & FL_PARAM_REQUIRED != 0,
            unit,
            doc,
            min: d.min,
            max: d.max,
            min_exclusive: d.flags & FL_PARAM_MIN_EXCLUSIVE != 0,
            max_exclusive: d.flags & FL_PARAM_MAX_EXCLUSIVE != 0,
            default_number: d.default_number,
            default_text: (!d.default_text.is_null()).then_some(default_text),
            default_array,
        }
    }

    /// The default value, `None` for a required parameter or one without a default.
    pub fn default_value(&self) -> Option<ParamValue> {
        if self.required {
            return None;
        }
        let number = (!self.default_number.is_nan()).then_some(self.default_number);
        match self.kind? {
            ParamKind::Number | ParamKind::PerJoint => number.map(ParamValue::Number),
            ParamKind::Bool => number.map(|x| ParamValue::Bool(x != 0.0)),
            ParamKind::Text => self.default_text.clone().map(ParamValue::Text),
            ParamKind::Numbers => self.default_array.clone().map(ParamValue::Numbers),
            ParamKind::NumberOrArray => match &self.default_array {
                Some(v) => Some(ParamValue::Numbers(v.clone())),
                None => number.map(ParamValue::Number),
            },
        }
    }

    /// The range in words: "in [0, 10]", "> 0", "" for none.
    pub fn range_text(&self) -> String {
        let (lo, hi) = (self.min > f64::NEG_INFINITY, self.max < f64::INFINITY);
        let (open, close) = (
            if self.min_exclusive { "(" } else { "[" },
            if self.max_exclusive { ")" } else { "]" },
        );
        match (lo, hi) {
            (true, true) => format!("in {open}{}, {}{close}", self.min, self.max),
            (true, false) => format!(
                "{} {}",
                if self.min_exclusive { ">" } else { ">=" },
                self.min
            ),
            (false, true) => format!(
                "{} {}",
                if self.max_exclusive { "<" } else { "<=" },
                self.max
            ),
            (false, false) => String::new(),
        }
    }

    /// Whether `x` lies inside the bounds.
    fn in_range(&self, x: f64) -> bool {
        let above = if self.min_exclusive {
            x > self.min
        } else {
            x >= self.min
        };
        let below = if self.max_exclusive {
            x < self.max
        } else {
            x <= self.max
        };
        above && below
    }

    /// Checks a scene value against the declaration: its kind, then every number against the
    /// bounds. The error reads "expected a number > 0, found -1".
    pub fn check(&self, value: &ParamValue) -> Result<(), String> {
        let Some(kind) = self.kind else {
            return Err(format!(
                "declared with an unknown kind code {}",
                self.kind_code
            ));
        };
        if !kind.admits(value) {
            return Err(format!(
                "expected {}, found {}",
                kind.describe(),
                value.describe()
            ));
        }
        let numbers: &[f64] = match value {
            ParamValue::Number(x) => std::slice::from_ref(x),
            ParamValue::Numbers(v) => v,
            ParamValue::Bool(_) | ParamValue::Text(_) => &[],
        };
        match numbers.iter().position(|x| !self.in_range(*x)) {
            None => Ok(()),
            Some(i) => {
                let at = if numbers.len() > 1 || matches!(value, ParamValue::Numbers(_)) {
                    format!(" (element {i})")
                } else {
                    String::new()
                };
                Err(format!(
                    "expected a value {}, found {}{at}",
                    self.range_text(),
                    numbers[i]
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declarations_read_back_and_check_values() {
        let kp = ParamSpec::number(c"kp", c"N/m", 5.0, c"stiffness").above(0.0);
        let view = kp.view();
        assert_eq!(view.name, "kp");
        assert_eq!(view.default_value(), Some(ParamValue::Number(5.0)));
        assert!(view.check(&ParamValue::Number(1.0)).is_ok());
        let e = view.check(&ParamValue::Number(0.0)).unwrap_err();
        assert_eq!(e, "expected a value > 0, found 0");
        let e = view.check(&ParamValue::Bool(true)).unwrap_err();
        assert_eq!(e, "expected a number, found a boolean");
        let gains = ParamSpec::per_joint(c"kd", c"", 1.0, c"").range(0.0, 10.0);
        let view = gains.view();
        assert!(view.check(&ParamValue::Number(3.0)).is_ok());
        let e = view
            .check(&ParamValue::Numbers(vec![1.0, 11.0]))
            .unwrap_err();
        assert_eq!(e, "expected a value in [0, 10], found 11 (element 1)");
        let req = ParamSpec::number(c"m", c"kg", 1.0, c"").required();
        assert_eq!(req.default_value(), None);
        assert!(req.view().required);
        let axis = ParamSpec::numbers(c"axis", c"", &[0.0, 0.0, 1.0], c"");
        assert_eq!(
            axis.default_value(),
            Some(ParamValue::Numbers(vec![0.0, 0.0, 1.0]))
        );
        assert_eq!(ParamSpec::optional_text(c"path", c"").default_value(), None);
        assert_eq!(ParamSpec::optional_flag(c"ff", c"").default_value(), None);
        let gains = ParamSpec::number_or_array(c"k", c"N/m", 4.0, c"").at_least(0.0);
        assert_eq!(gains.kind(), Some(ParamKind::NumberOrArray));
        assert_eq!(gains.default_value(), Some(ParamValue::Number(4.0)));
        let view = gains.view();
        assert!(view.check(&ParamValue::Numbers(vec![1.0; 5])).is_ok());
        assert!(view.check(&ParamValue::Number(-1.0)).is_err());
        assert!(view.check(&ParamValue::Text("x".into())).is_err());
        let windows = ParamSpec::number_or_array_of(c"w", c"", &[5.0, 3.0], c"");
        assert_eq!(
            windows.default_value(),
            Some(ParamValue::Numbers(vec![5.0, 3.0]))
        );
        assert_eq!(
            ParamSpec::flag(c"on", true, c"").default_value(),
            Some(ParamValue::Bool(true))
        );
    }
}
