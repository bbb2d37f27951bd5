// GL side of the runtime: uploads a Scene, keeps the object block and the empty-space grid up
// to date, and draws slice or volume frames with one full-screen triangle.
#include "renderer.h"

#include "renderer_flags.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_access.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include "gradient_pass.h"

namespace limner::rt {
namespace {

constexpr float kPi = 3.14159265358979f;
// Adaptive step: at most this many sample distances through samples that cannot contribute.
// At 4, rays grazing the fixture's spheres miss thin caps (VolumeRender.AdaptiveStepMatchesTheFixedStep).
constexpr float kMaxStepFactor = 2.0f;
enum TextureUnit : GLint {
  kUnitVolume,
  kUnitGradient,
  kUnitLabels,
  kUnitTiling,
  kUnitAtlas,
  kUnitTf,
  kUnitValueLut,
  kUnitSkip,
  kUnitBoundary
};

Status check_context() {
  const GLubyte* version = glGetString(GL_VERSION);
  if (!version) return make_error(Errc::gl_error, "no current OpenGL context (create one before the renderer)");
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  while (glGetError() != GL_NO_ERROR) {
  }
  if (major * 10 + minor < 33)
    return make_error(Errc::gl_error, std::string("OpenGL 3.3 core or newer is needed; the current context is ") +
                                          reinterpret_cast<const char*>(version));
  return {};
}

// glm::lookAt, with another up when `up` is parallel to the view direction.
glm::mat4 look_at(Vec3 eye, Vec3 target, Vec3 up) {
  const Vec3 f = glm::normalize(target - eye);
  if (glm::length(glm::cross(f, up)) < 1e-6f) up = std::fabs(f.z) < 0.9f ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
  return glm::lookAt(eye, target, up);
}

Status gl_status(const char* what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return {};
  while (glGetError() != GL_NO_ERROR) {
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "OpenGL error 0x%04x during %s", unsigned(e), what);
  return make_error(e == GL_OUT_OF_MEMORY ? Errc::out_of_memory : Errc::gl_error, buf);
}

// SPEC.md "Texture lookup": q = R A (p - X/2) / r + T/2 for an oblique tiling, else A p / r; the
// shader takes R A as one matrix.
void set_tiling_placement(Program& p, const Scene& s) {
  float axis_scale[3];
  pack::lookup_axis_scale(s.tiling_space, s.spacing.data(), axis_scale);
  float turn[9] = {axis_scale[0], 0, 0, 0, axis_scale[1], 0, 0, 0, axis_scale[2]};
  float pivot[3] = {0, 0, 0}, centre[3] = {0, 0, 0};
  if (s.tiling_oblique) {
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col)  // GL matrices are column-major
        turn[col * 3 + row] = float(pack::oblique_tiling(row, col)) * axis_scale[col];
    for (int a = 0; a < 3; ++a)
      pivot[a] = 0.5f * float(s.dims[size_t(a)]), centre[a] = 0.5f * float(s.tiling_dims[size_t(a)]);
  }
  glUniformMatrix3fv(p.uniform("u_tiling_turn"), 1, GL_FALSE, turn);
  glUniform3fv(p.uniform("u_tiling_pivot"), 1, pivot);
  glUniform3fv(p.uniform("u_tiling_centre"), 1, centre);
}

}  // namespace

Result<std::unique_ptr<Renderer>> Renderer::create(Scene scene, const limner_renderer_options& options) {
  if (auto st = check_context(); !st) return st.error();
  std::unique_ptr<Renderer> r(new Renderer());
  r->scene_ = std::move(scene);
  r->flags_ = options.flags;
  if (options.sample_distance > 0 && std::isfinite(options.sample_distance))
    r->view.sample_distance = std::clamp(options.sample_distance, 0.05f, 8.0f);
  for (const auto& o : r->scene_.objects) {
    limner_object_params p{};
    p.visible = (o.flags & pack::kObjectVisible) ? 1 : 0;
    p.opacity = o.opacity;
    p.render_scale = o.render_scale;
    p.ambient = o.ambient;
    p.diffuse = o.diffuse;
    std::memcpy(p.silhouette_rgb, o.silhouette_rgb, sizeof p.silhouette_rgb);
    p.silhouette_strength = o.silhouette_strength;
    p.cutaway = 1;
    r->params.push_back(p);
  }
  r->set_orbit(60.0f, 25.0f, 1.0f);  // three-quarter view from +x, +y (front right in RAS data)
  r->set_plane_axis(2, 0.5f);
  if (auto st = r->upload(options); !st) return st.error();
  return r;
}

