// The CPU and GPU agree on every block layout: the driver's offsets for the
// Frame uniform block and the hit records equal C++ offsetof, and bindings
// and the workgroup shape are those of layout.h.
#include <cstddef>

#include "cpu_shader.hpp"
#include "gl/hit_record.hpp"
#include "gl/reproject_params.hpp"
#include "gl/shader_program.hpp"
#include "gl_test.hpp"
#include "octaray/layout.h"

namespace octaray::test {
namespace {

struct Member {
  const char* name;
  std::size_t offset;
};

#define OCTARAY_MEMBER(type, m) Member{#m, offsetof(type, m)}
const Member k_frame_members[] = {
    OCTARAY_MEMBER(shader::FrameParams, cam_origin), OCTARAY_MEMBER(shader::FrameParams, cam_forward),
    OCTARAY_MEMBER(shader::FrameParams, cam_right),  OCTARAY_MEMBER(shader::FrameParams, cam_up),
    OCTARAY_MEMBER(shader::FrameParams, sun_dir),    OCTARAY_MEMBER(shader::FrameParams, sun_color),
    OCTARAY_MEMBER(shader::FrameParams, ambient),    OCTARAY_MEMBER(shader::FrameParams, pixel),
    OCTARAY_MEMBER(shader::FrameParams, image),      OCTARAY_MEMBER(shader::FrameParams, svo_root),
    OCTARAY_MEMBER(shader::FrameParams, svo_grid),   OCTARAY_MEMBER(shader::FrameParams, svo_extra),
};
const Member k_hit_members[] = {
    OCTARAY_MEMBER(gl::HitRecord, cell),       OCTARAY_MEMBER(gl::HitRecord, level),
    OCTARAY_MEMBER(gl::HitRecord, t),          OCTARAY_MEMBER(gl::HitRecord, payload),
    OCTARAY_MEMBER(gl::HitRecord, iterations), OCTARAY_MEMBER(gl::HitRecord, face),
};
const Member k_reproject_members[] = {
    OCTARAY_MEMBER(gl::ReprojectParams, view_t),      OCTARAY_MEMBER(gl::ReprojectParams, view_a),
    OCTARAY_MEMBER(gl::ReprojectParams, view_b),      OCTARAY_MEMBER(gl::ReprojectParams, origin),
    OCTARAY_MEMBER(gl::ReprojectParams, prev_origin), OCTARAY_MEMBER(gl::ReprojectParams, prev_depth),
    OCTARAY_MEMBER(gl::ReprojectParams, image),       OCTARAY_MEMBER(gl::ReprojectParams, flags),
    OCTARAY_MEMBER(gl::ReprojectParams, refresh),
};
const Member k_history_members[] = {
    OCTARAY_MEMBER(gl::HistoryRecord, position),
    OCTARAY_MEMBER(gl::HistoryRecord, color),
    OCTARAY_MEMBER(gl::HistoryRecord, cell),
};
const Member k_instance_members[] = {
    OCTARAY_MEMBER(shader::InstanceParams, world_from_grid), OCTARAY_MEMBER(shader::InstanceParams, grid_from_world),
    OCTARAY_MEMBER(shader::InstanceParams, rect),            OCTARAY_MEMBER(shader::InstanceParams, bound),
    OCTARAY_MEMBER(shader::InstanceParams, nodes),           OCTARAY_MEMBER(shader::InstanceParams, box_lo),
    OCTARAY_MEMBER(shader::InstanceParams, box_hi),
};
#undef OCTARAY_MEMBER

GLint resource_int(GLuint program, GLenum interface, GLuint index, GLenum property) {
  GLint value = -1;
  glGetProgramResourceiv(program, interface, index, 1, &property, 1, nullptr, &value);
  return value;
}

// A property of the named resource; -1 when the driver does not know the name.
GLint named_int(GLuint program, GLenum interface, const std::string& name, GLenum property) {
  GLuint index = glGetProgramResourceIndex(program, interface, name.c_str());
  return index == GL_INVALID_INDEX ? -1 : resource_int(program, interface, index, property);
}

class LayoutTest : public GlTest {
 protected:
  void SetUp() override {
    GlTest::SetUp();
    auto p = gl::ShaderProgram::compute(gl::ShaderFiles(), "raycast.comp",
                                        "#define OCTARAY_GPU_STATS 1\n#define OCTARAY_WRITE_HITS 1\n");
    ASSERT_TRUE(p.ok()) << p.error().message;
    program_ = std::make_unique<gl::ShaderProgram>(std::move(*p));
  }
  GLuint id() const { return program_->id(); }
  std::unique_ptr<gl::ShaderProgram> program_;
};

TEST_F(LayoutTest, FrameBlockOffsetsEqualFrameParams) {
  for (const Member& m : k_frame_members) {
    EXPECT_EQ(named_int(id(), GL_UNIFORM, std::string("frame.") + m.name, GL_OFFSET), static_cast<GLint>(m.offset))
        << "FrameParams::" << m.name;
  }
  EXPECT_EQ(named_int(id(), GL_UNIFORM_BLOCK, "Frame", GL_BUFFER_DATA_SIZE), static_cast<GLint>(sizeof(shader::FrameParams)));
  // A member added on one side only is caught here.
  EXPECT_EQ(named_int(id(), GL_UNIFORM_BLOCK, "Frame", GL_NUM_ACTIVE_VARIABLES), static_cast<GLint>(std::size(k_frame_members)));
}

TEST_F(LayoutTest, HitRecordOffsetsAndStrideEqualTheCppStruct) {
  for (const Member& m : k_hit_members) {
    EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, std::string("hits[0].") + m.name, GL_OFFSET),
              static_cast<GLint>(m.offset))
        << "HitRecord::" << m.name;
  }
  EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, "hits[0].cell", GL_TOP_LEVEL_ARRAY_STRIDE),
            static_cast<GLint>(sizeof(gl::HitRecord)));
  EXPECT_EQ(named_int(id(), GL_SHADER_STORAGE_BLOCK, "Hits", GL_NUM_ACTIVE_VARIABLES),
            static_cast<GLint>(std::size(k_hit_members)));
}

