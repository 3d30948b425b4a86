// tests/e2e/process.hpp — runs a program and captures its exit code, stdout and stderr.
//
//   auto r = run_process({"build/bin/plexus", "validate", "p.yaml"});
//   EXPECT_EQ(r.exit_code, 1);
//   EXPECT_NE(r.err.find("p.yaml:3:7: error:"), std::string::npos);
//
// Background processes (for the Ctrl-C test) are started with start_process and signalled.
#pragma once

#include <sys/types.h>

#include <map>
#include <string>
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

}  // namespace plexus::test
