//! The radiation fit: it recovers a known rational system, its state space is the
//! pole–residue form, it is stable whatever the data, and it reports a target it
//! cannot reach.

use faer::c64;
use hydro::fit::{self, FitError, FitOptions, Pole, RadiationResponse};

/// Samples K̂(iω) of `poles` at 41 frequencies 0.2–3 rad/s as (ω, B, A − A∞).
fn sample(poles: &[Pole]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let omega: Vec<f64> = (0..41).map(|k| 0.2 + 2.8 * k as f64 / 40.0).collect();
    let h: Vec<c64> = omega
        .iter()
        .map(|&w| poles.iter().map(|p| p.eval(c64::new(0.0, w))).sum())
        .collect();
    let b = h.iter().map(|z| z.re).collect();
    let a = h.iter().zip(&omega).map(|(z, w)| z.im / w).collect();
    (omega, b, a)
}

fn known() -> Vec<Pole> {
    vec![
        Pole::Pair {
            pole: c64::new(-0.35, 0.9),
            residue: c64::new(2.0e6, 0.4e6),
        },
        Pole::Pair {
            pole: c64::new(-0.8, 2.1),
            residue: c64::new(0.7e6, -0.9e6),
        },
    ]
}

#[test]
fn recovers_a_known_rational_system() {
    let (omega, b, a) = sample(&known());
    let data = RadiationResponse {
        omega: &omega,
        damping: &b,
        added_mass: &a,
    };
    let f = fit::fit(&data, &FitOptions::default()).unwrap();
    assert_eq!(f.order(), 4, "{f:?}");
    assert!(
        f.r2_damping > 1.0 - 1e-12 && f.r2_added_mass > 1.0 - 1e-12,
        "{f:?}"
    );
    for want in known() {
        let (
            Pole::Pair {
                pole: p,
                residue: r,
            },
            true,
        ) = (want, true)
        else {
            unreachable!()
        };
        let got = f
            .poles
            .iter()
            .find_map(|q| match *q {
                Pole::Pair { pole, residue } if (pole - p).norm() < 1e-6 => Some((pole, residue)),
                _ => None,
            })
            .unwrap_or_else(|| panic!("pole {p} not recovered: {f:?}"));
        assert!((got.0 - p).norm() < 1e-8 * p.norm(), "{got:?} vs {p}");
        assert!((got.1 - r).norm() < 1e-6 * r.norm(), "{got:?} vs {r}");
    }
}

#[test]
fn the_state_space_is_the_pole_residue_form() {
    let mut poles = known();
    poles.push(Pole::Real {
        pole: -1.3,
        residue: 5.0e5,
    });
    let f = fit::RadiationFit {
        poles,
        r2_damping: 1.0,
        r2_added_mass: 1.0,
    };
    let ss = f.state_space();
    assert_eq!(ss.states(), 5);
    for w in [0.1, 0.7, 1.9, 4.0] {
        let s = c64::new(0.0, w);
        let (a, b) = (f.eval(s), ss.eval(s));
        assert!((a - b).norm() < 1e-12 * a.norm(), "{a} vs {b}");
    }
    // The derivative: a step response integrated by small Euler steps tends to the
    // static gain K̂(0).
    let mut x = vec![0.0; ss.states()];
    let mut dx = vec![0.0; ss.states()];
    let dt = 1e-4;
    for _ in 0..500_000 {
        ss.derivative(&x, 1.0, &mut dx);
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += dt * di;
        }
    }
    let k0 = f.eval(c64::new(0.0, 0.0)).re;
    assert!(
        (ss.output(&x) - k0).abs() < 1e-3 * k0.abs(),
        "{} vs {k0}",
        ss.output(&x)
    );
}

#[test]
fn unstable_data_gives_a_stable_fit() {
    // Data of a system with a right-half-plane pole: the fit reflects it.
    let bad = vec![
        Pole::Pair {
            pole: c64::new(0.2, 1.1),
            residue: c64::new(1.0e6, 0.2e6),
        },
        Pole::Pair {
            pole: c64::new(-0.5, 2.4),
            residue: c64::new(0.5e6, 0.0),
        },
    ];
    let (omega, b, a) = sample(&bad);
    let data = RadiationResponse {
        omega: &omega,
        damping: &b,
        added_mass: &a,
    };
    for order in [2, 4, 6, 8] {
        let f = fit::fit_order(&data, order, 30);
        assert!(f.is_stable(), "order {order}: {f:?}");
    }
}

#[test]
fn an_unreachable_target_is_reported() {
    // White noise has no rational fit of low order.
    let omega: Vec<f64> = (0..41).map(|k| 0.2 + 2.8 * k as f64 / 40.0).collect();
    let mut state = 12345u64;
    let mut noise = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let b: Vec<f64> = omega.iter().map(|_| noise()).collect();
    let a: Vec<f64> = omega.iter().map(|_| noise()).collect();
    let data = RadiationResponse {
        omega: &omega,
        damping: &b,
        added_mass: &a,
    };
    let opts = FitOptions {
        max_order: 6,
        ..FitOptions::default()
    };
    match fit::fit(&data, &opts) {
        Err(e @ FitError::Target { .. }) => {
            assert!(e.to_string().contains("R² ≥ 0.99"), "{e}")
        }
        other => panic!("expected the target error, found {other:?}"),
    }
    let short = RadiationResponse {
        omega: &omega[..3],
        damping: &b[..3],
        added_mass: &a[..3],
    };
    assert!(matches!(fit::fit(&short, &opts), Err(FitError::Data(_))));
}
