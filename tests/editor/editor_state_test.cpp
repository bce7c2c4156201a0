// The editor without a window: EditorState in a headless EGL context, driven
// through the same setters the panels call.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "editor_state.hpp"
#include "octaray/atomic_file.hpp"
#include "octaray/builder.hpp"
#include "octaray/svo_file.hpp"
#include "octaray/gl/headless_context.hpp"
#include "octaray/image_io.hpp"

namespace octaray::editor {
namespace {

namespace fs = std::filesystem;
constexpr double k_build_timeout_s = 120.0;

// One context for the whole binary (contexts are slow to make on llvmpipe).
gl::HeadlessContext& context() {
  static auto ctx = [] {
    auto c = gl::HeadlessContext::create({.debug_output = false});
    if (!c) {
      ADD_FAILURE() << c.error().message;
      std::abort();
    }
    return std::move(*c);
  }();
  return *ctx;
}

std::unique_ptr<EditorState> make_state(const EditorStateDesc& desc = {}) {
  (void)context().make_current();
  auto state = EditorState::create(desc);
  if (!state) {
    ADD_FAILURE() << state.error().message;
    return nullptr;
  }
  return std::move(*state);
}

fs::path data(const char* name) { return fs::path(OCTARAY_TEST_DATA) / name; }
fs::path work(const std::string& name) {
  fs::create_directories(OCTARAY_TEST_WORK);
  return fs::path(OCTARAY_TEST_WORK) / name;
}

std::vector<glm::vec3> frame(EditorState& state, int width, int height) {
  Status s = state.render_viewport(width, height);
  EXPECT_TRUE(s) << s.error().message;
  auto color = state.renderer().read_color();
  EXPECT_TRUE(color) << color.error().message;
  return color ? *color : std::vector<glm::vec3>{};
}

int srgb8(float linear) { return static_cast<int>(std::lround(linear_to_srgb(linear) * 255.0f)); }

// Largest channel difference of a pixel, in 8-bit sRGB steps.
int pixel_difference(glm::vec3 a, glm::vec3 b) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(srgb8(a[c]) - srgb8(b[c])));
  return d;
}

std::size_t pixels_differing(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b, int tolerance) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) n += pixel_difference(a[i], b[i]) > tolerance;
  return n;
}

TEST(EditorState, ChangingAParameterRebuildsAndChangesTheFrame) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_EQ(state->build_info().builds_done, 1);
  auto before = frame(*state, 160, 100);

  // What the Scene panel's colour widget calls.
  ASSERT_TRUE(state->set_param("box_color", {0.1f, 0.8f, 0.2f}));
  EXPECT_TRUE(state->build_info().running);
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_EQ(state->build_info().builds_done, 2);
  EXPECT_EQ(state->scene().params.at("box_color"), glm::vec3(0.1f, 0.8f, 0.2f));
  auto after = frame(*state, 160, 100);
  ASSERT_EQ(before.size(), after.size());
  // The box covers a good part of the view.
  EXPECT_GT(pixels_differing(before, after, 8), before.size() / 100);
}

// A new branching or DAG mode for the same scene rebranches the tree on
// screen instead of sampling the generator again: the same bytes as a
// build (back at branching 8, and as a DAG, the first frame again); a new
// depth, or Rebuild, builds again.
TEST(EditorState, BranchingAndDagRebranchTheTreeOnScreen) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_FALSE(state->build_info().rebranched);
  EXPECT_GT(state->build_info().stats.sample_calls, 0u);
  auto before = frame(*state, 160, 100);
  auto generator = procgen::make_scene(state->scene().generator, state->scene().params);
  ASSERT_TRUE(generator.ok());

  for (Branching b : {Branching::b64, Branching::b512, Branching::b8}) {
    ASSERT_TRUE(state->set_branching(b));
    ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
    EXPECT_TRUE(state->build_info().rebranched);
    EXPECT_EQ(state->build_info().stats.sample_calls, 0u);
    auto built = build(**generator, {.depth = state->scene().depth, .branching = b});
    ASSERT_TRUE(built.ok());
    ASSERT_NE(state->volume(), nullptr);
    EXPECT_EQ(serialize_svo(*state->volume()), serialize_svo(*built)) << "branching " << static_cast<int>(b);
  }
  EXPECT_EQ(pixels_differing(before, frame(*state, 160, 100), 0), 0u);  // back at branching 8
  ASSERT_TRUE(state->set_dag(true));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_TRUE(state->build_info().rebranched);
  EXPECT_EQ(pixels_differing(before, frame(*state, 160, 100), 0), 0u);

  state->rebuild();  // the Rebuild button: built afresh, not rebranched onto itself
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_FALSE(state->build_info().rebranched);
  EXPECT_GT(state->build_info().stats.sample_calls, 0u);

  ASSERT_TRUE(state->set_depth(state->scene().depth - 1));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_FALSE(state->build_info().rebranched);
  EXPECT_GT(state->build_info().stats.sample_calls, 0u);
}

