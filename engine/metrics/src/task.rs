//! The metrics of `[task]`: each bundled task beyond the papers scored on its own figures,
//! written as top-level keys of `summary.json` (`engine/runtime/SCHEMA.md`, "Task metrics").
//! The tool point is `tool_point_m` in the frame of `robot.tool_link`.
//!
//! - `surface_following`: `normal_force_rms_error_n`, `normal_force_max_error_n` (the true
//!   normal force on the object against `force_n` over the window, ticks in contact),
//!   `path_error_rms_m`, `path_error_max_m` (the tool point's distance from the `x_m`/`y_m`
//!   references in the directions they give), `contact_fraction` (of the window's ticks);
//! - `peg_in_hole`: `insertion_depth_m` (the tool point below the hole's top along the hole's
//!   axis, the object frame's z, at the end), `insertion_time_s` (first contact with the hole
//!   to `target_depth_m`; null if never), `peak_lateral_force_n` (the measured force across the
//!   hole's axis), `final_lateral_offset_m` (the tool point from the hole's axis);
//! - `push_block`: `block_final_x_m`, `_y_m`, `_z_m`, `block_final_yaw_rad`, `block_travel_m`,
//!   `push_force_mean_n` and `push_force_peak_n` (the true force on the block, ticks in
//!   contact);
//! - `stiffness_step`: `edge_time_s` (first contact with the second surface), `edge_force_min_n`
//!   and `edge_force_max_n` (total true normal force after it), `edge_force_dip_n`
//!   (`force_n` − min), `edge_settle_time_s` (from the edge until the force stays within
//!   `settle_band_rel` of `force_n`).

use std::collections::BTreeMap;

use forcelab_model::kinematics::forward_kinematics;
use forcelab_model::RobotModel;
use forcelab_scene::{TaskKind, TaskSpec};
use nalgebra::{Isometry3, Vector3};

use crate::layout::{Column, POSE_COLUMNS};
use crate::metric::{Metric, MetricSetup, RowView, RunEnd};
use crate::summary::Summary;

/// The columns and frames a task reads.
struct Sources {
    /// `true_contact_force_<object>_n`.
    force: Option<Column>,
    /// `true_in_contact_<object>`.
    touching: Option<Column>,
    /// `true_pose_<object>_*` (objects that move).
    pose: Option<[Column; 6]>,
    /// `ref_x_m`, `ref_y_m`, `ref_z_m`.
    references: [Option<Column>; 3],
    /// The object's world pose at the start.
    object_pose: Isometry3<f64>,
    /// `robot.tool_link` and the sensor link, as model link indices.
    tool_link: Option<usize>,
    sensor_link: Option<usize>,
}

/// Running sums of one task.
#[derive(Debug, Default, Clone)]
struct Tally {
    in_window: usize,
    in_contact: usize,
    force_sq: f64,
    force_max_err: f64,
    force_sum: f64,
    force_peak: f64,
    path_sq: f64,
    path_n: usize,
    path_max: f64,
    first_touch_s: Option<f64>,
    reached_s: Option<f64>,
    lateral_peak: f64,
    last_depth: Option<f64>,
    last_offset: Option<f64>,
    last_pose: Option<[f64; 6]>,
    edge_min: f64,
    edge_max: f64,
    outside_band_s: Option<f64>,
}

/// The metric of a scene's `[task]`.
pub struct TaskMetric {
    task: TaskSpec,
    sources: Sources,
    model: RobotModel,
    local: Vec<Isometry3<f64>>,
    world: Vec<Isometry3<f64>>,
    start_pose: Option<[f64; 6]>,
    tally: Tally,
}

