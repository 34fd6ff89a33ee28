#pragma once
// SIGINT/SIGTERM handling for long runs: the handler only sets a flag; the
// solver loop checks it after each step, writes a checkpoint and a summary
// marked "interrupted": true, and exits non-zero.
namespace granrt {

/// Install the handlers (idempotent).
void install_interrupt_handlers();
/// True once SIGINT or SIGTERM was received.
bool interrupt_requested();
/// The signal received (0 if none).
int interrupt_signal();
/// For tests: clear the flag.
void reset_interrupt();

}  // namespace granrt
