// SPDX-License-Identifier: MIT
#pragma once
/// The directory a run writes into, and the record of what it wrote there.
///
/// A run never deletes or overwrites a file it did not write. Each file a run
/// creates is first listed in the directory's manifest (`pelletdem_run.manifest`,
/// one file name a line, appended and flushed before the file is opened), so:
/// - a new or empty directory is used as it is;
/// - a directory holding an earlier run (a manifest, and only files it lists)
///   is refused unless `overwrite` is set, and then exactly the listed files
///   are removed before the new run writes anything;
/// - a directory holding anything else is refused, overwrite or not.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace pelletdem {

inline constexpr const char* kRunManifestName = "pelletdem_run.manifest";

class OutputDirectory {
 public:
  /// Claims `dir` for a new run (creating it if needed). Throws InputError("--out", …) when
  /// the directory holds files no run wrote, or an earlier run and `overwrite` is false.
  OutputDirectory(std::filesystem::path dir, bool overwrite);

  const std::filesystem::path& path() const { return dir_; }
  /// Registers `name` (a plain file name) as this run's output and returns its full path.
  std::filesystem::path file(const std::string& name);

 private:
  std::filesystem::path dir_;
  std::ofstream manifest_;
  std::set<std::string> listed_;
};

}  // namespace pelletdem
