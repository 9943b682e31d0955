//! The shipped BEM data (`hydro-data/iswec_box.*`, Capytaine 3 on a 15 m × 8 m × 3.2 m
//! box): it reads, it follows WAMIT's convention (checked physically, not by trusting a
//! note), and its roll and pitch radiation fit reaches R² ≥ 0.99.

use std::path::Path;

use faer::c64;
use hydro::fit::{self, FitOptions, RadiationResponse};
use hydro::wamit::{self, Normalisation, WamitData, WamitFiles};

fn shipped() -> WamitData {
    let stem = Path::new(env!("CARGO_MANIFEST_DIR")).join("../hydro-data/iswec_box");
    let norm = Normalisation {
        ulen: 1.0,
        rho: 1025.0,
        g: 9.81,
    };
    wamit::read(&WamitFiles::from_stem(&stem), norm, &[4, 5]).unwrap()
}

#[test]
fn the_shipped_data_reads_with_every_frequency_and_heading() {
    let d = shipped();
    assert_eq!(d.radiation.omega.len(), 41);
    assert!(
        (d.radiation.omega[0] - 0.2).abs() < 1e-5 && (d.radiation.omega[40] - 3.0).abs() < 1e-4
    );
    assert_eq!(d.excitation.headings_deg.len(), 24);
    assert!(d.radiation.has_dof(4) && d.radiation.has_dof(5));
    // C55 = ρ g ∫x² dA over the waterplane, B L³/12 = 2250 m⁴ (the mesh's panel-centre
    // quadrature gives 2247.5).
    let c55 = d.hydrostatics.stiffness[4][4];
    assert!((c55 / (1025.0 * 9.81 * 2250.0) - 1.0).abs() < 2e-3, "{c55}");
}

/// A long wave tilts the hull with its surface: for η = Re(a e^{i(ωt − kx)}) (heading 0,
/// travelling towards +x) the slope at O' is Re(−ika e^{iωt}), and a pitch θ > 0 (about
/// +y) puts the bow (+x) down, so the quasi-static pitch moment is C55 · (−slope):
/// X5 → i k C55 a, phase +90° in WAMIT's e^{+iωt} convention (−90° had the imaginary
/// parts kept in Capytaine's e^{−iωt}). At the lowest frequency, kL = 0.06; the modulus
/// is 8.5 % above the quasi-static i k C55 there (finite-wavelength corrections of order
/// kL), so it is held to 10 % and the phase to 3°.
#[test]
fn the_long_wave_limit_has_wamit_phase() {
    let d = shipped();
    let h0 = d
        .excitation
        .headings_deg
        .iter()
        .position(|&h| h == 0.0)
        .unwrap();
    let w = d.excitation.omega[0];
    let k = w * w / 9.81;
    let x5 = d.excitation.x[0][h0][4];
    let quasi_static = c64::new(0.0, k * d.hydrostatics.stiffness[4][4]);
    let phase = x5.im.atan2(x5.re).to_degrees();
    assert!((phase - 90.0).abs() < 3.0, "phase {phase}°");
    assert!(
        ((x5 - quasi_static).norm() / quasi_static.norm()) < 0.10,
        "{x5} vs {quasi_static}"
    );
    // Beam seas (90°, travelling towards +y): the slope along y is Re(−ika e^{iωt}), and
    // a roll δ > 0 (about +x) lifts the +y side, so the hull follows the surface with
    // δ = +slope: X4 → −i k C44 a, phase −90°.
    let h90 = d
        .excitation
        .headings_deg
        .iter()
        .position(|&h| h == 90.0)
        .unwrap();
    let x4 = d.excitation.x[0][h90][3];
    let phase4 = x4.im.atan2(x4.re).to_degrees();
    assert!((phase4 + 90.0).abs() < 3.0, "roll phase {phase4}°");
}

#[test]
fn roll_and_pitch_radiation_fit_to_r2_099() {
    let d = shipped();
    let r = &d.radiation;
    let a_inf = r.added_mass_inf.unwrap();
    for dof in [4usize, 5] {
        let i = dof - 1;
        let b: Vec<f64> = r.damping.iter().map(|m| m[i][i]).collect();
        let a: Vec<f64> = r.added_mass.iter().map(|m| m[i][i] - a_inf[i][i]).collect();
        let data = RadiationResponse {
            omega: &r.omega,
            damping: &b,
            added_mass: &a,
        };
        let f = fit::fit(&data, &FitOptions::default()).unwrap();
        println!(
            "DoF {dof}: order {}, R² {:.5} (B), {:.5} (A − A∞), poles {:?}",
            f.order(),
            f.r2_damping,
            f.r2_added_mass,
            f.poles
        );
        assert!(f.is_stable());
        assert!(f.r2_damping >= 0.99 && f.r2_added_mass >= 0.99);
    }
}
