// SPDX-License-Identifier: MIT
#include "pelletdem/safe_text.hpp"

#include "pelletdem/error.hpp"

namespace pelletdem {
namespace {

bool allowed(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '+' || c == '.' || c == '=';
}

}  // namespace

std::string unsafe_name_reason(std::string_view name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > kMaxNameLength)
    return "must be at most " + std::to_string(kMaxNameLength) + " characters (is " +
           std::to_string(name.size()) + ")";
  if (name.front() == '.' || name.front() == '-') return "must not start with '.' or '-'";
  for (char c : name) {
    if (!allowed(c)) {
      const auto u = static_cast<unsigned char>(c);
      std::string shown = "byte " + std::to_string(u);
      if (u >= 0x20 && u < 0x7f) shown = std::string{'\'', c, '\''};  // (no GCC 12 -Wrestrict)
      return "may hold only letters, digits and _ - + . = (found " + shown + ")";
    }
  }
  return "";
}

void require_safe_name(std::string_view name, const std::string& pointer) {
  const std::string why = unsafe_name_reason(name);
  if (!why.empty()) throw InputError(pointer, "is used as a file name and " + why);
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::string markdown_cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|' || c == '\\') out.push_back('\\');
    out.push_back(static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? ' ' : c);
  }
  return out;
}

bool gnuplot_single_quoted(std::string_view text, std::string& out) {
  std::string quoted = "'";
  for (char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
    if (c == '\'') quoted += '\'';
    quoted += c;
  }
  out = quoted + "'";
  return true;
}

bool gnuplot_file_literal(const std::filesystem::path& file, std::string& out) {
  return gnuplot_single_quoted(std::filesystem::absolute(file).lexically_normal().string(), out);
}

}  // namespace pelletdem
