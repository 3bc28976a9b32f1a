//! Failure modes: non-finite values, unattainable tolerances, step limits, bad options.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ode::problems::Arenstorf;
use ode::{Dop853, FnSystem, NoEvents, NoObserver, OdeError, Options};

fn decay() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t, y: &[f64], dy: &mut [f64]| dy[0] = -y[0])
}

#[test]
fn nan_in_the_rhs_at_the_start() {
    let mut sys = FnSystem::new(1, |_t, _y: &[f64], dy: &mut [f64]| dy[0] = f64::NAN);
    let mut solver = Dop853::new(1, Options::default()).unwrap();
    let mut y = [1.0];
    let err = solver
        .integrate(&mut sys, 0.0, &mut y, 1.0, &mut NoEvents, &mut NoObserver)
        .unwrap_err();
    assert_eq!(err, OdeError::NonFinite { t: 0.0 });
    assert!(err.to_string().contains("NaN"), "{err}");
}

#[test]
fn nan_in_the_rhs_later() {
    // f is NaN beyond t = 1: the integrator closes in on t = 1 and reports NonFinite there
    let mut sys = FnSystem::new(1, |t, y: &[f64], dy: &mut [f64]| {
        dy[0] = if t > 1.0 { f64::NAN } else { -y[0] };
    });
    let mut solver = Dop853::new(1, Options::default()).unwrap();
    let mut y = [1.0];
    let err = solver
        .integrate(&mut sys, 0.0, &mut y, 3.0, &mut NoEvents, &mut NoObserver)
        .unwrap_err();
    let OdeError::NonFinite { t } = err else {
        panic!("expected NonFinite, got {err:?}")
    };
    assert!(t <= 1.0 && t > 0.5, "t = {t}");
    // y holds the last accepted (finite) state
    assert!(
        (y[0] - (-t).exp()).abs() < 1e-6,
        "{} vs {}",
        y[0],
        (-t).exp()
    );
}

#[test]
fn nan_in_an_uncontrolled_component() {
    // the quadrature component is excluded from the error norm but still checked
    let mut sys = FnSystem::new(2, |t, y: &[f64], dy: &mut [f64]| {
        dy[0] = -y[0];
        dy[1] = if t > 1.0 { f64::INFINITY } else { 1.0 };
    });
    let options = Options {
        controlled_dim: Some(1),
        ..Options::default()
    };
    let mut solver = Dop853::new(2, options).unwrap();
    let mut y = [1.0, 0.0];
    let err = solver
        .integrate(&mut sys, 0.0, &mut y, 3.0, &mut NoEvents, &mut NoObserver)
        .unwrap_err();
    assert!(
        matches!(err, OdeError::NonFinite { t } if t <= 1.0),
        "{err:?}"
    );
}

