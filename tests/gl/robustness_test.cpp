// Bad node buffers end every ray within the iteration bound (the frame
// finishes and reads back), exactly as on the CPU; partial updates land.
#include <algorithm>
#include <bit>
#include <cstdio>
#include <random>

#include "gl_test.hpp"
#include "hit_compare.hpp"
#include "octaray/builder.hpp"
#include "octaray/world.hpp"
#include "test_generators.hpp"

namespace octaray::test {
namespace {

Svo with_words(const Svo& svo, std::vector<std::uint32_t> words) { return Svo(svo.header(), std::move(words)); }

// Random words; a fraction of them 0 (empty masks and payloads, so rays
// wander through empty space), most of the rest shaped like the words of a
// tree (layout.h) so that traversal follows them instead of stopping at the
// bounds check: offsets inside the buffer, branching-8 child words whose
// solid children have children and a short link back, mask words from a
// small pool (so a and b masks often agree: children with children, no
// leaves to stop at), pairs of small 16-bit counts.
std::vector<std::uint32_t> random_words(std::size_t count, std::uint32_t seed, double zeros = 0.0) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution zero(zeros);
  std::uint32_t pool[4];
  for (std::uint32_t& p : pool) p = static_cast<std::uint32_t>(rng());
  std::vector<std::uint32_t> words(count);
  for (std::uint32_t& w : words) {
    if (zero(rng)) {
      w = 0u;
      continue;
    }
    const std::uint32_t m = rng() & 0xFFu;
    switch (rng() % 5) {
      case 0: w = rng(); break;
      case 1: w = rng() % static_cast<std::uint32_t>(count + 8); break;
      case 2: w = (1u + rng() % 64u) << 16 | m << 8 | m; break;
      case 3: w = pool[rng() % 4]; break;
      default: w = (rng() % 512u) << 16 | (rng() % 512u); break;
    }
  }
  return words;
}

class RobustnessTest : public GlTest, public ::testing::WithParamInterface<int> {};  // branching

TEST_P(RobustnessTest, CorruptNodeBufferEndsEveryRayWithinTheBound) {
  BoxesGenerator generator(7u, 7, 12, 5);
  auto valid = build(generator, build_desc(7, static_cast<Branching>(GetParam())));
  ASSERT_TRUE(valid.ok());
  auto renderer = make_renderer();
  ASSERT_NE(renderer, nullptr);
  RenderSettings settings;
  settings.lod_bias = 0.0f;
  settings.reprojection = false;  // every frame cast in full, as the CPU does
  HitDiff diff;
  std::size_t at_bound = 0;
  int most = 0;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    // All words random, then a third of the tree's words and a twentieth:
    // rays follow the intact links into the damage.
    std::vector<std::uint32_t> words(valid->words().begin(), valid->words().end());
    std::vector<std::uint32_t> noise = random_words(words.size(), seed, 0.45 * (seed - 1));
    const double replaced[] = {1.0, 0.33, 0.05};
    std::mt19937 pick(seed);
    std::bernoulli_distribution replace(replaced[seed - 1]);
    for (std::size_t i = 0; i < words.size(); ++i) words[i] = replace(pick) ? noise[i] : words[i];
    Svo corrupt = with_words(*valid, std::move(words));
    ASSERT_TRUE(renderer->upload(corrupt).ok());
    // The default bound, and one so tight that it stops some of these rays.
    for (int bound : {4096, 20}) {
      settings.max_iterations = bound;
      for (const Camera& camera : random_cameras(seed, 3)) {
        ASSERT_TRUE(renderer->render(camera, settings, 48, 48).ok());
        auto hits = renderer->read_hits();
        ASSERT_TRUE(hits.ok());
        for (const PixelHit& h : *hits) {
          ASSERT_LE(h.iterations, bound);
          at_bound += h.iterations == bound ? 1 : 0;
          most = std::max(most, h.iterations);
        }
        auto cpu = render_cpu(corrupt, camera, settings, {.width = 48, .height = 48});
        ASSERT_TRUE(cpu.ok());
        compare_hits(*cpu, *hits, diff);
      }
    }
  }
  std::printf("[ CORRUPT  ] %zu pixels compared, %zu differ from the CPU, %zu rays stopped by the bound, most %d\n",
              diff.compared, diff.differing, at_bound, most);
  EXPECT_EQ(diff.differing, 0u) << diff.first;
  EXPECT_GT(at_bound, 0u) << "the tight bound never stopped a ray";
}

