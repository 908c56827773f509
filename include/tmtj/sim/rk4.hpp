#pragma once
/// \file rk4.hpp
/// The classical 4th-order Runge-Kutta step, allocation-free once its workspace is sized:
///
///     k1 = f(t, y),  k2 = f(t + h/2, y + h/2 k1),  k3 = f(t + h/2, y + h/2 k2),
///     k4 = f(t + h, y + h k3),   y <- y + h/6 (k1 + 2 k2 + 2 k3 + k4)

#include <Eigen/Core>

namespace tmtj {

/// Stage vectors of one RK4 step for a state of type `Vec` (a column vector, fixed-size or
/// `Eigen::VectorXd`), sized once for dimension d.
template <typename Vec>
struct BasicRk4Workspace {
  Vec k1, k2, k3, k4, y_stage;
  explicit BasicRk4Workspace(Eigen::Index d = Vec::SizeAtCompileTime == Eigen::Dynamic ? 0 : Vec::SizeAtCompileTime)
      : k1(Vec::Zero(d)), k2(Vec::Zero(d)), k3(Vec::Zero(d)), k4(Vec::Zero(d)), y_stage(Vec::Zero(d)) {}
};

/// The run-time-sized workspace.
using Rk4Workspace = BasicRk4Workspace<Eigen::VectorXd>;

/// Advances y by one step h. `f(t, y, dydt)` writes the derivative into dydt (already sized)
/// and must not allocate. With a fixed-size `Vec` the stages live inline (no heap at all).
template <typename Derivative, typename Vec>
void rk4_step(Derivative&& f, double t, double h, Vec& y, BasicRk4Workspace<Vec>& ws) {
  f(t, y, ws.k1);
  ws.y_stage = y + (0.5 * h) * ws.k1;
  f(t + 0.5 * h, ws.y_stage, ws.k2);
  ws.y_stage = y + (0.5 * h) * ws.k2;
  f(t + 0.5 * h, ws.y_stage, ws.k3);
  ws.y_stage = y + h * ws.k3;
  f(t + h, ws.y_stage, ws.k4);
  y += (h / 6.0) * (ws.k1 + 2.0 * ws.k2 + 2.0 * ws.k3 + ws.k4);
}

}  // namespace tmtj
