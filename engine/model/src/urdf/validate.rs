//! Checks every element and attribute of the raw URDF that urdf-rs reads, before it reads them,
//! so that each problem is ours, in words, with its line:
//! `robot.urdf:42: <limit effort="abc"> of joint "j2": effort is not a number`.
//!
//! Required elements (a `<link>` or `<joint>` and what the physics reads from it: `<inertial>`,
//! `<origin>`, `<axis>`, `<limit>`, `<dynamics>`, `<mimic>`) are errors when malformed. Optional
//! ones (a `<visual>` or `<collision>`, a `<material>`, `<calibration>`,
//! `<safety_controller>`) are skipped with a warning: their byte ranges are blanked from the text
//! urdf-rs reads. A value out of range (a NaN or non-positive size) is an error even there.

use super::scan::RawElement;
use super::{MAX_INERTIA_KG_M2, MAX_JOINT_DYNAMICS, MAX_MASS_KG};
use crate::error::{Location, ModelError};
use std::ops::Range;
use std::path::Path;

/// Largest geometry size (box side, radius, length) and mesh scale accepted, m.
pub(crate) const MAX_SIZE_M: f64 = 1e3;

/// What the check found besides errors: the optional elements to skip.
#[derive(Debug, Default)]
pub(crate) struct Checked {
    /// Byte ranges of the skipped elements.
    pub skipped: Vec<Range<usize>>,
    /// (line, message) of each warning.
    pub warnings: Vec<(usize, String)>,
    /// (link, line, message) of each skipped `<collision>`: a contact link needs its own.
    pub skipped_collisions: Vec<(String, usize, String)>,
}

impl Checked {
    /// Skips the optional element `el` (called `what` in the warning) when `result` found a
    /// problem that is not fatal, and returns the warning's (line, message); passes a fatal one
    /// on.
    fn optional(
        &mut self,
        el: &RawElement,
        what: &str,
        result: Check,
    ) -> Result<Option<(usize, String)>, Issue> {
        match result {
            Err(issue) if !issue.fatal => {
                self.skipped.push(el.start..el.end);
                let message = format!(
                    "{}: {}; {what} on line {} is skipped",
                    issue.element, issue.problem, el.line
                );
                self.warnings.push((issue.line, message.clone()));
                Ok(Some((issue.line, message)))
            }
            Err(issue) => Err(issue),
            Ok(()) => Ok(None),
        }
    }
}

/// A problem at an element.
#[derive(Debug)]
pub(crate) struct Issue {
    /// Line of the element.
    line: usize,
    /// The element as written, with the attribute at fault and whose it is.
    element: String,
    /// What is wrong.
    problem: String,
    /// A value out of range (NaN, a negative size): an error even in an optional element.
    fatal: bool,
}

impl Issue {
    fn into_error(self, path: &Path) -> ModelError {
        ModelError::Malformed {
            loc: Location {
                file: path.to_path_buf(),
                line: Some(self.line),
            },
            element: self.element,
            problem: self.problem,
        }
    }
}

type Check = Result<(), Issue>;

/// The URDF version of `<robot version="…">` (1.0 when absent or malformed, like urdfdom and
/// urdf-rs); some attributes are read only from a version on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Version(u32, u32);

impl Version {
    fn of(root: &RawElement) -> Self {
        root.attr("version")
            .and_then(|v| {
                let (major, minor) = v.trim().split_once('.')?;
                Some(Self(major.parse().ok()?, minor.parse().ok()?))
            })
            .unwrap_or(Self(1, 0))
    }
}

