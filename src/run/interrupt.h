#pragma once
/// \file interrupt.h
/// SIGTERM and SIGINT (farm pre-emption, scancel, Ctrl-C): the first asks the run to
/// stop at the next step boundary, once the frames already handed to the writer are
/// complete; a second exits at once (a temp file may stay, never a partial frame
/// under a final name; the next run removes it).

#include <functional>

namespace inkplay::app {

/// Installs the handlers; `on_exit` runs in the handler before an immediate exit
/// (it must be async-signal-safe, e.g. restore the terminal).
void install_interrupt_handlers(void (*on_exit)() = nullptr);

/// The signal received (SIGTERM, SIGINT ...), or 0.
int interrupt_signal();

/// Throws Error(interrupted) when a signal asked the run to stop.
void throw_if_interrupted();

}  // namespace inkplay::app
