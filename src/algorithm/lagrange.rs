//! The Lagrangian form `D(q) qddot + C(q, qdot) qdot + g(q) = tau`: the Christoffel symbols
//! `c_ijk = 1/2 (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k)`, the Christoffel-consistent Coriolis
//! matrix `C_kj = sum_i c_ijk qdot_i`, energies and the centre of mass.
//!
//! Both matrix algorithms work in the world frame (spatial vectors about the world origin),
//! where joint `i`'s axis is `S_i` (moving with its body: `dS_j/dq_i = S_i x S_j` for `i`
//! an ancestor of `j`) and the composite inertia of the subtree at `k` is `Ic_k`:
//!
//! * [`coriolis_matrix`] factors `C = sum_b J_b^T (I_b Jdot_b + B_b J_b)` with
//!   `B_b = 1/2 (v_b x* I_b - I_b v_b x + (I_b v_b) x-bar)`, where `(h x-bar) m = m x* h`
//!   (skew); then `Ddot = C + C^T` and `C qdot` is the RNEA's velocity term. The sums over
//!   bodies become subtree sums in one backward pass, O(n * depth) (Echeandia and Wensing 2021;
//!   Pinocchio's `computeCoriolisMatrix` gives the same C).
//! * [`mass_matrix_derivative`] differentiates the CRBA analytically: for `j` an ancestor of
//!   (or equal to) `k`, `D_jk = S_j . Ic_k S_k` and
//!   `dD_jk/dq_i = S_j . (S_i x* Ic_k S_k)` when `i` lies on the path from `j` (excluded) to
//!   `k` (included), `S_j . (S_i x* Ic_i S_k - Ic_i (S_i x S_k))` when `i` is below `k`, and zero
//!   otherwise (moving joint `i` above `j` rotates the whole subsystem rigidly). [`christoffel`]
//!   combines those n^3 derivatives; nothing is differenced.
//!
//! What does not live here: inverse and forward dynamics (`rnea`, `aba`), `D(q)` (`crba`).

use super::kinematics::forward_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{skew, Motion};
use nalgebra::{DMatrix, Matrix6, Vector3, Vector6};

/// `crm(m)`: the 6x6 matrix of `x -> m x x` on `[v; w]`: `[[[w], [v]], [0, [w]]]`.
#[inline]
fn motion_cross_matrix(m: &Motion) -> Matrix6<f64> {
    let w = skew(&m.angular);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&skew(&m.linear));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    out
}

/// `(h x-bar)`: the 6x6 matrix of `x -> x x* h` for a force `h = [f; n]`:
/// `[[0, -[f]], [-[f], -[n]]]` (skew-symmetric).
#[inline]
fn force_cross_bar_matrix(h: &Vector6<f64>) -> Matrix6<f64> {
    let f = skew(&Vector3::new(h[0], h[1], h[2]));
    let n = skew(&Vector3::new(h[3], h[4], h[5]));
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-f));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-f));
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-n));
    out
}

/// Forward pass shared by the Coriolis and Christoffel algorithms: world axes `S_i`, world
/// velocities and `dS_i/dt` (when `v` is given), world 6x6 inertias into `world_ycrb`.
fn world_forward_pass(model: &Model, data: &mut Data, q: &[f64], v: Option<&[f64]>) {
    forward_kinematics_unchecked(model, data, q);
    for i in 0..model.dof() {
        let world_from_joint = data.world_from_joint[i];
        let s = world_from_joint
            .act_motion(&model.joint_types[i].motion_subspace(&model.joint_axes[i]));
        data.world_axis[i] = s;
        let inertia = world_from_joint.act_inertia(&model.inertias[i]);
        data.world_ycrb[i] = inertia.about_origin();
        if let Some(v) = v {
            let v_parent = model.parents[i].map_or(Motion::zero(), |p| data.world_v[p]);
            let vi = v_parent + s * v[i];
            data.world_v[i] = vi;
            data.world_axis_dot[i] = vi.cross(&s);
            let h = inertia.mul_motion(&vi).to_vector();
            let crm = motion_cross_matrix(&vi);
            let ic = &data.world_ycrb[i].to_matrix();
            // B = 1/2 (crf(v) I - I crm(v) + (I v) x-bar), crf(v) = -crm(v)^T.
            data.world_coriolis_b[i] =
                (-(crm.transpose() * ic) - ic * crm + force_cross_bar_matrix(&h)) * 0.5;
        }
    }
}

