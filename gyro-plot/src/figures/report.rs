//! What a figure hands back: its [`FigureReport`] (the paper's words, ours, and a
//! [`Verdict`] on how well they agree).

use std::fmt;

use gyro_engine::studies::RegimeReport;

/// How well one of our figures agrees with what the paper says of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Ours shows what the paper describes.
    Agrees,
    /// Some statements hold, some do not.
    Partly,
    /// Ours shows something else.
    Differs,
}

/// The verdict in the README's words: `agrees`, `partly agrees`, `differs`.
impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Verdict::Agrees => "agrees",
            Verdict::Partly => "partly agrees",
            Verdict::Differs => "differs",
        })
    }
}

impl Verdict {
    /// The verdict as a phrase about the paper (the listing of `gyro-sim figures`):
    /// `agrees with the paper`, `partly agrees with the paper`, `differs from the paper`.
    pub fn about_the_paper(self) -> String {
        let preposition = match self {
            Verdict::Agrees | Verdict::Partly => "with",
            Verdict::Differs => "from",
        };
        format!("{self} {preposition} the paper")
    }

    /// `Agrees` if every check holds, `Differs` if none does, else `Partly` (an empty
    /// list agrees).
    pub fn from_checks(checks: &[bool]) -> Verdict {
        let held = checks.iter().filter(|c| **c).count();
        if held == checks.len() {
            Verdict::Agrees
        } else if held == 0 {
            Verdict::Differs
        } else {
            Verdict::Partly
        }
    }
}

/// One figure made: where it is, what the paper says of it and what ours shows.
#[derive(Clone, Debug)]
pub struct FigureReport {
    /// The paper's figure number.
    pub number: u8,
    /// The PNG, relative to the output directory (`fig04.png`).
    pub file: String,
    /// Further PNGs of the figure, shown under it (`fig07-basins.png`).
    pub extra_files: Vec<String>,
    /// A short title.
    pub title: String,
    /// What the paper says about it (quoted, abridged).
    pub paper: String,
    /// What ours shows, with the numbers of this run.
    pub ours: Vec<String>,
    /// Agreement with the paper's statements.
    pub verdict: Verdict,
    /// Wall time spent on this figure alone (its own runs and drawing), s.
    pub seconds: f64,
    /// The steady states the figure classified, by case (for the comparison of branch
    /// counts with Lyapunov exponents).
    pub steady_states: Vec<(String, Vec<RegimeReport>)>,
}

impl FigureReport {
    /// The report of figure `number` (its PNG `figNN.png`), with no steady states and no
    /// time yet.
    pub(crate) fn new(
        number: u8,
        title: &str,
        paper: &str,
        ours: Vec<String>,
        verdict: Verdict,
    ) -> FigureReport {
        FigureReport {
            number,
            file: super::file_name(number),
            extra_files: super::extra_files(number)
                .iter()
                .map(|f| (*f).to_owned())
                .collect(),
            title: title.to_owned(),
            paper: paper.to_owned(),
            ours,
            verdict,
            seconds: 0.0,
            steady_states: Vec::new(),
        }
    }

    /// This report with the steady states of one set of cases, labelled `label`.
    pub(crate) fn with_steady_states(mut self, label: String, states: Vec<RegimeReport>) -> Self {
        self.steady_states.push((label, states));
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_verdict_from_checks() {
        assert_eq!(Verdict::from_checks(&[true, true, true]), Verdict::Agrees);
        assert_eq!(Verdict::from_checks(&[true, false, true]), Verdict::Partly);
        assert_eq!(Verdict::from_checks(&[false, true]), Verdict::Partly);
        assert_eq!(Verdict::from_checks(&[false, false]), Verdict::Differs);
        assert_eq!(Verdict::from_checks(&[true]), Verdict::Agrees);
        assert_eq!(Verdict::from_checks(&[false]), Verdict::Differs);
        assert_eq!(Verdict::from_checks(&[]), Verdict::Agrees);
    }

    #[test]
    fn verdicts_in_words() {
        assert_eq!(Verdict::Agrees.to_string(), "agrees");
        assert_eq!(Verdict::Partly.to_string(), "partly agrees");
        assert_eq!(Verdict::Differs.to_string(), "differs");
        assert_eq!(Verdict::Agrees.about_the_paper(), "agrees with the paper");
        assert_eq!(
            Verdict::Partly.about_the_paper(),
            "partly agrees with the paper"
        );
        assert_eq!(Verdict::Differs.about_the_paper(), "differs from the paper");
    }

    #[test]
    fn a_new_report_names_its_png() {
        let r = FigureReport::new(4, "t", "p", vec!["o".into()], Verdict::Partly);
        assert_eq!(r.file, "fig04.png");
        assert_eq!(r.number, 4);
        assert!(r.steady_states.is_empty());
        assert_eq!(r.seconds, 0.0);
    }
}