/// Checks the tree under `root`; the first malformed required element is the error.
pub(crate) fn check(path: &Path, root: &RawElement) -> Result<Checked, ModelError> {
    let mut c = Checked::default();
    let at = At { el: root, of: "" };
    if root.name != "robot" {
        let problem = "the root element of a URDF is <robot>";
        return Err(at.issue(None, problem).into_error(path));
    }
    if root.child("link").is_none() {
        let xacro = root.attrs.iter().any(|(k, _)| k.starts_with("xmlns:xacro"))
            || root.children.iter().any(|c| c.name.starts_with("xacro:"));
        let hint = match xacro {
            true => "; it is a xacro file: run xacro on it first to make the URDF",
            false => "",
        };
        return Err(ModelError::Tree {
            loc: Location {
                file: path.to_path_buf(),
                line: Some(root.line),
            },
            detail: format!("the URDF has no <link>{hint}"),
        });
    }
    let version = Version::of(root);
    for el in &root.children {
        let result = match el.name.as_str() {
            "link" => link(el, &mut c),
            "joint" => {
                joint_type(path, el)?;
                joint(el, version, &mut c)
            }
            "material" => {
                let r = material(el, "");
                c.optional(el, "that <material>", r).map(|_| ())
            }
            _ => Ok(()),
        };
        result.map_err(|issue| issue.into_error(path))?;
    }
    Ok(c)
}

/// An element being checked and whose it is (` of joint "j2"`).
struct At<'a> {
    el: &'a RawElement,
    of: &'a str,
}

impl<'a> At<'a> {
    fn issue(&self, attr: Option<&str>, problem: impl Into<String>) -> Issue {
        // The attribute at fault, or else the element's name.
        let shown = attr
            .or(Some("name"))
            .and_then(|a| self.el.attr(a).map(|v| (a, v)));
        let tag = match shown {
            Some((a, v)) => format!("<{} {a}=\"{}\">", self.el.name, clip(v)),
            None => format!("<{}>", self.el.name),
        };
        let mut problem = problem.into();
        if shown.is_some_and(|(_, v)| v.contains("${") || v.contains("$(")) {
            problem.push_str(" (it is a xacro expression: run xacro on the file first)");
        }
        Issue {
            line: self.el.line,
            element: format!("{tag}{}", self.of),
            problem,
            fatal: false,
        }
    }

    fn fatal(&self, attr: &str, problem: String) -> Issue {
        Issue {
            fatal: true,
            ..self.issue(Some(attr), problem)
        }
    }

    /// Each attribute at most once.
    fn unique_attrs(&self) -> Check {
        let attrs = &self.el.attrs;
        for (i, (key, _)) in attrs.iter().enumerate() {
            if attrs[..i].iter().any(|(k, _)| k == key) {
                return Err(self.issue(None, format!("the attribute {key} is given twice")));
            }
        }
        Ok(())
    }

    /// The value of a required attribute.
    fn required(&self, attr: &str) -> Result<&'a str, Issue> {
        self.el
            .attr(attr)
            .ok_or_else(|| self.issue(None, format!("the {attr} attribute is missing")))
    }

    /// An optional attribute that must be one number.
    fn number(&self, attr: &str) -> Result<Option<f64>, Issue> {
        let Some(v) = self.el.attr(attr) else {
            return Ok(None);
        };
        match v.trim().parse::<f64>() {
            Ok(x) => Ok(Some(x)),
            Err(_) => Err(self.issue(Some(attr), format!("{attr} is not a number"))),
        }
    }

    /// A required attribute that must be one number.
    fn required_number(&self, attr: &str) -> Result<f64, Issue> {
        self.required(attr)?;
        self.number(attr)?
            .ok_or_else(|| self.issue(None, format!("the {attr} attribute is missing")))
    }

    /// An optional attribute that must be `n` numbers separated by spaces.
    fn numbers(&self, attr: &str, n: usize) -> Result<Option<Vec<f64>>, Issue> {
        let Some(v) = self.el.attr(attr) else {
            return Ok(None);
        };
        let parsed: Result<Vec<f64>, _> = v.split_whitespace().map(str::parse::<f64>).collect();
        match parsed {
            Ok(values) if values.len() == n => Ok(Some(values)),
            Ok(values) => Err(self.issue(
                Some(attr),
                format!("{attr} has {} numbers; it needs {n}", values.len()),
            )),
            Err(_) => Err(self.issue(
                Some(attr),
                format!("{attr} is not {n} numbers separated by spaces"),
            )),
        }
    }

    /// The child called `name`, if any; more than one is an issue.
    fn one(&self, name: &str) -> Result<Option<&'a RawElement>, Issue> {
        let mut found = self.el.children.iter().filter(|c| c.name == name);
        let first = found.next();
        if found.next().is_some() {
            return Err(self.issue(None, format!("it has more than one <{name}>")));
        }
        Ok(first)
    }

    /// The one child called `name`.
    fn exactly_one(&self, name: &str) -> Result<&'a RawElement, Issue> {
        self.one(name)?
            .ok_or_else(|| self.issue(None, format!("it has no <{name}>")))
    }
}

