//! Batches: `for_each_row` gives the same rows as single calls, broadcasts one-row inputs
//! without copying them, and reports the first failing row in row order.

use denavit::algorithm::{self as alg, batch};
use denavit::{Data, Error};

fn rows(n: usize, dof: usize, s: f64) -> Vec<f64> {
    (0..n * dof).map(|k| s * (0.37 * k as f64).sin()).collect()
}

#[test]
fn batched_rnea_equals_single_calls_with_a_broadcast_input() {
    let m = denavit::models::ur5().unwrap();
    let (n, dof) = (1000, m.dof());
    let (q, v) = (rows(n, dof, 2.0), rows(n, dof, -1.0));
    let a_one = vec![0.3, -0.2, 0.1, 0.5, -0.4, 0.25];
    let mut out = vec![0.0; n * dof];
    batch::for_each_row(
        &m,
        &[(&q, dof), (&v, dof), (&a_one, dof)],
        &mut out,
        dof,
        |m, d, ins, o| {
            alg::rnea(m, d, ins[0], ins[1], ins[2])?;
            o.copy_from_slice(d.tau.as_slice());
            Ok(())
        },
    )
    .unwrap();
    let mut d = Data::new(&m);
    for r in [0, 1, 255, 256, 257, 999] {
        let tau = alg::rnea(
            &m,
            &mut d,
            &q[r * dof..(r + 1) * dof],
            &v[r * dof..(r + 1) * dof],
            &a_one,
        )
        .unwrap();
        assert_eq!(tau.as_slice(), &out[r * dof..(r + 1) * dof], "row {r}");
    }
}

#[test]
fn the_first_failing_row_is_reported_and_sizes_are_checked() {
    let m = denavit::models::ur5().unwrap();
    let dof = m.dof();
    let n = 2000;
    // column 0 carries the row number, column 1 marks the rows that fail
    let mut q = vec![0.0; n * dof];
    for r in 0..n {
        q[r * dof] = r as f64;
    }
    q[1500 * dof + 1] = 1.0;
    q[700 * dof + 1] = 1.0;
    let mut out = vec![0.0; n];
    let err = batch::for_each_row(&m, &[(&q, dof)], &mut out, 1, |_, _, ins, o| {
        if ins[0][1] == 1.0 {
            return Err(Error::InvalidParameter {
                what: format!("row {}", ins[0][0]),
                message: "marked".into(),
            });
        }
        o[0] = ins[0][0];
        Ok(())
    })
    .unwrap_err();
    assert!(format!("{err}").contains("row 700"), "{err}");
    let mut short = vec![0.0; 3 * dof];
    let bad = batch::for_each_row(
        &m,
        &[(&q[..5 * dof], dof)],
        &mut short,
        dof,
        |_, _, _, _| Ok(()),
    );
    assert!(matches!(bad, Err(Error::SizeMismatch { .. })));
}

