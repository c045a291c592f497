//! The scene's reference channels: each one's profile, evaluated at every control tick, and
//! replaced by `set_reference` events.

use forcelab_scene::{Profile, Scene};

/// The reference channels of a run and their values at the current tick.
#[derive(Debug, Clone)]
pub struct References {
    names: Vec<String>,
    profiles: Vec<Profile>,
    values: Vec<f64>,
}

impl References {
    /// The scene's references, in its order (the order of the `ref_*` columns and of the
    /// controller's reference inputs).
    pub fn new(scene: &Scene) -> Self {
        Self::from_channels(
            scene
                .references
                .iter()
                .map(|r| (r.name.clone(), r.profile.clone())),
        )
    }

    /// References from (name, profile) pairs, in order.
    pub fn from_channels(channels: impl IntoIterator<Item = (String, Profile)>) -> Self {
        let (names, profiles): (Vec<String>, Vec<Profile>) = channels.into_iter().unzip();
        Self {
            values: vec![0.0; names.len()],
            names,
            profiles,
        }
    }

    /// Evaluates every profile at `time_s` (s).
    pub fn update(&mut self, time_s: f64) {
        for (value, profile) in self.values.iter_mut().zip(&self.profiles) {
            *value = profile.value_at(time_s);
        }
    }

    /// The values at the last [`References::update`].
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Replaces the profile of the reference `name` from the next update on (a name the scene
    /// lacks changes nothing: the scene's validation has rejected it already).
    pub fn set_profile(&mut self, name: &str, profile: &Profile) {
        let i = self.names.iter().position(|r| r == name);
        if let Some(slot) = i.and_then(|i| self.profiles.get_mut(i)) {
            *slot = profile.clone();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluates_profiles_and_takes_new_ones() {
        let mut r = References::from_channels([
            ("force_n".to_string(), Profile::Constant { value: 5.0 }),
            (
                "q_j2".to_string(),
                Profile::Step {
                    before: 0.0,
                    after: 1.0,
                    at_s: 0.5,
                },
            ),
        ]);
        assert_eq!(r.values(), [0.0, 0.0]);
        r.update(0.25);
        assert_eq!(r.values(), [5.0, 0.0]);
        r.update(0.5);
        assert_eq!(r.values(), [5.0, 1.0]);
        r.set_profile("force_n", &Profile::Constant { value: 8.0 });
        r.set_profile("missing", &Profile::Constant { value: 9.0 });
        assert_eq!(r.values(), [5.0, 1.0]);
        r.update(0.75);
        assert_eq!(r.values(), [8.0, 1.0]);
    }
}
