// glTF importer (DESIGN section 5), voxels: solid voxels against a brute
// force of clipping, classify() against the voxels it covers, the built SVO
// against sample(), node transforms against the mesh flattened by hand,
// texture colours against texels decoded here, solid fill against rays
// cast here. Input formats and bad input: gltf_input_test.cpp.
#include "octaray/gltf.hpp"

#include <gtest/gtest.h>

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
#include "import/tinygltf_config.hpp"
#include "octaray/builder.hpp"
#include "octaray/image_io.hpp"
#include "octaray/log.hpp"

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace octaray::test {
namespace {

TEST(GltfVoxelise, RandomMeshesMatchBruteForce) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    SoupMesh soup = random_soup(seed, seed <= 5 ? 20 : 80);
    if (seed % 5 == 1) soup.corners.resize(std::min<std::size_t>(soup.corners.size(), 255));  // u8 indices
    soup.corners.resize(soup.corners.size() / 3 * 3);
    auto gen = load_ok(encode_soup(soup, static_cast<int>(seed)), {.transform = k_identity});
    ASSERT_TRUE(gen);
    std::vector<MeshTriangle> expected = as_triangles(soup.corners);
    ASSERT_EQ(gen->triangles().size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      for (int k = 0; k < 3; ++k) ASSERT_EQ(gen->triangles()[i].corner[k], expected[i].corner[k]) << i;
    }
    Grid want = brute_force_voxels(expected, k_depth);
    Grid got = sampled_voxels(*gen, k_depth);
    EXPECT_GT(count(want), 0u);
    ASSERT_EQ(got, want) << count(got) << " solid voxels sampled, " << count(want) << " by brute force";
    expect_classify_exact(*gen, want, k_depth);
    expect_svo_matches(*gen, k_depth);
  }
}

// Coincident triangles (each repeated 12 times, as a mesh instanced in
// place) voxelise as the mesh does, and the binning octree stops where
// splitting no longer sorts them. It still splits to its deepest level
// along the lines where copies of two triangles meet, and around a
// cluster of copies that fits in one child (3633 nodes here),
// but no longer over every surface (1936761 nodes before).
TEST(GltfVoxelise, CoincidentTrianglesKeepTheOctreeSmall) {
  SoupMesh once = random_soup(3, 40), repeated;
  for (std::size_t t = 0; t + 2 < once.corners.size(); t += 3) {
    for (int copy = 0; copy < 12; ++copy) repeated.corners.insert(repeated.corners.end(), once.corners.begin() + t, once.corners.begin() + t + 3);
  }
  auto single = load_ok(encode_soup(once, 0), {.transform = k_identity});
  auto many = load_ok(encode_soup(repeated, 0), {.transform = k_identity});
  ASSERT_TRUE(single && many);
  Grid want = brute_force_voxels(as_triangles(once.corners), k_depth);
  ASSERT_EQ(sampled_voxels(*many, k_depth), want);
  expect_classify_exact(*many, want, k_depth);
  std::printf("[ OCTREE   ] 40 triangles: %u nodes, level %d; each 12 times: %u nodes, level %d\n",
              single->stats().octree_nodes, single->stats().octree_levels, many->stats().octree_nodes,
              many->stats().octree_levels);
  EXPECT_LT(many->stats().octree_nodes, 10000u);
}

