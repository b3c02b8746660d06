// SPDX-License-Identifier: MIT
#include "pelletdem/plugin_api.hpp"

namespace pelletdem {

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::contact:
      return "contact";
    case PluginKind::bond:
      return "bond";
    case PluginKind::packing:
      return "packing";
    case PluginKind::geometry:
      return "geometry";
  }
  return "unknown";
}

}  // namespace pelletdem
