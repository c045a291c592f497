//! Hybrid position/force switching on a measured-force threshold (Volpe & Khosla §6.4).

/// Which hybrid mode the force axis is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transition {
    /// No change this tick.
    Stay,
    /// Position → force control (the force rose above `switch_on_n`: impact detected).
    ToForce,
    /// Force → position control (the force fell below `switch_off_n`, bidirectional only).
    ToPosition,
}

/// The switch: to force control above `on_n`, back below `off_n` when bidirectional,
/// evaluated every `every` ticks (the paper's 150 Hz joystick process).
#[derive(Debug, Clone)]
pub struct HybridSwitch {
    on_n: f64,
    off_n: f64,
    bidirectional: bool,
    every: u64,
    force: bool,
}

impl HybridSwitch {
    /// A switch in position mode with thresholds `on_n` ≥ `off_n` (N), evaluated on ticks
    /// that are multiples of `every` (≥ 1).
    pub fn new(on_n: f64, off_n: f64, bidirectional: bool, every: u64) -> Self {
        Self {
            on_n,
            off_n,
            bidirectional,
            every: every.max(1),
            force: false,
        }
    }

    /// The tick ratio for a switch rate of `switch_rate_hz` at `control_rate_hz`: the nearest
    /// integer, at least 1 (150 Hz at 300 Hz → every 2nd tick; above the control rate → every
    /// tick).
    pub fn ratio(control_rate_hz: f64, switch_rate_hz: f64) -> u64 {
        let r = (control_rate_hz / switch_rate_hz).round();
        if r.is_finite() && r >= 1.0 {
            r as u64
        } else {
            1
        }
    }

    /// Whether the force axis is under force control.
    pub fn in_force(&self) -> bool {
        self.force
    }

    /// Evaluates the switch at `tick` with the measured force `f_m` (N).
    pub fn update(&mut self, tick: u64, f_m: f64) -> Transition {
        if tick % self.every != 0 {
            return Transition::Stay;
        }
        if !self.force && f_m > self.on_n {
            self.force = true;
            Transition::ToForce
        } else if self.force && self.bidirectional && f_m < self.off_n {
            self.force = false;
            Transition::ToPosition
        } else {
            Transition::Stay
        }
    }

    /// Back to position mode.
    pub fn reset(&mut self) {
        self.force = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Number of switches over 3000 ticks of `1.5 N ± 0.1 N` (a deterministic pseudo-random
    /// sequence, uniform in ±0.1 N) after one tick at 2.5 N that enters force control.
    fn switches(on_n: f64, off_n: f64) -> usize {
        let mut s = HybridSwitch::new(on_n, off_n, true, 1);
        let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut count = usize::from(s.update(0, 2.5) != Transition::Stay);
        for tick in 1..3000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let noise = (seed >> 11) as f64 / (1u64 << 53) as f64 * 0.2 - 0.1;
            count += usize::from(s.update(tick, 1.5 + noise) != Transition::Stay);
        }
        count
    }

    #[test]
    fn hysteresis_band_rejects_noise_and_a_single_threshold_chatters() {
        assert_eq!(switches(2.0, 1.0), 1); // in, and stays in
        assert!(switches(1.5, 1.5) > 500, "{}", switches(1.5, 1.5));
    }

    #[test]
    fn unidirectional_keeps_force_control() {
        let mut s = HybridSwitch::new(2.0, 1.0, false, 1);
        assert_eq!(s.update(0, 3.0), Transition::ToForce);
        assert_eq!(s.update(1, 0.0), Transition::Stay);
        assert!(s.in_force());
        let mut b = HybridSwitch::new(2.0, 1.0, true, 1);
        b.update(0, 3.0);
        assert_eq!(b.update(1, 0.5), Transition::ToPosition);
    }

    #[test]
    fn evaluates_at_its_own_rate() {
        assert_eq!(HybridSwitch::ratio(300.0, 150.0), 2);
        assert_eq!(HybridSwitch::ratio(1000.0, 150.0), 7);
        assert_eq!(HybridSwitch::ratio(100.0, 150.0), 1);
        let mut s = HybridSwitch::new(2.0, 1.0, true, 2);
        assert_eq!(s.update(1, 5.0), Transition::Stay);
        assert_eq!(s.update(2, 5.0), Transition::ToForce);
    }
}
