// The one adapter that includes OpenVDB: densifies the MASK section (an OpenVDB grid stream with
// one Int32Grid "labels" in voxel index space) into object index + 1 per voxel.
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <istream>
#include <mutex>
#include <streambuf>
#include <unordered_map>

#include "scene.h"

namespace limner::rt {
namespace {

// Read-only streambuf over the mapped section bytes (no copy).
class MemoryBuf : public std::streambuf {
 public:
  MemoryBuf(const char* data, size_t size) {
    char* p = const_cast<char*>(data);
    setg(p, p, p + size);
  }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
    return seekpos(pos_type(base + off), std::ios_base::in);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode) override {
    if (pos < 0 || pos > egptr() - eback()) return pos_type(off_type(-1));
    setg(eback(), eback() + off_type(pos), egptr());
    return pos;
  }
};

}  // namespace

Status densify_mask(const std::byte* data, size_t size, const std::array<uint32_t, 3>& dims,
                    const std::vector<std::pair<uint32_t, uint8_t>>& label_to_object, std::vector<uint8_t>& labels) {
  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });
  try {
    MemoryBuf buf(reinterpret_cast<const char*>(data), size);
    std::istream in(&buf);
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    openvdb::GridPtrVecPtr grids = stream.getGrids();
    openvdb::Int32Grid::Ptr grid;
    if (grids)
      for (auto& g : *grids)
        if (g && g->getName() == "labels") grid = openvdb::gridPtrCast<openvdb::Int32Grid>(g);
    if (!grid) return make_error(Errc::corrupt, "no Int32Grid named \"labels\" in the grid stream");

    std::unordered_map<int32_t, uint8_t> lut;
    for (auto [label, object] : label_to_object) lut[int32_t(label)] = object;
    labels.assign(size_t(dims[0]) * dims[1] * dims[2], 0);
    const int64_t dx = dims[0], dy = dims[1], dz = dims[2];
    for (auto it = grid->cbeginValueOn(); it; ++it) {
      const int32_t label = *it;
      if (label == 0) continue;
      auto found = lut.find(label);
      if (found == lut.end()) continue;  // a label no object claims stays background
      const openvdb::CoordBBox box = it.getBoundingBox();
      const int64_t x0 = std::max<int64_t>(box.min().x(), 0), x1 = std::min<int64_t>(box.max().x(), dx - 1);
      const int64_t y0 = std::max<int64_t>(box.min().y(), 0), y1 = std::min<int64_t>(box.max().y(), dy - 1);
      const int64_t z0 = std::max<int64_t>(box.min().z(), 0), z1 = std::min<int64_t>(box.max().z(), dz - 1);
      for (int64_t z = z0; z <= z1; ++z)
        for (int64_t y = y0; y <= y1; ++y)
          for (int64_t x = x0; x <= x1; ++x) labels[size_t((z * dy + y) * dx + x)] = found->second;
    }
    return {};
  } catch (const std::exception& e) {
    return make_error(Errc::corrupt, std::string("cannot read the OpenVDB grid stream: ") + e.what());
  } catch (...) {
    return make_error(Errc::corrupt, "cannot read the OpenVDB grid stream");
  }
}

}  // namespace limner::rt