/// Every operation declared with `row_ops!` (src/algorithm/batch.rs): its `*_batch` function
/// gives, row for row, what the checked single call gives (a broadcast input included), and a
/// non-finite input is reported with its row.
#[test]
fn declared_batches_equal_single_calls() {
    use denavit::algorithm::{coriolis as lag, crba, regressor, rnea};
    let m = denavit::models::ur5().unwrap();
    let (n, dof) = (600, m.dof());
    let (q, v, a) = (rows(n, dof, 2.0), rows(n, dof, -1.0), rows(n, dof, 0.7));
    let v_one = vec![0.1, -0.3, 0.2, 0.4, -0.5, 0.6];
    let mut d = Data::new(&m);
    let row = |x: &[f64], r: usize, len: usize| x[r * len..(r + 1) * len].to_vec();
    let check = |what: &str,
                 batched: &[f64],
                 len: usize,
                 single: &dyn Fn(&mut Data, usize) -> Vec<f64>,
                 d: &mut Data| {
        assert_eq!(batched.len(), n * len, "{what}");
        for r in [0, 1, 255, 256, 599] {
            assert_eq!(single(d, r), row(batched, r, len), "{what} row {r}");
        }
    };
    let mut out = vec![0.0; n * dof];
    batch::nonlinear_effects_batch(&m, &q, &v_one, &mut out).unwrap();
    check(
        "nonlinear_effects",
        &out,
        dof,
        &|d, r| {
            rnea::nonlinear_effects(&m, d, &row(&q, r, dof), &v_one)
                .unwrap()
                .as_slice()
                .to_vec()
        },
        &mut d,
    );
    batch::gravity_torques_batch(&m, &q, &mut out).unwrap();
    check(
        "gravity_torques",
        &out,
        dof,
        &|d, r| {
            rnea::gravity_torques(&m, d, &row(&q, r, dof))
                .unwrap()
                .as_slice()
                .to_vec()
        },
        &mut d,
    );
    rnea::rnea_batch(&m, &q, &v, &a, &mut out).unwrap();
    check(
        "rnea",
        &out,
        dof,
        &|d, r| {
            rnea::rnea(&m, d, &row(&q, r, dof), &row(&v, r, dof), &row(&a, r, dof))
                .unwrap()
                .as_slice()
                .to_vec()
        },
        &mut d,
    );
    let mut mat = vec![0.0; n * dof * dof];
    let row_major = |x: &nalgebra::DMatrix<f64>| {
        let mut o = vec![0.0; x.len()];
        batch::write_row_major(x, &mut o);
        o
    };
    crba::crba_batch(&m, &q, &mut mat).unwrap();
    check(
        "crba",
        &mat,
        dof * dof,
        &|d, r| row_major(crba::crba(&m, d, &row(&q, r, dof)).unwrap()),
        &mut d,
    );
    batch::coriolis_matrix_batch(&m, &q, &v, &mut mat).unwrap();
    check(
        "coriolis",
        &mat,
        dof * dof,
        &|d, r| row_major(lag::coriolis_matrix(&m, d, &row(&q, r, dof), &row(&v, r, dof)).unwrap()),
        &mut d,
    );
    let mut cube = vec![0.0; n * dof * dof * dof];
    batch::christoffel_batch(&m, &q, &mut cube).unwrap();
    check(
        "christoffel",
        &cube,
        dof * dof * dof,
        &|d, r| lag::christoffel(&m, d, &row(&q, r, dof)).unwrap().to_vec(),
        &mut d,
    );
    let mut e = vec![0.0; n];
    batch::kinetic_energy_batch(&m, &q, &v, &mut e).unwrap();
    check(
        "kinetic",
        &e,
        1,
        &|d, r| vec![lag::kinetic_energy(&m, d, &row(&q, r, dof), &row(&v, r, dof)).unwrap()],
        &mut d,
    );
    batch::potential_energy_batch(&m, &q, &mut e).unwrap();
    check(
        "potential",
        &e,
        1,
        &|d, r| vec![lag::potential_energy(&m, d, &row(&q, r, dof)).unwrap()],
        &mut d,
    );
    let mut c = vec![0.0; n * 3];
    batch::center_of_mass_batch(&m, &q, &mut c).unwrap();
    check(
        "com",
        &c,
        3,
        &|d, r| {
            lag::center_of_mass(&m, d, &row(&q, r, dof))
                .unwrap()
                .as_slice()
                .to_vec()
        },
        &mut d,
    );
    let mut y = vec![0.0; n * dof * 10 * dof];
    regressor::regressor_batch(&m, &q, &v, &a, &mut y).unwrap();
    check(
        "regressor",
        &y,
        10 * dof * dof,
        &|d, r| {
            row_major(
                regressor::regressor(&m, d, &row(&q, r, dof), &row(&v, r, dof), &row(&a, r, dof))
                    .unwrap(),
            )
        },
        &mut d,
    );

    // a non-finite input in row 300 is named with its row; too few inputs are a size error
    let mut bad = q.clone();
    bad[300 * dof + 2] = f64::NAN;
    let err = batch::coriolis_matrix_batch(&m, &bad, &v, &mut mat).unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }), "{err}");
    assert!(format!("{err}").contains("row 300"), "{err}");
    assert!(matches!(
        batch::run::<batch::Crba>(&m, &[&q, &v], &mut mat),
        Err(Error::SizeMismatch {
            expected: 1,
            got: 2,
            ..
        })
    ));
    assert_eq!(
        <batch::Regressor as batch::RowOp>::shape(dof).dims(),
        &[dof, 10 * dof]
    );
    assert_eq!(<batch::KineticEnergy as batch::RowOp>::shape(dof).len(), 1);
}