TEST(GltfVoxelise, TouchingCountsAndDeepQueriesAgree) {
  // An axis-aligned square exactly on the plane x = 0.5 touches the voxels
  // on both sides; a query deeper than the binning octree still agrees.
  std::vector<glm::vec3> quad = {{0.5f, 0.25f, 0.25f}, {0.5f, 0.75f, 0.25f}, {0.5f, 0.75f, 0.75f},
                                 {0.5f, 0.25f, 0.25f}, {0.5f, 0.75f, 0.75f}, {0.5f, 0.25f, 0.75f}};
  GltfWriter w;
  w.add_node({{"mesh", w.add_mesh(w.add_vec3(quad))}});
  w.set_scene({0});
  auto gen = load_ok(w.gltf(), {.transform = k_identity});
  ASSERT_TRUE(gen);
  for (int depth : {3, 6, 12}) {
    int half = 1 << (depth - 1);
    EXPECT_NE(gen->sample({half - 1, half, half}, depth), k_empty) << depth;
    EXPECT_NE(gen->sample({half, half, half}, depth), k_empty) << depth;
    EXPECT_EQ(gen->sample({half + 1, half, half}, depth), k_empty) << depth;
  }
  Grid solid = sampled_voxels(*gen, k_depth);
  expect_sandwiched(solid, gen->triangles(), k_depth);
  EXPECT_EQ(count(solid), 2u * 34 * 34);  // y, z in 15..48: voxels 15 and 48 touch with a face
}

// ---- files in ../shared/models ------------------------------------------------

std::filesystem::path model_path(const std::string& name) {
  return std::filesystem::path(OCTARAY_SOURCE_DIR) / ".." / "shared" / "models" / name;
}

#define REQUIRE_MODEL(path) \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "model not found: " << (path)

// Reads POSITION and indices of a single-primitive file with tinygltf and
// fits them as MeshDesc's default says, here, independently of the loader.
std::vector<MeshTriangle> fitted_triangles_of(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                           void*) { return true; },
                        nullptr);
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) << err;
  const tinygltf::Primitive& prim = model.meshes.at(0).primitives.at(0);
  auto bytes_of = [&](int accessor, std::size_t i, std::size_t element) {
    const tinygltf::Accessor& a = model.accessors.at(accessor);
    const tinygltf::BufferView& v = model.bufferViews.at(a.bufferView);
    std::size_t stride = v.byteStride ? v.byteStride : element;
    return model.buffers.at(v.buffer).data.data() + v.byteOffset + a.byteOffset + i * stride;
  };
  const tinygltf::Accessor& idx = model.accessors.at(prim.indices);
  int pos = prim.attributes.at("POSITION");
  std::vector<glm::dvec3> corners;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (std::size_t i = 0; i < model.accessors.at(pos).count; ++i) {
    glm::vec3 p;
    std::memcpy(&p, bytes_of(pos, i, 12), 12);
    lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
  }
  double scale = (1.0 - 2.0 * double(MeshDesc{}.margin)) / std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  for (std::size_t i = 0; i < idx.count; ++i) {
    std::uint32_t k = 0;
    std::size_t size = idx.componentType == k_gl_uint ? 4 : 2;
    std::memcpy(&k, bytes_of(prim.indices, i, size), size);
    glm::vec3 p;
    std::memcpy(&p, bytes_of(pos, k, 12), 12);
    corners.push_back(0.5 + (glm::dvec3(p) - 0.5 * (lo + hi)) * scale);
  }
  std::vector<MeshTriangle> tris(corners.size() / 3);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) tris[t].corner[k] = corners[t * 3 + k];
  }
  return tris;
}

class GltfModels : public ::testing::TestWithParam<const char*> {};

TEST_P(GltfModels, MatchBruteForceAndBuildExactly) {
  std::filesystem::path path = model_path(GetParam());
  REQUIRE_MODEL(path);
  auto loaded = load_gltf_generator({.path = path});
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const MeshGenerator& gen = **loaded;
  std::vector<MeshTriangle> fitted = fitted_triangles_of(path);
  ASSERT_EQ(gen.triangles().size(), fitted.size());
  for (std::size_t t = 0; t < fitted.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_LT(glm::length(gen.triangles()[t].corner[k] - fitted[t].corner[k]), 1e-12) << "triangle " << t;
    }
  }
  Grid want = brute_force_voxels(gen.triangles(), k_depth);
  Grid got = sampled_voxels(gen, k_depth);
  ASSERT_EQ(got, want) << count(got) << " solid voxels sampled, " << count(want) << " by brute force";
  expect_svo_matches(gen, k_depth);
  std::printf("[ %s ] %llu triangles, %zu solid voxels at depth %d, octree %u nodes, load %.0f ms\n", GetParam(),
              static_cast<unsigned long long>(gen.stats().triangles), count(got), k_depth, gen.stats().octree_nodes,
              gen.stats().load_ms);
}

