//! Parameter readers shared by the `impedance` and `position_control` plugins
//! (`position_control` includes this file with `#[path]`). Every reader names the parameter in
//! its error; nothing here panics on user input.

use forcelab_sdk::{ControllerError, Params};
use nalgebra::{Vector3, Vector6};

/// Default n of eq. 27 per joint: 5 for joints 1–3, 3 for the wrist (Volpe & Khosla §6.1);
/// the last value extends to further joints.
pub const DEFAULT_WINDOWS: [usize; 6] = [5, 5, 5, 3, 3, 3];
/// Largest accepted `velocity_window`, cycles.
const MAX_WINDOW: f64 = 10_000.0;

fn error(name: &str, what: impl std::fmt::Display) -> ControllerError {
    ControllerError::new(format!("parameter `{name}`: {what}"))
}

/// A number or an array of `n` numbers (a scalar broadcasts), `None` when the scene does not
/// set it.
fn vector(p: &mut Params, name: &str, n: usize) -> Result<Option<Vec<f64>>, ControllerError> {
    let expected = || {
        error(
            name,
            format!("expected a number or an array of {n} numbers"),
        )
    };
    let values = match p.number(name) {
        Ok(x) => x.map(|x| vec![x; n]),
        Err(_) => p.numbers(name).map_err(|_| expected())?,
    };
    match values {
        Some(v) if v.len() != n => Err(expected()),
        other => Ok(other),
    }
}

/// `n` gains, finite and ≥ 0; `default` for each where the scene does not set them.
pub fn gains(
    p: &mut Params,
    name: &str,
    n: usize,
    default: f64,
) -> Result<Vec<f64>, ControllerError> {
    let values = vector(p, name, n)?.unwrap_or_else(|| vec![default; n]);
    match values.iter().find(|k| !(k.is_finite() && **k >= 0.0)) {
        Some(bad) => Err(error(
            name,
            format!("gains must be finite and >= 0, found {bad}"),
        )),
        None => Ok(values),
    }
}

/// Three per-axis gains (x, y, z), finite and ≥ 0.
pub fn axes(p: &mut Params, name: &str, default: f64) -> Result<Vector3<f64>, ControllerError> {
    Ok(Vector3::from_vec(gains(p, name, 3, default)?))
}

/// Three per-axis values that must be > 0 (masses, inertias).
pub fn positive_axes(
    p: &mut Params,
    name: &str,
    default: f64,
) -> Result<Vector3<f64>, ControllerError> {
    positive_axes_or(p, name, Vector3::repeat(default))
}

/// Three per-axis values that must be > 0, `default` (per axis) where the scene does not set
/// them.
pub fn positive_axes_or(
    p: &mut Params,
    name: &str,
    default: Vector3<f64>,
) -> Result<Vector3<f64>, ControllerError> {
    let v = match vector(p, name, 3)? {
        Some(v) => Vector3::from_vec(v),
        None => default,
    };
    match v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        Some(bad) => Err(error(name, format!("must be finite and > 0, found {bad}"))),
        None => Ok(v),
    }
}

/// Three finite values of any sign (e.g. a force), `default` where not set.
pub fn vector3(
    p: &mut Params,
    name: &str,
    default: Vector3<f64>,
) -> Result<Vector3<f64>, ControllerError> {
    let Some(v) = vector(p, name, 3)? else {
        return Ok(default);
    };
    match v.iter().find(|x| !x.is_finite()) {
        Some(bad) => Err(error(name, format!("expected finite numbers, found {bad}"))),
        None => Ok(Vector3::from_vec(v)),
    }
}

/// The 6-vector of a translational and a rotational 3-vector.
pub fn six(linear: Vector3<f64>, angular: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(
        linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
    )
}

