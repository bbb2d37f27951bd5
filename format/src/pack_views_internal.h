// Pieces shared by the section views (pack_view_*.cpp); not part of the public API.
#pragma once

#include <string>

#include "limner/pack_views.h"

namespace limner::detail {

// "OBJS section (data at byte 4096)": how a view's errors name their section.
std::string view_name(const pack::SectionEntry& e);
// A `code` error "<view_name>: <what>".
Error view_error(const pack::SectionEntry& e, const std::string& what, Errc code = Errc::corrupt);
// The section `kind` (id 0) or not_found naming it; `entry` is set when found.
Result<SectionData> read_view_section(const PackReader& reader, uint32_t kind, ViewOptions options,
                                      const pack::SectionEntry*& entry);
// "(x, y, z)"
std::string coords(size_t x, size_t y, size_t z);

}  // namespace limner::detail
