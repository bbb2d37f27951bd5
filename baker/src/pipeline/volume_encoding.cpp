// The SVOL encoding of a scan (SPEC.md "SVOL"), shared by the bake and `limner-bake upgrade`.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "pipeline_internal.h"

namespace limner::detail {
namespace {

template <class T>
void store_integers(std::span<const float> values, int32_t offset, std::vector<std::byte>& bytes) {
  const size_t n = values.size();
  bytes.resize(n * sizeof(T));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, size_t(1) << 16), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const T v = T(std::lround(double(values[i]) - offset));
      std::memcpy(bytes.data() + sizeof(T) * i, &v, sizeof(T));
    }
  });
}

// The range of the values and whether all are integers, in blocks on every core.
struct Scan {
  float lo = std::numeric_limits<float>::infinity(), hi = -std::numeric_limits<float>::infinity();
  bool integral = true;
};
Scan scan_values(std::span<const float> values) {
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, values.size(), size_t(1) << 16), Scan{},
      [&](const tbb::blocked_range<size_t>& r, Scan s) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
          const float v = values[i];
          s.lo = std::min(s.lo, v), s.hi = std::max(s.hi, v);
          s.integral = s.integral && v == std::nearbyint(v);
        }
        return s;
      },
      [](Scan a, const Scan& b) {
        a.lo = std::min(a.lo, b.lo), a.hi = std::max(a.hi, b.hi), a.integral = a.integral && b.integral;
        return a;
      });
}

}  // namespace

EncodedVolume encode_volume(std::span<const float> values) {
  EncodedVolume e;
  const Scan scanned = scan_values(values);
  float lo = scanned.lo, hi = scanned.hi;
  bool integral = scanned.integral;
  if (values.empty()) lo = hi = 0;
  e.min = lo, e.max = hi;
  // Integers within +-2^31 whose span fits the type; the offset is 0 where the values fit as they are.
  integral = integral && lo >= -2147483648.0f && hi <= 2147483520.0f;
  auto offset_for = [&](double top) { return lo >= 0 && hi <= top ? 0 : int32_t(lo); };
  if (integral && double(hi) - lo <= 255) {
    e.element_type = pack::kElemU8, e.offset = offset_for(255);
    store_integers<uint8_t>(values, e.offset, e.bytes);
  } else if (integral && double(hi) - lo <= 65535) {
    e.element_type = pack::kElemU16, e.offset = offset_for(65535);
    store_integers<uint16_t>(values, e.offset, e.bytes);
  } else {
    e.element_type = pack::kElemF32;
    e.bytes.resize(values.size() * 4);
    std::memcpy(e.bytes.data(), values.data(), values.size() * 4);
  }
  return e;
}

}  // namespace limner::detail
