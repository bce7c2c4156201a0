// .svo files: round trip, and every corruption is an error, never a crash.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "octaray/atomic_file.hpp"
#include "octaray/builder.hpp"
#include "octaray/camera.hpp"
#include "octaray/render.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/svo_file.hpp"
#include "test_generators.hpp"

namespace octaray {
namespace {

Svo small_tree(Branching br = Branching::b8, int depth = 3) {
  test::BlobGenerator gen(11, depth);
  auto svo = build(gen, {.depth = depth, .branching = br, .threads = 1});
  EXPECT_TRUE(svo.ok());
  return *svo;
}

// Re-serialises a (possibly hostile) header + words with a valid checksum,
// so only the structural checks stand between it and a traversal.
std::vector<std::uint8_t> with_valid_checksum(SvoHeader h, std::vector<std::uint32_t> words) {
  return serialize_svo(Svo(h, std::move(words)));
}

// The file is refused, with `expect` in the error.
void rejected(const std::vector<std::uint8_t>& bytes, const char* expect) {
  auto r = deserialize_svo(bytes, "hostile.svo");
  ASSERT_FALSE(r.ok()) << "accepted: " << expect;
  EXPECT_NE(r.error().message.find(expect), std::string::npos) << r.error().message;
}

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("octaray_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// A tree as format version 1 wrote it (the layout before version 2: nodes
// of two words, payload and child offset; blocks of mask words, 16-bit
// prefix counts at 512, then the non-empty children), read through
// Svo::child only, shared blocks written once.
std::vector<std::uint8_t> version1_bytes(const Svo& svo) {
  const int bits = svo.bits();
  const std::uint32_t width = 1u << (3 * bits), mask_words = bits == 3 ? 16u : bits == 2 ? 2u : 1u;
  std::vector<std::uint32_t> words;
  std::map<std::uint32_t, std::uint32_t> written;  // block offset -> its version 1 offset
  auto write = [&](auto&& self, const Node& node) -> std::uint32_t {
    const std::uint32_t block = child_block(svo.words(), node.child, bits).offset;
    if (auto it = written.find(block); it != written.end()) return it->second;
    std::vector<std::uint32_t> out(mask_words + (bits == 3 ? 8u : 0u), 0u);
    for (std::uint32_t s = 0; s < width; ++s) {
      Node c = svo.child(node, s);
      if (c.payload == k_empty) continue;
      out[s >> 5] |= 1u << (s & 31u);
      out.push_back(c.payload);
      out.push_back(c.is_leaf() ? OCTARAY_LEAF : self(self, c));
    }
    for (std::uint32_t w = 0, running = 0; bits == 3 && w < 16; ++w) {
      out[16 + (w >> 1)] |= running << ((w & 1u) * 16u);
      running += static_cast<std::uint32_t>(std::popcount(out[w]));
    }
    const auto at = static_cast<std::uint32_t>(words.size());
    words.insert(words.end(), out.begin(), out.end());
    written.emplace(block, at);
    return at;
  };
  const std::uint32_t root = svo.root().is_leaf() ? OCTARAY_LEAF : write(write, svo.root());
  std::uint64_t nodes = 1;
  for (std::size_t at = 0; at < words.size();) {
    std::uint32_t n = 0;
    for (std::uint32_t w = 0; w < mask_words; ++w) n += static_cast<std::uint32_t>(std::popcount(words[at + w]));
    nodes += n;
    at += mask_words + (bits == 3 ? 8u : 0u) + 2u * n;
  }
  std::vector<std::uint8_t> bytes(64 + words.size() * 4 + 8, 0);
  auto put = [&](std::size_t at, auto v) { std::memcpy(bytes.data() + at, &v, sizeof v); };
  std::memcpy(bytes.data(), "OCTASVO", 8);
  const SvoHeader& h = svo.header();
  put(8, 1u), put(12, static_cast<std::uint32_t>(h.branching)), put(16, h.depth), put(20, h.levels);
  put(24, h.root.payload), put(28, root), put(32, static_cast<std::uint32_t>(nodes));
  put(36, static_cast<std::uint32_t>(words.size()));
  for (int a = 0; a < 3; ++a) put(40 + 4 * a, h.bounds_min[a]), put(52 + 4 * a, h.bounds_max[a]);
  if (!words.empty()) std::memcpy(bytes.data() + 64, words.data(), words.size() * 4);
  std::uint64_t sum = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i + 8 < bytes.size(); ++i) sum = (sum ^ bytes[i]) * 0x100000001b3ull;
  put(bytes.size() - 8, sum);
  return bytes;
}

// Version 1 files load, converted: the same voxels and payloads at every
// level, the same node count, a DAG kept a DAG; with the interior payload
// the builder gives (the scene's), the very bytes of a version 2 build.
// A damaged version 1 file is refused, naming the version.
TEST(SvoFile, Version1FilesAreConvertedOnLoad) {
  auto scene = procgen::make_scene("csg");
  ASSERT_TRUE(scene.ok());
  test::BlobGenerator blob(11, 5);
  for (const Generator* gen : {static_cast<const Generator*>(scene->get()), static_cast<const Generator*>(&blob)}) {
    for (Branching br : {Branching::b8, Branching::b64, Branching::b512}) {
      for (bool dag : {false, true}) {
        SCOPED_TRACE(std::to_string(static_cast<int>(br)) + (dag ? " dag" : ""));
        auto built = build(*gen, {.depth = 5, .branching = br, .dag = dag, .threads = 1});
        ASSERT_TRUE(built.ok());
        auto loaded = deserialize_svo(version1_bytes(*built), "old.svo");
        ASSERT_TRUE(loaded.ok()) << loaded.error().message;
        EXPECT_EQ(loaded->node_count(), built->node_count());
        EXPECT_EQ(loaded->shares_blocks(), built->shares_blocks());
        if (gen == scene->get() && !dag) {
          EXPECT_EQ(serialize_svo(*loaded), serialize_svo(*built));
        }
        for (int z = 0; z < 32; ++z)
          for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x)
              for (int level : {-1, 1, 2, 3}) ASSERT_EQ(loaded->payload_at({x, y, z}, level), built->payload_at({x, y, z}, level));
      }
    }
  }
  std::vector<std::uint8_t> bytes = version1_bytes(small_tree(Branching::b8, 4));
  auto path = temp_dir() / "old.svo";
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  auto from_disk = load_svo(path);
  ASSERT_TRUE(from_disk.ok()) << from_disk.error().message;
  EXPECT_EQ(serialize_svo(*from_disk), serialize_svo(*deserialize_svo(bytes)));
  std::filesystem::remove_all(path.parent_path());
  bytes[64 + 4] ^= 1u;  // a payload bit: the checksum fails
  auto bad = deserialize_svo(bytes, "old.svo");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "old.svo: format version 1: checksum mismatch (file is corrupt)");
}

