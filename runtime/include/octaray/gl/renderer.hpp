// octaray::gl: the GPU raycaster, a guest in the host's OpenGL 4.5 context.
//
// Embed it in five steps:
//   1. Make a GL 4.5 core context current: your own, or gl::HeadlessContext.
//   2. auto renderer = octaray::gl::Renderer::create({});   // compiles the shaders
//   3. (*renderer)->upload(svo);                            // the node buffer becomes an SSBO
//   4. Each frame: (*renderer)->render(camera, settings, width, height);
//   5. (*renderer)->present(0, 0, width, height) into your bound framebuffer,
//      or sample color_texture() yourself.
//
// The image is the CPU reference's (octaray::render_cpu): the same shared
// traversal and shading run per pixel, so read_hits() equals CpuFrame::hits
// exactly (t included); colours agree to float rounding of pow/normalize,
// plus half-float rounding in the default rgba16f texture.
//
// GL state: every call saves and restores what it changes, and nothing else
// is touched:
//   render():  current program; the SSBO bindings at OCTARAY_BINDING_NODES,
//              _HITS, _STATS, _BEAM, _HISTORY_IN, _HISTORY_OUT, _REPROJECT,
//              _INSTANCES, _TILES, _CHANGED, _CULL and
//              the UBO bindings at OCTARAY_BINDING_FRAME and _REPROJECT_PARAMS
//              (indexed and generic); image unit OCTARAY_IMAGE_COLOR.
//   present(): current program, vertex array, viewport, the GL_TEXTURE_2D
//              binding and sampler of texture unit 0, the active texture,
//              GL_BLEND, DEPTH_TEST, STENCIL_TEST, CULL_FACE, SCISSOR_TEST,
//              FRAMEBUFFER_SRGB, RASTERIZER_DISCARD, COLOR_LOGIC_OP, the
//              colour mask of draw buffer 0 and the polygon mode. It draws
//              into the bound draw framebuffer, which it never changes.
//   read_color(): the pixel pack buffer binding and pack parameters.
// The objects it creates are its own (buffers, textures, queries, programs,
// a vertex array, a sampler), made with the DSA entry points. render() ends
// with a glMemoryBarrier, so the host may sample, image-load, blit or read
// the colour texture at once. GPU timers are glQueryCounter timestamps, so
// they never clash with the host's GL_TIME_ELAPSED queries.
//
// Threading: a Renderer belongs to the context current at create(); call
// every method (and the destructor) on a thread where that context (or one
// sharing its objects) is current. Not thread-safe. Errors come back as
// Status/Result values; GL debug output goes to octaray::log when asked.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include <glm/vec3.hpp>

#include "octaray/camera.hpp"
#include "octaray/render.hpp"
#include "octaray/result.hpp"
#include "octaray/svo.hpp"
#include "octaray/world.hpp"

