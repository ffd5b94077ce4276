//! The Coriolis and Christoffel terms of the Lagrangian form `D(q) qddot + C(q, qdot) qdot +
//! g(q) = tau` for a rigid-body `Model` (this file was `lagrange.rs`): the Christoffel symbols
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
//!   Pinocchio's `computeCoriolisMatrix` gives the same C). `B_b` has the closed form of
//!   [`CoriolisFactor`] (12 numbers, no 6x6 products) and the inertias are [`SpatialInertia`]s
//!   about the world origin, so the subtree sums are sums of 22 numbers per body.
//! * [`mass_matrix_derivative`] differentiates the CRBA analytically: for `j` an ancestor of
//!   (or equal to) `k`, `D_jk = S_j . Ic_k S_k` and
//!   `dD_jk/dq_i = S_j . (S_i x* Ic_k S_k)` when `i` lies on the path from `j` (excluded) to
//!   `k` (included), `S_j . (S_i x* Ic_i S_k - Ic_i (S_i x S_k))` when `i` is below `k`, and zero
//!   otherwise (moving joint `i` above `j` rotates the whole subsystem rigidly). [`christoffel`]
//!   combines those derivatives; nothing is differenced. Both are non-zero only for
//!   `i, j, k` on one path from the root, so on a tree most of the n^3 entries are structural
//!   zeros that are filled once per call and never visited.
//!
//! What does not live here: inverse and forward dynamics (`rnea`, `aba`), `D(q)` (`crba`), the
//! Coriolis factor itself ([`crate::spatial::CoriolisFactor`]), systems given by `D(q)` and
//! `V(q)` rather than a `Model` (`crate::lagrangian`).

use super::kinematics::forward_kinematics_unchecked;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{Motion, SpatialInertia};

/// Moved to [`crate::spatial`] (a spatial-algebra quantity that `Data` stores); the old path
/// keeps working.
pub use crate::spatial::CoriolisFactor;
use nalgebra::{DMatrix, Vector3};

/// Forward pass shared by the Coriolis and Christoffel algorithms: world axes `S_i`, world
/// velocities and `dS_i/dt` (when `v` is given), world inertias (about the origin) into
/// `world_ycrb`, Coriolis factors into `world_coriolis_b`.
fn world_forward_pass(model: &Model, data: &mut Data, q: &[f64], v: Option<&[f64]>) {
    forward_kinematics_unchecked(model, data, q);
    for i in 0..model.dof() {
        let world_from_joint = &data.world_from_joint[i];
        let s = model.joint_types[i].subspace_in(world_from_joint, &model.joint_axes[i]);
        data.world_axis[i] = s;
        let inertia = world_from_joint.act_spatial_inertia(&model.inertias[i].about_origin());
        data.world_ycrb[i] = inertia;
        if let Some(v) = v {
            let v_parent = model.parents[i].map_or(Motion::zero(), |p| data.world_v[p]);
            let vi = v_parent + s * v[i];
            data.world_v[i] = vi;
            data.world_axis_dot[i] = vi.cross(&s);
            data.world_coriolis_b[i] = CoriolisFactor::of_body(&inertia, &vi);
        }
    }
}

/// Christoffel-consistent Coriolis matrix `C(q, qdot)` (n x n) in `data.coriolis`:
/// `C_kj = sum_i c_ijk qdot_i`, so `C qdot + g = ` the RNEA's nonlinear effects,
/// `Ddot = C + C^T` (so `Ddot - 2C` is skew-symmetric) and `C(q, x) y = C(q, y) x`.
/// World-frame factorisation, O(n * depth); see the module docs. Checks `q` and `v`.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q` or `v` does not have `dof` entries, [`Error::NonFinite`] for a
/// non-finite entry; [`Error::OutOfMemory`] when the n x n matrices cannot be allocated.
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
    data.ensure_square()?;
    coriolis_matrix_unchecked(model, data, q, v);
    Ok(&data.coriolis)
}

