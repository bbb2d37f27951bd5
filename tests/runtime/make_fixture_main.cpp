// Writes the runtime test fixture as a file, for the CLI tests and for trying the tool:
//   make_runtime_fixture OUT.limner [segmented|unsegmented|silhouette|truncated|corrupt]
#include <cstdio>
#include <string>

#include "fixture.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_runtime_fixture OUT [segmented|unsegmented|silhouette|truncated|corrupt]\n");
    return 2;
  }
  const std::string variant = argc > 2 ? argv[2] : "segmented";
  limner::test::FixtureOptions o;
  if (variant == "unsegmented") o.segmented = false;
  if (variant == "silhouette") o.silhouette_strength = 1;
  std::vector<std::byte> bytes = limner::test::make_fixture(o).pack;
  if (variant == "truncated") bytes.resize(bytes.size() / 2);
  if (variant == "corrupt") bytes[bytes.size() / 2] ^= std::byte{0xFF};  // inside a section payload
  limner::test::write_file(argv[1], bytes);
  return 0;
}
