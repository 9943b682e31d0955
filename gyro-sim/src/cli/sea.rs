//! `optimize --sea FILE`: a sea of weighted harmonic cases of prescribed pitch, read from
//! a scatter diagram (`.csv`, header `amplitude_deg,period_s,probability` in any order)
//! or a case list (`.json`, an array of objects with those three fields). Each case's
//! weight is its probability; they need not sum to 1 (docs/pto.md §3). For a hull with
//! BEM data the cases are sea states, `hs,tp,probability` ([`read_hull`]).
//!
//! Hand-written rather than with the `csv` crate: three numeric columns, whose every error
//! must name the file, line and column, are a few lines of `split(',')`.

use std::path::Path;

use gyro_engine::excitation::Harmonic;
use gyro_engine::studies::SeaState;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::CliError;
use super::args::{Num, amplitude_deg, in_band};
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

/// One sea state of a hull's scatter diagram: JONSWAP's H_s and T_p and the weight.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HullSeaCase {
    /// Significant height H_s, m.
    pub hs: f64,
    /// Peak period T_p, s.
    pub tp: f64,
    /// Weight p_i ≥ 0.
    pub probability: f64,
}

/// A row of a scatter diagram: its three columns, in the order of `COLUMNS`.
trait Row: Sized + DeserializeOwned {
    /// The columns (and the case list's fields).
    const COLUMNS: [&'static str; 3];
    /// The row of the columns' values.
    fn of(values: [f64; 3]) -> Self;
    /// Its probability.
    fn weight(&self) -> f64;
}

impl Row for SeaCase {
    const COLUMNS: [&'static str; 3] = COLUMNS;
    fn of([amplitude_deg, period_s, probability]: [f64; 3]) -> Self {
        SeaCase {
            amplitude_deg,
            period_s,
            probability,
        }
    }
    fn weight(&self) -> f64 {
        self.probability
    }
}

impl Row for HullSeaCase {
    const COLUMNS: [&'static str; 3] = ["hs", "tp", "probability"];
    fn of([hs, tp, probability]: [f64; 3]) -> Self {
        HullSeaCase {
            hs,
            tp,
            probability,
        }
    }
    fn weight(&self) -> f64 {
        self.probability
    }
}

/// Where a field of a row is, for its check's message.
type At<'a> = &'a dyn Fn(&str) -> String;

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
    read_rows(path, &|c, at| check(c, at))
}

/// Reads and checks a hull's scatter diagram `path` (`--sea`, columns `hs`, `tp`,
/// `probability`): H_s > 0 m, T_p within the BEM data's frequencies `band` (rad/s).
pub fn read_hull(path: &Path, band: (f64, f64)) -> Result<Vec<HullSeaCase>, CliError> {
    read_rows(path, &|c: &HullSeaCase, at| {
        if !(c.hs.is_finite() && c.hs > 0.0) {
            return Err(CliError::flag(
                &at("hs"),
                "a significant height > 0 in m",
                &c.hs.to_string(),
            ));
        }
        period(&at("tp"), c.tp, &c.tp.to_string())?;
        in_band(&at("tp"), std::f64::consts::TAU / c.tp, band)?;
        weight(c.probability, at)
    })
}

fn read_rows<R: Row>(
    path: &Path,
    check: &dyn Fn(&R, At<'_>) -> Result<(), CliError>,
) -> Result<Vec<R>, CliError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Usage(format!("--sea: cannot read {shown}: {e}")))?;
    // A byte-order mark, as spreadsheet programs write, is not part of the header.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let cases = match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => rows_from_csv(&shown, text, check)?,
        Some("json") => rows_from_json(&shown, text, check)?,
        _ => {
            return Err(CliError::flag(
                "--sea",
                "a scatter diagram FILE.csv or a case list FILE.json",
                &format!("`{shown}`"),
            ));
        }
    };
    let weights: Vec<f64> = cases.iter().map(Row::weight).collect();
    check_all(&shown, &weights)?;
    Ok(cases)
}

#[cfg(test)]
fn from_csv(file: &str, text: &str) -> Result<Vec<SeaCase>, CliError> {
    rows_from_csv(file, text, &|c, at| check(c, at))
}

