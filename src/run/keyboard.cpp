#include "run/keyboard.h"

#include "run/interrupt.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <termios.h>
#include <unistd.h>

namespace inkplay::app {

namespace {

termios g_saved;  ///< the terminal as the run found it
termios g_keys;   ///< unbuffered, no echo: a key reaches the run without Enter
std::atomic<bool> g_keys_on{false};

/// Only the terminal's foreground process group may change it or read from it: a
/// background run (`inkplay ... &`, or `bg` after Ctrl-Z) doing either is stopped by
/// SIGTTOU or SIGTTIN. Async-signal-safe (tcgetpgrp, getpgrp).
bool in_foreground() { return ::tcgetpgrp(STDIN_FILENO) == ::getpgrp(); }

void restore_terminal()  // async-signal-safe: the signal handlers call it
{
    if (g_keys_on.exchange(false) && in_foreground())
        ::tcsetattr(STDIN_FILENO, TCSANOW, &g_saved);
}

/// Ctrl-Z: give the shell its terminal back as it was, stop, and on SIGCONT let the
/// next poll take the keys again (if the run is then in the foreground).
extern "C" void on_terminal_stop(int)
{
    const int saved_errno = errno;
    restore_terminal();
    struct sigaction stop = {}, previous = {};
    stop.sa_handler = SIG_DFL;
    ::sigaction(SIGTSTP, &stop, &previous);
    sigset_t tstp;
    sigemptyset(&tstp);
    sigaddset(&tstp, SIGTSTP);
    ::pthread_sigmask(SIG_UNBLOCK, &tstp, nullptr);  // blocked inside its own handler
    ::raise(SIGTSTP);                                // stopped here until SIGCONT
    ::sigaction(SIGTSTP, &previous, nullptr);
    errno = saved_errno;
}

void set_handler(int sig, void (*handler)(int))
{
    struct sigaction sa = {};
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
}

}  // namespace

Keyboard::Keyboard()
{
    if (!::isatty(STDIN_FILENO) || !::isatty(STDERR_FILENO) || ::tcgetattr(STDIN_FILENO, &g_saved) != 0)
        return;
    g_keys = g_saved;
    g_keys.c_lflag &= ~(ICANON | ECHO);
    g_keys.c_cc[VMIN] = 0;
    g_keys.c_cc[VTIME] = 0;
    // A signal must not leave the user's shell without echo: an immediate exit (a
    // second Ctrl-C) restores the terminal first; the first one ends the run normally,
    // and the destructor restores it.
    install_interrupt_handlers(restore_terminal);
    set_handler(SIGTSTP, on_terminal_stop);
    set_handler(SIGTTIN, SIG_IGN);  // a read that races a move to the background fails (EIO), never stops
    m_active = true;
    take_keys();
}

Keyboard::~Keyboard()
{
    if (!m_active)
        return;
    restore_terminal();
    set_handler(SIGTSTP, SIG_DFL);
    set_handler(SIGTTIN, SIG_DFL);
}

bool Keyboard::take_keys()
{
    if (!in_foreground())
        return false;
    if (!g_keys_on.load()) {
        if (::tcsetattr(STDIN_FILENO, TCSANOW, &g_keys) != 0)
            return false;
        g_keys_on = true;
    }
    return true;
}

std::optional<int> Keyboard::poll_digit()
{
    if (!m_active || !take_keys())
        return std::nullopt;
    std::optional<int> digit;
    char c;
    while (::read(STDIN_FILENO, &c, 1) == 1)
        if (c >= '0' && c <= '9')
            digit = c - '0';
    return digit;
}

}  // namespace inkplay::app
