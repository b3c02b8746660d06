// SPDX-License-Identifier: MIT
#pragma once
/// Text that leaves the program: names that become file names, fields that go
/// into CSV headers, strings that go into gnuplot scripts.
#include <filesystem>
#include <string>
#include <string_view>

namespace pelletdem {

/// Longest name accepted as a file or directory name.
inline constexpr std::size_t kMaxNameLength = 100;

/// Why `name` cannot be a single file or directory name, or "" if it can: only letters,
/// digits and `_ - + . =`, not starting with `.` or `-`, 1 to kMaxNameLength characters (so no
/// `/`, no `..`, no control characters, nothing a shell or a file system reads specially).
std::string unsafe_name_reason(std::string_view name);

/// Throws InputError(pointer, …) if `name` is not a safe file name.
void require_safe_name(std::string_view name, const std::string& pointer);

/// One CSV field (RFC 4180): quoted, with doubled quotes, when it holds `,` `"` or a line break.
std::string csv_field(std::string_view text);

/// Text for one Markdown table cell (or a one-line heading): `|` and `\` escaped with a
/// backslash, line breaks and other control characters replaced by a space, so the text can
/// neither end a cell nor start a new row.
std::string markdown_cell(std::string_view text);

/// A gnuplot single-quoted string literal: `'` doubled. Returns false (and leaves `out` alone)
/// for text with control characters, which no gnuplot literal can carry.
bool gnuplot_single_quoted(std::string_view text, std::string& out);

/// A file name as a gnuplot string literal, made absolute first: gnuplot reads a name that
/// starts with '|' or '<' as a command to run, and an absolute path never does.
bool gnuplot_file_literal(const std::filesystem::path& file, std::string& out);

}  // namespace pelletdem