Renderer::~Renderer() {
  GLuint textures[] = {tex_volume_, tex_gradient_,  tex_labels_, tex_tiling_,  tex_atlas_,
                       tex_tf_,     tex_value_lut_, tex_skip_,   tex_boundary_};
  glDeleteTextures(GLsizei(std::size(textures)), textures);
  if (ubo_) glDeleteBuffers(1, &ubo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

Vec3 Renderer::extent() const {
  return {scene_.dims[0] * scene_.spacing[0], scene_.dims[1] * scene_.spacing[1], scene_.dims[2] * scene_.spacing[2]};
}

void Renderer::set_orbit(float yaw_degrees, float pitch_degrees, float distance_scale) {
  const float fov = view.camera.fov_y_degrees > 0 ? view.camera.fov_y_degrees : 30.0f;
  const float radius = 0.5f * glm::length(extent());
  const float distance =
      radius / std::sin(fov * 0.5f * kPi / 180.0f) * 1.02f * (distance_scale > 0 ? distance_scale : 1.0f);
  const float yaw = yaw_degrees * kPi / 180.0f, pitch = std::clamp(pitch_degrees, -89.0f, 89.0f) * kPi / 180.0f;
  const Vec3 dir{std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
  const Vec3 c = center();
  const Vec3 eye = c + dir * distance;
  view.camera = limner_camera{{eye.x, eye.y, eye.z}, {c.x, c.y, c.z}, {0, 0, 1}, fov};
}

void Renderer::set_plane_axis(int axis, float position) {
  const Vec3 e = extent();
  Vec3 p = center();
  Vec3 n{0, 0, 0};
  const float f = std::clamp(position, 0.0f, 1.0f);
  if (axis == 0) {
    p.x = f * e.x;
    n.x = 1;
  } else if (axis == 1) {
    p.y = f * e.y;
    n.y = 1;
  } else {
    p.z = f * e.z;
    n.z = 1;
  }
  view.plane_point = p;
  view.plane_normal = n;
}

GLuint Renderer::make_texture_3d(GLenum internal, GLenum format, GLenum type, const std::array<uint32_t, 3>& dims,
                                 const void* data, bool linear, uint64_t bytes, uint64_t* counter) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_3D, t);
  const GLint filter = linear ? GL_LINEAR : GL_NEAREST;
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTexParameteri(GL_TEXTURE_3D, wrap, GL_CLAMP_TO_EDGE);
  glTexImage3D(GL_TEXTURE_3D, 0, GLint(internal), GLsizei(dims[0]), GLsizei(dims[1]), GLsizei(dims[2]), 0, format, type,
               data);
  if (counter) *counter += bytes;
  return t;
}

// Each voxel array is freed as soon as the GPU has its copy, so the process never holds every
// decoded section and every texture at once (llvmpipe's textures are process memory too); only
// what later updates need stays in scene_.
Status Renderer::upload(const limner_renderer_options& options) {
  Scene& s = scene_;
  GLint max3d = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
  auto fits = [&](const std::array<uint32_t, 3>& d) {
    return d[0] <= uint32_t(max3d) && d[1] <= uint32_t(max3d) && d[2] <= uint32_t(max3d);
  };
  if (!fits(s.dims) || (s.atlas.size() != 0 && (!fits(s.atlas_dims) || !fits(s.tiling_dims))))
    return make_error(
        Errc::gl_error,
        "the volume " + std::to_string(s.dims[0]) + "x" + std::to_string(s.dims[1]) + "x" + std::to_string(s.dims[2]) +
            " (or its tiling or atlas) exceeds this GL's GL_MAX_3D_TEXTURE_SIZE " + std::to_string(max3d) +
            "; bake a smaller level with `limner-bake bake RECIPE " + "--max-dim " + std::to_string(max3d) + "`");
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const uint64_t voxels = s.voxel_count();
  const std::array<uint32_t, 3> one{1, 1, 1};
  const uint8_t zero4[4] = {0, 0, 0, 0};

  // The volume as stored; the shader maps a texel t to the normalised value t * scale + bias.
  const double range = double(s.value_max) - s.value_min;
  if (s.element_type == pack::kElemU8 || s.element_type == pack::kElemU16) {
    const bool u8 = s.element_type == pack::kElemU8;
    auto t = stream_texture_3d(*s.volume_entry, u8 ? GL_R8 : GL_R16, GL_RED, u8 ? GL_UNSIGNED_BYTE : GL_UNSIGNED_SHORT,
                               u8 ? 1 : 2, true, &memory_.volume, {});
    if (!t) return std::move(t).error();
    tex_volume_ = *t;
    value_scale_ = float((u8 ? 255.0 : 65535.0) / range);
    value_bias_ = float((double(s.value_offset) - s.value_min) / range);
  } else {
    tex_volume_ = make_texture_3d(GL_R16, GL_RED, GL_UNSIGNED_SHORT, s.dims, s.volume_norm.data(), true, voxels * 2,
                                  &memory_.volume);
    value_scale_ = 1;
    value_bias_ = 0;
  }
  s.volume_norm = {};
  // Derived gradients wait for the first volume frame (ensure_gradients): slices compute theirs.
  gradients_pending_ = s.gradients_derived;
  if (gradients_pending_) {
    tex_gradient_ = make_texture_3d(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, one, zero4, true, 0, nullptr);
  } else {
    auto t =
        stream_texture_3d(*s.gradients_entry, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, 4, true, &memory_.gradients, {});
    if (!t) return std::move(t).error();
    tex_gradient_ = *t;
  }
  if (auto st = upload_objects_field(); !st) return st;
  if (!s.tiling.empty()) {
    const uint64_t cells = s.tiling.size();
    if (pack::cube_count(s.colours) <= 256) {
      std::vector<uint8_t> t8(s.tiling.begin(), s.tiling.end());
      tex_tiling_ = make_texture_3d(GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, s.tiling_dims, t8.data(), false, cells,
                                    &memory_.tiling);
    } else {
      tex_tiling_ = make_texture_3d(GL_R16UI, GL_RED_INTEGER, GL_UNSIGNED_SHORT, s.tiling_dims, s.tiling.data(), false,
                                    cells * 2, &memory_.tiling);
    }
    tex_atlas_ = make_texture_3d(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, s.atlas_dims, s.atlas.data(), true,
                                 s.atlas.size(), &memory_.atlas);
    s.tiling = {};
    s.atlas = {};
  } else {
    tex_tiling_ = make_texture_3d(GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, one, zero4, false, 1, &memory_.tiling);
    tex_atlas_ = make_texture_3d(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, one, zero4, true, 4, &memory_.atlas);
  }
  // Opacity tables as R16F: filterable everywhere (GLSL ES 3.00 included).
  // 1D tables as a 2D texture (entries x tables): half the filtering work of a 3D lookup.
  if (tf_2d()) {
    tex_tf_ = make_texture_3d(GL_R16F, GL_RED, GL_FLOAT, {s.tf_entries, s.tf_gradient_bins, s.tf_tables}, s.tf.data(),
                              true, s.tf.size() * 2, &memory_.opacity);
  } else {
    glGenTextures(1, &tex_tf_);
    glBindTexture(GL_TEXTURE_2D, tex_tf_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R16F, GLsizei(s.tf_entries), GLsizei(s.tf_tables), 0, GL_RED, GL_FLOAT,
                 s.tf.data());
    memory_.opacity += s.tf.size() * 2;
  }
  glGenTextures(1, &tex_value_lut_);
  glBindTexture(GL_TEXTURE_2D, tex_value_lut_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8UI, kValueLutSize, 1, 0, GL_RED_INTEGER, GL_UNSIGNED_BYTE, s.value_lut.data());
  memory_.bricks += kValueLutSize;

  // The pack's bricks, or coarser ones merged from them (a multiple of the pack's size).
  const uint32_t pack_brick = s.bricks.brick;
  if (options.brick_size != 0 && (options.brick_size % pack_brick != 0 || options.brick_size > pack::kMaxBrickSize))
    return make_error(Errc::invalid_argument, "brick_size " + std::to_string(options.brick_size) +
                                                  " is not a multiple of the pack's brick size " +
                                                  std::to_string(pack_brick) + " up to " +
                                                  std::to_string(pack::kMaxBrickSize));
  bricks_ = options.brick_size == 0 ? s.bricks : merge_bricks(s.bricks, s.dims, options.brick_size / pack_brick);
  std::vector<uint8_t> skip(bricks_.count(), 0);
  tex_skip_ = make_texture_3d(GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, bricks_.dims, skip.data(), false, skip.size(),
                              &memory_.bricks);

  glGenBuffers(1, &ubo_);
  glBindBuffer(GL_UNIFORM_BUFFER, ubo_);
  glBufferData(GL_UNIFORM_BUFFER, sizeof(GpuObjectBlock), nullptr, GL_DYNAMIC_DRAW);
  memory_.objects = sizeof(GpuObjectBlock);
  glGenVertexArrays(1, &vao_);

  // The reader and its entries need not outlive the renderer's creation.
  s.reader = nullptr;
  s.volume_entry = s.labels_entry = s.gradients_entry = nullptr;
  memory_.total = memory_.volume + memory_.gradients + memory_.labels + memory_.tiling + memory_.atlas +
                  memory_.objects + memory_.opacity + memory_.bricks;
  std::set<uint32_t> sets;
  for (const auto& o : s.objects)
    if (o.flags & pack::kObjectHasCubes) sets.insert(o.atlas_set);
  memory_.textured_sets = uint32_t(sets.size());
  memory_.full_textures = uint64_t(sets.size()) * voxels * 4;
  if (auto st = gl_status("texture upload"); !st) return st;

  // The boundary-field lookup is compiled in only for packs that use it: on llvmpipe its mere
  // presence behind a uniform branch slowed every frame of a pack without BNDY (bench/render).
  std::string defines = std::string(tf_2d() ? "#define LIMNER_TF_2D 1\n" : "#define LIMNER_TF_2D 0\n") +
                        (has_boundary_ ? "#define LIMNER_BOUNDARY 1\n" : "#define LIMNER_BOUNDARY 0\n");
  auto define = [&](const char* name, bool on) { defines += std::string("#define ") + name + (on ? " 1\n" : " 0\n"); };
  define("LIMNER_ADAPTIVE_STEP", !(flags_ & LIMNER_RENDERER_FIXED_STEP));
  define("LIMNER_JITTER", !(flags_ & LIMNER_RENDERER_NO_JITTER));
  define("LIMNER_CUBE_CACHE", !(flags_ & LIMNER_RENDERER_NO_LOOKUP_CACHE));
  define("LIMNER_REFINE_ENTRY", !(flags_ & (LIMNER_RENDERER_NO_ENTRY_REFINEMENT | LIMNER_RENDERER_NO_JITTER)));
  if (flags_ & LIMNER_RENDERER_SHADER_GRADIENTS) defines += "#define LIMNER_SHADER_GRADIENTS 1\n";
  defines_ = defines;  // the programs are built on first use: a slice never waits for the volume shader
  return gl_status("texture setup");
}

Status Renderer::ensure_gradients() {
  if (!gradients_pending_ || (flags_ & LIMNER_RENDERER_SHADER_GRADIENTS)) return {};
  const Scene& s = scene_;
  glDeleteTextures(1, &tex_gradient_);
  tex_gradient_ = make_texture_3d(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, s.dims, nullptr, true, 0, nullptr);
  if (auto st = derive_gradients({tex_volume_, tex_gradient_, s.dims, s.spacing, value_scale_, value_bias_}); !st)
    return st;  // still pending: every volume frame reports it rather than shading with an empty texture
  if (auto st = gl_status("deriving the gradients"); !st) return st;
  const uint64_t bytes = s.voxel_count() * 4;
  memory_.gradients = bytes;
  memory_.total += bytes;
  gradients_pending_ = false;
  return {};
}

Status Renderer::ensure_program(Program& program, const char* fragment_stage) {
  if (program.id() != 0) return {};
  if (auto st = program.create("fullscreen.vert", fragment_stage, defines_); !st) return st;
  const GLuint block = glGetUniformBlockIndex(program.id(), "Objects");
  if (block == GL_INVALID_INDEX) return make_error(Errc::gl_error, "shader lacks the Objects uniform block");
  glUniformBlockBinding(program.id(), block, 0);
  return gl_status("shader setup");
}

void Renderer::update_objects() {
  GpuObjectBlock block{};
  std::vector<ObjectActivity> activity(scene_.objects.size());
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    const auto& o = scene_.objects[i];
    const auto& p = params[i];
    GpuObject& g = block.objects[i];
    const float scale = std::isfinite(p.render_scale) && p.render_scale > 0 ? p.render_scale : 1.0f;
    const float opacity = std::isfinite(p.opacity) ? std::max(p.opacity, 0.0f) : 0.0f;
    g.silhouette[0] = p.silhouette_rgb[0];
    g.silhouette[1] = p.silhouette_rgb[1];
    g.silhouette[2] = p.silhouette_rgb[2];
    g.silhouette[3] = std::clamp(p.silhouette_strength, 0.0f, 1.0f);
    g.shading[0] = p.ambient;
    g.shading[1] = p.diffuse;
    g.shading[2] = opacity;
    g.shading[3] = scale;
    g.extra[0] = 1.0f / scale;
    g.extra[1] = (float(o.opacity_tf) + 0.5f) / float(scene_.tf_tables);
    g.extra[2] = float(o.cube_size);
    const bool cubes = (o.flags & pack::kObjectHasCubes) && scene_.atlas_dims[0] != 0;
    g.info[0] = (p.visible ? kGpuVisible : 0) | (cubes ? kGpuHasCubes : 0) | (p.cutaway ? kGpuCutaway : 0);
    g.info[1] = int32_t(o.atlas_set);
    g.info[2] = int32_t(o.cube_size);
    g.info[3] = int32_t(o.opacity_tf);
    activity[i] = {p.visible != 0 && opacity > 0, o.opacity_tf};
  }
  glBindBuffer(GL_UNIFORM_BUFFER, ubo_);
  glBufferSubData(GL_UNIFORM_BUFFER, 0, sizeof block, &block);
  if (scene_.has_value_objects) {  // hidden value-range objects hand their values to the next one
    std::vector<bool> shown(params.size());
    for (size_t i = 0; i < params.size(); ++i) shown[i] = params[i].visible != 0;
    build_value_lut(scene_, &shown);
    glBindTexture(GL_TEXTURE_2D, tex_value_lut_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kValueLutSize, 1, GL_RED_INTEGER, GL_UNSIGNED_BYTE,
                    scene_.value_lut.data());
  }
  // The lowest normalised value any shown object can be opaque at: samples below it are skipped
  // before the object and opacity lookups.
  min_value_ = 1.0f;
  const uint32_t N = scene_.tf_entries, G = scene_.tf_gradient_bins;
  const double range = double(scene_.value_max) - scene_.value_min;
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    if (!activity[i].active) continue;
    const auto& o = scene_.objects[i];
    float lowest = 0.0f;
    if (o.flags & pack::kObjectByValueRange)
      lowest = float(std::clamp((o.value_min - scene_.value_min) / range, 0.0, 1.0));
    for (uint32_t n = 0; n < N; ++n) {
      bool any = false;
      for (uint32_t g = 0; g < G && !any; ++g) any = scene_.tf[(size_t(o.opacity_tf) * G + g) * N + n] > 0;
      if (any) {
        // Linear filtering reaches one entry below the first non-zero one.
        lowest = std::max(lowest, n > 0 ? float(n - 1) / float(N - 1) : 0.0f);
        break;
      }
      if (n + 1 == N) lowest = 1.0f;
    }
    min_value_ = std::min(min_value_, lowest);
  }
  min_value_ = std::max(0.0f, min_value_ - 1.0f / 512.0f);  // margin for value quantisation
  activity_ = std::move(activity);
  skip_dirty_ = true;  // the skip grid is for volume frames only: update_skip_grid makes it when one is drawn
  objects_dirty_ = false;
}

