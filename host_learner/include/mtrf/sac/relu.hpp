#pragma once
// Rectified linear unit on batches: y = max(z, 0); dL/dz = dL/dy where z > 0, else 0 (the
// subgradient at exactly 0 is taken as 0, as in TensorFlow and PyTorch).
#include "mtrf/sac/tensor.hpp"

namespace mtrf::sac {

inline void relu_forward(const Matrix& z, Matrix& y) {
  y.resize(z.rows(), z.cols());
  y = z.cwiseMax(0.0f);
}

// In place: dy becomes dL/dz, given the layer's pre-activation z.
inline void relu_backward_inplace(const Matrix& z, Matrix& dy) {
  dy = (z.array() > 0.0f).select(dy, 0.0f);
}

}  // namespace mtrf::sac
