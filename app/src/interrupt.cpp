#include "interrupt.h"

#include <sys/prctl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

namespace exitance::app {
namespace {

std::atomic<int> g_signal{0};

extern "C" void on_signal(int sig) {
    int none = 0;
    g_signal.compare_exchange_strong(none, sig);
}

}  // namespace

void install_interrupt_handlers() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: waitpid returns EINTR
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    if (const char* parent = std::getenv(kBatchParentEnv)) {
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        // The batch may have died before the request took hold.
        if (std::to_string(::getppid()) != parent) on_signal(SIGTERM);
    }
}

int interrupt_signal() {
    return g_signal.load();
}

void throw_if_interrupted(const std::string& during, const std::string& kept) {
    const int sig = interrupt_signal();
    if (sig == 0) return;
    throw Interrupted(sig, fmt::format("interrupted by {} {}; {}",
                                       sig == SIGINT    ? "SIGINT"
                                       : sig == SIGTERM ? "SIGTERM"
                                                        : "a signal",
                                       during, kept));
}

}  // namespace exitance::app
