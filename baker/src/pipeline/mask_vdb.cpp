// The baker's only OpenVDB mask adapter: dense object labels <-> an Int32Grid "labels" stream
// (pack_format.h MASK). Index space = voxel (i,j,k); background 0 is never stored.
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <cstring>
#include <mutex>
#include <sstream>

#include "limner/pipeline.h"

namespace limner {
namespace {

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

}  // namespace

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
    openvdb::math::Mat4d scale = openvdb::math::Mat4d::identity();
    scale.preScale(openvdb::Vec3d(spacing[0], spacing[1], spacing[2]));
    grid->setTransform(openvdb::math::Transform::createLinearTransform(scale));
    auto acc = grid->getAccessor();
    for (int64_t k = 0; k < dims[2]; ++k)
      for (int64_t j = 0; j < dims[1]; ++j) {
        const int32_t* row = labels.data() + (k * dims[1] + j) * dims[0];
        for (int64_t i = 0; i < dims[0]; ++i)
          if (row[i] != 0) acc.setValue(openvdb::Coord(int(i), int(j), int(k)), row[i]);
      }
    grid->pruneGrid();
    grid->insertMeta("dims", openvdb::Vec3IMetadata(openvdb::Vec3i(int(dims[0]), int(dims[1]), int(dims[2]))));
    std::ostringstream os(std::ios_base::binary);
    openvdb::GridPtrVec grids{grid};
    openvdb::io::Stream(os).write(grids);
    const std::string s = os.str();
    std::vector<std::byte> out(s.size());
    std::memcpy(out.data(), s.data(), s.size());
    return out;
  } catch (const std::exception& e) {
    return make_error(Errc::invalid_argument, std::string("label mask: OpenVDB: ") + e.what());
  }
}

Result<std::vector<int32_t>> decode_label_mask(std::span<const std::byte> vdb_bytes, std::array<int64_t, 3> dims) {
  try {
    init_openvdb();
    std::istringstream is(std::string(reinterpret_cast<const char*>(vdb_bytes.data()), vdb_bytes.size()),
                          std::ios_base::binary);
    openvdb::io::Stream stream(is);
    auto grids = stream.getGrids();
    if (!grids) return make_error(Errc::corrupt, "label mask: no grids in the stream");
    for (const auto& base : *grids) {
      if (base->getName() != "labels") continue;
      auto grid = openvdb::gridPtrCast<openvdb::Int32Grid>(base);
      if (!grid) return make_error(Errc::corrupt, "label mask: grid \"labels\" is not an Int32Grid");
      std::vector<int32_t> out(size_t(dims[0] * dims[1] * dims[2]), 0);
      for (auto it = grid->cbeginValueOn(); it; ++it) {
        openvdb::CoordBBox box;
        it.getBoundingBox(box);
        for (auto c = box.begin(); c; ++c) {
          const openvdb::Coord& p = *c;
          if (p.x() < 0 || p.y() < 0 || p.z() < 0 || p.x() >= dims[0] || p.y() >= dims[1] || p.z() >= dims[2])
            return make_error(Errc::corrupt, "label mask: active voxel outside the volume");
          out[size_t((int64_t(p.z()) * dims[1] + p.y()) * dims[0] + p.x())] = *it;
        }
      }
      return out;
    }
    return make_error(Errc::corrupt, "label mask: no grid named \"labels\"");
  } catch (const std::exception& e) {
    return make_error(Errc::corrupt, std::string("label mask: OpenVDB: ") + e.what());
  }
}

}  // namespace limner
