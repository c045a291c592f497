//! A column of `log.csv` with its unit ([`Channel`]), and the column-name suffix of a unit.

/// A recorded channel: one CSV column.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Channel {
    /// Column name; by convention it ends in its unit (`_m`, `_rad`, `_n`, `_nm`, `_s`...).
    pub name: String,
    /// Unit in SI notation (`"N"`, `"rad/s"`, `""` for dimensionless).
    pub unit: String,
}

impl Channel {
    /// A channel called `name` in `unit`.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            unit: unit.into(),
        }
    }
}

/// Column-name suffix for a unit, following the project's naming convention.
pub fn unit_suffix(unit: &str) -> String {
    match unit {
        "" => String::new(),
        "N" => "_n".into(),
        "N*m" | "N·m" | "Nm" => "_nm".into(),
        "rad/s" => "_rad_s".into(),
        "m/s" => "_m_s".into(),
        other => {
            let clean: String = other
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
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_follow_the_naming_convention() {
        assert_eq!(unit_suffix("N"), "_n");
        assert_eq!(unit_suffix("rad/s"), "_rad_s");
        assert_eq!(unit_suffix(""), "");
        assert_eq!(unit_suffix("kg"), "_kg");
    }
}
