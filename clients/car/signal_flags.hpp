#pragma once

// The car binary's signals (docs/car.md, "Exit codes" and "Reloading the race line on SIGHUP").
// The handlers only set lock-free atomic flags; the control loop reads them between two periods.
//   SIGINT, SIGTERM -> stop: the loop ends and the statistics are printed;
//   SIGHUP          -> reload: the race line file is read again before the next state.
// waitForInputOrWake() waits for the input with ppoll, which a caught signal always interrupts
// (even with SA_RESTART), so that a signal while the loop waits for a state is seen at once, not at
// the next state. SIGHUP restarts the other calls (SA_RESTART): a write of a command to a slow
// reader must not fail because of a reload. SIGINT/SIGTERM do not: they end a blocked write.

namespace pitwall::car {

void installSignalHandlers();

// The signal that asked the loop to stop (SIGINT or SIGTERM), 0 while none has.
int stopSignal();

// True once for each run of SIGHUPs since the last call: the reload asked for, taken.
bool takeReloadRequest();

// Blocks until `fd` is readable (or at its end or in error: the read that follows says which),
// until one of the signals above is caught, or until `wake_fd` becomes readable (another thread
// of the program has something for the loop, line_loader.hpp; the caller drains it; -1: none).
// Returns false when a signal or the wake-up ended the wait, or a signal had been caught before
// it (its flag is set): the caller looks at the flags and waits again. No signal is lost between
// the look at the flags and the wait: they are blocked in between and unblocked atomically by the
// wait itself (ppoll).
bool waitForInputOrWake(int fd, int wake_fd);

}  // namespace pitwall::car
