// SPDX-License-Identifier: MIT
#pragma once
/// Loads plugin libraries (Boost.DLL), checks their ABI stamp, and makes model
/// objects by kind and name. Every object it makes holds a reference to its
/// library, so libraries outlive every object made from them.
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "pelletdem/plugin_api.hpp"
#include "pelletdem/plugin_handle.hpp"

namespace pelletdem {

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// Loads one plugin library. Throws PluginError naming the file if it is
  /// missing, not a pelletdem plugin, or built for another ABI.
  void load_file(const std::filesystem::path& file);
  /// Loads every `*.so` in a directory. Failures are collected in `load_failures()`, not thrown.
  void load_directory(const std::filesystem::path& dir);
  /// Built-in directory (next to the core library) and every entry of PELLETDEM_PLUGIN_PATH.
  void load_default_locations();

  const std::vector<PluginInfo>& plugins() const { return infos_; }
  const std::vector<std::string>& load_failures() const { return failures_; }
  const PluginInfo* find(PluginKind kind, const std::string& name) const;
  /// Names of every plugin of a kind, comma separated (for error messages).
  std::string names(PluginKind kind) const;

  /// Makes an object; throws PluginError if no plugin of that kind and name is loaded.
  template <class T>
  PluginHandle<T> create(const std::string& name) const {
    static_assert(std::is_base_of_v<PluginObject, T>, "create<T>: T is a plugin interface");
    // The kind comes from the interface, and the registry only makes objects of entries of
    // that kind, so the cast below is to the type the plugin made.
    auto [lib, raw] = create_raw(T::kind, name);
    return PluginHandle<T>(std::move(lib), std::unique_ptr<T>(static_cast<T*>(raw)));
  }

  static std::filesystem::path builtin_directory();

 private:
  std::pair<std::shared_ptr<boost::dll::shared_library>, PluginObject*> create_raw(
      PluginKind kind, const std::string& name) const;

  std::vector<std::shared_ptr<boost::dll::shared_library>> libraries_;
  std::vector<PluginInfo> infos_;
  std::vector<const PluginEntry*> entries_;  // parallel to infos_
  std::vector<std::size_t> library_of_;      // parallel to infos_
  std::vector<std::string> failures_;
};

}  // namespace pelletdem
