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
