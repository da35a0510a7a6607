#include "app/keyboard.h"

#include "app/interrupt.h"

#include <csignal>
#include <termios.h>
#include <unistd.h>

namespace inkplay::app {

namespace {
termios g_saved;
bool g_saved_valid = false;

void restore_terminal()
{
    if (g_saved_valid)
        ::tcsetattr(STDIN_FILENO, TCSANOW, &g_saved);
}

}  // namespace

Keyboard::Keyboard()
{
    if (!::isatty(STDIN_FILENO) || !::isatty(STDOUT_FILENO) || ::tcgetattr(STDIN_FILENO, &g_saved) != 0)
        return;
    g_saved_valid = true;
    termios raw = g_saved;
    raw.c_lflag &= ~(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    if (::tcsetattr(STDIN_FILENO, TCSANOW, &raw) != 0)
        return;
    // A signal must not leave the user's shell without echo: an immediate exit (a
    // second Ctrl-C) restores the terminal first; the first one ends the run normally,
    // and the destructor restores it.
    install_interrupt_handlers(restore_terminal);
    m_active = true;
}

Keyboard::~Keyboard()
{
    if (!m_active)
        return;
    restore_terminal();
}

std::optional<int> Keyboard::poll_digit()
{
    if (!m_active)
        return std::nullopt;
    std::optional<int> digit;
    char c;
    while (::read(STDIN_FILENO, &c, 1) == 1)
        if (c >= '0' && c <= '9')
            digit = c - '0';
    return digit;
}

}  // namespace inkplay::app
