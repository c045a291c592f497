//! The joint-torque table: parsing the CSV and sampling it in time.

use forcelab_sdk::ControllerError;

/// How the table is read between two rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Linear between the two rows around the time.
    Linear,
    /// Zero-order hold: the last row at or before the time.
    Zoh,
}

impl Interpolation {
    /// The mode named by parameter `interpolation`.
    pub fn parse(name: &str) -> Result<Self, ControllerError> {
        match name {
            "linear" => Ok(Self::Linear),
            "zoh" => Ok(Self::Zoh),
            other => Err(ControllerError::new(format!(
                "parameter `interpolation`: expected \"linear\" or \"zoh\", found \"{other}\""
            ))),
        }
    }
}

/// Times within this of a row's time count as that row's time, s (absorbs `tick · period`
/// rounding).
const TIME_TOLERANCE_S: f64 = 1e-9;

/// A torque table with rows in strictly increasing time and columns in robot joint order.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    times_s: Vec<f64>,
    /// Row-major, `n_joints` torques (N·m or N) per row.
    torques: Vec<f64>,
    n_joints: usize,
}

/// Where in the file an error is.
struct Location<'a> {
    file: &'a str,
    line: usize,
    column: usize,
    header: Option<&'a str>,
}

impl Location<'_> {
    fn error(&self, message: impl std::fmt::Display) -> ControllerError {
        let name = self.header.map(|h| format!(" (`{h}`)")).unwrap_or_default();
        ControllerError::new(format!(
            "torque table `{}`, line {}, column {}{name}: {message}",
            self.file, self.line, self.column
        ))
    }
}

fn at(file: &str, line: usize, column: usize) -> Location<'_> {
    Location {
        file,
        line,
        column,
        header: None,
    }
}

/// Column → joint index for every column after `time_s`.
fn parse_header(
    header: &str,
    file: &str,
    joints: &[String],
) -> Result<Vec<usize>, ControllerError> {
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names[0] != "time_s" {
        return Err(at(file, 1, 1).error(format!(
            "the first column must be `time_s`, found `{}`",
            names[0]
        )));
    }
    let mut to_joint = Vec::with_capacity(names.len() - 1);
    for (i, name) in names.iter().enumerate().skip(1) {
        let joint = joints.iter().position(|j| j == name).ok_or_else(|| {
            at(file, 1, i + 1).error(format!(
                "`{name}` is not a joint of the robot (joints: {})",
                joints.join(", ")
            ))
        })?;
        if to_joint.contains(&joint) {
            return Err(at(file, 1, i + 1).error(format!("joint `{name}` has two columns")));
        }
        to_joint.push(joint);
    }
    if let Some(missing) = (0..joints.len()).find(|j| !to_joint.contains(j)) {
        return Err(at(file, 1, names.len() + 1)
            .error(format!("no column for robot joint `{}`", joints[missing])));
    }
    Ok(to_joint)
}

impl Table {
    /// Parses the CSV `text` of file `file` for a robot with these joints.
    pub fn parse(text: &str, file: &str, joints: &[String]) -> Result<Self, ControllerError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
        let header = lines.next().map_or("", |(_, l)| l);
        let to_joint = parse_header(header, file, joints)?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut table = Self {
            times_s: Vec::new(),
            torques: Vec::new(),
            n_joints: joints.len(),
        };
        let mut row = vec![0.0; names.len()];
        for (line, content) in lines.filter(|(_, l)| !l.trim().is_empty()) {
            parse_row(content, &names, &mut row, |column| Location {
                file,
                line,
                column,
                header: names.get(column - 1).copied(),
            })?;
            table.push(&row, &to_joint, at(file, line, 1))?;
        }
        if table.times_s.is_empty() {
            return Err(at(file, 2, 1).error("the table has no data rows"));
        }
        Ok(table)
    }

    /// Appends a parsed row (`time_s` then the columns) in joint order.
    fn push(
        &mut self,
        row: &[f64],
        to_joint: &[usize],
        at: Location<'_>,
    ) -> Result<(), ControllerError> {
        if let Some(&last) = self.times_s.last() {
            if row[0] <= last {
                return Err(at.error(format!(
                    "time {} s is not after the previous row's {last} s",
                    row[0]
                )));
            }
        }
        self.times_s.push(row[0]);
        let start = self.torques.len();
        self.torques.resize(start + self.n_joints, 0.0);
        for (value, &joint) in row[1..].iter().zip(to_joint) {
            self.torques[start + joint] = *value;
        }
        Ok(())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.times_s.len()
    }

    fn row(&self, index: usize) -> &[f64] {
        &self.torques[index * self.n_joints..(index + 1) * self.n_joints]
    }

    /// Moves `cursor` to the last row at or before `time_s` (row 0 before the first row).
    fn seek(&self, cursor: &mut usize, time_s: f64) {
        let t = time_s + TIME_TOLERANCE_S;
        while *cursor + 1 < self.rows() && self.times_s[*cursor + 1] <= t {
            *cursor += 1;
        }
        while *cursor > 0 && self.times_s[*cursor] > t {
            *cursor -= 1;
        }
    }

    /// Writes the torques at `time_s` into `out` and returns the row in use; `cursor` is the
    /// caller's search start, kept between calls (no allocation).
    pub fn sample(
        &self,
        mode: Interpolation,
        cursor: &mut usize,
        time_s: f64,
        out: &mut [f64],
    ) -> usize {
        self.seek(cursor, time_s);
        let i = *cursor;
        let before_first = time_s <= self.times_s[0];
        if mode == Interpolation::Zoh || before_first || i + 1 == self.rows() {
            out.copy_from_slice(self.row(i));
            return i;
        }
        let (t0, t1) = (self.times_s[i], self.times_s[i + 1]);
        let alpha = ((time_s - t0) / (t1 - t0)).clamp(0.0, 1.0);
        for ((o, a), b) in out.iter_mut().zip(self.row(i)).zip(self.row(i + 1)) {
            *o = a + alpha * (b - a);
        }
        i
    }
}

