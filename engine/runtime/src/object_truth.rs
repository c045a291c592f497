//! Ground truth per object of the world: its contact with the robot over each control tick
//! and the run (`true_contact_force_<object>_n`, `true_in_contact_<object>`, the summary's
//! `contacts` table) and the pose of each object that moves (`true_pose_<object>_*`).

use std::collections::BTreeMap;

use forcelab_metrics::{LoggedObject, ObjectContactFigures, Row, TruthColumns, TruthTracker};
use forcelab_plant::{ContactTruth, Mount, ObjectContact, Plant};

/// The per-object trackers of a run (no allocation per step).
pub(crate) struct ObjectTruth {
    trackers: Vec<TruthTracker>,
    contacts: Vec<ObjectContact>,
    /// Plant index of the first logged object (`[environment]`'s object keeps its own columns).
    first_logged: usize,
}

impl ObjectTruth {
    /// Trackers for every object of `plant`.
    pub fn new(plant: &Plant) -> Self {
        let n = plant.object_count();
        Self {
            trackers: vec![TruthTracker::default(); n],
            contacts: vec![ObjectContact::default(); n],
            first_logged: usize::from(plant.environment().is_some()),
        }
    }

    /// The scene's objects as `log.csv` logs them (plant order, `[environment]`'s left out:
    /// its columns are `true_contact_force_n` and the others as before objects existed).
    pub fn logged(plant: &Plant) -> Vec<LoggedObject> {
        let first = usize::from(plant.environment().is_some());
        (first..plant.object_count())
            .filter_map(|k| plant.object(k))
            .map(|o| LoggedObject {
                name: o.name.clone(),
                moves: !matches!(o.mount, Mount::Fixed),
            })
            .collect()
    }

    /// Starts a control tick's window.
    pub fn begin_tick(&mut self) {
        self.trackers.iter_mut().for_each(TruthTracker::begin_tick);
    }

    /// Takes each object's contact after the physics step that ended at `time_s`.
    pub fn update(&mut self, plant: &Plant, time_s: f64) {
        if self.trackers.is_empty() {
            return;
        }
        plant.object_contacts(&mut self.contacts);
        for (tracker, c) in self.trackers.iter_mut().zip(&self.contacts) {
            let truth = ContactTruth {
                in_contact: c.in_contact,
                normal_force_n: c.normal_force_n,
                env_deflection_m: 0.0,
            };
            tracker.update(&truth, time_s);
        }
    }

    /// Writes the logged objects' contact (force now, contact during the tick that ended) and
    /// the moving ones' poses into `row`.
    pub fn record(&self, plant: &Plant, columns: &TruthColumns, row: &mut Row) {
        let logged = self.first_logged..self.trackers.len();
        let mut pose_column = 0;
        for (i, k) in logged.enumerate() {
            let force = columns.object_contacts.column(2 * i);
            let touching = columns.object_contacts.column(2 * i + 1);
            if let (Some(force), Some(touching)) = (force, touching) {
                let c = self.contacts.get(k).copied().unwrap_or_default();
                let in_tick = self.trackers.get(k).is_some_and(|t| t.contact_in_tick);
                row.set(force, c.normal_force_n);
                row.set(touching, f64::from(u8::from(in_tick)));
            }
            let moves = plant
                .object(k)
                .is_some_and(|o| !matches!(o.mount, Mount::Fixed));
            let Some(pose) = plant.object_pose(k).filter(|_| moves) else {
                continue;
            };
            let (roll, pitch, yaw) = pose.rotation.euler_angles();
            let t = pose.translation.vector;
            for value in [t.x, t.y, t.z, roll, pitch, yaw] {
                if let Some(c) = columns.object_poses.column(pose_column) {
                    row.set(c, value);
                }
                pose_column += 1;
            }
        }
    }

    /// The summary's `contacts` table: every object by name.
    pub fn figures(&self, plant: &Plant) -> BTreeMap<String, ObjectContactFigures> {
        self.trackers
            .iter()
            .enumerate()
            .filter_map(|(k, t)| {
                let name = plant.object(k)?.name.clone();
                Some((
                    name,
                    ObjectContactFigures {
                        peak_force_n: t.peak_contact_force_n,
                        first_contact_time_s: t.first_contact_s,
                        contact_losses: t.contact_losses,
                    },
                ))
            })
            .collect()
    }
}
