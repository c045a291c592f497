//! What the plugin said during a run: the ticks it answered Warning or Discard, and its first
//! messages, for `summary.json`.

use crate::instance::StepOutcome;

/// Most plugin messages kept for `summary.json` (the counts go on).
pub const MAX_MESSAGES: usize = 20;

/// Counts the plugin's Warning and Discard answers and keeps its first messages.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControllerNotes {
    /// Steps answered with Warning (`summary.json`'s `controller_warnings`).
    pub warnings: u64,
    /// Steps answered with Discard (`controller_discards`).
    pub discards: u64,
    /// The first [`MAX_MESSAGES`] messages, `"tick K: ..."` (`controller_messages`).
    pub messages: Vec<String>,
    /// The first Warning's message (`controller_first_warning`).
    pub first_warning: Option<String>,
    /// The first Discard's message (`controller_first_discard`).
    pub first_discard: Option<String>,
}

impl ControllerNotes {
    /// Notes how the step of `tick` went.
    pub fn note(&mut self, tick: u64, outcome: StepOutcome) {
        let (count, first, message) = match outcome {
            StepOutcome::Ok => return,
            StepOutcome::Warning(m) => (&mut self.warnings, &mut self.first_warning, m),
            StepOutcome::Discard(m) => (&mut self.discards, &mut self.first_discard, m),
        };
        *count += 1;
        let line = format!("tick {tick}: {message}");
        if first.is_none() {
            *first = Some(line.clone());
        }
        if self.messages.len() < MAX_MESSAGES {
            self.messages.push(line);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_every_answer_and_keeps_the_first_messages() {
        let mut notes = ControllerNotes::default();
        notes.note(0, StepOutcome::Ok);
        for tick in 1..=30 {
            notes.note(tick, StepOutcome::Warning(format!("w{tick}")));
        }
        notes.note(31, StepOutcome::Discard("held".into()));
        assert_eq!((notes.warnings, notes.discards), (30, 1));
        assert_eq!(notes.messages.len(), MAX_MESSAGES);
        assert_eq!(notes.messages[0], "tick 1: w1");
        assert_eq!(notes.first_warning.as_deref(), Some("tick 1: w1"));
        assert_eq!(notes.first_discard.as_deref(), Some("tick 31: held"));
    }
}
