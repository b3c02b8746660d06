// SPDX-License-Identifier: MIT
#pragma once
/// The binary archive of a checkpoint: values and vectors of trivially copyable values, and
/// strings, written in order into a byte buffer and read back in the same order. The reader
/// checks every length against what is left, so a truncated or corrupted payload is a
/// StateFormatError, never a read past the end. Byte order and sizes are the machine's: a
/// checkpoint is read on the machine type that wrote it (docs/theory.md §1.4).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "pelletdem/types.hpp"

namespace pelletdem {

/// Stored as its bytes: trivially copyable values, and Vec3 (three contiguous doubles).
template <class T>
concept RawArchivable = std::is_trivially_copyable_v<T> || std::is_same_v<T, Vec3>;

struct StateFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  template <RawArchivable T>
  void put(const T& value) {
    append(static_cast<const void*>(&value), sizeof(T));
  }
  template <RawArchivable T>
  void put(const std::vector<T>& values) {
    put<std::uint64_t>(values.size());
    append(static_cast<const void*>(values.data()), values.size() * sizeof(T));
  }
  /// The direction-neutral name: one field list (`a.io(x)` for each field) serves a writer and
  /// a reader alike, so the write and read orders cannot drift apart.
  template <class T>
  void io(const T& value) {
    put(value);
  }
  void put(const std::string& text) {
    put<std::uint64_t>(text.size());
    append(text.data(), text.size());
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  void append(const void* data, std::size_t n) {
    if (n == 0) return;  // an empty vector's data() may be null
    const auto* p = static_cast<const char*>(data);
    bytes_.insert(bytes_.end(), p, p + n);
  }
  std::vector<char> bytes_;
};

class StateReader {
 public:
  StateReader(const char* data, std::size_t size) : data_(data), size_(size) {}
  template <RawArchivable T>
  T get() {
    T value;
    take(static_cast<void*>(&value), sizeof(T));
    return value;
  }
  template <RawArchivable T>
  void get(T& value) {
    value = get<T>();
  }
  template <RawArchivable T>
  void get(std::vector<T>& values) {
    const auto n = get<std::uint64_t>();
    if (n > (size_ - at_) / sizeof(T))
      throw StateFormatError("a vector is longer than the data left (truncated or corrupted)");
    values.resize(n);
    take(static_cast<void*>(values.data()), n * sizeof(T));
  }
  void get(std::string& text) {
    const auto n = get<std::uint64_t>();
    if (n > size_ - at_) throw StateFormatError("a string is longer than the data left");
    text.assign(data_ + at_, n);
    at_ += n;
  }
  template <class T>
  void io(T& value) {
    get(value);
  }
  /// A vector read back must have the length the rebuilt run already has (the same scenario).
  template <RawArchivable T>
  void get_same_size(std::vector<T>& values, const char* what) {
    const std::size_t expected = values.size();
    get(values);
    if (values.size() != expected)
      throw StateFormatError(std::string(what) + ": " + std::to_string(values.size()) +
                             " entries in the checkpoint, " + std::to_string(expected) +
                             " in the scenario");
  }
  bool at_end() const { return at_ == size_; }

 private:
  void take(void* out, std::size_t n) {
    if (n > size_ - at_) throw StateFormatError("the data ends early (truncated or corrupted)");
    if (n == 0) return;  // an empty vector's data() may be null
    std::memcpy(out, data_ + at_, n);
    at_ += n;
  }
  const char* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace pelletdem
