// Opens a pack with the installed limner_format and prints its section count.
#include <cstdio>

#include "limner/pack.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  auto reader = limner::PackReader::open(argv[1]);
  if (!reader) {
    std::fprintf(stderr, "%s: %s\n", argv[1], reader.error().message.c_str());
    return 1;
  }
  std::printf("%zu sections\n", reader.value().sections().size());
  return 0;
}
