//! Parameters shared by the task-space plugins (`explicit_force`, `impedance`,
//! `position_control`): the declaration [`VELOCITY_WINDOW`], written once for all three, and
//! the readers that shape declared values (x y z triples, windows, modes). Names, defaults and
//! ranges live in each plugin's `PARAMS` table; these readers add only what a table cannot say
//! (an array's length, whole numbers, the list of modes). Nothing here panics on user input.

use forcelab_sdk::{ControllerError, ParamSpec, ParamValue, Params};
use nalgebra::{Vector3, Vector6};

/// Default n of eq. 27 per joint: 5 for joints 1–3, 3 for the wrist (Volpe & Khosla §6.1);
/// the last value extends to further joints.
pub const DEFAULT_WINDOWS: &[f64] = &[5.0, 5.0, 5.0, 3.0, 3.0, 3.0];

/// `velocity_window`: n of eq. 27 per joint for the plugin's own velocity estimate.
pub const VELOCITY_WINDOW: ParamSpec = ParamSpec::number_or_array_of(
    c"velocity_window",
    c"cycles",
    DEFAULT_WINDOWS,
    c"n of eq. 27 (whole numbers): one for every joint, or an array extended with its last value",
)
.range(1.0, 10_000.0);

fn error(name: &str, what: impl std::fmt::Display) -> ControllerError {
    ControllerError::new(format!("parameter `{name}`: {what}"))
}

/// A declared number-or-array parameter as `n` values (a number broadcasts); it must have a
/// value (a default or the scene's).
pub fn values(p: &mut Params, name: &str, n: usize) -> Result<Vec<f64>, ControllerError> {
    p.get_vector(name, n)?
        .ok_or_else(|| error(name, "is required; the scene does not set it"))
}

/// A declared x y z triple (a number for all three axes, or three numbers).
pub fn axes(p: &mut Params, name: &str) -> Result<Vector3<f64>, ControllerError> {
    Ok(Vector3::from_vec(values(p, name, 3)?))
}

/// A declared x y z triple without a default: `None` when the scene does not set it.
pub fn optional_axes(p: &mut Params, name: &str) -> Result<Option<Vector3<f64>>, ControllerError> {
    Ok(p.get_vector(name, 3)?.map(Vector3::from_vec))
}

/// The 6-vector of a translational and a rotational 3-vector.
pub fn six(linear: Vector3<f64>, angular: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(
        linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
    )
}

/// [`VELOCITY_WINDOW`] for `n` joints: a number for every joint, or an array extended with its
/// last value (truncated) to `n`; whole numbers.
pub fn windows(p: &mut Params, n: usize) -> Result<Vec<usize>, ControllerError> {
    let name = "velocity_window";
    let values = match p.get(name)? {
        Some(ParamValue::Number(w)) => vec![w],
        Some(ParamValue::Numbers(v)) => v,
        _ => Vec::new(),
    };
    let Some(&last) = values.last() else {
        return Err(error(name, "expected a number or a non-empty array"));
    };
    (0..n)
        .map(|j| {
            let w = values.get(j).copied().unwrap_or(last);
            if w.fract() == 0.0 {
                Ok(w as usize)
            } else {
                Err(error(
                    name,
                    format!("expected whole numbers of cycles, found {w}"),
                ))
            }
        })
        .collect()
}

/// The declared string parameter `mode`, one of `choices` (name, value).
pub fn mode<T: Copy>(p: &mut Params, choices: &[(&str, T)]) -> Result<T, ControllerError> {
    let text = p.get_text("mode")?;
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
    use super::*;

    const SPECS: &[ParamSpec] = &[
        ParamSpec::text(c"mode", c"a", c""),
        ParamSpec::number_or_array(c"k", c"N/m", 4.0, c"").at_least(0.0),
        ParamSpec::number_or_array(c"lambda", c"kg", f64::NAN, c"").above(0.0),
        VELOCITY_WINDOW,
    ];

    fn params(values: &[(&str, ParamValue)]) -> Params {
        Params::new(
            "t",
            values.iter().map(|(k, v)| ((*k).to_owned(), v.clone())),
        )
        .with_specs(SPECS)
    }

    fn message<T: std::fmt::Debug>(r: Result<T, ControllerError>) -> String {
        r.err().map(|e| e.to_string()).unwrap_or_default()
    }

    #[test]
    fn triples_broadcast_and_are_checked() {
        assert_eq!(axes(&mut params(&[]), "k"), Ok(Vector3::repeat(4.0)));
        let two = ParamValue::Numbers(vec![1.0, 2.0]);
        assert!(message(axes(&mut params(&[("k", two)]), "k")).contains("array of 3 numbers"));
        let negative = ParamValue::Numbers(vec![1.0, -2.0, 3.0]);
        let msg = message(axes(&mut params(&[("k", negative)]), "k"));
        assert!(msg.contains("expected a value >= 0, found -2"), "{msg}");
        let msg = message(axes(&mut params(&[("k", ParamValue::Bool(true))]), "k"));
        assert!(msg.contains("`k`: expected a number or an array"), "{msg}");
        assert_eq!(optional_axes(&mut params(&[]), "lambda"), Ok(None));
        let lambda = ParamValue::Numbers(vec![1.0, 2.0, 3.0]);
        assert_eq!(
            optional_axes(&mut params(&[("lambda", lambda)]), "lambda"),
            Ok(Some(Vector3::new(1.0, 2.0, 3.0)))
        );
    }

    #[test]
    fn windows_and_modes() {
        let mut p = params(&[("mode", ParamValue::Text("b".into()))]);
        assert_eq!(windows(&mut p, 7), Ok(vec![5, 5, 5, 3, 3, 3, 3]));
        assert_eq!(mode(&mut p, &[("a", 1), ("b", 2)]), Ok(2));
        let mut p = params(&[("velocity_window", ParamValue::Numbers(vec![2.0, 4.0]))]);
        assert_eq!(windows(&mut p, 3), Ok(vec![2, 4, 4]));
        assert_eq!(mode(&mut p, &[("a", 1), ("b", 2)]), Ok(1));
        let mut p = params(&[
            ("mode", ParamValue::Text("c".into())),
            ("velocity_window", ParamValue::Number(2.5)),
        ]);
        assert!(message(windows(&mut p, 2)).contains("whole numbers"));
        let msg = message(mode(&mut p, &[("a", 1), ("b", 2)]));
        assert!(
            msg.contains("unknown mode \"c\" (known: \"a\", \"b\")"),
            "{msg}"
        );
        let mut p = params(&[("velocity_window", ParamValue::Number(0.0))]);
        assert!(message(windows(&mut p, 2)).contains("in [1, 10000]"));
    }
}
