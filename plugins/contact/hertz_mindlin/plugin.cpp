// SPDX-License-Identifier: MIT
// Plugin table of the Hertz–Mindlin contact model.
#include <boost/dll/alias.hpp>

#include "hertz_mindlin.hpp"

extern const char pelletdem_schema_hertz_mindlin[];

namespace {
pelletdem::PluginObject* make_hertz_mindlin() {
  return new pelletdem::hertz_mindlin::HertzMindlin();
}
}  // namespace

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::contact, "hertz_mindlin", "1.0.0",
    "Hertz-Mindlin (no slip) with restitution damping, Coulomb friction and rolling friction",
    pelletdem_schema_hertz_mindlin, &make_hertz_mindlin})
