// SPDX-License-Identifier: MIT
#pragma once
/// The plugin ABI. A plugin library exports exactly one symbol,
/// `pelletdem_plugin_table_v<ABI>` (the ABI version is part of the name, so a
/// stale plugin fails to resolve instead of crashing), through BOOST_DLL_ALIAS.
/// It points to a function returning a PluginTable: an ABI number, a build
/// stamp (compiler and library versions, compared at load), and the entries.
#include <cstddef>
#include <cstdint>

#define PELLETDEM_STRINGIFY_IMPL(x) #x
#define PELLETDEM_STRINGIFY(x) PELLETDEM_STRINGIFY_IMPL(x)
#define PELLETDEM_CONCAT_IMPL(a, b) a##b
#define PELLETDEM_CONCAT(a, b) PELLETDEM_CONCAT_IMPL(a, b)

#ifndef PELLETDEM_PLUGIN_ABI
#define PELLETDEM_PLUGIN_ABI 1
#endif

/// Compiler, language and library versions that must match between the core and a plugin.
#define PELLETDEM_BUILD_STAMP                                                             \
  "pelletdem-abi-" PELLETDEM_STRINGIFY(PELLETDEM_PLUGIN_ABI) " gcc-" PELLETDEM_STRINGIFY( \
      __GNUC__) "." PELLETDEM_STRINGIFY(__GNUC_MINOR__) " cxx-" PELLETDEM_STRINGIFY(__cplusplus)

#define PELLETDEM_PLUGIN_TABLE_PREFIX "pelletdem_plugin_table_v"
#define PELLETDEM_PLUGIN_TABLE_SYMBOL \
  PELLETDEM_CONCAT(pelletdem_plugin_table_v, PELLETDEM_PLUGIN_ABI)

namespace pelletdem {

inline constexpr std::uint32_t kPluginAbi = PELLETDEM_PLUGIN_ABI;

enum class PluginKind : std::uint32_t { contact = 1, bond = 2, packing = 3, geometry = 4 };
const char* to_string(PluginKind kind);

/// Base of every object a plugin creates; the registry casts by `PluginEntry::kind`.
class PluginObject {
 public:
  virtual ~PluginObject() = default;
};

struct PluginEntry {
  PluginKind kind;
  const char* name;              ///< model name used in scenarios, snake_case
  const char* version;           ///< model version, semantic
  const char* summary;           ///< one line
  const char* parameter_schema;  ///< JSON Schema of `params`, embedded text
  PluginObject* (*create)();     ///< new object; ownership passes to the caller
};

struct PluginTable {
  std::uint32_t abi;
  const char* build_stamp;
  std::size_t entry_count;
  const PluginEntry* entries;
};

using PluginTableFunction = const PluginTable*();

}  // namespace pelletdem

/// Declares the plugin table of a library. Use once per plugin library:
///   PELLETDEM_PLUGIN_TABLE(entry_a, entry_b)
#define PELLETDEM_PLUGIN_TABLE(...)                                             \
  namespace {                                                                   \
  const ::pelletdem::PluginEntry pelletdem_plugin_entries[] = {__VA_ARGS__};    \
  const ::pelletdem::PluginTable* pelletdem_plugin_table_function() {           \
    static const ::pelletdem::PluginTable table{                                \
        PELLETDEM_PLUGIN_ABI, PELLETDEM_BUILD_STAMP,                            \
        sizeof(pelletdem_plugin_entries) / sizeof(pelletdem_plugin_entries[0]), \
        pelletdem_plugin_entries};                                              \
    return &table;                                                              \
  }                                                                             \
  }                                                                             \
  BOOST_DLL_ALIAS(pelletdem_plugin_table_function, PELLETDEM_PLUGIN_TABLE_SYMBOL)
