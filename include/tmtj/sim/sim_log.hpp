#pragma once
/// \file sim_log.hpp
/// The time series a closed-loop run records, one column per sample t_k = k dt.
///
/// Columns are samples so that each sample is written contiguously. Every matrix is sized
/// for the whole run before it starts; a run that ends early (divergence) keeps the first
/// `samples` columns valid.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tmtj {

struct SimLog {
  Eigen::Index samples = 0;     ///< number of valid columns
  Eigen::VectorXd t;            ///< (K) s
  Eigen::MatrixXd q;            ///< (n x K) true joint positions
  Eigen::MatrixXd qdot;         ///< (n x K) true joint rates
  Eigen::MatrixXd qdot_meas;    ///< (n x K) rates the controller saw (noise included)
  Eigen::MatrixXd x;            ///< (m x K) true task coordinates x(q)
  Eigen::MatrixXd x_des;        ///< (m x K) desired task coordinates
  Eigen::MatrixXd e;            ///< (m x K) true error x_des - x
  Eigen::MatrixXd Q_cmd;        ///< (n x K) commanded torque (the law's Q)
  Eigen::MatrixXd Q_applied;    ///< (n x K) applied torque Q_a (disturbance, saturation)
  Eigen::MatrixXd F;            ///< (m x K) the law's task-space command
  Eigen::MatrixXd Kt;           ///< (m x K) switching gain actually used
  Eigen::VectorXd energy;       ///< (K) J, integral of sum |Q_a,i qdot_i| dt up to t_k
  std::vector<std::uint8_t> status;  ///< (K) the law's Status at each sample

  /// Sizes every field for K samples of an n-joint, m-axis run and zeroes it (samples = 0).
  /// A field that already holds as many entries keeps its memory (Eigen re-allocates only
  /// when the number of entries changes; the status vector keeps its capacity).
  void allocate(Eigen::Index n, Eigen::Index m, Eigen::Index K);
};

}  // namespace tmtj
