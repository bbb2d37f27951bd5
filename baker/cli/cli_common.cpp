#include "cli_common.h"

#include <cstdio>

namespace limner::cli {

const char* version_string() { return "limner-bake " LIMNER_VERSION_STRING; }

int fail(const Error& error) {
  std::fprintf(stderr, "limner-bake: %s\n", error.message.c_str());
  return exit_code(error.code);
}

}  // namespace limner::cli