namespace octaray::gl {

// Format of the colour texture render() owns.
enum class ColorFormat { rgba16f, rgba32f };

// How to create a Renderer. Every default is what a game wants.
struct RendererDesc {
  std::string shader_dir{};                        // "" = the shaders embedded at build time; else a folder
                                                   // holding raycast.comp etc. (missing files: embedded copy)
  bool gpu_stats = true;                           // count rays and iterations on the GPU (stats()); off
                                                   // compiles the counting out
  bool gpu_timers = true;                          // GPU time per pass from timestamp queries (stats())
  bool write_hits = true;                          // per-pixel hit records for read_hits(); off compiles
                                                   // the 32 bytes/pixel of writes out
  ColorFormat color_format = ColorFormat::rgba16f;  // the owned colour texture
  bool debug_output = false;                       // install a KHR_debug callback that forwards the
                                                   // context's messages to octaray::log (replaces the
                                                   // host's callback; HeadlessContext does this itself)
  std::uint64_t upload_budget_bytes = 32ull << 20;  // world renders: node bytes uploaded per frame at most
                                                   // (one volume always goes); 0 = no limit
  std::uint64_t max_storage_block_bytes = 0;       // the largest storage buffer range a shader is given
                                                   // (0 = GL_MAX_SHADER_STORAGE_BLOCK_SIZE): upload() splits
                                                   // larger trees into pages (node buffer textures too are
                                                   // no larger where it is set), a world's node pool stops
                                                   // there, a frame whose reprojection history would not
                                                   // fit is cast whole, and hit records past it are not
                                                   // written (read_hits() then says so)
};

// Figures of one finished GPU frame, from an earlier frame than the one just
// recorded unless the GPU has caught up. Never stalls to get them.
struct RendererStats {
  bool valid = false;                  // false until the GPU has finished a frame
  std::uint64_t frame_index = 0;       // which render() call (1 = the first) the figures describe
  FrameStats frame{};                    // rays_cast (primary + shadow), primary rays, recast fraction,
                                       // total/mean iterations, beam steps (0 when gpu_stats is off);
                                       // wall_ms = beam + reprojection + raycast ms; Mrays/s over it
  double raycast_ms = 0.0;             // GPU time of the raycast pass (0 when gpu_timers is off)
  double beam_ms = 0.0;                // GPU time of the beam pre-pass (0 when off)
  double reproject_ms = 0.0;           // GPU time of the reprojection splat (0 without history)
  double present_ms = 0.0;             // GPU time of that frame's latest present() (0 if none)
  std::uint64_t node_buffer_bytes = 0;  // GPU memory of the node buffers (single volume + world pool)
  std::uint32_t node_pages = 0;         // buffers the uploaded volume's words span (0: none uploaded)
  bool node_textures = false;           // ... read as buffer textures (a tree the storage pages cannot hold)
  // World renders (the latest render(World) call):
  std::uint32_t volumes_resident = 0;     // volumes in the GPU node pool
  std::uint32_t instances_waiting = 0;    // not drawn: their volume waits for the upload budget
  std::uint32_t instances_too_large = 0;  // not drawn: their volume exceeds the GPU buffer limit (logged)
  std::uint64_t upload_bytes = 0;      // node bytes that frame uploaded
  std::uint64_t world_node_bytes = 0;  // node bytes of the volumes in the pool (its buffer may be larger:
                                       // node_buffer_bytes)
  std::uint64_t frame_buffer_bytes = 0;  // GPU memory of the owned colour texture, hit records, counters
};

class Renderer {
 public:
  // Compiles and links the shaders in the current context. Errors: no GL 4.5
  // context, a shader that fails (the message names file and line).
  static Result<std::unique_ptr<Renderer>> create(const RendererDesc& desc = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The settings it was created with.
  const RendererDesc& desc() const;

  // Copies the tree's node buffer to the GPU (reallocating it), in up to 8
  // pages of GL_MAX_SHADER_STORAGE_BLOCK_SIZE where the context allows 16
  // compute storage blocks (else one); a tree those cannot hold goes into up
  // to 16 buffer textures of GL_MAX_TEXTURE_BUFFER_SIZE words (llvmpipe: 8
  // x 128 MiB, then 16 x 512 MiB). Errors: a tree larger than both; a paged
  // shader that fails to compile.
  Status upload(const Svo& svo);
  // Copies words [first_word, first_word + count) of `svo` into the node
  // buffer and takes its header (root, levels), for edits that changed only
  // those words. Errors: nothing uploaded, a tree larger than the uploaded
  // one (upload() it instead), a range outside `svo`.
  Status update_range(const Svo& svo, std::uint32_t first_word, std::uint32_t count);

  // The next frame casts every pixel (reprojection starts over). upload()
  // and update_range() do this themselves; so does a change of the volume
  // transform or of any shading setting between frames.
  void invalidate_history();

  // Raycasts a width x height frame into the texture it owns (reallocated
  // when the size changes). Errors: nothing uploaded, bad camera/settings/size.
  Status render(const Camera& camera, const RenderSettings& settings, int width, int height,
                const VolumeTransform& transform = {});
  // Raycasts into the host's texture: a complete GL_TEXTURE_2D of format
  // GL_RGBA8, GL_RGBA16F or GL_RGBA32F; its level-0 size is the frame size.
  Status render_to_texture(std::uint32_t texture, const Camera& camera, const RenderSettings& settings,
                           const VolumeTransform& transform = {});
  // Draws every visible instance of `world`: the nearest hit over
  // instances, identical hit for hit to render_cpu(world, ...). First
  // uploads the volumes it lacks (or holds an older revision of) into one
  // node pool, nearest first, within desc().upload_budget_bytes; instances
  // of volumes still waiting are not drawn that frame (stats() counts
  // them). With settings.reprojection, a frame of the same view (camera,
  // shading, size and target as the previous world frame) keeps every pixel
  // outside the screen rectangles of the instances added, removed, moved or
  // given a new tree since then, which are cast again (all of them when
  // shadows are on and anything changed); a moving camera casts every pixel
  // (no beam pre-pass for worlds). The hits equal render_cpu(world) either
  // way. A host texture must still hold the previous frame (else call
  // invalidate_history()). Errors: bad camera/settings/size.
  Status render(const World& world, const Camera& camera, const RenderSettings& settings, int width, int height);
  Status render_to_texture(std::uint32_t texture, const World& world, const Camera& camera,
                           const RenderSettings& settings);

  // Draws the latest frame, sRGB-encoded, over the viewport rectangle
  // (x, y, width, height) of the bound draw framebuffer (draw buffer 0).
  Status present(int x, int y, int width, int height);

  // The texture of the latest frame (owned or the host's); 0 before the
  // first. Linear RGB, alpha 1; texel row 0 is the image's bottom row (GL).
  std::uint32_t color_texture() const;
  int width() const;   // of the latest frame
  int height() const;

  // The latest frame as linear RGB, row 0 at the top (like CpuFrame::color).
  // Waits for the GPU: for tools and tests, not per frame.
  Result<std::vector<glm::vec3>> read_color();
  // The latest frame's hits, identical in meaning to CpuFrame::hits (for a
  // world frame: PixelHit::instance names the instance hit). Waits
  // for the GPU. Errors: no frame yet, write_hits off, a frame whose records
  // exceed the storage block limit (max_storage_block_bytes), a latest world
  // render that failed.
  Result<std::vector<PixelHit>> read_hits();

  // Figures of the newest frame the GPU has finished; never waits.
  RendererStats stats();
  // Waits until the GPU has finished every frame recorded, so that stats()
  // describes the latest one. For tools, tests and benchmarks, not per frame.
  void finish();

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace octaray::gl
