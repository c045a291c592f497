//! URDF loader: urdf-rs for the values, a raw-text scan for line numbers and for what urdf-rs
//! silently defaults (a missing `<axis>`, `<inertial>` or `<limit>` attribute).
//!
//! Published files load as Pinocchio and MuJoCo load them, with a warning for each thing taken
//! on trust (each naming the file, line and element):
//!
//! - Inertias are taken as written; nothing is recomputed from geometry. Principal moments
//!   negative by rounding noise ([`NOISE_RELATIVE`] of the largest, or [`NOISE_ABSOLUTE_KG_M2`])
//!   are zero. A link welded by fixed joints is checked as part of the merged body it becomes
//!   (MuJoCo's `fusestatic`): its own unphysical inertia is a warning when the merged body is
//!   physical, an error when it is not. A moving link without mass is accepted when the
//!   joint-space mass matrix at the start pose (0 clamped into the limits) is positive
//!   definite, with a placeholder mass the physics engine needs ([`PLACEHOLDER_FRACTION`] of
//!   what it moves); an error naming the joint otherwise. The rules are in `mass.rs`.
//! - A `<mimic>` on a fixed joint is ignored.
//! - A malformed optional element (a `<visual>`, a `<collision>`, a `<material>`) is skipped;
//!   the skipped collisions are listed per link in [`LoadedModel::skipped_collisions`], so that
//!   the caller can refuse a link whose contact depends on one
//!   ([`LoadedModel::check_contact_links`]).
//! - Joint limits are kept as written; where a scene gives no start, the runtime starts at
//!   [`RobotModel::zero_clamped_q`].

mod bodies;
mod mass;
mod mesh_file;
mod mimic;
mod residual;
mod scan;
#[cfg(test)]
mod tests;
mod validate;

use crate::error::{Location, ModelError};
use crate::robot::{Geometry, Joint, JointKind, Link, RobotModel, Shape};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use scan::RawElement;
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

pub use mass::{
    MASS_MATRIX_TOLERANCE, MIN_PLACEHOLDER_KG, NOISE_ABSOLUTE_KG_M2, NOISE_RELATIVE,
    PLACEHOLDER_FRACTION, PLACEHOLDER_RADIUS_M, POINT_MASS_RADIUS_M, TRIANGLE_TOLERANCE,
};

/// How to resolve file references in a URDF.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// Directories searched for `package://pkg/rest`, looked up as `<dir>/pkg/rest` in order.
    pub package_paths: Vec<PathBuf>,
    /// Repair a link inertia that violates the triangle inequality by more than
    /// [`TRIANGLE_TOLERANCE`] (the scene's `robot.balance_inertia`, like MuJoCo's
    /// `balanceinertia`): the two smaller principal moments are raised equally until the
    /// largest equals their sum, with a warning saying by how much. Off: such a link is an error
    /// when a moving joint moves it; a welded link's is judged with the merged body it becomes
    /// (a warning when that body is physical).
    pub balance_inertia: bool,
}

/// A loaded robot and the non-fatal problems found on the way.
#[derive(Debug, Clone)]
pub struct LoadedModel {
    /// The robot.
    pub model: RobotModel,
    /// Human-readable warnings, each naming the file, line and element.
    pub warnings: Vec<String>,
    /// The `<collision>` elements left out (malformed, or a shape forcelab lacks), each also a
    /// warning: fatal for a link the scene makes a contact link ([`Self::check_contact_links`]).
    pub skipped_collisions: Vec<SkippedCollision>,
}

/// A `<collision>` the loader left out, with where and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SkippedCollision {
    /// The link it belongs to.
    pub link: String,
    /// Where: the line of the element at fault.
    pub loc: Location,
    /// Why, as the warning says it.
    pub reason: String,
}

