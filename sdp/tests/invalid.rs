//! Bad data and bad settings give a clear `SdpError` from every backend, never a panic.

use nalgebra::DMatrix;
use sdp::{Backend, Lmi, LmiBlock, Problem, ProblemBuilder, SdpError, Settings};

fn one_block(constant: DMatrix<f64>, terms: Vec<(usize, DMatrix<f64>)>, n_vars: usize) -> Problem {
    Problem {
        n_vars,
        cost: vec![1.0; n_vars],
        blocks: vec![LmiBlock { constant, terms }],
    }
}

fn backends() -> Vec<Backend> {
    vec![Backend::Native, Backend::Clarabel]
}

fn errs(p: &Problem, s: &Settings) -> Vec<SdpError> {
    backends()
        .into_iter()
        .map(|b| b.solve(p, s).expect_err("invalid input must be refused"))
        .collect()
}

#[test]
fn asymmetric_matrix_is_refused_with_its_location() {
    let f = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.0, 1.0]);
    let p = one_block(DMatrix::identity(2, 2), vec![(0, f)], 1);
    for e in errs(&p, &Settings::default()) {
        assert!(
            matches!(
                e,
                SdpError::NotSymmetric {
                    block: 0,
                    var: Some(0),
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("x_0"), "{e}");
    }
}

#[test]
fn wrong_sizes_and_non_finite_data_are_refused() {
    let p = one_block(
        DMatrix::identity(2, 2),
        vec![(0, DMatrix::identity(3, 3))],
        1,
    );
    for e in errs(&p, &Settings::default()) {
        assert!(
            matches!(
                e,
                SdpError::Dimension {
                    expected: 2,
                    found: (3, 3),
                    ..
                }
            ),
            "{e}"
        );
    }
    let mut p = one_block(
        DMatrix::identity(2, 2),
        vec![(0, DMatrix::identity(2, 2))],
        1,
    );
    p.cost[0] = f64::NAN;
    for e in errs(&p, &Settings::default()) {
        assert!(matches!(e, SdpError::NotFinite { .. }), "{e}");
    }
    let p = one_block(
        DMatrix::from_element(1, 1, f64::INFINITY),
        vec![(0, DMatrix::identity(1, 1))],
        1,
    );
    for e in errs(&p, &Settings::default()) {
        assert!(matches!(e, SdpError::NotFinite { .. }), "{e}");
    }
    let p = Problem {
        n_vars: 2,
        cost: vec![1.0],
        blocks: vec![],
    };
    for e in errs(&p, &Settings::default()) {
        assert!(matches!(e, SdpError::Shape(_)), "{e}");
    }
}

#[test]
fn variable_indices_are_checked() {
    let i = DMatrix::identity(2, 2);
    let p = one_block(i.clone(), vec![(3, i.clone())], 2);
    for e in errs(&p, &Settings::default()) {
        assert!(
            matches!(e, SdpError::BadVariableIndex { var: 3, .. }),
            "{e}"
        );
    }
    let p = one_block(i.clone(), vec![(1, i.clone()), (0, i.clone())], 2);
    for e in errs(&p, &Settings::default()) {
        assert!(
            matches!(e, SdpError::BadVariableIndex { var: 0, .. }),
            "{e}"
        );
    }
    // x_1 appears nowhere.
    let p = one_block(i.clone(), vec![(0, i)], 2);
    for e in errs(&p, &Settings::default()) {
        assert!(matches!(e, SdpError::UnusedVariable { var: 1, .. }), "{e}");
    }
}

#[test]
fn builder_mistakes_surface_at_build() {
    let mut b = ProblemBuilder::new();
    let x = b.var();
    let mut lmi = Lmi::new(2);
    lmi.add_entry(Some(x), 2, 0, 1.0);
    b.lmi(lmi);
    let e = b.build().unwrap_err();
    assert!(
        matches!(e, SdpError::Shape(ref m) if m.contains("outside")),
        "{e}"
    );

    let mut b = ProblemBuilder::new();
    let x = b.var();
    let mut lmi = Lmi::new(3);
    lmi.add_block(Some(x), 0, 1, &DMatrix::identity(2, 2));
    b.lmi(lmi);
    let e = b.build().unwrap_err();
    assert!(
        matches!(e, SdpError::Shape(ref m) if m.contains("straddles")),
        "{e}"
    );

    let mut b = ProblemBuilder::new();
    let x = b.var();
    let mut lmi = Lmi::new(1);
    lmi.add_entry(Some(x), 0, 0, f64::NAN);
    b.lmi(lmi);
    assert!(b.build().is_err());
}

#[test]
fn bad_settings_are_refused_by_name() {
    let mut b = ProblemBuilder::new();
    let x = b.var();
    b.minimise(x, 1.0);
    b.lower_bound(x, 0.0);
    let p = b.build().unwrap();
    for (s, name) in [
        (
            Settings {
                tol_feas: 0.0,
                ..Settings::default()
            },
            "tol_feas",
        ),
        (
            Settings {
                max_iter: 0,
                ..Settings::default()
            },
            "max_iter",
        ),
        (
            Settings {
                max_step_fraction: 1.0,
                ..Settings::default()
            },
            "max_step_fraction",
        ),
        (
            Settings {
                tol_gap_rel: f64::NAN,
                ..Settings::default()
            },
            "tol_gap_rel",
        ),
    ] {
        for e in errs(&p, &s) {
            assert!(
                matches!(e, SdpError::InvalidSettings(ref m) if m.contains(name)),
                "{e}"
            );
        }
    }
}

#[test]
fn iteration_limit_is_a_status_not_an_error() {
    let mut b = ProblemBuilder::new();
    let t = b.var();
    b.minimise(t, 1.0);
    let mut lmi = Lmi::new(3);
    lmi.add_constant(&(-DMatrix::from_fn(3, 3, |i, j| 1.0 / (1 + i + j) as f64)));
    lmi.add_term(t, &DMatrix::identity(3, 3));
    b.lmi(lmi);
    let p = b.build().unwrap();
    let s = Settings {
        max_iter: 2,
        ..Settings::default()
    };
    for backend in backends() {
        let sol = backend.solve(&p, &s).unwrap();
        assert_eq!(sol.status, sdp::Status::MaxIterations, "{}", backend.name());
        assert_eq!(sol.iterations, 2);
    }
}
