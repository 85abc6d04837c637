#include "app/stop_signal.hpp"

#include <unistd.h>

#include <csignal>

namespace fiberdem::app {
namespace {

volatile std::sig_atomic_t stop_signal = 0;
struct sigaction previous_int, previous_term;

extern "C" void on_stop_signal(int sig) {
    if (stop_signal != 0) _exit(128 + sig);  // the second: at once (async-signal-safe)
    stop_signal = sig;
}

}  // namespace

StopSignals::StopSignals() {
    stop_signal = 0;
    struct sigaction a {};
    a.sa_handler = on_stop_signal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = SA_RESTART;  // writes in flight complete rather than fail with EINTR
    sigaction(SIGINT, &a, &previous_int);
    sigaction(SIGTERM, &a, &previous_term);
}

StopSignals::~StopSignals() {
    sigaction(SIGINT, &previous_int, nullptr);
    sigaction(SIGTERM, &previous_term, nullptr);
}

bool StopSignals::requested() { return stop_signal != 0; }

int StopSignals::signal() { return stop_signal; }

}  // namespace fiberdem::app
