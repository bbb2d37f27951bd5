// The GL renderer behind the C API: owns the textures, programs and view state.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "gl.h"
#include "gpu_layout.h"
#include "limner/limner.h"
#include "precompute.h"
#include "scene.h"
#include "shader_program.h"

#include <glm/vec3.hpp>

namespace limner::rt {

using Vec3 = glm::vec3;  // default-constructed uninitialised: every member below says its value

struct ClipPlane {
  Vec3 point{0}, normal{0};
  bool enabled = false;
};

struct ViewState {
  limner_mode mode = LIMNER_MODE_VOLUME;
  limner_camera camera{};
  Vec3 plane_point{0}, plane_normal{0, 0, 1};
  float pan_x = 0, pan_y = 0, zoom = 1, rotation_degrees = 0;
  float sample_distance = 0.5f;
  Vec3 light{-0.4f, 0.6f, 1.0f};
  bool light_view_relative = true;
  std::array<float, 4> background{0, 0, 0, 1};
  std::array<ClipPlane, LIMNER_MAX_CLIP_PLANES> clips{};
  Vec3 ellipsoid_center{0}, ellipsoid_radii{1, 1, 1};
  float ellipsoid_falloff = 0.2f;
  bool ellipsoid_enabled = false;
};

// A second per-voxel section read in step with the one streamed into a texture (renderer_voxels.cpp).
struct SlabCompanion {
  const pack::SectionEntry* entry = nullptr;
  uint32_t voxel_bytes = 1;
};

class Renderer {
 public:
  // Needs a current GL 3.3+ context. Keeps only what later updates need of `scene`.
  static Result<std::unique_ptr<Renderer>> create(Scene scene, const limner_renderer_options& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  ViewState view;
  std::vector<limner_object_params> params;  // per object, edited through the C API
  void mark_objects_dirty() { objects_dirty_ = true; }

  Status set_opacity_table(uint32_t table, const float* values, size_t count);
  void opacity_shape(uint32_t& entries, uint32_t& bins, uint32_t& tables) const;
  std::span<const float> opacity_table(uint32_t table) const {  // table < tables
    const size_t n = size_t(scene_.tf_entries) * scene_.tf_gradient_bins;
    return {scene_.tf.data() + n * table, n};
  }
  Status render(int width, int height);
  limner_memory_report memory() const { return memory_; }

  // Volume geometry (world mm).
  Vec3 extent() const;
  Vec3 center() const { return extent() * 0.5f; }
  void set_orbit(float yaw_degrees, float pitch_degrees, float distance_scale);
  void set_plane_axis(int axis, float position);
  const Scene& scene_info() const { return scene_; }  // geometry and objects (voxel arrays freed)

 private:
  Renderer() = default;
  Status upload(const limner_renderer_options& options);
  void update_objects();
  void update_skip_grid();  // skip distances from BRCK and activity_; before a volume frame
  bool tf_2d() const { return scene_.tf_gradient_bins > 1; }  // value x gradient tables
  void bind_common(Program& program, Vec3 light_world);
  Status ensure_program(Program& program, const char* fragment_stage);
  Status ensure_gradients();  // derives the gradient texture before the first volume frame
  GLuint make_texture_3d(GLenum internal, GLenum format, GLenum type, const std::array<uint32_t, 3>& dims,
                         const void* data, bool linear, uint64_t bytes, uint64_t* counter);
  // renderer_voxels.cpp: a per-voxel section streamed into a new texture of the volume's dims.
  // With a companion (a second section read in step, slab for slab, on its own thread), `check`
  // sees both slabs, then the first voxel of the slab, before the upload.
  using SlabCheck = std::function<Status(std::span<const std::byte> slab, std::span<const std::byte> companion,
                                         uint64_t first_voxel)>;
  Result<GLuint> stream_texture_3d(const pack::SectionEntry& entry, GLenum internal, GLenum format, GLenum type,
                                   uint32_t voxel_bytes, bool linear, uint64_t* counter, const SlabCheck& check,
                                   SlabCompanion companion = {});
  Status upload_objects_field();           // LABL or BNDY, each checked against the other
  Error pack_error(const Error& e) const;  // named with the pack's path, as load_scene's errors are

  Scene scene_;
  BrickGrid bricks_;
  uint32_t flags_ = 0;
  bool objects_dirty_ = true;
  bool skip_dirty_ = true;                // the skip grid lags activity_ (see update_skip_grid)
  std::vector<ObjectActivity> activity_;  // per object, as update_objects last found it
  bool has_labels_ = false;
  bool has_boundary_ = false;       // BNDY uploaded: smooth object outlines
  bool gradients_pending_ = false;  // SVOL says derived, and no volume frame has needed them yet
  float value_scale_ = 1, value_bias_ = 0;
  float min_value_ = 0;

  Program slice_, volume_;  // built by ensure_program on first use
  std::string defines_;     // their #defines, fixed at upload
  GLuint vao_ = 0, ubo_ = 0;
  GLuint tex_volume_ = 0, tex_gradient_ = 0, tex_labels_ = 0, tex_tiling_ = 0, tex_atlas_ = 0, tex_tf_ = 0,
         tex_value_lut_ = 0, tex_skip_ = 0, tex_boundary_ = 0;
  limner_memory_report memory_{};
};

}  // namespace limner::rt
