#include "octaray/gl/renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "frame_params.hpp"
#include "gl/debug_output.hpp"
#include "gl/gl_object.hpp"
#include "gl/gl_state.hpp"
#include "gl/gpu_timeline.hpp"
#include "gl/hit_record.hpp"
#include "gl/node_pages.hpp"
#include "gl/node_pool.hpp"
#include "gl/reproject_params.hpp"
#include "gl/shader_program.hpp"
#include "octaray/log.hpp"
#include "world_draw.hpp"

namespace octaray::gl {
namespace {

// Everything a later pass, a host pass or a readback may do with the frame.
constexpr GLbitfield k_after_raycast = GL_TEXTURE_FETCH_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT |
                                       GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT |
                                       GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT;

// Where a frame goes: a level-0 2D texture image.
struct Target {
  GLuint texture = 0;
  GLenum format = GL_RGBA16F;
  int width = 0, height = 0;
};

std::string raycast_defines(const RendererDesc& d) {
  return std::string("#define OCTARAY_GPU_STATS ") + (d.gpu_stats ? "1" : "0") + "\n#define OCTARAY_WRITE_HITS " +
         (d.write_hits ? "1" : "0") + "\n";
}

std::string stats_define(const RendererDesc& d) { return std::string("#define OCTARAY_GPU_STATS ") + (d.gpu_stats ? "1\n" : "0\n"); }

// read_color() reads the frame in bands of at most this many bytes.
constexpr std::size_t k_read_band_bytes = std::size_t{1} << 22;

std::string present_defines() { return "#define OCTARAY_PRESENT_UNIT " + std::to_string(k_present_unit) + "\n"; }

std::uint64_t texel_bytes(GLenum format) {
  return format == GL_RGBA32F ? 16u : format == GL_RGBA16F ? 8u : 4u;
}

std::uint64_t pixel_count(int width, int height) {
  return static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
}

std::string hex(GLenum value) {
  char text[16];
  std::snprintf(text, sizeof text, "%04X", static_cast<unsigned>(value));
  return text;
}

GLuint group_count(int pixels, int group) { return static_cast<GLuint>((pixels + group - 1) / group); }

Result<Target> host_target(GLuint texture) {
  std::string name = "render_to_texture: texture " + std::to_string(texture);
  if (texture == 0 || !glIsTexture(texture)) return Error{name + " is not a texture"};
  GLint target = 0, format = 0, width = 0, height = 0;
  glGetTextureParameteriv(texture, GL_TEXTURE_TARGET, &target);
  if (target != GL_TEXTURE_2D) return Error{name + " is not a GL_TEXTURE_2D"};
  glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_INTERNAL_FORMAT, &format);
  glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_WIDTH, &width);
  glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_HEIGHT, &height);
  if (format != GL_RGBA8 && format != GL_RGBA16F && format != GL_RGBA32F) {
    return Error{name + " must be GL_RGBA8, GL_RGBA16F or GL_RGBA32F"};
  }
  if (width < 1 || height < 1) return Error{name + " has no level 0 image"};
  return Target{texture, static_cast<GLenum>(format), width, height};
}

// Whether the latest frame's texture still holds it: a host may delete or
// reallocate a texture it rendered into (reading it then read garbage, with
// a GL error).
Status check_latest(const Target& t, const char* what) {
  if (!t.texture) return Error{std::string(what) + ": nothing rendered yet"};
  if (!glIsTexture(t.texture)) {
    return Error{std::string(what) + ": texture " + std::to_string(t.texture) + " of the latest frame was deleted"};
  }
  GLint width = 0, height = 0;
  glGetTextureLevelParameteriv(t.texture, 0, GL_TEXTURE_WIDTH, &width);
  glGetTextureLevelParameteriv(t.texture, 0, GL_TEXTURE_HEIGHT, &height);
  if (width != t.width || height != t.height) {
    return Error{std::string(what) + ": texture " + std::to_string(t.texture) + " changed size since the latest frame"};
  }
  return {};
}

// The instance handle index a world frame's hit record names.
std::uint32_t record_instance(const HitRecord& r) { return static_cast<std::uint32_t>(r.face) >> 2; }

// The public record of a pixel, through the same function the CPU uses.
PixelHit to_pixel_hit(const FrameSetup& setup, const HitRecord& r, int x, int y) {
  shader::TraceHit h;
  h.hit = r.level >= 0;
  h.payload = r.payload;
  h.t = r.t;
  h.cell = glm::ivec3(r.cell[0], r.cell[1], r.cell[2]);
  h.level = h.hit ? r.level : 0;
  h.face = (r.face & 3) - 1;
  h.iterations = r.iterations;
  h.lod_cut = false;
  return make_pixel_hit(setup, h, shader::frame_camera_ray(setup.params, {x, y}), x, y);
}

}  // namespace

// A buffer that grows: reallocated (contents dropped) when more is needed.
struct GrowingBuffer {
  GlObject buffer;
  std::uint64_t bytes = 0;
  void reserve(std::uint64_t wanted, const char* name) {
    wanted = std::max<std::uint64_t>(wanted, 16);
    if (wanted <= bytes) return;
    buffer = make_buffer();
    glNamedBufferStorage(buffer.id(), static_cast<GLsizeiptr>(wanted), nullptr, GL_DYNAMIC_STORAGE_BIT);
    label(GL_BUFFER, buffer.id(), name);
    bytes = wanted;
  }
};

