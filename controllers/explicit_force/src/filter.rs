//! The first-order low-pass filter `a/(s+a)` of Volpe & Khosla eq. 5 and 6, discretised exactly.

/// First-order low-pass `Y(s)/U(s) = a/(s+a)` (unity DC gain, −3 dB at ω = a rad/s).
///
/// Discretisation: step invariance (exact for a piecewise-constant input), with the sample
/// `u_k` taken as the input over the period that ends at tick k, so that the output reacts to
/// the sample of the same tick (no added delay):
///
/// `y_k = α·y_{k−1} + (1 − α)·u_k`, with `α = e^{−aT}`.
///
/// The pole maps exactly to `z = e^{−aT}`; from rest, a unit step at tick 0 gives
/// `y_k = 1 − e^{−a(k+1)T}`, the continuous response one period after the step. The first
/// sample initialises the state (`y_0 = u_0`), so a filter started on a steady signal shows no
/// start-up transient.
#[derive(Debug, Clone)]
pub struct LowPass {
    alpha: f64,
    state: Option<f64>,
}

impl LowPass {
    /// A filter with corner `a_rad_s` (rad/s) sampled every `period_s` seconds.
    pub fn new(a_rad_s: f64, period_s: f64) -> Self {
        Self {
            alpha: (-a_rad_s * period_s).exp(),
            state: None,
        }
    }

    /// Filters the sample of this tick and returns the output.
    pub fn update(&mut self, u: f64) -> f64 {
        let y = match self.state {
            None => u,
            Some(y) => self.alpha * y + (1.0 - self.alpha) * u,
        };
        self.state = Some(y);
        y
    }

    /// Forgets the state: the next sample initialises it again.
    pub fn reset(&mut self) {
        self.state = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 1.0 / 300.0;

    #[test]
    fn step_response_is_the_continuous_one_sampled() {
        let a = 10.0;
        let mut f = LowPass::new(a, T);
        assert_eq!(f.update(0.0), 0.0);
        for k in 0..300 {
            let y = f.update(1.0);
            let exact = 1.0 - (-a * (k + 1) as f64 * T).exp();
            assert!((y - exact).abs() < 1e-12, "tick {k}: {y} vs {exact}");
        }
    }

    #[test]
    fn minus_3_db_and_45_degrees_at_the_corner() {
        let a = 10.0;
        let mut f = LowPass::new(a, T);
        // Correlate the output with sin and cos over whole periods once the transient
        // (time constant 0.1 s) is gone: y = A·sin(at − φ) gives (A cos φ, −A sin φ).
        let (mut in_phase, mut quadrature, mut n) = (0.0, 0.0, 0.0);
        let period_ticks = 2.0 * std::f64::consts::PI / (a * T);
        let last = (300.0 * period_ticks).round() as usize;
        let first = last - (100.0 * period_ticks).round() as usize;
        for k in 0..last {
            let phase = a * k as f64 * T;
            let y = f.update(phase.sin());
            if k >= first {
                in_phase += y * phase.sin();
                quadrature += y * phase.cos();
                n += 1.0;
            }
        }
        let gain = 2.0 * f64::hypot(in_phase, quadrature) / n;
        let lag = f64::atan2(-quadrature, in_phase);
        let db = 20.0 * gain.log10();
        assert!((db + 3.0103).abs() < 0.05, "{db} dB at the corner");
        // 45° to within one sample's phase (aT = 0.033 rad = 1.9°).
        assert!(
            (lag - std::f64::consts::FRAC_PI_4).abs() < a * T,
            "lag {lag} rad"
        );
    }

    #[test]
    fn first_sample_initialises_and_reset_forgets() {
        let mut f = LowPass::new(10.0, T);
        assert_eq!(f.update(5.0), 5.0);
        assert_eq!(f.update(5.0), 5.0);
        f.reset();
        assert_eq!(f.update(-2.0), -2.0);
    }
}
