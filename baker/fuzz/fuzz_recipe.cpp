// libFuzzer target: any text through the recipe parser. Whatever the input, parse_recipe must
// return a recipe or an error value: no crash, no UB, no uncaught exception.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "limner/recipe.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Relative paths resolve against a folder that holds no inputs: file checks fail as values.
  auto recipe = limner::parse_recipe(text, "/nonexistent-limner-fuzz");
  if (recipe.ok() && recipe->objects.empty()) __builtin_trap();  // a valid recipe has objects
  return 0;
}