void Renderer::update_skip_grid() {
  std::vector<uint8_t> skip = compute_skip_distances(scene_, bricks_, activity_, scene_.tf);
  if (flags_ & LIMNER_RENDERER_NO_EMPTY_SPACE_SKIPPING) std::fill(skip.begin(), skip.end(), uint8_t(0));
  glBindTexture(GL_TEXTURE_3D, tex_skip_);
  glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, 0, GLsizei(bricks_.dims[0]), GLsizei(bricks_.dims[1]),
                  GLsizei(bricks_.dims[2]), GL_RED_INTEGER, GL_UNSIGNED_BYTE, skip.data());
  skip_dirty_ = false;
}

Status Renderer::set_opacity_table(uint32_t table, const float* values, size_t count) {
  const size_t per_table = size_t(scene_.tf_entries) * scene_.tf_gradient_bins;
  if (table >= scene_.tf_tables)
    return make_error(Errc::invalid_argument, "opacity table " + std::to_string(table) + " does not exist");
  if (!values || count != per_table)
    return make_error(Errc::invalid_argument, "opacity table needs " + std::to_string(per_table) + " values");
  float* dst = scene_.tf.data() + per_table * table;
  for (size_t i = 0; i < count; ++i) dst[i] = std::isfinite(values[i]) ? std::clamp(values[i], 0.0f, 1.0f) : 0.0f;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (tf_2d()) {
    glBindTexture(GL_TEXTURE_3D, tex_tf_);
    glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, GLint(table), GLsizei(scene_.tf_entries), GLsizei(scene_.tf_gradient_bins),
                    1, GL_RED, GL_FLOAT, dst);
  } else {
    glBindTexture(GL_TEXTURE_2D, tex_tf_);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, GLint(table), GLsizei(scene_.tf_entries), 1, GL_RED, GL_FLOAT, dst);
  }
  objects_dirty_ = true;
  return gl_status("opacity table upload");
}

