// SPDX-License-Identifier: MIT
#pragma once
/// Error types: bad input (names a JSON pointer, exit code 2) and an unstable
/// or failed run (names the step and the cause, exit code 3).
#include <cstdint>
#include <stdexcept>
#include <string>

namespace pelletdem {

/// Invalid scenario or file input. `what()` is one line: "<pointer>: <rule>".
class InputError : public std::runtime_error {
 public:
  InputError(std::string pointer, std::string rule)
      : std::runtime_error(pointer + ": " + rule),
        pointer_(std::move(pointer)),
        rule_(std::move(rule)) {}
  const std::string& pointer() const { return pointer_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string pointer_;
  std::string rule_;
};

/// A plugin library that cannot be used (missing, not a plugin, ABI mismatch).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output that could not be written (disk full, read-only, file too large): names the file.
class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& file)
      : std::runtime_error("cannot write " + file + " (disk full, read-only or too large?)"),
        file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// A simulation that went unstable or could not continue.
class RunError : public std::runtime_error {
 public:
  RunError(std::uint64_t step, std::string cause)
      : std::runtime_error("step " + std::to_string(step) + ": " + cause),
        step_(step),
        cause_(std::move(cause)) {}
  std::uint64_t step() const { return step_; }
  const std::string& cause() const { return cause_; }

 private:
  std::uint64_t step_;
  std::string cause_;
};

}  // namespace pelletdem
