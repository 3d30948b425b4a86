// tests/e2e/process.hpp — runs a program and captures its exit code, stdout and stderr.
//
//   auto r = run_process({"build/bin/plexus", "validate", "p.yaml"});
//   EXPECT_EQ(r.exit_code, 1);
//   EXPECT_NE(r.err.find("p.yaml:3:7: error:"), std::string::npos);
//
// Background processes (for the Ctrl-C test) are started with start_process and signalled;
// ChildProcess bounds the wait and kills a child a failed check left running.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace plexus::test {

struct ProcessResult {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  std::string out;
  std::string err;
};

struct Process {
  pid_t pid = -1;
  std::string out_file, err_file;
};

// `env` entries are set ("NAME=value") or removed ("NAME") in the child.
Process start_process(const std::vector<std::string>& argv,
                      const std::vector<std::string>& env = {});
ProcessResult wait_process(const Process& p);
ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::vector<std::string>& env = {});

// The bytes of a file ("" when it cannot be read).
std::string file_contents(const std::string& path);

// Waits at most `limit`; a child still running then is killed (SIGKILL) and `killed` set.
ProcessResult wait_process_for(const Process& p, std::chrono::milliseconds limit,
                               bool& killed);

// A started child that is killed and reaped if it is still running when this goes out of scope,
// so a check that returns early leaves nothing running (tests with several children).
class ChildProcess {
 public:
  explicit ChildProcess(Process p) : process_(std::move(p)) {}
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // wait_process_for, once.
  ProcessResult wait_for(std::chrono::milliseconds limit, bool& killed);

 private:
  Process process_;
  bool reaped_ = false;
};

}  // namespace plexus::test
