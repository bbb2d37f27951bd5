// Writes the runtime test fixture as a file, for the CLI tests and for trying the tool:
//   make_runtime_fixture OUT.limner [segmented|unsegmented|silhouette|truncated|corrupt|objs_stride_192|objects_256]
// objs_stride_192: a 1.1 pack whose OBJS records are 192 bytes (readers read the first 160);
// objects_256: one object more than a pack may hold (pack::kMaxObjects), to be refused.
#include <cstdio>
#include <string>

#include "fixture.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_runtime_fixture OUT [segmented|unsegmented|silhouette|truncated|corrupt|objs_stride_192|objects_256]\n");
    return 2;
  }
  const std::string variant = argc > 2 ? argv[2] : "segmented";
  limner::test::FixtureOptions o;
  if (variant == "unsegmented") o.segmented = false;
  if (variant == "silhouette") o.silhouette_strength = 1;
  if (variant == "objs_stride_192") o.object_record_size = 192, o.version_minor = 1;
  if (variant == "objects_256") o.object_count = 256;
  std::vector<std::byte> bytes = limner::test::make_fixture(o).pack;
  if (variant == "truncated") bytes.resize(bytes.size() / 2);
  if (variant == "corrupt") bytes[bytes.size() / 2] ^= std::byte{0xFF};  // inside a section payload
  limner::test::write_file(argv[1], bytes);
  return 0;
}