INSTANTIATE_TEST_SUITE_P(Gltf, GltfModels,
                         ::testing::Values("spot/spot_textured.glb", "stanford-bunny/bun_zipper.glb",
                                           "stanford-dragon/dragon_vrip_res2.glb"),
                         [](const auto& info) {
                           return std::string(info.index == 0 ? "spot" : info.index == 1 ? "bunny" : "dragon");
                         });

// ---- node transforms ---------------------------------------------------------

glm::dmat4 trs(glm::dvec3 t, glm::dvec4 q_xyzw, glm::dvec3 s) {
  // Rotation matrix from a unit quaternion written out (not through glm's
  // quaternion code, which the loader uses).
  double x = q_xyzw.x, y = q_xyzw.y, z = q_xyzw.z, w = q_xyzw.w;
  glm::dmat4 r(1.0);
  r[0] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w), 0};
  r[1] = {2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w), 0};
  r[2] = {2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y), 0};
  glm::dmat4 m = r;
  for (int c = 0; c < 3; ++c) m[c] *= s[c];
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

nlohmann::json trs_json(glm::dvec3 t, glm::dvec4 q, glm::dvec3 s) {
  return {{"translation", {t.x, t.y, t.z}}, {"rotation", {q.x, q.y, q.z, q.w}}, {"scale", {s.x, s.y, s.z}}};
}

std::vector<glm::vec3> transformed(const std::vector<glm::vec3>& v, const glm::dmat4& m) {
  std::vector<glm::vec3> out;
  for (const glm::vec3& p : v) out.push_back(glm::vec3(m * glm::dvec4(glm::dvec3(p), 1.0)));
  return out;
}

// Corners on a 1/64 grid and transforms by 90/180 degree turns, powers of
// two and dyadic shifts: every product is exact, so the nested and the
// flattened file must give identical triangles and voxels.
TEST(GltfNodes, NestedTransformsMatchFlattened) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> grid(-16, 16);
  std::vector<glm::vec3> mesh;
  for (int i = 0; i < 30 * 3; ++i) mesh.push_back(glm::vec3(grid(rng), grid(rng), grid(rng)) / 64.0f);

  glm::dmat4 root = trs({0.5, 0.5, 0.5}, {0, 0, 0, 1}, {1, 1, 1});
  glm::dmat4 a = trs({0.125, 0, 0}, {0, 1, 0, 0}, {0.5, 0.5, 0.5});  // 180 degrees about y
  glm::dmat4 c(0.0);                                                 // 90 degrees about z, as a matrix
  c[0][1] = 1, c[1][0] = -1, c[2][2] = 1, c[3] = {0, 0.25, 0, 1};
  glm::dmat4 b = trs({-0.25, 0.125, 0}, {1, 0, 0, 0}, {2, 1, 0.5});  // 180 degrees about x

  GltfWriter nested;
  int m = nested.add_mesh(nested.add_vec3(mesh));
  std::vector<double> c_values(&c[0][0], &c[0][0] + 16);
  nlohmann::json a_node = trs_json({0.125, 0, 0}, {0, 1, 0, 0}, {0.5, 0.5, 0.5});
  a_node["mesh"] = m, a_node["children"] = {2};
  nlohmann::json b_node = trs_json({-0.25, 0.125, 0}, {1, 0, 0, 0}, {2, 1, 0.5});
  b_node["mesh"] = m;
  nested.add_node({{"translation", {0.5, 0.5, 0.5}}, {"children", {1, 3}}});
  nested.add_node(a_node);
  nested.add_node({{"matrix", c_values}, {"mesh", m}});
  nested.add_node(b_node);
  nested.set_scene({0});

  GltfWriter flat;  // depth-first order: a, c (child of a), b
  std::vector<glm::vec3> all = transformed(mesh, root * a);
  for (const auto& part : {transformed(mesh, root * a * c), transformed(mesh, root * b)}) {
    all.insert(all.end(), part.begin(), part.end());
  }
  flat.add_node({{"mesh", flat.add_mesh(flat.add_vec3(all))}});
  flat.set_scene({0});

  auto g_nested = load_ok(nested.gltf(), {.transform = k_identity});
  auto g_flat = load_ok(flat.glb(), {.transform = k_identity});
  ASSERT_TRUE(g_nested && g_flat);
  ASSERT_EQ(g_nested->triangles().size(), g_flat->triangles().size());
  for (std::size_t t = 0; t < g_flat->triangles().size(); ++t) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(g_nested->triangles()[t].corner[k], g_flat->triangles()[t].corner[k]) << t;
  }
  Grid voxels = sampled_voxels(*g_nested, k_depth);
  EXPECT_GT(count(voxels), 100u);
  EXPECT_EQ(voxels, sampled_voxels(*g_flat, k_depth));
  expect_sandwiched(voxels, g_flat->triangles(), k_depth);
}

