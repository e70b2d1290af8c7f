#include "signals.hpp"

#include <signal.h>

#include <initializer_list>

#include "exit_summary.hpp"

namespace physim::app {
namespace {

volatile std::sig_atomic_t g_interrupt = 0;
/// Signals received once, by number: the second of a kind kills.
volatile std::sig_atomic_t g_seen[65] = {};

extern "C" void on_interrupt(int signal_number) {
  if (signal_number > 0 && signal_number < 65 && g_seen[signal_number] != 0) {
    // The second of its kind: the summary says so, then the process dies of
    // it as it would unhandled (signal() and raise() are async-signal-safe;
    // the signal is blocked in its handler, so it is delivered on return).
    write_signal_summary(signal_number);
    signal(signal_number, SIG_DFL);
    raise(signal_number);
    return;
  }
  if (signal_number > 0 && signal_number < 65) g_seen[signal_number] = 1;
  g_interrupt = signal_number;
}

}  // namespace

const volatile std::sig_atomic_t* install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a write interrupted by the signal resumes instead of failing.
  action.sa_flags = SA_RESTART;
  for (const int signal_number : {SIGINT, SIGTERM, SIGUSR1}) sigaction(signal_number, &action, nullptr);
  return &g_interrupt;
}

int interrupt_signal() { return static_cast<int>(g_interrupt); }

}  // namespace physim::app
