#pragma once
// Dense layer y = W x + b on batches (one column per sample, see tensor.hpp).
//
// The layer owns no storage: W, b and their gradients are views into flat parameter and gradient
// vectors owned by the network (mlp.hpp), so Adam and Polyak averaging run on one contiguous
// vector.
#include "mtrf/sac/tensor.hpp"

namespace mtrf::sac {

class Linear {
 public:
  // `params` and `grads` point at in*out + out floats each: W (out x in, column-major), then b.
  Linear(int in_dim, int out_dim, float* params, float* grads);

  int in_dim() const { return static_cast<int>(W_.cols()); }
  int out_dim() const { return static_cast<int>(W_.rows()); }
  static int param_count(int in_dim, int out_dim) { return in_dim * out_dim + out_dim; }

  // y = W x + b for x: in x batch; y is resized to out x batch (no allocation if already that
  // size).
  void forward(const Matrix& x, Matrix& y) const;

  // Given dL/dy and the forward input x: dL/dW += dy x^T, dL/db += sum over the batch of dy.
  void accumulate_param_grads(const Matrix& x, const Matrix& dy);
  // dL/dx = W^T dy, only for input rows [row_begin, in_dim) (the critic needs only the action
  // rows).
  void input_grad(const Matrix& dy, Matrix& dx, int row_begin = 0) const;

  MatrixMap& W() { return W_; }
  VectorMap& b() { return b_; }
  const MatrixMap& W() const { return W_; }
  const VectorMap& b() const { return b_; }
  const MatrixMap& dW() const { return dW_; }
  const VectorMap& db() const { return db_; }

 private:
  MatrixMap W_;
  VectorMap b_;
  MatrixMap dW_;
  VectorMap db_;
};

}  // namespace mtrf::sac