TEST(SvoFile, RoundTripThroughDisk) {
  for (Branching br : {Branching::b8, Branching::b64, Branching::b512}) {
    Svo svo = small_tree(br, 6);
    auto path = temp_dir() / "tree.svo";
    ASSERT_TRUE(save_svo(svo, path).ok());
    auto loaded = load_svo(path);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    EXPECT_EQ(serialize_svo(*loaded), serialize_svo(svo));
    EXPECT_EQ(loaded->solid_voxels(), svo.solid_voxels());
    // No temporary file is left beside it.
    int files = 0;
    for (auto& e : std::filesystem::directory_iterator(path.parent_path())) files += e.is_regular_file();
    EXPECT_EQ(files, 1);
    std::filesystem::remove_all(path.parent_path());
  }
}

TEST(SvoFile, EverySingleByteCorruptionIsRejected) {
  std::vector<std::uint8_t> bytes = serialize_svo(small_tree());
  ASSERT_GT(bytes.size(), 100u);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (std::uint8_t flip : {0x01, 0x80, 0xFF}) {
      std::vector<std::uint8_t> bad = bytes;
      bad[i] ^= flip;
      auto r = deserialize_svo(bad, "corrupt.svo");
      ASSERT_FALSE(r.ok()) << "byte " << i << " ^ " << int(flip) << " accepted";
      ASSERT_NE(r.error().message.find("corrupt.svo"), std::string::npos);
    }
  }
}

TEST(SvoFile, EveryTruncationIsRejected) {
  std::vector<std::uint8_t> bytes = serialize_svo(small_tree());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = deserialize_svo(std::span(bytes.data(), n));
    ASSERT_FALSE(r.ok()) << "truncated to " << n;
  }
  bytes.push_back(0);
  EXPECT_FALSE(deserialize_svo(bytes).ok());
}