TEST_F(LayoutTest, ReprojectionBlocksEqualTheCppStructs) {
  for (const Member& m : k_reproject_members) {
    EXPECT_EQ(named_int(id(), GL_UNIFORM, std::string("rp.") + m.name, GL_OFFSET), static_cast<GLint>(m.offset))
        << "ReprojectParams::" << m.name;
  }
  EXPECT_EQ(named_int(id(), GL_UNIFORM_BLOCK, "Reproject", GL_BUFFER_DATA_SIZE), static_cast<GLint>(sizeof(gl::ReprojectParams)));
  EXPECT_EQ(named_int(id(), GL_UNIFORM_BLOCK, "Reproject", GL_NUM_ACTIVE_VARIABLES),
            static_cast<GLint>(std::size(k_reproject_members)));
  for (const Member& m : k_history_members) {
    EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, std::string("history_in[0].") + m.name, GL_OFFSET),
              static_cast<GLint>(m.offset))
        << "HistoryRecord::" << m.name;
  }
  EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, "history_in[0].position", GL_TOP_LEVEL_ARRAY_STRIDE),
            static_cast<GLint>(sizeof(gl::HistoryRecord)));
  EXPECT_EQ(named_int(id(), GL_UNIFORM_BLOCK, "Reproject", GL_BUFFER_BINDING), OCTARAY_BINDING_REPROJECT_PARAMS);
  EXPECT_EQ(named_int(id(), GL_SHADER_STORAGE_BLOCK, "Beam", GL_BUFFER_BINDING), OCTARAY_BINDING_BEAM);
  EXPECT_EQ(named_int(id(), GL_SHADER_STORAGE_BLOCK, "HistoryIn", GL_BUFFER_BINDING), OCTARAY_BINDING_HISTORY_IN);
  EXPECT_EQ(named_int(id(), GL_SHADER_STORAGE_BLOCK, "HistoryOut", GL_BUFFER_BINDING), OCTARAY_BINDING_HISTORY_OUT);
  EXPECT_EQ(named_int(id(), GL_SHADER_STORAGE_BLOCK, "Splat", GL_BUFFER_BINDING), OCTARAY_BINDING_REPROJECT);
}

// The beam tiles the renderer sizes by OCTARAY_BEAM_TILE_BYTES.
TEST_F(LayoutTest, BeamTileStrideIsThatOfLayoutH) {
  EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, "beam_tiles[0].start", GL_TOP_LEVEL_ARRAY_STRIDE), OCTARAY_BEAM_TILE_BYTES);
  EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, "beam_tiles[0].node", GL_OFFSET), 16);
  EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, "beam_tiles[0].chain[0]", GL_OFFSET), 32);
  EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, "beam_tiles[0].chain[0]", GL_ARRAY_SIZE), OCTARAY_MAX_LEVELS + 1);
}