// Arbitrary rotations and scales: the loader's matrices against the ones
// written out above, to rounding.
TEST(GltfNodes, GeneralTrsMatchesReferenceMatrices) {
  std::vector<glm::vec3> tri = {{0.1f, 0.2f, 0.3f}, {-0.2f, 0.1f, 0.05f}, {0.0f, -0.15f, 0.2f}};
  glm::dvec4 q1 = glm::normalize(glm::dvec4(0.3, -0.5, 0.7, 0.4)),
             q2 = glm::normalize(glm::dvec4(-0.1, 0.2, 0.05, 0.9));
  GltfWriter w;
  int m = w.add_mesh(w.add_vec3(tri));
  nlohmann::json outer = trs_json({0.4, 0.5, 0.6}, q1, {1.5, 0.75, 1.25});
  outer["children"] = {1};
  nlohmann::json inner = trs_json({0.05, -0.1, 0.02}, q2, {0.5, 2.0, 1.0});
  inner["mesh"] = m;
  w.add_node(outer);
  w.add_node(inner);
  w.set_scene({0});
  glm::mat4 to_volume = glm::mat4(0.5f);
  to_volume[3] = {0.25f, 0.25f, 0.25f, 1.0f};
  auto gen = load_ok(w.gltf(), {.transform = to_volume});
  ASSERT_TRUE(gen);
  glm::dmat4 world = glm::dmat4(to_volume) * trs({0.4, 0.5, 0.6}, q1, {1.5, 0.75, 1.25}) *
                     trs({0.05, -0.1, 0.02}, q2, {0.5, 2.0, 1.0});
  std::vector<glm::vec3> want = transformed(tri, world);
  for (int k = 0; k < 3; ++k) EXPECT_LT(glm::length(gen->triangles()[0].corner[k] - glm::dvec3(want[k])), 1e-6) << k;
}

// A mirroring node (negative determinant) flips the winding; the front face
// and so the geometric normal must stay where the file meant it.
TEST(GltfNodes, MirroredNodeKeepsFrontFace) {
  std::vector<glm::vec3> tri = {{-0.4f, -0.4f, 0.0f}, {0.4f, -0.4f, 0.0f}, {0.0f, 0.4f, 0.0f}};  // faces +z
  for (double sx : {1.0, -1.0}) {
    GltfWriter w;
    w.add_node({{"mesh", w.add_mesh(w.add_vec3(tri))}, {"translation", {0.5, 0.5, 0.5}}, {"scale", {sx, 1.0, 1.0}}});
    w.set_scene({0});
    auto gen = load_ok(w.gltf(), {.transform = k_identity});
    ASSERT_TRUE(gen);
    Payload p = gen->sample({32, 30, 32}, k_depth);
    ASSERT_NE(p, k_empty);
    EXPECT_GT(payload_normal(p).z, 0.99f) << "scale x " << sx;
  }
}

