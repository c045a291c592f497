//! The rigid bodies of a model: each moving link with everything welded to it by fixed joints
//! (sensor, camera, flange and contact frames, massless or not). Mass properties are checked on
//! these merged bodies, as the dynamics and the plant see them, not link by link: a zero-mass
//! or zero-inertia frame on a fixed joint loads; a moving body with no mass, or whose inertia is
//! not that of a rigid body, is an error. The body welded to the world (the root's) may have any
//! mass: it never moves.

use crate::robot::{Joint, JointKind, Link};
use crate::spatial::SpatialInertia;
use nalgebra::{Isometry3, Matrix3};

/// A moving body: its head link (moved by a moving joint), that joint, and the sum of the mass
/// properties of its links about the head link's frame origin.
pub(crate) struct Body {
    /// Index of the head link.
    pub link: usize,
    /// Index of the moving joint whose child the head link is.
    pub joint: usize,
    /// Links welded into it, head first.
    pub members: Vec<usize>,
    /// The merged mass, kg.
    pub mass_kg: f64,
    /// The merged inertia about the merged centre of mass, head link axes, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
}

/// The moving bodies of a tree whose `links` are in topological order (parents first).
pub(crate) fn moving_bodies(links: &[Link], joints: &[Joint]) -> Vec<Body> {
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
    links
        .iter()
        .enumerate()
        .filter_map(|(l, link)| {
            let j = link.parent_joint?;
            (joints[j].kind != JointKind::Fixed).then(|| {
                let body = &merged[l];
                let (m, c) = (body.m, body.h / body.m.max(f64::MIN_POSITIVE));
                // Back from the frame origin to the centre of mass (parallel-axis theorem).
                let s = c.cross_matrix();
                Body {
                    link: l,
                    joint: j,
                    members: std::mem::take(&mut members[l]),
                    mass_kg: m,
                    inertia_kg_m2: body.i + s * s * m,
                }
            })
        })
        .collect()
}
