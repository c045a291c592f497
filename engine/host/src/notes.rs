//! What the plugin said during a run: the ticks it answered Warning or Discard, and its first
//! messages, for `summary.json`.

use crate::host::StepOutcome;
use crate::outputs::Summary;

/// Most plugin messages kept for `summary.json` (the counts go on).
pub const MAX_MESSAGES: usize = 20;

/// Counts the plugin's Warning and Discard answers and keeps its first messages.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControllerNotes {
    warnings: u64,
    discards: u64,
    messages: Vec<String>,
    first_warning: Option<String>,
    first_discard: Option<String>,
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

    /// Writes `controller_warnings`, `controller_discards`, the first message of each and
    /// `controller_messages`.
    pub fn finish(&self, summary: &mut Summary) {
        summary.controller_warnings = self.warnings;
        summary.controller_discards = self.discards;
        summary
            .controller_first_warning
            .clone_from(&self.first_warning);
        summary
            .controller_first_discard
            .clone_from(&self.first_discard);
        summary.controller_messages.clone_from(&self.messages);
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
        let mut s = Summary::default();
        notes.finish(&mut s);
        assert_eq!((s.controller_warnings, s.controller_discards), (30, 1));
        assert_eq!(s.controller_messages.len(), MAX_MESSAGES);
        assert_eq!(s.controller_messages[0], "tick 1: w1");
        assert_eq!(s.controller_first_warning.as_deref(), Some("tick 1: w1"));
        assert_eq!(s.controller_first_discard.as_deref(), Some("tick 31: held"));
    }
}
