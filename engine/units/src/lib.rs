//! forcelab's one table of units: each unit a `log.csv` column may be in, with the suffix its
//! column name ends in and the quantity it measures ([`UNITS`]).
//!
//! Both directions of the naming convention read it: the engine names a plugin channel's
//! column from its declared unit ([`unit_suffix`]: a channel `MezXVel` in `m/s` is the column
//! `ctl_MezXVel_m_s`), and the plots read a column's unit back from its name ([`suffix_unit`])
//! and label their axes with its quantity ([`quantity`]). No dependencies, so that
//! `forcelab-plot` can use it without knowing anything of the simulator.

#![forbid(unsafe_code)]

/// A unit of the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unit {
    /// How it is written (`"N·m"`, `"rad/s"`): the unit the plots show.
    pub symbol: &'static str,
    /// Other spellings a plugin may declare for it (`"N*m"`, `"Nm"`).
    pub aliases: &'static [&'static str],
    /// The `_`-separated tokens a column name in it ends with (`["rad", "s"]`: `_rad_s`).
    pub suffix: &'static [&'static str],
    /// The physical quantity it measures, for axis labels (`"torque"`).
    pub quantity: &'static str,
}

impl Unit {
    /// A unit with no other spelling.
    const fn new(
        symbol: &'static str,
        suffix: &'static [&'static str],
        quantity: &'static str,
    ) -> Self {
        Self {
            symbol,
            aliases: &[],
            suffix,
            quantity,
        }
    }
}

/// Every unit with a name suffix, longest suffix first: a column name is matched against them
/// in this order (`_n_s_m` is N·s/m, not m).
pub const UNITS: [Unit; 13] = [
    Unit::new("N·s/m", &["n", "s", "m"], "damping"),
    Unit::new("N/s", &["n", "s"], "force rate"),
    Unit::new("rad/s", &["rad", "s"], "angular velocity"),
    Unit::new("m/s", &["m", "s"], "velocity"),
    Unit::new("N/m", &["n", "m"], "stiffness"),
    Unit {
        symbol: "N·m",
        aliases: &["N*m", "Nm"],
        suffix: &["nm"],
        quantity: "torque",
    },
    Unit::new("N", &["n"], "force"),
    Unit::new("rad", &["rad"], "angle"),
    Unit::new("m", &["m"], "position"),
    Unit::new("J", &["j"], "energy"),
    Unit::new("s", &["s"], "time"),
    Unit::new("W", &["w"], "power"),
    Unit::new("Hz", &["hz"], "frequency"),
];

/// The column-name suffix of a unit (`"N"` → `_n`, `"N·m"` → `_nm`, `""` → none): the table's,
/// else the unit lower-cased with every character outside `[a-z0-9]` made `_` (`"kg"` → `_kg`).
pub fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        return String::new();
    }
    let known = UNITS
        .iter()
        .find(|u| u.symbol == unit || u.aliases.contains(&unit));
    if let Some(known) = known {
        return format!("_{}", known.suffix.join("_"));
    }
    let clean: String = unit
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    format!("_{clean}")
}

/// The unit a column name ends in (`force_measured_n` → `N`), if it ends in a known one after
/// at least one other token.
pub fn suffix_unit(name: &str) -> Option<&'static str> {
    let tokens: Vec<&str> = name.split('_').collect();
    UNITS
        .iter()
        .find(|u| tokens.len() > u.suffix.len() && tokens.ends_with(u.suffix))
        .map(|u| u.symbol)
}

/// Whether `text` is exactly a known suffix without its leading `_` (`rad_s`, `n`).
pub fn is_suffix(text: &str) -> bool {
    UNITS
        .iter()
        .any(|u| text.split('_').eq(u.suffix.iter().copied()))
}

/// The physical quantity a unit measures, for axis labels (`"value"` for one not in the
/// table).
pub fn quantity(unit: &str) -> &'static str {
    UNITS
        .iter()
        .find(|u| u.symbol == unit)
        .map_or("value", |u| u.quantity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_follow_the_naming_convention() {
        assert_eq!(unit_suffix("N"), "_n");
        assert_eq!(unit_suffix("N*m"), "_nm");
        assert_eq!(unit_suffix("N·m"), "_nm");
        assert_eq!(unit_suffix("Nm"), "_nm");
        assert_eq!(unit_suffix("rad/s"), "_rad_s");
        assert_eq!(unit_suffix("N·s/m"), "_n_s_m");
        assert_eq!(unit_suffix(""), "");
        assert_eq!(unit_suffix("kg"), "_kg");
        assert_eq!(unit_suffix("N*s"), "_n_s");
    }

    #[test]
    fn names_give_their_unit_back() {
        assert_eq!(suffix_unit("force_measured_n"), Some("N"));
        assert_eq!(suffix_unit("true_qd_j2_rad_s"), Some("rad/s"));
        assert_eq!(suffix_unit("tau_cmd_j1_nm"), Some("N·m"));
        // Rate commands (`controller.command = "rate"`) land on the velocity axes.
        assert_eq!(suffix_unit("rate_cmd_beam_joint_rad_s"), Some("rad/s"));
        assert_eq!(suffix_unit("rate_cmd_slide_m_s"), Some("m/s"));
        assert_eq!(suffix_unit("q_j2_rad"), Some("rad"));
        assert_eq!(suffix_unit("time_s"), Some("s"));
        assert_eq!(suffix_unit("true_in_contact"), None);
        assert_eq!(suffix_unit("n"), None);
        assert!(is_suffix("rad_s") && is_suffix("n") && !is_suffix("kg") && !is_suffix(""));
        assert_eq!(quantity("rad/s"), "angular velocity");
        assert_eq!(quantity("kg"), "value");
    }

    #[test]
    fn every_unit_and_spelling_round_trips_through_its_column_name() {
        for unit in UNITS {
            for spelling in std::iter::once(unit.symbol).chain(unit.aliases.iter().copied()) {
                let column = format!("ctl_x{}", unit_suffix(spelling));
                assert_eq!(suffix_unit(&column), Some(unit.symbol), "{spelling}");
            }
        }
    }
}
