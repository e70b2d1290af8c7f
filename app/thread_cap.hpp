#pragma once
/// --threads as a run uses it (core/cpu_budget.hpp says what a process may use).
namespace physim::app {

/// 0 -> usable_cpus(); N above usable_cpus() -> capped, with one note on
/// stderr per process unless `quiet`.
int capped_thread_count(int requested, bool quiet);

}  // namespace physim::app
