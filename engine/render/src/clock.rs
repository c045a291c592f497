//! [`FrameClock`]: which simulation steps become video frames.

/// Samples simulated time at a fixed frame rate and time scale.
///
/// Frame k is due at simulated time `k / fps × speed`: at `speed` 1 the video runs in real time,
/// at 0.05 a 10 ms impact lasts 0.2 s of video. Call [`FrameClock::due`] once per simulation step
/// (`if`) to render at most one frame per step, or in a `while` loop to repeat a frame when steps
/// are longer than the frame interval.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameClock {
    fps: f64,
    speed: f64,
    next: u64,
}

/// Relative slack on frame times, absorbing rounding in accumulated simulation time.
const SLACK: f64 = 1e-9;

impl FrameClock {
    /// A clock at `fps` video frames per second showing `speed` simulated seconds per video
    /// second. Non-positive or non-finite values are replaced by 30 fps and speed 1.
    pub fn new(fps: f64, speed: f64) -> Self {
        let valid = |v: f64, default| if v.is_finite() && v > 0.0 { v } else { default };
        Self {
            fps: valid(fps, 30.0),
            speed: valid(speed, 1.0),
            next: 0,
        }
    }

    /// Simulated time of frame `k`, s.
    pub fn frame_time_s(&self, k: u64) -> f64 {
        k as f64 * self.speed / self.fps
    }

    /// Video time of frame `k`, s.
    pub fn video_time_s(&self, k: u64) -> f64 {
        k as f64 / self.fps
    }

    /// Index of the next frame to be emitted (= frames emitted so far).
    pub fn frames_emitted(&self) -> u64 {
        self.next
    }

    /// Whether the next frame is due at `sim_time_s`; if so, counts it as emitted.
    pub fn due(&mut self, sim_time_s: f64) -> bool {
        let t = self.frame_time_s(self.next);
        if sim_time_s + SLACK * t.abs().max(1.0) >= t {
            self.next += 1;
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steps of `dt` from 0 to `end` (by integer count, as a simulator does).
    fn due_steps(clock: &mut FrameClock, dt: f64, steps: u64) -> Vec<u64> {
        (0..=steps).filter(|&n| clock.due(n as f64 * dt)).collect()
    }

    #[test]
    fn real_time_frames_land_on_exact_steps() {
        // 1 ms steps, 25 fps: every 40th step, frame 0 at t = 0.
        let mut clock = FrameClock::new(25.0, 1.0);
        let steps = due_steps(&mut clock, 1e-3, 1000);
        let expected: Vec<u64> = (0..=25).map(|k| k * 40).collect();
        assert_eq!(steps, expected);
        assert_eq!(clock.frames_emitted(), 26);
    }

    #[test]
    fn slow_motion_shows_an_impact_over_many_frames() {
        // speed 0.05 at 30 fps: one frame per 1/600 s; 0.1 ms steps make it land on steps.
        let mut clock = FrameClock::new(30.0, 0.05);
        assert!((clock.frame_time_s(12) - 0.02).abs() < 1e-15);
        assert!((clock.video_time_s(12) - 0.4).abs() < 1e-15);
        let steps = due_steps(&mut clock, 1e-4, 100); // 10 ms of simulation
        assert_eq!(steps.len(), 7, "{steps:?}"); // frames at 0, 1/600, ..., 6/600 s
        assert_eq!(clock.frames_emitted() as f64 / 30.0, 7.0 / 30.0);
    }

    #[test]
    fn frame_is_emitted_at_the_first_step_at_or_after_its_time() {
        let mut clock = FrameClock::new(30.0, 1.0);
        let steps = due_steps(&mut clock, 1e-3, 100);
        // 1/30 s = 33.33 ms → step 34; 2/30 = 66.67 ms → step 67; 3/30 = 100 ms → step 100.
        assert_eq!(steps, vec![0, 34, 67, 100]);
    }

    #[test]
    fn a_while_loop_repeats_frames_for_long_steps() {
        let mut clock = FrameClock::new(100.0, 1.0);
        let mut count = 0;
        while clock.due(0.05) {
            count += 1;
        }
        assert_eq!(count, 6); // frames 0..=5 are due by 50 ms
    }

    #[test]
    fn invalid_rates_fall_back_to_defaults() {
        let clock = FrameClock::new(0.0, f64::NAN);
        assert_eq!(clock.frame_time_s(30), 1.0);
    }
}
