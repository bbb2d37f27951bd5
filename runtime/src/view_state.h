// Named views (VIEW sections) between a pack and a renderer, behind the C API's view calls
// (c_api_views.cpp): capture the renderer's state as a view, apply a view, and save views or the
// look (OBJS, OTFN) back into the pack safely.
#pragma once

#include <string>
#include <vector>

#include "limner/limner.h"
#include "limner/pack.h"
#include "limner/pack_rewrite.h"
#include "limner/view_section.h"

namespace limner::rt {

// The renderer's whole view state; objects (named by `pack`'s OBJS) only where they differ from
// `defaults`.
views::NamedView capture_view(const limner_pack* pack, const limner_renderer* r,
                              const std::vector<limner_object_params>& defaults, const std::string& name);

// Sets everything the view records; objects first reset to `defaults`. Object overrides naming
// objects the pack lacks (a rebake may have removed them) are skipped and counted in `missing`.
Status apply_view(const views::NamedView& view, const limner_pack* pack, limner_renderer* r,
                  const std::vector<limner_object_params>& defaults, uint32_t& missing);

// The orbit angles that look at the volume centre as `camera` does.
void orbit_of_camera(const limner_pack* pack, const limner_camera& camera, float& yaw, float& pitch, float& distance);

// Writes `views` as the pack's VIEW section (every other section copied byte for byte).
Status save_views(const PackReader& reader, const PackFingerprint& opened, const views::ViewSet& views);
// Writes the renderer's object parameters and opacity tables into OBJS and OTFN.
Status save_look(const PackReader& reader, const PackFingerprint& opened, const limner_renderer* r);

}  // namespace limner::rt