// load_svo() reads a file in pieces (header, words, checksum) instead of
// through deserialize_svo(): for every truncation and every flipped byte it
// answers what deserialize_svo() answers for the same bytes, message and all.
TEST(SvoFile, LoadAnswersAsDeserializeForEveryDamagedFile) {
  std::vector<std::uint8_t> bytes = serialize_svo(small_tree());
  auto dir = temp_dir();
  int checked = 0;
  auto same = [&](const std::vector<std::uint8_t>& file) {
    // A new file each time (rewriting one in place makes ext4 flush it).
    auto path = dir / ("damaged" + std::to_string(checked) + ".svo");
    {
      std::ofstream out(path, std::ios::binary);
      out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
    }
    auto expect = deserialize_svo(file, path.string());
    auto got = load_svo(path);
    ASSERT_EQ(got.ok(), expect.ok()) << file.size() << " bytes";
    if (got.ok()) {
      EXPECT_EQ(serialize_svo(*got), serialize_svo(*expect));
    } else {
      EXPECT_EQ(got.error().message, expect.error().message);
    }
    std::filesystem::remove(path);
    checked += 1;
  };
  same(bytes);
  for (std::size_t n = 0; n < bytes.size(); ++n) same(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + n));
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  same(longer);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<std::uint8_t> bad = bytes;
    bad[i] ^= 0x80;
    same(bad);
  }
  EXPECT_EQ(checked, 2 * static_cast<int>(bytes.size()) + 2);
  std::filesystem::remove_all(dir);
}

TEST(SvoFile, HostileStructureWithValidChecksumIsRejected) {
  Svo good = small_tree(Branching::b8, 4);
  SvoHeader h = good.header();
  std::vector<std::uint32_t> w(good.words().begin(), good.words().end());
  ASSERT_FALSE(h.root.is_leaf());
  ASSERT_TRUE(deserialize_svo(with_valid_checksum(h, w)).ok());

  // The first child word of a block with inner children, to point it around.
  std::uint32_t cw = OCTARAY_LEAF;
  for (const StoredBlock& b : stored_blocks(good)) {
    if (b.block.inner_count() > 0 && cw == OCTARAY_LEAF) cw = b.block.offset + b.block.payload_count();
  }
  ASSERT_NE(cw, OCTARAY_LEAF);
  auto with_link = [&](std::uint32_t link) {
    auto bad = w;
    bad[cw] = (bad[cw] & 0xFFFFu) | link << 16;
    return bad;
  };
  rejected(with_valid_checksum(h, with_link(1)), "child word");  // a block overlapping its link
  rejected(with_valid_checksum(h, with_link(0)), "link 0");
  rejected(with_valid_checksum(h, with_link(cw + 1)), "before the buffer");
  {  // a far link past the end
    auto bad = with_link(OCTARAY_FAR_LINK + 15);
    bad.resize(cw + 3);
    rejected(with_valid_checksum(h, bad), "");
  }
  {  // masks claiming more children than are stored
    auto bad = w;
    bad[cw] |= 0xFF00u;
    rejected(with_valid_checksum(h, bad), "child word");
  }
  {  // stored empty payload
    auto bad = w;
    bad[0] = 0;
    rejected(with_valid_checksum(h, bad), "empty payload");
  }
  {  // hidden children in a tree without an interior payload
    auto bad = w;
    const std::uint32_t masks = bad[cw] & 0xFFFFu, a = masks & 0xFFu, b = masks >> 8;
    bad[cw] = (bad[cw] & 0xFFFF0000u) | (a | 0x80u) | (b & ~0x80u) << 8;  // slot 7 hidden
    if (((a | b) & 0x80u) == 0) {
      SvoHeader hh = h;
      hh.interior = k_empty;
      rejected(with_valid_checksum(hh, bad), "");
    }
  }
  {  // wrong node count
    SvoHeader hh = h;
    hh.node_count += 1;
    rejected(with_valid_checksum(hh, w), "node count");
  }
  {  // deeper than the header's levels
    SvoHeader hh = h;
    hh.depth = 2, hh.levels = 2;
    rejected(with_valid_checksum(hh, w), "deeper than");
  }
  {  // absurd depth, bad branching, levels mismatch, bad bounds
    SvoHeader hh = h;
    hh.depth = 1000;
    rejected(with_valid_checksum(hh, w), "depth");
    hh = h, hh.branching = static_cast<Branching>(7);
    rejected(with_valid_checksum(hh, w), "branching");
    hh = h, hh.levels = 9;
    rejected(with_valid_checksum(hh, w), "levels");
    hh = h, hh.bounds_max.x = std::numeric_limits<float>::quiet_NaN();
    rejected(with_valid_checksum(hh, w), "bounds");
  }
  {  // root pointing at a non-block
    SvoHeader hh = h;
    hh.root.child = 3;
    rejected(with_valid_checksum(hh, w), "root");
  }
}

