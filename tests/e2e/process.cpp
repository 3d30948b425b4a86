// Running child processes for the end-to-end tests (fork + exec, output to temp files).
#include "process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>

namespace plexus::test {

std::string file_contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

namespace {
std::string temp_name(const char* tag) {
  std::string pattern = "/tmp/plexus_e2e_" + std::string(tag) + "_XXXXXX";
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) throw std::runtime_error("mkstemp failed");
  ::close(fd);
  return pattern;
}
}  // namespace

Process start_process(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  Process p;
  p.out_file = temp_name("out");
  p.err_file = temp_name("err");
  p.pid = ::fork();
  if (p.pid < 0) throw std::runtime_error("fork failed");
  if (p.pid == 0) {
    const int out = ::open(p.out_file.c_str(), O_WRONLY | O_TRUNC);
    const int err = ::open(p.err_file.c_str(), O_WRONLY | O_TRUNC);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::dup2(in, 0);
    for (const auto& e : env) {
      const auto eq = e.find('=');
      if (eq == std::string::npos) ::unsetenv(e.c_str());
      else ::setenv(e.substr(0, eq).c_str(), e.substr(eq + 1).c_str(), 1);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::_Exit(127);
  }
  return p;
}

namespace {
ProcessResult collect(const Process& p, int status) {
  ProcessResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = file_contents(p.out_file);
  r.err = file_contents(p.err_file);
  ::unlink(p.out_file.c_str());
  ::unlink(p.err_file.c_str());
  return r;
}
}  // namespace

ProcessResult wait_process(const Process& p) {
  int status = 0;
  ::waitpid(p.pid, &status, 0);
  return collect(p, status);
}

ProcessResult wait_process_for(const Process& p, std::chrono::milliseconds limit,
                               bool& killed) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  killed = false;
  while (::waitpid(p.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(p.pid, SIGKILL);
      ::waitpid(p.pid, &status, 0);
      killed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return collect(p, status);
}

ChildProcess::~ChildProcess() {
  if (reaped_ || process_.pid <= 0) return;
  ::kill(process_.pid, SIGKILL);
  wait_process(process_);
}

ProcessResult ChildProcess::wait_for(std::chrono::milliseconds limit, bool& killed) {
  reaped_ = true;
  return wait_process_for(process_, limit, killed);
}

ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::vector<std::string>& env) {
  return wait_process(start_process(argv, env));
}

}  // namespace plexus::test