INSTANTIATE_TEST_SUITE_P(Branchings, RobustnessTest, ::testing::Values(8, 64, 512),
                         [](const ::testing::TestParamInfo<int>& i) { return std::string("b").append(std::to_string(i.param)); });

// A tree split over several node buffers (pages, here a few KiB each)
// renders exactly as on the CPU, with the beam pre-pass (which reads the
// nodes too) and without; so does a corrupt one, whose offsets run past the
// last page; and updates that cross a page boundary land. Past the 8 storage
// pages the words are read through buffer textures, likewise.
class PagedNodesTest : public GlTest, public ::testing::WithParamInterface<int> {  // branching
 protected:
  // Renders the tree with pages of `page_bytes(tree bytes)`, read as buffer
  // textures or not; returns the page count.
  template <class PageBytes>
  std::uint64_t check_pages(PageBytes page_bytes, bool textures) {
    BoxesGenerator generator(5u, 7, 12, 5);
    auto valid = build(generator, build_desc(7, static_cast<Branching>(GetParam())));
    EXPECT_TRUE(valid.ok());
    if (!valid.ok()) return 0;
    std::uint64_t bytes = valid->words().size() * 4;
    gl::RendererDesc desc;
    desc.max_storage_block_bytes = page_bytes(bytes);
    auto renderer = make_renderer(desc);
    EXPECT_NE(renderer, nullptr);
    if (!renderer) return 0;
    std::uint64_t pages = (bytes + desc.max_storage_block_bytes - 1) / desc.max_storage_block_bytes;
    Status uploaded = renderer->upload(*valid);
    EXPECT_TRUE(uploaded.ok()) << (uploaded.ok() ? "" : uploaded.error().message);
    if (!uploaded.ok()) return 0;
    EXPECT_EQ(renderer->stats().node_buffer_bytes, bytes);
    EXPECT_EQ(renderer->stats().node_pages, pages);
    EXPECT_EQ(renderer->stats().node_textures, textures);

    RenderSettings settings;
    settings.reprojection = false;
    HitDiff diff;
    std::size_t hits_seen = 0;
    // 30x30: the hit records (28,800 bytes) fit the smallest pages here.
    auto compare = [&](const Svo& svo, std::uint32_t seed, int count) {
      for (const Camera& camera : random_cameras(seed, count)) {
        EXPECT_TRUE(renderer->render(camera, settings, 30, 30).ok());
        auto hits = renderer->read_hits();
        EXPECT_TRUE(hits.ok()) << (hits.ok() ? "" : hits.error().message);
        if (!hits.ok()) return;
        for (const PixelHit& h : *hits) hits_seen += h.hit ? 1 : 0;
        compare_hits(*render_cpu(svo, camera, settings, {.width = 30, .height = 30}), *hits, diff);
      }
    };
    for (bool beam : {false, true}) {
      settings.beam = beam;
      compare(*valid, 17u, 4);
    }
    // Garbage, then the tree again in two updates, split inside a page.
    std::uint32_t size = static_cast<std::uint32_t>(valid->words().size());
    Svo corrupt = with_words(*valid, random_words(size, 3u, 0.3));
    EXPECT_TRUE(renderer->upload(corrupt).ok());
    compare(corrupt, 18u, 2);
    std::uint32_t split = static_cast<std::uint32_t>(desc.max_storage_block_bytes / 4 + 5);
    EXPECT_TRUE(renderer->update_range(*valid, 0, split).ok());
    EXPECT_TRUE(renderer->update_range(*valid, split, size - split).ok());
    compare(*valid, 19u, 2);
    std::printf("[ PAGED    ] %llu bytes in %llu pages: %zu pixels compared (%zu hits), %zu differ from the CPU\n",
                static_cast<unsigned long long>(bytes), static_cast<unsigned long long>(pages), diff.compared, hits_seen,
                diff.differing);
    EXPECT_EQ(diff.differing, 0u) << diff.first;
    EXPECT_GT(hits_seen, 1000u);
    return pages;
  }
};

