// SPDX-License-Identifier: MIT
#pragma once
/// SIGINT and SIGTERM ask a run (or a sweep) to stop after the current step:
/// the handler only records the signal; the run loop sees it, writes every
/// output and a summary with status "interrupted", and the command exits with
/// 128 + the signal (130 for SIGINT, 143 for SIGTERM).
namespace pelletdem {

/// Installs the handlers for SIGINT and SIGTERM (idempotent).
void install_interrupt_handlers();
/// The signal that asked to stop (SIGINT or SIGTERM), or 0.
int interrupt_signal();
/// Records `signal` as if it had arrived (tests), or 0 to clear it.
void set_interrupt_signal(int signal);
/// "SIGINT", "SIGTERM" or "signal N".
const char* signal_name(int signal);

}  // namespace pelletdem
