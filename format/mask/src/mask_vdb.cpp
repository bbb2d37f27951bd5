// format/'s only OpenVDB adapter: object labels <-> the MASK grid stream (SPEC.md "MASK").
// 1.2: one FloatGrid level set per object (values from mask_distance.cpp). 1.0/1.1 (legacy): one
// Int32Grid "labels". Index space = voxel (i,j,k) of SVOL; voxel size = spacing.
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "limner/mask_codec.h"
#include "mask_internal.h"

namespace limner {
namespace {

constexpr int kBandVoxels = 3;  // narrow band half-width, in voxels of the coarsest axis
constexpr const char* kLabelMeta = "limner_label";

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr voxel_transform(std::array<float, 3> spacing) {
  const openvdb::Vec3d scale(spacing[0], spacing[1], spacing[2]);
  return std::make_shared<openvdb::math::Transform>(std::make_shared<openvdb::math::ScaleMap>(scale));
}

std::vector<std::byte> stream_bytes(const openvdb::GridPtrVec& grids) {
  std::ostringstream os(std::ios_base::binary);
  openvdb::io::Stream(os).write(grids);
  const std::string s = os.str();
  std::vector<std::byte> out(s.size());
  std::memcpy(out.data(), s.data(), s.size());
  return out;
}

openvdb::GridPtrVecPtr read_stream(std::span<const std::byte> bytes) {
  std::istringstream is(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()), std::ios_base::binary);
  return openvdb::io::Stream(is).getGrids();
}

// "name", then "name#2", "name#3"... for names already taken.
std::string unique_name(const std::string& name, std::set<std::string>& taken) {
  std::string n = name.empty() ? "object" : name;
  for (int i = 2; !taken.insert(n).second; ++i) n = (name.empty() ? "object" : name) + "#" + std::to_string(i);
  return n;
}

openvdb::FloatGrid::Ptr level_set(const mask::ObjectBand& band, std::array<int64_t, 3> dims, float half_width) {
  auto grid = openvdb::FloatGrid::create(half_width);
  auto acc = grid->getAccessor();
  size_t i = 0;
  for (int64_t z = 0; z < band.size[2]; ++z)
    for (int64_t y = 0; y < band.size[1]; ++y)
      for (int64_t x = 0; x < band.size[0]; ++x, ++i) {
        const openvdb::Coord c(int(band.lo[0] + x), int(band.lo[1] + y), int(band.lo[2] + z));
        if (c.x() < 0 || c.y() < 0 || c.z() < 0 || c.x() >= dims[0] || c.y() >= dims[1] || c.z() >= dims[2]) continue;
        const float d = band.distance[i];
        if (d <= -half_width)
          acc.setValueOff(c, -half_width);  // deep inside
        else if (d < half_width)
          acc.setValueOn(c, d);  // the narrow band
      }
  grid->tree().prune();  // tolerance 0: only constant nodes become tiles, so every sign stays
  return grid;
}

}  // namespace

Result<std::vector<std::byte>> encode_object_masks(std::array<int64_t, 3> dims,
                                                   std::span<const uint16_t> object_of_voxel,
                                                   std::span<const MaskObject> objects, std::array<float, 3> spacing) {
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0 || object_of_voxel.size() != size_t(dims[0] * dims[1] * dims[2]))
    return make_error(Errc::invalid_argument, "object masks: the object per voxel does not match the dims");
  if (dims[0] > INT32_MAX || dims[1] > INT32_MAX || dims[2] > INT32_MAX || objects.size() >= UINT16_MAX)
    return make_error(Errc::invalid_argument, "object masks: dims or object count too large");
  for (float h : spacing)
    if (!(h > 0) || !std::isfinite(h))
      return make_error(Errc::invalid_argument,
                        "object masks: spacing " + std::to_string(h) + " is not finite and > 0");
  for (const MaskObject& o : objects)
    if (o.label > uint32_t(INT32_MAX))
      return make_error(Errc::invalid_argument, "object masks: label " + std::to_string(o.label) + " exceeds int32");
  for (uint16_t o : object_of_voxel)
    if (o > objects.size())
      return make_error(Errc::invalid_argument, "object masks: a voxel names object " + std::to_string(o) + " of " +
                                                    std::to_string(objects.size()));
  const float half_width = kBandVoxels * std::max({spacing[0], spacing[1], spacing[2]});
  try {
    init_openvdb();
    const std::vector<mask::VoxelBox> boxes = mask::object_boxes(dims, object_of_voxel, objects.size());
    std::vector<std::string> grid_names(objects.size());
    std::set<std::string> names;
    for (size_t o = 0; o < objects.size(); ++o)
      if (!boxes[o].empty()) grid_names[o] = unique_name(objects[o].name, names);
    // Each object's grid on its own (building a level set is serial), streamed in object order.
    std::vector<openvdb::FloatGrid::Ptr> built(objects.size());
    std::vector<std::string> failures(objects.size());
    tbb::parallel_for(size_t(0), objects.size(), [&](size_t o) {
      if (boxes[o].empty()) return;
      try {
        const mask::ObjectBand band =
            mask::object_band(dims, object_of_voxel, uint16_t(o + 1), boxes[o], spacing, half_width);
        openvdb::FloatGrid::Ptr grid = level_set(band, dims, half_width);
        grid->setName(grid_names[o]);
        grid->setGridClass(openvdb::GRID_LEVEL_SET);
        grid->setTransform(voxel_transform(spacing));
        grid->insertMeta(kLabelMeta, openvdb::Int32Metadata(int32_t(objects[o].label)));
        built[o] = grid;
      } catch (const std::exception& e) {
        failures[o] = e.what();
      }
    });
    openvdb::GridPtrVec grids;
    for (size_t o = 0; o < objects.size(); ++o) {
      if (!failures[o].empty()) throw std::runtime_error(failures[o]);
      if (built[o]) grids.push_back(built[o]);
    }
    return stream_bytes(grids);
  } catch (const std::exception& e) {
    return make_error(Errc::invalid_argument, std::string("object masks: OpenVDB: ") + e.what());
  }
}