TEST_P(PagedNodesTest, TreeSplitOverPagesRendersAsOnTheCpu) {
  std::uint64_t pages = check_pages([](std::uint64_t bytes) { return std::bit_floor(bytes / 3); }, false);  // 3 to 6 pages
  EXPECT_GE(pages, 3u);
  EXPECT_LE(pages, 8u);
}

TEST_P(PagedNodesTest, TreeBeyondTheStoragePagesIsReadThroughBufferTextures) {
  // More than the 8 storage pages hold (so upload() can only take textures), at most 16.
  std::uint64_t pages = check_pages([](std::uint64_t bytes) { return std::bit_floor((bytes - 1) / 8); }, true);
  EXPECT_GT(pages, 8u);
  EXPECT_LE(pages, 16u);
}

TEST_F(PagedNodesTest, TreeLargerThanEveryPageIsAnErrorNamingTheLimit) {
  BoxesGenerator generator(5u, 7, 12, 5);
  auto svo = build(generator, build_desc(7));
  ASSERT_TRUE(svo.ok());
  gl::RendererDesc desc;
  desc.max_storage_block_bytes = 64;  // 8 pages or 16 textures of 64 bytes at most: far too small
  auto renderer = make_renderer(desc);
  ASSERT_NE(renderer, nullptr);
  Status st = renderer->upload(*svo);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("8 pages of 64 bytes"), std::string::npos) << st.error().message;
  EXPECT_NE(st.error().message.find("16 buffer textures of 64 bytes"), std::string::npos) << st.error().message;
  EXPECT_NE(st.error().message.find("or max_storage_block_bytes"), std::string::npos) << st.error().message;
  EXPECT_FALSE(renderer->render(Camera{}, {}, 8, 8).ok());  // nothing was uploaded
}

INSTANTIATE_TEST_SUITE_P(Branchings, PagedNodesTest, ::testing::Values(8, 64, 512),
                         [](const ::testing::TestParamInfo<int>& i) { return std::string("b").append(std::to_string(i.param)); });

// Per-pixel buffers larger than one storage block (llvmpipe allows 128 MiB:
// the reprojection history of a 2560x1440 frame) are never bound past the
// limit: such a frame is cast whole, its hit records past the limit are not
// written and read_hits() says so, and the image is the same as without the
// limit. A world volume larger than the limit is not drawn.
constexpr int k_limit_w = 48, k_limit_h = 40;
constexpr std::uint64_t k_limit_pixels = static_cast<std::uint64_t>(k_limit_w) * k_limit_h;

class StorageBlockLimitTest : public GlTest {
 protected:
  // One tree on two renderers: one with storage blocks of `limit` bytes, one without a limit.
  void make_pair(std::uint64_t limit) {
    BoxesGenerator generator(5u, 7, 12, 5);
    auto built = build(generator, build_desc(6));
    ASSERT_TRUE(built.ok());
    svo = std::move(*built);
    gl::RendererDesc tight;
    tight.max_storage_block_bytes = limit;
    limited = make_renderer(tight), plain = make_renderer();
    ASSERT_NE(limited, nullptr);
    ASSERT_NE(plain, nullptr);
    ASSERT_TRUE(limited->upload(svo).ok());
    ASSERT_TRUE(plain->upload(svo).ok());
  }
  Svo svo;
  std::unique_ptr<gl::Renderer> limited, plain;
};

gl::RendererStats finished_stats(gl::Renderer& renderer) {
  glFinish();
  return renderer.stats();
}

