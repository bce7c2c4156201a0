// glTF importer (DESIGN section 5), input: every encoding of the same
// triangles, quantized data, external files, skipped primitives, and each
// kind of bad input rejected with an Error that names it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/geometric.hpp>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "gltf_test_support.hpp"
#include "octaray/gltf.hpp"
#include "octaray/log.hpp"

namespace octaray::test {
namespace {

// ---- encodings -------------------------------------------------------------------

TEST(GltfFormats, EveryEncodingGivesTheSameTriangles) {
  SoupMesh soup = random_soup(11, 60);
  std::vector<MeshTriangle> want = as_triangles(soup.corners);
  for (int variant = 0; variant < 10; ++variant) {
    auto gen = load_ok(encode_soup(soup, variant), {.transform = k_identity});
    ASSERT_TRUE(gen) << variant;
    ASSERT_EQ(gen->triangles().size(), want.size()) << variant;
    for (std::size_t t = 0; t < want.size(); ++t) {
      for (int k = 0; k < 3; ++k) ASSERT_EQ(gen->triangles()[t].corner[k], want[t].corner[k]) << variant;
    }
  }
}

TEST(GltfFormats, OtherModesAreSkippedWithAWarning) {
  GltfWriter w = one_triangle();
  nlohmann::json points = w.doc()["meshes"][0]["primitives"][0];
  points["mode"] = 0;
  w.doc()["meshes"][0]["primitives"].push_back(points);
  std::vector<std::string> warnings;
  set_log_callback([&](LogLevel, std::string_view m) { warnings.emplace_back(m); });
  auto gen = load_ok(w.gltf());
  set_log_callback({});
  ASSERT_TRUE(gen);
  EXPECT_EQ(gen->stats().primitives, 1u);
  EXPECT_EQ(gen->stats().skipped_primitives, 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("not TRIANGLES"), std::string::npos) << warnings[0];
}

TEST(GltfFormats, QuantizedPositionsNeedTheExtension) {
  std::vector<std::uint16_t> q = {0, 0, 0, 65535, 0, 0, 0, 65535, 32768};
  GltfWriter w;
  int pos = w.add_accessor(w.add_view(q.data(), q.size() * 2), k_gl_ushort, 3, "VEC3", 0, true);
  w.add_node({{"mesh", w.add_mesh(pos)}});
  w.set_scene({0});
  EXPECT_NE(load_error(w.gltf()).find("KHR_mesh_quantization"), std::string::npos) << load_error(w.gltf());
  w.doc()["extensionsUsed"] = {"KHR_mesh_quantization"};
  w.doc()["extensionsRequired"] = {"KHR_mesh_quantization"};
  auto gen = load_ok(w.gltf(), {.transform = k_identity});
  ASSERT_TRUE(gen);
  EXPECT_EQ(gen->triangles()[0].corner[2], glm::dvec3(0.0, 1.0, 32768.0 / 65535.0));
}

TEST(GltfFormats, ExternalBufferNextToTheFile) {
  SoupMesh soup = random_soup(5, 10);
  GltfWriter w;
  w.add_node({{"mesh", w.add_mesh(w.add_vec3(soup.corners))}});
  w.set_scene({0});
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("octaray_gltf_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  w.doc()["buffers"] = {{{"byteLength", w.buffer().size()}, {"uri", "mesh.bin"}}};
  std::ofstream(dir / "mesh.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(w.buffer().data()), w.buffer().size());
  std::vector<std::uint8_t> text = w.gltf();
  std::ofstream(dir / "mesh.gltf", std::ios::binary).write(reinterpret_cast<const char*>(text.data()), text.size());
  auto from_file = load_gltf_generator({.path = dir / "mesh.gltf", .transform = k_identity});
  EXPECT_TRUE(from_file.ok()) << from_file.error().message;
  if (from_file.ok()) {
    EXPECT_EQ((*from_file)->triangles().size(), 10u);
  }
  // The same bytes from memory may not reach the file system.
  EXPECT_NE(load_error(text).find("mesh.bin"), std::string::npos) << load_error(text);
  std::filesystem::remove_all(dir);
}

// External URIs resolve inside the model's folder only (after symlinks),
// name regular files within the size limits, and say why when they do not;
// a pipe never hangs the load. MeshDesc::allow_outside_folder lifts the
// folder rule for trusted models.
TEST(GltfFormats, UrisStayInsideTheModelsFolder) {
  namespace fs = std::filesystem;
  SoupMesh soup = random_soup(5, 100);
  GltfWriter w;
  w.add_node({{"mesh", w.add_mesh(w.add_vec3(soup.corners))}});
  w.set_scene({0});
  fs::path dir = fs::temp_directory_path() / ("octaray_gltf_uris_" + std::to_string(::getpid()));
  fs::path model = dir / "model";
  fs::create_directories(model / "sub");
  auto write_bin = [&](const fs::path& p) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(w.buffer().data()), w.buffer().size());
  };
  write_bin(dir / "secret.bin");
  write_bin(model / "inside.bin");
  fs::create_symlink("../secret.bin", model / "link.bin");
  ASSERT_EQ(::mkfifo((model / "pipe.bin").c_str(), 0600), 0);
  auto load = [&](const std::string& uri, MeshDesc desc) {
    w.doc()["buffers"] = {{{"byteLength", w.buffer().size()}, {"uri", uri}}};
    std::vector<std::uint8_t> text = w.gltf();
    std::ofstream(model / "mesh.gltf", std::ios::binary).write(reinterpret_cast<const char*>(text.data()), text.size());
    desc.path = model / "mesh.gltf";
    desc.transform = k_identity;
    return load_gltf_generator(desc);
  };
  auto refused = [&](const std::string& uri, const std::string& expect, MeshDesc desc = {}) {
    auto r = load(uri, desc);
    ASSERT_FALSE(r.ok()) << uri;
    EXPECT_NE(r.error().message.find(expect), std::string::npos) << uri << ": " << r.error().message;
  };
  for (const char* uri : {"inside.bin", "sub/../inside.bin", "./inside.bin"}) {
    auto r = load(uri, {});
    ASSERT_TRUE(r.ok()) << uri << ": " << r.error().message;
    EXPECT_EQ((*r)->triangles().size(), 100u);
  }
  const std::string outside = "names a file outside the model's folder";
  refused("../secret.bin", "URI '../secret.bin' " + outside);
  refused((dir / "secret.bin").string(), "is an absolute path; glTF URIs are relative to the model's file");
  refused("link.bin", "URI 'link.bin' " + outside);  // a link inside that leads out
  refused("%2e%2e/secret.bin", outside);             // percent-encoded ".."
  for (const char* uri : {"../secret.bin", "link.bin"}) {
    auto trusted = load(uri, {.allow_outside_folder = true});
    EXPECT_TRUE(trusted.ok()) << trusted.error().message;
  }
  refused("pipe.bin", "URI 'pipe.bin' names a pipe, socket or device, not a regular file");
  refused("sub", "URI 'sub' names a directory, not a file");
  refused("inside.bin", "over the limit of 1000 bytes", {.max_file_bytes = 1000});  // the buffer (1200 bytes), not the .gltf
  refused("inside.bin", "its JSON is ", {.max_json_bytes = 64});
  fs::remove_all(dir);
}

// ---- bad input ---------------------------------------------------------------------

// Each fault is reported by an Error that names it; none crashes.
TEST(GltfErrors, EachFaultNamesItself) {
  struct Case {
    const char* what;
    std::function<void(GltfWriter&)> breaks;
    const char* message;  // a part of the expected error
  };
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Case cases[] = {
      {"accessor past its view", [](GltfWriter& w) { w.doc()["accessors"][0]["count"] = 1000; }, "read past the end"},
      {"huge count", [](GltfWriter& w) { w.doc()["accessors"][0]["count"] = 1ull << 62; }, "read past the end"},
      {"view past its buffer", [](GltfWriter& w) { w.doc()["bufferViews"][0]["byteOffset"] = 1 << 20; },
       "past its buffer"},
      {"no such view", [](GltfWriter& w) { w.doc()["accessors"][0]["bufferView"] = 9; }, "bufferView"},
      {"index out of range", [](GltfWriter& w) { w.buffer()[36] = 7; }, "index 0 is 7"},
      {"NaN position", [&](GltfWriter& w) { std::memcpy(w.buffer().data() + 4, &nan, 4); }, "not finite"},
      {"infinite position", [&](GltfWriter& w) { std::memcpy(w.buffer().data() + 16, &inf, 4); }, "not finite"},
      {"zero triangles", [](GltfWriter& w) { w.doc()["accessors"][1]["count"] = 0; }, "no triangles"},
      {"no meshes in the scene", [](GltfWriter& w) { w.doc()["nodes"][0].erase("mesh"); }, "no triangles"},
      {"required extension", [](GltfWriter& w) { w.doc()["extensionsRequired"] = {"KHR_draco_mesh_compression"}; },
       "requires extension KHR_draco_mesh_compression"},
      {"node cycle", [](GltfWriter& w) { w.doc()["nodes"][0]["children"] = {0}; }, "not a tree"},
      {"no such node", [](GltfWriter& w) { w.doc()["scenes"][0]["nodes"] = {4}; }, "node 4 does not exist"},
      {"no such mesh", [](GltfWriter& w) { w.doc()["nodes"][0]["mesh"] = 3; }, "mesh 3 does not exist"},
      {"no such material", [](GltfWriter& w) { w.doc()["meshes"][0]["primitives"][0]["material"] = 2; },
       "material 2 does not exist"},
      {"bad matrix",
       [](GltfWriter& w) {
         w.doc()["nodes"][0]["matrix"] = {1, 0, 0};
       },
       "matrix"},
      {"zero quaternion",
       [](GltfWriter& w) {
         w.doc()["nodes"][0]["rotation"] = {0, 0, 0, 0};
       },
       "zero quaternion"},
      {"sparse accessor",
       [](GltfWriter& w) {
         w.doc()["accessors"][0]["sparse"] = {
             {"count", 1}, {"indices", {{"bufferView", 1}, {"componentType", 5123}}}, {"values", {{"bufferView", 0}}}};
       },
       "sparse"},
      {"signed indices", [](GltfWriter& w) { w.doc()["accessors"][1]["componentType"] = 5122; }, "componentType 5122"},
      {"no POSITION", [](GltfWriter& w) { w.doc()["meshes"][0]["primitives"][0]["attributes"].erase("POSITION"); },
       "no POSITION"},
      {"no scenes", [](GltfWriter& w) { w.doc().erase("scenes"), w.doc().erase("scene"); }, "no scenes"},
      {"point-sized scene", [](GltfWriter& w) { std::fill(w.buffer().begin(), w.buffer().begin() + 36, 0); },
       "one point"},
  };
  for (const Case& c : cases) {
    GltfWriter w = one_triangle();
    c.breaks(w);
    for (const auto& bytes : {w.gltf(), w.glb()}) {
      std::string error = load_error(bytes);
      EXPECT_NE(error.find(c.message), std::string::npos) << c.what << ": " << error;
    }
  }
}

TEST(GltfErrors, BrokenFilesAndSettings) {
  EXPECT_NE(load_gltf_generator({.path = "/nonexistent/model.glb"}).error().message.find("no such file"),
            std::string::npos);
  std::string broken = R"({"asset": {"version": "2.0"}, "nodes": [)";
  std::string error = load_error(std::vector<std::uint8_t>(broken.begin(), broken.end()));
  EXPECT_NE(error.find("parse error"), std::string::npos) << error;
  EXPECT_FALSE(load_error({}).empty());
  std::vector<std::uint8_t> glb = one_triangle().glb();
  for (std::size_t cut : {std::size_t{3}, std::size_t{12}, std::size_t{24}, glb.size() / 2, glb.size() - 4}) {
    std::vector<std::uint8_t> truncated(glb.begin(), glb.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_NE(load_error(truncated), "(loaded)") << "cut at " << cut;
  }
  std::string deep =
      R"({"asset": {"version": "2.0"}, "extras": )" + std::string(100000, '[') + std::string(100000, ']') + "}";
  error = load_error(std::vector<std::uint8_t>(deep.begin(), deep.end()));
  EXPECT_NE(error.find("nested deeper"), std::string::npos) << error;
  EXPECT_NE(load_error(one_triangle().gltf(), {.scene = 5}).find("scene 5 does not exist"), std::string::npos);
  EXPECT_NE(load_error(one_triangle().gltf(), {.margin = 0.6f}).find("margin"), std::string::npos);
  GltfWriter big = one_triangle();
  EXPECT_NE(load_error(big.gltf(), {.max_triangles = 0}).find("max_triangles"), std::string::npos);
  glm::mat4 overflow(1e30f);
  overflow[3][3] = 1.0f;
  EXPECT_NE(load_error(big.gltf(), {.transform = overflow * overflow}).find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace octaray::test
