// limner-play info's description of a pack as JSON (info_describe.cpp): what `info --json`
// prints and the text output is made from.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "limner/pack.h"
#include "limner/result.h"

namespace limner::play {

using json = nlohmann::ordered_json;  // keeps fields in the order written

// Header, sections, objects and their render params, atlas and tiling, cube faces, views, META.
Result<json> describe(const PackReader& reader);
// Indented JSON; invalid UTF-8 replaced, never thrown.
inline std::string dump(const json& j, int indent = 2) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

}  // namespace limner::play
