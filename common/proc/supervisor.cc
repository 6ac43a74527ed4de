#include "common/proc/supervisor.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <thread>

namespace truav::proc {

StatusOr<int> RunToCompletion(const std::vector<std::string>& argv) {
  if (argv.empty()) return Status::InvalidArgument("RunToCompletion: empty command line");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  if (const int err = ::posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ);
      err != 0) {
    return Status::Unavailable("{}: cannot start: {}", argv[0], std::strerror(err));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return Status::Internal("{}: waitpid: {}", argv[0], std::strerror(errno));
  }
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
}

Supervisor::Supervisor(int max_restarts, std::chrono::seconds window)
    : max_restarts_(max_restarts), window_(window) {}

Supervisor::~Supervisor() {
  for (Child& c : children_) {
    if (c.pid > 0) {
      ::kill(c.pid, SIGKILL);
      int status = 0;
      ::waitpid(c.pid, &status, 0);
      c.pid = -1;
    }
  }
}

Supervisor::Child* Supervisor::Find(const std::string& name) {
  for (Child& c : children_) {
    if (c.spec.name == name) return &c;
  }
  return nullptr;
}

const Supervisor::Child* Supervisor::Find(const std::string& name) const {
  for (const Child& c : children_) {
    if (c.spec.name == name) return &c;
  }
  return nullptr;
}

StatusOr<pid_t> Supervisor::Spawn(Child& child) {
  const ChildSpec& spec = child.spec;
  if (spec.argv.empty()) return Status::InvalidArgument("{}: empty command line", spec.name);
  const int fd = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status::Unavailable("{}: cannot open log file {}: {}", spec.name, spec.log_path,
                               std::strerror(errno));
  }
  std::vector<char*> argv;
  for (const std::string& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The child's environment, built before fork (setenv is not async-signal-safe).
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced = std::any_of(spec.env.begin(), spec.env.end(), [&](const std::string& s) {
      return s.compare(0, name.size() + 1, name + "=") == 0;
    });
    if (!replaced) env_strings.push_back(entry);
  }
  env_strings.insert(env_strings.end(), spec.env.begin(), spec.env.end());
  std::vector<char*> envp;
  for (const std::string& e : env_strings) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fd);
    return Status::Unavailable("{}: fork: {}", spec.name, std::strerror(err));
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec. It dies with the supervisor: SIGTERM
    // (the learner checkpoints on it) when the supervising thread dies, even by SIGKILL, and at
    // once if that already happened between fork and here.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);  // the launcher blocks signals it waits for
    ::execve(argv[0], argv.data(), envp.data());
    const char msg[] = "truav-launch: exec failed\n";
    ssize_t ignored = ::write(STDERR_FILENO, msg, sizeof(msg) - 1);
    (void)ignored;
    ::_exit(127);
  }
  ::close(fd);
  child.pid = pid;
  return pid;
}

StatusOr<pid_t> Supervisor::Start(const ChildSpec& spec) {
  if (Find(spec.name) != nullptr) return Status::InvalidArgument("{}: already started", spec.name);
  children_.push_back(Child{spec, -1, false, {}});
  StatusOr<pid_t> pid = Spawn(children_.back());
  if (!pid.ok()) children_.pop_back();
  return pid;
}

ChildEvent Supervisor::Reaped(Child& child, int status) {
  ChildEvent e;
  e.name = child.spec.name;
  e.signaled = WIFSIGNALED(status);
  e.signal = e.signaled ? WTERMSIG(status) : 0;
  e.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  child.pid = -1;
  return e;
}

std::vector<ChildEvent> Supervisor::Poll() {
  std::vector<ChildEvent> events;
  const auto now = std::chrono::steady_clock::now();
  for (Child& c : children_) {
    if (c.pid <= 0) continue;
    int status = 0;
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r != c.pid) continue;
    ChildEvent e = Reaped(c, status);
    if (c.spec.restart && !c.stopping) {
      std::erase_if(c.restarts, [&](auto t) { return now - t > window_; });
      if (static_cast<int>(c.restarts.size()) < max_restarts_) {
        c.restarts.push_back(now);
        StatusOr<pid_t> pid = Spawn(c);
        e.restarted = pid.ok();
        e.new_pid = pid.ok() ? pid.value() : -1;
      }
    }
    events.push_back(e);
  }
  return events;
}

bool Supervisor::Signal(const std::string& name, int sig) {
  Child* c = Find(name);
  if (c == nullptr) return false;
  if (c->pid > 0) ::kill(c->pid, sig);
  return true;
}

std::vector<ChildEvent> Supervisor::Stop(const std::vector<std::string>& names, int sig,
                                         std::chrono::milliseconds timeout) {
  std::vector<Child*> targets;
  for (Child& c : children_) {
    const bool named =
        names.empty() || std::find(names.begin(), names.end(), c.spec.name) != names.end();
    if (named && c.pid > 0) {
      c.stopping = true;
      ::kill(c.pid, sig);
      targets.push_back(&c);
    }
  }
  std::vector<ChildEvent> events;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    bool any = false;
    for (Child* c : targets) {
      if (c->pid <= 0) continue;
      int status = 0;
      if (::waitpid(c->pid, &status, WNOHANG) == c->pid) {
        events.push_back(Reaped(*c, status));
      } else {
        any = true;
      }
    }
    if (!any) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      for (Child* c : targets) {
        if (c->pid <= 0) continue;
        ::kill(c->pid, SIGKILL);
        int status = 0;
        ::waitpid(c->pid, &status, 0);
        events.push_back(Reaped(*c, status));
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return events;
}

bool Supervisor::running(const std::string& name) const {
  const Child* c = Find(name);
  return c != nullptr && c->pid > 0;
}

pid_t Supervisor::pid(const std::string& name) const {
  const Child* c = Find(name);
  return c != nullptr ? c->pid : -1;
}

int Supervisor::restarts(const std::string& name) const {
  const Child* c = Find(name);
  return c != nullptr ? static_cast<int>(c->restarts.size()) : 0;
}

size_t Supervisor::num_running() const {
  size_t n = 0;
  for (const Child& c : children_) n += c.pid > 0;
  return n;
}

}  // namespace truav::proc
