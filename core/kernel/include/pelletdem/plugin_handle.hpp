// SPDX-License-Identifier: MIT
#pragma once
/// What the kernel holds of a loaded plugin: the object it made, with a share of its library
/// (so the library outlives the object), and the plugin's description.
#include <filesystem>
#include <memory>
#include <string>

#include "pelletdem/plugin_api.hpp"

namespace boost::dll {
class shared_library;
}

namespace pelletdem {

/// An object made by a plugin, owning a share of its library.
template <class T>
class PluginHandle {
 public:
  PluginHandle() = default;
  PluginHandle(std::shared_ptr<boost::dll::shared_library> lib, std::unique_ptr<T> object)
      : library_(std::move(lib)), object_(std::move(object)) {}
  PluginHandle(PluginHandle&&) noexcept = default;
  PluginHandle& operator=(PluginHandle&& other) noexcept {
    object_ = std::move(other.object_);  // destroy our object before dropping our library
    library_ = std::move(other.library_);
    return *this;
  }
  ~PluginHandle() { object_.reset(); }
  T* operator->() const { return object_.get(); }
  T& operator*() const { return *object_; }
  T* get() const { return object_.get(); }
  explicit operator bool() const { return static_cast<bool>(object_); }

 private:
  std::shared_ptr<boost::dll::shared_library> library_;  // declared first: destroyed last
  std::unique_ptr<T> object_;
};

struct PluginInfo {
  PluginKind kind;
  std::string name;
  std::string version;
  std::string summary;
  std::string parameter_schema;
  std::filesystem::path file;
};

}  // namespace pelletdem
