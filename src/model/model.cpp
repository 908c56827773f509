#include "tmtj/model/model.hpp"

#include <Eigen/Cholesky>
#include <limits>

namespace tmtj {

ModelData Model::make_data() const {
  const Eigen::Index n = dof();
  const Eigen::Index m = task_dim();
  ModelData d;
  d.x = Eigen::VectorXd::Zero(m);
  d.J = Eigen::MatrixXd::Zero(m, n);
  d.jdot_qdot = Eigen::VectorXd::Zero(m);
  d.H = Eigen::MatrixXd::Zero(n, n);
  d.C = Eigen::VectorXd::Zero(n);
  d.anchor_q = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  d.anchor_sin = Eigen::VectorXd::Zero(n);
  d.anchor_cos = Eigen::VectorXd::Ones(n);
  return d;
}

void Model::anchor_trig(const ConstVec& /*q*/, ModelData& /*data*/) const noexcept {}

namespace {

/// x <- H^-1 x for a symmetric positive definite K x K H, by a fixed-size Cholesky on the
/// stack: for 2 and 3 joints several times faster than the run-time-sized factorisation,
/// with the same algorithm (unblocked LL^T).
template <int K>
void solve_spd_fixed(const Eigen::MatrixXd& h, Eigen::Ref<Eigen::VectorXd> x) noexcept {
  using Mat = Eigen::Matrix<double, K, K>;
  using Vec = Eigen::Matrix<double, K, 1>;
  const Eigen::LLT<Mat> llt(h.template topLeftCorner<K, K>());
  Vec v = x;
  llt.solveInPlace(v);
  x = v;
}

}  // namespace

void Model::all_terms(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  kinematics(q, data);
  jdot_qdot(q, qdot, data);
  dynamics(q, qdot, data);
}

void Model::forward_dynamics(const ConstVec& q, const ConstVec& qdot, const ConstVec& tau,
                             ModelData& data, Eigen::Ref<Eigen::VectorXd> qddot) const noexcept {
  dynamics(q, qdot, data);
  qddot = tau - data.C;
  switch (q.size()) {
    case 1: qddot(0) /= data.H(0, 0); break;
    case 2: solve_spd_fixed<2>(data.H, qddot); break;
    case 3: solve_spd_fixed<3>(data.H, qddot); break;
    default: {
      // In place: the factor overwrites data.H, nothing is allocated.
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(data.H);
      llt.solveInPlace(qddot);
    }
  }
}

double Model::kinetic_energy(const ConstVec& q, const ConstVec& qdot,
                             ModelData& data) const noexcept {
  dynamics(q, qdot, data);
  // 0.5 qdot^T H qdot, written out so no temporary vector is allocated.
  double t = 0.0;
  for (Eigen::Index i = 0; i < qdot.size(); ++i) t += qdot(i) * data.H.row(i).dot(qdot);
  return 0.5 * t;
}

}  // namespace tmtj
