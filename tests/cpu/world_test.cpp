// World handles and instance rendering on the CPU, against the
// single-volume renderer (itself checked against a brute-force DDA).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "hit_compare.hpp"
#include "test_generators.hpp"
#include "octaray/builder.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/world.hpp"

namespace octaray {
namespace {

Svo build_scene(const char* name, int depth, Branching b = Branching::b8) {
  auto gen = procgen::make_scene(name);
  EXPECT_TRUE(gen) << gen.error().message;
  BuildDesc d;
  d.depth = depth;
  d.branching = b;
  auto svo = build(**gen, d);
  EXPECT_TRUE(svo) << svo.error().message;
  return std::move(*svo);
}

RenderSettings plain_settings() {
  RenderSettings s;
  s.beam = false;  // the reference renders without it (the beam test proves it changes nothing)
  s.reprojection = false;
  return s;
}

CpuRenderDesc small(int w = 96, int h = 72) {
  CpuRenderDesc d;
  d.width = w, d.height = h;
  return d;
}

// Rotation by 90 degrees about +Y, translation and scale by 2: every entry
// exact in float.
VolumeTransform exact_transform() {
  glm::mat4 m(0.0f);
  m[0] = {0.0f, 0.0f, -2.0f, 0.0f};  // x -> -z
  m[1] = {0.0f, 2.0f, 0.0f, 0.0f};
  m[2] = {2.0f, 0.0f, 0.0f, 0.0f};   // z -> x
  m[3] = {3.0f, -1.0f, 0.5f, 1.0f};
  return {m};
}

// occupied_cells() against the solid voxels found one by one.
TEST(WorldRender, OccupiedCellsBoundTheSolidVoxels) {
  for (Branching b : {Branching::b8, Branching::b64, Branching::b512}) {
    for (std::uint32_t seed : {3u, 4u}) {
      test::BoxesGenerator gen(seed, 6, 3, 5);
      BuildDesc d;
      d.depth = 6;
      d.branching = b;
      auto svo = build(gen, d);
      ASSERT_TRUE(svo);
      CellBox exact{glm::ivec3(64), glm::ivec3(0)};
      for (int z = 0; z < 64; ++z)
        for (int y = 0; y < 64; ++y)
          for (int x = 0; x < 64; ++x) {
            if (svo->payload_at({x, y, z}) == k_empty) continue;
            exact.lo = glm::min(exact.lo, glm::ivec3(x, y, z));
            exact.hi = glm::max(exact.hi, glm::ivec3(x, y, z) + 1);
          }
      CellBox full = occupied_cells(*svo, 1u << 30), coarse = occupied_cells(*svo, 2);
      EXPECT_EQ(full.lo, exact.lo);
      EXPECT_EQ(full.hi, exact.hi);
      EXPECT_TRUE(glm::all(glm::lessThanEqual(coarse.lo, exact.lo)) && glm::all(glm::greaterThanEqual(coarse.hi, exact.hi)));
    }
  }
  EXPECT_TRUE(occupied_cells(Svo{}).empty());  // an all-empty tree
}

TEST(WorldHandles, StaleDoubleDestroyForeignAndNullAreErrors) {
  World world, other;
  EXPECT_NE(world.id(), other.id());
  auto v = world.add_volume(build_scene("sphere", 4));
  ASSERT_TRUE(v) << v.error().message;
  auto a = world.add_instance(*v);
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(world.instance_count(), 1u);

  // Null handles.
  EXPECT_FALSE(world.set_transform(InstanceHandle{}, {}));
  EXPECT_NE(world.add_instance(VolumeHandle{}).error().message.find("null"), std::string::npos);

  // A handle of another world, with an index and generation valid here.
  auto ov = other.add_volume(build_scene("sphere", 4));
  ASSERT_TRUE(ov);
  auto oa = other.add_instance(*ov);
  ASSERT_TRUE(oa);
  EXPECT_EQ(oa->index, a->index);
  EXPECT_EQ(oa->generation, a->generation);
  Status foreign = world.remove_instance(*oa);
  ASSERT_FALSE(foreign);
  EXPECT_NE(foreign.error().message.find("another world"), std::string::npos) << foreign.error().message;
  EXPECT_EQ(world.instance_count(), 1u);

  // A volume in use cannot go.
  Status busy = world.remove_volume(*v);
  ASSERT_FALSE(busy);
  EXPECT_NE(busy.error().message.find("1 instance"), std::string::npos) << busy.error().message;

  // Remove, then use and remove again: stale.
  ASSERT_TRUE(world.remove_instance(*a));
  Status twice = world.remove_instance(*a);
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("stale"), std::string::npos) << twice.error().message;
  EXPECT_FALSE(world.set_transform(*a, {}));
  EXPECT_FALSE(world.instance(*a));
  EXPECT_EQ(world.instance_count(), 0u);

