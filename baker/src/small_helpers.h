// Small helpers shared by the baker's translation units (and limner-bake's commands), kept in
// one place so that timings and hashes read the same everywhere.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace limner {

using SteadyClock = std::chrono::steady_clock;

// Seconds elapsed since `t` on the steady clock.
inline double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

// 16 lower-case hex digits, as packs and reports print hashes.
inline std::string hex64(uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[size_t(i)] = kDigits[v & 15];
  return s;
}

}  // namespace limner
