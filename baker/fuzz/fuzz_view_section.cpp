// libFuzzer target: the VIEW section's schema (format/view/, SPEC.md "VIEW") on any bytes. A
// parse returns views or an error value; a set that parses writes JSON that parses again to the
// same JSON (the writer and the parser agree on every value the parser accepts).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "limner/view_section.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto set = limner::views::parse_views(text);
  if (!set.ok()) return 0;
  const std::string written = limner::views::to_json(*set);
  auto again = limner::views::parse_views(written);
  if (!again.ok() || limner::views::to_json(*again) != written) __builtin_trap();
  return 0;
}