impl LoadedModel {
    /// Checks that no link of `contact_links` lost a `<collision>`: the contact depends on it.
    /// The error is at the skipped element's line.
    pub fn check_contact_links(&self, contact_links: &[String]) -> Result<(), ModelError> {
        let lost = self
            .skipped_collisions
            .iter()
            .find(|s| contact_links.contains(&s.link));
        match lost {
            None => Ok(()),
            Some(s) => Err(ModelError::ContactCollision {
                loc: s.loc.clone(),
                link: s.link.clone(),
                reason: s.reason.clone(),
            }),
        }
    }
}

/// Reads and loads the URDF file at `path` (a regular file of at most
/// [`forcelab_files::Cap::URDF`], 64 MiB).
pub fn load_urdf(path: &Path, opts: &LoadOptions) -> Result<LoadedModel, ModelError> {
    let text = forcelab_files::read_text(path, forcelab_files::Cap::URDF).map_err(|error| {
        ModelError::Io {
            file: path.to_path_buf(),
            error,
        }
    })?;
    parse_urdf(&text, path, opts)
}

/// Loads a URDF from `text`; `path` is used in messages and to resolve relative mesh paths.
///
/// The raw scan finds every element with its line; `validate` checks each attribute urdf-rs
/// will read (so a problem is reported in words, with its line) and picks the malformed optional
/// elements to skip; urdf-rs then reads the text with those, and all text content and comments,
/// blanked (lines unchanged).
pub fn parse_urdf(text: &str, path: &Path, opts: &LoadOptions) -> Result<LoadedModel, ModelError> {
    let scanned = scan::scan(text).map_err(|e| xml_error(path, e.line, &e.message))?;
    let root = &scanned.root;
    let checked = validate::check(path, root)?;
    let blanked = blank(text, scanned.ignorable.iter().chain(&checked.skipped));
    let robot = urdf_rs::read_from_string(&patch_missing_velocity(&blanked, root))
        .map_err(|e| residual::explain(path, &blanked, root, &e.to_string()))?;
    let mut builder = Builder::new(path, opts, root, &checked.skipped, &robot)?;
    for (line, message) in checked.warnings {
        builder.warn(Some(line), message);
    }
    for (link, line, reason) in checked.skipped_collisions {
        builder.skipped_collisions.push(SkippedCollision {
            link,
            loc: builder.loc(Some(line)),
            reason,
        });
    }
    builder.build()
}

/// `text` with the bytes of `ranges` replaced by spaces (newlines kept, so lines stay put).
fn blank<'a>(text: &str, ranges: impl Iterator<Item = &'a Range<usize>>) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for r in ranges {
        for b in &mut bytes[r.clone()] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
    }
    // Each range starts at `<` or after `>` and ends after `>` or before `<`: whole characters.
    String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

/// A malformed-XML error at `line`.
fn xml_error(path: &Path, line: Option<usize>, message: &str) -> ModelError {
    ModelError::Xml {
        loc: Location {
            file: path.to_path_buf(),
            line,
        },
        message: message.to_owned(),
    }
}

/// Top-level children of `<robot>` called `tag`.
fn top_level<'a>(root: &'a RawElement, tag: &'a str) -> Vec<&'a RawElement> {
    root.children_named(tag).collect()
}

/// Adds `velocity="inf"` to every `<limit>` without one: urdf-rs (before URDF 1.2) rejects a
/// missing velocity, the URDF convention here is "no limit". Inserted on the same line.
pub(crate) fn patch_missing_velocity(text: &str, root: &RawElement) -> String {
    let mut offsets: Vec<usize> = root
        .children_named("joint")
        .filter_map(|j| j.child("limit"))
        .filter(|l| l.attr("velocity").is_none())
        .map(|l| l.after_name)
        .collect();
    offsets.sort_unstable();
    let mut out = String::with_capacity(text.len() + 16 * offsets.len());
    let mut last = 0;
    for at in offsets {
        out.push_str(&text[last..at]);
        out.push_str(" velocity=\"inf\"");
        last = at;
    }
    out.push_str(&text[last..]);
    out
}

/// Rotation from URDF roll-pitch-yaw (fixed axes x, y, z).
fn rpy(v: &urdf_rs::Vec3) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(v[0], v[1], v[2])
}

