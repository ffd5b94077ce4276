//! The native half of the side-by-side benchmark (`benches/compare.py` drives it).
//!
//! `cargo bench --bench native -- [--dump DIR] [--robots ur5,panda7] [--ops fk_all,rnea]
//! [--calls N] [--unaligned]`
//! times each operation on each robot (median ns per call over many batches, cycling through
//! 64 fixed configurations) and prints one JSON object on stdout. `--dump DIR` also writes
//! `DIR/<robot>.model` and `DIR/<robot>.conf` for `benches/pinocchio_cpp`, which then times
//! Pinocchio on exactly the same model and configurations. Each result carries a `check`
//! vector (outputs at configuration 0) so the driver can confirm both libraries computed the
//! same thing. `--calls N` runs each operation exactly N times untimed and prints no results:
//! a fixed workload for `perf stat -e instructions` or `perf record`. `--unaligned` runs every
//! joint on the general (unaligned) kernel, to measure what the typed joints save.

mod common;

use denavit::algorithm as alg;
use denavit::{Data, Model};
use std::hint::black_box;
use std::time::Instant;

type Conf = (Vec<f64>, Vec<f64>, Vec<f64>);

/// One operation: runs on (model, data, configuration) and returns a check vector when asked.
struct Op {
    name: &'static str,
    run: fn(&Model, &mut Data, &Conf),
    check: fn(&Model, &mut Data, &Conf) -> Vec<f64>,
}

fn fk_all(m: &Model, d: &mut Data, c: &Conf) {
    alg::kinematics::forward_kinematics_unchecked(m, d, &c.0);
    alg::update_frames(m, d);
}

fn fk_all_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    fk_all(m, d, c);
    d.world_from_frame
        .iter()
        .flat_map(|t| t.trans.iter().copied().collect::<Vec<_>>())
        .collect()
}

fn jac(m: &Model, d: &mut Data, c: &Conf) {
    // the same work as Pinocchio's computeFrameJacobian: kinematics along the frame's support,
    // then the columns
    let mut j = std::mem::replace(&mut d.jacobian, nalgebra::Matrix6xX::zeros(0));
    alg::jacobian::frame_jacobian_at_unchecked(
        m,
        d,
        &c.0,
        m.end_effector(),
        alg::jacobian::Reference::World,
        &mut j,
    );
    d.jacobian = j;
}

fn jac_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    jac(m, d, c);
    let j = &d.jacobian;
    (0..6)
        .flat_map(|r| (0..m.dof()).map(move |k| j[(r, k)]))
        .collect()
}

fn rnea(m: &Model, d: &mut Data, c: &Conf) {
    alg::rnea::rnea_unchecked(m, d, &c.0, Some(&c.1), Some(&c.2), None);
}

fn rnea_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    rnea(m, d, c);
    d.tau.iter().copied().collect()
}

fn crba(m: &Model, d: &mut Data, c: &Conf) {
    alg::crba::crba_unchecked(m, d, &c.0);
}

fn crba_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    crba(m, d, c);
    let n = m.dof();
    (0..n)
        .flat_map(|r| (0..n).map(move |k| (r, k)))
        .map(|(r, k)| d.mass_matrix[(r, k)])
        .collect()
}

fn aba(m: &Model, d: &mut Data, c: &Conf) {
    let _ = alg::aba::aba_unchecked(m, d, &c.0, &c.1, &c.2, None);
}

fn aba_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    aba(m, d, c);
    d.ddq.iter().copied().collect()
}

fn coriolis(m: &Model, d: &mut Data, c: &Conf) {
    alg::lagrange::coriolis_matrix_unchecked(m, d, &c.0, &c.1);
}

fn coriolis_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    coriolis(m, d, c);
    let n = m.dof();
    (0..n)
        .map(|r| (0..n).map(|k| d.coriolis[(r, k)] * c.1[k]).sum())
        .collect()
}

fn christoffel(m: &Model, d: &mut Data, c: &Conf) {
    alg::lagrange::christoffel_unchecked(m, d, &c.0);
}

/// `sum_ij c_ijk v_i v_j = (C v)_k`.
fn christoffel_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    christoffel(m, d, c);
    let n = m.dof();
    let g = &d.christoffel;
    (0..n)
        .map(|k| {
            let mut s = 0.0;
            for i in 0..n {
                for j in 0..n {
                    s += g[i * n * n + j * n + k] * c.1[i] * c.1[j];
                }
            }
            s
        })
        .collect()
}

fn rnea_derivatives(m: &Model, d: &mut Data, c: &Conf) {
    let _ = d.ensure_derivatives(m.dof());
    alg::derivatives::rnea_derivatives_unchecked(m, d, &c.0, &c.1, &c.2);
}

fn row_major(x: &nalgebra::DMatrix<f64>) -> impl Iterator<Item = f64> + '_ {
    (0..x.nrows()).flat_map(move |r| (0..x.ncols()).map(move |k| x[(r, k)]))
}

/// `dtau_dq` then `dtau_dv`, row-major.
fn rnea_derivatives_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    rnea_derivatives(m, d, c);
    let dd = &d.derivatives;
    row_major(&dd.dtau_dq)
        .chain(row_major(&dd.dtau_dv))
        .collect()
}