// The colour-relevant settings of a frame: reprojected colours are only
// reused while these stay the same.
bool same_shading(const RenderSettings& a, const RenderSettings& b) {
  return a.mode == b.mode && a.lod_bias == b.lod_bias && a.max_iterations == b.max_iterations && a.shadows == b.shadows &&
         a.sun_direction == b.sun_direction && a.sun_color == b.sun_color && a.ambient == b.ambient &&
         a.roughness == b.roughness && a.exposure == b.exposure;
}

glm::vec3 xyz(glm::vec4 v) { return {v.x, v.y, v.z}; }

// View depth of p is dot(p - origin, depth_axis) for every ray of the frame.
glm::vec3 depth_axis(const shader::FrameParams& f) {
  glm::vec3 m = glm::cross(xyz(f.cam_right), xyz(f.cam_up));
  return m / glm::dot(xyz(f.cam_forward), m);
}

// What one frame needs to know about the one before it.
struct PreviousFrame {
  FrameSetup setup;
  RenderSettings settings;
  glm::mat4 world_from_volume{1.0f};
  std::uint64_t generation = 0;
};

// What one world frame drew of an instance (by handle index), so the next
// frame of the same view can keep every pixel no change can reach.
struct InstanceShown {
  std::uint64_t revision = 0;  // 0: not drawn
  glm::mat4 world_from_grid{1.0f};
  glm::ivec4 rect{0};
};

struct PreviousWorld {
  bool valid = false;
  std::uint32_t world = 0;
  GLuint texture = 0;
  int width = 0, height = 0;
  shader::FrameParams frame{};
  RenderSettings settings;
  std::vector<InstanceShown> shown;
};

// More changed rectangles than this: the frame is cast whole.
constexpr std::size_t k_max_changed = 256;

struct Renderer::Impl {
  Impl(const RendererDesc& d, ShaderProgram raycast_program, ShaderProgram present_program, ShaderProgram beam_program,
       ShaderProgram splat_depth_program, ShaderProgram splat_pick_program, ShaderProgram world_program);

  Result<Target> own_target(int width, int height);
  void reserve_hits(std::uint64_t pixels);
  RenderSettings fit_history(const RenderSettings& settings, int width, int height);
  void fit_beam(shader::FrameParams& f, int width, int height);
  void raycast(const Target& target, const FrameSetup& frame, const RenderSettings& requested,
               const VolumeTransform& transform);
  Status raycast_world(const Target& target, const World& world, const RenderSettings& settings);
  bool find_changes(const Target& target, const World& world, const RenderSettings& settings);
  void bind_outputs(std::uint64_t pixels);
  void dispatch_pixels(const ShaderProgram& program, const Target& target);
  ReprojectParams reproject_params(const FrameSetup& frame, const RenderSettings& settings, bool use_history) const;
  std::uint64_t frame_bytes() const;

  RendererDesc desc;
  ShaderProgram raycast_program, present_program, beam_program, splat_depth_program, splat_pick_program, world_program;
  GpuTimeline timeline;
  GlObject frame_ubo = make_buffer(), reproject_ubo = make_buffer(), vertex_array = make_vertex_array(),
           sampler = make_sampler();
  NodePages nodes;                // the uploaded tree's words
  // Shaders that read the storage pages, and the buffer textures, each made
  // by the first upload that needs them (a page test per node word costs, so
  // one page keeps the plain shaders).
  struct PagedShaders {
    ShaderProgram raycast, beam;
  };
  std::optional<PagedShaders> storage_paged, texture_paged;
  GlObject hits, own_color;
  GrowingBuffer beam, splat, history[2];
  int history_in = 0;                 // history[history_in] holds the previous frame's samples
  std::uint64_t refresh_clock = 0;    // reprojecting frames so far: picks the rolling refresh's phase
  std::optional<PreviousFrame> previous;  // set when the previous frame wrote its samples
  std::uint64_t generation = 1;       // bumped by upload, update_range and invalidate_history
  std::optional<SvoHeader> svo;   // of the uploaded tree
  std::uint64_t hit_capacity = 0;  // records the hit buffer holds
  bool hits_complete = false;      // the latest frame's records all fit the block limit (else some were not written)
  std::uint64_t history_refused = 0;  // pixels of the frame size last cast whole for want of history space (logged)
  std::uint64_t beam_refused = 0;     // the frame size and tile last drawn without the beam for want of space (logged)
  Target own{};                   // the owned colour texture
  Target latest{};                // the latest frame's target
  std::optional<FrameSetup> setup;  // the latest frame's parameters
  // World renders: the node pool, the draw list (kept for read_hits, reused
  // frame to frame without allocating) and its instance buffer.
  NodePool pool;
  WorldDraw draw;
  GrowingBuffer instances, tiles, culls, changed_buffer;
  PoolFigures pool_figures;
  PreviousWorld previous_world;
  std::vector<InstanceShown> shown;     // this frame's, swapped into previous_world
  std::vector<glm::ivec4> changed;      // rectangles to cast again
  bool latest_is_world = false;
  bool draw_stale = false;  // a world render failed after rewriting `draw`: read_hits cannot decode the latest frame
};

