// Shared pieces of the limner-play subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "limner/limner.h"

namespace limner::play {

void register_info(CLI::App& app, int& exit_code);    // info, validate (cmd_info.cpp)
void register_render(CLI::App& app, int& exit_code);  // render         (cmd_render.cpp)
void register_view(CLI::App& app, int& exit_code);    // view           (cmd_view.cpp)

// View options shared by render and view: parsed strings, applied to a renderer.
// Unset options (empty, 0) take the defaults, or with --view the view's values.
struct SceneOptions {
  std::string view;                  // a named view of the pack (VIEW section) to start from
  std::string mode;                  // "slice" or "volume" (default volume)
  std::string camera;                // "YAW,PITCH[,DISTANCE]"
  std::string eye, target, up;       // "X,Y,Z" world mm (overrides --camera)
  float fov = 0;                     // 0: 30 degrees
  std::string plane;                 // "z=0.5" or "PX,PY,PZ,NX,NY,NZ"
  std::vector<std::string> cuts;     // "x>0.5", "plane:PX,PY,PZ,NX,NY,NZ", "ellipsoid:CX,CY,CZ,RX,RY,RZ[,FALLOFF]"
  std::vector<std::string> hide;     // object names
  std::vector<std::string> opacity;  // "NAME=VALUE"
  float sample_distance = 0;         // 0: 0.5 voxel
  std::string background;            // "R,G,B[,A]" 0..1
  std::string light;                 // "X,Y,Z" view relative
  std::string slice_view;            // "PAN_X,PAN_Y,ZOOM" (mm, mm, x)
};
void add_scene_options(CLI::App& cmd, SceneOptions& o);

// Applies --view NAME (limner_apply_view), then every other option given; false
// with a message (already printed) on a bad value or an unknown view.
bool apply_scene_options(const SceneOptions& o, limner_pack* pack, limner_renderer* renderer, float& yaw, float& pitch,
                         float& distance);

// The tool's subcommands for named views (cmd_views.cpp).
void register_views(CLI::App& app, int& exit_code);

// After limner_apply_view: a warning when the view names objects the pack no longer has.
void warn_missing_objects(const std::string& view, uint32_t missing);

// Parses "a,b,c" into exactly n (or at least min_n) floats.
bool parse_floats(const std::string& text, std::vector<float>& out, size_t min_n, size_t max_n);

}  // namespace limner::play