fn aba_derivatives(m: &Model, d: &mut Data, c: &Conf) {
    let _ = d.ensure_derivatives(m.dof());
    let _ = alg::derivatives::aba_derivatives_unchecked(m, d, &c.0, &c.1, &c.2);
}

/// `ddq_dq` then `ddq_dv`, row-major.
fn aba_derivatives_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    aba_derivatives(m, d, c);
    let dd = &d.derivatives;
    row_major(&dd.ddq_dq).chain(row_major(&dd.ddq_dv)).collect()
}

fn regressor(m: &Model, d: &mut Data, c: &Conf) {
    let _ = d.ensure_regressor(m.dof());
    alg::regressor::regressor_unchecked(m, d, &c.0, &c.1, &c.2);
}

fn regressor_check(m: &Model, d: &mut Data, c: &Conf) -> Vec<f64> {
    regressor(m, d, c);
    row_major(&d.derivatives.regressor).collect()
}

fn ops() -> Vec<Op> {
    vec![
        Op {
            name: "fk_all",
            run: fk_all,
            check: fk_all_check,
        },
        Op {
            name: "jacobian",
            run: jac,
            check: jac_check,
        },
        Op {
            name: "rnea",
            run: rnea,
            check: rnea_check,
        },
        Op {
            name: "crba",
            run: crba,
            check: crba_check,
        },
        Op {
            name: "aba",
            run: aba,
            check: aba_check,
        },
        Op {
            name: "coriolis",
            run: coriolis,
            check: coriolis_check,
        },
        Op {
            name: "christoffel",
            run: christoffel,
            check: christoffel_check,
        },
        Op {
            name: "rnea_derivatives",
            run: rnea_derivatives,
            check: rnea_derivatives_check,
        },
        Op {
            name: "aba_derivatives",
            run: aba_derivatives,
            check: aba_derivatives_check,
        },
        Op {
            name: "regressor",
            run: regressor,
            check: regressor_check,
        },
    ]
}

/// Median ns per call of `f` over 31 batches of calls, each batch about 1 ms.
fn time(mut f: impl FnMut(usize)) -> f64 {
    for i in 0..200 {
        f(i);
    }
    let mut reps = 16usize;
    loop {
        let t = Instant::now();
        for i in 0..reps {
            f(i);
        }
        if t.elapsed().as_secs_f64() > 1e-3 || reps > 1 << 24 {
            break;
        }
        reps *= 2;
    }
    let mut samples: Vec<f64> = (0..31)
        .map(|_| {
            let t = Instant::now();
            for i in 0..reps {
                f(i);
            }
            t.elapsed().as_secs_f64() * 1e9 / reps as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn arg_list(args: &[String], flag: &str) -> Vec<String> {
    args.iter()
        .position(|a| a == flag)
        .and_then(|i| args.get(i + 1))
        .map(|s| s.split(',').map(str::to_string).collect())
        .unwrap_or_default()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let robots = common::robots(&arg_list(&args, "--robots"));
    let want_ops = arg_list(&args, "--ops");
    let dump = arg_list(&args, "--dump").into_iter().next();
    // `--calls N`: run each operation exactly N times, untimed (for `perf stat` / `perf record`)
    let calls: Option<usize> = arg_list(&args, "--calls")
        .first()
        .and_then(|s| s.parse().ok());
    // `--unaligned`: every joint on the general kernel (what the typed joints save)
    let unaligned = args.iter().any(|a| a == "--unaligned");
    let mut out = Vec::new();
    for bot in &robots {
        let general;
        let m = if unaligned {
            general = bot.model.with_unaligned_joints();
            &general
        } else {
            &bot.model
        };
        let confs = common::configs(m, 64);
        if let Some(dir) = &dump {
            let _ = std::fs::create_dir_all(dir);
            let _ = std::fs::write(format!("{dir}/{}.model", bot.name), common::dump_model(m));
            let _ = std::fs::write(
                format!("{dir}/{}.conf", bot.name),
                common::dump_configs(&confs),
            );
        }
        let mut data = Data::new(m);
        let mut res = Vec::new();
        for op in ops()
            .into_iter()
            .filter(|o| want_ops.is_empty() || want_ops.iter().any(|w| w == o.name))
        {
            let check = (op.check)(m, &mut data, &confs[0]);
            if let Some(calls) = calls {
                for i in 0..calls {
                    (op.run)(black_box(m), &mut data, black_box(&confs[i & 63]));
                }
                continue;
            }
            let ns = time(|i| {
                (op.run)(black_box(m), &mut data, black_box(&confs[i & 63]));
            });
            let check: Vec<String> = check.iter().map(|x| format!("{x:e}")).collect();
            res.push(format!(
                "\"{}\": {{\"ns\": {ns:.1}, \"check\": [{}]}}",
                op.name,
                check.join(", ")
            ));
        }
        out.push(format!(
            "\"{}\": {{\"dof\": {}, \"nframes\": {}, \"ops\": {{{}}}}}",
            bot.name,
            m.dof(),
            m.nframes(),
            res.join(", ")
        ));
    }
    println!("{{{}}}", out.join(", "));
}
