// SPDX-License-Identifier: MIT
#pragma once
/// What was built: the project version and the git commit of the source tree at configure
/// time ("unknown" outside a git checkout).
namespace pelletdem {

const char* version();
const char* source_commit();

}  // namespace pelletdem