TEST_F(StorageBlockLimitTest, FrameWhoseHistoryDoesNotFitIsCastWhole) {
  make_pair(k_limit_pixels * 40);  // hit records (32 bytes a pixel) fit, history (48) does not
  ASSERT_FALSE(HasFatalFailure());
  Camera camera = random_cameras(21u, 1)[0];
  RenderSettings settings;  // reprojection on
  std::vector<std::uint64_t> limited_rays, plain_rays;
  for (int frame = 0; frame < 3; ++frame) {
    ASSERT_TRUE(limited->render(camera, settings, k_limit_w, k_limit_h).ok());
    ASSERT_TRUE(plain->render(camera, settings, k_limit_w, k_limit_h).ok());
    limited_rays.push_back(finished_stats(*limited).frame.primary_rays);
    plain_rays.push_back(finished_stats(*plain).frame.primary_rays);
    EXPECT_EQ(*limited->read_color(), *plain->read_color()) << "frame " << frame;
  }
  std::printf("[ LIMIT    ] primary rays per frame, history refused: %llu %llu %llu; with history: %llu %llu %llu\n",
              static_cast<unsigned long long>(limited_rays[0]), static_cast<unsigned long long>(limited_rays[1]),
              static_cast<unsigned long long>(limited_rays[2]), static_cast<unsigned long long>(plain_rays[0]),
              static_cast<unsigned long long>(plain_rays[1]), static_cast<unsigned long long>(plain_rays[2]));
  EXPECT_GT(limited_rays[0], 0u);
  EXPECT_EQ(limited_rays[1], limited_rays[0]);  // nothing was kept to reuse
  EXPECT_EQ(limited_rays[2], limited_rays[0]);
  EXPECT_EQ(plain_rays[1], 0u);  // a still view with history casts nothing
  HitDiff diff;
  compare_hits(*render_cpu(svo, camera, settings, {.width = k_limit_w, .height = k_limit_h}), *limited->read_hits(), diff);
  EXPECT_EQ(diff.differing, 0u) << diff.first;
}

TEST_F(StorageBlockLimitTest, BeamTilesThatDoNotFitTurnTheBeamOff) {
  make_pair(k_limit_pixels * 40);  // hit records fit; 1-pixel beam tiles (208 bytes each) do not
  ASSERT_FALSE(HasFatalFailure());
  Camera camera = random_cameras(23u, 1)[0];
  RenderSettings settings;
  settings.reprojection = false;
  settings.beam_tile = 1;
  ASSERT_TRUE(limited->render(camera, settings, k_limit_w, k_limit_h).ok());
  ASSERT_TRUE(plain->render(camera, settings, k_limit_w, k_limit_h).ok());
  EXPECT_EQ(*limited->read_color(), *plain->read_color());
  EXPECT_EQ(finished_stats(*limited).frame.beam_steps, 0u);  // drawn without the pre-pass
  EXPECT_GT(finished_stats(*plain).frame.beam_steps, 0u);
  RenderSettings no_beam = settings;  // what the limited renderer drew: the same hits, the iterations of no pre-pass
  no_beam.beam = false;
  HitDiff diff;
  compare_hits(*render_cpu(svo, camera, no_beam, {.width = k_limit_w, .height = k_limit_h}), *limited->read_hits(), diff);
  EXPECT_EQ(diff.differing, 0u) << diff.first;
  settings.beam_tile = 8;  // 48 tiles fit: the pre-pass runs
  ASSERT_TRUE(limited->render(camera, settings, k_limit_w, k_limit_h).ok());
  EXPECT_GT(finished_stats(*limited).frame.beam_steps, 0u);
}

