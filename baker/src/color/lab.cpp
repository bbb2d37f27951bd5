// Reinhard et al. 2001, "Color Transfer between Images": RGB -> LMS (their matrix), log10,
// then the decorrelating l-alpha-beta rotation of Ruderman et al. Not CIELab.
#include <cmath>

#include "limner/color_transfer.h"

namespace limner {
namespace {

constexpr float kRgbToLms[3][3] = {
    {0.3811f, 0.5783f, 0.0402f}, {0.1967f, 0.7244f, 0.0782f}, {0.0241f, 0.1288f, 0.8444f}};
// The inverse of kRgbToLms, computed (double cofactors). Reinhard et al. print
// [4.4679 -3.5873 0.1193; -1.2186 2.3809 -0.1624; 0.0497 -0.2439 1.2045], which is not quite the
// inverse of their forward matrix (bottom row off by up to 0.018): it round-trips RGB only to about
// 0.007, the computed inverse [4.4687 -3.5887 0.1196; -1.2197 2.3831 -0.1626; 0.0585 -0.2611 1.2057]
// to float precision.
struct Matrix3 {
  float m[3][3];
};
Matrix3 invert(const float a[3][3]) {
  double c[3][3];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      c[k][r] = double(a[r1][k1]) * a[r2][k2] - double(a[r1][k2]) * a[r2][k1];  // adjugate (transposed)
    }
  const double det = a[0][0] * c[0][0] + a[0][1] * c[1][0] + a[0][2] * c[2][0];
  Matrix3 inv;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) inv.m[r][k] = static_cast<float>(c[r][k] / det);
  return inv;
}
const Matrix3 kLmsToRgbMatrix = invert(kRgbToLms);
const auto& kLmsToRgb = kLmsToRgbMatrix.m;
constexpr float kLog10Of2 = 0.30102999566398120f, kLog2Of10 = 3.32192809488736235f;
const float kInvSqrt3 = 1.0f / std::sqrt(3.0f), kInvSqrt6 = 1.0f / std::sqrt(6.0f), kInvSqrt2 = 1.0f / std::sqrt(2.0f);

}  // namespace

Lab rgb_to_lab(const std::array<float, 3>& rgb) {
  float log_lms[3];
  for (int r = 0; r < 3; ++r) {
    const float lms = kRgbToLms[r][0] * rgb[0] + kRgbToLms[r][1] * rgb[1] + kRgbToLms[r][2] * rgb[2];
    // Clamp at zero so slightly negative inputs cannot reach log10 of a negative number.
    log_lms[r] = std::log2(std::fmax(lms, 0.0f) + kLmsEpsilon) * kLog10Of2;  // log2f: libm's fast path
  }
  const float L = log_lms[0], M = log_lms[1], S = log_lms[2];
  return {kInvSqrt3 * (L + M + S), kInvSqrt6 * (L + M - 2.0f * S), kInvSqrt2 * (L - M)};
}

std::array<std::array<float, 3>, 3> lms_to_rgb_matrix() {
  std::array<std::array<float, 3>, 3> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[r][c] = kLmsToRgb[r][c];
  return out;
}

std::array<float, 3> lab_to_rgb(const Lab& lab) {
  // Inverse rotation: [1 1 1; 1 1 -1; 1 -2 0] * diag(sqrt3/3, sqrt6/6, sqrt2/2).
  const float a = lab[0] * kInvSqrt3, b = lab[1] * kInvSqrt6, c = lab[2] * kInvSqrt2;
  const float log_lms[3] = {a + b + c, a + b - c, a - 2.0f * b};
  float lms[3];
  for (int r = 0; r < 3; ++r) lms[r] = std::exp2(log_lms[r] * kLog2Of10) - kLmsEpsilon;  // 10^x via exp2f
  std::array<float, 3> rgb;
  for (int r = 0; r < 3; ++r) rgb[r] = kLmsToRgb[r][0] * lms[0] + kLmsToRgb[r][1] * lms[1] + kLmsToRgb[r][2] * lms[2];
  return rgb;
}

}  // namespace limner
