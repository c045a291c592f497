//! The rigid bodies of a model: each moving link with everything welded to it by fixed joints
//! (sensor, camera, flange and contact frames, massless or not), and the body welded to the
//! world (the root with its welded links). Mass properties are checked on these merged bodies,
//! as the dynamics and the plant see them, not link by link (MuJoCo's `fusestatic` does the
//! same): a zero-mass or zero-inertia frame on a fixed joint loads, and so does a welded link
//! whose own inertia is unphysical when the merged body is physical. The checks themselves are
//! in [`super::mass`].

use crate::robot::{Joint, JointKind, Link};
use crate::spatial::SpatialInertia;
use nalgebra::{Isometry3, Matrix3};

/// A rigid body: its head link (the root, or a link moved by a moving joint), that joint, and
/// the sum of the mass properties of its links.
pub(crate) struct Body {
    /// Index of the head link.
    pub link: usize,
    /// Index of the moving joint whose child the head link is (`None` for the world body).
    pub joint: Option<usize>,
    /// Links welded into it, head first.
    pub members: Vec<usize>,
    /// The merged mass, kg.
    pub mass_kg: f64,
    /// The merged inertia about the merged centre of mass (about the head link's origin when
    /// massless), head link axes, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
}

/// Every body of a tree whose `links` are in topological order (parents first): the world body
/// (head link 0) first, then the moving bodies in link order.
pub(crate) fn bodies(links: &[Link], joints: &[Joint]) -> Vec<Body> {
    let n = links.len();
    // For each link: the head of its body and its pose in the head's frame.
    let mut head: Vec<usize> = (0..n).collect();
    let mut in_head = vec![Isometry3::identity(); n];
    for (l, link) in links.iter().enumerate() {
        if let Some(j) = link.parent_joint.map(|j| &joints[j]) {
            if j.kind == JointKind::Fixed {
                head[l] = head[j.parent];
                in_head[l] = in_head[j.parent] * j.origin;
            }
        }
    }
    let mut merged = vec![SpatialInertia::zero(); n];
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (l, link) in links.iter().enumerate() {
        let own = SpatialInertia::from_inertial(link.inertial.as_ref()).in_parent(&in_head[l]);
        merged[head[l]] = merged[head[l]].add(&own);
        members[head[l]].push(l);
    }
    (0..n)
        .filter(|&l| head[l] == l)
        .map(|l| {
            let body = &merged[l];
            let (m, c) = (body.m, body.h / body.m.max(f64::MIN_POSITIVE));
            // Back from the frame origin to the centre of mass (parallel-axis theorem).
            let s = c.cross_matrix();
            Body {
                link: l,
                joint: links[l].parent_joint,
                members: std::mem::take(&mut members[l]),
                mass_kg: m,
                inertia_kg_m2: body.i + s * s * m,
            }
        })
        .collect()
}

/// For each link, the total mass of it and every link below it, kg.
pub(crate) fn subtree_masses(links: &[Link], joints: &[Joint]) -> Vec<f64> {
    let mut mass: Vec<f64> = links
        .iter()
        .map(|l| l.inertial.map_or(0.0, |i| i.mass_kg))
        .collect();
    // Children come after their parents: sum from the leaves up.
    for l in (0..links.len()).rev() {
        if let Some(j) = links[l].parent_joint {
            let parent = joints[j].parent;
            mass[parent] += mass[l];
        }
    }
    mass
}
