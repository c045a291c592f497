//! Where each key of a scene file is. The reader records the position of every key it reads,
//! and the scene keeps them, so that a later error — the runtime's checks of the scene against
//! the robot — names the file, line and column without searching the text again.

use std::collections::BTreeMap;

/// Byte offsets into the scene text of the keys read, by dotted key path
/// (`robot.initial_q.j2`, `events[1].at_s`).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Locations {
    offsets: BTreeMap<String, usize>,
}

impl Locations {
    /// Records `key_path` at byte `offset` (the first record of a path wins).
    pub(crate) fn insert(&mut self, key_path: &str, offset: usize) {
        if !self.offsets.contains_key(key_path) {
            self.offsets.insert(key_path.to_string(), offset);
        }
    }

    /// The offset of `key_path`, else of the nearest enclosing key that was read
    /// (`robot.initial_q.j9` → `robot.initial_q` → `robot`); `None` when none was.
    pub fn offset(&self, key_path: &str) -> Option<usize> {
        let mut path = key_path;
        loop {
            if let Some(offset) = self.offsets.get(path) {
                return Some(*offset);
            }
            path = &path[..path.rfind(['.', '['])?];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falls_back_to_the_enclosing_key() {
        let mut l = Locations::default();
        l.insert("robot", 3);
        l.insert("robot.initial_q", 10);
        l.insert("robot.initial_q", 99);
        l.insert("events[1].at_s", 40);
        assert_eq!(l.offset("robot.initial_q"), Some(10));
        assert_eq!(l.offset("robot.initial_q.j9"), Some(10));
        assert_eq!(l.offset("robot.sensor.joint"), Some(3));
        assert_eq!(l.offset("events[1].at_s"), Some(40));
        assert_eq!(l.offset("events[2]"), None);
        assert_eq!(l.offset("timing"), None);
    }
}