/// `v` for a message: shortest form, with an exponent when very large or small (`1e308`).
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// At most 40 characters of a value, for a message.
fn clip(v: &str) -> String {
    match v.char_indices().nth(40) {
        Some((at, _)) => format!("{}…", &v[..at]),
        None => v.to_owned(),
    }
}

/// `<link>`: a name, at most one valid `<inertial>`; malformed visuals and collisions skipped.
fn link(el: &RawElement, c: &mut Checked) -> Check {
    let at = At { el, of: "" };
    at.unique_attrs()?;
    let name = at.required("name")?;
    let of = format!(" of link \"{name}\"");
    if let Some(inertial) = at.one("inertial")? {
        check_inertial(inertial, &of)?;
    }
    let (visual_of, collision_of) = (
        format!(" in a <visual>{of}"),
        format!(" in a <collision>{of}"),
    );
    for v in el.children_named("visual") {
        let r = visual(v, &visual_of, c);
        c.optional(v, "that <visual>", r)?;
    }
    for v in el.children_named("collision") {
        let r = collision(v, &collision_of);
        if let Some((line, message)) = c.optional(v, "that <collision>", r)? {
            c.skipped_collisions.push((name.to_owned(), line, message));
        }
    }
    Ok(())
}

/// `<inertial>`: an optional `<origin>`, one `<mass value>` and one `<inertia>` of six numbers.
fn check_inertial(el: &RawElement, of: &str) -> Check {
    let at = At { el, of };
    at.unique_attrs()?;
    if let Some(o) = at.one("origin")? {
        origin(o, of, Version(1, 0))?;
    }
    let mass = At {
        el: at.exactly_one("mass")?,
        of,
    };
    let m = mass.required_number("value")?;
    let problem = if !m.is_finite() {
        Some("is not finite".to_owned())
    } else if m < 0.0 {
        Some("is negative".to_owned())
    } else if m > MAX_MASS_KG {
        Some(format!(
            "exceeds {MAX_MASS_KG:e} kg, the largest mass accepted"
        ))
    } else {
        None
    };
    if let Some(problem) = problem {
        return Err(mass.issue(Some("value"), format!("value {} kg {problem}", num(m))));
    }
    let inertia = At {
        el: at.exactly_one("inertia")?,
        of,
    };
    inertia.unique_attrs()?;
    for attr in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
        let v = inertia.required_number(attr)?;
        let problem = if !v.is_finite() {
            "is not finite".to_owned()
        } else if v.abs() > MAX_INERTIA_KG_M2 {
            format!("exceeds {MAX_INERTIA_KG_M2:e} kg·m² in magnitude, the largest accepted")
        } else {
            continue;
        };
        let what = format!("{attr} {} kg·m² {problem}", num(v));
        return Err(inertia.issue(Some(attr), what));
    }
    Ok(())
}

/// `<origin xyz rpy>` (and `quat_xyzw` from URDF 1.1 on).
fn origin(el: &RawElement, of: &str, version: Version) -> Check {
    let at = At { el, of };
    at.unique_attrs()?;
    at.numbers("xyz", 3)?;
    at.numbers("rpy", 3)?;
    if version >= Version(1, 1) && at.numbers("quat_xyzw", 4)?.is_some() && el.attr("rpy").is_some()
    {
        return Err(at.issue(None, "both rpy and quat_xyzw are given; give one"));
    }
    Ok(())
}

/// `<visual>`: an optional `<origin>`, one valid `<geometry>`; a malformed `<material>` is
/// skipped on its own.
fn visual(el: &RawElement, of: &str, c: &mut Checked) -> Check {
    collision(el, of)?;
    if let Some(m) = (At { el, of }).one("material")? {
        let r = material(m, of);
        c.optional(m, "that <material>", r)?;
    }
    Ok(())
}