impl TaskMetric {
    /// The metric of the scene's task, if it has one.
    pub fn for_run(setup: &MetricSetup<'_>) -> Option<Box<dyn Metric>> {
        let task = setup.scene.task.clone()?;
        let layout = setup.layout;
        let name = &task.object;
        let pose = POSE_COLUMNS
            .map(|(suffix, _)| layout.column_named(&format!("true_pose_{name}_{suffix}")));
        let links = |l: &Option<String>| l.as_deref().and_then(|l| setup.model.link_index(l));
        let sensor = setup
            .scene
            .robot
            .sensor
            .as_ref()
            .and_then(|s| setup.model.joint_index(&s.joint))
            .map(|j| setup.model.joints[j].child);
        let sources = Sources {
            force: layout.column_named(&format!("true_contact_force_{name}_n")),
            touching: layout.column_named(&format!("true_in_contact_{name}")),
            pose: pose
                .iter()
                .flatten()
                .copied()
                .collect::<Vec<_>>()
                .try_into()
                .ok(),
            references: ["x_m", "y_m", "z_m"].map(|r| setup.reference(r)),
            object_pose: setup
                .objects
                .iter()
                .find(|(n, _)| n == name)
                .map_or_else(Isometry3::identity, |(_, p)| *p),
            tool_link: links(&setup.scene.robot.tool_link),
            sensor_link: sensor,
        };
        let links_n = setup.model.links.len();
        Some(Box::new(Self {
            task,
            sources,
            model: setup.model.clone(),
            local: vec![Isometry3::identity(); links_n],
            world: vec![Isometry3::identity(); links_n],
            start_pose: None,
            tally: Tally {
                edge_min: f64::INFINITY,
                edge_max: f64::NEG_INFINITY,
                ..Tally::default()
            },
        }))
    }

    fn value(row: &RowView<'_>, c: Option<Column>) -> f64 {
        c.map_or(f64::NAN, |c| row.value(c))
    }
}

impl Metric for TaskMetric {
    fn tick(&mut self, row: &RowView<'_>) {
        let t = row.time_s();
        forward_kinematics(&self.model, row.true_q(), &mut self.local, &mut self.world);
        let point = nalgebra::Point3::from(self.task.tool_point_m);
        let tool = self
            .sources
            .tool_link
            .map(|l| (self.world[l] * point).coords);
        let force = Self::value(row, self.sources.force);
        let touching = Self::value(row, self.sources.touching) > 0.5;
        if touching {
            self.tally.first_touch_s.get_or_insert(t);
        }
        if let Some(cols) = self.sources.pose {
            let pose = cols.map(|c| row.value(c));
            self.start_pose.get_or_insert(pose);
            self.tally.last_pose = Some(pose);
        }
        let in_window = t >= self.task.start_s && t <= self.task.end_s;
        match self.task.kind {
            TaskKind::SurfaceFollowing => self.follow(row, tool, force, touching, in_window),
            TaskKind::PegInHole => self.insert(row, tool, t),
            TaskKind::PushBlock => self.push(force, touching),
            TaskKind::StiffnessStep => self.step_edge(row.true_contact_force_n(), t, in_window),
        }
    }

    fn finish(&self, _end: &RunEnd<'_>, summary: &mut Summary) {
        let mut out = BTreeMap::new();
        let tl = &self.tally;
        let mut put = |k: &str, v: Option<f64>| {
            out.insert(k.to_string(), v.filter(|v| v.is_finite()));
        };
        let mean = |sum: f64, n: usize| (n > 0).then(|| sum / n as f64);
        match self.task.kind {
            TaskKind::SurfaceFollowing => {
                put(
                    "normal_force_rms_error_n",
                    mean(tl.force_sq, tl.in_contact).map(f64::sqrt),
                );
                put(
                    "normal_force_max_error_n",
                    (tl.in_contact > 0).then_some(tl.force_max_err),
                );
                put(
                    "path_error_rms_m",
                    mean(tl.path_sq, tl.path_n).map(f64::sqrt),
                );
                put("path_error_max_m", (tl.path_n > 0).then_some(tl.path_max));
                put(
                    "contact_fraction",
                    (tl.in_window > 0).then(|| tl.in_contact as f64 / tl.in_window as f64),
                );
            }
            TaskKind::PegInHole => {
                put("insertion_depth_m", tl.last_depth);
                let time = tl.reached_s.zip(tl.first_touch_s).map(|(r, f)| r - f);
                put("insertion_time_s", time);
                put("peak_lateral_force_n", Some(tl.lateral_peak));
                put("final_lateral_offset_m", tl.last_offset);
            }
            TaskKind::PushBlock => {
                let last = tl.last_pose;
                put("block_final_x_m", last.map(|p| p[0]));
                put("block_final_y_m", last.map(|p| p[1]));
                put("block_final_z_m", last.map(|p| p[2]));
                put("block_final_yaw_rad", last.map(|p| p[5]));
                let travel = last
                    .zip(self.start_pose)
                    .map(|(a, b)| Vector3::new(a[0] - b[0], a[1] - b[1], a[2] - b[2]).norm());
                put("block_travel_m", travel);
                put("push_force_mean_n", mean(tl.force_sum, tl.in_contact));
                put(
                    "push_force_peak_n",
                    (tl.in_contact > 0).then_some(tl.force_peak),
                );
            }
            TaskKind::StiffnessStep => {
                let edge = tl.first_touch_s;
                put("edge_time_s", edge);
                let seen = edge.is_some() && tl.edge_min.is_finite();
                put("edge_force_min_n", seen.then_some(tl.edge_min));
                put("edge_force_max_n", seen.then_some(tl.edge_max));
                put(
                    "edge_force_dip_n",
                    seen.then_some(self.task.force_n - tl.edge_min),
                );
                let settled = edge.map(|e| tl.outside_band_s.map_or(0.0, |s| (s - e).max(0.0)));
                put("edge_settle_time_s", settled);
            }
        }
        summary.task = out;
    }
}

