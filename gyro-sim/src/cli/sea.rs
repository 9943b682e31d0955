//! `optimize --sea FILE`: a sea of weighted harmonic cases of prescribed pitch, read from
//! a scatter diagram (`.csv`, header `amplitude_deg,period_s,probability` in any order)
//! or a case list (`.json`, an array of objects with those three fields). Each case's
//! weight is its probability; they need not sum to 1 (docs/pto.md §3).
//!
//! Hand-written rather than with the `csv` crate: three numeric columns, whose every error
//! must name the file, line and column, are a few lines of `split(',')`.

use std::path::Path;

use gyro_engine::excitation::Harmonic;
use gyro_engine::studies::SeaState;
use serde::{Deserialize, Serialize};

use super::CliError;
use super::args::{Num, amplitude_deg};
use super::budget::period;

/// The most cases a sea may hold (each is a run per evaluation).
pub const MAX_CASES: usize = 10_000;

/// The columns of a scatter diagram (and the fields of a case list).
const COLUMNS: [&str; 3] = ["amplitude_deg", "period_s", "probability"];

/// One case as read: the pitch amplitude in degrees, the period and the weight.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SeaCase {
    /// Pitch amplitude θ_a, degrees.
    pub amplitude_deg: f64,
    /// Wave period T, s.
    pub period_s: f64,
    /// Weight p_i ≥ 0.
    pub probability: f64,
}

impl SeaCase {
    /// The engine's case (pitch only).
    pub fn state(&self) -> SeaState {
        SeaState {
            excitation: Harmonic::from_degrees([0.0, self.amplitude_deg, 0.0], self.period_s)
                .expect("checked amplitude and period"),
            probability: self.probability,
        }
    }
}

/// Reads and checks `path` (`--sea`).
pub fn read(path: &Path) -> Result<Vec<SeaCase>, CliError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Usage(format!("--sea: cannot read {shown}: {e}")))?;
    // A byte-order mark, as spreadsheet programs write, is not part of the header.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let cases = match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => from_csv(&shown, text)?,
        Some("json") => from_json(&shown, text)?,
        _ => {
            return Err(CliError::flag(
                "--sea",
                "a scatter diagram FILE.csv or a case list FILE.json",
                &format!("`{shown}`"),
            ));
        }
    };
    check_all(&shown, &cases)?;
    Ok(cases)
}

/// A scatter diagram: a header naming the three columns, then one case per line (blank
/// lines and lines starting with `#` skipped).
fn from_csv(file: &str, text: &str) -> Result<Vec<SeaCase>, CliError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_at, header)) = lines.next() else {
        return Err(CliError::Usage(format!(
            "{file}: expected a header `{}`, found an empty file",
            COLUMNS.join(",")
        )));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut order = [0usize; 3];
    for (slot, want) in order.iter_mut().zip(COLUMNS) {
        *slot = names.iter().position(|n| *n == want).ok_or_else(|| {
            CliError::Usage(format!(
                "{file}:{}:1: expected a header with the columns {}, found `{header}`",
                header_at + 1,
                COLUMNS.join(", ")
            ))
        })?;
    }
    let mut cases = Vec::new();
    for (at, line) in lines {
        if cases.len() == MAX_CASES {
            return Err(too_many(file));
        }
        let fields = fields_with_columns(line);
        if fields.len() != names.len() {
            return Err(CliError::Usage(format!(
                "{file}:{}:1: expected {} fields, found {}",
                at + 1,
                names.len(),
                fields.len()
            )));
        }
        let value = |i: usize| -> Result<f64, CliError> {
            let (column, text) = fields[order[i]];
            text.parse::<f64>().map_err(|_| {
                CliError::Usage(format!(
                    "{file}:{}:{column}: expected a number ({}), found `{text}`",
                    at + 1,
                    COLUMNS[i]
                ))
            })
        };
        let case = SeaCase {
            amplitude_deg: value(0)?,
            period_s: value(1)?,
            probability: value(2)?,
        };
        let column = |i: usize| fields[order[i]].0;
        check(&case, |field| {
            let i = COLUMNS.iter().position(|c| *c == field).unwrap_or(0);
            format!("{file}:{}:{}", at + 1, column(i))
        })?;
        cases.push(case);
    }
    Ok(cases)
}

/// The line's comma-separated fields, trimmed, with the 1-based column each starts at.
fn fields_with_columns(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = 0;
    for part in line.split(',') {
        let lead = part.len() - part.trim_start().len();
        out.push((line[..start + lead].chars().count() + 1, part.trim()));
        start += part.len() + 1;
    }
    out
}

/// A case list: `[{"amplitude_deg": …, "period_s": …, "probability": …}, …]`.
fn from_json(file: &str, text: &str) -> Result<Vec<SeaCase>, CliError> {
    let cases: Vec<SeaCase> = serde_json::from_str(text).map_err(|e| {
        CliError::Usage(format!(
            "{file}:{}:{}: expected a list of cases {{{}}}: {e}",
            e.line(),
            e.column(),
            COLUMNS.join(", ")
        ))
    })?;
    if cases.len() > MAX_CASES {
        return Err(too_many(file));
    }
    for (i, case) in cases.iter().enumerate() {
        check(case, |field| format!("{file}: case {} ({field})", i + 1))?;
    }
    Ok(cases)
}