// ---- texture colour ------------------------------------------------------------

struct SpotFile {
  std::vector<glm::vec2> uv;  // per corner, in triangle order
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // decoded here with stb_image
};

SpotFile read_spot(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  loader.SetImageLoader(
      [](tinygltf::Image* img, const int, std::string*, std::string*, int, int, const unsigned char* bytes, int size,
         void*) {
        int w = 0, h = 0, c = 0;
        stbi_uc* px = stbi_load_from_memory(bytes, size, &w, &h, &c, 4);
        if (!px) return false;
        img->width = w, img->height = h, img->component = 4, img->bits = 8;
        img->image.assign(px, px + static_cast<std::size_t>(w) * h * 4);
        stbi_image_free(px);
        return true;
      },
      nullptr);
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) << err;
  const tinygltf::Primitive& prim = model.meshes.at(0).primitives.at(0);
  auto data = [&](int accessor) {
    const tinygltf::Accessor& a = model.accessors.at(accessor);
    const tinygltf::BufferView& v = model.bufferViews.at(a.bufferView);
    return model.buffers.at(v.buffer).data.data() + v.byteOffset + a.byteOffset;
  };
  const tinygltf::Accessor& idx = model.accessors.at(prim.indices);
  EXPECT_EQ(idx.componentType, k_gl_ushort);
  SpotFile f;
  for (std::size_t i = 0; i < idx.count; ++i) {
    std::uint16_t k;
    std::memcpy(&k, data(prim.indices) + 2 * i, 2);
    glm::vec2 uv;
    std::memcpy(&uv, data(prim.attributes.at("TEXCOORD_0")) + 8 * k, 8);  // tightly packed VEC2 (stride 8)
    f.uv.push_back(uv);
  }
  const tinygltf::Image& img = model.images.at(0);
  f.width = img.width, f.height = img.height, f.rgba = img.image;
  return f;
}

TEST(GltfTexture, SpotColoursAreTheTexelsAtTheirUv) {
  std::filesystem::path path = model_path("spot/spot_textured.glb");
  REQUIRE_MODEL(path);
  auto loaded = load_gltf_generator({.path = path});
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const MeshGenerator& gen = **loaded;
  EXPECT_EQ(gen.stats().textures, 1u);
  SpotFile spot = read_spot(path);
  ASSERT_EQ(spot.uv.size(), gen.triangles().size() * 3);
  int n = 1 << k_depth, checked = 0, ambiguous = 0;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> coord(0, n - 1);
  while (checked < 150 && checked + ambiguous < 5000) {
    glm::ivec3 v(coord(rng), coord(rng), coord(rng));
    Payload p = gen.sample(v, k_depth);
    if (p == k_empty) continue;
    glm::dvec3 lo = glm::dvec3(v) / double(n), centre = lo + 0.5 / n;
    // Nearest touching triangle, found here over all triangles.
    double best = 1e300, second = 1e300;
    std::size_t pick = 0;
    glm::dvec3 weights(0.0);
    for (std::size_t t = 0; t < gen.triangles().size(); ++t) {
      if (!clip_touches(gen.triangles()[t], lo, lo + 1.0 / n)) continue;
      auto [w, d2] = nearest_on_triangle(gen.triangles()[t], centre);
      if (d2 < best)
        second = best, best = d2, pick = t, weights = w;
      else
        second = std::min(second, d2);
    }
    glm::dvec2 uv = weights.x * glm::dvec2(spot.uv[pick * 3]) + weights.y * glm::dvec2(spot.uv[pick * 3 + 1]) +
                    weights.z * glm::dvec2(spot.uv[pick * 3 + 2]);
    glm::dvec2 texel = uv * glm::dvec2(spot.width, spot.height);
    auto near_edge = [](double x) { return std::abs(x - std::round(x)) < 1e-3; };
    if (second - best < 1e-12 || near_edge(texel.x) || near_edge(texel.y)) {
      ++ambiguous;  // two triangles equally near, or the UV on a texel border: rounding decides
      continue;
    }
    auto wrap = [](double t, int size) {
      return static_cast<std::size_t>(((static_cast<long>(std::floor(t)) % size) + size) % size);
    };
    const std::uint8_t* rgba = &spot.rgba[(wrap(texel.y, spot.height) * spot.width + wrap(texel.x, spot.width)) * 4];
    glm::vec3 want(srgb_to_linear(rgba[0] / 255.0f), srgb_to_linear(rgba[1] / 255.0f),
                   srgb_to_linear(rgba[2] / 255.0f));
    glm::vec3 got = payload_color(p);
    EXPECT_NEAR(got.x, want.x, 0.5 / 31 + 1e-4) << "voxel " << v.x << "," << v.y << "," << v.z;
    EXPECT_NEAR(got.y, want.y, 0.5 / 63 + 1e-4) << "voxel " << v.x << "," << v.y << "," << v.z;
    EXPECT_NEAR(got.z, want.z, 0.5 / 31 + 1e-4) << "voxel " << v.x << "," << v.y << "," << v.z;
    ++checked;
  }
  EXPECT_EQ(checked, 150) << ambiguous << " ambiguous voxels skipped";
}

