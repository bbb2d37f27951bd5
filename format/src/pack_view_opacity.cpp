// OTFN and BNDY views (SPEC.md "OTFN", "BNDY").
#include <algorithm>
#include <cmath>

#include "pack_internal.h"
#include "pack_views_internal.h"

namespace limner {

using detail::view_error;

Result<OpacityView> read_opacity(const PackReader& reader, const ObjectTable* objects, ViewOptions options) {
  const pack::SectionEntry* e = reader.find(pack::kKindOpacity);
  if (!e) return make_error(Errc::not_found, "pack has no OTFN section");
  if (e->element_type != pack::kElemF32 || e->channels != 1 || (e->rank != 2 && e->rank != 3))
    return view_error(*e, "must be f32, 1 channel, rank 2 (entries, tables) or 3 (entries, gradient bins, tables)");
  OpacityView v;
  v.entries = e->dims[0];
  v.gradient_bins = e->rank == 3 ? e->dims[1] : 1;
  v.tables = e->dims[e->rank - 1];
  if (v.entries < pack::kMinOpacityEntries || v.entries > pack::kMaxOpacityEntries)
    return view_error(*e, "dims[0] (entries, entry byte 48) is " + std::to_string(v.entries) + ", not " +
                              std::to_string(pack::kMinOpacityEntries) + ".." +
                              std::to_string(pack::kMaxOpacityEntries));
  if (v.gradient_bins < 1 || v.gradient_bins > pack::kMaxGradientBins)
    return view_error(*e, "dims[1] (gradient bins, entry byte 52) is " + std::to_string(v.gradient_bins) + ", not 1.." +
                              std::to_string(pack::kMaxGradientBins));
  if (v.tables < 1 || v.tables > pack::kMaxOpacityTables)
    return view_error(*e, "dims[" + std::to_string(e->rank - 1) + "] (tables) is " + std::to_string(v.tables) +
                              ", not 1.." + std::to_string(pack::kMaxOpacityTables));
  if (e->raw_size != uint64_t(v.entries) * v.gradient_bins * v.tables * 4)
    return view_error(*e, "raw_size " + std::to_string(e->raw_size) + " is not entries x bins x tables x 4");
  if (objects)
    for (uint32_t i = 0; i < objects->count(); ++i)
      if (const pack::ObjectParams o = (*objects)[i]; o.opacity_tf >= v.tables)
        return view_error(*e, "OBJS object " + std::to_string(i) + " \"" + o.name + "\": opacity_tf " +
                                  std::to_string(o.opacity_tf) + " but OTFN holds " + std::to_string(v.tables) +
                                  " tables");
  auto data = detail::read_view_section(reader, pack::kKindOpacity, options, e);
  if (!data) return std::move(data).error();
  v.data = std::move(*data);
  v.entry = *e;
  const auto values = v.values();
  for (size_t i = 0; i < values.size(); ++i)
    if (!(values[i] >= 0.0f && values[i] <= 1.0f))
      return view_error(*e, "opacity entry " + std::to_string(i) + " (payload byte " + std::to_string(4 * i) + ") is " +
                                std::to_string(values[i]) + ", not in [0, 1]");
  return v;
}

Result<BoundaryView> read_boundary(const PackReader& reader, const VolumeView& volume, const ObjectTable& objects,
                                   ViewOptions options) {
  const pack::SectionEntry* e = reader.find(pack::kKindBoundary);
  if (!e) return make_error(Errc::not_found, "pack has no BNDY section");
  if (auto why = detail::check_boundary_shape(*e)) return view_error(*e, *why);
  for (int i = 0; i < 3; ++i)
    if (e->dims[i] != volume.dims[size_t(i)])
      return view_error(*e, "BNDY dims " + detail::coords(e->dims[0], e->dims[1], e->dims[2]) +
                                " differ from SVOL dims " +
                                detail::coords(volume.dims[0], volume.dims[1], volume.dims[2]));
  BoundaryView b;
  b.dims = volume.dims;
  b.max_object = uint32_t(e->value_range[1]);
  if (b.max_object > objects.count())
    return view_error(*e, "BNDY names object " + std::to_string(b.max_object) + " but OBJS holds " +
                              std::to_string(objects.count()) + " objects (value_range max, entry byte 84)");
  b.entry = *e;
  if (!options.decode) return b;
  auto data = detail::read_view_section(reader, pack::kKindBoundary, options, e);
  if (!data) return std::move(data).error();
  b.data = std::move(*data);
  if (Status s = check_boundary_texels(b, b.texels(), 0); !s) return std::move(s).error();
  return b;
}

Status check_boundary_texels(const BoundaryView& b, std::span<const pack::BoundaryTexel> texels, uint64_t first) {
  for (size_t n = 0; n < texels.size(); ++n) {
    const pack::BoundaryTexel t = texels[n];
    const uint64_t i = first + n;
    const auto at = [&] { return "voxel " + std::to_string(i) + " (payload byte " + std::to_string(2 * i) + ")"; };
    if (t.object > b.max_object)
      return view_error(b.entry, at() + ": object " + std::to_string(t.object) + " exceeds value_range max " +
                                     std::to_string(b.max_object));
    if ((t.margin_mixed & pack::kBoundaryMarginMask) == 0)
      return view_error(b.entry, at() + ": margin is 0 (must be 1..127)");
  }
  return {};
}

Status check_boundary_mixed_flags(const BoundaryView& b) {
  const size_t nx = b.dims[0], ny = b.dims[1], nz = b.dims[2];
  const auto texels = b.texels();
  const auto object = [&](size_t x, size_t y, size_t z) { return texels[(z * ny + y) * nx + x].object; };
  for (size_t z = 0; z < nz; ++z)
    for (size_t y = 0; y < ny; ++y)
      for (size_t x = 0; x < nx; ++x) {
        const size_t i = (z * ny + y) * nx + x;
        const uint8_t o = object(x, y, z);
        bool mixed = false;  // the cell to the +1 neighbours, clamped at the far faces
        for (int c = 1; c < 8 && !mixed; ++c)
          mixed = object(std::min(x + (c & 1), nx - 1), std::min(y + ((c >> 1) & 1), ny - 1),
                         std::min(z + (c >> 2), nz - 1)) != o;
        const bool flagged = texels[i].margin_mixed & pack::kBoundaryMixed;
        if (mixed != flagged)
          return view_error(b.entry, "voxel " + detail::coords(x, y, z) + " (payload byte " + std::to_string(2 * i) +
                                         "): mixed flag is " + std::to_string(int(flagged)) + " but the cell " +
                                         (mixed ? "holds two objects" : "holds one object"));
      }
  return {};
}

}  // namespace limner