fn too_many(file: &str) -> CliError {
    CliError::Usage(format!(
        "{file}: expected at most {MAX_CASES} cases, found more"
    ))
}

/// One case's numbers, by the checks of the flags they stand for (`--pitch-deg`,
/// `--period`); `at(field)` says where the field is.
fn check(case: &SeaCase, at: impl Fn(&str) -> String) -> Result<(), CliError> {
    let num = |value: f64| Num {
        value,
        text: value.to_string(),
    };
    amplitude_deg(&at("amplitude_deg"), &num(case.amplitude_deg))?;
    period(&at("period_s"), case.period_s, &case.period_s.to_string())?;
    if !(case.probability.is_finite() && case.probability >= 0.0) {
        return Err(CliError::flag(
            &at("probability"),
            "a weight ≥ 0",
            &case.probability.to_string(),
        ));
    }
    Ok(())
}

/// The sea as a whole: at least one case, weights summing to more than 0.
fn check_all(file: &str, cases: &[SeaCase]) -> Result<(), CliError> {
    if cases.is_empty() {
        return Err(CliError::Usage(format!(
            "{file}: expected at least one case, found none"
        )));
    }
    if cases.iter().map(|c| c.probability).sum::<f64>() <= 0.0 {
        return Err(CliError::Usage(format!(
            "{file}: expected probabilities summing to more than 0, found all 0"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scatter_diagram_reads_in_any_column_order() {
        let text =
            "# T = 5 and 8 s\r\nperiod_s, probability,amplitude_deg\r\n5,0.7,8\n\n8, 0.3, 5\n";
        let cases = from_csv("s.csv", text).unwrap();
        assert_eq!(
            cases,
            [
                SeaCase {
                    amplitude_deg: 8.0,
                    period_s: 5.0,
                    probability: 0.7
                },
                SeaCase {
                    amplitude_deg: 5.0,
                    period_s: 8.0,
                    probability: 0.3
                }
            ]
        );
    }

    #[test]
    fn a_byte_order_mark_is_not_part_of_the_header() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.csv");
        std::fs::write(&path, "\u{feff}amplitude_deg,period_s,probability\n8,5,1\n").unwrap();
        assert_eq!(read(&path).unwrap().len(), 1);
        let bad = dir.path().join("s.txt");
        std::fs::write(&bad, "").unwrap();
        assert!(matches!(read(&bad), Err(CliError::Usage(m)) if m.starts_with("--sea: expected")));
    }

    #[test]
    fn scatter_errors_name_the_line_and_column() {
        let err = |text: &str| match from_csv("s.csv", text) {
            Err(CliError::Usage(m)) => m,
            other => panic!("{other:?}"),
        };
        let h = "amplitude_deg,period_s,probability\n";
        assert_eq!(
            err(&format!("{h}8,5,0.5\n8, x5,0.5\n")),
            "s.csv:3:4: expected a number (period_s), found `x5`"
        );
        assert_eq!(
            err(&format!("{h}8,-5,0.5\n")),
            "s.csv:2:3: expected a period in seconds from 0.01 to 86400, found -5"
        );
        assert_eq!(
            err(&format!("{h}8,5,-1\n")),
            "s.csv:2:5: expected a weight ≥ 0, found -1"
        );
        assert_eq!(
            err(&format!("{h}8,5\n")),
            "s.csv:2:1: expected 3 fields, found 2"
        );
        assert!(err("hs,tp,probability\n").starts_with("s.csv:1:1: expected a header"));
        assert!(err("").contains("empty file"));
    }

    #[test]
    fn a_case_list_reads_and_its_errors_are_located() {
        let ok = r#"[{"amplitude_deg": 8, "period_s": 5, "probability": 1}]"#;
        assert_eq!(from_json("c.json", ok).unwrap()[0].period_s, 5.0);
        let Err(CliError::Usage(m)) =
            from_json("c.json", "[{\"amplitude_deg\": 8,\n \"period\": 5}]")
        else {
            panic!()
        };
        assert!(m.starts_with("c.json:2:9: expected a list of cases"), "{m}");
        let bad = r#"[{"amplitude_deg": 8, "period_s": 5, "probability": 1},
                      {"amplitude_deg": 95, "period_s": 5, "probability": 1}]"#;
        let Err(CliError::Usage(m)) = from_json("c.json", bad) else {
            panic!()
        };
        assert_eq!(
            m,
            "c.json: case 2 (amplitude_deg): expected an amplitude in degrees with |A| ≤ 90, found 95"
        );
    }

    #[test]
    fn a_sea_needs_a_case_and_some_weight() {
        assert!(check_all("s.csv", &[]).is_err());
        let zero = SeaCase {
            amplitude_deg: 8.0,
            period_s: 5.0,
            probability: 0.0,
        };
        assert!(check_all("s.csv", &[zero]).is_err());
        assert!(
            check_all(
                "s.csv",
                &[
                    zero,
                    SeaCase {
                        probability: 0.1,
                        ..zero
                    }
                ]
            )
            .is_ok()
        );
    }
}