// A quad on z = 0.5 with UVs running from -1 to 2 over a 2 x 2 texture:
// each wrap mode, the base colour factor and COLOR_0 against the texel
// computed here.
TEST(GltfTexture, WrapModesFactorAndVertexColour) {
  const std::uint8_t texels[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
  std::vector<std::uint8_t> png;
  stbi_write_png_to_func(
      [](void* out, void* data, int size) {
        auto* bytes = static_cast<std::uint8_t*>(data);
        static_cast<std::vector<std::uint8_t>*>(out)->insert(static_cast<std::vector<std::uint8_t>*>(out)->end(), bytes,
                                                             bytes + size);
      },
      &png, 2, 2, 4, texels, 8);
  const int modes[3] = {10497, 33071, 33648};  // REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT
  for (int mode : modes) {
    GltfWriter w;
    std::vector<glm::vec3> quad = {{0, 0, 0.5f}, {1, 0, 0.5f}, {1, 1, 0.5f}, {0, 1, 0.5f}};
    std::vector<glm::vec2> uv = {{-1, -1}, {2, -1}, {2, 2}, {-1, 2}};
    std::vector<glm::vec3> colour(4, glm::vec3(1.0f, 0.5f, 1.0f));
    int pos = w.add_vec3(quad), tex = w.add_vec2(uv), col = w.add_vec3(colour);
    int idx = w.add_indices(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3});
    int image = w.add_view(png.data(), png.size());
    w.doc()["images"] = {{{"bufferView", image}, {"mimeType", "image/png"}}};
    w.doc()["samplers"] = {{{"wrapS", mode}, {"wrapT", mode}}};
    w.doc()["textures"] = {{{"source", 0}, {"sampler", 0}}};
    w.doc()["materials"] = {
        {{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 1, 1, 1}}, {"baseColorTexture", {{"index", 0}}}}}}};
    w.add_mesh(pos, idx, {{"TEXCOORD_0", tex}, {"COLOR_0", col}});
    w.doc()["meshes"][0]["primitives"][0]["material"] = 0;
    w.add_node({{"mesh", 0}});
    w.set_scene({0});
    auto gen = load_ok(w.glb(), {.transform = k_identity});
    ASSERT_TRUE(gen);
    auto wrap = [mode](double t) {  // texel index along an axis of 2 texels
      long k = static_cast<long>(std::floor(t * 2));
      if (mode == 33071) return static_cast<int>(std::clamp(k, 0L, 1L));
      if (mode == 10497) return static_cast<int>(((k % 2) + 2) % 2);
      long m = ((k % 4) + 4) % 4;
      return static_cast<int>(m < 2 ? m : 3 - m);
    };
    int checked = 0;
    for (int y = 1; y < 64; y += 3)
      for (int x = 1; x < 64; x += 3) {
        glm::dvec2 u = glm::dvec2((x + 0.5) / 64, (y + 0.5) / 64) * 3.0 - 1.0;
        glm::dvec2 t = u * 2.0;
        if (std::abs(t.x - std::round(t.x)) < 0.05 || std::abs(t.y - std::round(t.y)) < 0.05) continue;
        const std::uint8_t* texel = &texels[(wrap(u.y) * 2 + wrap(u.x)) * 4];
        glm::vec3 want = glm::vec3(0.5f, 0.5f, 1.0f) * glm::vec3(texel[0], texel[1], texel[2]) / 255.0f;
        glm::vec3 got = payload_color(gen->sample({x, y, 31}, k_depth));
        EXPECT_LT(glm::length(got - want), 0.03f) << "mode " << mode << " voxel " << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 300);
  }
}