namespace {

using Reason = std::optional<std::string>;

bool outside(const openvdb::CoordBBox& box, std::array<int64_t, 3> dims) {
  const openvdb::Coord& a = box.min();
  const openvdb::Coord& b = box.max();
  return a.x() < 0 || a.y() < 0 || a.z() < 0 || b.x() >= dims[0] || b.y() >= dims[1] || b.z() >= dims[2];
}

std::string at(const openvdb::Coord& c) {
  return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " + std::to_string(c.z()) + ")";
}

// Marks grid `object`'s inside voxels (value < 0) in `out`; the reason when the grid breaks a rule.
Reason mark_inside(const openvdb::FloatGrid& grid, uint16_t object, std::array<int64_t, 3> dims,
                   std::vector<uint16_t>& out) {
  if (!(grid.background() >= 0)) return std::string("background is not >= 0 (every voxel outside would be inside)");
  for (auto it = grid.cbeginValueAll(); it; ++it) {
    const float v = *it;
    if (std::isnan(v)) return std::string("a value is NaN");
    if (v >= 0 && !it.isValueOn()) continue;
    openvdb::CoordBBox box;
    it.getBoundingBox(box);
    if (outside(box, dims))
      return (v < 0 ? "inside voxel " : "active voxel ") + at(box.min()) + " is outside the volume";
    if (v >= 0) continue;
    for (auto c = box.begin(); c; ++c) {
      uint16_t& o = out[size_t((int64_t((*c).z()) * dims[1] + (*c).y()) * dims[0] + (*c).x())];
      if (o != 0 && o != object)
        return "voxel " + at(*c) + " is also inside object " + std::to_string(o - 1) + " (objects overlap)";
      o = object;
    }
  }
  return std::nullopt;
}

}  // namespace

Result<std::vector<uint16_t>> decode_object_masks(std::span<const std::byte> vdb_bytes, std::array<int64_t, 3> dims,
                                                  std::span<const MaskObject> objects) {
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0 || dims[0] > INT32_MAX || dims[1] > INT32_MAX || dims[2] > INT32_MAX)
    return make_error(Errc::invalid_argument, "object masks: bad dims");
  try {
    init_openvdb();
    auto grids = read_stream(vdb_bytes);
    if (!grids) return make_error(Errc::corrupt, "MASK: no grids in the stream");
    std::vector<uint16_t> out(size_t(dims[0] * dims[1] * dims[2]), 0);
    std::vector<bool> seen(objects.size(), false);
    for (const auto& base : *grids) {
      const std::string where = "MASK grid \"" + base->getName() + "\": ";
      auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
      if (!grid)
        return make_error(Errc::corrupt,
                          where + "a " + base->type() + " grid, not a FloatGrid" +
                              (base->getName() == "labels" ? " (a 1.0/1.1 mask: limner-bake upgrade)" : ""));
      if (grid->getGridClass() != openvdb::GRID_LEVEL_SET)
        return make_error(Errc::corrupt, where + "class " + openvdb::GridBase::gridClassToString(grid->getGridClass()) +
                                             ", not level set");
      const auto label = grid->getMetadata<openvdb::Int32Metadata>(kLabelMeta);
      if (!label) return make_error(Errc::corrupt, where + "no int metadata " + kLabelMeta);
      size_t o = 0;
      while (o < objects.size() && int64_t(objects[o].label) != int64_t(label->value())) ++o;
      if (o == objects.size())
        return make_error(Errc::corrupt,
                          where + kLabelMeta + " " + std::to_string(label->value()) + " is no object's label");
      if (seen[o])
        return make_error(Errc::corrupt, where + "a second grid for label " + std::to_string(label->value()));
      seen[o] = true;
      if (auto why = mark_inside(*grid, uint16_t(o + 1), dims, out)) return make_error(Errc::corrupt, where + *why);
    }
    return out;
  } catch (const std::exception& e) {
    return make_error(Errc::corrupt, std::string("MASK: OpenVDB: ") + e.what());
  }
}

