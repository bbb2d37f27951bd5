// BNDY, the object boundary field (SPEC.md): the entry's shape, checked at open. Its payload and
// its agreement with SVOL and OBJS are the view's (pack_view_opacity.cpp).
#include <cmath>

#include "pack_internal.h"

namespace limner::detail {

std::optional<std::string> check_boundary_shape(const pack::SectionEntry& e) {
  if (e.element_type != pack::kElemU8 || e.channels != 2 || e.rank != 3)
    return std::string("BNDY must be u8 with 2 channels (object, margin), rank 3 (dims = volume dims)");
  const float top = e.value_range[1];
  if (e.value_range[0] != 0 || !(top >= 0 && top <= 255 && top == std::floor(top)))
    return "BNDY value_range must be (0, the largest object value 0..255), is (" + std::to_string(e.value_range[0]) +
           ", " + std::to_string(top) + ")";
  return std::nullopt;
}

}  // namespace limner::detail