/// Isometry from a URDF `<origin>`.
fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]), rpy(&p.rpy))
}

fn pose_is_finite(p: &urdf_rs::Pose) -> bool {
    p.xyz.iter().chain(p.rpy.iter()).all(|v| v.is_finite())
}

/// Largest link mass accepted, kg (a heavier one is a unit error, and overflows the dynamics).
const MAX_MASS_KG: f64 = 1e6;
/// Largest inertia tensor entry accepted, kg·m².
const MAX_INERTIA_KG_M2: f64 = 1e6;
/// Largest `<dynamics>` damping (N·m·s/rad or N·s/m) and friction (N·m or N) accepted.
const MAX_JOINT_DYNAMICS: f64 = 1e6;

/// State of one load: the inputs and the warnings collected so far.
struct Builder<'a> {
    path: &'a Path,
    opts: &'a LoadOptions,
    robot: &'a urdf_rs::Robot,
    raw_links: Vec<Option<&'a RawElement>>,
    raw_joints: Vec<Option<&'a RawElement>>,
    /// The `<visual>` and `<collision>` elements of each link that urdf-rs read (the skipped
    /// ones left out), when they match its lists.
    raw_shapes: Vec<Option<Shapes<'a>>>,
    link_index: HashMap<&'a str, usize>,
    warnings: Vec<String>,
    /// The skipped `<collision>` elements, by link.
    skipped_collisions: Vec<SkippedCollision>,
    /// Welded links whose own inertia is unphysical, judged with their merged body.
    deferred: Vec<mass::Deferred>,
}

/// The raw `<visual>` and `<collision>` elements of a link, in urdf-rs's order.
struct Shapes<'a> {
    visuals: Vec<&'a RawElement>,
    collisions: Vec<&'a RawElement>,
}

/// Where a geometry is: its raw element (when known), whose it is, and what it is for.
struct Site<'a> {
    raw: Option<&'a RawElement>,
    link: usize,
    visual: bool,
}

/// The tree in topological order: old link indices and old joint indices.
struct Order {
    links: Vec<usize>,
    joints: Vec<usize>,
    parent_joint: Vec<Option<usize>>,
}

