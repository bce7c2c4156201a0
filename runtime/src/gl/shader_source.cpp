#include "gl/shader_source.hpp"

#include <algorithm>
#include <optional>
#include <regex>

namespace octaray::gl {
namespace {

// The quoted name of an `#include "name"` line; nullopt for other lines; ""
// for an #include without a quoted name.
std::optional<std::string_view> include_target(std::string_view line) {
  std::size_t i = line.find_first_not_of(" \t");
  if (i == std::string_view::npos || line[i] != '#') return std::nullopt;
  i = line.find_first_not_of(" \t", i + 1);
  if (i == std::string_view::npos || line.compare(i, 7, "include") != 0) return std::nullopt;
  std::size_t open = line.find('"', i + 7);
  std::size_t close = open == std::string_view::npos ? open : line.find('"', open + 1);
  if (close == std::string_view::npos) return std::string_view{};
  return line.substr(open + 1, close - open - 1);
}

// Line numbers carry the file too: file k's line L is k * k_file_stride + L.
// Mesa 22 drops the source-string number of "#line L S" from semantic
// errors (it keeps it for syntax and preprocessor errors), so the number
// alone must say which file a message is about.
constexpr long k_file_stride = 100000;

std::string line_directive(int line, std::size_t file) {
  // GLSL >= 3.30: the line after "#line L S" is line L of source string S.
  return "#line " + std::to_string(static_cast<long>(file) * k_file_stride + line) + " " + std::to_string(file) + "\n";
}

class Expander {
 public:
  Expander(const ShaderFiles& files, std::string_view defines) : files_(files), defines_(defines) {}

  Status expand(std::string_view name) {
    auto text = files_.read(name);
    if (!text) return text.error();
    std::size_t number = out_.files.size();
    out_.files.emplace_back(name);
    if (number > 0) out_.text += line_directive(1, number);
    std::string_view rest = *text;
    for (int line_no = 1; !rest.empty(); ++line_no) {
      std::size_t end = rest.find('\n');
      std::string_view line = rest.substr(0, end);
      rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
      if (Status s = expand_line(name, number, line_no, line); !s) return s;
    }
    return {};
  }

  ShaderSource take() { return std::move(out_); }

 private:
  Status expand_line(std::string_view name, std::size_t number, int line_no, std::string_view line) {
    std::string where = std::string(name) + ":" + std::to_string(line_no);
    if (number == 0 && line_no == 1) {
      if (line.rfind("#version", 0) != 0) return Error{where + ": a shader must start with #version"};
      out_.text.append(line).append("\n").append(defines_);
      if (!defines_.empty() && defines_.back() != '\n') out_.text += "\n";
      out_.text += line_directive(2, 0);
      return {};
    }
    std::optional<std::string_view> target = include_target(line);
    if (!target) {
      out_.text.append(line).append("\n");
      return {};
    }
    if (target->empty()) return Error{where + ": malformed #include (expected #include \"name\")"};
    if (std::find(out_.files.begin(), out_.files.end(), *target) != out_.files.end()) {
      out_.text += "\n";  // already expanded once (or being expanded: a cycle)
      return {};
    }
    if (Status s = expand(*target); !s) return Error{where + ": " + s.error().message};
    out_.text += line_directive(line_no + 1, number);
    return {};
  }

  const ShaderFiles& files_;
  std::string_view defines_;
  ShaderSource out_;
};

}  // namespace

Result<ShaderSource> expand_shader(const ShaderFiles& files, std::string_view root, std::string_view defines) {
  Expander expander(files, defines);
  if (Status s = expander.expand(root); !s) return s.error();
  return expander.take();
}

std::string ShaderSource::translate_log(std::string_view log) const {
  // "0:12(5): error" (Mesa), "0(12) : error" (NVIDIA), "ERROR: 0:12:" (AMD).
  static const std::regex location(R"(^((?:ERROR|WARNING): )?(\d+)([:(])(\d+))");
  std::string out;
  std::string_view rest = log;
  while (!rest.empty()) {
    std::size_t end = rest.find('\n');
    std::string line(rest.substr(0, end));
    rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
    std::smatch m;
    if (std::regex_search(line, m, location) && m[4].length() < 12) {
      long number = std::stol(m[4].str());
      std::size_t file = number >= k_file_stride ? static_cast<std::size_t>(number / k_file_stride)
                                                 : static_cast<std::size_t>(std::stol(m[2].str()));
      if (m[2].length() < 9 && file < files.size()) {
        line = m[1].str() + files[file] + m[3].str() + std::to_string(number % k_file_stride) + m.suffix().str();
      }
    }
    out += line;
    if (end != std::string_view::npos) out += "\n";
  }
  return out;
}

}  // namespace octaray::gl
