/// @file process.hpp  Child processes for the ROS tests: started with fork/exec in their own
/// process group, output to a log file, ended with a signal and a bounded wait (then SIGKILL).
/// Every child carries the environment variable DRQN_ROS_TEST_TOKEN, whose value is unique to
/// the test process, so that grandchildren (roscore's rosmaster and rosout, roslaunch's nodes,
/// which roslaunch starts in their own sessions) can be found and ended by pid as well.
#pragma once

#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace drqn::rosnode::test {

/// A started child process. Not copyable; stop() (or the destructor) ends it.
class Child {
 public:
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { stop(SIGINT, 10.0); }

  /// Starts argv[0] (searched in PATH) with the current environment, stdout and stderr appended
  /// to `log_path`. Throws std::runtime_error if fork fails.
  void start(const std::vector<std::string>& argv, const std::string& log_path) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the test process
      if (getppid() != parent) _exit(127);
      const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
        close(fd);
      }
      const int devnull = open("/dev/null", O_RDONLY);
      if (devnull >= 0) {
        dup2(devnull, STDIN_FILENO);
        close(devnull);
      }
      execvp(args[0], args.data());
      _exit(127);
    }
    pid_ = pid;
    log_ = log_path;
  }

  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_status_ = status;
      pid_ = -1;
      return false;
    }
    return true;
  }

  /// Sends `sig`, waits up to `grace_s` for the exit, then SIGKILLs the process group.
  void stop(int sig = SIGINT, double grace_s = 10.0) {
    if (!running()) return;
    kill(pid_, sig);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (running() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (running()) {
      kill(-pid_, SIGKILL);
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      exit_status_ = status;
      pid_ = -1;
    }
  }

  pid_t pid() const { return pid_; }
  const std::string& logPath() const { return log_; }
  /// The log so far (for failure messages).
  std::string log() const {
    std::ifstream in(log_);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

 private:
  pid_t pid_ = -1;
  int exit_status_ = 0;
  std::string log_;
};

/// Pids of the processes (other than this one) whose environment holds NAME=VALUE.
inline std::vector<pid_t> processesWithEnv(const std::string& name, const std::string& value) {
  namespace fs = std::filesystem;
  const std::string needle = name + "=" + value;
  std::vector<pid_t> pids;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string pid_text = entry.path().filename().string();
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid == getpid()) continue;
    std::ifstream in(entry.path() / "environ", std::ios::binary);
    if (!in) continue;
    const std::string env((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t begin = 0;
    while (begin < env.size()) {
      std::size_t end = env.find('\0', begin);
      if (end == std::string::npos) end = env.size();
      if (env.compare(begin, end - begin, needle) == 0) {
        pids.push_back(pid);
        break;
      }
      begin = end + 1;
    }
  }
  return pids;
}

/// Ends the processes carrying NAME=VALUE: SIGTERM, up to `grace_s` seconds, then SIGKILL.
/// Returns how many were found.
inline std::size_t endProcessesWithEnv(const std::string& name, const std::string& value,
                                       double grace_s = 3.0) {
  std::vector<pid_t> pids = processesWithEnv(name, value);
  for (pid_t p : pids) kill(p, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (!processesWithEnv(name, value).empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (pid_t p : processesWithEnv(name, value)) kill(p, SIGKILL);
  return pids.size();
}

}  // namespace drqn::rosnode::test