  // The slot is reused with a new generation; the old handle stays stale.
  auto b = world.add_instance(*v);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->index, a->index);
  EXPECT_GT(b->generation, a->generation);
  EXPECT_FALSE(world.instance(*a));
  EXPECT_TRUE(world.instance(*b));

  // Volumes: stale after removal, also for add_instance.
  ASSERT_TRUE(world.remove_instance(*b));
  ASSERT_TRUE(world.remove_volume(*v));
  EXPECT_FALSE(world.remove_volume(*v));
  EXPECT_FALSE(world.add_instance(*v));
  EXPECT_FALSE(world.svo(*v));
  EXPECT_EQ(world.volume_count(), 0u);
}

TEST(WorldHandles, BadInputIsRejected) {
  World world;
  EXPECT_FALSE(world.add_volume(Svo{}));
  auto v = world.add_volume(build_scene("sphere", 4));
  ASSERT_TRUE(v);
  glm::mat4 nan(1.0f);
  nan[3][0] = std::nanf("");
  EXPECT_FALSE(world.add_instance(*v, {nan}));
  EXPECT_FALSE(world.add_instance(*v, {glm::mat4(0.0f)}));
  // Finite but unrenderable: a volume 1e38 away failed every world frame;
  // a scale whose determinant overflows was called singular; projective.
  auto refused = [&](glm::mat4 m, const char* says) {
    auto r = world.add_instance(*v, {m});
    ASSERT_FALSE(r) << says;
    EXPECT_NE(r.error().message.find(says), std::string::npos) << r.error().message;
  };
  refused(glm::translate(glm::mat4(1.0f), {1e38f, 0.0f, 0.0f}), "within 1e12");
  refused(glm::scale(glm::mat4(1.0f), glm::vec3(1e11f)), "scale is too large");
  glm::mat4 projective(1.0f);
  projective[2][3] = -1.0f;
  refused(projective, "affine");
  EXPECT_TRUE(world.add_instance(*v, {glm::scale(glm::translate(glm::mat4(1.0f), {1e6f, 0.0f, 0.0f}), glm::vec3(1e3f))}));
  auto a = world.add_instance(*v);
  ASSERT_TRUE(a);
  EXPECT_FALSE(world.set_transform(*a, {nan}));
  std::vector<InstanceHandle> handles{*a, InstanceHandle{}};
  std::vector<VolumeTransform> transforms(1);
  EXPECT_FALSE(set_transforms(world, handles, transforms));  // lengths differ
  transforms.resize(2);
  EXPECT_FALSE(set_transforms(world, handles, transforms));  // the null handle
  // replace_volume takes a new revision.
  auto r0 = world.revision(*v);
  ASSERT_TRUE(world.replace_volume(*v, build_scene("sphere", 5)));
  EXPECT_GT(*world.revision(*v), *r0);
  EXPECT_EQ((*world.svo(*v))->depth(), 5);
  // A tree made in code from raw words is validated: a child offset past the
  // buffer is an error, not a read out of bounds.
  SvoHeader header = build_scene("sphere", 4).header();
  header.root.child = 1000;
  Svo broken(header, std::vector<std::uint32_t>(8, 0u));
  auto added = world.add_volume(broken);
  ASSERT_FALSE(added);
  EXPECT_NE(added.error().message.find("add_volume"), std::string::npos) << added.error().message;
  EXPECT_FALSE(world.replace_volume(*v, broken));
}

