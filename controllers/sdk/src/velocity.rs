//! Joint velocity by n-cycle differencing (Volpe & Khosla, eq. 27).

/// Joint velocity estimate `v = (p(t) − p(t − nT)) / (nT)`, each joint with its own window `n`.
///
/// During warm-up, with `k < n` past samples, it uses `(p(t) − p(t − kT)) / (kT)`, and zero at
/// the first sample. [`update`](Self::update) does not allocate: the past samples live in a ring
/// buffer sized at construction.
///
/// ```
/// use forcelab_sdk::DifferencingVelocity;
/// let mut v = DifferencingVelocity::new(&[2], 0.5);
/// assert_eq!(v.update(&[0.0]), &[0.0]); // first sample
/// assert_eq!(v.update(&[1.0]), &[2.0]); // warm-up: k = 1
/// assert_eq!(v.update(&[3.0]), &[3.0]); // (3 − 0) / (2 · 0.5)
/// ```
#[derive(Debug, Clone)]
pub struct DifferencingVelocity {
    windows: Vec<usize>,
    period_s: f64,
    /// `depth` rows of `n_joints` samples; row `head` is the newest.
    history: Vec<f64>,
    depth: usize,
    head: usize,
    count: usize,
    velocity: Vec<f64>,
}

impl DifferencingVelocity {
    /// An estimator for `windows.len()` joints sampled every `period_s` seconds; joint `j`
    /// differences over `windows[j]` cycles (a window of 0 counts as 1).
    pub fn new(windows: &[usize], period_s: f64) -> Self {
        let windows: Vec<usize> = windows.iter().map(|&n| n.max(1)).collect();
        let depth = windows.iter().copied().max().unwrap_or(1) + 1;
        let n = windows.len();
        Self {
            windows,
            period_s,
            history: vec![0.0; depth * n],
            depth,
            head: 0,
            count: 0,
            velocity: vec![0.0; n],
        }
    }

    /// Number of joints.
    pub fn n_joints(&self) -> usize {
        self.windows.len()
    }

    /// Adds the positions of this cycle and returns the velocity estimate, rad/s or m/s.
    ///
    /// # Panics
    /// If `q.len()` differs from the number of windows given to [`new`](Self::new).
    pub fn update(&mut self, q: &[f64]) -> &[f64] {
        let n = self.n_joints();
        assert_eq!(
            q.len(),
            n,
            "DifferencingVelocity: {} positions for {n} joints",
            q.len()
        );
        self.head = (self.head + 1) % self.depth;
        self.history[self.head * n..(self.head + 1) * n].copy_from_slice(q);
        self.count = (self.count + 1).min(self.depth);
        for (j, v) in self.velocity.iter_mut().enumerate() {
            let k = self.windows[j].min(self.count - 1);
            *v = if k == 0 {
                0.0
            } else {
                let past = (self.head + self.depth - k) % self.depth;
                (q[j] - self.history[past * n + j]) / (k as f64 * self.period_s)
            };
        }
        &self.velocity
    }

    /// The last estimate (zeros before the first update).
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }

    /// Forgets all past samples: the next update is a first sample again.
    pub fn reset(&mut self) {
        self.count = 0;
        self.head = 0;
        self.velocity.fill(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn ramp_gives_its_slope_once_warm() {
        let period_s = 0.01;
        let mut v = DifferencingVelocity::new(&[1, 3, 5], period_s);
        for k in 0..20 {
            let t = k as f64 * period_s;
            let est = v.update(&[2.0 * t, -t, 0.5 * t]).to_vec();
            if k == 0 {
                assert_eq!(est, vec![0.0; 3]);
            } else {
                // A ramp gives its slope in warm-up too: (p(t) − p(t − kT)) / (kT).
                assert!(close(&est, &[2.0, -1.0, 0.5]), "tick {k}: {est:?}");
            }
        }
    }

    #[test]
    fn warm_up_uses_the_samples_it_has() {
        let mut v = DifferencingVelocity::new(&[3], 1.0);
        let q = [0.0, 1.0, 4.0, 9.0, 16.0];
        let expected = [0.0, 1.0, 2.0, 3.0, 5.0]; // k = 0, 1, 2, 3, 3
        for (qi, ei) in q.iter().zip(expected) {
            assert!(close(v.update(&[*qi]), &[ei]));
        }
        v.reset();
        assert_eq!(v.update(&[100.0]), &[0.0]);
        assert_eq!(v.update(&[101.0]), &[1.0]);
    }

    #[test]
    fn windows_of_zero_count_as_one() {
        let mut v = DifferencingVelocity::new(&[0], 0.5);
        v.update(&[0.0]);
        assert_eq!(v.update(&[1.0]), &[2.0]);
    }
}