TEST_F(LayoutTest, BindingsAndWorkgroupAreThoseOfLayoutH) {
  EXPECT_EQ(named_int(id(), GL_UNIFORM_BLOCK, "Frame", GL_BUFFER_BINDING), OCTARAY_BINDING_FRAME);
  EXPECT_EQ(named_int(id(), GL_SHADER_STORAGE_BLOCK, "Nodes", GL_BUFFER_BINDING), OCTARAY_BINDING_NODES);
  EXPECT_EQ(named_int(id(), GL_SHADER_STORAGE_BLOCK, "Hits", GL_BUFFER_BINDING), OCTARAY_BINDING_HITS);
  EXPECT_EQ(named_int(id(), GL_SHADER_STORAGE_BLOCK, "Stats", GL_BUFFER_BINDING), OCTARAY_BINDING_STATS);
  EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, "nodes[0]", GL_ARRAY_STRIDE), 4);
  EXPECT_EQ(named_int(id(), GL_BUFFER_VARIABLE, "stats_words[0]", GL_ARRAY_STRIDE), 4);
  GLint unit = -1;
  glGetUniformiv(id(), glGetUniformLocation(id(), "color_image"), &unit);
  EXPECT_EQ(unit, OCTARAY_IMAGE_COLOR);
  GLint size[3] = {};
  glGetProgramiv(id(), GL_COMPUTE_WORK_GROUP_SIZE, size);
  EXPECT_EQ(size[0], OCTARAY_WORKGROUP_X);
  EXPECT_EQ(size[1], OCTARAY_WORKGROUP_Y);
  EXPECT_EQ(size[2], 1);
}

// The world raycaster's draw list (InstanceParams, FrameParams nested) and
// its bindings.
TEST_F(LayoutTest, WorldBlocksEqualTheCppStructs) {
  auto p = gl::ShaderProgram::compute(gl::ShaderFiles(), "world_raycast.comp",
                                      "#define OCTARAY_GPU_STATS 1\n#define OCTARAY_WRITE_HITS 1\n");
  ASSERT_TRUE(p.ok()) << p.error().message;
  GLuint w = p->id();
  int active = 0;
  for (const Member& m : k_instance_members) {
    EXPECT_EQ(named_int(w, GL_BUFFER_VARIABLE, std::string("instances[0].") + m.name, GL_OFFSET), static_cast<GLint>(m.offset))
        << "InstanceParams::" << m.name;
  }
  for (const Member& m : k_frame_members) {
    // Members the shader never reads may be inactive (-1); every other one must match.
    GLint at = named_int(w, GL_BUFFER_VARIABLE, std::string("instances[0].f.") + m.name, GL_OFFSET);
    active += at >= 0 ? 1 : 0;
    if (at >= 0) {
      EXPECT_EQ(at, static_cast<GLint>(offsetof(shader::InstanceParams, f) + m.offset)) << "f." << m.name;
    }
  }
  EXPECT_GE(active, 8);
  EXPECT_EQ(named_int(w, GL_BUFFER_VARIABLE, "instances[0].f.cam_origin", GL_TOP_LEVEL_ARRAY_STRIDE),
            static_cast<GLint>(sizeof(shader::InstanceParams)));
  EXPECT_EQ(named_int(w, GL_BUFFER_VARIABLE, "hits[0].face", GL_OFFSET), static_cast<GLint>(offsetof(gl::HitRecord, face)));
  EXPECT_EQ(named_int(w, GL_BUFFER_VARIABLE, "hits[0].cell", GL_TOP_LEVEL_ARRAY_STRIDE), static_cast<GLint>(sizeof(gl::HitRecord)));
  EXPECT_EQ(named_int(w, GL_SHADER_STORAGE_BLOCK, "Instances", GL_BUFFER_BINDING), OCTARAY_BINDING_INSTANCES);
  EXPECT_EQ(named_int(w, GL_SHADER_STORAGE_BLOCK, "Tiles", GL_BUFFER_BINDING), OCTARAY_BINDING_TILES);
  EXPECT_EQ(named_int(w, GL_SHADER_STORAGE_BLOCK, "Changed", GL_BUFFER_BINDING), OCTARAY_BINDING_CHANGED);
  EXPECT_EQ(named_int(w, GL_SHADER_STORAGE_BLOCK, "Nodes", GL_BUFFER_BINDING), OCTARAY_BINDING_NODES);
  EXPECT_EQ(named_int(w, GL_UNIFORM_BLOCK, "Frame", GL_BUFFER_BINDING), OCTARAY_BINDING_FRAME);
}

}  // namespace
}  // namespace octaray::test