/// [`coriolis_matrix`] without the input checks (`data.coriolis` sized, as for
/// [`super::crba::crba_unchecked`]).
pub fn coriolis_matrix_unchecked(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    // Forward pass: world axes, velocities, per-body inertia and Coriolis factor.
    world_forward_pass(model, data, q, Some(v));
    let n = model.dof();
    data.coriolis.as_mut_slice().fill(0.0);
    let c = data.coriolis.as_mut_slice();
    // Backward pass: when `k` is reached its subtree sums Ic_k, Bc_k are complete. A chain
    // link's sums reach its parent in registers (`carry`), not through memory.
    let mut carry = (SpatialInertia::zero(), CoriolisFactor::default());
    for k in (0..n).rev() {
        let mut ic = data.world_ycrb[k];
        let mut bc = data.world_coriolis_b[k];
        if k + 1 < n && model.parents[k + 1] == Some(k) {
            ic += carry.0;
            bc += carry.1;
        }
        let s_k = data.world_axis[k];
        let ds_k = data.world_axis_dot[k];
        let f1 = ic.mul_motion(&s_k); // Ic_k S_k
        let f2 = bc.tr_mul_motion(&s_k); // Bc_k^T S_k
        let fk = ic.mul_motion(&ds_k) + bc.mul_motion(&s_k); // Ic_k dS_k + Bc_k S_k
        c[k * n + k] = ds_k.dot(&f1) + s_k.dot(&f2);
        let mut j = k;
        while let Some(p) = model.parents[j] {
            j = p;
            let s_j = &data.world_axis[j];
            // j strictly above k: C_kj sums the bodies of k's subtree, C_jk those of k's too.
            c[j * n + k] = data.world_axis_dot[j].dot(&f1) + s_j.dot(&f2);
            c[k * n + j] = s_j.dot(&fk);
        }
        match model.parents[k] {
            Some(p) if p + 1 == k => carry = (ic, bc),
            Some(p) => {
                data.world_ycrb[p] += ic;
                data.world_coriolis_b[p] += bc;
            }
            None => {}
        }
        data.world_ycrb[k] = ic;
        data.world_coriolis_b[k] = bc;
    }
}

