// OpenVDB FloatGrid read/write: the only file that includes OpenVDB (heavy to compile).
// The dense dims travel as grid metadata "limner_dims" so zero borders survive a round trip;
// grids without it use their active-voxel bounding box.
#include <openvdb/openvdb.h>

#include <cmath>
#include <mutex>

#include "io/io_internal.h"

namespace limner {
namespace io {
namespace {

void initialise_vdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

}  // namespace

Result<Volume> read_vdb(const std::string& path) {
  // OpenVDB reads a cut file's garbage sizes and allocates them: check the file first.
  if (Status s = check_vdb_holds(path); !s.ok()) return s.error();
  initialise_vdb();
  try {
    openvdb::io::File file(path);
    file.open();
    openvdb::GridPtrVecPtr grids = file.getGrids();
    file.close();
    openvdb::FloatGrid::Ptr grid;
    for (const auto& g : *grids) {
      auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
      if (f && (!grid || f->getName() == "density")) grid = f;
    }
    if (!grid) return file_error(path, "holds no float grid");
    Volume volume;
    volume.stored_type = VoxelType::f32;
    openvdb::Coord origin(0, 0, 0), size;
    if (auto meta = grid->getMetadata<openvdb::Vec3IMetadata>("limner_dims")) {
      const openvdb::Vec3i d = meta->value();
      size = openvdb::Coord(d.x(), d.y(), d.z());
    } else {
      const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
      if (box.empty()) return file_error(path, "float grid has no active voxels and no limner_dims");
      origin = box.min();
      size = box.dim();
    }
    volume.grid.dims = {size.x(), size.y(), size.z()};
    if (Status s = check_dims(path, volume.grid.dims); !s.ok()) return s.error();
    const openvdb::math::Transform& transform = grid->transform();
    const openvdb::Mat4d m = transform.baseMap()->getAffineMap()->getMat4();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) volume.grid.affine[r][c] = m(c, r);
      // Index origin shifts the affine translation.
      volume.grid.affine[r][3] = m(3, r) + m(0, r) * origin.x() + m(1, r) * origin.y() + m(2, r) * origin.z();
    }
    volume.grid.spacing = spacing_from_affine(volume.grid.affine);
    volume.data.assign(static_cast<size_t>(volume.grid.voxel_count()), 0.0f);
    auto accessor = grid->getConstAccessor();
    for (int64_t z = 0; z < size.z(); ++z)
      for (int64_t y = 0; y < size.y(); ++y)
        for (int64_t x = 0; x < size.x(); ++x)
          volume.data[volume.grid.index(x, y, z)] =
              accessor.getValue(openvdb::Coord(origin.x() + int(x), origin.y() + int(y), origin.z() + int(z)));
    return volume;
  } catch (const std::exception& e) {
    return file_error(path, std::string("OpenVDB: ") + e.what());
  }
}

}  // namespace io

Status write_vdb(const std::string& path, const Volume& volume) {
  if (volume.channels != 1)
    return make_error(Errc::invalid_argument, io::file_name(path) + ": OpenVDB output needs a scalar volume");
  if (volume.data.size() != static_cast<size_t>(volume.grid.voxel_count()))
    return make_error(Errc::invalid_argument, io::file_name(path) + ": volume data size does not match its dims");
  for (int64_t d : volume.grid.dims)
    if (d <= 0 || d > (1 << 30)) return make_error(Errc::invalid_argument, io::file_name(path) + ": bad dims");
  io::initialise_vdb();
  return io::write_atomically(path, [&](const std::string& temporary) -> Status {
    try {
      auto grid = openvdb::FloatGrid::create(0.0f);
      grid->setName("density");
      const auto& a = volume.grid.affine;
      const openvdb::Mat4d m(a[0][0], a[1][0], a[2][0], 0.0, a[0][1], a[1][1], a[2][1], 0.0, a[0][2], a[1][2], a[2][2],
                             0.0, a[0][3], a[1][3], a[2][3], 1.0);
      grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
      grid->insertMeta("limner_dims",
                       openvdb::Vec3IMetadata(openvdb::Vec3i(int(volume.grid.dims[0]), int(volume.grid.dims[1]),
                                                             int(volume.grid.dims[2]))));
      auto accessor = grid->getAccessor();
      for (int64_t z = 0; z < volume.grid.dims[2]; ++z)
        for (int64_t y = 0; y < volume.grid.dims[1]; ++y)
          for (int64_t x = 0; x < volume.grid.dims[0]; ++x) {
            const float v = volume.data[volume.grid.index(x, y, z)];
            if (v != 0.0f) accessor.setValue(openvdb::Coord(int(x), int(y), int(z)), v);
          }
      grid->pruneGrid();
      openvdb::io::File file(temporary);
      openvdb::GridPtrVec grids{grid};
      file.write(grids);
      file.close();
      return {};
    } catch (const std::exception& e) {
      return make_error(Errc::io_error, io::file_name(path) + ": OpenVDB: " + e.what());
    }
  });
}

}  // namespace limner