void Renderer::opacity_shape(uint32_t& entries, uint32_t& bins, uint32_t& tables) const {
  entries = scene_.tf_entries;
  bins = scene_.tf_gradient_bins;
  tables = scene_.tf_tables;
}

void Renderer::bind_common(Program& p, Vec3 light_world) {
  const Scene& s = scene_;
  glUseProgram(p.id());
  const GLuint textures[] = {tex_volume_, tex_gradient_, tex_labels_, tex_tiling_, tex_atlas_, tex_tf_};
  const char* names[] = {"u_volume", "u_gradient", "u_labels", "u_tiling", "u_atlas", "u_tf"};
  for (int i = 0; i < 6; ++i) {
    glActiveTexture(GLenum(GL_TEXTURE0 + i));
    glBindTexture(i == kUnitTf && !tf_2d() ? GL_TEXTURE_2D : GL_TEXTURE_3D, textures[i]);
    glUniform1i(p.uniform(names[i]), i);
  }
  glActiveTexture(GL_TEXTURE0 + kUnitValueLut);
  glBindTexture(GL_TEXTURE_2D, tex_value_lut_);
  glUniform1i(p.uniform("u_value_lut"), kUnitValueLut);
  glActiveTexture(GL_TEXTURE0 + kUnitBoundary);
  glBindTexture(GL_TEXTURE_3D, tex_boundary_);
  if (has_boundary_) glUniform1i(p.uniform("u_boundary"), kUnitBoundary);
  glActiveTexture(GL_TEXTURE0 + kUnitSkip);
  glBindTexture(GL_TEXTURE_3D, tex_skip_);
  glUniform1i(p.uniform("u_skip"), kUnitSkip);
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, ubo_);

  glUniform3f(p.uniform("u_dims"), float(s.dims[0]), float(s.dims[1]), float(s.dims[2]));
  glUniform3f(p.uniform("u_inv_dims"), 1.0f / s.dims[0], 1.0f / s.dims[1], 1.0f / s.dims[2]);
  glUniform3f(p.uniform("u_spacing"), s.spacing[0], s.spacing[1], s.spacing[2]);
  glUniform2f(p.uniform("u_value_scale_bias"), value_scale_, value_bias_);
  glUniform1i(p.uniform("u_has_labels"), has_labels_ ? 1 : 0);
  glUniform1i(p.uniform("u_has_value_objects"), s.has_value_objects ? 1 : 0);
  const bool tiled = s.tiling_dims[0] > 0;
  glUniform3i(p.uniform("u_tiling_dims"), tiled ? GLint(s.tiling_dims[0]) : 1, tiled ? GLint(s.tiling_dims[1]) : 1,
              tiled ? GLint(s.tiling_dims[2]) : 1);
  if (tiled)
    glUniform3f(p.uniform("u_inv_atlas_dims"), 1.0f / s.atlas_dims[0], 1.0f / s.atlas_dims[1], 1.0f / s.atlas_dims[2]);
  else
    glUniform3f(p.uniform("u_inv_atlas_dims"), 1, 1, 1);
  set_tiling_placement(p, s);
  glUniform1f(p.uniform("u_slot_size"), float(s.slot_size));
  glUniform1f(p.uniform("u_atlas_gutter"), float(s.atlas_gutter));
  glUniform1i(p.uniform("u_cube_clamp"), s.atlas_gutter == 0 || (flags_ & LIMNER_RENDERER_CLAMP_CUBES) ? 1 : 0);
  glUniform1i(p.uniform("u_layers_per_set"), GLint(s.layers_per_set));
  const float N = float(s.tf_entries), G = float(s.tf_gradient_bins);
  glUniform2f(p.uniform("u_tf_scale_bias"), (N - 1) / N, 0.5f / N);
  if (s.tf_gradient_bins > 1)
    glUniform2f(p.uniform("u_grad_scale_bias"), (G - 1) / G, 0.5f / G);
  else
    glUniform2f(p.uniform("u_grad_scale_bias"), 0.0f, 0.5f);
  const Vec3 l = glm::normalize(light_world);
  glUniform3f(p.uniform("u_light"), l.x, l.y, l.z);
  glUniform4fv(p.uniform("u_background"), 1, view.background.data());
}

