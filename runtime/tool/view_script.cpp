// limner-play view's --script actions, one a frame (view_app.h).
#include "view_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "limner/exit_codes.h"
#include "play_common.h"

namespace limner::play::viewer {

bool run_script_line(App& a, const std::string& line) {
  std::istringstream in(line);
  std::string verb, rest;
  in >> verb;
  std::getline(in >> std::ws, rest);
  auto object = [&](const std::string& name) {
    const int32_t i = limner_pack_find_object(a.pack, name.c_str());
    if (i < 0) std::fprintf(stderr, "limner-play: view: --script: no object named '%s'\n", name.c_str());
    return i;
  };
  if (verb.empty() || verb[0] == '#') return true;
  if (verb == "save-view")
    save_view_named(a, rest);
  else if (verb == "save-look")
    save_the_look(a);
  else if (verb == "next-view")
    step_view(a, +1);
  else if (verb == "previous-view")
    step_view(a, -1);
  else if (verb == "view") {
    const auto it = std::find(a.views.begin(), a.views.end(), rest);
    if (it == a.views.end() || !show_view(a, int(it - a.views.begin()))) return false;
  } else if (verb == "hide" || verb == "show") {
    const int32_t i = object(rest);
    limner_object_params p{};
    if (i < 0 || limner_get_object_params(a.r, uint32_t(i), &p) != LIMNER_OK) return false;
    p.visible = verb == "show";
    limner_set_object_params(a.r, uint32_t(i), &p);
  } else if (verb == "opacity") {
    const size_t space = rest.rfind(' ');
    std::vector<float> v;
    if (space == std::string::npos || !parse_floats(rest.substr(space + 1), v, 1, 1)) return false;
    const int32_t i = object(rest.substr(0, space));
    limner_object_params p{};
    if (i < 0 || limner_get_object_params(a.r, uint32_t(i), &p) != LIMNER_OK) return false;
    p.opacity = v[0];
    if (limner_set_object_params(a.r, uint32_t(i), &p) != LIMNER_OK) return false;
  } else if (verb == "orbit") {
    std::istringstream nums(rest);
    if (!(nums >> a.yaw >> a.pitch >> a.distance)) return false;
    a.pan[0] = a.pan[1] = 0;
    apply_camera(a);
  } else {
    return false;
  }
  a.dirty = true;
  return true;
}

}  // namespace limner::play::viewer