/// `velocity_window`: n of eq. 27 per joint, a scalar for every joint or an array (extended
/// with its last value to `n` joints); default [`DEFAULT_WINDOWS`].
pub fn windows(p: &mut Params, n: usize) -> Result<Vec<usize>, ControllerError> {
    let name = "velocity_window";
    let values = match p.number(name) {
        Ok(Some(w)) => vec![w],
        Ok(None) => DEFAULT_WINDOWS.iter().map(|&w| w as f64).collect(),
        Err(_) => p
            .numbers(name)
            .map_err(|_| error(name, "expected a number or an array of numbers"))?
            .unwrap_or_default(),
    };
    let last = values.last().copied().unwrap_or(1.0);
    (0..n)
        .map(|j| {
            let w = values.get(j).copied().unwrap_or(last);
            if w.fract() == 0.0 && (1.0..=MAX_WINDOW).contains(&w) {
                Ok(w as usize)
            } else {
                Err(error(
                    name,
                    format!("expected whole numbers of cycles in 1..={MAX_WINDOW}, found {w}"),
                ))
            }
        })
        .collect()
}

/// The string parameter `mode`, one of `choices` (name, value); `default` when not set.
pub fn mode<T: Copy>(
    p: &mut Params,
    choices: &[(&str, T)],
    default: &str,
) -> Result<T, ControllerError> {
    let text = p.string_or("mode", default)?;
    choices
        .iter()
        .find(|(name, _)| *name == text)
        .map(|(_, m)| *m)
        .ok_or_else(|| {
            let known: Vec<String> = choices.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            error(
                "mode",
                format!("unknown mode \"{text}\" (known: {})", known.join(", ")),
            )
        })
}

#[cfg(test)]
mod tests {
    use forcelab_sdk::ParamValue;

    use super::*;

    fn params(values: &[(&str, ParamValue)]) -> Params {
        Params::new(
            "t",
            values.iter().map(|(k, v)| ((*k).to_owned(), v.clone())),
        )
    }

    fn message<T: std::fmt::Debug>(r: Result<T, ControllerError>) -> String {
        r.err().map(|e| e.to_string()).unwrap_or_default()
    }

    #[test]
    fn vectors_broadcast_and_are_checked() {
        let mut p = params(&[
            ("a", ParamValue::Number(2.0)),
            ("b", ParamValue::Numbers(vec![1.0, 2.0])),
            ("c", ParamValue::Numbers(vec![1.0, -2.0, 3.0])),
            ("d", ParamValue::Bool(true)),
            ("m", ParamValue::Numbers(vec![1.0, 0.0, 3.0])),
        ]);
        assert_eq!(axes(&mut p, "a", 0.0), Ok(Vector3::repeat(2.0)));
        assert_eq!(axes(&mut p, "z", 4.0), Ok(Vector3::repeat(4.0)));
        assert!(message(axes(&mut p, "b", 0.0)).contains("array of 3 numbers"));
        assert!(message(axes(&mut p, "c", 0.0)).contains("finite and >= 0, found -2"));
        assert!(message(axes(&mut p, "d", 0.0)).contains("`d`: expected a number"));
        assert!(message(positive_axes(&mut p, "m", 1.0)).contains("must be finite and > 0"));
        assert_eq!(
            vector3(&mut p, "c", Vector3::zeros()),
            Ok(Vector3::new(1.0, -2.0, 3.0))
        );
    }

    #[test]
    fn windows_and_modes() {
        let mut p = params(&[("mode", ParamValue::Text("b".into()))]);
        assert_eq!(windows(&mut p, 7), Ok(vec![5, 5, 5, 3, 3, 3, 3]));
        assert_eq!(mode(&mut p, &[("a", 1), ("b", 2)], "a"), Ok(2));
        let mut p = params(&[
            ("mode", ParamValue::Text("c".into())),
            ("velocity_window", ParamValue::Number(2.5)),
        ]);
        assert!(message(windows(&mut p, 2)).contains("whole numbers"));
        let msg = message(mode(&mut p, &[("a", 1), ("b", 2)], "a"));
        assert!(
            msg.contains("unknown mode \"c\" (known: \"a\", \"b\")"),
            "{msg}"
        );
    }
}