// Quit, New and Open ask before discarding what modified() reports: the
// scene's content, not the camera's flight.
TEST(EditorState, ModifiedTracksTheSceneNotTheCamera) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  EXPECT_FALSE(state->modified());
  CameraInput forward;
  forward.thrust = {0.0f, 0.0f, 1.0f};
  state->update_camera(forward, 0.5);
  EXPECT_FALSE(state->modified());
  // Picking the generator already shown keeps its parameters (it reset them).
  ASSERT_TRUE(state->set_param("box_color", {0.1f, 0.8f, 0.2f}));
  EXPECT_TRUE(state->modified());
  ASSERT_TRUE(state->set_generator("csg"));
  EXPECT_EQ(state->scene().params.at("box_color"), glm::vec3(0.1f, 0.8f, 0.2f));
  // The Scene panel's Defaults button.
  state->reset_params();
  EXPECT_NE(state->scene().params.at("box_color"), glm::vec3(0.1f, 0.8f, 0.2f));
  ASSERT_TRUE(state->set_param("box_color", {0.1f, 0.8f, 0.2f}));
  ASSERT_TRUE(state->save_scene(work("modified.json")));
  EXPECT_FALSE(state->modified());
  RenderSettings s = state->scene().render;
  s.exposure *= 2.0f;
  ASSERT_TRUE(state->set_render_settings(s));
  EXPECT_TRUE(state->modified());
  ASSERT_TRUE(state->new_scene());  // the default scene: a depth-10 build, not waited for
  EXPECT_FALSE(state->modified());
  state->cancel_build();
}

TEST(EditorState, RejectedValuesChangeNothing) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s));
  procgen::Params params = state->scene().params;
  Status bad = state->set_param("blend", {5.0f, 0.0f, 0.0f});
  EXPECT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("blend"), std::string::npos) << bad.error().message;
  EXPECT_FALSE(state->set_param("no_such_param", glm::vec3(0.0f)));
  EXPECT_FALSE(state->set_depth(0));
  EXPECT_FALSE(state->set_generator("nosuch"));
  RenderSettings s = state->render_settings();
  s.roughness = -1.0f;
  EXPECT_FALSE(state->set_render_settings(s));
  EXPECT_FALSE(state->set_fov(0.0f));
  EXPECT_EQ(state->scene().params, params);
  EXPECT_FALSE(state->build_info().running);
  EXPECT_EQ(state->build_info().builds_done, 1);
}

TEST(EditorState, ThePreviousTreeStaysOnScreenWhileBuilding) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s));
  ASSERT_TRUE(state->set_depth(9));
  state->poll();
  EXPECT_EQ(state->volume()->depth(), 6);  // still the old tree while the new one builds
  EXPECT_TRUE(state->render_viewport(64, 40));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s));
  EXPECT_EQ(state->volume()->depth(), 9);
}

TEST(EditorState, CancelKeepsTheTreeOnScreen) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s));
  ASSERT_TRUE(state->set_generator("mandelbulb"));
  ASSERT_TRUE(state->set_depth(11));  // seconds of work at least
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  state->cancel_build();
  EXPECT_FALSE(state->wait_for_build(k_build_timeout_s));
  BuildInfo info = state->build_info();
  EXPECT_FALSE(info.running);
  EXPECT_EQ(info.error, "cancelled");
  EXPECT_EQ(info.builds_done, 1);
  EXPECT_EQ(state->volume()->depth(), 6);
}

