// SPDX-License-Identifier: MIT
#pragma once
/// The directory a run writes into, and the record of what it wrote there.
///
/// A run never deletes or overwrites a file it did not write. Each file a run
/// creates is first listed in the directory's manifest (`pelletdem_run.manifest`,
/// one file name a line, appended and flushed before the file is opened; at the
/// end of the run rewritten to the files that exist), so:
/// - a new or empty directory is used as it is;
/// - a directory holding an earlier run (a manifest, and only files it lists)
///   is refused unless `overwrite` is set, and then exactly the listed files
///   are removed, after the new manifest is in place;
/// - a directory holding anything else is refused, overwrite or not; so is a
///   manifest that is not a plain file (a symbolic link, a hard link);
/// - a directory another run is writing into (an flock on the directory) is
///   refused;
/// - `resume` claims a directory holding an earlier run (a manifest, and only files it lists)
///   to continue it: nothing is removed, and the files it lists stay this run's outputs.
#include <filesystem>
#include <set>
#include <string>

namespace pelletdem {

inline constexpr const char* kRunManifestName = "pelletdem_run.manifest";

class OutputDirectory {
 public:
  /// Claims `dir` for a new run (creating it if needed). Throws InputError("--out", …) when
  /// the directory is refused (see above); nothing in it has changed then.
  OutputDirectory(std::filesystem::path dir, bool overwrite, bool resume = false);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  const std::filesystem::path& path() const { return dir_; }
  /// Registers `name` (a plain file name) as this run's output and returns its full path.
  std::filesystem::path file(const std::string& name);
  /// Rewrites the manifest to the listed files that exist (a name registered for a file that
  /// was never written, e.g. a plot without gnuplot, is dropped).
  void finalize();

 private:
  void append(const std::string& line);
  std::filesystem::path dir_;
  int lock_fd_ = -1;
  int manifest_fd_ = -1;
  std::set<std::string> listed_;
};

}  // namespace pelletdem