Renderer::Impl::Impl(const RendererDesc& d, ShaderProgram raycast_p, ShaderProgram present_p, ShaderProgram beam_p,
                     ShaderProgram splat_depth_p, ShaderProgram splat_pick_p, ShaderProgram world_p)
    : desc(d), raycast_program(std::move(raycast_p)), present_program(std::move(present_p)),
      beam_program(std::move(beam_p)), splat_depth_program(std::move(splat_depth_p)),
      splat_pick_program(std::move(splat_pick_p)), world_program(std::move(world_p)), timeline(d.gpu_timers, d.gpu_stats),
      nodes(d) {
  glNamedBufferStorage(frame_ubo.id(), sizeof(shader::FrameParams), nullptr, GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(reproject_ubo.id(), sizeof(ReprojectParams), nullptr, GL_DYNAMIC_STORAGE_BIT);
  label(GL_BUFFER, reproject_ubo.id(), "octaray reprojection");
  label(GL_BUFFER, frame_ubo.id(), "octaray frame");
  label(GL_VERTEX_ARRAY, vertex_array.id(), "octaray present");
  label(GL_SAMPLER, sampler.id(), "octaray present");
  glSamplerParameteri(sampler.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glSamplerParameteri(sampler.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glSamplerParameteri(sampler.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

// The renderer's own colour texture at this size: an Error where the GPU
// cannot hold it (GL_MAX_TEXTURE_SIZE, or its memory: glTextureStorage2D
// then leaves the texture without storage, and the frame would go nowhere).
Result<Target> Renderer::Impl::own_target(int width, int height) {
  GLenum format = desc.color_format == ColorFormat::rgba32f ? GL_RGBA32F : GL_RGBA16F;
  if (own.texture && own.width == width && own.height == height) return own;
  std::string size = std::to_string(width) + "x" + std::to_string(height);
  GLint max_side = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_side);
  if (width > max_side || height > max_side) {
    return Error{"a " + size + " frame is larger than this GPU's textures (GL_MAX_TEXTURE_SIZE " + std::to_string(max_side) + ")"};
  }
  own = {};
  own_color = make_texture(GL_TEXTURE_2D);  // immutable storage: a new size is a new texture
  glTextureStorage2D(own_color.id(), 1, format, width, height);
  GLint stored = 0;
  glGetTextureParameteriv(own_color.id(), GL_TEXTURE_IMMUTABLE_FORMAT, &stored);
  if (!stored) {
    own_color = {};
    return Error{"the GPU cannot allocate a " + size + " colour target (out of memory)"};
  }
  label(GL_TEXTURE, own_color.id(), "octaray color");
  own = Target{own_color.id(), format, width, height};
  return own;
}

// Records for `pixels`, but never more than one storage block holds: the
// pixels past it write none (raycast.comp checks the bound range).
void Renderer::Impl::reserve_hits(std::uint64_t pixels) {
  pixels = std::max<std::uint64_t>(std::min<std::uint64_t>(pixels, nodes.block_limit() / sizeof(HitRecord)), 1);  // a buffer is never empty
  if (pixels <= hit_capacity) return;
  hits = make_buffer();
  glNamedBufferStorage(hits.id(), static_cast<GLsizeiptr>(pixels * sizeof(HitRecord)), nullptr, 0);
  label(GL_BUFFER, hits.id(), "octaray hits");
  hit_capacity = pixels;
}

ReprojectParams Renderer::Impl::reproject_params(const FrameSetup& frame, const RenderSettings& settings,
                                                 bool use_history) const {
  const shader::FrameParams& f = frame.params;
  ReprojectParams rp{};
  glm::mat3 basis(xyz(f.cam_forward), xyz(f.cam_right), xyz(f.cam_up));  // columns
  glm::mat3 inv = glm::inverse(basis);
  rp.view_t = {inv[0][0], inv[1][0], inv[2][0], 0.0f};
  rp.view_a = {inv[0][1], inv[1][1], inv[2][1], 0.0f};
  rp.view_b = {inv[0][2], inv[1][2], inv[2][2], 0.0f};
  rp.origin = glm::vec4(xyz(f.cam_origin), 1.0f);
  rp.prev_origin = glm::vec4(xyz(f.cam_origin), settings.depth_tolerance);
  rp.image = {f.image.x, f.image.y, 0, 0};
  rp.flags = {0, 0, settings.reprojection ? 1 : 0, settings.refresh_period};
  if (settings.refresh_period > 0) rp.refresh.x = static_cast<int>(refresh_clock % static_cast<std::uint64_t>(settings.refresh_period));
  if (use_history) {
    const shader::FrameParams& p = previous->setup.params;
    float angle = 2.0f * frame.tan_half_y / static_cast<float>(f.image.y);
    float prev_angle = 2.0f * previous->setup.tan_half_y / static_cast<float>(p.image.y);
    rp.origin.w = prev_angle / angle;
    rp.prev_origin = glm::vec4(xyz(p.cam_origin), settings.depth_tolerance);
    rp.prev_depth = glm::vec4(depth_axis(p), settings.reprojection_verify ? 1.0f : 0.0f);
    rp.image.z = p.image.x;
    rp.image.w = p.image.y;
    rp.flags.x = 1;
    bool still = p.cam_origin == f.cam_origin && p.cam_forward == f.cam_forward && p.cam_right == f.cam_right &&
                 p.cam_up == f.cam_up && p.image == f.image;
    rp.flags.y = still ? 0 : 1;
    // The same origin, near and far planes: a sample on this very ray was
    // cast along the same segment (a moved camera's has a new stretch).
    rp.refresh.y = p.cam_origin == f.cam_origin && p.cam_forward.w == f.cam_forward.w ? 1 : 0;
  }
  return rp;
}

// The settings a width x height frame runs with: reprojection off where its
// history records would not fit one storage block (logged once per size).
RenderSettings Renderer::Impl::fit_history(const RenderSettings& settings, int width, int height) {
  std::uint64_t pixels = pixel_count(width, height), bytes = pixels * sizeof(HistoryRecord);
  if (!settings.reprojection || bytes <= nodes.block_limit()) return settings;
  if (history_refused != pixels) {
    log(LogLevel::warning, "render: reprojection is off for " + std::to_string(width) + "x" + std::to_string(height) +
                               " frames: their history needs " + nodes.over_block_limit(bytes));
  }
  history_refused = pixels;
  RenderSettings fitted = settings;
  fitted.reprojection = false;
  return fitted;
}

// The beam pre-pass off where its tile records would not fit one storage
// block (a tile of 1 pixel at 810x810 on llvmpipe; logged once per size).
void Renderer::Impl::fit_beam(shader::FrameParams& f, int width, int height) {
  int tile = f.svo_grid.z;
  if (tile <= 0) return;
  std::uint64_t bytes = std::uint64_t{OCTARAY_BEAM_TILE_BYTES} * group_count(width, tile) * group_count(height, tile);
  if (bytes <= nodes.block_limit()) return;
  std::uint64_t key = pixel_count(width, height) * 64 + static_cast<std::uint64_t>(tile);
  if (beam_refused != key) {
    log(LogLevel::warning, "render: the beam pre-pass is off for " + std::to_string(width) + "x" + std::to_string(height) +
                               " frames in tiles of " + std::to_string(tile) + ": its tiles need " +
                               nodes.over_block_limit(bytes));
  }
  beam_refused = key;
  f.svo_grid.z = 0;
}

void Renderer::Impl::raycast(const Target& target, const FrameSetup& frame, const RenderSettings& requested,
                             const VolumeTransform& transform) {
  const RenderSettings settings = fit_history(requested, target.width, target.height);
  std::uint64_t pixels = pixel_count(target.width, target.height);
  if (desc.write_hits) reserve_hits(pixels);
  shader::FrameParams f = frame.params;
  fit_beam(f, target.width, target.height);
  bool use_history = settings.reprojection && previous && previous->generation == generation &&
                     previous->world_from_volume == transform.world_from_volume &&
                     same_shading(previous->settings, settings);
  int tile = f.svo_grid.z;
  GLuint tiles_x = tile > 0 ? group_count(target.width, tile) : 1, tiles_y = tile > 0 ? group_count(target.height, tile) : 1;
  beam.reserve(std::uint64_t{OCTARAY_BEAM_TILE_BYTES} * tiles_x * tiles_y, "octaray beam");
  splat.reserve(use_history ? 8 * pixels : 16, "octaray reprojection splat");
  int history_out = 1 - history_in;
  history[history_out].reserve(settings.reprojection ? pixels * sizeof(HistoryRecord) : 16, "octaray history");
  history[history_in].reserve(16, "octaray history");
  ReprojectParams rp = reproject_params(frame, settings, use_history);

  ScopedGlState saved(k_compute_state | (nodes.paging().textures ? k_node_texture_state : 0u));
  DebugGroup group("octaray raycast");
  timeline.begin_frame(pixels);
  glNamedBufferSubData(frame_ubo.id(), 0, sizeof(shader::FrameParams), &f);
  glNamedBufferSubData(reproject_ubo.id(), 0, sizeof(ReprojectParams), &rp);
  glBindBufferBase(GL_UNIFORM_BUFFER, OCTARAY_BINDING_FRAME, frame_ubo.id());
  glBindBufferBase(GL_UNIFORM_BUFFER, OCTARAY_BINDING_REPROJECT_PARAMS, reproject_ubo.id());
  const PagedShaders* paged = !nodes.paged() ? nullptr : nodes.paging().textures ? &*texture_paged : &*storage_paged;
  nodes.bind();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_BEAM, beam.buffer.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_REPROJECT, splat.buffer.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_HISTORY_IN, history[history_in].buffer.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_HISTORY_OUT, history[history_out].buffer.id());
  bind_outputs(pixels);

  if (tile > 0) {
    timeline.stamp(GpuPass::beam, false);
    glUseProgram(paged ? paged->beam.id() : beam_program.id());
    glDispatchCompute(group_count(static_cast<int>(tiles_x), 8), group_count(static_cast<int>(tiles_y), 8), 1);
    timeline.stamp(GpuPass::beam, true);
  }
  if (use_history) {
    timeline.stamp(GpuPass::reproject, false);
    const std::uint32_t none = 0xFFFFFFFFu, zero = 0;
    glClearNamedBufferSubData(splat.buffer.id(), GL_R32UI, 0, static_cast<GLsizeiptr>(4 * pixels), GL_RED_INTEGER,
                              GL_UNSIGNED_INT, &none);
    glClearNamedBufferSubData(splat.buffer.id(), GL_R32UI, static_cast<GLintptr>(4 * pixels),
                              static_cast<GLsizeiptr>(4 * pixels), GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    GLuint gx = group_count(rp.image.z, 8), gy = group_count(rp.image.w, 8);
    glUseProgram(splat_depth_program.id());
    glDispatchCompute(gx, gy, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glUseProgram(splat_pick_program.id());
    glDispatchCompute(gx, gy, 1);
    timeline.stamp(GpuPass::reproject, true);
  }
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
  dispatch_pixels(paged ? paged->raycast : raycast_program, target);
  latest_is_world = false;
  previous_world.valid = false;  // the target no longer holds a world frame
  setup = frame;
  if (settings.reprojection) {
    refresh_clock += 1;
    history_in = history_out;
    previous = PreviousFrame{frame, settings, transform.world_from_volume, generation};
  } else {
    previous.reset();
  }
}

// The hit records and counters a pixel pass writes.
void Renderer::Impl::bind_outputs(std::uint64_t pixels) {
  if (desc.write_hits) {
    hits_complete = pixels <= hit_capacity;
    glBindBufferRange(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_HITS, hits.id(), 0,
                      static_cast<GLsizeiptr>(std::min(pixels, hit_capacity) * sizeof(HitRecord)));
  }
  if (desc.gpu_stats) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_STATS, timeline.counter_buffer());
}

// One invocation per pixel of `target`, timed as the raycast pass; closes the frame.
void Renderer::Impl::dispatch_pixels(const ShaderProgram& program, const Target& target) {
  glUseProgram(program.id());
  glBindImageTexture(OCTARAY_IMAGE_COLOR, target.texture, 0, GL_FALSE, 0, GL_WRITE_ONLY, target.format);
  timeline.stamp(GpuPass::raycast, false);
  glDispatchCompute(group_count(target.width, OCTARAY_WORKGROUP_X), group_count(target.height, OCTARAY_WORKGROUP_Y), 1);
  timeline.stamp(GpuPass::raycast, true);
  glMemoryBarrier(k_after_raycast);
  timeline.close_frame();
  latest = target;
}

// Whether the previous world frame may be kept outside `changed`: the same
// world, target, camera and shading, and no shadow ray that a change could
// reach. Fills `shown` and `changed` (old and new rectangles of every
// instance added, removed, moved or given a new tree).
bool Renderer::Impl::find_changes(const Target& target, const World& world, const RenderSettings& settings) {
  shown.assign(world.instance_slots().size(), InstanceShown{});
  for (const shader::InstanceParams& p : draw.params) {
    shown[p.nodes.z] = {draw.entries[static_cast<std::size_t>(&p - draw.params.data())].volume->revision, p.world_from_grid,
                        p.rect};
  }
  changed.clear();
  const PreviousWorld& pw = previous_world;
  bool same_view = settings.reprojection && pw.valid && pw.world == world.id() && pw.texture == target.texture &&
                   pw.width == target.width && pw.height == target.height &&
                   std::memcmp(&pw.frame, &draw.world.params, sizeof(shader::FrameParams)) == 0 &&
                   same_shading(pw.settings, settings);
  if (!same_view) return false;
  std::size_t n = std::max(shown.size(), pw.shown.size());
  for (std::size_t k = 0; k < n; ++k) {
    InstanceShown a = k < pw.shown.size() ? pw.shown[k] : InstanceShown{};
    InstanceShown b = k < shown.size() ? shown[k] : InstanceShown{};
    if (a.revision == b.revision && (a.revision == 0 || (a.world_from_grid == b.world_from_grid && a.rect == b.rect))) continue;
    if (a.revision) changed.push_back(a.rect);
    if (b.revision) changed.push_back(b.rect);
  }
  if (changed.size() > k_max_changed) return false;
  return !(settings.shadows && !changed.empty());  // shadow rays test every instance
}

Status Renderer::Impl::raycast_world(const Target& target, const World& world, const RenderSettings& settings) {
  pool_figures = pool.prepare(world, draw, desc.upload_budget_bytes);
  // The frame's instance buffers, like the node pool, within one storage block each.
  std::size_t n_drawn = std::max<std::size_t>(draw.params.size(), 1);
  const std::pair<const char*, std::uint64_t> buffers[] = {
      {"instance parameters", n_drawn * sizeof(shader::InstanceParams)},
      {"instance bounds", n_drawn * sizeof(shader::InstanceCull)},
      {"screen-tile lists", draw.tiles.size() * 4ull}};
  for (const auto& [what, bytes] : buffers) {
    if (bytes > nodes.block_limit()) {
      previous_world.valid = false;
      return Error{std::string("the world's ") + what + " need " + nodes.over_block_limit(bytes) + ": draw fewer "
                   "instances or a smaller image"};
    }
  }
  bool keep = find_changes(target, world, settings);
  std::uint64_t pixels = pixel_count(target.width, target.height);
  if (desc.write_hits) reserve_hits(pixels);
  std::size_t n = draw.params.size();
  instances.reserve(std::max<std::size_t>(n, 1) * sizeof(shader::InstanceParams), "octaray instances");
  tiles.reserve(draw.tiles.size() * 4, "octaray instance tiles");
  culls.reserve(std::max<std::size_t>(n, 1) * sizeof(shader::InstanceCull), "octaray instance bounds");
  changed_buffer.reserve(std::max<std::size_t>(changed.size(), 1) * sizeof(glm::ivec4), "octaray changed rectangles");
  shader::FrameParams f = draw.world.params;
  f.svo_root.x = static_cast<int>(n);
  f.svo_root.y = keep ? 1 : 0;
  f.svo_root.z = keep ? static_cast<int>(changed.size()) : 0;

  ScopedGlState saved(k_compute_state);
  DebugGroup group("octaray world raycast");
  timeline.begin_frame(pixels);
  glNamedBufferSubData(frame_ubo.id(), 0, sizeof(shader::FrameParams), &f);
  if (n > 0) {
    glNamedBufferSubData(instances.buffer.id(), 0, static_cast<GLsizeiptr>(n * sizeof(shader::InstanceParams)),
                         draw.params.data());
    glNamedBufferSubData(culls.buffer.id(), 0, static_cast<GLsizeiptr>(n * sizeof(shader::InstanceCull)), draw.culls.data());
  }
  glNamedBufferSubData(tiles.buffer.id(), 0, static_cast<GLsizeiptr>(draw.tiles.size() * 4), draw.tiles.data());
  if (keep && !changed.empty()) {
    glNamedBufferSubData(changed_buffer.buffer.id(), 0, static_cast<GLsizeiptr>(changed.size() * sizeof(glm::ivec4)),
                         changed.data());
  }
  glBindBufferBase(GL_UNIFORM_BUFFER, OCTARAY_BINDING_FRAME, frame_ubo.id());
  // No volume resident yet: any buffer will do, nothing reads it.
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_NODES, pool.buffer() ? pool.buffer() : instances.buffer.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_INSTANCES, instances.buffer.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_TILES, tiles.buffer.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_CULL, culls.buffer.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, OCTARAY_BINDING_CHANGED, changed_buffer.buffer.id());
  bind_outputs(pixels);
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
  dispatch_pixels(world_program, target);
  latest_is_world = true;
  setup = draw.world;
  previous.reset();  // the single-volume history no longer matches the colour target
  PreviousWorld& pw = previous_world;
  pw.valid = settings.reprojection;
  pw.world = world.id();
  pw.texture = target.texture, pw.width = target.width, pw.height = target.height;
  pw.frame = draw.world.params;
  pw.settings = settings;
  pw.shown.swap(shown);
  return {};
}

std::uint64_t Renderer::Impl::frame_bytes() const {
  return pixel_count(own.width, own.height) * texel_bytes(own.format) + hit_capacity * sizeof(HitRecord) +
         sizeof(shader::FrameParams) + sizeof(ReprojectParams) + beam.bytes + splat.bytes + history[0].bytes +
         history[1].bytes + instances.bytes + tiles.bytes + culls.bytes + changed_buffer.bytes + (desc.gpu_stats ? GpuTimeline::k_slots * GpuTimeline::k_counter_bytes : 0);
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::create(const RendererDesc& desc) {
  // epoxy_gl_version() is 0 without a current context.
  if (epoxy_gl_version() < 45) {
    return Error{"Renderer::create: needs a current OpenGL 4.5 core context (found GL " +
                 std::to_string(epoxy_gl_version() / 10) + "." + std::to_string(epoxy_gl_version() % 10) + ")"};
  }
  GLint bindings = 0;
  glGetIntegerv(GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS, &bindings);
  if (bindings < OCTARAY_BINDING_CULL + 1) {
    return Error{"Renderer::create: needs " + std::to_string(OCTARAY_BINDING_CULL + 1) +
                 " shader storage buffer bindings (GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS is " + std::to_string(bindings) + ")"};
  }
  if (desc.debug_output) forward_debug_output();
  ShaderFiles files(desc.shader_dir);
  auto raycast = ShaderProgram::compute(files, "raycast.comp", raycast_defines(desc));
  if (!raycast) return raycast.error();
  auto present = ShaderProgram::graphics(files, "present.vert", "present.frag", present_defines());
  if (!present) return present.error();
  auto beam = ShaderProgram::compute(files, "beam.comp", stats_define(desc));
  if (!beam) return beam.error();
  auto splat_depth = ShaderProgram::compute(files, "reproject.comp", "#define OCTARAY_REPROJECT_PASS 1\n");
  if (!splat_depth) return splat_depth.error();
  auto splat_pick = ShaderProgram::compute(files, "reproject.comp", "#define OCTARAY_REPROJECT_PASS 2\n");
  if (!splat_pick) return splat_pick.error();
  auto world = ShaderProgram::compute(files, "world_raycast.comp", raycast_defines(desc));
  if (!world) return world.error();
  auto impl = std::make_unique<Impl>(desc, std::move(*raycast), std::move(*present), std::move(*beam),
                                     std::move(*splat_depth), std::move(*splat_pick), std::move(*world));
  impl->pool.set_max_bytes(impl->nodes.block_limit());
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

const RendererDesc& Renderer::desc() const { return impl_->desc; }

Status Renderer::upload(const Svo& svo) {
  std::uint64_t words = std::max<std::uint64_t>(svo.words().size(), 1);
  auto paging = impl_->nodes.paging_for(words);
  if (!paging) return Error{"upload: " + paging.error().message};
  auto& shaders = paging->textures ? impl_->texture_paged : impl_->storage_paged;
  if (paging->needs_paged_shaders(words) && !shaders) {
    ShaderFiles files(impl_->desc.shader_dir);
    auto raycast = ShaderProgram::compute(files, "raycast.comp", raycast_defines(impl_->desc) + paging->defines());
    if (!raycast) return Error{"upload: " + raycast.error().message};
    auto beam = ShaderProgram::compute(files, "beam.comp", stats_define(impl_->desc) + paging->defines());
    if (!beam) return Error{"upload: " + beam.error().message};
    shaders = Impl::PagedShaders{std::move(*raycast), std::move(*beam)};
  }
  impl_->nodes.store(svo, *paging);
  impl_->svo = svo.header();
  impl_->generation += 1;
  return {};
}

Status Renderer::update_range(const Svo& svo, std::uint32_t first_word, std::uint32_t count) {
  if (!impl_->svo) return Error{"update_range: nothing uploaded (call upload() first)"};
  std::uint64_t size = svo.words().size();
  if (size > impl_->nodes.words()) {
    return Error{"update_range: the tree has " + std::to_string(size) + " words, the node buffer " +
                 std::to_string(impl_->nodes.words()) + " (upload() it instead)"};
  }
  if (first_word > size || count > size - first_word) return Error{"update_range: words outside the tree"};
  impl_->nodes.update(svo, first_word, count);
  impl_->svo = svo.header();
  impl_->generation += 1;
  return {};
}

void Renderer::invalidate_history() {
  impl_->generation += 1;
  impl_->previous_world.valid = false;
}

Status Renderer::render(const Camera& camera, const RenderSettings& settings, int width, int height,
                        const VolumeTransform& transform) {
  if (!impl_->svo) return Error{"render: no volume uploaded (call upload() first)"};
  auto setup = make_frame_setup(*impl_->svo, camera, settings, width, height, transform);
  if (!setup) return Error{"render: " + setup.error().message};
  auto target = impl_->own_target(width, height);
  if (!target) return Error{"render: " + target.error().message};
  impl_->raycast(*target, *setup, settings, transform);
  return {};
}

Status Renderer::render_to_texture(std::uint32_t texture, const Camera& camera, const RenderSettings& settings,
                                   const VolumeTransform& transform) {
  if (!impl_->svo) return Error{"render_to_texture: no volume uploaded (call upload() first)"};
  auto target = host_target(texture);
  if (!target) return target.error();
  auto setup = make_frame_setup(*impl_->svo, camera, settings, target->width, target->height, transform);
  if (!setup) return Error{"render_to_texture: " + setup.error().message};
  impl_->raycast(*target, *setup, settings, transform);
  return {};
}

Status Renderer::render(const World& world, const Camera& camera, const RenderSettings& settings, int width, int height) {
  impl_->draw_stale = true;  // until the frame is drawn
  if (Status s = make_world_draw(world, camera, settings, width, height, impl_->draw); !s) {
    return Error{"render: " + s.error().message};
  }
  auto target = impl_->own_target(width, height);
  if (!target) return Error{"render: " + target.error().message};
  if (Status s = impl_->raycast_world(*target, world, settings); !s) return Error{"render: " + s.error().message};
  impl_->draw_stale = false;
  return {};
}

Status Renderer::render_to_texture(std::uint32_t texture, const World& world, const Camera& camera,
                                   const RenderSettings& settings) {
  auto target = host_target(texture);
  if (!target) return target.error();
  impl_->draw_stale = true;  // until the frame is drawn
  if (Status s = make_world_draw(world, camera, settings, target->width, target->height, impl_->draw); !s) {
    return Error{"render_to_texture: " + s.error().message};
  }
  if (Status s = impl_->raycast_world(*target, world, settings); !s) return Error{"render_to_texture: " + s.error().message};
  impl_->draw_stale = false;
  return {};
}

Status Renderer::present(int x, int y, int width, int height) {
  if (Status s = check_latest(impl_->latest, "present"); !s) return s;
  if (width < 1 || height < 1) return Error{"present: empty viewport"};
  // A headless context has no default framebuffer: say so instead of a GL error.
  GLenum complete = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  if (complete != GL_FRAMEBUFFER_COMPLETE) {
    return Error{"present: the bound draw framebuffer is not complete (status 0x" + hex(complete) + ")"};
  }
  ScopedGlState saved(k_present_state);
  DebugGroup group("octaray present");
  set_present_raster_state();
  glViewport(x, y, width, height);
  glUseProgram(impl_->present_program.id());
  glBindVertexArray(impl_->vertex_array.id());
  glBindTextureUnit(k_present_unit, impl_->latest.texture);
  glBindSampler(k_present_unit, impl_->sampler.id());
  impl_->timeline.stamp(GpuPass::present, false);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  impl_->timeline.stamp(GpuPass::present, true);
  impl_->timeline.close_frame();
  return {};
}

std::uint32_t Renderer::color_texture() const { return impl_->latest.texture; }
int Renderer::width() const { return impl_->latest.width; }
int Renderer::height() const { return impl_->latest.height; }

Result<std::vector<glm::vec3>> Renderer::read_color() {
  const Target& t = impl_->latest;
  if (Status s = check_latest(t, "read_color"); !s) return s.error();
  std::vector<float> rgba(pixel_count(t.width, t.height) * 4);
  {
    ScopedGlState saved(k_pack_state);
    set_default_pack_state();
    // In bands of rows: the read's size is a 32-bit GLsizei (a 16384 x 8192
    // float frame would pass it).
    const std::size_t row_floats = static_cast<std::size_t>(t.width) * 4;
    const int band = static_cast<int>(std::clamp<std::size_t>(k_read_band_bytes / (row_floats * sizeof(float)), 1, t.height));
    for (int y = 0; y < t.height; y += band) {
      int rows = std::min(band, t.height - y);
      glGetTextureSubImage(t.texture, 0, 0, y, 0, t.width, rows, 1, GL_RGBA, GL_FLOAT,
                           static_cast<GLsizei>(static_cast<std::size_t>(rows) * row_floats * sizeof(float)),
                           rgba.data() + static_cast<std::size_t>(y) * row_floats);
    }
  }
  std::vector<glm::vec3> out(pixel_count(t.width, t.height));
  for (int y = 0; y < t.height; ++y) {
    const float* row = rgba.data() + static_cast<std::size_t>(t.height - 1 - y) * static_cast<std::size_t>(t.width) * 4;
    for (int x = 0; x < t.width; ++x) {
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(t.width) + static_cast<std::size_t>(x)] =
          glm::vec3(row[4 * x], row[4 * x + 1], row[4 * x + 2]);
    }
  }
  return out;
}

Result<std::vector<PixelHit>> Renderer::read_hits() {
  if (!impl_->setup) return Error{"read_hits: nothing rendered yet"};
  if (!impl_->desc.write_hits) return Error{"read_hits: the renderer was created with write_hits = false"};
  if (impl_->latest_is_world && impl_->draw_stale) {
    return Error{"read_hits: the latest world render failed (its hits are not available)"};
  }
  int w = impl_->latest.width, h = impl_->latest.height;
  if (!impl_->hits_complete) {
    return Error{"read_hits: the hit records of a " + std::to_string(w) + "x" + std::to_string(h) + " frame need " +
                 impl_->nodes.over_block_limit(pixel_count(w, h) * sizeof(HitRecord)) + "; the frame wrote none past it"};
  }
  std::vector<HitRecord> records(pixel_count(w, h));
  glGetNamedBufferSubData(impl_->hits.id(), 0, static_cast<GLsizeiptr>(records.size() * sizeof(HitRecord)), records.data());
  std::vector<PixelHit> out(records.size());
  // A world frame's records name instances; their frames decode them.
  const WorldDraw& d = impl_->draw;
  std::vector<std::int32_t> entry_of;
  if (impl_->latest_is_world) {
    for (std::size_t k = 0; k < d.params.size(); ++k) {
      std::uint32_t idx = d.params[k].nodes.z;
      if (idx >= entry_of.size()) entry_of.resize(idx + 1, -1);
      entry_of[idx] = static_cast<std::int32_t>(k);
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      if (!impl_->latest_is_world) {
        out[i] = to_pixel_hit(*impl_->setup, records[i], x, y);
        continue;
      }
      std::uint32_t instance = record_instance(records[i]);
      std::int32_t k = records[i].level >= 0 && instance < entry_of.size() ? entry_of[instance] : -1;
      out[i] = to_pixel_hit(k >= 0 ? d.entries[static_cast<std::size_t>(k)].setup : d.world, records[i], x, y);
      if (k >= 0) out[i].instance = instance;
    }
  }
  return out;
}

void Renderer::finish() { glFinish(); }

RendererStats Renderer::stats() {
  RendererStats s;
  s.node_buffer_bytes = impl_->nodes.words() * 4 + impl_->pool.bytes();
  s.node_pages = static_cast<std::uint32_t>(impl_->nodes.page_count());
  s.node_textures = impl_->nodes.paging().textures && impl_->nodes.page_count() > 0;
  s.volumes_resident = impl_->pool_figures.resident;
  s.instances_waiting = impl_->pool_figures.waiting;
  s.instances_too_large = impl_->pool_figures.too_large;
  s.upload_bytes = impl_->pool_figures.upload_bytes;
  s.world_node_bytes = impl_->pool_figures.live_bytes;
  s.frame_buffer_bytes = impl_->frame_bytes();
  std::optional<GpuFrameFigures> f = impl_->timeline.poll();
  if (!f) return s;
  s.valid = true;
  s.frame_index = f->frame;
  s.raycast_ms = f->ms[static_cast<int>(GpuPass::raycast)];
  s.present_ms = f->ms[static_cast<int>(GpuPass::present)];
  s.beam_ms = f->ms[static_cast<int>(GpuPass::beam)];
  s.reproject_ms = f->ms[static_cast<int>(GpuPass::reproject)];
  s.frame.rays_cast = f->rays;
  s.frame.primary_rays = f->primary;
  s.frame.total_iterations = f->iterations;
  s.frame.verified_rays = f->verified;
  std::uint64_t traced = f->primary + f->verified;
  s.frame.mean_iterations = traced ? static_cast<double>(f->iterations) / static_cast<double>(traced) : 0.0;
  s.frame.beam_steps = f->beam_steps;
  s.frame.recast_fraction = f->pixels ? static_cast<double>(f->primary) / static_cast<double>(f->pixels) : 0.0;
  s.frame.wall_ms = s.beam_ms + s.reproject_ms + s.raycast_ms;
  s.frame.mrays_per_s = s.frame.wall_ms > 0.0 ? static_cast<double>(f->rays) / (s.frame.wall_ms * 1000.0) : 0.0;
  return s;
}

}  // namespace octaray::gl
