// Every embedded shader compiles and links in every variant, and compiler
// messages name the real file and line.
#include <filesystem>
#include <fstream>

#include "gl/shader_program.hpp"
#include "gl/shader_source.hpp"
#include "gl_test.hpp"

#include <epoxy/egl.h>

namespace octaray::test {
namespace {

using gl::ShaderFiles;
using gl::ShaderProgram;

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// A scratch folder of shader files for one test.
class ShaderDir {
 public:
  explicit ShaderDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("octaray_gl_" + name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ShaderDir() { std::filesystem::remove_all(path_); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path_ / name) << text; }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

class ShaderTest : public GlTest {};

TEST_F(ShaderTest, EveryEmbeddedComputeShaderCompilesInEveryVariant) {
  ShaderFiles files;
  int compiled = 0;
  for (std::string_view name : ShaderFiles::embedded_names()) {
    if (!ends_with(name, ".comp")) continue;
    for (const char* defines : {"#define OCTARAY_GPU_STATS 1\n#define OCTARAY_WRITE_HITS 1\n",
                                "#define OCTARAY_GPU_STATS 0\n#define OCTARAY_WRITE_HITS 0\n"}) {
      auto program = ShaderProgram::compute(files, name, defines);
      EXPECT_TRUE(program.ok()) << name << " with\n" << defines << program.error().message;
      compiled += 1;
    }
  }
  EXPECT_GE(compiled, 2);
}

TEST_F(ShaderTest, EveryEmbeddedVertexShaderLinksWithItsFragmentShader) {
  ShaderFiles files;
  int linked = 0;
  for (std::string_view name : ShaderFiles::embedded_names()) {
    if (!ends_with(name, ".vert")) continue;
    std::string stem(name.substr(0, name.size() - 5));
    auto program = ShaderProgram::graphics(files, name, stem + ".frag", "#define OCTARAY_PRESENT_UNIT 0\n");
    EXPECT_TRUE(program.ok()) << program.error().message;
    linked += 1;
  }
  EXPECT_GE(linked, 1);
}

TEST_F(ShaderTest, RendererCreatesWithEveryOptionCombination) {
  for (bool stats : {false, true}) {
    for (bool hits : {false, true}) {
      EXPECT_NE(make_renderer({.gpu_stats = stats, .write_hits = hits}), nullptr);
    }
  }
}

TEST_F(ShaderTest, CreateWithoutACurrentContextIsAnError) {
  EGLDisplay display = eglGetCurrentDisplay();
  EGLContext context = eglGetCurrentContext();
  ASSERT_TRUE(eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT));
  auto renderer = gl::Renderer::create();
  ASSERT_TRUE(eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context));
  ASSERT_FALSE(renderer.ok());
  EXPECT_NE(renderer.error().message.find("4.5"), std::string::npos) << renderer.error().message;
}

// The fallback platform works too (CI's Mesa takes the device path first).
TEST_F(ShaderTest, EachHeadlessPlatformGivesARenderer) {
  for (gl::HeadlessPlatform platform : {gl::HeadlessPlatform::device, gl::HeadlessPlatform::surfaceless}) {
    auto context = gl::HeadlessContext::create({.platform = platform});
    ASSERT_TRUE(context.ok()) << context.error().message;
    std::printf("[ GL       ] %s: %s\n", (*context)->platform().c_str(), (*context)->renderer_name().c_str());
    EXPECT_NE(make_renderer(), nullptr);
  }
  ASSERT_TRUE((*headless_context())->make_current().ok());
}

TEST_F(ShaderTest, CompileErrorNamesTheIncludedFileAndLine) {
  ShaderDir dir("compile_error");
  dir.write("broken.comp", "#version 450 core\n#include \"octaray/layout.h\"\n#include \"broken.glsl\"\n"
                           "layout(local_size_x = 1) in;\nvoid main() { broken(); }\n");
  dir.write("broken.glsl", "// line 1\n// line 2\nvoid broken() { int x = undefined_name; }\n");
  auto program = ShaderProgram::compute(ShaderFiles(dir.path()), "broken.comp");
  ASSERT_FALSE(program.ok());
  const std::string& message = program.error().message;
  EXPECT_NE(message.find("broken.glsl:3"), std::string::npos) << message;
  logged_errors().clear();  // the failure was logged, as it should be
}

TEST_F(ShaderTest, ErrorsInTheRootFileKeepTheirLineNumberAfterDefines) {
  ShaderDir dir("root_error");
  dir.write("root.comp", "#version 450 core\nlayout(local_size_x = 1) in;\n\nvoid main() { oops; }\n");
  auto program = ShaderProgram::compute(ShaderFiles(dir.path()), "root.comp", "#define A 1\n#define B 2\n");
  ASSERT_FALSE(program.ok());
  EXPECT_NE(program.error().message.find("root.comp:4"), std::string::npos) << program.error().message;
  logged_errors().clear();
}

TEST_F(ShaderTest, DiskFilesOverrideEmbeddedOnesAndTheRestFallBack) {
  ShaderDir dir("override");
  dir.write("payload.glsl", "#error overridden payload.glsl was read\n");
  auto program = ShaderProgram::compute(ShaderFiles(dir.path()), "raycast.comp",
                                        "#define OCTARAY_GPU_STATS 0\n#define OCTARAY_WRITE_HITS 0\n");
  ASSERT_FALSE(program.ok());
  EXPECT_NE(program.error().message.find("payload.glsl:1"), std::string::npos) << program.error().message;
  logged_errors().clear();
}

TEST(ShaderSource, MissingIncludeNamesTheIncludingFileAndLine) {
  ShaderDir dir("missing");
  dir.write("a.comp", "#version 450 core\n\n#include \"nowhere.glsl\"\n");
  auto source = gl::expand_shader(ShaderFiles(dir.path()), "a.comp");
  ASSERT_FALSE(source.ok());
  EXPECT_NE(source.error().message.find("a.comp:3"), std::string::npos) << source.error().message;
  EXPECT_NE(source.error().message.find("nowhere.glsl"), std::string::npos) << source.error().message;
}

TEST(ShaderSource, EachFileIsExpandedOnceAndCyclesEnd) {
  ShaderDir dir("cycle");
  dir.write("a.comp", "#version 450 core\n#include \"b.glsl\"\n#include \"b.glsl\"\n");
  dir.write("b.glsl", "#include \"a.comp\"\nint b;\n");
  auto source = gl::expand_shader(ShaderFiles(dir.path()), "a.comp");
  ASSERT_TRUE(source.ok()) << source.error().message;
  EXPECT_EQ(source->files, (std::vector<std::string>{"a.comp", "b.glsl"}));
  EXPECT_EQ(source->text.find("int b;"), source->text.rfind("int b;"));
}

TEST(ShaderSource, TranslatesMesaNvidiaAndAmdLocations) {
  gl::ShaderSource s;
  s.files = {"raycast.comp", "traverse.glsl"};
  // Included file 1's line 12 is #line 100012 (whatever source number the driver reports).
  EXPECT_EQ(s.translate_log("1:100012(5): error: x"), "traverse.glsl:12(5): error: x");
  EXPECT_EQ(s.translate_log("0:100012(5): error: x"), "traverse.glsl:12(5): error: x");
  EXPECT_EQ(s.translate_log("1(100012) : error C1008: x"), "traverse.glsl(12) : error C1008: x");
  EXPECT_EQ(s.translate_log("ERROR: 0:7: x\nWARNING: 1:100002: y"), "ERROR: raycast.comp:7: x\nWARNING: traverse.glsl:2: y");
  EXPECT_EQ(s.translate_log("9:900001(1): out of range"), "9:900001(1): out of range");
}

TEST(ShaderSource, RootMustStartWithVersion) {
  ShaderDir dir("no_version");
  dir.write("a.comp", "void main() {}\n");
  auto source = gl::expand_shader(ShaderFiles(dir.path()), "a.comp");
  ASSERT_FALSE(source.ok());
  EXPECT_NE(source.error().message.find("#version"), std::string::npos);
}

}  // namespace
}  // namespace octaray::test
