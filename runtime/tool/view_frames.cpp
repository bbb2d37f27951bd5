// limner-play view's progressive frames: previews while the view moves, the benchmark's orbit
// (view_app.h).
#include "view_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "limner/exit_codes.h"
#include "play_common.h"

namespace limner::play::viewer {

limner_status render_preview(App& a, Progressive& prog, Framebuffer& preview, Framebuffer& full, int w, int h) {
  const int pw = std::max(1, int(w * prog.scale + 0.5)), ph = std::max(1, int(h * prog.scale + 0.5));
  preview.resize(pw, ph);
  glBindFramebuffer(GL_FRAMEBUFFER, preview.fbo);
  const double t0 = glfwGetTime();
  limner_set_sample_distance(a.r, a.sample_distance * 2);
  limner_status st = limner_render(a.r, pw, ph);
  limner_set_sample_distance(a.r, a.sample_distance);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, preview.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, full.fbo);
  glBlitFramebuffer(0, 0, pw, ph, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glFinish();
  prog.last_seconds = glfwGetTime() - t0;
  // Cost goes with the pixel count: aim the next preview at kPreviewSeconds.
  const double ideal = prog.scale * std::sqrt(kPreviewSeconds / std::max(prog.last_seconds, 1e-4));
  prog.scale = std::clamp(0.5 * prog.scale + 0.5 * ideal, kMinPreviewScale, 1.0);
  prog.last_change = glfwGetTime();
  prog.pending_full = true;
  return st;
}

void benchmark_step(App& a, int frame, int frames) {
  if (frame == 0 || frame >= frames) return;  // frame 0: the full first frame; the last: settle
  if (a.mode == LIMNER_MODE_VOLUME)
    a.yaw += 360.0f / float(frames), apply_camera(a);
  else
    a.plane_pos = 0.2f + 0.6f * float(frame) / float(frames), apply_plane(a);
  a.dirty = true;
}

}  // namespace limner::play::viewer
