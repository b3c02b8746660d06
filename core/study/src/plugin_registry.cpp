// SPDX-License-Identifier: MIT
#include "pelletdem/plugin_registry.hpp"

#include <algorithm>
#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "pelletdem/error.hpp"

namespace pelletdem {
namespace fs = std::filesystem;

PluginRegistry::PluginRegistry() = default;

// Objects made from the libraries hold their own shared_ptr, so dropping ours is safe.
PluginRegistry::~PluginRegistry() = default;

namespace {

const std::string kTableSymbol = PELLETDEM_STRINGIFY(PELLETDEM_PLUGIN_TABLE_SYMBOL);

/// Reads the exported symbols from the file without loading it: a library that is not a
/// plugin (a system library on PELLETDEM_PLUGIN_PATH) is never dlopen'ed, so none of its
/// constructors or destructors ever runs in this process.
enum class TableExport { ours, other_abi, none, unreadable };
TableExport table_export(const fs::path& file) {
  try {
    boost::dll::library_info info(file);
    TableExport found = TableExport::none;
    for (const auto& s : info.symbols()) {
      if (s == kTableSymbol) return TableExport::ours;
      if (s.rfind(PELLETDEM_PLUGIN_TABLE_PREFIX, 0) == 0) found = TableExport::other_abi;
    }
    return found;
  } catch (const std::exception&) {
    return TableExport::unreadable;
  }
}

/// Looks for a plugin table of another ABI version among the exported symbols.
std::string other_abi_symbol(const fs::path& file) {
  try {
    boost::dll::library_info info(file);
    for (const auto& s : info.symbols()) {
      if (s.rfind(PELLETDEM_PLUGIN_TABLE_PREFIX, 0) == 0) return s;
    }
  } catch (const std::exception&) {
    // Not an ELF file we can read; the caller reports it as "not a plugin".
  }
  return {};
}

}  // namespace

void PluginRegistry::load_file(const fs::path& file) {
  const std::string where = file.string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw PluginError(where + ": plugin file not found");
  const fs::path canonical = fs::canonical(file, ec);
  for (const auto& info : infos_) {
    if (fs::equivalent(info.file, canonical, ec)) return;  // already loaded
  }

  const TableExport exported = table_export(canonical);
  if (exported == TableExport::none)
    throw PluginError(where + ": not a pelletdem plugin (no exported symbol '" + kTableSymbol +
                      "')");
  if (exported == TableExport::other_abi) {
    throw PluginError(where + ": plugin ABI mismatch: library exports '" +
                      other_abi_symbol(canonical) + "', this pelletdem needs '" + kTableSymbol +
                      "'; rebuild the plugin");
  }
  auto lib = std::make_shared<boost::dll::shared_library>();
  try {
    lib->load(canonical, boost::dll::load_mode::rtld_now);
  } catch (const std::exception& e) {
    throw PluginError(where + ": cannot load library: " + e.what());
  }
  if (!lib->has(kTableSymbol)) {
    const std::string other = other_abi_symbol(canonical);
    if (!other.empty()) {
      throw PluginError(where + ": plugin ABI mismatch: library exports '" + other +
                        "', this pelletdem needs '" + kTableSymbol + "'; rebuild the plugin");
    }
    throw PluginError(where + ": not a pelletdem plugin (no exported symbol '" + kTableSymbol +
                      "')");
  }
  const auto table_fn = lib->get_alias<PluginTableFunction>(kTableSymbol);
  const PluginTable* table = table_fn();
  if (table == nullptr || table->abi != kPluginAbi ||
      std::strcmp(table->build_stamp, PELLETDEM_BUILD_STAMP) != 0) {
    throw PluginError(where + ": plugin ABI stamp mismatch: plugin '" +
                      std::string(table ? table->build_stamp : "none") + "', core '" +
                      PELLETDEM_BUILD_STAMP + "'; rebuild the plugin");
  }

  const std::size_t lib_index = libraries_.size();
  libraries_.push_back(lib);
  for (std::size_t k = 0; k < table->entry_count; ++k) {
    const PluginEntry& e = table->entries[k];
    if (const PluginInfo* existing = find(e.kind, e.name)) {
      failures_.push_back(where + ": " + to_string(e.kind) + " plugin '" + e.name +
                          "' ignored, already provided by " + existing->file.string());
      continue;
    }
    infos_.push_back(
        PluginInfo{e.kind, e.name, e.version, e.summary, e.parameter_schema, canonical});
    entries_.push_back(&e);
    library_of_.push_back(lib_index);
  }
}

void PluginRegistry::load_directory(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    failures_.push_back(dir.string() + ": plugin directory not found");
    return;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".so") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());  // deterministic precedence
  for (const auto& f : files) {
    try {
      load_file(f);
    } catch (const PluginError& e) {
      failures_.emplace_back(e.what());
    }
  }
}

fs::path PluginRegistry::builtin_directory() {
  const fs::path core = boost::dll::this_line_location();
  return core.parent_path() / "pelletdem" / "plugins";
}

void PluginRegistry::load_default_locations() {
  load_directory(builtin_directory());
  if (const char* env = std::getenv("PELLETDEM_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string part;
    while (std::getline(ss, part, ':')) {
      if (!part.empty()) load_directory(part);
    }
  }
}

const PluginInfo* PluginRegistry::find(PluginKind kind, const std::string& name) const {
  for (const auto& info : infos_) {
    if (info.kind == kind && info.name == name) return &info;
  }
  return nullptr;
}

std::string PluginRegistry::names(PluginKind kind) const {
  std::string out;
  for (const auto& info : infos_) {
    if (info.kind != kind) continue;
    if (!out.empty()) out += ", ";
    out += info.name;
  }
  return out.empty() ? "none" : out;
}

std::pair<std::shared_ptr<boost::dll::shared_library>, PluginObject*> PluginRegistry::create_raw(
    PluginKind kind, const std::string& name) const {
  for (std::size_t k = 0; k < infos_.size(); ++k) {
    if (infos_[k].kind == kind && infos_[k].name == name) {
      return {libraries_[library_of_[k]], entries_[k]->create()};
    }
  }
  throw PluginError(std::string("no ") + to_string(kind) + " plugin named '" + name +
                    "' (loaded: " + names(kind) + ")");
}

}  // namespace pelletdem
