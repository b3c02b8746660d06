// SPDX-License-Identifier: MIT
#pragma once
/// Reads back the VTK series a run wrote (vtk_writer.hpp): the .pvd time list and the arrays of
/// one particles/bonds frame, for analyses of a finished run (`pelletdem analyze-fragments`).
/// pelletdem's own frames are read, in any of its encodings (ascii, appended raw binary,
/// base64: vtp_file.hpp); anything else is an InputError naming the file.
#include <filesystem>
#include <string>
#include <vector>

#include "pelletdem/fragments.hpp"

namespace pelletdem {

struct VtkSeriesEntry {
  double time = 0.0;           ///< s
  std::filesystem::path file;  ///< absolute, beside the .pvd
};

/// The frames listed in a .pvd collection, in file order.
std::vector<VtkSeriesEntry> read_pvd(const std::filesystem::path& pvd);

/// The numbers of the DataArray called `name` in a .vtp file's text (`components` per tuple,
/// checked); throws InputError(file, …) when it is missing or malformed.
std::vector<double> vtk_data_array(const std::string& text, const std::string& name,
                                   std::size_t components, const std::filesystem::path& file);

/// The spheres (position, radius, mass) of a particles frame and, if `bonds_vtp` is not empty,
/// the bonds (ends and state) of the bonds frame of the same time; `broken_vtp` (the
/// broken-bonds frame of that time, may be empty) gives the count of bonds broken by then, so the
/// damage fraction counts them (the bonds frame lists only the unbroken ones).
FragmentInput read_fragment_frame(const std::filesystem::path& particles_vtp,
                                  const std::filesystem::path& bonds_vtp,
                                  const std::filesystem::path& broken_vtp = {});

}  // namespace pelletdem