// A moved-from world is empty and another world: its old handles are errors
// there, and they keep working in the world they moved to.
TEST(WorldHandles, MovedFromWorldTakesANewId) {
  World a;
  auto v = a.add_volume(build_scene("sphere", 4));
  ASSERT_TRUE(v);
  std::uint32_t id = a.id();
  World b(std::move(a));
  EXPECT_EQ(b.id(), id);
  EXPECT_NE(a.id(), id);  // NOLINT(bugprone-use-after-move): moved-from state is specified
  EXPECT_EQ(a.volume_count(), 0u);
  EXPECT_TRUE(b.svo(*v));
  auto again = a.add_volume(build_scene("sphere", 5));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->index, v->index);
  EXPECT_FALSE(a.svo(*v));     // b's handle, not a's
  EXPECT_FALSE(b.svo(*again)); // a's handle, not b's
  World c;
  c = std::move(b);
  EXPECT_EQ(c.id(), id);
  EXPECT_EQ((*c.svo(*v))->depth(), 4);
  EXPECT_FALSE(b.svo(*v));  // NOLINT(bugprone-use-after-move)
}

// A world of one transformed instance draws what the single-volume renderer
// draws for that transform, hit for hit and colour for colour (shadows on),
// in no more iterations per pixel (rays are narrowed to the occupied cells).
TEST(WorldRender, OneInstanceEqualsTheSingleVolumeRender) {
  Svo svo = build_scene("csg", 6);
  World world;
  auto v = world.add_volume(svo);
  ASSERT_TRUE(v);
  VolumeTransform t = exact_transform();
  auto a = world.add_instance(*v, t);
  ASSERT_TRUE(a);
  RenderSettings s = plain_settings();
  s.shadows = true;
  Box box = *world.bounds(*a);
  glm::vec3 centre = (box.min + box.max) * 0.5f;
  Camera camera = look_at(centre + glm::vec3(2.5f, 1.6f, 3.1f), centre);
  auto ref = render_cpu(svo, camera, s, small(), t);
  auto got = render_cpu(world, camera, s, small());
  ASSERT_TRUE(ref && got);
  std::size_t hits = 0;
  std::uint64_t ref_iterations = 0;
  for (std::size_t i = 0; i < ref->hits.size(); ++i) {
    PixelHit expected = ref->hits[i];
    expected.instance = a->index;
    // The world narrows each ray to the occupied cells (and skips pixels
    // outside their screen rectangle): the same hit in fewer iterations.
    EXPECT_LE(got->hits[i].iterations, expected.iterations);
    ref_iterations += static_cast<std::uint64_t>(expected.iterations);
    expected.iterations = got->hits[i].iterations;
    ASSERT_TRUE(test::same_hit(expected, got->hits[i])) << "pixel " << i << ": " << test::describe(expected) << " | "
                                                        << test::describe(got->hits[i]);
    if (expected.hit) {
      hits += 1;
      EXPECT_EQ(ref->color[i], got->color[i]) << "pixel " << i;
    }
  }
  EXPECT_GT(hits, ref->hits.size() / 8);
  EXPECT_EQ(got->stats.rays_cast, ref->stats.rays_cast - (ref->stats.primary_rays - got->stats.primary_rays));
  std::printf("[ WORLD ] one instance: %llu iterations, the single-volume render %llu\n",
              static_cast<unsigned long long>(got->stats.total_iterations), static_cast<unsigned long long>(ref_iterations));
}