#[test]
fn non_finite_initial_state() {
    let mut solver = Dop853::new(1, Options::default()).unwrap();
    let mut y = [f64::INFINITY];
    let err = solver
        .integrate(
            &mut decay(),
            0.0,
            &mut y,
            1.0,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap_err();
    assert_eq!(err, OdeError::NonFinite { t: 0.0 });
}

#[test]
fn unattainable_tolerance() {
    let mut solver = Dop853::new(4, Options::with_tolerances(1e-30, 1e-30)).unwrap();
    let mut y = Arenstorf::Y0;
    let err = solver
        .integrate(
            &mut Arenstorf::default(),
            1.0,
            &mut y,
            10.0,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap_err();
    let OdeError::StepSizeTooSmall { t, h } = err else {
        panic!("expected StepSizeTooSmall, got {err:?}")
    };
    assert_eq!(t, 1.0);
    assert!(0.1 * h.abs() <= t * 2.3e-16, "h = {h}");
    assert_eq!(y, Arenstorf::Y0, "state untouched");
    assert!(err.to_string().contains("step size too small"));
}

#[test]
fn step_limit() {
    let options = Options {
        max_steps: 10,
        ..Options::with_tolerances(1e-10, 1e-10)
    };
    let mut solver = Dop853::new(4, options).unwrap();
    let mut y = Arenstorf::Y0;
    let err = solver
        .integrate(
            &mut Arenstorf::default(),
            0.0,
            &mut y,
            Arenstorf::PERIOD,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap_err();
    let OdeError::MaxStepsExceeded { t, steps } = err else {
        panic!("expected MaxStepsExceeded, got {err:?}")
    };
    assert_eq!(steps, 10);
    assert!(t > 0.0 && t < Arenstorf::PERIOD);
    assert_eq!(solver.stats().steps(), 10, "statistics are kept on failure");
}

#[test]
fn bad_options_are_refused() {
    let base = Options::default;
    let cases: Vec<(Options, &str)> = vec![
        (
            Options {
                rtol: -1.0,
                ..base()
            },
            "rtol",
        ),
        (
            Options {
                rtol: f64::NAN,
                ..base()
            },
            "rtol",
        ),
        (
            Options {
                atol: 0.0,
                ..base()
            },
            "atol",
        ),
        (
            Options {
                atol: f64::INFINITY,
                ..base()
            },
            "atol",
        ),
        (
            Options {
                atol_vec: Some(vec![1e-9, -1.0]),
                ..base()
            },
            "atol_vec[1]",
        ),
        (
            Options {
                atol_vec: Some(vec![1e-9]),
                ..base()
            },
            "atol_vec has 1 entries",
        ),
        (
            Options {
                h0: Some(0.0),
                ..base()
            },
            "h0",
        ),
        (
            Options {
                h0: Some(f64::NAN),
                ..base()
            },
            "h0",
        ),
        (
            Options {
                h_max: Some(-1.0),
                ..base()
            },
            "h_max",
        ),
        (
            Options {
                max_steps: 0,
                ..base()
            },
            "max_steps",
        ),
        (
            Options {
                safety: 1.0,
                ..base()
            },
            "safety",
        ),
        (
            Options {
                fac_min: 0.0,
                ..base()
            },
            "fac_min",
        ),
        (
            Options {
                fac_min: 1.5,
                ..base()
            },
            "fac_min",
        ),
        (
            Options {
                fac_max: 0.5,
                ..base()
            },
            "fac_max",
        ),
        (
            Options {
                beta: 0.3,
                ..base()
            },
            "beta",
        ),
        (
            Options {
                beta: -0.1,
                ..base()
            },
            "beta",
        ),
        (
            Options {
                controlled_dim: Some(0),
                ..base()
            },
            "controlled_dim",
        ),
        (
            Options {
                controlled_dim: Some(3),
                ..base()
            },
            "controlled_dim = 3 exceeds",
        ),
    ];
    for (options, needle) in cases {
        match Dop853::new(2, options.clone()) {
            Err(OdeError::InvalidOptions(msg)) => {
                assert!(msg.contains(needle), "{msg:?} should mention {needle:?}")
            }
            other => panic!("{options:?} accepted: {other:?}"),
        }
    }
    assert!(matches!(
        Dop853::new(0, base()),
        Err(OdeError::InvalidOptions(_))
    ));
    assert!(Options::default().validate().is_ok());
    let mut solver = Dop853::new(2, base()).unwrap();
    assert!(solver
        .set_options(Options {
            rtol: -1.0,
            ..base()
        })
        .is_err());
    assert_eq!(solver.options(), &base());
}

#[test]
fn dimension_mismatches_and_bad_arguments() {
    let mut solver = Dop853::new(2, Options::default()).unwrap();
    let mut y = [1.0];
    let err = solver
        .integrate(
            &mut decay(),
            0.0,
            &mut y,
            1.0,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap_err();
    assert_eq!(
        err,
        OdeError::DimensionMismatch {
            expected: 2,
            got: 1
        }
    );
    let mut y2 = [1.0, 2.0];
    let err = solver
        .integrate(
            &mut decay(),
            0.0,
            &mut y2,
            1.0,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap_err();
    assert_eq!(
        err,
        OdeError::DimensionMismatch {
            expected: 2,
            got: 1
        }
    );
    assert!(err.to_string().contains("2 components"));
    let mut solver = Dop853::new(1, Options::default()).unwrap();
    let mut y = [1.0];
    let err = solver
        .integrate_fixed(&mut decay(), 0.0, &mut y, 1.0, 0)
        .unwrap_err();
    assert!(matches!(err, OdeError::InvalidOptions(_)));
    let err = solver
        .integrate(
            &mut decay(),
            0.0,
            &mut y,
            f64::INFINITY,
            &mut NoEvents,
            &mut NoObserver,
        )
        .unwrap_err();
    assert!(matches!(err, OdeError::InvalidOptions(_)));
    // usable as a boxed std error
    let boxed: Box<dyn std::error::Error> = Box::new(err);
    assert!(!boxed.to_string().is_empty());
}