/// A scatter diagram: a header naming the three columns, then one case per line (blank
/// lines and lines starting with `#` skipped).
fn rows_from_csv<R: Row>(
    file: &str,
    text: &str,
    check: &dyn Fn(&R, At<'_>) -> Result<(), CliError>,
) -> Result<Vec<R>, CliError> {
    let columns = R::COLUMNS;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_at, header)) = lines.next() else {
        return Err(CliError::Usage(format!(
            "{file}: expected a header `{}`, found an empty file",
            columns.join(",")
        )));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut order = [0usize; 3];
    for (slot, want) in order.iter_mut().zip(columns) {
        *slot = names.iter().position(|n| *n == want).ok_or_else(|| {
            CliError::Usage(format!(
                "{file}:{}:1: expected a header with the columns {}, found `{header}`",
                header_at + 1,
                columns.join(", ")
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
                    columns[i]
                ))
            })
        };
        let case = R::of([value(0)?, value(1)?, value(2)?]);
        let column = |i: usize| fields[order[i]].0;
        check(&case, &|field| {
            let i = columns.iter().position(|c| *c == field).unwrap_or(0);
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

#[cfg(test)]
fn from_json(file: &str, text: &str) -> Result<Vec<SeaCase>, CliError> {
    rows_from_json(file, text, &|c, at| check(c, at))
}

/// A case list: `[{"amplitude_deg": …, "period_s": …, "probability": …}, …]` (for a
/// hull `[{"hs": …, "tp": …, "probability": …}, …]`).
fn rows_from_json<R: Row>(
    file: &str,
    text: &str,
    check: &dyn Fn(&R, At<'_>) -> Result<(), CliError>,
) -> Result<Vec<R>, CliError> {
    let cases: Vec<R> = serde_json::from_str(text).map_err(|e| {
        CliError::Usage(format!(
            "{file}:{}:{}: expected a list of cases {{{}}}: {e}",
            e.line(),
            e.column(),
            R::COLUMNS.join(", ")
        ))
    })?;
    if cases.len() > MAX_CASES {
        return Err(too_many(file));
    }
    for (i, case) in cases.iter().enumerate() {
        check(case, &|field| format!("{file}: case {} ({field})", i + 1))?;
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
fn check(case: &SeaCase, at: At<'_>) -> Result<(), CliError> {
    let num = |value: f64| Num {
        value,
        text: value.to_string(),
    };
    amplitude_deg(&at("amplitude_deg"), &num(case.amplitude_deg))?;
    period(&at("period_s"), case.period_s, &case.period_s.to_string())?;
    weight(case.probability, at)
}

/// A case's probability: a weight ≥ 0.
fn weight(probability: f64, at: At<'_>) -> Result<(), CliError> {
    if !(probability.is_finite() && probability >= 0.0) {
        return Err(CliError::flag(
            &at("probability"),
            "a weight ≥ 0",
            &probability.to_string(),
        ));
    }
    Ok(())
}

/// The sea as a whole: at least one case, weights summing to more than 0.
fn check_all(file: &str, weights: &[f64]) -> Result<(), CliError> {
    if weights.is_empty() {
        return Err(CliError::Usage(format!(
            "{file}: expected at least one case, found none"
        )));
    }
    if weights.iter().sum::<f64>() <= 0.0 {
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
    fn a_hulls_scatter_diagram_reads_and_its_errors_are_located() {
        let check = |c: &HullSeaCase, at: At<'_>| {
            if c.hs > 0.0 {
                weight(c.probability, at)
            } else {
                Err(CliError::flag(&at("hs"), "H_s > 0", &c.hs.to_string()))
            }
        };
        let cases =
            rows_from_csv("h.csv", "tp,hs,probability\n6,1,0.2\n8, 2,0.8\n", &check).unwrap();
        assert_eq!(
            cases[1],
            HullSeaCase {
                hs: 2.0,
                tp: 8.0,
                probability: 0.8
            }
        );
        let Err(CliError::Usage(m)) =
            rows_from_csv("h.csv", "tp,hs,probability\n6,1,0.2\n8, -2,0.8\n", &check)
        else {
            panic!()
        };
        assert_eq!(m, "h.csv:3:4: expected H_s > 0, found -2");
        let Err(CliError::Usage(m)) = rows_from_csv(
            "h.csv",
            "amplitude_deg,period_s,probability\n8,5,1\n",
            &check,
        ) else {
            panic!()
        };
        assert!(m.contains("the columns hs, tp, probability"), "{m}");
        let list: Vec<HullSeaCase> = rows_from_json(
            "h.json",
            r#"[{"hs": 1, "tp": 6, "probability": 1}]"#,
            &check,
        )
        .unwrap();
        assert_eq!(list[0].tp, 6.0);
    }

    #[test]
    fn a_sea_needs_a_case_and_some_weight() {
        assert!(check_all("s.csv", &[]).is_err());
        assert!(check_all("s.csv", &[0.0]).is_err());
        assert!(check_all("s.csv", &[0.0, 0.1]).is_ok());
    }
}
