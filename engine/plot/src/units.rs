//! Units and quantities from forcelab column names (`force_measured_n` is in N, `true_qd_j2_rad_s` in rad/s).

use crate::Log;

/// Unit suffixes (as `_`-separated tokens at the end of a name) and their display form, longest first.
const SUFFIXES: [(&[&str], &str); 13] = [
    (&["n", "s", "m"], "N·s/m"),
    (&["n", "s"], "N/s"),
    (&["rad", "s"], "rad/s"),
    (&["m", "s"], "m/s"),
    (&["n", "m"], "N/m"),
    (&["nm"], "N·m"),
    (&["n"], "N"),
    (&["rad"], "rad"),
    (&["m"], "m"),
    (&["j"], "J"),
    (&["s"], "s"),
    (&["w"], "W"),
    (&["hz"], "Hz"),
];

/// The unit a column name ends in, if it ends in a known one.
pub fn suffix_unit(name: &str) -> Option<&'static str> {
    let tokens: Vec<&str> = name.split('_').collect();
    SUFFIXES
        .iter()
        .find(|(suffix, _)| tokens.len() > suffix.len() && tokens.ends_with(suffix))
        .map(|(_, unit)| *unit)
}

/// The unit of a column: its suffix's, or for a unitless `ref_X` the unit of the column `X_<unit>`.
pub fn unit_of(log: &Log, name: &str) -> &'static str {
    suffix_unit(name)
        .or_else(|| partner(log, name).and_then(suffix_unit))
        .unwrap_or("")
}

/// For `ref_X`, the measured column `X_<unit>` it is the reference of, if the log has one.
pub fn partner<'a>(log: &'a Log, name: &str) -> Option<&'a str> {
    let target = name.strip_prefix("ref_")?;
    log.names().find(|n| {
        n.strip_prefix(target)
            .and_then(|rest| rest.strip_prefix('_'))
            .is_some_and(|rest| {
                SUFFIXES
                    .iter()
                    .any(|(suffix, _)| rest.split('_').eq(suffix.iter().copied()))
            })
    })
}

/// The physical quantity a unit measures, for axis labels.
pub fn quantity(unit: &str) -> &'static str {
    match unit {
        "N" => "force",
        "N·m" => "torque",
        "rad" => "angle",
        "rad/s" => "angular velocity",
        "m" => "position",
        "m/s" => "velocity",
        "J" => "energy",
        "s" => "time",
        "W" => "power",
        "Hz" => "frequency",
        "N/m" => "stiffness",
        "N·s/m" => "damping",
        "N/s" => "force rate",
        _ => "value",
    }
}

/// An axis label: `quantity [unit]`, or just the quantity when there is no unit.
pub fn axis_label(quantity: &str, unit: &str) -> String {
    if unit.is_empty() {
        quantity.to_string()
    } else {
        format!("{quantity} [{unit}]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes() {
        assert_eq!(suffix_unit("force_measured_n"), Some("N"));
        assert_eq!(suffix_unit("true_qd_j2_rad_s"), Some("rad/s"));
        assert_eq!(suffix_unit("tau_cmd_j1_nm"), Some("N·m"));
        // Rate commands (`controller.command = "rate"`) land on the velocity axes.
        assert_eq!(suffix_unit("rate_cmd_beam_joint_rad_s"), Some("rad/s"));
        assert_eq!(suffix_unit("rate_cmd_slide_m_s"), Some("m/s"));
        assert_eq!(quantity("rad/s"), "angular velocity");
        assert_eq!(suffix_unit("q_j2_rad"), Some("rad"));
        assert_eq!(suffix_unit("time_s"), Some("s"));
        assert_eq!(suffix_unit("true_in_contact"), None);
        assert_eq!(suffix_unit("n"), None);
    }

    #[test]
    fn references_inherit_their_partner_unit() {
        let log = Log::parse("time_s,q_j2_rad,ref_q_j2,ref_force_n,ctl_regime\n", "x.csv").unwrap();
        assert_eq!(partner(&log, "ref_q_j2"), Some("q_j2_rad"));
        assert_eq!(unit_of(&log, "ref_q_j2"), "rad");
        assert_eq!(unit_of(&log, "ref_force_n"), "N");
        assert_eq!(unit_of(&log, "ctl_regime"), "");
        assert_eq!(
            axis_label(quantity("rad/s"), "rad/s"),
            "angular velocity [rad/s]"
        );
    }
}
