//! The run lengths and grids of the figures: the paper's ([`Settings::full`]) and a
//! coarse one for CI ([`Settings::quick`]).

use gyro_engine::studies::RegimeOptions;

use super::FIGURES;

/// The run lengths and grids.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Whether these are the coarse CI settings.
    pub quick: bool,
    /// Chirp run length, s (the paper: 30,000).
    pub chirp_duration: f64,
    /// Amplitudes of the up-chirps of Figs. 10–11, degrees (the paper: 4, 5, …, 16).
    pub chirp_amplitudes: Vec<f64>,
    /// Forcing periods of the ramp grid of Figs. 12 and 14, s.
    pub ramp_periods: Vec<f64>,
    /// Amplitudes of the ramp grid of Fig. 14, degrees.
    pub ramp_amplitudes: Vec<f64>,
    /// Ramp length of the grid, forcing periods.
    pub ramp_cycles: usize,
    /// Ramp length of Fig. 13 (8°, T = 5 s), forcing periods.
    pub fig13_ramp_cycles: usize,
    /// The ramps' end value, N m s/rad (the paper explores 0 to 2·10⁴).
    pub c_max: f64,
    /// Step of the fixed-c_PTO sweeps (Figs. 4, 5, 12, 13), N m s/rad.
    pub c_step: f64,
    /// The steady-state classification of one harmonic case.
    pub regime: RegimeOptions,
    /// Forcing periods of the long harmonic runs behind the phase portraits of Fig. 8.
    pub phase_periods: usize,
    /// Cells per side of the grid of initial states of Fig. 7's 0.3 Hz basins.
    pub basin_cells: usize,
}

impl Settings {
    /// The paper's settings.
    pub fn full() -> Self {
        Settings {
            quick: false,
            chirp_duration: 30_000.0,
            chirp_amplitudes: (4..=16).map(f64::from).collect(),
            ramp_periods: (0..=24).map(|k| 3.0 + 0.5 * k as f64).collect(),
            ramp_amplitudes: (4..=16).map(f64::from).collect(),
            ramp_cycles: 2000,
            fig13_ramp_cycles: 8000,
            c_max: 2e4,
            c_step: 250.0,
            regime: RegimeOptions::default(),
            phase_periods: 2000,
            basin_cells: 40,
        }
    }

    /// Coarse settings for CI: the same figures in a few seconds.
    pub fn quick() -> Self {
        Settings {
            quick: true,
            chirp_duration: 3_000.0,
            chirp_amplitudes: vec![4.0, 8.0, 12.0, 16.0],
            ramp_periods: vec![3.0, 6.0, 9.0, 12.0, 15.0],
            ramp_amplitudes: vec![4.0, 8.0, 12.0, 16.0],
            ramp_cycles: 300,
            fig13_ramp_cycles: 1000,
            c_max: 2e4,
            c_step: 1000.0,
            regime: RegimeOptions {
                lyapunov_periods: 100,
                ..RegimeOptions::default()
            },
            phase_periods: 300,
            basin_cells: 8,
        }
    }

    /// The damping values of the fixed-c_PTO sweeps: 0, step, …, c_max.
    pub(super) fn c_values(&self) -> Vec<f64> {
        let n = (self.c_max / self.c_step).round() as usize;
        (0..=n).map(|k| k as f64 * self.c_step).collect()
    }

    /// The cases a run counts on its progress bar.
    pub(super) fn planned_cases(&self) -> u64 {
        let chirps = self.chirp_amplitudes.len() + 1;
        let ramps = self.ramp_periods.len() * self.ramp_amplitudes.len();
        let fixed = self.c_values().len();
        // Shared: chirps, ramps, the T = 5 s sweep. Figs. 4 and 5: a sweep each. Then one
        // tick per figure drawn (11) and Fig. 13's ramp.
        (chirps + ramps + fixed + 2 * fixed + FIGURES.len() + 1) as u64
    }
}
