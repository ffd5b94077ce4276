// The Pinocchio half of the side-by-side benchmark (built and run by benches/compare.py).
//
// Usage: bench DIR robot [robot ...]
// Reads DIR/<robot>.model and DIR/<robot>.conf (written by `cargo bench --bench native --
// --dump DIR`), builds the same kinematic tree with Pinocchio (joints in denavit's order, axis-
// aligned revolute/prismatic joints specialised to RX/RY/RZ/PX/PY/PZ as Pinocchio's URDF parser
// does, denavit's frames added as OP_FRAMEs), and times each operation exactly as
// benches/native.rs does: median ns per call over 31 batches of ~1 ms, cycling through the
// configurations. Prints one JSON object with a `check` vector per operation (outputs at
// configuration 0) so the driver can confirm both libraries computed the same thing.
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/rnea-second-order-derivatives.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/regressor.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace pin = pinocchio;
using Eigen::VectorXd;

struct Conf {
  VectorXd q, v, a;
};

static Eigen::Matrix3d read_rot(std::istream &in) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) in >> r(i, j);
  return r;
}

static Eigen::Vector3d read_vec(std::istream &in) {
  Eigen::Vector3d v;
  in >> v[0] >> v[1] >> v[2];
  return v;
}

static bool is_unit(const Eigen::Vector3d &a, int k) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[k] = 1.0;
  return a == e;
}

static pin::JointModel make_joint(const std::string &type, const Eigen::Vector3d &axis) {
  if (type == "R") {
    if (is_unit(axis, 0)) return pin::JointModelRX();
    if (is_unit(axis, 1)) return pin::JointModelRY();
    if (is_unit(axis, 2)) return pin::JointModelRZ();
    return pin::JointModelRevoluteUnaligned(axis);
  }
  if (is_unit(axis, 0)) return pin::JointModelPX();
  if (is_unit(axis, 1)) return pin::JointModelPY();
  if (is_unit(axis, 2)) return pin::JointModelPZ();
  return pin::JointModelPrismaticUnaligned(axis);
}

// Returns the frame index of denavit's end effector.
static pin::FrameIndex load_model(const std::string &path, pin::Model &model) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string tag, name;
  pin::FrameIndex ee = 0;
  std::vector<pin::FrameIndex> frame_ids;
  while (in >> tag) {
    if (tag == "name") {
      in >> model.name;
    } else if (tag == "gravity") {
      model.gravity = pin::Motion(read_vec(in), Eigen::Vector3d::Zero());
    } else if (tag == "njoints" || tag == "nframes") {
      int n;
      in >> n;
    } else if (tag == "joint") {
      std::string type;
      long parent;
      in >> name >> type >> parent;
      Eigen::Vector3d axis = read_vec(in);
      Eigen::Matrix3d r = read_rot(in);
      Eigen::Vector3d p = read_vec(in);
      double mass;
      in >> mass;
      Eigen::Vector3d com = read_vec(in);
      double ixx, ixy, ixz, iyy, iyz, izz;
      in >> ixx >> ixy >> ixz >> iyy >> iyz >> izz;
      Eigen::Matrix3d ic;
      ic << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      pin::JointIndex jid =
          model.addJoint(pin::JointIndex(parent + 1), make_joint(type, axis), pin::SE3(r, p), name);
      model.appendBodyToJoint(jid, pin::Inertia(mass, com, ic), pin::SE3::Identity());
    } else if (tag == "frame") {
      long parent;
      in >> name >> parent;
      Eigen::Matrix3d r = read_rot(in);
      Eigen::Vector3d p = read_vec(in);
      frame_ids.push_back(model.addFrame(
          pin::Frame(name, pin::JointIndex(parent + 1), pin::SE3(r, p), pin::OP_FRAME)));
    } else if (tag == "ee") {
      size_t k;
      in >> k;
      ee = frame_ids.at(k);
    } else {
      throw std::runtime_error("bad tag " + tag);
    }
  }
  return ee;
}

static std::vector<Conf> load_confs(const std::string &path) {
  std::ifstream in(path);
  std::string t1, t2;
  size_t k, n;
  in >> t1 >> k >> t2 >> n;
  std::vector<Conf> cs(k);
  for (auto &c : cs) {
    c.q.resize(n), c.v.resize(n), c.a.resize(n);
    for (size_t i = 0; i < n; ++i) in >> c.q[i];
    for (size_t i = 0; i < n; ++i) in >> c.v[i];
    for (size_t i = 0; i < n; ++i) in >> c.a[i];
  }
  return cs;
}