// The instance seen by a camera equals the volume seen by the camera moved
// by the inverse transform (rotation, translation, scale 2).
TEST(WorldRender, TransformedInstanceEqualsTheInverseTransformedCamera) {
  Svo svo = build_scene("sphere", 6);
  World world;
  auto v = world.add_volume(svo);
  VolumeTransform t = exact_transform();
  auto a = world.add_instance(*v, t);
  ASSERT_TRUE(v && a);
  Box box = *world.bounds(*a);
  glm::vec3 centre = (box.min + box.max) * 0.5f;
  glm::vec3 eye = centre + glm::vec3(-1.0f, 1.2f, 1.9f);
  Camera camera = look_at(eye, centre);
  glm::mat4 inv = glm::inverse(t.world_from_volume);
  Camera local = look_at(glm::vec3(inv * glm::vec4(eye, 1.0f)), glm::vec3(inv * glm::vec4(centre, 1.0f)));
  // look_at keeps world +Y up; the rotation is about Y, so the views agree.
  RenderSettings s = plain_settings();
  auto world_frame = render_cpu(world, camera, s, small());
  auto local_frame = render_cpu(svo, local, s, small());
  ASSERT_TRUE(world_frame && local_frame);
  std::size_t same = 0, hits = 0;
  for (std::size_t i = 0; i < world_frame->hits.size(); ++i) {
    const PixelHit& w = world_frame->hits[i];
    const PixelHit& l = local_frame->hits[i];
    hits += l.hit ? 1 : 0;
    // World t is in world units: twice the volume's.
    bool equal = w.hit == l.hit && w.payload == l.payload && w.node_origin == l.node_origin && w.level == l.level &&
                 (!w.hit || std::abs(w.t - 2.0f * l.t) <= 1e-4f * w.t);
    same += equal ? 1 : 0;
  }
  EXPECT_GT(hits, world_frame->hits.size() / 8);
  std::printf("[ WORLD ] inverse-transformed camera: %zu of %zu pixels agree (%zu hits)\n", same,
              world_frame->hits.size(), hits);
  // The two cameras' rays differ by float rounding only: at most a few
  // pixels on silhouette edges may change.
  EXPECT_GE(same, world_frame->hits.size() - world_frame->hits.size() / 200)
      << same << " of " << world_frame->hits.size() << " pixels agree";
}

// Three instances of one volume (one a flattened floor under the others)
// and a rotated one of another: every pixel shows the nearest of the
// single-volume renders of each instance.
TEST(WorldRender, NearestHitOverInstances) {
  Svo sphere = build_scene("sphere", 6), csg = build_scene("csg", 6, Branching::b64);
  World world;
  auto vs = world.add_volume(sphere), vc = world.add_volume(csg);
  ASSERT_TRUE(vs && vc);
  std::vector<VolumeTransform> poses{
      {glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, 0.0f})},
      {glm::translate(glm::mat4(1.0f), {0.7f, 0.2f, -0.4f})},
      {glm::rotate(glm::translate(glm::mat4(1.0f), {-0.6f, -0.1f, 0.3f}), 0.6f, glm::vec3(0.3f, 1.0f, 0.2f))},
      {glm::scale(glm::translate(glm::mat4(1.0f), {-1.5f, -0.6f, -1.5f}), {4.0f, 0.125f, 4.0f})}};  // a floor
  std::vector<const Svo*> svos{&sphere, &sphere, &csg, &sphere};
  std::vector<InstanceHandle> handles;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    auto h = world.add_instance(svos[k] == &csg ? *vc : *vs, poses[k]);
    ASSERT_TRUE(h);
    handles.push_back(*h);
  }
  // A removed instance in between: its slot is skipped.
  auto gone = world.add_instance(*vs, {glm::translate(glm::mat4(1.0f), {0.2f, 0.9f, 0.2f})});
  ASSERT_TRUE(gone && world.remove_instance(*gone));
  RenderSettings s = plain_settings();
  Camera camera = look_at({2.2f, 1.7f, 2.6f}, {0.3f, 0.4f, 0.3f});
  auto got = render_cpu(world, camera, s, small(128, 96));
  ASSERT_TRUE(got);
  std::vector<CpuFrame> alone;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    auto f = render_cpu(*svos[k], camera, s, small(128, 96), poses[k]);
    ASSERT_TRUE(f);
    alone.push_back(std::move(*f));
  }
  std::size_t counts[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < got->hits.size(); ++i) {
    int best = -1;
    for (int k = 0; k < 4; ++k) {
      const PixelHit& h = alone[static_cast<std::size_t>(k)].hits[i];
      if (h.hit && (best < 0 || h.depth < alone[static_cast<std::size_t>(best)].hits[i].depth)) best = k;
    }
    const PixelHit& g = got->hits[i];
    if (best < 0) {
      EXPECT_FALSE(g.hit) << "pixel " << i;
      continue;
    }
    const PixelHit& e = alone[static_cast<std::size_t>(best)].hits[i];
    ASSERT_TRUE(g.hit) << "pixel " << i;
    ASSERT_EQ(g.depth, e.depth) << "pixel " << i;
    if (g.instance != handles[static_cast<std::size_t>(best)].index) {
      // Only an exact tie in depth may pick another instance.
      continue;
    }
    counts[best] += 1;
    EXPECT_EQ(g.payload, e.payload);
    EXPECT_EQ(g.node_origin, e.node_origin);
    EXPECT_EQ(g.level, e.level);
    EXPECT_EQ(got->color[i], alone[static_cast<std::size_t>(best)].color[i]) << "pixel " << i;
  }
  std::printf("[ WORLD ] nearest of 4 instances: %zu / %zu / %zu / %zu pixels each\n", counts[0], counts[1], counts[2],
              counts[3]);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_GT(counts[k], 50u) << "instance " << k << " barely visible";
  // Hiding an instance removes it.
  ASSERT_TRUE(world.set_visible(handles[0], false));
  auto hidden = render_cpu(world, camera, s, small(128, 96));
  ASSERT_TRUE(hidden);
  for (const PixelHit& h : hidden->hits) EXPECT_TRUE(!h.hit || h.instance != handles[0].index);
}