/// `<collision>` (and the shape part of a `<visual>`).
fn collision(el: &RawElement, of: &str) -> Check {
    let at = At { el, of };
    at.unique_attrs()?;
    if let Some(o) = at.one("origin")? {
        origin(o, of, Version(1, 0))?;
    }
    geometry(at.exactly_one("geometry")?, of)
}

/// `<geometry>`: exactly one shape with its sizes, each finite, positive and at most
/// [`MAX_SIZE_M`]; a mesh has a filename and an optional scale (finite, non-zero, at most
/// [`MAX_SIZE_M`] in magnitude; negative mirrors).
fn geometry(el: &RawElement, of: &str) -> Check {
    let at = At { el, of };
    let shape = match el.children.as_slice() {
        [shape] => shape,
        [] => return Err(at.issue(None, "it has no shape (box, cylinder, sphere or mesh)")),
        more => {
            return Err(at.issue(
                None,
                format!("it has {} shapes; one is allowed", more.len()),
            ))
        }
    };
    let at = At { el: shape, of };
    at.unique_attrs()?;
    let size = |attr: &str, v: f64| -> Check {
        if v.is_finite() && v > 0.0 && v <= MAX_SIZE_M {
            return Ok(());
        }
        let what = format!(
            "{attr} {} must be finite, positive and at most {MAX_SIZE_M:e} m",
            num(v)
        );
        Err(at.fatal(attr, what))
    };
    match shape.name.as_str() {
        "box" => {
            at.required("size")?;
            for v in at.numbers("size", 3)?.unwrap_or_default() {
                size("size", v)?;
            }
        }
        "cylinder" | "capsule" => {
            size("radius", at.required_number("radius")?)?;
            size("length", at.required_number("length")?)?;
        }
        "sphere" => size("radius", at.required_number("radius")?)?,
        "mesh" => {
            if at.required("filename")?.trim().is_empty() {
                return Err(at.issue(Some("filename"), "filename is empty"));
            }
            for v in at.numbers("scale", 3)?.unwrap_or_default() {
                if !(v.is_finite() && v != 0.0 && v.abs() <= MAX_SIZE_M) {
                    let what = format!(
                        "scale {} must be finite, non-zero and at most {MAX_SIZE_M:e} in magnitude",
                        num(v)
                    );
                    return Err(at.fatal("scale", what));
                }
            }
        }
        other => {
            let what = format!("<{other}> is not a shape (box, cylinder, sphere, capsule or mesh)");
            return Err(At { el, of }.issue(None, what));
        }
    }
    Ok(())
}

/// `<material name>` with an optional `<color rgba>` and `<texture filename>`.
fn material(el: &RawElement, of: &str) -> Check {
    let at = At { el, of };
    at.unique_attrs()?;
    at.required("name")?;
    if let Some(color) = at.one("color")? {
        let color = At { el: color, of };
        color.required("rgba")?;
        color.numbers("rgba", 4)?;
    }
    if let Some(texture) = at.one("texture")? {
        At { el: texture, of }.required("filename")?;
    }
    Ok(())
}

/// Joint types forcelab simulates.
const JOINT_TYPES: [&str; 4] = ["revolute", "continuous", "prismatic", "fixed"];

/// A joint's `type`: present, and one forcelab can simulate.
fn joint_type(path: &Path, el: &RawElement) -> Result<(), ModelError> {
    let name = el.attr("name").unwrap_or("");
    let loc = Location {
        file: path.to_path_buf(),
        line: Some(el.line),
    };
    match el.attr("type") {
        None => Err(ModelError::Malformed {
            loc,
            element: format!("<joint name=\"{}\">", clip(name)),
            problem: "the type attribute is missing".to_owned(),
        }),
        Some(kind) if !JOINT_TYPES.contains(&kind) => Err(ModelError::UnsupportedJoint {
            loc,
            joint: name.to_owned(),
            kind: kind.to_owned(),
        }),
        Some(_) => Ok(()),
    }
}

