//! Errors of the URDF loader: every message names the file, the line where it applies, the
//! element and what is wrong.

use std::fmt;
use std::path::PathBuf;
use thiserror::Error;

/// Where in a URDF file a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The URDF file (as given by the caller).
    pub file: PathBuf,
    /// 1-based line number of the offending element, if known.
    pub line: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}", self.file.display()),
            None => write!(f, "{}", self.file.display()),
        }
    }
}

/// Everything that can go wrong while loading a robot model.
#[derive(Debug, Error)]
pub enum ModelError {
    /// The URDF file could not be read.
    #[error("{}: cannot read the URDF file: {error}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// What is wrong with it (not a regular file, too large, an OS error).
        error: forcelab_files::FileError,
    },
    /// The XML is malformed or urdf-rs rejected its structure.
    #[error("{loc}: malformed URDF: {message}")]
    Xml {
        /// Where.
        loc: Location,
        /// The parser's message.
        message: String,
    },
    /// An element or attribute is missing, repeated, unknown where a known one belongs, or not
    /// the number(s) it must be.
    #[error("{loc}: {element}: {problem}")]
    Malformed {
        /// Where (the line of the element).
        loc: Location,
        /// The element as written, with the attribute at fault, and whose it is:
        /// `<limit effort="abc"> of joint "j2"`.
        element: String,
        /// What is wrong, in words: `effort is not a number`.
        problem: String,
    },
    /// A joint type forcelab cannot simulate (floating, planar, spherical, misspelt, ...).
    #[error(
        "{loc}: joint \"{joint}\" has unsupported type \"{kind}\"; \
         supported types are revolute, continuous, prismatic and fixed"
    )]
    UnsupportedJoint {
        /// Where.
        loc: Location,
        /// Joint name.
        joint: String,
        /// The type as written.
        kind: String,
    },
    /// A link moved by a joint has no `<inertial>`.
    #[error(
        "{loc}: link \"{link}\" has no <inertial>; a link moved by joint \"{joint}\" \
         needs a mass and inertia"
    )]
    MissingInertial {
        /// Where.
        loc: Location,
        /// Link name.
        link: String,
        /// The moving joint whose child the link is.
        joint: String,
    },
    /// The joint-space mass matrix at the start pose is singular along a joint: the moving
    /// links without mass (see [`ModelError::MissingInertial`]) carry nothing the links beyond
    /// them make up for in that direction.
    #[error(
        "{loc}: joint \"{joint}\" moves no mass in some direction at the start pose (0 clamped \
         into the joint limits): the joint-space mass matrix is singular there; the moving links \
         without mass are {massless}: give them an <inertial>"
    )]
    SingularMassMatrix {
        /// Where (the joint's line).
        loc: Location,
        /// The joint along which the matrix is singular.
        joint: String,
        /// The moving links without mass, quoted and comma-separated.
        massless: String,
    },
    /// A link the scene makes a contact link (`robot.contact_links`) lost a malformed
    /// `<collision>`, which the loader skips for other links.
    #[error(
        "{loc}: link \"{link}\" is one of the scene's contact links (robot.contact_links), \
         whose contact depends on its <collision>, and that <collision> cannot be read: {reason}"
    )]
    ContactCollision {
        /// Where (the line of the element at fault).
        loc: Location,
        /// The contact link.
        link: String,
        /// What is wrong, as the loader's warning says it.
        reason: String,
    },
    /// A link's mass is zero, negative or not finite.
    #[error("{loc}: link \"{link}\" has mass {mass_kg} kg; the mass must be positive and finite")]
    NonPositiveMass {
        /// Where.
        loc: Location,
        /// Link name.
        link: String,
        /// The mass as written, kg.
        mass_kg: f64,
    },
    /// A link's inertia tensor is not that of a real rigid body.
    #[error("{loc}: link \"{link}\" has a physically invalid inertia: {reason}")]
    InvalidInertia {
        /// Where.
        loc: Location,
        /// Link name.
        link: String,
        /// What is wrong (eigenvalues, triangle inequality, non-finite entries).
        reason: String,
    },
    /// A joint's axis is zero or not finite.
    #[error("{loc}: joint \"{joint}\" has axis {axis:?}, which cannot be normalised")]
    BadAxis {
        /// Where.
        loc: Location,
        /// Joint name.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A joint names a link that does not exist.
    #[error("{loc}: joint \"{joint}\" names {role} link \"{link}\", which is not defined")]
    UnknownLink {
        /// Where.
        loc: Location,
        /// Joint name.
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The missing link name.
        link: String,
    },
    /// Two links or two joints share a name.
    #[error("{loc}: {element} name \"{name}\" is used more than once")]
    DuplicateName {
        /// Where (the second occurrence).
        loc: Location,
        /// `"link"` or `"joint"`.
        element: &'static str,
        /// The name.
        name: String,
    },
    /// A link is the child of more than one joint.
    #[error("{loc}: link \"{link}\" is the child of joints \"{first}\" and \"{second}\"; URDF needs a tree")]
    MultipleParents {
        /// Where (the second joint).
        loc: Location,
        /// Link name.
        link: String,
        /// The first parent joint.
        first: String,
        /// The second parent joint.
        second: String,
    },
    /// There is not exactly one root link, or the joints form a cycle.
    #[error("{loc}: {detail}")]
    Tree {
        /// Where (the file).
        loc: Location,
        /// What is wrong with the tree.
        detail: String,
    },
    /// A mesh file was not found.
    #[error("{loc}: link \"{link}\" uses mesh \"{filename}\", which was not found; tried: {}", fmt_paths(.tried))]
    MissingMesh {
        /// Where.
        loc: Location,
        /// Link name.
        link: String,
        /// The filename as written.
        filename: String,
        /// Every path that was tried.
        tried: Vec<PathBuf>,
    },
    /// A value that must be finite (or a shape this loader does not support) was found.
    #[error("{loc}: {element} \"{name}\": {what}")]
    InvalidValue {
        /// Where.
        loc: Location,
        /// `"link"` or `"joint"`.
        element: &'static str,
        /// Element name.
        name: String,
        /// What is wrong.
        what: String,
    },
}

fn fmt_paths(paths: &[PathBuf]) -> String {
    if paths.is_empty() {
        return "nothing (LoadOptions::package_paths is empty)".to_owned();
    }
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    names.join(", ")
}