/// Analytic derivative of the mass matrix, `dD_jk/dq_i` at flat index `i*n*n + j*n + k` of
/// `data.mass_matrix_derivative` (n^3). Checks `q`. See the module docs for the formula.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q` does not have `dof` entries, [`Error::NonFinite`] for a
/// non-finite entry, [`Error::OutOfMemory`] when the n^3 buffers cannot be allocated.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let d = denavit::algorithm::mass_matrix_derivative(&model, &mut data, &[0.3, 0.5]).unwrap().to_vec();
/// // the planar arm's D depends on the elbow angle only: dD/dq1 = 0
/// assert!(d[..4].iter().all(|x| x.abs() < 1e-12) && d[4].abs() > 0.1);
/// ```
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
            let (head, tail) = data.world_ycrb.split_at_mut(k);
            head[p] += tail[0];
        }
    }
    let dd = &mut data.mass_matrix_derivative;
    dd.fill(0.0);
    let idx = |i: usize, j: usize, k: usize| i * n * n + j * n + k;
    for k in 0..n {
        let s_k = data.world_axis[k];
        let f_k = data.world_ycrb[k].mul_motion(&s_k);
        // i on the path from j (excluded) up to k (included): dD_jk/dq_i = S_j . (S_i x* F_k).
        // S_i x* F_k once per i on k's support (in tmp_force), then one dot product per (i, j).
        let mut i_opt = Some(k);
        while let Some(i) = i_opt {
            data.tmp_force[i] = data.world_axis[i].cross_force(&f_k);
            i_opt = model.parents[i];
        }
        // Walk j up from k; the path below j is every node visited before it.
        let mut below = k;
        let mut j_opt = model.parents[k];
        while let Some(j) = j_opt {
            let s_j = data.world_axis[j];
            let mut i = k;
            loop {
                let val = s_j.dot(&data.tmp_force[i]);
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
        // for every j on the path from the root to k (j = k included). The descendants of k,
        // in increasing order (parents come first), are collected in data.chain.
        data.chain.clear();
        for i in (k + 1)..n {
            let Some(p) = model.parents[i] else {
                continue;
            };
            if p == k || data.chain.binary_search(&p).is_ok() {
                data.chain.push(i);
            }
        }
        for &i in &data.chain {
            let s_i = data.world_axis[i];
            let ic_i = &data.world_ycrb[i];
            let a = ic_i.mul_motion(&s_k);
            let b = ic_i.mul_motion(&s_i.cross(&s_k));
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
/// # Errors
/// As [`mass_matrix_derivative`].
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
    let nn = n * n;
    let dd = &data.mass_matrix_derivative;
    let out = &mut data.christoffel;
    // dd is exactly symmetric in its last two indices, so
    // c_ijk = 1/2 (dd[i,k,j] + dd[j,k,i] - dd[k,i,j]) = 1/2 (dd[i,j,k] + dd[j,i,k] - dd[k,i,j]).
    // dd[a,b,c] is non-zero only when a, b, c lie on one path from the root (each an ancestor of
    // or equal to another; see the module docs), so c_ijk is too: on a tree most of the n^3
    // entries are structural zeros, and the dense loop's read dd[k,i,j] at stride n^2 (a cache
    // conflict on every entry) costs more than the rest. Zero everything once, then visit the
    // pairs i, j on one path (d the deeper, a on its root path, both orders) and for them the k
    // on a path with d: its ancestors, itself and its descendants.
    out.fill(0.0);
    let path = &mut data.chain;
    for d in 0..n {
        path.clear();
        let mut up = Some(d);
        while let Some(x) = up {
            path.push(x);
            up = model.parents[x];
        }
        let n_up = path.len();
        // parents come before their children: a later joint whose parent is d or already listed
        // below d descends from d (the part below d is in increasing order)
        for x in (d + 1)..n {
            if let Some(p) = model.parents[x] {
                if p == d || path[n_up..].binary_search(&p).is_ok() {
                    path.push(x);
                }
            }
        }
        for t in 0..n_up {
            let a = path[t];
            let (row_da, row_ad) = (d * nn + a * n, a * nn + d * n);
            for &k in path.iter() {
                let c = 0.5 * (dd[row_da + k] + dd[row_ad + k] - dd[k * nn + d * n + a]);
                out[row_da + k] = c;
                out[row_ad + k] = c;
            }
        }
    }
}

/// Kinetic energy `T = 1/2 qdot^T (D(q) + diag(armature)) qdot = sum_b 1/2 v_b . I_b v_b +
/// sum_i 1/2 armature_i qdot_i^2`, J (also in
/// `data.kinetic_energy`; fills `data.v`, joint frames). Checks `q`, `v`.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q` or `v` does not have `dof` entries, [`Error::NonFinite`] for a
/// non-finite entry.
///
/// # Example
/// ```
/// // one unit rod of 1 kg (the second has no mass) turning at 1 rad/s: T = 1/2 (m l^2 / 3) w^2
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 0.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let t = denavit::algorithm::kinetic_energy(&model, &mut data, &[0.2, 0.0], &[1.0, 0.0]).unwrap();
/// assert!((t - 1.0 / 6.0).abs() < 1e-12);
/// ```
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
        // the rotor's energy: the armature is on the diagonal of D (as Pinocchio's
        // computeKineticEnergy), so that T + V is conserved without friction
        t += model.inertias[i].kinetic_energy(&vi) + 0.5 * model.armature[i] * v[i] * v[i];
    }
    data.kinetic_energy = t;
    t
}

/// Potential energy `V(q) = -sum_b m_b g . c_b` (world centres of mass `c_b`; zero when every
/// centre of mass is at `z = 0` for the default gravity), J, with `dV/dq = g(q)`. Also in
/// `data.potential_energy`. Checks `q`.
///
/// # Errors
/// [`Error::SizeMismatch`] when `q` does not have `dof` entries, [`Error::NonFinite`] for a
/// non-finite entry.
///
/// # Example
/// ```
/// // the planar arm (gravity along -y) raised straight up: V = g (m1 l1/2 + m2 (l1 + l2/2))
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let v = denavit::algorithm::potential_energy(&model, &mut data, &[std::f64::consts::FRAC_PI_2, 0.0]).unwrap();
/// assert!((v - 9.81 * 2.0).abs() < 1e-12);
/// ```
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
///
/// # Errors
/// [`Error::SizeMismatch`] / [`Error::NonFinite`] for a bad `q`; [`Error::Numerical`] for a model
/// without mass.
///
/// # Example
/// ```
/// let model = denavit::models::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// let mut data = denavit::Data::new(&model);
/// let c = denavit::algorithm::center_of_mass(&model, &mut data, &[0.0, 0.0]).unwrap();
/// // two equal rods along x: the middle of the 2 m arm
/// assert!((c - nalgebra::Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-12);
/// ```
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