TEST_F(StorageBlockLimitTest, HitRecordsPastTheLimitAreRefusedByReadHits) {
  make_pair(k_limit_pixels * 32);  // a 48x40 frame's records exactly
  ASSERT_FALSE(HasFatalFailure());
  Camera camera = random_cameras(22u, 1)[0];
  RenderSettings settings;
  settings.reprojection = false;
  ASSERT_TRUE(limited->render(camera, settings, k_limit_w, k_limit_h + 1).ok());
  ASSERT_TRUE(plain->render(camera, settings, k_limit_w, k_limit_h + 1).ok());
  EXPECT_EQ(*limited->read_color(), *plain->read_color());
  auto refused = limited->read_hits();
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("storage block limit"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("48x41"), std::string::npos) << refused.error().message;
  // The largest frame that fits is read back in full.
  ASSERT_TRUE(limited->render(camera, settings, k_limit_w, k_limit_h).ok());
  auto hits = limited->read_hits();
  ASSERT_TRUE(hits.ok()) << hits.error().message;
  HitDiff diff;
  compare_hits(*render_cpu(svo, camera, settings, {.width = k_limit_w, .height = k_limit_h}), *hits, diff);
  EXPECT_EQ(diff.differing, 0u) << diff.first;
  EXPECT_EQ(diff.compared, k_limit_pixels);
  // A limit below one record: no empty buffer (a GL error), just no records.
  gl::RendererDesc tiny;
  tiny.max_storage_block_bytes = 16;
  auto small = make_renderer(tiny);
  ASSERT_NE(small, nullptr);
  BoxesGenerator nothing(1u, 4, 0, 1);
  ASSERT_TRUE(small->upload(*build(nothing, build_desc(4))).ok());  // a root-only tree: no words
  ASSERT_TRUE(small->render(camera, settings, 8, 8).ok());
  EXPECT_FALSE(small->read_hits().ok());
}

TEST_F(StorageBlockLimitTest, WorldVolumeLargerThanTheLimitIsNotDrawn) {
  BoxesGenerator generator(5u, 7, 12, 5);
  auto tree = build(generator, build_desc(6));
  ASSERT_TRUE(tree.ok());
  std::uint64_t bytes = tree->words().size() * 4;
  gl::RendererDesc tight;
  tight.max_storage_block_bytes = bytes - 4;
  auto renderer = make_renderer(tight);
  ASSERT_NE(renderer, nullptr);
  World world;
  auto volume = world.add_volume(*tree);
  ASSERT_TRUE(volume.ok());
  ASSERT_TRUE(world.add_instance(*volume).ok());
  ASSERT_TRUE(renderer->render(world, look_at({1.6f, 1.2f, 1.9f}, glm::vec3(0.5f)), {}, 32, 32).ok());
  gl::RendererStats st = finished_stats(*renderer);
  EXPECT_EQ(st.instances_too_large, 1u);
  EXPECT_EQ(st.volumes_resident, 0u);
  ASSERT_EQ(logged_errors().size(), 1u);
  EXPECT_NE(logged_errors()[0].find("does not fit the GPU node buffer (limit " + std::to_string(bytes - 4)), std::string::npos)
      << logged_errors()[0];
  logged_errors().clear();
}

// A world frame's instance buffers obey the limit too: too many instances
// for one block is an error naming the buffer, not a block past the limit.
TEST_F(StorageBlockLimitTest, WorldInstanceBuffersPastTheLimitAreAnError) {
  BoxesGenerator solid(1u, 4, 0, 1);
  solid.boxes.push_back({{0, 0, 0}, {15, 15, 15}, 3});
  auto tree = build(solid, build_desc(4));
  ASSERT_TRUE(tree.ok());
  ASSERT_TRUE(tree->words().empty());  // a root-only tree: the node pool holds nothing
  World world;
  auto volume = world.add_volume(*tree);
  ASSERT_TRUE(volume.ok());
  for (int i = 0; i < 100; ++i) {
    glm::mat4 m = glm::scale(glm::translate(glm::mat4(1.0f), {0.01f * static_cast<float>(i), 0.0f, 0.0f}), glm::vec3(0.2f));
    ASSERT_TRUE(world.add_instance(*volume, {m}).ok());
  }
  gl::RendererDesc tight;
  tight.max_storage_block_bytes = 8192;
  auto limited = make_renderer(tight), plain = make_renderer();
  ASSERT_NE(limited, nullptr);
  ASSERT_NE(plain, nullptr);
  Camera camera = look_at({1.2f, 0.8f, 1.5f}, {0.5f, 0.1f, 0.1f});
  ASSERT_TRUE(plain->render(world, camera, {}, 64, 64).ok());
  Status refused = limited->render(world, camera, {}, 64, 64);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("instance parameters"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("storage block limit"), std::string::npos) << refused.error().message;
  // After a world frame, a failed one: its hits cannot be decoded against the new draw list.
  World one;
  ASSERT_TRUE(one.add_instance(*one.add_volume(*tree)).ok());
  ASSERT_TRUE(limited->render(one, camera, {}, 8, 8).ok());
  EXPECT_TRUE(limited->read_hits().ok());
  ASSERT_FALSE(limited->render(world, camera, {}, 8, 8).ok());
  EXPECT_FALSE(limited->read_hits().ok());
}