TEST(EditorState, TheNewestRequestWins) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->set_generator("sphere"));
  ASSERT_TRUE(state->set_depth(8));
  for (float r : {0.2f, 0.25f, 0.3f, 0.35f}) ASSERT_TRUE(state->set_param("radius", {r, 0.0f, 0.0f}));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  auto generator = procgen::make_scene("sphere", {{"radius", glm::vec3(0.35f, 0.0f, 0.0f)}});
  ASSERT_TRUE(generator);
  auto expected = build(**generator, {.depth = 8});
  ASSERT_TRUE(expected);
  ASSERT_TRUE(state->volume());
  EXPECT_TRUE(std::ranges::equal(state->volume()->words(), expected->words()));
  EXPECT_EQ(state->build_info().builds_done, 1);  // superseded builds are dropped, not uploaded
}

// The file Save writes, rendered by `octaray render` on the CPU, is the
// picture the editor's viewport showed (GPU). They share one traversal, so
// hits agree; colours differ by float rounding (pow, normalize) and the
// rgba16f texture. Tolerance: at most 0.5% of pixels more than 2/255 apart
// in 8-bit sRGB (a pixel grazing a silhouette may flip with the last bit of
// the look-at rebuilt from the saved target).
TEST(EditorState, ASavedSceneRendersTheSameInTheCli) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  // Fly a little and turn, as a user would, and edit a few settings.
  for (int i = 0; i < 30; ++i) state->update_camera({.thrust = {0.3f, 0.1f, 0.6f}, .torque = {0.2f, 0.4f, 0.0f}}, 1.0 / 60.0);
  ASSERT_TRUE(state->set_param("ring_color", {0.3f, 0.6f, 0.9f}));
  RenderSettings s = state->render_settings();
  s.exposure = 1.3f;
  s.sun_direction = {0.2f, 0.9f, -0.3f};
  ASSERT_TRUE(state->set_render_settings(s));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  const int w = 160, h = 100;
  auto viewport = frame(*state, w, h);
  fs::path scene = work("saved_by_editor.json"), image = work("saved_by_editor_cli.png");
  ASSERT_TRUE(state->save_scene(scene));
  EXPECT_EQ(state->scene_path(), scene);

  std::string command = std::string("\"") + OCTARAY_CLI + "\" render \"" + scene.string() + "\" -o \"" + image.string() + "\"";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  auto cli = load_image(image);
  ASSERT_TRUE(cli) << cli.error().message;
  ASSERT_EQ(cli->width, w);
  ASSERT_EQ(cli->height, h);
  std::size_t off = pixels_differing(viewport, cli->rgb, 2);
  int worst = 0;
  for (std::size_t i = 0; i < viewport.size(); ++i) worst = std::max(worst, pixel_difference(viewport[i], cli->rgb[i]));
  RecordProperty("pixels_over_tolerance", static_cast<int>(off));
  RecordProperty("max_difference_8bit", worst);
  std::printf("viewport (GPU) vs octaray render (CPU): %zu of %zu pixels over 2/255, worst %d/255\n", off, viewport.size(),
              worst);
  EXPECT_LE(off, viewport.size() / 200) << off << " of " << viewport.size() << " pixels differ by more than 2/255 (worst "
                                        << worst << ")";
}