impl<'a> Builder<'a> {
    fn new(
        path: &'a Path,
        opts: &'a LoadOptions,
        raw: &'a RawElement,
        skipped: &[Range<usize>],
        robot: &'a urdf_rs::Robot,
    ) -> Result<Self, ModelError> {
        let align = |raw: Vec<&'a RawElement>, n: usize| -> Vec<Option<&'a RawElement>> {
            if raw.len() == n {
                raw.into_iter().map(Some).collect()
            } else {
                vec![None; n]
            }
        };
        let raw_links = align(top_level(raw, "link"), robot.links.len());
        let kept = |link: &'a RawElement, tag: &'a str| -> Vec<&'a RawElement> {
            link.children_named(tag)
                .filter(|e| !skipped.iter().any(|r| r.start == e.start))
                .collect()
        };
        let raw_shapes = raw_links
            .iter()
            .zip(&robot.links)
            .map(|(raw, link)| {
                let shapes = Shapes {
                    visuals: kept((*raw)?, "visual"),
                    collisions: kept((*raw)?, "collision"),
                };
                let same = shapes.visuals.len() == link.visual.len()
                    && shapes.collisions.len() == link.collision.len();
                same.then_some(shapes)
            })
            .collect();
        let mut b = Builder {
            path,
            opts,
            robot,
            raw_shapes,
            raw_links,
            raw_joints: align(top_level(raw, "joint"), robot.joints.len()),
            link_index: HashMap::new(),
            warnings: Vec::new(),
            skipped_collisions: Vec::new(),
            deferred: Vec::new(),
        };
        for (i, link) in robot.links.iter().enumerate() {
            if b.link_index.insert(link.name.as_str(), i).is_some() {
                return Err(b.duplicate("link", &link.name, b.link_line(i)));
            }
        }
        let mut joint_names = HashMap::new();
        for (i, joint) in robot.joints.iter().enumerate() {
            if joint_names.insert(joint.name.as_str(), i).is_some() {
                return Err(b.duplicate("joint", &joint.name, b.joint_line(i)));
            }
        }
        Ok(b)
    }

    fn loc(&self, line: Option<usize>) -> Location {
        Location {
            file: self.path.to_path_buf(),
            line,
        }
    }

    /// The raw `<visual>` (or `<collision>`) `k` of link `i`, when known.
    fn raw_shape(&self, i: usize, visual: bool, k: usize) -> Option<&'a RawElement> {
        let shapes = self.raw_shapes[i].as_ref()?;
        let list = if visual {
            &shapes.visuals
        } else {
            &shapes.collisions
        };
        list.get(k).copied()
    }

    fn link_line(&self, i: usize) -> Option<usize> {
        self.raw_links[i].map(|r| r.line)
    }

    fn joint_line(&self, i: usize) -> Option<usize> {
        self.raw_joints[i].map(|r| r.line)
    }

    fn duplicate(&self, element: &'static str, name: &str, line: Option<usize>) -> ModelError {
        ModelError::DuplicateName {
            loc: self.loc(line),
            element,
            name: name.to_owned(),
        }
    }

    fn warn(&mut self, line: Option<usize>, message: String) {
        let loc = self.loc(line);
        self.warnings.push(format!("{loc}: {message}"));
    }

    fn build(mut self) -> Result<LoadedModel, ModelError> {
        let order = self.order()?;
        let mut new_link = vec![0; self.robot.links.len()];
        for (new, &old) in order.links.iter().enumerate() {
            new_link[old] = new;
        }
        let mut links = Vec::with_capacity(order.links.len());
        for &old in &order.links {
            links.push(self.link(old, order.parent_joint[old])?);
        }
        let mut joints = Vec::with_capacity(order.joints.len());
        let mut dof = 0;
        for (new, &old) in order.joints.iter().enumerate() {
            let joint = self.joint(old, &new_link, &mut dof)?;
            links[joint.child].parent_joint = Some(new);
            joints.push(joint);
        }
        let sources: Vec<_> = order
            .joints
            .iter()
            .map(|&j| &self.robot.joints[j])
            .collect();
        let lines: Vec<_> = order.joints.iter().map(|&j| self.joint_line(j)).collect();
        let dof = mimic::couple(self.path, &sources, &lines, &mut joints, &mut self.warnings)?;
        let massless = self.check_bodies(&order, &links, &joints)?;
        let mut model = RobotModel {
            name: self.robot.name.clone(),
            source: self.path.to_path_buf(),
            links,
            joints,
            dof,
            gravity_m_s2: Vector3::new(0.0, 0.0, -9.81),
        };
        self.check_massless(&order, &mut model, &massless)?;
        Ok(LoadedModel {
            model,
            warnings: self.warnings,
            skipped_collisions: self.skipped_collisions,
        })
    }

    /// Checks the tree (known links, one parent each, one root, no cycle) and orders it
    /// depth-first from the root, children in document order.
    fn order(&self) -> Result<Order, ModelError> {
        let n = self.robot.links.len();
        let mut parent_joint: Vec<Option<usize>> = vec![None; n];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (j, joint) in self.robot.joints.iter().enumerate() {
            let parent = self.lookup(j, "parent", &joint.parent.link)?;
            let child = self.lookup(j, "child", &joint.child.link)?;
            if let Some(first) = parent_joint[child] {
                return Err(ModelError::MultipleParents {
                    loc: self.loc(self.joint_line(j)),
                    link: joint.child.link.clone(),
                    first: self.robot.joints[first].name.clone(),
                    second: joint.name.clone(),
                });
            }
            parent_joint[child] = Some(j);
            children[parent].push(j);
        }
        let root = self.root(&parent_joint)?;
        let Some(root) = root else {
            return Err(self.cycle_error(&parent_joint, 0));
        };
        let mut order = Order {
            links: vec![root],
            joints: Vec::new(),
            parent_joint,
        };
        let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
        while let Some(j) = stack.pop() {
            let child = self.link_index[self.robot.joints[j].child.link.as_str()];
            order.joints.push(j);
            order.links.push(child);
            stack.extend(children[child].iter().rev());
        }
        if order.links.len() < n {
            let first = (0..n).find(|l| !order.links.contains(l)).unwrap_or(0);
            return Err(self.cycle_error(&order.parent_joint, first));
        }
        Ok(order)
    }

    fn lookup(&self, j: usize, role: &'static str, link: &str) -> Result<usize, ModelError> {
        self.link_index
            .get(link)
            .copied()
            .ok_or_else(|| ModelError::UnknownLink {
                loc: self.loc(self.joint_line(j)),
                joint: self.robot.joints[j].name.clone(),
                role,
                link: link.to_owned(),
            })
    }

    /// The one root link; `None` when every link is some joint's child (a cycle).
    fn root(&self, parent_joint: &[Option<usize>]) -> Result<Option<usize>, ModelError> {
        let roots: Vec<usize> = (0..parent_joint.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let names: Vec<String> = roots
            .iter()
            .map(|&l| format!("\"{}\"", self.robot.links[l].name))
            .collect();
        let detail = match roots.len() {
            1 => return Ok(Some(roots[0])),
            0 if parent_joint.is_empty() => "the URDF has no <link>".to_owned(),
            0 => return Ok(None),
            _ => format!(
                "{} links are no joint's child ({}); a URDF needs exactly one root link",
                roots.len(),
                names.join(", ")
            ),
        };
        let line = roots.get(1).and_then(|&l| self.link_line(l));
        Err(ModelError::Tree {
            loc: self.loc(line),
            detail,
        })
    }

    /// The parent link of joint `j` (known to exist).
    fn parent_of(&self, j: usize) -> usize {
        self.link_index[self.robot.joints[j].parent.link.as_str()]
    }

    /// The error for a cycle reached by walking up the parent joints from link `start`: it
    /// names the joints of the cycle in order, parent to child, from the first in the file.
    fn cycle_error(&self, parent_joint: &[Option<usize>], start: usize) -> ModelError {
        let mut seen = vec![false; parent_joint.len()];
        let mut l = start;
        while !seen[l] {
            seen[l] = true;
            match parent_joint[l] {
                Some(j) => l = self.parent_of(j),
                None => break,
            }
        }
        // `l` is on the cycle (every link walked has a parent joint): go round it once.
        let mut cycle = Vec::new();
        let mut k = l;
        while let Some(j) = parent_joint[k] {
            cycle.push(j);
            k = self.parent_of(j);
            if k == l || cycle.len() > parent_joint.len() {
                break;
            }
        }
        cycle.reverse();
        if let Some(first) = (0..cycle.len()).min_by_key(|&k| cycle[k]) {
            cycle.rotate_left(first);
        }
        let named: Vec<String> = cycle
            .iter()
            .map(|&j| {
                let joint = &self.robot.joints[j];
                format!(
                    "\"{}\" ({} → {})",
                    joint.name, joint.parent.link, joint.child.link
                )
            })
            .collect();
        ModelError::Tree {
            loc: self.loc(cycle.first().and_then(|&j| self.joint_line(j))),
            detail: format!(
                "the joints form a cycle: {}; a URDF is a tree",
                named.join(", ")
            ),
        }
    }

    /// Converts link `i`; `moved_by` is its parent joint (old index).
    fn link(&mut self, i: usize, moved_by: Option<usize>) -> Result<Link, ModelError> {
        let src = &self.robot.links[i];
        let moving =
            moved_by.filter(|&j| self.robot.joints[j].joint_type != urdf_rs::JointType::Fixed);
        let has_inertial = self.raw_links[i].is_none_or(|r| r.child("inertial").is_some());
        // A moving link without <inertial> may get its mass from the links welded to it: the
        // bodies are checked once the tree is built.
        let inertial = match has_inertial {
            true => self.inertial(i, moving.is_some())?,
            false => None,
        };
        let mut visuals = Vec::with_capacity(src.visual.len());
        for (k, v) in src.visual.iter().enumerate() {
            let site = Site {
                raw: self.raw_shape(i, true, k),
                link: i,
                visual: true,
            };
            let rgba = self.rgba(v.material.as_ref());
            visuals.push(self.geometry(&site, &v.origin, &v.geometry, rgba)?);
        }
        let mut collisions = Vec::with_capacity(src.collision.len());
        for (k, c) in src.collision.iter().enumerate() {
            let site = Site {
                raw: self.raw_shape(i, false, k),
                link: i,
                visual: false,
            };
            collisions.push(self.geometry(&site, &c.origin, &c.geometry, None)?);
        }
        Ok(Link {
            name: src.name.clone(),
            inertial,
            visuals: visuals.into_iter().flatten().collect(),
            collisions: collisions.into_iter().flatten().collect(),
            parent_joint: None,
        })
    }

    /// The colour of a visual: its own `<color>` or that of the named top-level `<material>`.
    fn rgba(&self, material: Option<&urdf_rs::Material>) -> Option<[f64; 4]> {
        let m = material?;
        let color = m.color.as_ref().or_else(|| {
            self.robot
                .materials
                .iter()
                .find(|g| g.name == m.name)
                .and_then(|g| g.color.as_ref())
        })?;
        Some(color.rgba.0)
    }

    /// Converts one shape at `site`; `None` (with a warning) for shapes forcelab lacks and for
    /// a visual whose mesh is not a mesh.
    fn geometry(
        &mut self,
        site: &Site,
        origin: &urdf_rs::Pose,
        geometry: &urdf_rs::Geometry,
        rgba: Option<[f64; 4]>,
    ) -> Result<Option<Geometry>, ModelError> {
        let i = site.link;
        let name = self.robot.links[i].name.clone();
        let line = site.raw.map(|r| r.line).or(self.link_line(i));
        if !pose_is_finite(origin) {
            return Err(self.invalid("link", &name, line, "a geometry <origin> is not finite"));
        }
        let shape = match geometry {
            urdf_rs::Geometry::Box { size } => Shape::Box {
                size_m: Vector3::new(size[0], size[1], size[2]),
            },
            urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
                radius_m: *radius,
                length_m: *length,
            },
            urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius_m: *radius },
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let Some(path) = self.mesh(site, filename)? else {
                    return Ok(None);
                };
                Shape::Mesh {
                    path,
                    scale: scale.map_or(Vector3::repeat(1.0), |s| Vector3::new(s[0], s[1], s[2])),
                }
            }
            urdf_rs::Geometry::Capsule { .. } => {
                let reason = format!("link \"{name}\": capsule geometry is not supported; skipped");
                if !site.visual {
                    self.skipped_collisions.push(SkippedCollision {
                        link: name.clone(),
                        loc: self.loc(line),
                        reason: reason.clone(),
                    });
                }
                self.warn(line, reason);
                return Ok(None);
            }
        };
        Ok(Some(Geometry {
            origin: pose(origin),
            shape,
            rgba,
        }))
    }

    /// The resolved path of the mesh `filename` at `site`, checked to be a mesh file (not the
    /// URDF itself, nor another kind of file): for a visual, `None` with a warning when it is
    /// not; for a collision shape, an error.
    fn mesh(&mut self, site: &Site, filename: &str) -> Result<Option<PathBuf>, ModelError> {
        let path = self.resolve_mesh(site.link, filename)?;
        let Err(problem) = mesh_file::check(&path, self.path) else {
            return Ok(Some(path));
        };
        let link = &self.robot.links[site.link].name;
        let line = site.raw.map(|r| r.line).or(self.link_line(site.link));
        let element = format!(
            "<mesh filename=\"{filename}\"> in a <{}> of link \"{link}\"",
            if site.visual { "visual" } else { "collision" }
        );
        let problem = format!("{} {problem}", path.display());
        if site.visual {
            self.warn(
                line,
                format!("{element}: {problem}; that <visual> is skipped"),
            );
            return Ok(None);
        }
        Err(ModelError::Malformed {
            loc: self.loc(line),
            element,
            problem,
        })
    }

    fn invalid(
        &self,
        element: &'static str,
        name: &str,
        line: Option<usize>,
        what: &str,
    ) -> ModelError {
        ModelError::InvalidValue {
            loc: self.loc(line),
            element,
            name: name.to_owned(),
            what: what.to_owned(),
        }
    }

    /// Resolves a mesh filename: `package://` (or `package:///`) through the package paths, `file://` as absolute,
    /// anything else relative to the URDF's directory. Never asks ROS.
    fn resolve_mesh(&self, i: usize, filename: &str) -> Result<PathBuf, ModelError> {
        let dir = self.path.parent().unwrap_or(Path::new(""));
        let package = filename
            .strip_prefix("package:///")
            .or_else(|| filename.strip_prefix("package://"));
        let tried: Vec<PathBuf> = if let Some(rest) = package {
            self.opts
                .package_paths
                .iter()
                .map(|d| d.join(rest))
                .collect()
        } else if let Some(abs) = filename.strip_prefix("file://") {
            vec![PathBuf::from(abs)]
        } else if filename.contains("://") {
            Vec::new()
        } else {
            vec![dir.join(filename)]
        };
        // The first path that exists is the mesh; it must be a regular file (a FIFO or a
        // device would block or never end when the renderer reads it).
        if let Some(found) = tried.iter().find(|p| p.exists()) {
            return match forcelab_files::regular_file(found) {
                Ok(_) => Ok(found.clone()),
                Err(e) => Err(self.invalid(
                    "link",
                    &self.robot.links[i].name,
                    self.link_line(i),
                    &format!("mesh \"{filename}\" ({}): {e}", found.display()),
                )),
            };
        }
        Err(ModelError::MissingMesh {
            loc: self.loc(self.link_line(i)),
            link: self.robot.links[i].name.clone(),
            filename: filename.to_owned(),
            tried,
        })
    }

    /// Converts joint `j` (old index), renumbering links with `new_link` and assigning the next
    /// dof index from `dof` to a moving joint.
    fn joint(
        &mut self,
        j: usize,
        new_link: &[usize],
        dof: &mut usize,
    ) -> Result<Joint, ModelError> {
        let src = &self.robot.joints[j];
        let line = self.joint_line(j);
        let kind = match src.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            ref other => {
                return Err(ModelError::UnsupportedJoint {
                    loc: self.loc(line),
                    joint: src.name.clone(),
                    kind: format!("{other:?}").to_lowercase(),
                })
            }
        };
        if !pose_is_finite(&src.origin) {
            return Err(self.invalid("joint", &src.name, line, "its <origin> is not finite"));
        }
        let moving = kind != JointKind::Fixed;
        let axis = self.axis(j, moving)?;
        let (lower, upper, effort_limit, velocity_limit) = self.limits(j, kind)?;
        let dynamics = src.dynamics.clone().unwrap_or_default();
        let dynamics_ok = |v: f64| v.is_finite() && (0.0..=MAX_JOINT_DYNAMICS).contains(&v);
        if !dynamics_ok(dynamics.damping) || !dynamics_ok(dynamics.friction) {
            let what = format!(
                "its <dynamics> damping {} and friction {} must be finite, ≥ 0 and at most {MAX_JOINT_DYNAMICS:e}",
                validate::num(dynamics.damping),
                validate::num(dynamics.friction)
            );
            return Err(self.invalid("joint", &src.name, line, &what));
        }
        let index = moving.then(|| {
            *dof += 1;
            *dof - 1
        });
        Ok(Joint {
            name: src.name.clone(),
            kind,
            parent: new_link[self.link_index[src.parent.link.as_str()]],
            child: new_link[self.link_index[src.child.link.as_str()]],
            origin: pose(&src.origin),
            axis,
            lower,
            upper,
            effort_limit,
            velocity_limit,
            damping: dynamics.damping,
            friction: dynamics.friction,
            dof: index,
            mimic: None,
        })
    }

    /// The unit axis of joint `j`; warns when a moving joint has no `<axis>` (urdf-rs silently
    /// uses (1,0,0)), errors when the axis cannot be normalised.
    fn axis(&mut self, j: usize, moving: bool) -> Result<Unit<Vector3<f64>>, ModelError> {
        let src = &self.robot.joints[j];
        let line = self.joint_line(j);
        let missing = self.raw_joints[j].is_some_and(|r| r.child("axis").is_none());
        if missing && moving {
            let msg = format!(
                "joint \"{}\" has no <axis>; the URDF default (1, 0, 0) is used",
                src.name
            );
            self.warn(line, msg);
        }
        let a = Vector3::new(src.axis.xyz[0], src.axis.xyz[1], src.axis.xyz[2]);
        match Unit::try_new(a, 1e-12) {
            Some(u) if a.iter().all(|v| v.is_finite()) => Ok(u),
            _ if !moving => Ok(Vector3::x_axis()),
            _ => Err(ModelError::BadAxis {
                loc: self.loc(line),
                joint: src.name.clone(),
                axis: src.axis.xyz.0,
            }),
        }
    }

    /// (lower, upper, effort, velocity) of joint `j`: continuous and fixed joints are unlimited,
    /// absent effort/velocity attributes are +∞, a moving joint without `<limit>` is unlimited
    /// (with a warning).
    fn limits(&mut self, j: usize, kind: JointKind) -> Result<(f64, f64, f64, f64), ModelError> {
        let src = &self.robot.joints[j];
        let (name, line) = (src.name.clone(), self.joint_line(j));
        let raw_limit = self.raw_joints[j].and_then(|r| r.child("limit"));
        let Some(raw) = raw_limit else {
            if matches!(kind, JointKind::Revolute | JointKind::Prismatic) {
                self.warn(
                    line,
                    format!("joint \"{name}\" has no <limit>; taken as unlimited"),
                );
            }
            return Ok((
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::INFINITY,
                f64::INFINITY,
            ));
        };
        let l = &src.limit;
        let given = |attr: &str, value: f64| raw.attr(attr).map_or(f64::INFINITY, |_| value);
        let (effort, velocity) = (given("effort", l.effort), given("velocity", l.velocity));
        let (lower, upper) = match kind {
            JointKind::Continuous | JointKind::Fixed => (f64::NEG_INFINITY, f64::INFINITY),
            _ => (l.lower, l.upper),
        };
        let ordered = lower.partial_cmp(&upper).is_some_and(|o| o.is_le());
        let non_negative = |v: f64| v.partial_cmp(&0.0).is_some_and(|o| o.is_ge());
        if !ordered || !non_negative(effort) || !non_negative(velocity) {
            let what = format!(
                "invalid <limit>: lower {lower}, upper {upper}, effort {effort}, velocity {velocity}"
            );
            return Err(self.invalid("joint", &name, line, &what));
        }
        if lower == upper {
            self.warn(
                line,
                format!("joint \"{name}\" has lower == upper = {lower}: it cannot move"),
            );
        }
        let (effort, velocity) = (
            self.zero_is_unlimited(&name, line, "effort", effort),
            self.zero_is_unlimited(&name, line, "velocity", velocity),
        );
        Ok((lower, upper, effort, velocity))
    }

    /// A `<limit>` `effort` or `velocity` of 0 — what many published files write for "no
    /// limit" — taken as unlimited, with a warning; other values as they are.
    fn zero_is_unlimited(&mut self, joint: &str, line: Option<usize>, attr: &str, v: f64) -> f64 {
        if v != 0.0 {
            return v;
        }
        self.warn(
            line,
            format!("joint \"{joint}\" has {attr}=\"0\" in its <limit>; taken as unlimited"),
        );
        f64::INFINITY
    }
}
