// Reinhard et al. 2001, "Color Transfer between Images": RGB -> LMS (their matrix), log10,
// then the decorrelating l-alpha-beta rotation of Ruderman et al. Not CIELab.
#include <cmath>

#include "limner/color_transfer.h"

namespace limner {
namespace {

constexpr float kRgbToLms[3][3] = {{0.3811f, 0.5783f, 0.0402f}, {0.1967f, 0.7244f, 0.0782f}, {0.0241f, 0.1288f, 0.8444f}};
// The inverse as published (4 digits); round trips agree to about 1e-4.
constexpr float kLmsToRgb[3][3] = {{4.4679f, -3.5873f, 0.1193f}, {-1.2186f, 2.3809f, -0.1624f}, {0.0497f, -0.2439f, 1.2045f}};
const float kInvSqrt3 = 1.0f / std::sqrt(3.0f), kInvSqrt6 = 1.0f / std::sqrt(6.0f), kInvSqrt2 = 1.0f / std::sqrt(2.0f);

}  // namespace

Lab rgb_to_lab(const std::array<float, 3>& rgb) {
  float log_lms[3];
  for (int r = 0; r < 3; ++r) {
    const float lms = kRgbToLms[r][0] * rgb[0] + kRgbToLms[r][1] * rgb[1] + kRgbToLms[r][2] * rgb[2];
    // Clamp at zero so slightly negative inputs cannot reach log10 of a negative number.
    log_lms[r] = std::log10(std::fmax(lms, 0.0f) + kLmsEpsilon);
  }
  const float L = log_lms[0], M = log_lms[1], S = log_lms[2];
  return {kInvSqrt3 * (L + M + S), kInvSqrt6 * (L + M - 2.0f * S), kInvSqrt2 * (L - M)};
}

std::array<float, 3> lab_to_rgb(const Lab& lab) {
  // Inverse rotation: [1 1 1; 1 1 -1; 1 -2 0] * diag(sqrt3/3, sqrt6/6, sqrt2/2).
  const float a = lab[0] * kInvSqrt3, b = lab[1] * kInvSqrt6, c = lab[2] * kInvSqrt2;
  const float log_lms[3] = {a + b + c, a + b - c, a - 2.0f * b};
  float lms[3];
  for (int r = 0; r < 3; ++r) lms[r] = std::pow(10.0f, log_lms[r]) - kLmsEpsilon;
  std::array<float, 3> rgb;
  for (int r = 0; r < 3; ++r) rgb[r] = kLmsToRgb[r][0] * lms[0] + kLmsToRgb[r][1] * lms[1] + kLmsToRgb[r][2] * lms[2];
  return rgb;
}

}  // namespace limner