// The builder takes the finest voxels eight at a time: sample_octet() is
// exactly sample() at each voxel, where one octree leaf serves the whole
// 2x2x2 cube and where the octree is finer than the cube (its voxels then
// go one by one), and with solid fill (which asks about neighbours).
std::size_t expect_octets_are_samples(const Generator& gen, int depth) {
  const int n = 1 << depth;
  std::size_t solid = 0;
  for (int z = 0; z < n; z += 2)
    for (int y = 0; y < n; y += 2)
      for (int x = 0; x < n; x += 2) {
        Payload out[8];
        gen.sample_octet({x, y, z}, depth, out);
        for (int i = 0; i < 8; ++i) {
          glm::ivec3 v = glm::ivec3(x, y, z) + octet_offset(i);
          EXPECT_EQ(out[i], gen.sample(v, depth)) << "voxel " << v.x << "," << v.y << "," << v.z << " depth " << depth;
          solid += out[i] != k_empty;
        }
      }
  return solid;
}

TEST(GltfVoxelise, OctetsAreEightSamples) {
  SoupMesh soup = random_soup(7, 3000);
  auto gen = load_ok(encode_soup(soup, 7), {.transform = k_identity});
  ASSERT_TRUE(gen);
  ASSERT_GE(gen->stats().octree_levels, 5);  // depths below it query inner nodes
  for (int depth = 1; depth <= 7; ++depth) EXPECT_GT(expect_octets_are_samples(*gen, depth), 0u) << depth;
  std::filesystem::path path = model_path("spot/spot_textured.glb");
  if (!std::filesystem::exists(path)) {
    std::printf("[   NOTE   ] %s is absent: the solid-fill half is not run\n", path.string().c_str());
    return;
  }
  auto filled = load_gltf_generator({.path = path, .solid_fill = true});
  ASSERT_TRUE(filled.ok()) << filled.error().message;
  ASSERT_TRUE((*filled)->stats().solid_filled);
  EXPECT_GT(expect_octets_are_samples(**filled, 6), 0u);
}

// ---- solid fill ----------------------------------------------------------------

