#pragma once
// A child program started without a shell (posix_spawnp): an argument vector, never a command line,
// so file names with spaces or quotes need no escaping. Used to drive ffmpeg / ffprobe.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cine/result.h"

namespace cine::gpu {

// A running child whose stdin is a pipe we write to; its stdout is discarded and its stderr goes to
// a log file (so its last message can be reported on failure).
class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();  // kills a child that is still running

  // Starts args[0] (searched on PATH) with stdin from a pipe and stderr appended to stderr_log.
  Status start(const std::vector<std::string>& args, const std::filesystem::path& stderr_log);
  bool running() const { return pid_ > 0; }

  // Writes all bytes to the child's stdin. Fails (without raising SIGPIPE) if the child has exited.
  Status write_all(const void* data, size_t size);
  // Closes stdin (end of input) and waits; returns the exit status (0 = success) or -signal.
  int close_and_wait();
  // Stops the child now (SIGKILL) and reaps it.
  void kill_now();
  // Sends a signal (e.g. SIGINT, as Ctrl-C would) without waiting.
  void send_signal(int signal_number);

 private:
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
};

// Runs a program to completion and returns what it wrote on stdout; fails with its stderr when the
// exit status is not 0 or it cannot be started.
Result<std::string> run_and_capture(const std::vector<std::string>& args);

// Last non-empty lines of a text file (for error messages of a failed child).
std::string tail_of_file(const std::filesystem::path& path, int max_lines = 4);

}  // namespace cine::gpu