Status Renderer::render(int width, int height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    return make_error(Errc::invalid_argument,
                      "render size " + std::to_string(width) + "x" + std::to_string(height) + " outside 1..16384");
  while (glGetError() != GL_NO_ERROR) {
  }
  if (auto st = view.mode == LIMNER_MODE_SLICE ? ensure_program(slice_, "slice.frag")
                                               : ensure_program(volume_, "volume.frag");
      !st)
    return st;
  if (objects_dirty_) update_objects();
  if (skip_dirty_ && view.mode == LIMNER_MODE_VOLUME) update_skip_grid();
  if (view.mode == LIMNER_MODE_VOLUME)
    if (auto st = ensure_gradients(); !st) return st;
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glBindVertexArray(vao_);
  const float aspect = float(width) / float(height);
  const Vec3 ext = extent();

  if (view.mode == LIMNER_MODE_SLICE) {
    const Vec3 n = glm::normalize(view.plane_normal);
    const Vec3 hint = std::fabs(n.z) > 0.9f ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
    Vec3 u = glm::normalize(glm::cross(hint, n));
    Vec3 v = glm::cross(n, u);
    const float rot = view.rotation_degrees * kPi / 180.0f;
    const Vec3 ur = u * std::cos(rot) + v * std::sin(rot), vr = v * std::cos(rot) - u * std::sin(rot);
    u = ur;
    v = vr;
    const Vec3 c0 = center();
    Vec3 c = c0 - n * glm::dot(c0 - view.plane_point, n);
    c = c + u * view.pan_x + v * view.pan_y;
    const float base = 0.5f * std::max({ext.x, ext.y, ext.z}) / std::max(view.zoom, 1e-3f);
    const float half_u = aspect >= 1 ? base * aspect : base, half_v = aspect >= 1 ? base : base / aspect;
    const Vec3 l = view.light_view_relative ? u * view.light.x + v * view.light.y + n * view.light.z : view.light;
    bind_common(slice_, l);
    glUniform3f(slice_.uniform("u_plane_center"), c.x, c.y, c.z);
    glUniform3f(slice_.uniform("u_plane_u"), u.x * half_u, u.y * half_u, u.z * half_u);
    glUniform3f(slice_.uniform("u_plane_v"), v.x * half_v, v.y * half_v, v.z * half_v);
    glUniform1i(slice_.uniform("u_object_ids"), (flags_ & LIMNER_RENDERER_OBJECT_IDS) ? 1 : 0);
  } else {
    const Vec3 eye = glm::make_vec3(view.camera.eye), target = glm::make_vec3(view.camera.target);
    Vec3 up = glm::make_vec3(view.camera.up);
    if (glm::length(up) < 1e-6f) up = {0, 0, 1};
    const float fov = view.camera.fov_y_degrees > 0 ? std::clamp(view.camera.fov_y_degrees, 1.0f, 170.0f) : 30.0f;
    const float radius = 0.5f * glm::length(ext);
    const float distance = glm::length(center() - eye);
    const float near_plane = std::max(distance - 1.5f * radius, 0.01f * radius);
    const float far_plane = distance + 1.5f * radius;
    const glm::mat4 view_m = look_at(eye, target, up);
    const glm::mat4 proj = glm::perspective(fov * kPi / 180.0f, aspect, near_plane, far_plane);
    const glm::mat4 inv = glm::inverse(proj * view_m);
    const Vec3 right(glm::row(view_m, 0)), cam_up(glm::row(view_m, 1)), back(glm::row(view_m, 2));
    const Vec3 l =
        view.light_view_relative ? right * view.light.x + cam_up * view.light.y + back * view.light.z : view.light;
    bind_common(volume_, l);
    glUniformMatrix4fv(volume_.uniform("u_inv_view_proj"), 1, GL_FALSE, glm::value_ptr(inv));
    glUniform1f(volume_.uniform("u_step"), view.sample_distance);
    glUniform1f(volume_.uniform("u_max_step"), view.sample_distance * kMaxStepFactor);
    glUniform3i(volume_.uniform("u_brick_dims"), GLint(bricks_.dims[0]), GLint(bricks_.dims[1]),
                GLint(bricks_.dims[2]));
    glUniform1f(volume_.uniform("u_brick"), float(bricks_.brick));
    glUniform1f(volume_.uniform("u_inv_brick"), 1.0f / float(bricks_.brick));
    glUniform1i(volume_.uniform("u_skipping"), (flags_ & LIMNER_RENDERER_NO_EMPTY_SPACE_SKIPPING) ? 0 : 1);
    glUniform1f(volume_.uniform("u_termination"), (flags_ & LIMNER_RENDERER_NO_EARLY_TERMINATION) ? 2.0f : 0.95f);
    glUniform1f(volume_.uniform("u_min_value"), (flags_ & LIMNER_RENDERER_NO_EMPTY_SPACE_SKIPPING) ? 0.0f : min_value_);
    float planes[LIMNER_MAX_CLIP_PLANES * 4] = {};
    int count = 0;
    const Vec3 sp{scene_.spacing[0], scene_.spacing[1], scene_.spacing[2]};
    for (const auto& cp : view.clips) {
      if (!cp.enabled) continue;
      const Vec3 nn = glm::normalize(cp.normal);
      planes[count * 4 + 0] = nn.x * sp.x;
      planes[count * 4 + 1] = nn.y * sp.y;
      planes[count * 4 + 2] = nn.z * sp.z;
      planes[count * 4 + 3] = -glm::dot(nn, cp.point);
      ++count;
    }
    glUniform4fv(volume_.uniform("u_clip"), LIMNER_MAX_CLIP_PLANES, planes);
    glUniform1i(volume_.uniform("u_clip_count"), count);
    const Vec3 rr = view.ellipsoid_radii;
    glUniform3f(volume_.uniform("u_ellipsoid_scale"), sp.x / rr.x, sp.y / rr.y, sp.z / rr.z);
    glUniform3f(volume_.uniform("u_ellipsoid_offset"), view.ellipsoid_center.x / rr.x, view.ellipsoid_center.y / rr.y,
                view.ellipsoid_center.z / rr.z);
    glUniform1f(volume_.uniform("u_ellipsoid_falloff"), std::max(view.ellipsoid_falloff, 1e-4f));
    glUniform1i(volume_.uniform("u_ellipsoid"), view.ellipsoid_enabled ? 1 : 0);
  }
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  return gl_status("render");
}

}  // namespace limner::rt
