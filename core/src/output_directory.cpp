// SPDX-License-Identifier: MIT
#include "pelletdem/output_directory.hpp"

#include <system_error>
#include <vector>

#include "pelletdem/error.hpp"
#include "pelletdem/safe_text.hpp"

namespace pelletdem {
namespace {

namespace fs = std::filesystem;
constexpr const char* kManifestHeader = "# pelletdem run outputs v1";

/// The plain file names listed in a manifest (lines that are not one are ignored: a name is
/// only ever used to remove that file from this directory).
std::set<std::string> read_manifest(const fs::path& file) {
  std::ifstream in(file);
  std::set<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#' || !unsafe_name_reason(line).empty()) continue;
    names.insert(line);
  }
  return names;
}

[[noreturn]] void refuse(const fs::path& dir, const std::string& why) {
  throw InputError("--out", "'" + dir.string() + "' " + why);
}

}  // namespace

OutputDirectory::OutputDirectory(fs::path dir, bool overwrite) : dir_(std::move(dir)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) refuse(dir_, "is not a directory");
  fs::create_directories(dir_, ec);
  if (ec) refuse(dir_, "cannot be created: " + ec.message());
  const fs::path manifest = dir_ / kRunManifestName;
  const bool earlier_run = fs::is_regular_file(manifest);
  const std::set<std::string> earlier =
      earlier_run ? read_manifest(manifest) : std::set<std::string>{};
  std::vector<fs::path> to_remove;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    if (name == kRunManifestName) continue;
    if (!earlier.count(name) || !entry.is_regular_file()) {
      refuse(dir_, "holds '" + name +
                       "', which no pelletdem run wrote there; choose an empty or new directory");
    }
    to_remove.push_back(entry.path());
  }
  if (earlier_run && !overwrite) {
    refuse(dir_,
           "holds an earlier run; pass --overwrite to replace it, or choose another directory");
  }
  for (const auto& p : to_remove) fs::remove(p);
  manifest_.open(manifest, std::ios::trunc);
  manifest_ << kManifestHeader << '\n';
  manifest_.flush();
  if (!manifest_) refuse(dir_, "is not writable (cannot write " + manifest.string() + ")");
}

fs::path OutputDirectory::file(const std::string& name) {
  if (!unsafe_name_reason(name).empty())
    throw std::logic_error("output file name '" + name + "' is not a plain file name");
  if (listed_.insert(name).second) {
    manifest_ << name << '\n';
    manifest_.flush();
    if (!manifest_) throw std::runtime_error("cannot write " + (dir_ / kRunManifestName).string());
  }
  return dir_ / name;
}

}  // namespace pelletdem
