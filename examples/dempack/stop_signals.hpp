#pragma once
// The signals that stop a run or a study cleanly, each running scenario writing its checkpoint
// first: Ctrl-C (SIGINT), kill (SIGTERM), and a closed terminal (SIGHUP). A hang-up is left
// alone where the program was started to ignore it (nohup): there the work must go on.
#include <signal.h>

#include <csignal>

namespace dempack::cli {

inline void on_stop_signals(void (*handler)(int)) {
  std::signal(SIGINT, handler);
  std::signal(SIGTERM, handler);
  struct sigaction now {};
  if (::sigaction(SIGHUP, nullptr, &now) == 0 && now.sa_handler != SIG_IGN) std::signal(SIGHUP, handler);
}

}  // namespace dempack::cli
