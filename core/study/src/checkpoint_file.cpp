// SPDX-License-Identifier: MIT
#include "pelletdem/checkpoint_file.hpp"

#include <cstring>
#include <fstream>
#include <iterator>

#include "pelletdem/error.hpp"

namespace pelletdem {
namespace {

namespace fs = std::filesystem;
constexpr char kMagic[] = "PELLETDEM-CHECKPOINT\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;

template <class T>
void put(std::ofstream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

template <class T>
bool take(const std::vector<char>& bytes, std::size_t& at, T& value) {
  if (bytes.size() - at < sizeof value) return false;
  std::memcpy(&value, bytes.data() + at, sizeof value);
  at += sizeof value;
  return true;
}

[[noreturn]] void refuse(const fs::path& file, const std::string& why) {
  throw InputError("--resume", "checkpoint '" + file.string() + "' " + why);
}

}  // namespace

std::uint64_t fnv1a(const char* data, std::size_t size, std::uint64_t hash) {
  for (std::size_t k = 0; k < size; ++k) {
    hash ^= static_cast<unsigned char>(data[k]);
    hash *= 1099511628211ull;
  }
  return hash;
}

std::uint64_t fingerprint_of_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  return fnv1a(bytes.data(), bytes.size());
}

void write_checkpoint_file(const fs::path& file, std::uint64_t fingerprint,
                           const std::vector<char>& payload) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(kMagic, kMagicSize);
    put(out, kCheckpointFormat);
    put(out, fingerprint);
    put(out, static_cast<std::uint64_t>(payload.size()));
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    put(out, fnv1a(payload.data(), payload.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw IoError(file.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) throw IoError(file.string());
}

std::vector<char> read_checkpoint_file(const fs::path& file, std::uint64_t expected_fingerprint) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) refuse(file, "does not exist (nothing to resume)");
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  if (bytes.size() < kMagicSize || std::memcmp(bytes.data(), kMagic, kMagicSize) != 0)
    refuse(file, "is not a pelletdem checkpoint");
  std::size_t at = kMagicSize;
  std::uint32_t format = 0;
  std::uint64_t fingerprint = 0, size = 0, checksum = 0;
  if (!take(bytes, at, format)) refuse(file, "is truncated (no format version)");
  if (format != kCheckpointFormat) {
    refuse(file, "has format version " + std::to_string(format) + "; this pelletdem reads " +
                     std::to_string(kCheckpointFormat));
  }
  if (!take(bytes, at, fingerprint) || !take(bytes, at, size))
    refuse(file, "is truncated (header)");
  if (fingerprint != expected_fingerprint)
    refuse(file, "was written for another scenario.json (the file was changed since)");
  if (bytes.size() - at < size || bytes.size() - at - size < sizeof checksum)
    refuse(file, "is truncated (" + std::to_string(bytes.size()) + " bytes)");
  std::vector<char> payload(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                            bytes.begin() + static_cast<std::ptrdiff_t>(at + size));
  at += size;
  take(bytes, at, checksum);
  if (checksum != fnv1a(payload.data(), payload.size()))
    refuse(file, "is corrupted (checksum mismatch)");
  if (at != bytes.size()) refuse(file, "has trailing bytes");
  return payload;
}

}  // namespace pelletdem
