// The test helper that includes OpenVDB: a dense label volume as an Int32Grid stream.
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <cstring>
#include <sstream>

#include "fixture.h"

namespace limner::test {

std::vector<std::byte> vdb_label_stream(const std::vector<int32_t>& labels, const std::array<uint32_t, 3>& dims) {
  openvdb::initialize();
  auto grid = openvdb::Int32Grid::create(0);
  grid->setName("labels");
  auto acc = grid->getAccessor();
  for (uint32_t z = 0; z < dims[2]; ++z)
    for (uint32_t y = 0; y < dims[1]; ++y)
      for (uint32_t x = 0; x < dims[0]; ++x) {
        const int32_t v = labels[(size_t(z) * dims[1] + y) * dims[0] + x];
        if (v != 0) acc.setValue(openvdb::Coord(int(x), int(y), int(z)), v);
      }
  std::ostringstream out(std::ios_base::binary);
  openvdb::GridPtrVec grids{grid};
  openvdb::io::Stream(out).write(grids);
  const std::string s = out.str();
  std::vector<std::byte> bytes(s.size());
  std::memcpy(bytes.data(), s.data(), s.size());
  return bytes;
}

}  // namespace limner::test
