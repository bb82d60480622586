#pragma once
// Shared array conventions of the SAC engine.
//
// Batches are column-major Eigen float32 matrices with ONE COLUMN PER SAMPLE: an observation batch
// is obs_dim x batch, so a dense layer is a single GEMM `W * X` and a batch-1 forward is a
// matrix-vector product on the same weights.
#include <Eigen/Core>

namespace mtrf::sac {

using Matrix = Eigen::MatrixXf;
using Vector = Eigen::VectorXf;
using RowVector = Eigen::RowVectorXf;
using MatrixMap = Eigen::Map<Eigen::MatrixXf>;
using VectorMap = Eigen::Map<Eigen::VectorXf>;

}  // namespace mtrf::sac