/// Christoffel-consistent Coriolis matrix `C(q, qdot)` (n x n) in `data.coriolis`:
/// `C_kj = sum_i c_ijk qdot_i`, so `C qdot + g = ` the RNEA's nonlinear effects,
/// `Ddot = C + C^T` (so `Ddot - 2C` is skew-symmetric) and `C(q, x) y = C(q, y) x`.
/// World-frame factorisation, O(n * depth); see the module docs. Checks `q` and `v`.
///
/// # Example
/// ```
/// let model = denavit::models::ur5().unwrap();
/// let mut data = denavit::Data::new(&model);
/// let (q, v) = ([0.1, -0.5, 0.7, 0.2, 0.3, -0.4], [0.5, -0.2, 0.3, 1.0, -0.7, 0.2]);
/// let cv = denavit::algorithm::coriolis_matrix(&model, &mut data, &q, &v).unwrap() * nalgebra::DVector::from_row_slice(&v);
/// let g = denavit::algorithm::gravity_torques(&model, &mut data, &q).unwrap().clone();
/// let h = denavit::algorithm::nonlinear_effects(&model, &mut data, &q, &v).unwrap();
/// assert!((cv + g - h).amax() < 1e-10);
/// ```
pub fn coriolis_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DMatrix<f64>> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    coriolis_matrix_unchecked(model, data, q, v);
    Ok(&data.coriolis)
}

/// [`coriolis_matrix`] without the input checks.
pub fn coriolis_matrix_unchecked(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    // Forward pass: world axes, velocities, per-body inertia and Coriolis factor.
    world_forward_pass(model, data, q, Some(v));
    data.coriolis.fill(0.0);
    // Backward pass: when `k` is reached its subtree sums Ic_k, Bc_k are complete.
    for k in (0..model.dof()).rev() {
        let ic = data.world_ycrb[k].to_matrix();
        let bc = data.world_coriolis_b[k];
        let s_k = data.world_axis[k].to_vector();
        let f1 = ic * s_k; // Ic_k S_k
        let f2 = bc.transpose() * s_k; // Bc_k^T S_k
        let fk = ic * data.world_axis_dot[k].to_vector() + bc * s_k; // Ic_k dS_k + Bc_k S_k
        data.coriolis[(k, k)] = data.world_axis_dot[k].to_vector().dot(&f1) + s_k.dot(&f2);
        let mut j = k;
        while let Some(p) = model.parents[j] {
            j = p;
            let s_j = data.world_axis[j].to_vector();
            // j strictly above k: C_kj sums the bodies of k's subtree, C_jk those of k's too.
            data.coriolis[(k, j)] = data.world_axis_dot[j].to_vector().dot(&f1) + s_j.dot(&f2);
            data.coriolis[(j, k)] = s_j.dot(&fk);
        }
        if let Some(p) = model.parents[k] {
            let y = data.world_ycrb[k];
            data.world_ycrb[p] += y;
            data.world_coriolis_b[p] += bc;
        }
    }
}

/// Analytic derivative of the mass matrix, `dD_jk/dq_i` at flat index `i*n*n + j*n + k` of
/// `data.mass_matrix_derivative` (n^3). Checks `q`. See the module docs for the formula.
pub fn mass_matrix_derivative<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a [f64]> {
    model.check_q("q", q)?;
    data.ensure_cubic(model.dof())?;
    mass_matrix_derivative_unchecked(model, data, q);
    Ok(&data.mass_matrix_derivative)
}

/// [`mass_matrix_derivative`] without the checks (sizes the n^3 buffers on first use; call
/// [`Data::ensure_cubic`] first to get an error rather than an abort if they cannot be had).
pub fn mass_matrix_derivative_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.dof();
    if data.mass_matrix_derivative.len() != n * n * n || data.christoffel.len() != n * n * n {
        data.mass_matrix_derivative.resize(n * n * n, 0.0);
        data.christoffel.resize(n * n * n, 0.0);
    }
    // Forward pass: world axes and inertias.
    world_forward_pass(model, data, q, None);
    // Backward pass: composite inertias of every subtree, world frame.
    for k in (0..n).rev() {
        if let Some(p) = model.parents[k] {
            let ic = data.world_ycrb[k];
            data.world_ycrb[p] += ic;
        }
    }
    let dd = &mut data.mass_matrix_derivative;
    dd.fill(0.0);
    let idx = |i: usize, j: usize, k: usize| i * n * n + j * n + k;
    for k in 0..n {
        let s_k = data.world_axis[k];
        let f_k =
            crate::spatial::Force::from_vector(&(data.world_ycrb[k].to_matrix() * s_k.to_vector()));
        // i on the path from j (excluded) up to k (included): dD_jk/dq_i = S_j . (S_i x* F_k).
        // Walk j up from k; the path below j is every node visited before it.
        let mut below = k;
        let mut j_opt = model.parents[k];
        while let Some(j) = j_opt {
            let s_j = data.world_axis[j];
            let mut i = k;
            loop {
                let val = s_j.dot(&data.world_axis[i].cross_force(&f_k));
                dd[idx(i, j, k)] = val;
                dd[idx(i, k, j)] = val;
                if i == below {
                    break;
                }
                i = model.parents[i].unwrap_or(below);
            }
            below = j;
            j_opt = model.parents[j];
        }
        // i strictly below k: G_ik = S_i x* Ic_i S_k - Ic_i (S_i x S_k); dD_jk/dq_i = S_j . G_ik
        // for every j on the path from the root to k (j = k included).
        for i in (k + 1)..n {
            if !model.is_ancestor(k, i) {
                continue;
            }
            let s_i = data.world_axis[i];
            let ic_i = &data.world_ycrb[i].to_matrix();
            let a = crate::spatial::Force::from_vector(&(ic_i * s_k.to_vector()));
            let b = crate::spatial::Force::from_vector(&(ic_i * s_i.cross(&s_k).to_vector()));
            let g = s_i.cross_force(&a) - b;
            let mut j_opt = Some(k);
            while let Some(j) = j_opt {
                let val = data.world_axis[j].dot(&g);
                dd[idx(i, j, k)] = val;
                dd[idx(i, k, j)] = val;
                j_opt = model.parents[j];
            }
        }
    }
}

