// SPDX-License-Identifier: MIT
// Plugin table of the Timoshenko beam bond model.
#include <boost/dll/alias.hpp>

#include "timoshenko_beam.hpp"

extern const char pelletdem_schema_timoshenko_beam[];

namespace {
pelletdem::PluginObject* make_timoshenko_beam() {
  return new pelletdem::timoshenko_beam::TimoshenkoBeam();
}
}  // namespace

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::bond, "timoshenko_beam", "1.0.0",
    "Timoshenko-Ehrenfest beam bond (EBPM) with stress-based breakage in tension, compression and "
    "shear",
    pelletdem_schema_timoshenko_beam, &make_timoshenko_beam})
