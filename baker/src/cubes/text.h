// Message building without `const char* + std::string` chains (GCC 12 -O3 reports false
// -Wrestrict errors on those).
#pragma once

#include <string>
#include <string_view>
#include <type_traits>

namespace limner::text {

inline void append(std::string& s, std::string_view v) { s.append(v.data(), v.size()); }
inline void append(std::string& s, const char* v) { s.append(v); }
inline void append(std::string& s, const std::string& v) { s.append(v); }
template <class T>
requires std::is_arithmetic_v<T>
inline void append(std::string& s, T v) { s.append(std::to_string(v)); }

template <class... A>
std::string cat(const A&... parts) {
  std::string s;
  (append(s, parts), ...);
  return s;
}

}  // namespace limner::text