// Median ns per call over 31 batches of about 1 ms (as benches/native.rs).
static double time_it(const std::function<void(size_t)> &f) {
  using clk = std::chrono::steady_clock;
  for (size_t i = 0; i < 200; ++i) f(i);
  size_t reps = 16;
  for (;;) {
    auto t = clk::now();
    for (size_t i = 0; i < reps; ++i) f(i);
    double s = std::chrono::duration<double>(clk::now() - t).count();
    if (s > 1e-3 || reps > (size_t(1) << 24)) break;
    reps *= 2;
  }
  std::vector<double> samples;
  for (int b = 0; b < 31; ++b) {
    auto t = clk::now();
    for (size_t i = 0; i < reps; ++i) f(i);
    samples.push_back(std::chrono::duration<double>(clk::now() - t).count() * 1e9 / double(reps));
  }
  std::sort(samples.begin(), samples.end());
  return samples[samples.size() / 2];
}

static std::string fmt_vec(const std::vector<double> &v) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

template <class M> static std::vector<double> row_major(const M &m) {
  std::vector<double> out;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) out.push_back(m(i, j));
  return out;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    std::cerr << "usage: bench DIR robot [robot ...]\n";
    return 2;
  }
  std::string dir = argv[1];
  std::cout << "{";
  for (int r = 2; r < argc; ++r) {
    std::string robot = argv[r];
    pin::Model model;
    pin::FrameIndex ee = load_model(dir + "/" + robot + ".model", model);
    std::vector<Conf> cs = load_confs(dir + "/" + robot + ".conf");
    const size_t K = cs.size();
    pin::Data data(model);
    const int n = model.nv;
    pin::Data::Matrix6x J = pin::Data::Matrix6x::Zero(6, n);
    const Conf &c0 = cs[0];
    std::vector<std::string> ops;
    auto emit = [&](const std::string &name, double ns, const std::vector<double> &check,
                    const std::string &note) {
      std::ostringstream s;
      s << "\"" << name << "\": {\"ns\": " << ns << ", \"note\": \"" << note
        << "\", \"check\": " << fmt_vec(check) << "}";
      ops.push_back(s.str());
    };

    // FK, all frames.
    {
      pin::framesForwardKinematics(model, data, c0.q);
      std::vector<double> chk;
      for (size_t f = 1; f < model.frames.size(); ++f)
        for (int k = 0; k < 3; ++k) chk.push_back(data.oMf[f].translation()[k]);
      double ns = time_it([&](size_t i) { pin::framesForwardKinematics(model, data, cs[i % K].q); });
      emit("fk_all", ns, chk, "framesForwardKinematics");
    }
    // Frame Jacobian of the end effector, world-aligned axes at the frame origin.
    {
      J.setZero();
      pin::computeFrameJacobian(model, data, c0.q, ee, pin::LOCAL_WORLD_ALIGNED, J);
      std::vector<double> chk = row_major(J);
      double ns = time_it([&](size_t i) {
        pin::computeFrameJacobian(model, data, cs[i % K].q, ee, pin::LOCAL_WORLD_ALIGNED, J);
      });
      emit("jacobian", ns, chk, "computeFrameJacobian LOCAL_WORLD_ALIGNED");
    }
    // RNEA.
    {
      pin::rnea(model, data, c0.q, c0.v, c0.a);
      std::vector<double> chk(data.tau.data(), data.tau.data() + n);
      double ns = time_it([&](size_t i) { pin::rnea(model, data, cs[i % K].q, cs[i % K].v, cs[i % K].a); });
      emit("rnea", ns, chk, "rnea");
    }
    // CRBA: Pinocchio fills the upper triangle only; the faster of its two conventions counts.
    {
      pin::crba(model, data, c0.q);
      Eigen::MatrixXd M = data.M;
      M.triangularView<Eigen::StrictlyLower>() = M.transpose();
      std::vector<double> chk = row_major(M);
      double local = time_it([&](size_t i) { pin::crba(model, data, cs[i % K].q, pin::Convention::LOCAL); });
      double world = time_it([&](size_t i) { pin::crba(model, data, cs[i % K].q, pin::Convention::WORLD); });
      emit("crba", std::min(local, world), chk,
           local <= world ? "crba LOCAL (upper triangle)" : "crba WORLD (upper triangle)");
    }
    // ABA with tau = the configuration's `a` column; the faster convention counts.
    {
      pin::aba(model, data, c0.q, c0.v, c0.a);
      std::vector<double> chk(data.ddq.data(), data.ddq.data() + n);
      double local = time_it([&](size_t i) {
        pin::aba(model, data, cs[i % K].q, cs[i % K].v, cs[i % K].a, pin::Convention::LOCAL);
      });
      double world = time_it([&](size_t i) {
        pin::aba(model, data, cs[i % K].q, cs[i % K].v, cs[i % K].a, pin::Convention::WORLD);
      });
      emit("aba", std::min(local, world), chk, local <= world ? "aba LOCAL" : "aba WORLD");
    }
    // Coriolis matrix; the check is C(q, v) v.
    {
      pin::computeCoriolisMatrix(model, data, c0.q, c0.v);
      VectorXd cv = data.C * c0.v;
      std::vector<double> chk(cv.data(), cv.data() + n);
      double ns = time_it([&](size_t i) { pin::computeCoriolisMatrix(model, data, cs[i % K].q, cs[i % K].v); });
      emit("coriolis", ns, chk, "computeCoriolisMatrix");
    }
    // Christoffel symbols: Pinocchio has no such function; d2tau/dv2 = 2 Gamma (symmetrised) is
    // the cheapest call that yields them, and it also fills d2tau/dq2, d2tau/dqdv, dM/dq.
    {
      pin::ComputeRNEASecondOrderDerivatives(model, data, c0.q, c0.v, c0.a);
      std::vector<double> chk(n, 0.0);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) chk[i] += 0.5 * data.d2tau_dvdv(i, j, k) * c0.v[j] * c0.v[k];
      double ns = time_it([&](size_t i) {
        pin::ComputeRNEASecondOrderDerivatives(model, data, cs[i % K].q, cs[i % K].v, cs[i % K].a);
      });
      emit("christoffel", ns, chk, "ComputeRNEASecondOrderDerivatives (d2tau_dvdv = 2 Gamma)");
    }

    // First-order derivatives of the RNEA; the check is dtau_dq then dtau_dv (row-major).
    {
      pin::computeRNEADerivatives(model, data, c0.q, c0.v, c0.a);
      std::vector<double> chk = row_major(data.dtau_dq), dv = row_major(data.dtau_dv);
      chk.insert(chk.end(), dv.begin(), dv.end());
      double ns = time_it([&](size_t i) {
        pin::computeRNEADerivatives(model, data, cs[i % K].q, cs[i % K].v, cs[i % K].a);
      });
      emit("rnea_derivatives", ns, chk, "computeRNEADerivatives");
    }
    // First-order derivatives of the ABA at tau = the configuration's `a` column; the check is
    // ddq_dq then ddq_dv (row-major).
    {
      pin::computeABADerivatives(model, data, c0.q, c0.v, c0.a);
      std::vector<double> chk = row_major(data.ddq_dq), dv = row_major(data.ddq_dv);
      chk.insert(chk.end(), dv.begin(), dv.end());
      double ns = time_it([&](size_t i) {
        pin::computeABADerivatives(model, data, cs[i % K].q, cs[i % K].v, cs[i % K].a);
      });
      emit("aba_derivatives", ns, chk, "computeABADerivatives");
    }
    // Joint-torque regressor (columns in joint order, as denavit's).
    {
      pin::computeJointTorqueRegressor(model, data, c0.q, c0.v, c0.a);
      std::vector<double> chk = row_major(data.jointTorqueRegressor);
      double ns = time_it([&](size_t i) {
        pin::computeJointTorqueRegressor(model, data, cs[i % K].q, cs[i % K].v, cs[i % K].a);
      });
      emit("regressor", ns, chk, "computeJointTorqueRegressor");
    }

    std::cout << (r > 2 ? ", " : "") << "\"" << robot << "\": {\"dof\": " << n
              << ", \"nframes\": " << model.frames.size() - 1 << ", \"ops\": {";
    for (size_t k = 0; k < ops.size(); ++k) std::cout << (k ? ", " : "") << ops[k];
    std::cout << "}}";
  }
  std::cout << "}" << std::endl;
  return 0;
}