// A 64-wide root at an odd depth is twice the grid: a solid child of it
// outside the grid (which the builder never writes) is refused. Under one, a
// chain of shared full blocks made solid_voxels() walk 64^levels paths.
TEST(SvoFile, RootChildOutsideThePartialTopLevelIsRejected) {
  const std::uint32_t header = OCTARAY_BLOCK_HEADER_WORDS(2);
  std::vector<std::uint32_t> w;
  std::uint32_t below = OCTARAY_LEAF;
  for (int k = 0; k < 4; ++k) {  // full blocks, each child pointing at the block below
    auto at = static_cast<std::uint32_t>(w.size());
    const std::uint32_t a = below == OCTARAY_LEAF ? 0u : 0xFFFFFFFFu;
    w.insert(w.end(), {a, a, 0xFFFFFFFFu, 0xFFFFFFFFu});
    ASSERT_EQ(w.size() - at, header);
    for (int c = 0; c < 64; ++c) w.push_back(0x12340101u);
    if (below != OCTARAY_LEAF) {
      for (int c = 0; c < 64; ++c) w.push_back(below);
    }
    below = at;
  }
  auto root_block = static_cast<std::uint32_t>(w.size());
  auto with_root_slot = [&](std::uint32_t slot) {
    std::vector<std::uint32_t> v = w;
    std::uint32_t m0 = slot < 32 ? 1u << slot : 0u, m1 = slot < 32 ? 0u : 1u << (slot - 32);
    v.insert(v.end(), {m0, m1, m0, m1, 0x12340101u, below});
    return v;
  };
  SvoHeader h;
  h.branching = Branching::b64, h.depth = 9, h.levels = 5;  // root 1024^3, grid 512^3
  h.root = {0x12340101u, root_block};
  h.node_count = 4 * 64 + 1 + 1;
  // Slot 2 is x = 2 of 4: voxels 512..767, past the grid; slot 1 (x = 256..511) is inside.
  rejected(with_valid_checksum(h, with_root_slot(2)), "root child 2 lies outside the 512^3 grid");
  auto inside = deserialize_svo(with_valid_checksum(h, with_root_slot(1)));
  ASSERT_TRUE(inside.ok()) << inside.error().message;
  EXPECT_EQ(inside->solid_voxels(), 256ull * 256 * 256);
}

// Bounds so far apart in scale that the grid camera would round to inf or
// NaN (found by tests/fuzz/svo_fuzz.cpp) are a load error now; a host's
// transform can still reach them, and rendering then says so instead of
// tracing NaN rays. The same tree placed sanely renders.
TEST(SvoFile, ExtremeBoundsAreAnErrorNotNanRays) {
  Svo good = small_tree(Branching::b64, 4);
  SvoHeader h = good.header();
  std::vector<std::uint32_t> w(good.words().begin(), good.words().end());
  const Camera camera = look_at({1.6f, 1.3f, 1.9f}, {0.5f, 0.5f, 0.5f});
  const RenderSettings settings{.shadows = true};
  ASSERT_TRUE(render_cpu(good, camera, settings, {.width = 8, .height = 8, .threads = 1}).ok());
  SvoHeader far = h;
  far.bounds_min = {-26752.0f, 0.0f, -2.1e37f};
  rejected(with_valid_checksum(far, w), "past 1e12");
  SvoHeader tiny = h;
  tiny.bounds_max.x = 1e-30f;
  rejected(with_valid_checksum(tiny, w), "narrower than 1e-9");
  VolumeTransform stretched;
  stretched.world_from_volume = glm::mat4(1.0f);
  stretched.world_from_volume[0][0] = 26752.0f;
  stretched.world_from_volume[2][2] = 2.1e37f;
  auto frame = render_cpu(good, camera, settings, {.width = 8, .height = 8, .threads = 1}, stretched);
  ASSERT_FALSE(frame.ok());
}

