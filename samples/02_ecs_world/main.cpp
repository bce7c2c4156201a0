// 02_ecs_world: a host that keeps its entities as plain component arrays
// (struct of arrays) and lets an octaray::World mirror them. Systems are free
// functions over the arrays; one of them copies transforms into the world each
// frame. Renders a few frames on the GPU (headless) or, without OpenGL 4.5,
// with the CPU reference, and saves the last one as a PNG. Public API only.
//   build/release/samples/02_ecs_world [out.png] [--frames N]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>
#include <glm/gtc/matrix_transform.hpp>

#include <octaray/builder.hpp>
#include <octaray/gl/headless_context.hpp>
#include <octaray/gl/renderer.hpp>
#include <octaray/image_io.hpp>
#include <octaray/procgen/scenes.hpp>
#include <octaray/world.hpp>

namespace {

constexpr float k_arena = 6.0f;  // entities stay in [0, k_arena] on x and z

// The host's components: entity i is row i of every array.
struct Entities {
  std::vector<glm::vec3> position, velocity;   // world units, units/s
  std::vector<float> yaw, spin;                // radians, radians/s around +y
  std::vector<octaray::InstanceHandle> instance;  // its octaray instance

  // Swap-and-pop: entity i leaves, the last one takes its row.
  void erase(std::size_t i) {
    position[i] = position.back(), velocity[i] = velocity.back();
    yaw[i] = yaw.back(), spin[i] = spin.back(), instance[i] = instance.back();
    position.pop_back(), velocity.pop_back(), yaw.pop_back(), spin.pop_back(), instance.pop_back();
  }
};

// Movement system: integrate, bouncing off the arena walls. No octaray here.
void movement_system(Entities& e, float dt) {
  for (std::size_t i = 0; i < e.position.size(); ++i) {
    e.position[i] += e.velocity[i] * dt;
    for (int axis : {0, 2}) {
      if (e.position[i][axis] < 0.0f || e.position[i][axis] > k_arena) e.velocity[i][axis] = -e.velocity[i][axis];
    }
    e.yaw[i] += e.spin[i] * dt;
  }
}

// Sync system: components -> VolumeTransform column -> World, in one call.
// A volume fills the unit cube, so each instance turns about its own centre.
octaray::Status sync_system(const Entities& e, octaray::World& world) {
  std::vector<octaray::VolumeTransform> transforms(e.position.size());
  for (std::size_t i = 0; i < transforms.size(); ++i) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), e.position[i] + glm::vec3(0.5f));
    m = glm::rotate(m, e.yaw[i], glm::vec3(0, 1, 0));
    transforms[i].world_from_volume = glm::translate(m, glm::vec3(-0.5f));
  }
  return octaray::set_transforms(world, e.instance, transforms);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "02_ecs_world: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const char* output = "02_ecs_world.png";
  int frames = 4;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") != 0) output = argv[i];
    else if (i + 1 == argc || (frames = std::atoi(argv[++i])) < 1) return fail("--frames needs a count of at least 1");
  }
  constexpr int k_width = 640, k_height = 360, k_entities = 12;

  // 1. Volumes: three procedural scenes at 64^3, shared by every entity.
  octaray::World world;
  std::vector<octaray::VolumeHandle> volumes;
  for (const char* name : {"sphere", "csg", "menger"}) {
    auto scene = octaray::procgen::make_scene(name);
    if (!scene) return fail(scene.error().message);
    auto svo = octaray::build(**scene, {.depth = 6});
    if (!svo) return fail(svo.error().message);
    // The source (generator + depth) travels along, so tools can rebuild it.
    auto volume = world.add_volume(std::move(*svo), {.description = name, .generator = std::move(*scene), .depth = 6});
    if (!volume) return fail(volume.error().message);
    volumes.push_back(*volume);
  }

  // 2. Entities: a 4 x 3 grid, each with a velocity, a spin and an instance.
  Entities e;
  for (int i = 0; i < k_entities; ++i) {
    e.position.push_back({1.5f * (i % 4) + 0.5f, 0.0f, 2.0f * (i / 4) + 0.5f});
    e.velocity.push_back({0.4f * ((i * 7) % 5 - 2), 0.0f, 0.3f * ((i * 3) % 5 - 2)});
    e.yaw.push_back(0.0f);
    e.spin.push_back(0.5f + 0.25f * (i % 3));
    auto instance = world.add_instance(volumes[i % volumes.size()]);
    if (!instance) return fail(instance.error().message);
    e.instance.push_back(*instance);
  }

  // 3. A GL 4.5 context without a window; without one, the CPU draws the world.
  auto context = octaray::gl::HeadlessContext::create();
  std::unique_ptr<octaray::gl::Renderer> renderer;
  if (context) {
    // A small upload budget on purpose: one volume reaches the GPU per frame
    // (one always goes), so the figures show volumes streaming in.
    auto created = octaray::gl::Renderer::create({.upload_budget_bytes = 1});
    if (!created) return fail(created.error().message);
    renderer = std::move(*created);
    std::printf("GPU: %s\n", (*context)->renderer_name().c_str());
  } else {
    std::printf("no OpenGL 4.5 context (%s): rendering on the CPU\n", context.error().message.c_str());
  }

  octaray::Camera camera = octaray::look_at({3.5f, 4.5f, 10.5f}, {3.5f, 0.3f, 2.8f}, 45.0f);
  octaray::RenderSettings settings{.shadows = true};
  std::vector<glm::vec3> color;  // the last frame, linear RGB, row 0 at the top
  for (int frame = 1; frame <= frames; ++frame) {
    // 4. The host's frame: systems run, then octaray draws what the world holds.
    if (frame == 2) {
      // Despawn entity 0: its instance goes, and its old handle is now stale.
      octaray::InstanceHandle gone = e.instance[0];
      if (auto s = world.remove_instance(gone); !s) return fail(s.error().message);
      e.erase(0);
      auto stale = world.set_transform(gone, {});
      if (stale) return fail("a removed instance's handle was accepted");
      std::printf("despawned entity 0; its stale handle is rejected: %s\n", stale.error().message.c_str());
    }
    movement_system(e, 1.0f / 30.0f);
    if (auto s = sync_system(e, world); !s) return fail(s.error().message);

    if (renderer) {
      if (auto s = renderer->render(world, camera, settings, k_width, k_height); !s) return fail(s.error().message);
      renderer->finish();  // a tool's wait, so stats() describes this frame; a game would not wait
      octaray::gl::RendererStats st = renderer->stats();
      std::printf("frame %d: %zu instances, %llu rays, %llu iterations, %u volumes resident, %u instances waiting, "
                  "%llu bytes uploaded\n", frame, world.instance_count(),
                  static_cast<unsigned long long>(st.frame.rays_cast),
                  static_cast<unsigned long long>(st.frame.total_iterations), st.volumes_resident,
                  st.instances_waiting, static_cast<unsigned long long>(st.upload_bytes));
    } else {
      auto cpu = octaray::render_cpu(world, camera, settings, {.width = k_width, .height = k_height});
      if (!cpu) return fail(cpu.error().message);
      std::printf("frame %d: %zu instances, %llu rays, %llu iterations, %.1f ms\n", frame, world.instance_count(),
                  static_cast<unsigned long long>(cpu->stats.rays_cast),
                  static_cast<unsigned long long>(cpu->stats.total_iterations), cpu->stats.wall_ms);
      color = std::move(cpu->color);
    }
  }

  // 5. Save the last frame (the GPU one is read back: a tool's wait, not per frame).
  if (renderer) {
    auto read = renderer->read_color();
    if (!read) return fail(read.error().message);
    color = std::move(*read);
    renderer.reset();  // GL objects go before the context does
  }
  if (auto s = octaray::save_image(output, k_width, k_height, color); !s) return fail(s.error().message);
  std::printf("wrote %s (%dx%d)\n", output, k_width, k_height);
  return 0;
}
