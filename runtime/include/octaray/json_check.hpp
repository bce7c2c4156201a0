// octaray: what every JSON file octaray reads (scene files, camera paths) is
// held to before its fields are read: valid JSON whose objects never repeat
// a key. (A parser keeps one of the values and drops the other silently; a
// user who wrote "exposure" twice should hear which one is meant.)
#pragma once

#include <string>
#include <string_view>

#include "octaray/result.hpp"

namespace octaray {

// Error "WHAT: not valid JSON (at byte N)" or "WHAT: PATH: duplicate key"
// (PATH as "render.exposure" or "keys[2].fov").
Status check_json_text(std::string_view text, const std::string& what);

}  // namespace octaray