TEST(SvoFile, Branching512PrefixCountsAreChecked) {
  Svo good = small_tree(Branching::b512, 6);
  std::vector<std::uint32_t> w(good.words().begin(), good.words().end());
  ASSERT_FALSE(w.empty());
  w[16] ^= 1u << 16;  // second prefix count
  auto r = deserialize_svo(with_valid_checksum(good.header(), w));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("prefix"), std::string::npos) << r.error().message;
}

TEST(SvoFile, MissingFileAndBadMagicNameTheProblem) {
  auto r = load_svo("/nonexistent/dir/none.svo");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("none.svo"), std::string::npos);
  std::vector<std::uint8_t> junk(200, 'x');
  auto m = deserialize_svo(junk, "junk");
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("magic"), std::string::npos);
}

// A directory or a device is named as such, before any byte is read: a
// directory's size is meaningless and /dev/zero never ends.
TEST(SvoFile, DirectoriesAndDevicesAreNotFiles) {
  auto dir = temp_dir();
  auto d = load_svo(dir);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("is a directory"), std::string::npos) << d.error().message;
  auto z = load_svo("/dev/zero");
  ASSERT_FALSE(z.ok());
  EXPECT_NE(z.error().message.find("not a regular file"), std::string::npos) << z.error().message;
  auto text = read_file("/dev/zero");
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.error().message.find("/dev/zero: is not a regular file"), std::string::npos);
  EXPECT_FALSE(read_file(dir).ok());
}

TEST(SvoFile, SaveDoesNotClobberOnFailure) {
  auto dir = temp_dir();
  auto path = dir / "keep.svo";
  ASSERT_TRUE(save_svo(small_tree(), path).ok());
  auto before = std::filesystem::file_size(path);
  // Saving into a missing directory fails without touching anything.
  EXPECT_FALSE(save_svo(small_tree(), dir / "missing" / "x.svo").ok());
  // Nor is a tree written that load_svo would refuse (an empty Svo has depth 0).
  Status empty = save_svo(Svo{}, path);
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().message.find("not saved"), std::string::npos) << empty.error().message;
  EXPECT_EQ(std::filesystem::file_size(path), before);
  std::filesystem::remove_all(dir);
}

// A save through a symlink replaces the file it names (the link stays a
// link), and the replaced file keeps its permissions; no temporary is left.
TEST(AtomicFile, SaveKeepsSymlinksAndPermissions) {
  namespace fs = std::filesystem;
  auto dir = temp_dir();
  fs::path target = dir / "shared_target.json", link = dir / "link.json";
  ASSERT_TRUE(write_file_atomic(target, "old\n").ok());
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  fs::create_symlink(target.filename(), link);
  ASSERT_TRUE(write_file_atomic(link, "new\n").ok());
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(*read_file(target), "new\n");
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_TRUE(write_file_atomic(target, "again\n").ok());
  EXPECT_EQ(*read_file(link), "again\n");
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  // A writer that picks its format by extension sees the link's (out.png), in the target's folder.
  fs::create_directories(dir / "real");
  ASSERT_TRUE(write_file_atomic(dir / "real" / "data.bin", "x").ok());
  fs::create_symlink(fs::path("real") / "data.bin", dir / "out.png");
  fs::path tmp = temporary_path_for(dir / "out.png");
  EXPECT_EQ(tmp.extension(), ".png");
  EXPECT_TRUE(fs::equivalent(tmp.parent_path(), dir / "real")) << tmp;
  fs::remove(dir / "out.png");
  fs::remove_all(dir / "real");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().filename().string().find(".tmp") == std::string::npos ? 1 : 100;
  EXPECT_EQ(files, 2u);  // the target and the link, no temporary
  fs::remove_all(dir);
}