/// `<joint>`: a name, one `<parent link>` and `<child link>`, and valid optional `<origin>`,
/// `<axis>`, `<limit>`, `<dynamics>` and `<mimic>`; a malformed `<calibration>` or
/// `<safety_controller>` (which forcelab does not use) is skipped.
fn joint(el: &RawElement, version: Version, c: &mut Checked) -> Check {
    let at = At { el, of: "" };
    at.unique_attrs()?;
    let name = at.required("name")?;
    if name.trim().is_empty() {
        return Err(at.issue(Some("name"), "the name is empty"));
    }
    let of = format!(" of joint \"{name}\"");
    for role in ["parent", "child"] {
        let link = At {
            el: at.exactly_one(role)?,
            of: &of,
        };
        link.unique_attrs()?;
        link.required("link")?;
    }
    if let Some(o) = at.one("origin")? {
        origin(o, &of, version)?;
    }
    if let Some(axis) = at.one("axis")? {
        let axis = At { el: axis, of: &of };
        axis.unique_attrs()?;
        axis.required("xyz")?;
        axis.numbers("xyz", 3)?;
    }
    let kind = el.attr("type").unwrap_or("");
    if let Some(l) = at.one("limit")? {
        limit(l, &of, version, kind)?;
    }
    if let Some(d) = at.one("dynamics")? {
        numbers_only(d, &of, &["damping", "friction"])?;
        let d = At { el: d, of: &of };
        for attr in ["damping", "friction"] {
            match d.number(attr)? {
                Some(v) if !(v.is_finite() && (0.0..=MAX_JOINT_DYNAMICS).contains(&v)) => {
                    let what = format!(
                        "{attr} {} must be finite, ≥ 0 and at most {MAX_JOINT_DYNAMICS:e}",
                        num(v)
                    );
                    return Err(d.issue(Some(attr), what));
                }
                _ => {}
            }
        }
    }
    if let Some(m) = at.one("mimic")? {
        numbers_only(m, &of, &["multiplier", "offset"])?;
        At { el: m, of: &of }.required("joint")?;
    }
    if let Some(cal) = at.one("calibration")? {
        let r = numbers_only(cal, &of, &["rising", "falling"]);
        c.optional(cal, "that <calibration>", r)?;
    }
    if let Some(s) = at.one("safety_controller")? {
        let attrs = [
            "soft_lower_limit",
            "soft_upper_limit",
            "k_position",
            "k_velocity",
        ];
        let r = numbers_only(s, &of, &attrs).and_then(|()| {
            At { el: s, of: &of }.required("k_velocity")?;
            Ok(())
        });
        c.optional(s, "that <safety_controller>", r)?;
    }
    Ok(())
}

/// Each attribute of `attrs` that `el` has is one number.
fn numbers_only(el: &RawElement, of: &str, attrs: &[&str]) -> Check {
    let at = At { el, of };
    at.unique_attrs()?;
    for attr in attrs {
        at.number(attr)?;
    }
    Ok(())
}

/// `<limit>`: numbers, none NaN; effort and velocity (and the URDF 1.2 acceleration,
/// deceleration and jerk) not negative; lower not above upper on a revolute or prismatic joint
/// (or on any joint from URDF 1.2 on, as urdf-rs checks).
fn limit(el: &RawElement, of: &str, version: Version, kind: &str) -> Check {
    let at = At { el, of };
    at.unique_attrs()?;
    let since_1_2 = ["acceleration", "deceleration", "jerk"];
    let checked = version >= Version(1, 2);
    let value = |attr: &str| -> Result<Option<f64>, Issue> {
        let v = at.number(attr)?;
        if v.is_some_and(f64::is_nan) {
            return Err(at.issue(Some(attr), format!("{attr} is NaN")));
        }
        Ok(v)
    };
    let (lower, upper) = (value("lower")?, value("upper")?);
    let rates = ["effort", "velocity"]
        .into_iter()
        .chain(since_1_2.into_iter().filter(|_| checked));
    for attr in rates {
        if let Some(v) = value(attr)?.filter(|v| *v < 0.0) {
            let what = format!("{attr} {v} is negative (0 or none means unlimited)");
            return Err(at.issue(Some(attr), what));
        }
    }
    let ordered = checked || matches!(kind, "revolute" | "prismatic");
    if let (Some(lo), Some(hi), true) = (lower, upper, ordered) {
        if hi < lo {
            let what = format!("upper {hi} is below lower {lo}");
            return Err(at.issue(Some("upper"), what));
        }
    }
    Ok(())
}