/// Parses the fields of one data line into `row`.
fn parse_row<'a>(
    content: &str,
    names: &[&str],
    row: &mut [f64],
    at: impl Fn(usize) -> Location<'a>,
) -> Result<(), ControllerError> {
    let fields: Vec<&str> = content.split(',').map(str::trim).collect();
    if fields.len() != names.len() {
        let column = fields.len().min(names.len()) + 1;
        return Err(at(column).error(format!(
            "expected {} fields, found {}",
            names.len(),
            fields.len()
        )));
    }
    for (i, field) in fields.iter().enumerate() {
        row[i] = field
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| at(i + 1).error(format!("expected a finite number, found `{field}`")))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joints() -> Vec<String> {
        vec!["a".into(), "b".into()]
    }

    fn parse(text: &str) -> Result<Table, String> {
        Table::parse(text, "t.csv", &joints()).map_err(|e| e.to_string())
    }

    #[test]
    fn columns_are_matched_by_name_and_sampled() {
        let table = parse("time_s, b, a\n0.0, 10, 1\n1.0, 20, 2\n\n").unwrap();
        let mut cursor = 0;
        let mut out = [0.0; 2];
        let mut at = |mode, t| {
            let row = table.sample(mode, &mut cursor, t, &mut out);
            (row, out)
        };
        assert_eq!(at(Interpolation::Linear, -1.0), (0, [1.0, 10.0]));
        assert_eq!(at(Interpolation::Linear, 0.25), (0, [1.25, 12.5]));
        assert_eq!(at(Interpolation::Zoh, 0.75), (0, [1.0, 10.0]));
        assert_eq!(at(Interpolation::Zoh, 1.0 - 1e-12), (1, [2.0, 20.0]));
        assert_eq!(at(Interpolation::Linear, 5.0), (1, [2.0, 20.0]));
        assert_eq!(at(Interpolation::Linear, 0.5), (0, [1.5, 15.0]));
    }

    #[test]
    fn errors_name_file_line_and_column() {
        assert_eq!(
            parse("time_s,a\n0,1\n").unwrap_err(),
            "torque table `t.csv`, line 1, column 3: no column for robot joint `b`"
        );
        assert_eq!(
            parse("time_s,a,b,c\n").unwrap_err(),
            "torque table `t.csv`, line 1, column 4: `c` is not a joint of the robot (joints: a, b)"
        );
        assert_eq!(
            parse("t,a,b\n").unwrap_err(),
            "torque table `t.csv`, line 1, column 1: the first column must be `time_s`, found `t`"
        );
        assert_eq!(
            parse("time_s,a,b\n0,1,2\n1,x,2\n").unwrap_err(),
            "torque table `t.csv`, line 3, column 2 (`a`): expected a finite number, found `x`"
        );
        assert_eq!(
            parse("time_s,a,b\n0,1,2\n0,1,2\n").unwrap_err(),
            "torque table `t.csv`, line 3, column 1: time 0 s is not after the previous row's 0 s"
        );
        assert_eq!(
            parse("time_s,a,b\n0,1\n").unwrap_err(),
            "torque table `t.csv`, line 2, column 3 (`b`): expected 3 fields, found 2"
        );
        assert_eq!(
            parse("time_s,a,b\n").unwrap_err(),
            "torque table `t.csv`, line 2, column 1: the table has no data rows"
        );
        assert!(parse("time_s,a,a,b\n").unwrap_err().contains("two columns"));
    }
}