TEST(GltfSolidFill, SpotInteriorMatchesRayCasting) {
  std::filesystem::path path = model_path("spot/spot_textured.glb");
  REQUIRE_MODEL(path);
  auto surface = load_gltf_generator({.path = path});
  auto filled = load_gltf_generator({.path = path, .solid_fill = true});
  ASSERT_TRUE(surface.ok() && filled.ok());
  const MeshGenerator& gen = **filled;
  EXPECT_TRUE(gen.stats().closed);
  EXPECT_TRUE(gen.stats().solid_filled);
  Grid shell = sampled_voxels(**surface, k_depth);
  Grid inside = rays_inside(gen.triangles(), k_depth);
  int n = 1 << k_depth;
  std::size_t interior = 0, decided = 0, hidden_surface = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        std::size_t i = cell({x, y, z}, n);
        Payload p = gen.sample({x, y, z}, k_depth);
        if (shell[i]) {
          ASSERT_NE(p, k_empty);
          hidden_surface += p == gen.interior_payload();
          continue;
        }
        if (inside[i] == 2) continue;
        ++decided;
        ASSERT_EQ(p != k_empty, inside[i] == 1) << "voxel " << x << "," << y << "," << z;
        if (p != k_empty) {
          ASSERT_EQ(p, gen.interior_payload());
          ++interior;
        }
      }
  EXPECT_GT(interior, 1000u);
  EXPECT_GT(hidden_surface, 100u);
  EXPECT_GT(decided, static_cast<std::size_t>(n) * n * n * 9 / 10);
  EXPECT_FALSE(payload_has_normal(gen.interior_payload()));
  expect_svo_matches(gen, k_depth);
}

TEST(GltfSolidFill, OpenMeshFallsBackToSurfaceWithWarning) {
  std::filesystem::path path = model_path("stanford-bunny/bun_zipper.glb");
  REQUIRE_MODEL(path);
  std::vector<std::string> warnings;
  set_log_callback([&](LogLevel level, std::string_view m) {
    if (level == LogLevel::warning) warnings.emplace_back(m);
  });
  auto filled = load_gltf_generator({.path = path, .solid_fill = true});
  set_log_callback({});
  ASSERT_TRUE(filled.ok()) << filled.error().message;
  EXPECT_FALSE((*filled)->stats().closed);
  EXPECT_FALSE((*filled)->stats().solid_filled);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("not closed"), std::string::npos) << warnings[0];
  EXPECT_EQ(sampled_voxels(**filled, 5), brute_force_voxels((*filled)->triangles(), 5));
}

// A closed 12-triangle file (found by tests/fuzz/gltf_fuzz.cpp): a node
// matrix with a projective row stretches its cube into slivers 1e36 long
// that meet near one point, so no inside label can be decided: each of the octree's
// subtrees stops trying after 64 (every try cost up to 32 x 32 path tests:
// 1.5 s and 14 s under the sanitizers for 1 KB), and the fill is dropped
// with a warning: the voxels are those of the surface alone.
TEST(GltfSolidFill, UndecidableInsideFallsBackToSurface) {
  std::filesystem::path path = std::filesystem::path(OCTARAY_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / "slow_labels.glb";
  std::vector<std::string> warnings;
  set_log_callback([&](LogLevel level, std::string_view m) {
    if (level == LogLevel::warning) warnings.emplace_back(m);
  });
  auto mesh = load_gltf_generator({.path = path, .solid_fill = true});
  set_log_callback({});
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  EXPECT_TRUE((*mesh)->stats().closed);
  EXPECT_FALSE((*mesh)->stats().solid_filled);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("could not be decided robustly (faces that coincide or cross); solid_fill is ignored"),
            std::string::npos)
      << warnings[0];
  auto surface = load_gltf_generator({.path = path});  // what the fill falls back to
  ASSERT_TRUE(surface.ok()) << surface.error().message;
  EXPECT_EQ(sampled_voxels(**mesh, 5), sampled_voxels(**surface, 5));
}

TEST(GltfSolidFill, SameTreeForEveryThreadCount) {
  std::filesystem::path path = model_path("spot/spot_textured.glb");
  REQUIRE_MODEL(path);
  auto gen = load_gltf_generator({.path = path, .solid_fill = true});
  ASSERT_TRUE(gen.ok());
  auto one = build(**gen, {.depth = 7, .threads = 1});
  auto two = build(**gen, {.depth = 7, .threads = 2});
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_TRUE(std::ranges::equal(one->words(), two->words()));
  EXPECT_EQ(one->root().payload, two->root().payload);
}

}  // namespace
}  // namespace octaray::test
