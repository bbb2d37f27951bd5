// limner-play view's Dear ImGui panel (view_app.h).
#include "view_app.h"

#ifdef LIMNER_HAVE_IMGUI
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "limner/exit_codes.h"
#include "play_common.h"

namespace limner::play::viewer {

namespace {
constexpr int kPanelWidth = 340;  // window pixels
}

#ifdef LIMNER_HAVE_IMGUI
// Docked at the left edge, full height: the image is framed in the area beside it, not under it.
int panel_width(int window_width) { return std::min(kPanelWidth, window_width / 2); }

void panel(App& a) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(panel_width(int(display.x))), display.y), ImGuiCond_Always);
  ImGui::Begin("limner", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  bool changed = false;
  if (ImGui::RadioButton("slice", a.mode == LIMNER_MODE_SLICE)) a.mode = LIMNER_MODE_SLICE, changed = true;
  ImGui::SameLine();
  if (ImGui::RadioButton("volume", a.mode == LIMNER_MODE_VOLUME)) a.mode = LIMNER_MODE_VOLUME, changed = true;
  if (changed) limner_set_mode(a.r, limner_mode(a.mode));
  if (ImGui::CollapsingHeader("plane", ImGuiTreeNodeFlags_DefaultOpen)) {
    bool p = ImGui::Combo("axis", &a.axis, "x (sagittal)\0y (coronal)\0z (axial)\0");
    p |= ImGui::SliderFloat("position", &a.plane_pos, 0, 1);
    p |= ImGui::SliderFloat2("tilt", a.tilt, -60, 60, "%.0f deg");
    p |= ImGui::SliderFloat("rotate", &a.slice_rotation, -180, 180, "%.0f deg");
    if (p) apply_plane(a), changed = true;
  }
  if (ImGui::CollapsingHeader("rendering")) {
    if (ImGui::SliderFloat("sample distance", &a.sample_distance, 0.25f, 2.0f, "%.2f voxel"))
      limner_set_sample_distance(a.r, a.sample_distance), changed = true;
    if (ImGui::SliderFloat3("light", a.light, -1, 1)) {
      if (std::fabs(a.light[0]) + std::fabs(a.light[1]) + std::fabs(a.light[2]) > 1e-3f)
        limner_set_light(a.r, a.light, 1);
      changed = true;
    }
  }
  if (ImGui::CollapsingHeader("cutaways")) {
    bool c = ImGui::Checkbox("clip plane", &a.clip);
    c |= ImGui::Combo("clip axis", &a.clip_axis, "x\0y\0z\0");
    c |= ImGui::SliderFloat("clip position", &a.clip_pos, 0, 1);
    c |= ImGui::Checkbox("keep the far side", &a.clip_flip);
    c |= ImGui::Checkbox("ellipsoid", &a.ellipsoid);
    c |= ImGui::SliderFloat3("centre", a.ell_center, 0, 1);
    c |= ImGui::SliderFloat3("radii", a.ell_radii, 0.01f, 1);
    c |= ImGui::SliderFloat("falloff", &a.ell_falloff, 0, 1);
    if (c) apply_cutaways(a), changed = true;
  }
  if (ImGui::CollapsingHeader("opacity tables")) {
    for (uint32_t t = 0; t < a.ramps.size(); ++t) {
      ImGui::PushID(int(t));
      ImGui::Text("table %u", t);
      Ramp& rp = a.ramps[t];
      bool c = ImGui::SliderFloat("from", &rp.lo, 0, 1);
      c |= ImGui::SliderFloat("to", &rp.hi, 0, 1);
      c |= ImGui::SliderFloat("max", &rp.top, 0, 1);
      if (c) apply_ramp(a, t), changed = true;
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("objects", ImGuiTreeNodeFlags_DefaultOpen)) {
    const uint32_t n = limner_renderer_object_count(a.r);
    for (uint32_t i = 0; i < n; ++i) {
      limner_object_info info{};
      limner_pack_object_info(a.pack, i, &info);
      limner_object_params p{};
      limner_get_object_params(a.r, i, &p);
      ImGui::PushID(int(i));
      bool visible = p.visible != 0, cut = p.cutaway != 0;
      bool c = ImGui::Checkbox("##visible", &visible);
      ImGui::SameLine();
      if (ImGui::TreeNode("object", "%s", info.name[0] ? info.name : "(unnamed)")) {
        c |= ImGui::SliderFloat("opacity", &p.opacity, 0, 2);
        c |= ImGui::SliderFloat("render scale", &p.render_scale, 0.25f, 32, "%.2f", ImGuiSliderFlags_Logarithmic);
        c |= ImGui::SliderFloat("ambient", &p.ambient, 0, 1.5f);
        c |= ImGui::SliderFloat("diffuse", &p.diffuse, 0, 1.5f);
        c |= ImGui::ColorEdit3("silhouette", p.silhouette_rgb);
        c |= ImGui::SliderFloat("strength", &p.silhouette_strength, 0, 1);
        c |= ImGui::Checkbox("cut by the ellipsoid", &cut);
        ImGui::TreePop();
      }
      if (c) {
        p.visible = visible, p.cutaway = cut;
        limner_set_object_params(a.r, i, &p);
        changed = true;
      }
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("views", ImGuiTreeNodeFlags_DefaultOpen)) {
    const auto& list = a.views;
    for (size_t i = 0; i < list.size(); ++i)
      if (ImGui::Selectable(list[i].c_str(), a.current_view == int(i))) show_view(a, int(i));
    if (list.empty()) ImGui::TextDisabled("no views yet ([ and ] step through them)");
    ImGui::InputText("name", a.save_name, sizeof a.save_name);
    if (ImGui::Button("Save view...")) save_view_named(a, a.save_name);
    ImGui::SameLine();
    if (ImGui::Button("Save look")) save_the_look(a);
    if (!a.message.empty()) ImGui::TextWrapped("%s", a.message.c_str());
  }
  ImGui::Text("%.1f ms per UI frame", 1000.0f / std::max(ImGui::GetIO().Framerate, 1.0f));
  ImGui::End();
  if (changed) a.dirty = true;
}
#else
int panel_width(int) { return 0; }
void panel(App&) {}
#endif

}  // namespace limner::play::viewer
