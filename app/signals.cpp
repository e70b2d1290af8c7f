#include "signals.hpp"

#include <signal.h>

#include <initializer_list>

#include "exit_summary.hpp"

namespace physim::app {
namespace {

volatile std::sig_atomic_t g_interrupt = 0;
/// Nesting depth of CriticalWrite (main thread only; read by the handler).
volatile std::sig_atomic_t g_critical = 0;
/// A second SIGINT arrived during a critical write.
volatile std::sig_atomic_t g_kill_pending = 0;

/// Dies of SIGINT as an unhandled Ctrl-C would (exit status 130 in a shell),
/// after writing the prepared --summary-json (exit_summary.hpp).
void die_of_sigint() {
  write_signal_summary(SIGINT);
  signal(SIGINT, SIG_DFL);
  raise(SIGINT);
}

extern "C" void on_interrupt(int signal_number) {
  if (g_interrupt == 0) {
    g_interrupt = signal_number;
    return;
  }
  // Repeats: only Ctrl-C again means "stop now", and not in the middle of a checkpoint.
  if (signal_number != SIGINT) return;
  if (g_critical > 0) {
    g_kill_pending = 1;
    return;
  }
  die_of_sigint();  // signal() and raise() are async-signal-safe
}

}  // namespace

const volatile std::sig_atomic_t* install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a write interrupted by the signal resumes instead of failing.
  action.sa_flags = SA_RESTART;
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGUSR1}) sigaction(signal_number, &action, nullptr);
  return &g_interrupt;
}

int interrupt_signal() { return static_cast<int>(g_interrupt); }

CriticalWrite::CriticalWrite() { g_critical = g_critical + 1; }

CriticalWrite::~CriticalWrite() {
  g_critical = g_critical - 1;
  if (g_critical == 0 && g_kill_pending != 0) die_of_sigint();
}

}  // namespace physim::app
