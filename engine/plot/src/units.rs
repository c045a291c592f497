//! The units of a log's columns, from their names (`force_measured_n` is in N, `true_qd_j2_rad_s`
//! in rad/s) by `forcelab_units`' table, and axis labels.

use crate::Log;
use forcelab_units::is_suffix;
pub use forcelab_units::suffix_unit;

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
            .is_some_and(is_suffix)
    })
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
    fn references_inherit_their_partner_unit() {
        let log = Log::parse("time_s,q_j2_rad,ref_q_j2,ref_force_n,ctl_regime\n", "x.csv").unwrap();
        assert_eq!(partner(&log, "ref_q_j2"), Some("q_j2_rad"));
        assert_eq!(unit_of(&log, "ref_q_j2"), "rad");
        assert_eq!(unit_of(&log, "ref_force_n"), "N");
        assert_eq!(unit_of(&log, "ctl_regime"), "");
        assert_eq!(
            axis_label(forcelab_units::quantity("rad/s"), "rad/s"),
            "angular velocity [rad/s]"
        );
    }
}
