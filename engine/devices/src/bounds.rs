//! The admissible interval of a configuration value, with the words that describe it: the one
//! range check of every device config's `validate()` (and of the scene reader's own keys),
//! through [`Bounds::check`] (in [`crate::error`], beside the error a value outside makes).

/// The allowed interval of a number: a lower bound (inclusive or not) and an inclusive upper
/// bound; NaN is never inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    min: f64,
    min_inclusive: bool,
    max: f64,
}

impl Bounds {
    /// Any finite number.
    pub const ANY: Bounds = Bounds {
        min: f64::NEG_INFINITY,
        min_inclusive: true,
        max: f64::INFINITY,
    };
    /// Strictly greater than zero.
    pub const POSITIVE: Bounds = Bounds {
        min: 0.0,
        min_inclusive: false,
        max: f64::INFINITY,
    };
    /// Zero or more.
    pub const NON_NEGATIVE: Bounds = Bounds {
        min: 0.0,
        min_inclusive: true,
        max: f64::INFINITY,
    };
    /// A probability: 0 to 1.
    pub const UNIT: Bounds = Bounds::NON_NEGATIVE.at_most(1.0);

    /// The same lower bound with an inclusive upper bound `max`.
    pub const fn at_most(self, max: f64) -> Bounds {
        Bounds { max, ..self }
    }

    /// `min..=max`.
    pub const fn between(min: f64, max: f64) -> Bounds {
        Bounds {
            min,
            min_inclusive: true,
            max,
        }
    }

    /// `-max..=max`.
    pub const fn within(max: f64) -> Bounds {
        Bounds::between(-max, max)
    }

    /// The upper bound (+∞ when there is none).
    pub const fn max(self) -> f64 {
        self.max
    }

    /// Integers `min..=max` (as numbers).
    pub const fn integers(min: u32, max: u32) -> Bounds {
        Bounds {
            min: min as f64,
            min_inclusive: true,
            max: max as f64,
        }
    }

    /// Whether `v` is finite and lies inside.
    pub fn contains(self, v: f64) -> bool {
        let above = if self.min_inclusive {
            v >= self.min
        } else {
            v > self.min
        };
        v.is_finite() && above && v <= self.max
    }

    /// `must be > 0 and ≤ 1000`, `must be finite`, ...
    pub fn describe(self) -> String {
        let mut parts = Vec::new();
        if self.min.is_finite() {
            let op = if self.min_inclusive { "≥" } else { ">" };
            parts.push(format!("{op} {}", number_text(self.min)));
        }
        if self.max.is_finite() {
            parts.push(format!("≤ {}", number_text(self.max)));
        }
        if parts.is_empty() {
            "must be finite".to_string()
        } else {
            format!("must be {}", parts.join(" and "))
        }
    }
}

/// A number as messages write it: plain from 1e-3 to below 1e6 (`0.25`, `3600`), with an
/// exponent beyond (`1e8`, `1.8e19`, `5e-324`), so that a bound or a rejected value never
/// takes twenty digits.
pub fn number_text(v: f64) -> String {
    let magnitude = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&magnitude) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_check_and_describe() {
        let b = Bounds::POSITIVE.at_most(1e6);
        assert!(b.contains(1e6) && !b.contains(0.0) && !b.contains(f64::NAN));
        assert_eq!(b.describe(), "must be > 0 and ≤ 1e6");
        assert_eq!(
            Bounds::between(1.0, 1e8).describe(),
            "must be ≥ 1 and ≤ 1e8"
        );
        assert_eq!(Bounds::within(0.5).describe(), "must be ≥ -0.5 and ≤ 0.5");
        assert_eq!(number_text(1.8e19), "1.8e19");
        assert_eq!(number_text(5e-324), "5e-324");
        assert_eq!(number_text(3600.0), "3600");
        assert_eq!(Bounds::ANY.describe(), "must be finite");
        assert_eq!(Bounds::integers(4, 32).describe(), "must be ≥ 4 and ≤ 32");
        let e = Bounds::UNIT.check("resolver", "flicker_probability", 2.0);
        assert_eq!(
            e.map_err(|e| e.to_string()),
            Err("resolver: flicker_probability = 2 is invalid: must be ≥ 0 and ≤ 1".into())
        );
    }
}