// Scene > Open glTF: the cube [-1,1]^3 fitted into the unit cube (2% margin)
// touches the shell of voxels 1..62 of a 64^3 grid: 62^3 - 60^3 surface
// voxels, 62^3 filled. The mesh is what Save writes and Open reads back.
TEST(EditorState, OpensAGltfMesh) {
  auto state = make_state();
  ASSERT_TRUE(state);
  fs::path cube = fs::path(OCTARAY_TEST_DATA) / ".." / ".." / "cli" / "data" / "cube.gltf";
  ASSERT_TRUE(state->set_depth(6));
  ASSERT_TRUE(state->set_mesh(cube, false));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_EQ(state->volume()->solid_voxels(), 62u * 62u * 62u - 60u * 60u * 60u);
  ASSERT_TRUE(state->build_info().mesh);
  EXPECT_EQ(state->build_info().mesh->triangles, 12u);
  EXPECT_TRUE(state->build_info().mesh->closed);
  EXPECT_FALSE(state->set_param("radius", glm::vec3(0.3f)));  // a mesh has no parameters

  ASSERT_TRUE(state->set_mesh(cube, true));  // the Scene panel's "solid fill"
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_EQ(state->volume()->solid_voxels(), 62u * 62u * 62u);
  EXPECT_TRUE(state->build_info().mesh->solid_filled);
  auto centre = frame(*state, 32, 32)[16 * 32 + 16];
  EXPECT_GT(centre.x + centre.y + centre.z, 0.0f);

  fs::path path = work("mesh_scene.json");
  ASSERT_TRUE(state->save_scene(path));
  auto saved = load_scene_file(path);
  ASSERT_TRUE(saved) << saved.error().message;
  EXPECT_TRUE(fs::equivalent(saved->mesh, cube));
  EXPECT_TRUE(saved->solid_fill);
  EXPECT_TRUE(saved->generator.empty());

  // Bad paths change nothing: the tree on screen stays.
  Status missing = state->set_mesh(work("no_such_model.glb"), false);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no_such_model.glb"), std::string::npos) << missing.error().message;
  EXPECT_FALSE(state->set_mesh(data("csg6.json"), false));
  EXPECT_EQ(state->scene().mesh, cube);
  ASSERT_TRUE(state->set_generator("sphere"));
  EXPECT_TRUE(state->scene().mesh.empty());
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  EXPECT_FALSE(state->build_info().mesh);
}

// The Render panel's beam and reprojection switches go through
// set_render_settings like every other widget: the beam changes no pixel; a
// still view with reprojection casts nothing after its first frame.
TEST(EditorState, BeamAndReprojectionSwitches) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s)) << state->build_info().error;
  RenderSettings s = state->render_settings();
  s.beam = false;
  s.reprojection = false;
  ASSERT_TRUE(state->set_render_settings(s));
  auto plain = frame(*state, 64, 48);
  s.beam = true;
  ASSERT_TRUE(state->set_render_settings(s));
  EXPECT_EQ(frame(*state, 64, 48), plain);
  s.reprojection = true;
  ASSERT_TRUE(state->set_render_settings(s));
  frame(*state, 64, 48);
  auto still = frame(*state, 64, 48);
  state->renderer().finish();
  state->poll();
  EXPECT_EQ(state->stats().gpu.frame.primary_rays, 0u);
  EXPECT_EQ(state->stats().gpu.frame.recast_fraction, 0.0);
  EXPECT_EQ(still, plain);
  s.beam_tile = 0;
  EXPECT_FALSE(state->set_render_settings(s));  // rejected, nothing changes
  EXPECT_EQ(state->render_settings().beam_tile, 8);
}

TEST(EditorState, BookmarksLiveInTheSceneFile) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  state->add_bookmark("start");
  Camera start = state->camera();
  for (int i = 0; i < 60; ++i) state->update_camera({.thrust = {1.0f, 0.0f, 1.0f}}, 1.0 / 60.0);
  state->add_bookmark("");
  ASSERT_EQ(state->scene().bookmarks.size(), 2u);
  EXPECT_EQ(state->scene().bookmarks[1].name, "view 2");
  fs::path path = work("bookmarks.json");
  ASSERT_TRUE(state->save_scene(path));

  auto reopened = make_state();
  ASSERT_TRUE(reopened);
  ASSERT_TRUE(reopened->open_scene(path));
  ASSERT_EQ(reopened->scene().bookmarks.size(), 2u);
  EXPECT_EQ(reopened->scene().bookmarks[0].name, "start");
  ASSERT_TRUE(reopened->jump_to_bookmark(0));
  Camera c = reopened->camera();
  EXPECT_LT(glm::distance(c.position, start.position), 1e-5f);
  EXPECT_GT(glm::dot(camera_forward(c), camera_forward(start)), 0.99999f);
  EXPECT_FALSE(reopened->jump_to_bookmark(2));
  reopened->remove_bookmark(0);
  EXPECT_EQ(reopened->scene().bookmarks.size(), 1u);

  auto bad = load_scene_file(data("bad_bookmark.json"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("camera.bookmarks[0].fov: unknown key"), std::string::npos) << bad.error().message;
  auto on_target = parse_scene_json(R"({"octaray_scene": 1, "camera": {"position": [1, 1, 1], "target": [1, 1, 1]}})", "s.json");
  ASSERT_FALSE(on_target);
  EXPECT_NE(on_target.error().message.find("camera.target: must differ from position"), std::string::npos)
      << on_target.error().message;
}

