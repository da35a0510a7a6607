#pragma once
/// \file keyboard.h
/// Thesis 4.2.3: while a run is in a terminal, the number keys 0-9 pick a map to show
/// for the next step. Off when stdin or stdout is not a terminal (pipelines, farms).

#include <optional>

namespace inkplay::app {

class Keyboard {
public:
    /// Puts the terminal in non-blocking, non-echoing mode when interactive.
    Keyboard();
    /// Restores the terminal.
    ~Keyboard();
    Keyboard(const Keyboard&) = delete;
    Keyboard& operator=(const Keyboard&) = delete;

    bool interactive() const { return m_active; }
    /// The last number key pressed since the previous call, if any.
    std::optional<int> poll_digit();

private:
    bool m_active = false;
};

}  // namespace inkplay::app
