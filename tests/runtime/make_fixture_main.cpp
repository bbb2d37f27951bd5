// Writes the test fixture pack to a file: make_runtime_fixture OUT.limner [unsegmented]
#include <cstdio>
#include <string>

#include "fixture.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  limner::test::FixtureOptions o;
  if (argc > 2 && std::string(argv[2]) == "unsegmented") o.segmented = false;
  if (argc > 2 && std::string(argv[2]) == "silhouette") o.silhouette_strength = 1;
  limner::test::write_file(argv[1], limner::test::make_fixture(o).pack);
  return 0;
}
