#include "run/interrupt.h"

#include "common/error.h"

#include <atomic>
#include <csignal>
#include <string>
#include <unistd.h>

namespace inkplay::app {

namespace {
std::atomic<int> g_signal{0};
void (*g_on_exit)() = nullptr;

extern "C" void on_signal(int sig)
{
    if (g_signal.exchange(sig) != 0) {  // the second signal: leave now
        if (g_on_exit)
            g_on_exit();
        ::_exit(128 + sig);
    }
}
}  // namespace

void install_interrupt_handlers(void (*on_exit)())
{
    g_on_exit = on_exit;
    struct sigaction sa = {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGTERM, SIGINT, SIGHUP})
        ::sigaction(sig, &sa, nullptr);
}

int interrupt_signal() { return g_signal.load(); }

void throw_if_interrupted()
{
    const int sig = g_signal.load();
    if (sig == 0)
        return;
    const char* name = sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : sig == SIGHUP ? "SIGHUP" : "a signal";
    throw Error(ErrorKind::interrupted, std::string("interrupted by ") + name
                                            + ": stopped at a step boundary; every frame written is complete");
}

}  // namespace inkplay::app
