// SPDX-License-Identifier: MIT
#include "pelletdem/output_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>
#include <vector>

#include "pelletdem/error.hpp"
#include "pelletdem/safe_text.hpp"

namespace pelletdem {
namespace {

namespace fs = std::filesystem;
constexpr const char* kManifestHeader = "# pelletdem run outputs v1\n";
constexpr const char* kManifestTemp = "pelletdem_run.manifest.tmp";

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

/// A new file opened for writing that is neither followed through a link nor shared.
int create_exclusive(const fs::path& file) {
  return ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
}

void write_all(int fd, const std::string& text, const fs::path& file) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw IoError(file.string());
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

OutputDirectory::OutputDirectory(fs::path dir, bool overwrite, bool resume) : dir_(std::move(dir)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) refuse(dir_, "is not a directory");
  fs::create_directories(dir_, ec);
  if (ec) refuse(dir_, "cannot be created: " + ec.message());
  lock_fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (lock_fd_ < 0) refuse(dir_, std::string("cannot be opened: ") + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    refuse(dir_, "is being written by another pelletdem run");
  }
  try {
    const fs::path manifest = dir_ / kRunManifestName;
    const auto manifest_status = fs::symlink_status(manifest);
    const bool earlier_run = fs::exists(manifest_status);
    if (earlier_run) {
      struct stat st {};
      if (!fs::is_regular_file(manifest_status) || ::lstat(manifest.c_str(), &st) != 0 ||
          st.st_nlink != 1)
        refuse(dir_, "has a pelletdem_run.manifest that is not a plain file; remove it by hand");
    }
    const std::set<std::string> earlier =
        earlier_run ? read_manifest(manifest) : std::set<std::string>{};
    std::vector<fs::path> to_remove;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (name == kRunManifestName) continue;
      const bool link = entry.is_symlink(ec);
      const bool ours = name == kManifestTemp ? !link : earlier.count(name) > 0;
      // A listed name that is now a link is removed as a link (its target is untouched).
      if (!ours || (!link && !entry.is_regular_file(ec))) {
        refuse(dir_, "holds '" + name +
                         "', which no pelletdem run wrote there; choose an empty or new directory");
      }
      to_remove.push_back(entry.path());
    }
    if (resume) {
      if (!earlier_run) refuse(dir_, "holds no earlier run to resume (no pelletdem_run.manifest)");
      listed_ = earlier;
      manifest_fd_ = ::open(manifest.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
      if (manifest_fd_ < 0) refuse(dir_, "is not writable (cannot open its manifest)");
      return;
    }
    if (earlier_run && !overwrite) {
      refuse(dir_,
             "holds an earlier run; pass --overwrite to replace it, or choose another directory");
    }
    // The new manifest first (written aside, then renamed over the old one), then the removals:
    // a run refused here has changed nothing.
    const fs::path temp = dir_ / kManifestTemp;
    fs::remove(temp, ec);
    manifest_fd_ = create_exclusive(temp);
    if (manifest_fd_ < 0) refuse(dir_, "is not writable (cannot create " + temp.string() + ")");
    write_all(manifest_fd_, kManifestHeader, temp);
    fs::rename(temp, manifest, ec);
    if (ec) refuse(dir_, "is not writable (" + ec.message() + ")");
    for (const auto& p : to_remove)
      if (p.filename() != kManifestTemp) fs::remove(p);
  } catch (...) {
    if (manifest_fd_ >= 0) ::close(manifest_fd_);
    ::close(lock_fd_);
    throw;
  }
}

OutputDirectory::~OutputDirectory() {
  if (manifest_fd_ >= 0) ::close(manifest_fd_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void OutputDirectory::append(const std::string& line) {
  write_all(manifest_fd_, line, dir_ / kRunManifestName);
}

fs::path OutputDirectory::file(const std::string& name) {
  if (!unsafe_name_reason(name).empty())
    throw std::logic_error("output file name '" + name + "' is not a plain file name");
  if (listed_.insert(name).second) append(name + "\n");
  return dir_ / name;
}

void OutputDirectory::finalize() {
  std::string text = kManifestHeader;
  for (const auto& name : listed_) {
    std::error_code ec;
    if (fs::exists(fs::symlink_status(dir_ / name, ec))) text += name + "\n";
  }
  const fs::path temp = dir_ / kManifestTemp;
  std::error_code ec;
  fs::remove(temp, ec);
  const int fd = create_exclusive(temp);
  if (fd < 0) throw IoError(temp.string());
  write_all(fd, text, temp);
  ::close(fd);
  fs::rename(temp, dir_ / kRunManifestName);
  ::close(manifest_fd_);
  manifest_fd_ =
      ::open((dir_ / kRunManifestName).c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
}

}  // namespace pelletdem
