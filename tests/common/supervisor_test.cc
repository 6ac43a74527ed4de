// Child-process supervision: logs, exit codes, restarts, stopping.
#include "common/proc/supervisor.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/common/process_util.h"
#include "tests/common/test_support.h"

namespace truav::proc {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class SupervisorTest : public ::testing::Test {
 protected:
  std::string Log(const std::string& name) { return (dir_ / (name + ".log")).string(); }
  static std::string Read(const std::string& path) { return ::truav::testing::ReadText(path); }
  // Polls until `n` events arrived or 60 s (scaled) passed.
  static std::vector<ChildEvent> WaitEvents(Supervisor& s, size_t n) {
    std::vector<ChildEvent> all;
    ::truav::testing::WaitFor(
        [&] {
          auto e = s.Poll();
          all.insert(all.end(), e.begin(), e.end());
          return all.size() >= n;
        },
        60s, 10ms);
    return all;
  }
  // Waits until the log at `path` contains `text` (a child saying it is ready), at most 60 s
  // (scaled).
  static bool WaitForLog(const std::string& path, const std::string& text) {
    return ::truav::testing::WaitFor([&] { return Read(path).find(text) != std::string::npos; },
                                     60s, 10ms);
  }
  ::truav::testing::TempDir tmp_{"supervisor"};
  fs::path dir_ = tmp_.dir();
};

TEST_F(SupervisorTest, ChildOutputGoesToItsLogAndExitCodeIsReported) {
  Supervisor s;
  ASSERT_TRUE(
      s.Start({"a", {"/bin/sh", "-c", "echo hello; echo oops >&2; exit 3"}, Log("a")}).ok());
  const auto events = WaitEvents(s, 1);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].name, "a");
  EXPECT_EQ(events[0].exit_code, 3);
  EXPECT_FALSE(events[0].restarted);
  EXPECT_EQ(Read(Log("a")), "hello\noops\n");
  EXPECT_FALSE(s.running("a"));
}

TEST_F(SupervisorTest, ChildEnvironmentEntriesReplaceInheritedOnes) {
  ASSERT_EQ(setenv("TRUAV_SUP_A", "parent", 1), 0);
  ASSERT_EQ(setenv("TRUAV_SUP_B", "kept", 1), 0);
  Supervisor s;
  ASSERT_TRUE(s.Start({"a",
                       {"/bin/sh", "-c", "echo $TRUAV_SUP_A $TRUAV_SUP_B $TRUAV_SUP_C"},
                       Log("a"),
                       false,
                       {"TRUAV_SUP_A=child", "TRUAV_SUP_C=new"}})
                  .ok());
  ASSERT_EQ(WaitEvents(s, 1).size(), 1u);
  EXPECT_EQ(Read(Log("a")), "child kept new\n");
  unsetenv("TRUAV_SUP_A");
  unsetenv("TRUAV_SUP_B");
}

TEST_F(SupervisorTest, KilledChildMarkedRestartIsStartedAgain) {
  Supervisor s;
  auto pid = s.Start({"w", {"/bin/sleep", "30"}, Log("w"), /*restart=*/true});
  ASSERT_TRUE(pid.ok());
  ASSERT_EQ(::kill(pid.value(), SIGKILL), 0);
  const auto events = WaitEvents(s, 1);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(events[0].signaled);
  EXPECT_EQ(events[0].signal, SIGKILL);
  EXPECT_TRUE(events[0].restarted);
  EXPECT_NE(events[0].new_pid, pid.value());
  EXPECT_TRUE(s.running("w"));
  EXPECT_EQ(s.restarts("w"), 1);
}

TEST_F(SupervisorTest, RestartsStopAtTheLimit) {
  Supervisor s(/*max_restarts=*/2, std::chrono::seconds(60));
  ASSERT_TRUE(s.Start({"f", {"/bin/false"}, Log("f"), true}).ok());
  const auto events = WaitEvents(s, 3);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_TRUE(events[0].restarted);
  EXPECT_TRUE(events[1].restarted);
  EXPECT_FALSE(events[2].restarted);
  EXPECT_FALSE(s.running("f"));
}

TEST_F(SupervisorTest, StopSendsTheSignalAndDoesNotRestart) {
  Supervisor s;
  // Traps TERM and exits 7, as a learner writing its final checkpoint would exit cleanly.
  ASSERT_TRUE(
      s.Start({"l",
               {"/bin/sh", "-c", "trap 'exit 7' TERM; echo ready; while true; do sleep 0.05; done"},
               Log("l"),
               true})
          .ok());
  ASSERT_TRUE(WaitForLog(Log("l"), "ready"));  // the trap is installed
  const auto events = s.Stop({"l"}, SIGTERM, 5s);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].exit_code, 7);
  EXPECT_FALSE(s.running("l"));
  EXPECT_TRUE(s.Poll().empty());
}

TEST_F(SupervisorTest, StopEscalatesToSigkillAfterTheTimeout) {
  Supervisor s;
  ASSERT_TRUE(
      s.Start({"stubborn", {"/bin/sh", "-c", "trap '' TERM; echo ready; sleep 30"}, Log("s")})
          .ok());
  ASSERT_TRUE(WaitForLog(Log("s"), "ready"));
  const auto events = s.Stop({}, SIGTERM, 300ms);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(events[0].signaled);
  EXPECT_EQ(events[0].signal, SIGKILL);
}

TEST_F(SupervisorTest, UnopenableLogIsAnErrorBeforeForking) {
  Supervisor s;
  auto r = s.Start({"x", {"/bin/true"}, (dir_ / "no" / "such" / "dir.log").string()});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("cannot open log file"), std::string::npos) << r.message();
  EXPECT_EQ(s.num_running(), 0u);
}

TEST_F(SupervisorTest, ExecFailureExits127) {
  Supervisor s;
  ASSERT_TRUE(s.Start({"bad", {"/nonexistent/program"}, Log("bad")}).ok());
  const auto events = WaitEvents(s, 1);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].exit_code, 127);
  EXPECT_NE(Read(Log("bad")).find("exec failed"), std::string::npos);
}

// A child must not outlive its supervisor: when the supervising process is SIGKILLed (as a
// killed truav-launch would be), the kernel sends the child SIGTERM.
TEST_F(SupervisorTest, ChildDiesWithItsSupervisor) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string log = Log("orphan");
  const pid_t helper = ::fork();
  ASSERT_GE(helper, 0);
  if (helper == 0) {
    ::close(fds[0]);
    Supervisor s;
    auto pid = s.Start({"orphan", {"/bin/sleep", "60"}, log});
    const pid_t child = pid.ok() ? pid.value() : -1;
    if (::write(fds[1], &child, sizeof child) != sizeof child) ::_exit(2);
    ::pause();
    ::_exit(0);
  }
  ::close(fds[1]);
  pid_t child = -1;
  ASSERT_EQ(::read(fds[0], &child, sizeof child), static_cast<ssize_t>(sizeof child));
  ::close(fds[0]);
  ASSERT_GT(child, 0);
  EXPECT_TRUE(truav::testing::ProcessAlive(child));
  ASSERT_EQ(::kill(helper, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(helper, &status, 0), helper);
  const bool gone =
      ::truav::testing::WaitFor([&] { return !truav::testing::ProcessAlive(child); }, 60s, 10ms);
  EXPECT_TRUE(gone) << "child " << child << " outlived its supervisor";
  if (!gone) ::kill(child, SIGKILL);
}

}  // namespace
}  // namespace truav::proc