impl TaskMetric {
    /// surface_following: force error while in contact, path error against the references.
    fn follow(
        &mut self,
        row: &RowView<'_>,
        tool: Option<Vector3<f64>>,
        force: f64,
        touching: bool,
        in_window: bool,
    ) {
        if !in_window {
            return;
        }
        let tl = &mut self.tally;
        tl.in_window += 1;
        if touching && force.is_finite() {
            let err = force - self.task.force_n;
            tl.in_contact += 1;
            tl.force_sq += err * err;
            tl.force_max_err = tl.force_max_err.max(err.abs());
        }
        let Some(p) = tool else { return };
        let mut sq = 0.0;
        let mut any = false;
        // x and y only: the force axis (z) is not a path direction.
        for (axis, c) in self.sources.references.iter().enumerate().take(2) {
            if let Some(c) = c {
                let d = p[axis] - row.value(*c);
                sq += d * d;
                any = true;
            }
        }
        if any {
            tl.path_sq += sq;
            tl.path_n += 1;
            tl.path_max = tl.path_max.max(sq.sqrt());
        }
    }

    /// peg_in_hole: depth and offset in the hole's frame, the measured force across its axis.
    fn insert(&mut self, row: &RowView<'_>, tool: Option<Vector3<f64>>, t: f64) {
        let hole = self.sources.object_pose;
        let axis = hole.rotation * Vector3::z();
        if let Some(p) = tool {
            let local = hole.inverse_transform_point(&p.into());
            let depth = -local.z;
            self.tally.last_depth = Some(depth);
            self.tally.last_offset = Some(local.x.hypot(local.y));
            if depth >= self.task.target_depth_m {
                self.tally.reached_s.get_or_insert(t);
            }
        }
        let w = row.wrench();
        if let (Some(s), [fx, fy, fz, ..]) = (self.sources.sensor_link, w) {
            let f = self.world[s].rotation * Vector3::new(*fx, *fy, *fz);
            let lateral = (f - axis * f.dot(&axis)).norm();
            if lateral.is_finite() {
                self.tally.lateral_peak = self.tally.lateral_peak.max(lateral);
            }
        }
    }

    /// push_block: the force on the block while pushing.
    fn push(&mut self, force: f64, touching: bool) {
        if touching && force.is_finite() {
            self.tally.in_contact += 1;
            self.tally.force_sum += force;
            self.tally.force_peak = self.tally.force_peak.max(force);
        }
    }

    /// stiffness_step: the total normal force after the edge (the first contact with the
    /// second surface).
    fn step_edge(&mut self, total_force: f64, t: f64, in_window: bool) {
        if self.tally.first_touch_s.is_none() || !in_window || !total_force.is_finite() {
            return;
        }
        let tl = &mut self.tally;
        tl.edge_min = tl.edge_min.min(total_force);
        tl.edge_max = tl.edge_max.max(total_force);
        let band = self.task.settle_band_rel * self.task.force_n;
        if (total_force - self.task.force_n).abs() > band {
            tl.outside_band_s = Some(t);
        }
    }
}