// The output policy: only regular files are replaced (never a device, pipe
// or folder), nor a read-only file; a dangling link gets the file it names.
TEST(AtomicFile, OnlyWritableRegularFilesAreReplaced) {
  namespace fs = std::filesystem;
  auto dir = temp_dir() / "outputs";
  fs::create_directories(dir);
  auto refused = [](const fs::path& p, const char* expect) {
    Status s = check_output_path(p);
    ASSERT_FALSE(s.ok()) << p;
    EXPECT_NE(s.error().message.find(expect), std::string::npos) << s.error().message;
  };
  // Devices are only checked here, never written to.
  refused("/dev/null", "/dev/null: is a character device; octaray replaces only regular files");
  fs::create_symlink("/dev/null", dir / "null.json");
  refused(dir / "null.json", "null.json (a link to /dev/null): is a character device");
  refused(dir, "is a directory");
  refused(dir / "missing" / "x.svo", "does not exist");

  fs::path fifo = dir / "pipe.svo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Status into_fifo = save_svo(small_tree(), fifo);
  ASSERT_FALSE(into_fifo.ok());
  EXPECT_NE(into_fifo.error().message.find("pipe.svo: is a pipe (FIFO)"), std::string::npos) << into_fifo.error().message;
  EXPECT_TRUE(fs::is_fifo(fifo));

  fs::path locked = dir / "locked.json";
  ASSERT_TRUE(write_file_atomic(locked, "kept\n").ok());
  fs::permissions(locked, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read, fs::perm_options::replace);
  Status over_locked = write_file_atomic(locked, "new\n");
  ASSERT_FALSE(over_locked.ok());
  EXPECT_NE(over_locked.error().message.find("locked.json: is read-only; not replaced"), std::string::npos)
      << over_locked.error().message;
  EXPECT_EQ(*read_file(locked), "kept\n");

  // A dangling link: the file it names is made, and the link stays a link.
  fs::create_directories(dir / "real");
  fs::create_symlink(fs::path("real") / "made.json", dir / "dangling.json");
  ASSERT_TRUE(write_file_atomic(dir / "dangling.json", "made\n").ok());
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "dangling.json")));
  EXPECT_EQ(*read_file(dir / "real" / "made.json"), "made\n");
  // A loop of links is an error, not a hang.
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  refused(dir / "loop_a", "too many levels of symbolic links");
  fs::remove_all(dir);
}

// Cancelled before the rename, a save writes nothing and leaves no
// temporary; temporaries of a killed process go with the next save.
TEST(AtomicFile, CancelWritesNothingAndStaleTemporariesAreRemoved) {
  namespace fs = std::filesystem;
  auto dir = temp_dir() / "stale";
  fs::create_directories(dir);
  fs::path out = dir / "tree.svo";
  ASSERT_TRUE(save_svo(small_tree(), out).ok());
  auto before = fs::file_size(out);
  std::atomic<bool> cancel{true};
  Status cancelled = save_svo(small_tree(Branching::b64, 5), out, &cancel);
  ASSERT_FALSE(cancelled.ok());
  EXPECT_NE(cancelled.error().message.find("tree.svo: not saved: cancelled"), std::string::npos) << cancelled.error().message;
  EXPECT_EQ(fs::file_size(out), before);
  Status cancelled_text = write_file_atomic(dir / "new.json", "x", &cancel);
  ASSERT_FALSE(cancelled_text.ok());
  EXPECT_FALSE(fs::exists(dir / "new.json"));

  pid_t child = ::fork();  // a process that has ended: its pid names no process now
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);
  fs::path dead = dir / ("tree.tmp" + std::to_string(child) + "-7.svo");
  fs::path alive = dir / ("tree.tmp" + std::to_string(::getppid()) + "-0.svo");
  fs::path other = dir / ("tree.tmpnotapid-1.svo");
  for (const fs::path& p : {dead, alive, other}) ASSERT_TRUE(write_file_atomic(p, "partial").ok());
  ASSERT_TRUE(save_svo(small_tree(), out).ok());
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(alive));
  EXPECT_TRUE(fs::exists(other));
  std::size_t temporaries = 0;
  for (const auto& e : fs::directory_iterator(dir)) temporaries += e.path().filename().string().find(".tmp") != std::string::npos;
  EXPECT_EQ(temporaries, 2u);  // the live process's and the one not named by a save
  fs::remove_all(dir);
}

// Inputs are read only from regular files, up to a stated size.
TEST(AtomicFile, ReadFileRefusesPipesAndOversizedFiles) {
  namespace fs = std::filesystem;
  auto dir = temp_dir() / "inputs";
  fs::create_directories(dir);
  ASSERT_TRUE(write_file_atomic(dir / "big.json", std::string(100, ' ')).ok());
  auto big = read_file(dir / "big.json", 99);
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.error().message.find("big.json: 100 bytes, over the limit of 99 bytes"), std::string::npos) << big.error().message;
  EXPECT_EQ(read_file(dir / "big.json", 100)->size(), 100u);
  ASSERT_EQ(::mkfifo((dir / "pipe.json").c_str(), 0600), 0);
  auto pipe = read_file(dir / "pipe.json");
  ASSERT_FALSE(pipe.ok());
  EXPECT_NE(pipe.error().message.find("is not a regular file"), std::string::npos) << pipe.error().message;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace octaray
