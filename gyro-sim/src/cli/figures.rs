//! `gyro-sim figures`: every figure of the paper's results, and a README comparing each
//! with what the paper says of it, into one directory (what `cargo xtask figures` runs);
//! `gyro-sim figures --list-files` names those files (what `cargo xtask check-figures`
//! checks for).

use std::path::PathBuf;
use std::time::Instant;

use super::progress::CaseBar;
use clap::Args;
use gyro_plot::figures::{self, FigureError, FigureReport};

use super::CliError;

/// The flags of `gyro-sim figures`.
#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// The directory the PNGs (fig04.png … fig14.png, fig07-basins.png) and README.md go to; created if
    /// missing.
    #[arg(long, value_name = "DIR", required_unless_present = "list_files")]
    pub out_dir: Option<PathBuf>,

    /// Coarse settings (3,000 s chirps, fewer amplitudes and periods, shorter ramps): the
    /// same figures in seconds, for CI. Without it, the paper's run lengths.
    #[arg(long)]
    pub quick: bool,

    /// No progress bar and no listing on stdout.
    #[arg(long, short)]
    pub quiet: bool,

    /// Print the names of the files the command writes, one per line (the PNGs, then
    /// README.md), and make nothing.
    #[arg(long, conflicts_with = "out_dir")]
    pub list_files: bool,
}

/// Runs the command.
pub fn main(args: &FiguresArgs) -> Result<(), CliError> {
    let out_dir = match (&args.out_dir, args.list_files) {
        (_, true) => {
            for name in figures::file_names() {
                println!("{name}");
            }
            return Ok(());
        }
        (Some(d), false) => d,
        (None, false) => return Err(CliError::Usage("--out-dir DIR is required".to_owned())),
    };
    if out_dir.as_os_str().is_empty() {
        return Err(CliError::flag("--out-dir", "a directory", "an empty path"));
    }
    if out_dir.exists() && !out_dir.is_dir() {
        return Err(CliError::flag(
            "--out-dir",
            "a directory",
            &format!("the file {}", out_dir.display()),
        ));
    }
    let bar = CaseBar::new(args.quiet, 1, "figures");
    let start = Instant::now();
    let result = figures::make_all(out_dir, args.quick, &bar);
    bar.finish();
    let reports = result.map_err(|e| match e {
        FigureError::Io { .. } => CliError::Usage(format!("--out-dir: {e}")),
        other => CliError::Run(other.to_string()),
    })?;
    if !args.quiet {
        for r in &reports {
            println!("{}", listing_line(r));
        }
        println!(
            "wrote {} figures and README.md to {} in {:.1} s",
            reports.len(),
            out_dir.display(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// One line of the listing: `fig04.png  Fig. 4      2.0 s  agrees with the paper`.
fn listing_line(r: &FigureReport) -> String {
    format!(
        "{:<10} Fig. {:<3} {:>6.1} s  {}",
        r.file,
        r.number,
        r.seconds,
        r.verdict.about_the_paper()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyro_plot::figures::Verdict;

    fn report(number: u8, seconds: f64, verdict: Verdict) -> FigureReport {
        FigureReport {
            number,
            file: format!("fig{number:02}.png"),
            extra_files: Vec::new(),
            title: String::new(),
            paper: String::new(),
            ours: Vec::new(),
            verdict,
            seconds,
            steady_states: Vec::new(),
        }
    }

    #[derive(Debug, clap::Parser)]
    struct Cli {
        #[command(flatten)]
        figures: FiguresArgs,
    }

    fn parse(args: &[&str]) -> Result<FiguresArgs, clap::Error> {
        use clap::Parser;
        Cli::try_parse_from(std::iter::once("figures").chain(args.iter().copied()))
            .map(|c| c.figures)
    }

    #[test]
    fn list_files_needs_no_directory_and_takes_none() {
        let a = parse(&["--list-files"]).unwrap();
        assert!(a.list_files && a.out_dir.is_none());
        let a = parse(&["--out-dir", "x", "--quick"]).unwrap();
        assert!(!a.list_files && a.quick);
        assert_eq!(a.out_dir.as_deref(), Some(std::path::Path::new("x")));
        assert!(
            parse(&[]).is_err(),
            "--out-dir is required without --list-files"
        );
        assert!(parse(&["--list-files", "--out-dir", "x"]).is_err());
    }

    #[test]
    fn the_listing_keeps_its_columns() {
        assert_eq!(
            listing_line(&report(4, 2.0, Verdict::Agrees)),
            "fig04.png  Fig. 4      2.0 s  agrees with the paper"
        );
        assert_eq!(
            listing_line(&report(13, 12.34, Verdict::Partly)),
            "fig13.png  Fig. 13    12.3 s  partly agrees with the paper"
        );
        assert_eq!(
            listing_line(&report(6, 0.04, Verdict::Differs)),
            "fig06.png  Fig. 6      0.0 s  differs from the paper"
        );
    }
}
