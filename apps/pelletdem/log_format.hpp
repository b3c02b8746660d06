// SPDX-License-Identifier: MIT
#pragma once
/// `--log-format`: human text (the default) or one JSON object per line for batch systems
/// (`{"time": "2026-12-17T01:02:03.456Z", "level": "info", "message": "…"}`, UTC).
#include <string>

namespace pelletdem::cli {

/// Applies the format to the default logger; "text" or "json" (the CLI checks the value).
void set_log_format(const std::string& format);

}  // namespace pelletdem::cli
