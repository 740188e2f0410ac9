#pragma once
// The signals that stop a run or a study cleanly, each running scenario writing its checkpoint
// first: Ctrl-C (SIGINT), kill (SIGTERM), and a closed terminal (SIGHUP). A hang-up is left
// alone where the program was started to ignore it (nohup): there the work must go on. (A broken
// pipe is ignored from the start of main(): ignore_broken_pipes.)
#include <pthread.h>
#include <signal.h>

#include <csignal>

namespace dempack::cli {

/// The stop signals as a set.
inline sigset_t stop_signal_set() {
  sigset_t set;
  ::sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) ::sigaddset(&set, s);
  return set;
}

/// Unblocks the stop signals, at the start of main(): a study starts its runs with them blocked
/// (study.cpp, launch), so that one sent between its fork and the run's exec stays pending instead
/// of being lost with the study's handler. Until a command installs its handlers (on_stop_signals)
/// they have their default action: a run stopped while it sets up ends at once, with nothing lost.
inline void unblock_stop_signals() {
  const sigset_t stops = stop_signal_set();
  ::pthread_sigmask(SIG_UNBLOCK, &stops, nullptr);
}

inline void on_stop_signals(void (*handler)(int)) {
  std::signal(SIGINT, handler);
  std::signal(SIGTERM, handler);
  struct sigaction now {};
  if (::sigaction(SIGHUP, nullptr, &now) == 0 && now.sa_handler != SIG_IGN) std::signal(SIGHUP, handler);
}

/// A broken pipe on stdout or stderr (the reader of `2>&1 | tee log` gone) would by default kill
/// the program at its next line of output, a run without its checkpoint. Ignored, that write fails
/// and the run goes on to its end, its results in files.
inline void ignore_broken_pipes() { std::signal(SIGPIPE, SIG_IGN); }

}  // namespace dempack::cli
