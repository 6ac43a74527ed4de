// Starting, watching and stopping child processes, for truav-launch: each child's stdout and
// stderr go to its own log file; a child marked `restart` is started again when it dies.
// Not thread-safe: one supervisor, driven from one thread.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "common/status.h"

namespace truav::proc {

struct ChildSpec {
  std::string name;               // for logs, e.g. "actor-0"
  std::vector<std::string> argv;  // argv[0] is the program path
  std::string log_path;           // appended to; created if missing
  bool restart = false;           // start again when it dies (not after Stop)
  // "NAME=value" entries set in the child's environment, over those it inherits.
  std::vector<std::string> env = {};
};

// What happened to a child in one Poll.
struct ChildEvent {
  std::string name;
  int exit_code = 0;  // valid when !signaled
  int signal = 0;     // the signal that killed it, when signaled
  bool signaled = false;
  bool restarted = false;
  pid_t new_pid = -1;  // when restarted
};

// Runs argv (argv[0] a program path) with this process's stdout and stderr and waits for it:
// its exit code, or 128 + the signal that killed it. An error when it cannot be started.
StatusOr<int> RunToCompletion(const std::vector<std::string>& argv);

class Supervisor {
 public:
  // A child restarted more than max_restarts times within window is not restarted again.
  explicit Supervisor(int max_restarts = 20,
                      std::chrono::seconds window = std::chrono::seconds(60));
  ~Supervisor();  // kills (SIGKILL) and reaps whatever is still running

  // Forks and execs the child. Errors: fork failure, log file that cannot be opened (checked
  // before forking). An exec failure shows up as exit code 127 in a later Poll and in the log.
  StatusOr<pid_t> Start(const ChildSpec& spec);

  // Reaps children that exited, restarts those marked restart, and returns what happened.
  std::vector<ChildEvent> Poll();

  // Sends sig to the named child (no-op if not running). Returns false if unknown.
  bool Signal(const std::string& name, int sig);
  // Sends sig to the named children (all when empty), waits up to timeout for them to exit, then
  // SIGKILLs the rest. Stopped children are not restarted. Returns their exit events.
  std::vector<ChildEvent> Stop(const std::vector<std::string>& names, int sig,
                               std::chrono::milliseconds timeout);

  bool running(const std::string& name) const;
  pid_t pid(const std::string& name) const;  // -1 when not running
  int restarts(const std::string& name) const;
  size_t num_running() const;

 private:
  struct Child {
    ChildSpec spec;
    pid_t pid = -1;
    bool stopping = false;
    std::vector<std::chrono::steady_clock::time_point> restarts = {};
  };
  Child* Find(const std::string& name);
  const Child* Find(const std::string& name) const;
  StatusOr<pid_t> Spawn(Child& child);
  ChildEvent Reaped(Child& child, int status);

  int max_restarts_;
  std::chrono::seconds window_;
  std::vector<Child> children_;
};

}  // namespace truav::proc