// A scene's svo/mesh path is written relative to the file saved (as
// load_scene_file reads it), wherever the scene was opened from.
TEST(SceneFile, SavedPathsAreRelativeToTheSavedFile) {
  fs::path models = work("rel/models"), scenes = work("rel/scenes");
  fs::create_directories(models);
  fs::create_directories(scenes);
  SceneFile scene;
  scene.svo = fs::relative(models / "tree.svo");  // as File > Open takes it: from the working folder
  ASSERT_TRUE(save_scene_file(scene, scenes / "a.json"));
  auto text = read_file(scenes / "a.json");
  ASSERT_TRUE(text);
  EXPECT_NE(text->find("\"svo\": \"../models/tree.svo\""), std::string::npos) << *text;
  auto loaded = load_scene_file(fs::relative(scenes / "a.json"));  // opened by a relative name
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(fs::absolute(loaded->svo).lexically_normal(), fs::absolute(scene.svo).lexically_normal());
  // Opened from one folder, saved into another: still the same file.
  ASSERT_TRUE(save_scene_file(*loaded, work("rel/b.json")));
  auto again = load_scene_file(work("rel/b.json"));
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(fs::absolute(again->svo).lexically_normal(), fs::absolute(scene.svo).lexically_normal());
  EXPECT_NE(read_file(work("rel/b.json"))->find("\"svo\": \"models/tree.svo\""), std::string::npos);
  SceneFile mesh;
  mesh.mesh = fs::relative(models / "cube.gltf");
  ASSERT_TRUE(save_scene_file(mesh, scenes / "m.json"));
  EXPECT_EQ(fs::absolute(load_scene_file(scenes / "m.json")->mesh).lexically_normal(),
            fs::absolute(mesh.mesh).lexically_normal());
  // Through a symlinked folder, ".." climbs the real path: the file is still found.
  fs::path real = work("rel/real/deep");
  fs::create_directories(real);
  fs::remove(work("rel/linked"));
  fs::create_directory_symlink(real, work("rel/linked"));
  ASSERT_TRUE(write_file_atomic(models / "tree.svo", "not read here"));
  ASSERT_TRUE(save_scene_file(scene, work("rel/linked/s.json")));
  auto through = load_scene_file(work("rel/linked/s.json"));
  ASSERT_TRUE(through) << through.error().message;
  EXPECT_TRUE(fs::equivalent(through->svo, models / "tree.svo")) << through->svo;
  // An absolute path is written as it is.
  SceneFile fixed;
  fixed.svo = fs::absolute(models / "tree.svo");
  ASSERT_TRUE(save_scene_file(fixed, scenes / "abs.json"));
  EXPECT_NE(read_file(scenes / "abs.json")->find(fixed.svo.string()), std::string::npos);
}

// A save never writes a file that would not load, and leaves the old one.
TEST(SceneFile, SaveRefusesWhatWouldNotLoad) {
  fs::path path = work("refused.json");
  SceneFile plain;
  plain.generator = "sphere";
  Status first = save_scene_file(plain, path);
  ASSERT_TRUE(first) << first.error().message;
  std::string before = *read_file(path);
  SceneFile bright = plain;
  bright.render.sun_color = {2000.0f, 1.0f, 1.0f};  // past the format's 0..1000
  Status s = save_scene_file(bright, path);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("render.sun_color"), std::string::npos) << s.error().message;
  SceneFile far = plain;
  far.camera_position = {2.0e6f, 0.0f, 0.0f};  // flown past 1e6
  s = save_scene_file(far, path);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("camera.position"), std::string::npos) << s.error().message;
  SceneFile odd;
  odd.svo = "bad\xff" "dir/tree.svo";  // not UTF-8: JSON cannot hold it
  s = save_scene_file(odd, path);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("not saved"), std::string::npos) << s.error().message;
  EXPECT_EQ(*read_file(path), before);
}

