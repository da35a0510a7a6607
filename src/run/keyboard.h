#pragma once
/// \file keyboard.h
/// Thesis 4.2.3: while a run is in a terminal, the number keys 0-9 pick a map to show
/// for the next step. Off when stdin or stderr (where the run reports) is not a
/// terminal (pipelines, farms). The keys are only taken while the run is the terminal's
/// foreground job: in the background (`&`, Ctrl-Z then `bg`) it neither stops on
/// SIGTTIN/SIGTTOU nor touches the shell's terminal, and Ctrl-Z gives the terminal back
/// as it was.

#include <optional>

namespace inkplay::app {

class Keyboard {
public:
    /// Puts the terminal in non-blocking, non-echoing mode when interactive (and as soon
    /// as the run is in the foreground).
    Keyboard();
    /// Restores the terminal.
    ~Keyboard();
    Keyboard(const Keyboard&) = delete;
    Keyboard& operator=(const Keyboard&) = delete;

    bool interactive() const { return m_active; }
    /// The last number key pressed since the previous call, if any.
    std::optional<int> poll_digit();

private:
    /// Takes the keys if the run is in the foreground; whether it is.
    bool take_keys();

    bool m_active = false;
};

}  // namespace inkplay::app
