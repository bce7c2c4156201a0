// Worlds on the GPU: the same hits as the CPU reference's world render
// (itself checked against single-volume renders), the node pool's upload
// budget and re-uploads, and two worlds on two renderers side by side.
#include <glm/gtc/matrix_transform.hpp>

#include "allocation_count.hpp"
#include "gl_test.hpp"
#include "hit_compare.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/procgen/world_terrain.hpp"
#include "octaray/streaming.hpp"
#include "octaray/world.hpp"

namespace octaray::test {
namespace {

Svo build_scene(const char* name, int depth, Branching b = Branching::b8) {
  auto gen = procgen::make_scene(name);
  EXPECT_TRUE(gen) << gen.error().message;
  auto svo = build(**gen, build_desc(depth, b));
  EXPECT_TRUE(svo) << svo.error().message;
  return std::move(*svo);
}

constexpr int k_w = 128, k_h = 96;

CpuRenderDesc frame_size() {
  CpuRenderDesc d;
  d.width = k_w, d.height = k_h;
  return d;
}

// A sphere, a second one moved, a rotated csg at branching 64 and a
// flattened sphere as the floor (shadows fall across instances).
struct Scene {
  World world;
  VolumeHandle sphere, csg;
  std::vector<InstanceHandle> instances;
  Scene() {
    sphere = *world.add_volume(build_scene("sphere", 6));
    csg = *world.add_volume(build_scene("csg", 6, Branching::b64));
    add(sphere, glm::mat4(1.0f));
    add(sphere, glm::translate(glm::mat4(1.0f), {0.7f, 0.2f, -0.4f}));
    add(csg, glm::rotate(glm::translate(glm::mat4(1.0f), {-0.6f, -0.1f, 0.3f}), 0.6f, glm::vec3(0.3f, 1.0f, 0.2f)));
    add(sphere, glm::scale(glm::translate(glm::mat4(1.0f), {-1.5f, -0.6f, -1.5f}), {4.0f, 0.125f, 4.0f}));
  }
  void add(VolumeHandle v, glm::mat4 m) {
    auto h = world.add_instance(v, {m});
    EXPECT_TRUE(h) << h.error().message;
    instances.push_back(*h);
  }
};

RenderSettings settings() {
  RenderSettings s;
  s.shadows = true;
  s.sun_direction = {0.3f, 1.0f, 0.2f};
  return s;
}

const Camera k_camera = look_at({2.2f, 1.7f, 2.6f}, {0.2f, 0.1f, 0.2f});

// Returns the CPU frame it compared with.
// `counts`: also compare rays and iterations (not for frames that kept pixels).
CpuFrame expect_same_as_cpu(gl::Renderer& renderer, const World& world, const Camera& camera, const RenderSettings& s,
                            const char* what, std::size_t min_hits = k_w * k_h / 4, bool counts = true) {
  auto cpu = render_cpu(world, camera, s, frame_size());
  EXPECT_TRUE(cpu) << cpu.error().message;
  auto hits = renderer.read_hits();
  auto color = renderer.read_color();
  EXPECT_TRUE(hits && color);
  if (!cpu || !hits || !color) return {};
  HitDiff diff;
  compare_hits(*cpu, *hits, diff);
  compare_colors(*cpu, *color, diff);
  std::size_t hit_pixels = 0;
  for (const PixelHit& h : cpu->hits) hit_pixels += h.hit ? 1 : 0;
  std::printf("[ WORLD ] %s: %zu of %zu pixels differ (%zu hits), max colour error %.2g\n", what, diff.differing,
              diff.compared, hit_pixels, static_cast<double>(diff.max_color_error));
  EXPECT_EQ(diff.differing, 0u) << what << ": " << diff.first;
  EXPECT_LT(diff.max_color_error, 2e-3f) << what;  // half-float colour texture
  EXPECT_GE(hit_pixels, min_hits) << what;
  renderer.finish();
  gl::RendererStats st = renderer.stats();
  EXPECT_TRUE(st.valid);
  if (counts) {
    EXPECT_EQ(st.frame.rays_cast, cpu->stats.rays_cast) << what;
    EXPECT_EQ(st.frame.total_iterations, cpu->stats.total_iterations) << what;
  }
  return std::move(*cpu);
}

std::size_t pixels_of(const CpuFrame& f, std::uint32_t instance) {
  std::size_t n = 0;
  for (const PixelHit& h : f.hits) n += h.hit && h.instance == instance ? 1 : 0;
  return n;
}

class WorldGpu : public GlTest {};

TEST_F(WorldGpu, SameHitsAsTheCpuWorldRender) {
  Scene scene;
  auto renderer = make_renderer();
  ASSERT_TRUE(renderer);
  RenderSettings s = settings();
  ASSERT_TRUE(renderer->render(scene.world, k_camera, s, k_w, k_h));
  CpuFrame all = expect_same_as_cpu(*renderer, scene.world, k_camera, s, "4 instances, shadows");
  for (InstanceHandle h : scene.instances) EXPECT_GT(pixels_of(all, h.index), 100u) << "instance " << h.index;
  gl::RendererStats st = renderer->stats();
  EXPECT_EQ(st.volumes_resident, 2u);  // four instances, two volumes
  EXPECT_EQ(st.instances_waiting, 0u);
  // Move an instance, hide one, change the view and the mode.
  ASSERT_TRUE(scene.world.set_transform(scene.instances[1], {glm::translate(glm::mat4(1.0f), {0.3f, 0.6f, 0.1f})}));
  ASSERT_TRUE(scene.world.set_visible(scene.instances[0], false));
  Camera near = look_at({0.9f, 0.8f, 1.2f}, {0.3f, 0.4f, 0.2f});
  ASSERT_TRUE(renderer->render(scene.world, near, s, k_w, k_h));
  expect_same_as_cpu(*renderer, scene.world, near, s, "moved, hidden, near");
  EXPECT_EQ(renderer->stats().upload_bytes, 0u);  // nothing new to upload
  s.mode = RenderMode::normals;
  s.lod_bias = 2.0f;
  ASSERT_TRUE(renderer->render(scene.world, k_camera, s, k_w, k_h));
  expect_same_as_cpu(*renderer, scene.world, k_camera, s, "normals, LOD bias 2");
  // An empty world draws the sky.
  World empty;
  ASSERT_TRUE(renderer->render(empty, k_camera, settings(), k_w, k_h));
  expect_same_as_cpu(*renderer, empty, k_camera, settings(), "empty world", 0);
}

TEST_F(WorldGpu, UploadsWithinTheBudgetAndReuploadsReplacedVolumes) {
  Scene scene;
  gl::RendererDesc desc;
  desc.upload_budget_bytes = 1;  // one volume per frame
  auto renderer = make_renderer(desc);
  ASSERT_TRUE(renderer);
  RenderSettings s = settings();
  ASSERT_TRUE(renderer->render(scene.world, k_camera, s, k_w, k_h));
  renderer->finish();
  gl::RendererStats first = renderer->stats();
  std::printf("[ WORLD ] budget 1 byte: frame 1 uploads %llu bytes, %u volume resident, %u instance(s) waiting\n",
              static_cast<unsigned long long>(first.upload_bytes), first.volumes_resident, first.instances_waiting);
  EXPECT_EQ(first.instances_waiting, 1u);  // the csg instance
  EXPECT_EQ(first.volumes_resident, 1u);
  EXPECT_EQ(first.upload_bytes, (*scene.world.svo(scene.sphere))->byte_size());  // the nearest volume first
  ASSERT_TRUE(renderer->render(scene.world, k_camera, s, k_w, k_h));
  renderer->finish();
  gl::RendererStats second = renderer->stats();
  EXPECT_EQ(second.instances_waiting, 0u);
  EXPECT_EQ(second.volumes_resident, 2u);
  EXPECT_EQ(second.upload_bytes, (*scene.world.svo(scene.csg))->byte_size());
  CpuFrame before = expect_same_as_cpu(*renderer, scene.world, k_camera, s, "after two budgeted frames");
  // An edit: the csg volume replaced by a coarser tree is uploaded again.
  ASSERT_TRUE(scene.world.replace_volume(scene.csg, build_scene("csg", 5, Branching::b8)));
  ASSERT_TRUE(renderer->render(scene.world, k_camera, s, k_w, k_h));
  renderer->finish();
  EXPECT_EQ(renderer->stats().upload_bytes, (*scene.world.svo(scene.csg))->byte_size());
  CpuFrame after = expect_same_as_cpu(*renderer, scene.world, k_camera, s, "after replace_volume");
  std::size_t changed = 0;
  for (std::size_t i = 0; i < after.hits.size(); ++i) changed += test::same_hit(before.hits[i], after.hits[i]) ? 0 : 1;
  std::printf("[ WORLD ] replace_volume changed %zu pixels\n", changed);
  EXPECT_GT(changed, 100u);
}

TEST_F(WorldGpu, TwoWorldsOnTwoRenderersStayIndependent) {
  Scene a;
  World b;
  auto v = b.add_volume(build_scene("menger", 5));
  ASSERT_TRUE(v);
  ASSERT_TRUE(b.add_instance(*v, {glm::translate(glm::mat4(1.0f), {-0.5f, -0.5f, -0.5f})}));
  auto ra = make_renderer(), rb = make_renderer();
  ASSERT_TRUE(ra && rb);
  // Interleaved frames, and a single-volume frame on the same renderer too.
  Svo single = build_scene("sphere", 5);
  ASSERT_TRUE(ra->upload(single));
  for (int round = 0; round < 2; ++round) {
    ASSERT_TRUE(ra->render(a.world, k_camera, settings(), k_w, k_h));
    ASSERT_TRUE(rb->render(b, k_camera, settings(), k_w, k_h));
    // Round 2: ra drew a single volume in between, so it casts world a
    // again; rb kept world b's view, so it keeps every pixel.
    expect_same_as_cpu(*ra, a.world, k_camera, settings(), "world a");
    expect_same_as_cpu(*rb, b, k_camera, settings(), "world b", 500, round == 0);
    if (round == 1) {
      EXPECT_EQ(rb->stats().frame.rays_cast, 0u);
    }
    ASSERT_TRUE(ra->render(k_camera, settings(), k_w, k_h));
  }
  // A handle of world b means nothing to world a.
  auto hb = b.add_instance(*v);
  ASSERT_TRUE(hb);
  EXPECT_FALSE(a.world.set_visible(*hb, false));
}

// With reprojection on, a still view keeps its pixels; a change casts again
// only the pixels its instance covers (old and new place), and the frame
// still equals a full CPU render hit for hit.
TEST_F(WorldGpu, StillViewCastsOnlyWhatChanged) {
  Scene scene;
  auto renderer = make_renderer();
  ASSERT_TRUE(renderer);
  RenderSettings s = settings();
  s.shadows = false;
  auto frame = [&](const Camera& c, const char* what, bool counts) {
    EXPECT_TRUE(renderer->render(scene.world, c, s, k_w, k_h));
    expect_same_as_cpu(*renderer, scene.world, c, s, what, k_w * k_h / 4, counts);
    return renderer->stats().frame;
  };
  FrameStats full = frame(k_camera, "first frame", true);
  FrameStats still = frame(k_camera, "still", false);
  EXPECT_EQ(still.rays_cast, 0u);
  ASSERT_TRUE(scene.world.set_transform(scene.instances[1], {glm::translate(glm::mat4(1.0f), {0.75f, 0.2f, -0.4f})}));
  FrameStats moved = frame(k_camera, "one instance moved", false);
  ASSERT_TRUE(scene.world.replace_volume(scene.csg, build_scene("csg", 5, Branching::b64)));
  FrameStats edited = frame(k_camera, "a volume replaced", false);
  ASSERT_TRUE(scene.world.remove_instance(scene.instances[0]));
  FrameStats removed = frame(k_camera, "an instance removed", false);
  std::printf("[ WORLD ] cast in full: first %.3f, still %.3f, moved %.3f, edited %.3f, removed %.3f\n",
              full.recast_fraction, still.recast_fraction, moved.recast_fraction, edited.recast_fraction,
              removed.recast_fraction);
  for (const FrameStats& f : {moved, edited, removed}) {
    EXPECT_GT(f.primary_rays, 0u);
    EXPECT_LT(f.primary_rays, full.primary_rays);
  }
  // A camera move, or a change with shadows on, casts everything again.
  Camera other = look_at({2.1f, 1.7f, 2.6f}, {0.2f, 0.1f, 0.2f});
  EXPECT_TRUE(renderer->render(scene.world, other, s, k_w, k_h));
  expect_same_as_cpu(*renderer, scene.world, other, s, "camera moved");
  s.shadows = true;
  frame(other, "shadows on", true);
  ASSERT_TRUE(scene.world.set_transform(scene.instances[1], {glm::translate(glm::mat4(1.0f), {0.7f, 0.2f, -0.4f})}));
  frame(other, "moved with shadows on", true);
  // invalidate_history() and reprojection off cast everything too.
  s.shadows = false;
  frame(other, "shadows off", true);
  renderer->invalidate_history();
  frame(other, "after invalidate_history", true);
  s.reprojection = false;
  frame(other, "reprojection off", true);
  frame(other, "reprojection off, again", true);
}

// The instance seen by a camera equals the volume seen by the camera moved
// by the inverse transform, on the GPU too (rotation, translation, scale 2,
// all exact in float).
TEST_F(WorldGpu, TransformedInstanceEqualsTheInverseTransformedCamera) {
  Svo svo = build_scene("csg", 6);
  glm::mat4 m(0.0f);
  m[0] = {0.0f, 0.0f, -2.0f, 0.0f};
  m[1] = {0.0f, 2.0f, 0.0f, 0.0f};
  m[2] = {2.0f, 0.0f, 0.0f, 0.0f};
  m[3] = {3.0f, -1.0f, 0.5f, 1.0f};
  World world;
  auto v = world.add_volume(svo);
  ASSERT_TRUE(v);
  auto a = world.add_instance(*v, {m});
  ASSERT_TRUE(a);
  Box box = *world.bounds(*a);
  glm::vec3 centre = (box.min + box.max) * 0.5f, eye = centre + glm::vec3(-1.0f, 1.2f, 1.9f);
  glm::mat4 inv = glm::inverse(m);
  Camera local = look_at(glm::vec3(inv * glm::vec4(eye, 1.0f)), glm::vec3(inv * glm::vec4(centre, 1.0f)));
  RenderSettings s = settings();
  s.shadows = false;
  auto renderer = make_renderer();
  ASSERT_TRUE(renderer);
  ASSERT_TRUE(renderer->render(world, look_at(eye, centre), s, k_w, k_h));
  auto world_hits = renderer->read_hits();
  ASSERT_TRUE(renderer->upload(svo));
  ASSERT_TRUE(renderer->render(local, s, k_w, k_h));
  auto local_hits = renderer->read_hits();
  ASSERT_TRUE(world_hits && local_hits);
  std::size_t same = 0, hits = 0;
  for (std::size_t i = 0; i < world_hits->size(); ++i) {
    const PixelHit &w = (*world_hits)[i], &l = (*local_hits)[i];
    hits += l.hit ? 1 : 0;
    same += w.hit == l.hit && w.payload == l.payload && w.node_origin == l.node_origin && w.level == l.level &&
                    (!w.hit || std::abs(w.t - 2.0f * l.t) <= 1e-4f * w.t)
                ? 1
                : 0;
  }
  std::printf("[ WORLD ] GPU, inverse-transformed camera: %zu of %zu pixels agree (%zu hits)\n", same,
              world_hits->size(), hits);
  EXPECT_GT(hits, world_hits->size() / 8);
  EXPECT_GE(same, world_hits->size() - world_hits->size() / 200);
}

// A streamed terrain drawn on the GPU: the pool holds no more than the
// streamer's budget, and the frames match the CPU reference.
TEST_F(WorldGpu, StreamedChunksStayWithinTheBudgetOnTheGpu) {
  procgen::WorldTerrainDesc t;
  t.feature = 128.0;
  t.height = 24.0;
  auto field = procgen::make_world_terrain(t);
  ASSERT_TRUE(field);
  StreamingDesc d;
  d.field = std::shared_ptr<const WorldField>(std::move(*field));
  d.chunk_log2 = 5;
  d.voxel_size = 1.0f / 32.0f;
  d.chunk_y_min = -1, d.chunk_y_max = 1;
  d.near_radius = 1.5f, d.ring_width = 1.0f, d.max_coarsening = 2, d.far_radius = 4.0f;
  d.memory_budget_bytes = 400 * 1024;
  World world;
  auto streamer = ChunkStreamer::create(world, d);
  ASSERT_TRUE(streamer);
  gl::RendererDesc rd;
  rd.upload_budget_bytes = 64 * 1024;
  auto renderer = make_renderer(rd);
  ASSERT_TRUE(renderer);
  RenderSettings s = settings();
  std::uint64_t worst = 0, uploaded_max = 0;
  Camera camera;
  for (int frame = 0; frame < 40; ++frame) {
    glm::vec3 eye{0.1f * frame, 0.9f, 0.5f + 0.03f * frame};
    camera = look_at(eye, eye + glm::vec3(1.0f, -0.6f, 0.4f));
    if (frame % 10 == 9) {
      (*streamer)->drain(eye);
    } else {
      (*streamer)->update(eye);
    }
    ASSERT_TRUE(renderer->render(world, camera, s, k_w, k_h));
    gl::RendererStats st = renderer->stats();
    worst = std::max(worst, st.world_node_bytes);
    uploaded_max = std::max(uploaded_max, st.upload_bytes);
    ASSERT_LE(st.world_node_bytes, d.memory_budget_bytes) << "frame " << frame;
  }
  std::printf("[ WORLD ] streamed on the GPU: pool peak %llu bytes (budget %llu), largest frame upload %llu bytes\n",
              static_cast<unsigned long long>(worst), static_cast<unsigned long long>(d.memory_budget_bytes),
              static_cast<unsigned long long>(uploaded_max));
  // Every volume uploaded (a frame with no budget left over), then the same as the CPU.
  for (int k = 0; k < 40 && renderer->stats().instances_waiting + renderer->stats().upload_bytes > 0; ++k) {
    ASSERT_TRUE(renderer->render(world, camera, s, k_w, k_h));
  }
  EXPECT_EQ(renderer->stats().instances_waiting, 0u);
  expect_same_as_cpu(*renderer, world, camera, s, "streamed terrain", 1000, false);
}

// After warm-up frames, a frame (an ECS transform sync, a world and a
// single-volume render, present, stats) allocates nothing on the calling
// thread.
TEST_F(WorldGpu, FramesAllocateNothing) {
  Scene scene;
  Svo single = build_scene("sphere", 6);
  gl::RendererDesc desc;
  desc.gpu_timers = true;
  desc.gpu_stats = true;
  auto renderer = make_renderer(desc);
  ASSERT_TRUE(renderer);
  ASSERT_TRUE(renderer->upload(single));
  RenderSettings s = settings();
  for (int warm = 0; warm < 3; ++warm) {
    ASSERT_TRUE(renderer->render(scene.world, k_camera, s, k_w, k_h));
    ASSERT_TRUE(renderer->render(k_camera, s, k_w, k_h));
    (void)renderer->stats();
  }
  DrawTarget target(k_w, k_h);
  ASSERT_TRUE(renderer->present(0, 0, k_w, k_h));
  renderer->finish();
  // The same flight twice: the first pass grows the per-frame lists to their
  // steady size (capacity is kept), the second must not allocate at all.
  std::uint64_t before = 0;
  for (int frame = 0; frame < 16; ++frame) {
    if (frame == 8) before = thread_allocations();
    int step = frame % 8;
    Camera c = look_at({2.2f - 0.05f * step, 1.7f, 2.6f}, {0.2f, 0.1f, 0.2f});
    ASSERT_TRUE(scene.world.set_transform(scene.instances[1], {glm::translate(glm::mat4(1.0f), {0.7f, 0.2f + 0.01f * step, -0.4f})}));
    ASSERT_TRUE(renderer->render(scene.world, c, s, k_w, k_h));
    ASSERT_TRUE(renderer->present(0, 0, k_w, k_h));
    (void)renderer->stats();
    ASSERT_TRUE(renderer->render(c, s, k_w, k_h));
    ASSERT_TRUE(renderer->present(0, 0, k_w, k_h));
    (void)renderer->stats();
  }
  std::uint64_t allocations = thread_allocations() - before;
  std::printf("[ WORLD ] 8 steady frames (world + single volume each): %llu allocations\n", static_cast<unsigned long long>(allocations));
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace octaray::test
