// SPDX-License-Identifier: MIT
#include "pelletdem/json_file.hpp"

#include <fstream>
#include <iterator>
#include <set>
#include <vector>

#include "pelletdem/error.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;

/// Tracks where the parser is, to name a repeated key by its pointer.
class DuplicateKeyCheck {
 public:
  bool operator()(int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        frames_.push_back({true, {}, {}, 0});
        break;
      case Json::parse_event_t::array_start:
        frames_.push_back({false, {}, {}, 0});
        break;
      case Json::parse_event_t::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw InputError(pointer(), "duplicate key (each key may appear once in an object)");
        break;
      }
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        frames_.pop_back();
        if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
        break;
      case Json::parse_event_t::value:
        if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index;
  };
  std::string pointer() const {  // json_pointer escapes each token (RFC 6901)
    Json::json_pointer p;
    for (const Frame& f : frames_) p.push_back(f.object ? f.key : std::to_string(f.index));
    return p.to_string();
  }
  std::vector<Frame> frames_;
};

}  // namespace

Json parse_json_strict(const std::string& text, const std::string& source) {
  DuplicateKeyCheck check;
  try {
    return Json::parse(text, [&](int depth, Json::parse_event_t event, Json& parsed) {
      return check(depth, event, parsed);
    });
  } catch (const Json::exception& e) {
    // A syntax error, or a number beyond the double range (out_of_range 406): invalid input.
    throw InputError("/", source + " is not valid JSON: " + e.what());
  }
}

Json read_json_file(const std::filesystem::path& file, const std::string& pointer) {
  std::ifstream in(file);
  if (!in) throw InputError(pointer, "cannot open " + file.string());
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  try {
    return parse_json_strict(text, file.filename().string());
  } catch (const InputError& e) {
    if (pointer == "/" || e.rule().find("duplicate key") != std::string::npos) throw;
    throw InputError(pointer, e.rule());
  }
}

}  // namespace pelletdem