/// Christoffel symbols of the first kind, `c_ijk = 1/2 (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k)`
/// (0-based, the course notes' index order), at flat index `i*n*n + j*n + k` of
/// `data.christoffel` (n^3), from the analytic [`mass_matrix_derivative`]. `c_ijk = c_jik`,
/// and `C_kj = sum_i c_ijk qdot_i` is [`coriolis_matrix`]. Checks `q`.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let q2 = 0.7;
/// let c = denavit::algorithm::christoffel(&model, &mut data, &[0.0, q2]).unwrap();
/// // D_12 = I2 + m2 (l2^2 / 4 + l1 l2 / 2 cos q2), so c_221 (0-based c[1][1][0]) = dD_12/dq2.
/// assert!((c[1 * 4 + 1 * 2 + 0] + 0.5 * q2.sin()).abs() < 1e-12);
/// ```
pub fn christoffel<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a [f64]> {
    model.check_q("q", q)?;
    data.ensure_cubic(model.dof())?;
    christoffel_unchecked(model, data, q);
    Ok(&data.christoffel)
}

/// [`christoffel`] without the checks.
pub fn christoffel_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    mass_matrix_derivative_unchecked(model, data, q);
    let n = model.dof();
    let dd = &data.mass_matrix_derivative;
    let idx = |i: usize, j: usize, k: usize| i * n * n + j * n + k;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                data.christoffel[idx(i, j, k)] =
                    0.5 * (dd[idx(i, k, j)] + dd[idx(j, k, i)] - dd[idx(k, i, j)]);
            }
        }
    }
}

/// Kinetic energy `T = 1/2 qdot^T D(q) qdot = sum_b 1/2 v_b . I_b v_b`, J (also in
/// `data.kinetic_energy`; fills `data.v`, joint frames). Checks `q`, `v`.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64> {
    model.check_q("q", q)?;
    model.check_q("v", v)?;
    Ok(kinetic_energy_unchecked(model, data, q, v))
}

/// [`kinetic_energy`] without the checks.
pub fn kinetic_energy_unchecked(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> f64 {
    forward_kinematics_unchecked(model, data, q);
    let mut t = 0.0;
    for i in 0..model.dof() {
        let s = model.joint_types[i].motion_subspace(&model.joint_axes[i]);
        let v_parent = model.parents[i].map_or(Motion::zero(), |p| data.v[p]);
        let vi = data.parent_from_joint[i].act_inv_motion(&v_parent) + s * v[i];
        data.v[i] = vi;
        t += model.inertias[i].kinetic_energy(&vi);
    }
    data.kinetic_energy = t;
    t
}

/// Potential energy `V(q) = -sum_b m_b g . c_b` (world centres of mass `c_b`; zero when every
/// centre of mass is at `z = 0` for the default gravity), J, with `dV/dq = g(q)`. Also in
/// `data.potential_energy`. Checks `q`.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    model.check_q("q", q)?;
    forward_kinematics_unchecked(model, data, q);
    let mut v = 0.0;
    for i in 0..model.dof() {
        let inertia = &model.inertias[i];
        v -= inertia.mass
            * model
                .gravity
                .dot(&data.world_from_joint[i].act_point(&inertia.com));
    }
    data.potential_energy = v;
    Ok(v)
}

/// Centre of mass of the moving bodies in the world frame, m (also in `data.com`). Links welded
/// to the world are not included (as Pinocchio). Checks `q`; a model without mass is an
/// [`Error::Numerical`].
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Result<Vector3<f64>> {
    model.check_q("q", q)?;
    forward_kinematics_unchecked(model, data, q);
    let mut m = 0.0;
    let mut mc = Vector3::zeros();
    for i in 0..model.dof() {
        let inertia = &model.inertias[i];
        m += inertia.mass;
        mc += inertia.mass * data.world_from_joint[i].act_point(&inertia.com);
    }
    if m.is_nan() || m <= 0.0 {
        return Err(Error::Numerical {
            what: "centre of mass".into(),
            message: "the moving bodies have no mass".into(),
        });
    }
    data.com = mc / m;
    Ok(data.com)
}
