#include "signals.hpp"

#include <signal.h>

#include <initializer_list>

namespace physim::app {
namespace {

volatile std::sig_atomic_t g_interrupt = 0;

extern "C" void on_interrupt(int signal_number) { g_interrupt = signal_number; }

}  // namespace

const volatile std::sig_atomic_t* install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a write interrupted by the signal resumes instead of failing.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  for (const int signal_number : {SIGINT, SIGTERM, SIGUSR1}) sigaction(signal_number, &action, nullptr);
  return &g_interrupt;
}

int interrupt_signal() { return static_cast<int>(g_interrupt); }

}  // namespace physim::app
