// Shared pieces of the section views.
#include "pack_views_internal.h"

namespace limner::detail {

std::string view_name(const pack::SectionEntry& e) {
  return fourcc_string(e.kind) + " section (data at byte " + std::to_string(e.offset) + ")";
}

Error view_error(const pack::SectionEntry& e, const std::string& what, Errc code) {
  return make_error(code, view_name(e) + ": " + what);
}

Result<SectionData> read_view_section(const PackReader& reader, uint32_t kind, ViewOptions options,
                                      const pack::SectionEntry*& entry) {
  entry = reader.find(kind);
  if (!entry) return make_error(Errc::not_found, "pack has no " + fourcc_string(kind) + " section");
  auto data = reader.read(*entry, options.verify_checksum);
  if (!data) return std::move(data).error();
  if (data->size() != entry->raw_size)
    return view_error(
        *entry, "decoded " + std::to_string(data->size()) + " bytes, raw_size is " + std::to_string(entry->raw_size));
  return data;
}

std::string coords(size_t x, size_t y, size_t z) {
  std::string s = "(";  // appended piece by piece: GCC 12 warns (-Wrestrict) on "(" + std::string
  s.append(std::to_string(x)).append(", ").append(std::to_string(y)).append(", ").append(std::to_string(z)).append(")");
  return s;
}

}  // namespace limner::detail
