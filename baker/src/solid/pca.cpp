// PCA of neighbourhood vectors through Eigen's symmetric eigensolver (the only file that includes Eigen).
#include <Eigen/Dense>

#include <algorithm>

#include "solid_internal.h"

namespace limner::solid {

// Every output's sum runs over the inputs in order, as a dot product per output would; the
// outputs advance together, which vectorises across them.
void Projection::project(const float* in, float* out) const {
  constexpr int kMaxOutputs = 64;
  float s[kMaxOutputs] = {};
  for (int i = 0; i < input_dims; ++i) {
    const float d = in[i] - mean[size_t(i)];
    const float* row = axes.data() + size_t(i) * size_t(output_dims);
    for (int o = 0; o < output_dims; ++o) s[o] += d * row[o];
  }
  std::copy_n(s, output_dims, out);
}

Projection fit_projection(std::span<const float> rows, int input_dims, int output_dims, size_t max_rows) {
  const size_t count = rows.size() / size_t(input_dims);
  const size_t stride = std::max<size_t>(1, count / std::max<size_t>(1, max_rows));
  Projection p;
  p.input_dims = input_dims, p.output_dims = std::min(output_dims, input_dims);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(input_dims);
  size_t used = 0;
  for (size_t r = 0; r < count; r += stride, ++used)
    mean += Eigen::Map<const Eigen::VectorXf>(rows.data() + r * size_t(input_dims), input_dims).cast<double>();
  mean /= double(std::max<size_t>(1, used));
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(input_dims, input_dims);
  for (size_t r = 0; r < count; r += stride) {
    const Eigen::VectorXd d =
        Eigen::Map<const Eigen::VectorXf>(rows.data() + r * size_t(input_dims), input_dims).cast<double>() - mean;
    cov.selfadjointView<Eigen::Lower>().rankUpdate(d);
  }
  cov = cov.selfadjointView<Eigen::Lower>();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);  // eigenvalues ascending
  const double total = std::max(1e-30, eig.eigenvalues().sum());
  p.mean.resize(size_t(input_dims));
  for (int i = 0; i < input_dims; ++i) p.mean[size_t(i)] = float(mean[i]);
  p.axes.resize(size_t(p.output_dims) * size_t(input_dims));
  double kept = 0;
  for (int o = 0; o < p.output_dims; ++o) {
    const int column = input_dims - 1 - o;
    kept += std::max(0.0, eig.eigenvalues()[column]);
    for (int i = 0; i < input_dims; ++i)
      p.axes[size_t(i) * size_t(p.output_dims) + size_t(o)] = float(eig.eigenvectors()(i, column));
  }
  p.kept_variance = kept / total;
  return p;
}

}  // namespace limner::solid
