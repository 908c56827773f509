/// \file plant.cpp
/// `ClosedFormRk4Plant`: RK4 of H qddot + C = Q_a with a model's closed-form terms.

#include "tmtj/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "tmtj/model/angle_increment.hpp"
#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/planar_arm.hpp"

namespace tmtj {

namespace {

/// Whether data holds an anchor and every anchored angle, from q to its Euler prediction
/// q + h qdot at the step's end, stays within the series' range of it: then the step's
/// stages take their sines and cosines from it without a new libm call. (A stage that still
/// falls outside, its own qdot being larger, takes libm's: sincos_near's own check.) At the
/// chapter's speeds (up to a few rad/s, h = 0.01 s) an anchor serves several steps.
template <typename Q, typename Qd>
bool anchor_holds(const ModelData& data, const Q& q, const Qd& qdot, double h) noexcept {
  bool any = false;
  const Eigen::Index n = std::min<Eigen::Index>(q.size(), data.anchor_q.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double qa = data.anchor_q(i);
    if (std::isnan(qa)) continue;
    if (!(std::abs(q(i) - qa) <= kMaxAngleIncrement && std::abs(q(i) + h * qdot(i) - qa) <= kMaxAngleIncrement))
      return false;
    any = true;
  }
  return any;
}

}  // namespace

ClosedFormRk4Plant::ClosedFormRk4Plant(const Model& model)
    : model_(model),
      planar_(dynamic_cast<const PlanarArm*>(&model)),
      mobile_(dynamic_cast<const MobileArm*>(&model)),
      n_(model.dof()),
      data_(model.make_data()),
      rk4_(2 * model.dof() + 1),
      y_(Eigen::VectorXd::Zero(2 * model.dof() + 1)),
      q_applied_(Eigen::VectorXd::Zero(model.dof())) {}

template <int N, typename M, typename Vec, typename JointVec>
void ClosedFormRk4Plant::derivative(const M& model, const Vec& y, const JointVec& qa, Vec& dydt) noexcept {
  const Eigen::Index n = N == Eigen::Dynamic ? n_ : N;  // a constant at fixed size
  const auto qdot = y.template segment<N>(n, n);
  if constexpr (std::is_same_v<M, Model>) {
    model.forward_dynamics(y.template head<N>(n), qdot, qa, data_, dydt.template segment<N>(n, n));
  } else {
    // The concrete model at fixed size: a direct call on the stage's own vectors.
    dydt.template segment<N>(N) = model.forward_dynamics_fixed(y.template head<N>(), qdot, qa, data_);
  }
  dydt.template head<N>(n) = qdot;
  dydt(2 * n) = (qa.array() * qdot.array()).abs().sum();  // power into the joints
}

template <int D, typename M>
bool ClosedFormRk4Plant::advance_sized(const M& model, Eigen::Ref<Eigen::VectorXd> y,
                                       const Eigen::Ref<const Eigen::VectorXd>& q_applied,
                                       double t, double h, int substeps) noexcept {
  using Vec = Eigen::Matrix<double, D, 1>;
  if constexpr (D == Eigen::Dynamic) {
    auto f = [this, &model](double, const Vec& s, Vec& dsdt) noexcept {
      derivative<Eigen::Dynamic>(model, s, q_applied_, dsdt);
    };
    q_applied_ = q_applied;
    y_ = y;
    for (int j = 0; j < substeps; ++j) {
      if (!anchor_holds(data_, y_.head(n_), y_.segment(n_, n_), h)) model.anchor_trig(y_.head(n_), data_);
      rk4_step(f, t + j * h, h, y_, rk4_);
    }
    y = y_;
    return y_.allFinite();
  } else {
    // The n = (D - 1) / 2 joint segments and Q_a at compile-time sizes, so a stage runs no
    // loop of run-time length.
    constexpr int N = (D - 1) / 2;
    const Eigen::Matrix<double, N, 1> qa = Eigen::Map<const Eigen::Matrix<double, N, 1>>(q_applied.data());
    auto f = [this, &model, &qa](double, const Vec& s, Vec& dsdt) noexcept {
      derivative<N>(model, s, qa, dsdt);
    };
    // y through a fixed-size view: a run-time-sized copy would move the state in 4-wide
    // packets while the stages write it 2 wide, and a wide load of narrow stores cannot be
    // forwarded from the store buffer (a stall at the start and the end of every period).
    Eigen::Map<Vec> y_fixed(y.data());
    Vec state = y_fixed;
    BasicRk4Workspace<Vec> ws;
    for (int j = 0; j < substeps; ++j) {
      // The four stages sit within about h qdot of the step's start: their sines and
      // cosines come from the anchor kept from earlier steps while the step stays within
      // its range, else from one set here (Model::anchor_trig, one libm call per angle).
      if (!anchor_holds(data_, state.template head<N>(), state.template segment<N>(N), h))
        model.anchor_trig(state.template head<N>(), data_);
      rk4_step(f, t + j * h, h, state, ws);
    }
    y_fixed = state;
    return state.allFinite();
  }
}

bool ClosedFormRk4Plant::advance(Eigen::Ref<Eigen::VectorXd> y,
                                 const Eigen::Ref<const Eigen::VectorXd>& q_applied, double t,
                                 double dt, int substeps) noexcept {
  if (y.size() != 2 * n_ + 1 || q_applied.size() != n_ || !(dt > 0.0) ||
      !(dt < std::numeric_limits<double>::infinity()) || substeps < 1) {
    y.setConstant(std::numeric_limits<double>::quiet_NaN());
    return false;
  }
  const double h = dt / substeps;
  switch (n_) {
    case 2:
      return planar_ ? advance_sized<5>(*planar_, y, q_applied, t, h, substeps)
                     : advance_sized<5>(model_, y, q_applied, t, h, substeps);
    case 3:
      return mobile_ ? advance_sized<7>(*mobile_, y, q_applied, t, h, substeps)
                     : advance_sized<7>(model_, y, q_applied, t, h, substeps);
    default: return advance_sized<Eigen::Dynamic>(model_, y, q_applied, t, h, substeps);
  }
}

}  // namespace tmtj
