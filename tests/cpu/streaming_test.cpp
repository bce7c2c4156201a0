// Chunk streaming and edits over the unbounded terrain: budgets, LOD rings,
// thread-count independence, and edits that rebuild only what they touch.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>
#include <random>
#include <stdexcept>
#include <tuple>

#include "octaray/procgen/world_terrain.hpp"
#include "octaray/streaming.hpp"

namespace octaray {
namespace {

std::shared_ptr<const WorldField> terrain() {
  procgen::WorldTerrainDesc t;
  t.feature = 128.0;
  t.height = 24.0;
  auto f = procgen::make_world_terrain(t);
  EXPECT_TRUE(f) << f.error().message;
  return std::shared_ptr<const WorldField>(std::move(*f));
}

StreamingDesc small_desc(int threads = 2) {
  StreamingDesc d;
  d.field = terrain();
  d.chunk_log2 = 5;  // 32^3 voxels per chunk
  d.voxel_size = 1.0f / 32.0f;  // one world unit per chunk edge
  d.chunk_y_min = -1, d.chunk_y_max = 1;
  d.near_radius = 1.5f;
  d.ring_width = 1.0f;
  d.max_coarsening = 2;
  d.far_radius = 4.0f;
  d.threads = threads;
  return d;
}

using Key = std::tuple<int, int, int>;

// How far chunk `key` is from a camera, in chunk edges (one world unit each
// here): the distance to the chunk's box, as the streamer defines it.
float chunk_distance(glm::vec3 camera, glm::ivec3 key) {
  return glm::length(glm::max(glm::abs(camera - (glm::vec3(key) + 0.5f)) - 0.5f, glm::vec3(0.0f)));
}

// Every resident chunk's depth and words, by key.
std::map<Key, std::pair<int, std::vector<std::uint32_t>>> snapshot(const ChunkStreamer& s, const World& w) {
  std::map<Key, std::pair<int, std::vector<std::uint32_t>>> out;
  for (const ChunkStreamer::Chunk& c : s.resident_chunks()) {
    std::vector<std::uint32_t> words;
    if (c.volume.generation) {
      auto svo = w.svo(c.volume);
      EXPECT_TRUE(svo);
      words.assign((*svo)->words().begin(), (*svo)->words().end());
      words.push_back((*svo)->root().payload);
    }
    out[{c.key.x, c.key.y, c.key.z}] = {c.depth, std::move(words)};
  }
  return out;
}

TEST(WorldTerrain, ClassifyIsConservative) {
  auto field = terrain();
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> xz(-5000, 5000), y(-40, 40), size(0, 4);
  int decided = 0;
  for (int n = 0; n < 400; ++n) {
    glm::ivec3 o{xz(rng), y(rng), xz(rng)};
    int log2 = size(rng);
    Classification c = field->classify(o, log2);
    if (c.coverage == Coverage::mixed) continue;
    decided += 1;
    int e = 1 << log2;
    for (int k = 0; k < e * e * e; ++k) {
      glm::ivec3 v = o + glm::ivec3(k % e, (k / e) % e, k / (e * e));
      Payload p = field->sample(v);
      ASSERT_EQ(p, c.coverage == Coverage::empty ? k_empty : c.payload) << "box " << n << " voxel " << k;
    }
  }
  EXPECT_GT(decided, 100);
}

TEST(Streaming, BadDescriptionsAreErrors) {
  World world;
  StreamingDesc d = small_desc();
  d.field = nullptr;
  EXPECT_FALSE(ChunkStreamer::create(world, d));
  d = small_desc();
  d.chunk_log2 = 2;
  EXPECT_FALSE(ChunkStreamer::create(world, d));
  d = small_desc();
  d.far_radius = 1.0f;  // below near
  EXPECT_FALSE(ChunkStreamer::create(world, d));
  d = small_desc();
  d.threads = 0;
  EXPECT_FALSE(ChunkStreamer::create(world, d));
  // Chunk transforms the World would refuse (singular, or not finite), and
  // a branching no build takes: each chunk failed, and was built again forever.
  for (float voxel : {1e-12f, 1e38f}) {
    d = small_desc();
    d.voxel_size = voxel;
    auto bad = ChunkStreamer::create(world, d);
    ASSERT_FALSE(bad) << voxel;
    EXPECT_NE(bad.error().message.find("voxel_size"), std::string::npos) << bad.error().message;
  }
  d = small_desc();
  d.branching = static_cast<Branching>(7);
  EXPECT_FALSE(ChunkStreamer::create(world, d));
  d = small_desc();
  d.chunk_log2 = 10, d.world_log2 = 16, d.voxel_size = 1.5e7f;  // chunks 1.5e10 wide: "scale is too large"
  EXPECT_FALSE(ChunkStreamer::create(world, d));
  d = small_desc();
  auto s = ChunkStreamer::create(world, d);
  ASSERT_TRUE(s);
  Brush b;
  b.half_extent = glm::vec3(-1.0f);
  EXPECT_FALSE((*s)->carve(b));
  b.half_extent = glm::vec3(std::nanf(""));
  EXPECT_FALSE((*s)->fill(b, glm::vec3(1.0f)));
  // Brushes too large to rebuild, up to sizes whose chunk coordinates are
  // past any integer, are refused (not kept as an edit nothing rebuilt).
  for (float size : {1e6f, 1e12f, 1e20f, 3e38f}) {
    b.half_extent = glm::vec3(size);
    Status big = (*s)->carve(b);
    ASSERT_FALSE(big) << size;
    EXPECT_NE(big.error().message.find("more than 100000 chunks"), std::string::npos) << big.error().message;
  }
  b.center = glm::vec3(1e30f);
  b.half_extent = glm::vec3(0.01f);
  EXPECT_FALSE((*s)->carve(b));  // far past the streamed range
}

// Once the queue drains, every chunk within the near radius is resident at
// full depth, farther ones at their ring's depth; 1 and 2 workers give the
// same trees; the streamed world spans 2^20 voxels per axis, and a camera far
// from the origin works the same.
TEST(Streaming, DrainsToTheRingsAndIsTheSameForAnyThreadCount) {
  glm::vec3 camera{15000.3f, 0.4f, -14000.6f};  // 480000 voxels out: near the edge of the 2^20 world
  std::map<Key, std::pair<int, std::vector<std::uint32_t>>> results[2];
  for (int t = 1; t <= 2; ++t) {
    World world;
    auto s = ChunkStreamer::create(world, small_desc(t));
    ASSERT_TRUE(s) << s.error().message;
    (*s)->drain(camera);
    StreamingStats st = (*s)->stats();
    std::printf("[ STREAM ] %d thread(s): %u chunks resident (%u drawn), %llu bytes, %llu built, %.1f ms building\n", t,
                st.resident, st.drawn, static_cast<unsigned long long>(st.resident_bytes),
                static_cast<unsigned long long>(st.built), st.build_ms);
    EXPECT_EQ(st.queued, 0u);
    EXPECT_EQ(st.building, 0u);
    EXPECT_EQ(world.instance_count(), st.drawn);
    // From a standing start each chunk is built once: a build that finished
    // but was not yet taken is not queued again.
    EXPECT_EQ(st.built, st.resident);
    results[t - 1] = snapshot(**s, world);
    // Every wanted chunk, checked independently of the streamer's loop.
    std::size_t wanted = 0;
    glm::vec3 cam_chunk = camera;  // one world unit per chunk edge
    for (int y = -1; y < 1; ++y) {
      for (int z = -6; z <= 6; ++z) {
        for (int x = -6; x <= 6; ++x) {
          glm::ivec3 key = glm::ivec3(glm::floor(cam_chunk)) + glm::ivec3(x, 0, z);
          key.y = y;
          float dist = chunk_distance(cam_chunk, key);
          if (dist > 4.0f) continue;
          wanted += 1;
          auto it = results[t - 1].find({key.x, key.y, key.z});
          ASSERT_NE(it, results[t - 1].end()) << "chunk " << key.x << "," << key.y << "," << key.z << " missing";
          int expected = dist <= 1.5f ? 5 : std::max(3, 5 - (1 + static_cast<int>(dist - 1.5f)));
          EXPECT_EQ(it->second.first, expected) << "chunk at distance " << dist;
        }
      }
    }
    EXPECT_EQ(results[t - 1].size(), wanted);
    EXPECT_GT(st.drawn, 10u);
  }
  EXPECT_TRUE(results[0] == results[1]) << "1 and 2 workers built different trees";
}

// A chunk at exactly far_radius (as distance() rounds it) is streamed:
// here chunk (0,5,12) of a tall world, whose row a walk bounded by
// far^2 - gy^2 - gz^2 skipped (that rounds below 0). Every resident chunk
// is checked against the keys within far_radius, counted independently.
TEST(Streaming, ChunkAtExactlyTheFarRadiusIsStreamed) {
  struct Empty final : WorldField {
    Payload sample(glm::ivec3) const override { return k_empty; }
    Classification classify(glm::ivec3, int) const override { return {Coverage::empty, k_empty}; }
  };
  World world;
  StreamingDesc desc;
  desc.field = std::make_shared<Empty>();
  desc.chunk_y_min = -13, desc.chunk_y_max = 14;
  auto s = ChunkStreamer::create(world, desc);  // far_radius 12, one world unit per chunk edge
  ASSERT_TRUE(s) << s.error().message;
  const glm::vec3 camera(0.5f, 0.788998902f, 0.763119876f);
  (*s)->drain(camera);
  std::set<Key> resident;
  for (const ChunkStreamer::Chunk& c : (*s)->resident_chunks()) resident.insert({c.key.x, c.key.y, c.key.z});
  std::set<Key> wanted;
  for (int y = desc.chunk_y_min; y < desc.chunk_y_max; ++y) {
    for (int z = -14; z <= 14; ++z) {
      for (int x = -14; x <= 14; ++x) {
        if (chunk_distance(camera, {x, y, z}) <= desc.far_radius) wanted.insert({x, y, z});
      }
    }
  }
  ASSERT_EQ(chunk_distance(camera, {0, 5, 12}), desc.far_radius);  // the case this test is about
  EXPECT_EQ(resident.count({0, 5, 12}), 1u);
  EXPECT_EQ(resident, wanted);
}

// A camera weaving across ring boundaries (and the far radius) does not
// rebuild the chunks along them each time: after one round trip nothing
// more is built.
TEST(Streaming, WeavingAcrossRingsDoesNotRebuild) {
  World world;
  auto s = ChunkStreamer::create(world, small_desc());
  ASSERT_TRUE(s);
  glm::vec3 a{0.45f, 0.3f, 0.5f}, b{0.75f, 0.3f, 0.5f};
  (*s)->drain(a);
  std::uint64_t first = (*s)->stats().built;
  (*s)->drain(b);
  (*s)->drain(a);
  std::uint64_t settled = (*s)->stats().built;
  for (int k = 0; k < 4; ++k) (*s)->drain(k % 2 ? a : b);
  StreamingStats st = (*s)->stats();
  std::printf("[ STREAM ] weaving: %llu built at first, %llu after one round trip, %llu after four more crossings\n",
              static_cast<unsigned long long>(first), static_cast<unsigned long long>(settled),
              static_cast<unsigned long long>(st.built));
  EXPECT_GT(settled, first);  // the first trip refines what came nearer
  EXPECT_EQ(st.built, settled);
  // Every chunk is at its ring's depth or at most half a chunk's slack finer.
  for (const ChunkStreamer::Chunk& c : (*s)->resident_chunks()) {
    float dist = chunk_distance(a, c.key);
    EXPECT_GE(c.depth, (*s)->depth_at(dist));
    EXPECT_LE(c.depth, (*s)->depth_at(std::max(0.0f, dist - 0.5f)));
  }
}

// At the world's edge (2^19 voxels out) nothing beyond it is streamed.
TEST(Streaming, StopsAtTheEdgeOfTheWorld) {
  World world;
  auto s = ChunkStreamer::create(world, small_desc());
  ASSERT_TRUE(s);
  const int edge = 1 << (20 - 1 - 5);  // chunk keys span [-edge, edge)
  (*s)->drain({static_cast<float>(edge) - 0.5f, 0.3f, -static_cast<float>(edge) + 0.5f});
  std::size_t n = 0;
  for (const ChunkStreamer::Chunk& c : (*s)->resident_chunks()) {
    EXPECT_LT(c.key.x, edge);
    EXPECT_GE(c.key.z, -edge);
    n += 1;
  }
  EXPECT_GT(n, 20u);
}

// A scripted flight: resident memory never exceeds the budget, even when the
// budget holds fewer chunks than the rings want.
TEST(Streaming, ResidentMemoryStaysWithinTheBudget) {
  World world;
  StreamingDesc d = small_desc();
  d.memory_budget_bytes = 240 * 1024;  // some 20 of the rings' chunks
  auto s = ChunkStreamer::create(world, d);
  ASSERT_TRUE(s);
  std::uint64_t worst = 0;
  for (int frame = 0; frame < 240; ++frame) {
    glm::vec3 camera{frame * 0.05f, 0.3f, 0.5f + 0.02f * frame};
    (*s)->update(camera);
    if (frame % 40 == 39) (*s)->drain(camera);
    StreamingStats st = (*s)->stats();
    worst = std::max(worst, st.resident_bytes);
    ASSERT_LE(st.resident_bytes, d.memory_budget_bytes) << "frame " << frame;
    std::uint64_t world_bytes = 0;
    for (const World::VolumeSlot& v : world.volume_slots()) world_bytes += v.alive ? v.svo.byte_size() : 0;
    ASSERT_EQ(world_bytes, st.resident_bytes) << "frame " << frame;
  }
  StreamingStats st = (*s)->stats();
  std::printf("[ STREAM ] budget %llu bytes: peak %llu, %llu built, %llu evicted, %llu refused\n",
              static_cast<unsigned long long>(d.memory_budget_bytes), static_cast<unsigned long long>(st.peak_resident_bytes),
              static_cast<unsigned long long>(st.built), static_cast<unsigned long long>(st.evicted),
              static_cast<unsigned long long>(st.refused));
  EXPECT_LE(st.peak_resident_bytes, d.memory_budget_bytes);
  EXPECT_GT(st.evicted + st.refused, 0u);  // the budget did bind
  EXPECT_GT(worst, d.memory_budget_bytes / 2);
}

// A camera anywhere (past the world, near the int range of chunk keys)
// returns from update(): nothing is streamed out there.
TEST(Streaming, CameraFarOutsideTheWorldStreamsNothing) {
  World world;
  StreamingDesc d = small_desc();
  d.world_log2 = 30;
  d.chunk_log2 = 4;
  d.voxel_size = 1.0f / 16.0f;
  d.far_radius = 126.0f;
  d.near_radius = 1.0f;
  d.ring_width = 1.0f;
  d.chunk_y_min = 0, d.chunk_y_max = 1;
  auto s = ChunkStreamer::create(world, d);
  ASSERT_TRUE(s) << s.error().message;
  for (glm::vec3 camera : {glm::vec3(2147483520.0f, 0.0f, 0.0f), glm::vec3(-1e30f, 0.0f, 3e38f)}) {
    (*s)->drain(camera);
    EXPECT_EQ((*s)->stats().resident, 0u) << camera.x;
  }
  // Rows are bounded by chunk_y_min..max, not by the world's width: a camera
  // at row 50 of a world 32 chunks wide streams the rows around it.
  World tall_world;
  StreamingDesc tall = small_desc();
  tall.world_log2 = 10;  // 32 chunks across
  tall.chunk_y_min = 0, tall.chunk_y_max = 100;
  auto t = ChunkStreamer::create(tall_world, tall);
  ASSERT_TRUE(t) << t.error().message;
  (*t)->drain({0.5f, 50.5f, 0.5f});
  int highest = -1;
  for (const ChunkStreamer::Chunk& c : (*t)->resident_chunks()) highest = std::max(highest, c.key.y);
  EXPECT_GE(highest, 50);
}

// A field that throws fails its chunks (logged, not retried) instead of
// ending the process from a worker thread.
TEST(Streaming, ThrowingFieldFailsItsChunks) {
  struct Throwing : WorldField {
    Payload sample(glm::ivec3 v) const override {
      if (v.y == 5) throw std::runtime_error("no data at y 5");
      return v.y < 8 ? make_payload({0.4f, 0.5f, 0.3f}, {0.0f, 1.0f, 0.0f}, true) : k_empty;
    }
  };
  World world;
  StreamingDesc d = small_desc();
  d.field = std::make_shared<Throwing>();
  auto s = ChunkStreamer::create(world, d);
  ASSERT_TRUE(s);
  (*s)->drain({0.5f, 0.2f, 0.5f});
  StreamingStats st = (*s)->stats();
  std::printf("[ STREAM ] throwing field: %u resident, %llu refused\n", st.resident, static_cast<unsigned long long>(st.refused));
  EXPECT_GT(st.refused, 0u);
  EXPECT_GT(st.resident, 0u);  // the chunks that never sample y 5 (above and below) are kept
}

TEST(Streaming, EditsRebuildOnlyTheChunksTheyTouch) {
  World world;
  auto s = ChunkStreamer::create(world, small_desc());
  ASSERT_TRUE(s);
  glm::vec3 camera{0.5f, 0.2f, 0.5f};
  (*s)->drain(camera);
  // Revisions of every drawn chunk before the edit.
  std::map<Key, std::uint64_t> before;
  for (const ChunkStreamer::Chunk& c : (*s)->resident_chunks()) {
    if (c.volume.generation) before[{c.key.x, c.key.y, c.key.z}] = *world.revision(c.volume);
  }
  // A sphere brush at the ground near the camera, and the points it covers.
  Brush brush;
  brush.center = {0.9f, 0.0f, 0.6f};
  brush.half_extent = glm::vec3(0.3f);
  const float voxel = 1.0f / 32.0f;
  std::vector<glm::vec3> in, out;
  std::vector<Payload> out_before;
  for (float z = 0.2f; z < 1.0f; z += voxel) {
    for (float y = -0.4f; y < 0.4f; y += voxel) {
      for (float x = 0.5f; x < 1.3f; x += voxel) {
        glm::vec3 p = (glm::floor(glm::vec3(x, y, z) / voxel) + 0.5f) * voxel;  // a voxel centre
        float r = glm::length(p - brush.center);
        if (r < 0.3f - voxel) in.push_back(p);
        if (r > 0.3f + voxel) out.push_back(p), out_before.push_back((*s)->lookup(p));
      }
    }
  }
  std::size_t solid_in = 0;
  for (glm::vec3 p : in) solid_in += (*s)->lookup(p) != k_empty ? 1 : 0;
  ASSERT_GT(solid_in, 100u);  // the brush bites into the ground
  // The chunks it touches, independently: drawn chunks whose box meets the brush's box.
  std::size_t touched = 0;
  for (const ChunkStreamer::Chunk& c : (*s)->resident_chunks()) {
    glm::vec3 lo = glm::vec3(c.key), hi = lo + 1.0f;
    bool meets = glm::all(glm::lessThanEqual(brush.center - 0.3f - voxel, hi)) &&
                 glm::all(glm::lessThanEqual(lo, brush.center + 0.3f + voxel));
    touched += meets ? 1 : 0;
  }
  StreamingStats st0 = (*s)->stats();
  ASSERT_TRUE((*s)->carve(brush));
  (*s)->drain(camera);
  StreamingStats st1 = (*s)->stats();
  std::printf("[ STREAM ] carve: %zu voxels were solid inside, %llu chunks rebuilt (%zu touched)\n", solid_in,
              static_cast<unsigned long long>(st1.rebuilt_for_edits - st0.rebuilt_for_edits), touched);
  EXPECT_EQ(st1.rebuilt_for_edits - st0.rebuilt_for_edits, touched);
  EXPECT_EQ(st1.built - st0.built, touched);
  for (glm::vec3 p : in) ASSERT_EQ((*s)->lookup(p), k_empty) << p.x << "," << p.y << "," << p.z;
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_EQ((*s)->lookup(out[i]), out_before[i]);
  // Untouched chunks kept their trees (same revision).
  std::size_t kept = 0;
  for (const ChunkStreamer::Chunk& c : (*s)->resident_chunks()) {
    auto it = before.find({c.key.x, c.key.y, c.key.z});
    if (it == before.end() || !c.volume.generation) continue;
    kept += *world.revision(c.volume) == it->second ? 1 : 0;
  }
  EXPECT_EQ(kept + touched, before.size());

  // Fill a box in the air, then paint part of it.
  Brush box;
  box.shape = Brush::Shape::box;
  box.center = {0.4f, 0.6f, 0.4f};
  box.half_extent = {0.1f, 0.1f, 0.1f};
  ASSERT_TRUE((*s)->fill(box, {1.0f, 0.0f, 0.0f}));
  Brush dab;
  dab.center = {0.5f, 0.6f, 0.4f};
  dab.half_extent = glm::vec3(0.06f);
  ASSERT_TRUE((*s)->paint(dab, {0.0f, 0.0f, 1.0f}));
  (*s)->drain(camera);
  glm::vec3 red_at = (glm::floor(glm::vec3(0.33f, 0.6f, 0.4f) / voxel) + 0.5f) * voxel;
  glm::vec3 blue_at = (glm::floor(glm::vec3(0.46f, 0.6f, 0.4f) / voxel) + 0.5f) * voxel;  // in the box and the dab
  glm::vec3 air_at = (glm::floor(glm::vec3(0.4f, 0.8f, 0.4f) / voxel) + 0.5f) * voxel;
  EXPECT_NEAR(payload_color((*s)->lookup(red_at)).x, 1.0f, 0.05f);
  EXPECT_NEAR(payload_color((*s)->lookup(blue_at)).z, 1.0f, 0.05f);
  EXPECT_EQ((*s)->lookup(air_at), k_empty);
}

}  // namespace
}  // namespace octaray