class UpdateTest : public GlTest {};

TEST_F(UpdateTest, UpdateRangeReplacesTheChangedWords) {
  BoxesGenerator generator(9u, 7, 12, 5);
  auto valid = build(generator, build_desc(7, Branching::b8));
  ASSERT_TRUE(valid.ok());
  std::uint32_t size = static_cast<std::uint32_t>(valid->words().size());
  auto renderer = make_renderer();
  ASSERT_NE(renderer, nullptr);
  Camera camera = look_at({1.6f, 1.3f, 1.9f}, glm::vec3(0.5f));

  // Garbage first, then the real tree in two partial updates.
  ASSERT_TRUE(renderer->upload(with_words(*valid, random_words(size, 99u))).ok());
  ASSERT_TRUE(renderer->update_range(*valid, 0, size / 2).ok());
  ASSERT_TRUE(renderer->update_range(*valid, size / 2, size - size / 2).ok());
  ASSERT_TRUE(renderer->render(camera, {}, 40, 40).ok());
  HitDiff diff;
  compare_hits(*render_cpu(*valid, camera, {}, {.width = 40, .height = 40}), *renderer->read_hits(), diff);
  EXPECT_EQ(diff.differing, 0u) << diff.first;

  // Recolour the payloads of one child block: one small range.
  std::vector<std::uint32_t> words(valid->words().begin(), valid->words().end());
  const ChildBlock block = stored_blocks(*valid).back().block;  // the deepest-first walk's last: a finest block
  std::uint32_t first = block.offset + block.header_words();
  std::uint32_t count = block.payload_count();
  for (std::uint32_t i = first; i < first + count; ++i) words[i] ^= 0xF8000000u;  // red bits
  Svo edited = with_words(*valid, words);
  ASSERT_TRUE(renderer->update_range(edited, first, count).ok());
  ASSERT_TRUE(renderer->render(camera, {}, 40, 40).ok());
  HitDiff edited_diff;
  compare_hits(*render_cpu(edited, camera, {}, {.width = 40, .height = 40}), *renderer->read_hits(), edited_diff);
  EXPECT_EQ(edited_diff.differing, 0u) << edited_diff.first;

  EXPECT_FALSE(renderer->update_range(*valid, size, 1).ok());
  Svo bigger = with_words(*valid, std::vector<std::uint32_t>(size + 1, 0u));
  EXPECT_FALSE(renderer->update_range(bigger, 0, 1).ok());
}

TEST_F(UpdateTest, CallsInTheWrongOrderAreErrorsNotCrashes) {
  auto renderer = make_renderer();
  ASSERT_NE(renderer, nullptr);
  EXPECT_FALSE(renderer->render(Camera{}, {}, 8, 8).ok());
  EXPECT_FALSE(renderer->present(0, 0, 8, 8).ok());
  EXPECT_FALSE(renderer->read_color().ok());
  EXPECT_FALSE(renderer->read_hits().ok());
  EXPECT_FALSE(renderer->stats().valid);
  Svo empty;  // an empty tree is a valid upload: every ray misses
  ASSERT_TRUE(renderer->upload(empty).ok());
  EXPECT_FALSE(renderer->render(Camera{}, {}, 0, 8).ok());
  EXPECT_FALSE(renderer->render_to_texture(12345u, Camera{}, {}).ok());
  ASSERT_TRUE(renderer->render(Camera{}, {}, 8, 8).ok());
  auto hits = renderer->read_hits();
  ASSERT_TRUE(hits.ok());
  for (const PixelHit& h : *hits) EXPECT_FALSE(h.hit);
}

}  // namespace
}  // namespace octaray::test
