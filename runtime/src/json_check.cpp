#include "octaray/json_check.hpp"

#include <cstdint>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

namespace octaray {
namespace {

using Json = nlohmann::json;

// A SAX walk that keeps the path to the current value and each open
// object's keys; it stops at the first repeated key.
class KeyCheck : public nlohmann::json_sax<Json> {
 public:
  std::string duplicate;  // the path of the first repeated key
  std::size_t error_at = 0;
  bool syntax_error = false;

  bool null() override { return element(); }
  bool boolean(bool) override { return element(); }
  bool number_integer(number_integer_t) override { return element(); }
  bool number_unsigned(number_unsigned_t) override { return element(); }
  bool number_float(number_float_t, const string_t&) override { return element(); }
  bool string(string_t&) override { return element(); }
  bool binary(binary_t&) override { return element(); }
  bool start_object(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    f.key = k;
    if (f.keys.insert(k).second) return true;
    duplicate = path();
    return false;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception&) override {
    syntax_error = true;
    error_at = position;
    return false;
  }

 private:
  struct Frame {
    bool object = false;
    std::set<std::string> keys;  // objects: the keys so far
    std::string key;             // objects: the current key
    std::int64_t index = -1;     // arrays: the current element
  };

  // A value starts: an array counts its elements.
  bool element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  bool open(bool object) {
    element();
    frames_.push_back({object, {}, {}, -1});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.object) {
        if (!p.empty()) p.push_back('.');
        p.append(f.key);
      } else {
        p.append("[").append(std::to_string(f.index)).append("]");
      }
    }
    return p;
  }

  std::vector<Frame> frames_;
};

}  // namespace

Status check_json_text(std::string_view text, const std::string& what) {
  KeyCheck check;
  bool ok = Json::sax_parse(text.begin(), text.end(), &check, nlohmann::detail::input_format_t::json, true);
  if (!check.duplicate.empty()) return Error{what + ": " + check.duplicate + ": duplicate key"};
  if (!ok || check.syntax_error) return Error{what + ": not valid JSON (at byte " + std::to_string(check.error_at) + ")"};
  return {};
}

}  // namespace octaray