// Values at the bounds survive load, save, load (they are read as floats).
TEST(SceneFile, BoundaryValuesRoundTrip) {
  auto scene = parse_scene_json(R"({"octaray_scene": 1, "render": {"depth_tolerance": 0.0001},
                                    "camera": {"near": 0, "far": 0.000001}})",
                                "bounds");
  ASSERT_TRUE(scene) << scene.error().message;
  fs::path path = work("bounds.json");
  ASSERT_TRUE(save_scene_file(*scene, path));
  auto again = load_scene_file(path);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->render.depth_tolerance, scene->render.depth_tolerance);
  EXPECT_EQ(again->far_plane, scene->far_plane);
}

TEST(EditorState, MouseLookKeepsTheHorizonLevel) {
  auto state = make_state();
  ASSERT_TRUE(state);
  glm::vec3 forward0 = camera_forward(state->camera());
  for (int i = 0; i < 180; ++i) state->update_camera({.torque = {0.7f, 0.9f, 0.0f}}, 1.0 / 60.0);
  for (int i = 0; i < 120; ++i) state->update_camera({}, 1.0 / 60.0);
  Camera c = state->camera();
  EXPECT_LT(glm::dot(camera_forward(c), forward0), 0.9f);  // it did turn
  EXPECT_LT(std::abs(camera_right(c).y), 1e-3f);          // and no roll is left
}

TEST(EditorState, OrbitTurnsAroundThePivot) {
  auto state = make_state();
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  Camera c0 = state->camera();
  glm::vec3 pivot = c0.position + camera_forward(c0) * glm::distance(state->scene().camera_position, state->scene().camera_target);
  state->begin_orbit();
  state->orbit_drag(120.0f, -30.0f);
  Camera c = state->camera();
  EXPECT_GT(glm::distance(c.position, c0.position), 0.1f);
  EXPECT_NEAR(glm::distance(c.position, pivot), glm::distance(c0.position, pivot), 1e-4f);
  glm::vec3 to_pivot = glm::normalize(pivot - c.position);
  EXPECT_GT(glm::dot(camera_forward(c), to_pivot), 0.9999f);
}

TEST(EditorState, ShaderReloadKeepsTheOldRendererOnError) {
  fs::path dir = work("shaders");
  fs::remove_all(dir);
  fs::copy(OCTARAY_SHADER_DIR, dir, fs::copy_options::recursive);
  auto state = make_state({.shader_dir = dir.string()});
  ASSERT_TRUE(state);
  ASSERT_TRUE(state->open_scene(data("csg6.json")));
  ASSERT_TRUE(state->wait_for_build(k_build_timeout_s));
  auto good = frame(*state, 64, 40);

  std::string source;
  {
    std::ifstream in(dir / "raycast.comp");
    std::stringstream text;
    text << in.rdbuf();
    source = text.str();
  }
  std::ofstream(dir / "raycast.comp", std::ios::trunc) << source << "\nthis is not GLSL;\n";
  EXPECT_FALSE(state->reload_shaders());
  EXPECT_NE(state->shader_error().find("raycast.comp"), std::string::npos) << state->shader_error();
  EXPECT_EQ(state->shader_reloads(), 0);
  auto still = frame(*state, 64, 40);  // the old renderer still draws
  EXPECT_EQ(pixels_differing(good, still, 0), 0u);

  // Fixed on disk: poll() notices within a second and reloads by itself.
  std::ofstream(dir / "raycast.comp", std::ios::trunc) << source;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (state->shader_reloads() == 0 && std::chrono::steady_clock::now() < deadline) {
    state->poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(state->shader_reloads(), 1);
  EXPECT_EQ(state->shader_error(), "");
  auto reloaded = frame(*state, 64, 40);
  EXPECT_EQ(pixels_differing(good, reloaded, 0), 0u);
}

}  // namespace
}  // namespace octaray::editor
