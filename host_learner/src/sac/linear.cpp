#include "mtrf/sac/linear.hpp"

namespace mtrf::sac {

Linear::Linear(int in_dim, int out_dim, float* params, float* grads)
    : W_(params, out_dim, in_dim),
      b_(params + static_cast<std::ptrdiff_t>(in_dim) * out_dim, out_dim),
      dW_(grads, out_dim, in_dim),
      db_(grads + static_cast<std::ptrdiff_t>(in_dim) * out_dim, out_dim) {}

void Linear::forward(const Matrix& x, Matrix& y) const {
  // Bias first, then accumulate the product: `y = W x` would make Eigen zero y before the GEMM
  // and need a second pass for the bias.
  y.resize(W_.rows(), x.cols());
  y.colwise() = b_;
  y.noalias() += W_ * x;
}

void Linear::accumulate_param_grads(const Matrix& x, const Matrix& dy) {
  dW_.noalias() += dy * x.transpose();
  db_.noalias() += dy.rowwise().sum();
}

void Linear::input_grad(const Matrix& dy, Matrix& dx, int row_begin) const {
  const auto rows = W_.cols() - row_begin;
  dx.resize(rows, dy.cols());
  dx.noalias() = W_.rightCols(rows).transpose() * dy;
}

}  // namespace mtrf::sac
