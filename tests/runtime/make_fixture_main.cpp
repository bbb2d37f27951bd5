// Writes the runtime test fixture as a file, for the CLI tests and for trying the tool:
//   make_runtime_fixture OUT.limner [segmented|unsegmented|silhouette|truncated|corrupt|objs_stride_192|objects_256]
// objs_stride_192: a 1.1 pack whose OBJS records are 192 bytes (readers read the first 160);
// objects_256: one object more than a pack may hold (pack::kMaxObjects), to be refused;
// large: the segmented fixture plus a 192 MiB unknown section (a save that takes a while).
#include <cstdio>
#include <string>

#include "fixture.h"
#include "limner/pack.h"

namespace {

// The fixture plus one unknown section of `bytes` incompressible bytes (kept by every reader,
// copied by every save): a pack large enough that a save takes a while.
std::vector<std::byte> with_padding(const std::vector<std::byte>& pack, size_t bytes) {
  auto reader = limner::PackReader::open_memory(pack);
  limner::PackWriter writer;
  for (const auto& e : reader->sections()) (void)writer.add_stored(e, *reader->stored_view(e));
  std::vector<std::byte> pad(bytes);
  uint64_t x = 0x9E3779B97F4A7C15ull;
  for (auto& b : pad) x ^= x << 13, x ^= x >> 7, x ^= x << 17, b = std::byte(x);
  limner::SectionShape shape;  // bytes, rank 1
  (void)writer.add(limner::pack::fourcc('P', 'A', 'D', '0'), 0, shape, pad, limner::pack::kCodecNone);
  return writer.finish_memory();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: make_runtime_fixture OUT "
                 "[segmented|unsegmented|silhouette|truncated|corrupt|objs_stride_192|objects_256|large]\n");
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
  if (variant == "large") bytes = with_padding(bytes, size_t(192) << 20);
  if (variant == "corrupt") bytes[bytes.size() / 2] ^= std::byte{0xFF};  // inside a section payload
  limner::test::write_file(argv[1], bytes);
  return 0;
}