// A sphere floating over a slab shadows it, though they are two instances.
TEST(WorldRender, ShadowRaysTestEveryInstance) {
  Svo sphere = build_scene("sphere", 6);
  World world;
  auto v = world.add_volume(sphere);
  ASSERT_TRUE(v);
  // The floor: the sphere volume flattened (scale y by 1/8) and widened.
  glm::mat4 floor = glm::scale(glm::translate(glm::mat4(1.0f), {-1.5f, -0.4f, -1.5f}), {4.0f, 0.125f, 4.0f});
  auto f = world.add_instance(*v, {floor});
  auto ball = world.add_instance(*v, {glm::translate(glm::mat4(1.0f), {0.0f, 0.6f, 0.0f})});
  ASSERT_TRUE(f && ball);
  RenderSettings s = plain_settings();
  s.shadows = true;
  s.sun_direction = {0.0f, 1.0f, 0.1f};
  Camera camera = look_at({0.5f, 2.6f, 3.2f}, {0.5f, -0.3f, 0.5f});
  auto both = render_cpu(world, camera, s, small());
  ASSERT_TRUE(world.set_visible(*ball, false));
  auto floor_only = render_cpu(world, camera, s, small());
  ASSERT_TRUE(both && floor_only);
  std::size_t shadowed = 0;
  Box ball_box = *world.bounds(*ball);
  for (std::size_t i = 0; i < both->hits.size(); ++i) {
    const PixelHit& h = both->hits[i];
    if (!h.hit || h.instance != f->index) continue;
    ASSERT_EQ(floor_only->hits[i].depth, h.depth);
    if (both->color[i] == floor_only->color[i]) continue;
    // Darker only where the ball can be between the hit and the sun: below
    // its box (widened by the sun's tilt over the height between them).
    shadowed += 1;
    EXPECT_LT(both->color[i].x, floor_only->color[i].x);
    int x = static_cast<int>(i % 96), y = static_cast<int>(i / 96);
    float tan_y = std::tan(glm::radians(camera.fov_y_degrees) * 0.5f), tan_x = tan_y * 96.0f / 72.0f;
    glm::vec3 dir = camera_forward(camera) + camera_right(camera) * (((x + 0.5f) * 2.0f / 96.0f - 1.0f) * tan_x) +
                    camera_up(camera) * ((1.0f - (y + 0.5f) * 2.0f / 72.0f) * tan_y);
    glm::vec3 p = camera.position + glm::normalize(dir) * h.t;
    float slack = 0.1f * (ball_box.max.y - p.y) + 0.05f;
    EXPECT_TRUE(p.x > ball_box.min.x - slack && p.x < ball_box.max.x + slack && p.z > ball_box.min.z - slack &&
                p.z < ball_box.max.z + slack)
        << "pixel " << i << " shadowed at (" << p.x << ", " << p.y << ", " << p.z << ")";
  }
  std::printf("[ WORLD ] %zu floor pixels shadowed by the other instance\n", shadowed);
  EXPECT_GT(shadowed, 30u);
}

}  // namespace
}  // namespace octaray