// ---- legacy 1.0/1.1 form ----

Result<std::vector<MaskGridFile>> split_mask_grids(std::span<const std::byte> vdb_bytes) {
  init_openvdb();
  std::vector<MaskGridFile> out;
  try {
    const openvdb::GridPtrVecPtr grids = read_stream(vdb_bytes);
    if (grids)
      for (const auto& g : *grids) out.push_back({g->getName(), stream_bytes(openvdb::GridPtrVec{g})});
  } catch (const std::exception& e) {
    return make_error(Errc::corrupt, std::string("MASK section: not an OpenVDB grid stream (") + e.what() + ")");
  }
  return out;
}

Result<std::vector<std::byte>> encode_label_mask(std::array<int64_t, 3> dims, std::span<const int32_t> labels,
                                                 std::array<float, 3> spacing) {
  const int64_t n = dims[0] * dims[1] * dims[2];
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0 || labels.size() != size_t(n))
    return make_error(Errc::invalid_argument, "label mask: labels do not match the dims");
  try {
    init_openvdb();
    auto grid = openvdb::Int32Grid::create(0);
    grid->setName("labels");
    grid->setGridClass(openvdb::GRID_UNKNOWN);
    grid->setTransform(voxel_transform(spacing));
    auto acc = grid->getAccessor();
    for (int64_t k = 0; k < dims[2]; ++k)
      for (int64_t j = 0; j < dims[1]; ++j) {
        const int32_t* row = labels.data() + (k * dims[1] + j) * dims[0];
        for (int64_t i = 0; i < dims[0]; ++i)
          if (row[i] != 0) acc.setValue(openvdb::Coord(int(i), int(j), int(k)), row[i]);
      }
    grid->pruneGrid();
    grid->insertMeta("dims", openvdb::Vec3IMetadata(openvdb::Vec3i(int(dims[0]), int(dims[1]), int(dims[2]))));
    return stream_bytes(openvdb::GridPtrVec{grid});
  } catch (const std::exception& e) {
    return make_error(Errc::invalid_argument, std::string("label mask: OpenVDB: ") + e.what());
  }
}

Result<std::vector<int32_t>> decode_label_mask(std::span<const std::byte> vdb_bytes, std::array<int64_t, 3> dims) {
  try {
    init_openvdb();
    auto grids = read_stream(vdb_bytes);
    if (!grids) return make_error(Errc::corrupt, "label mask: no grids in the stream");
    for (const auto& base : *grids) {
      if (base->getName() != "labels") continue;
      auto grid = openvdb::gridPtrCast<openvdb::Int32Grid>(base);
      if (!grid) return make_error(Errc::corrupt, "label mask: grid \"labels\" is not an Int32Grid");
      std::vector<int32_t> out(size_t(dims[0] * dims[1] * dims[2]), 0);
      for (auto it = grid->cbeginValueOn(); it; ++it) {
        openvdb::CoordBBox box;
        it.getBoundingBox(box);
        if (outside(box, dims))
          return make_error(Errc::corrupt, "label mask: active voxel " + at(box.min()) + " is outside the volume");
        for (auto c = box.begin(); c; ++c)
          out[size_t((int64_t((*c).z()) * dims[1] + (*c).y()) * dims[0] + (*c).x())] = *it;
      }
      return out;
    }
    return make_error(Errc::corrupt, "label mask: no grid named \"labels\"");
  } catch (const std::exception& e) {
    return make_error(Errc::corrupt, std::string("label mask: OpenVDB: ") + e.what());
  }
}

}  // namespace limner
