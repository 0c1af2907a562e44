#include "cine/gpu/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace cine::gpu {
namespace {

std::vector<char*> argv_of(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

std::string spawn_error(const std::string& program, int err) {
  if (err == ENOENT)
    return program + ": program not found on PATH (install it, e.g. the Debian package ffmpeg)";
  return program + ": cannot start: " + std::strerror(err);
}

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1;
}

}  // namespace

ChildProcess::~ChildProcess() {
  if (running()) kill_now();
}

Status ChildProcess::start(const std::vector<std::string>& args, const std::filesystem::path& stderr_log) {
  if (running() || args.empty()) return fail("internal: child process already running or no program");
  int fds[2];
  // O_CLOEXEC: the write end must not leak into the child, or it would never see end of input.
  if (::pipe2(fds, O_CLOEXEC) != 0) return fail("cannot create a pipe: ", std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, stderr_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // The child must not inherit a blocked SIGPIPE / ignored SIGINT from us.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  // Its own process group: Ctrl-C in a terminal reaches only us, and we decide how the child ends.
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> argv = argv_of(args);
  pid_t pid = -1;
  const int err = ::posix_spawnp(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fds[0]);
  if (err != 0) {
    ::close(fds[1]);
    return fail(spawn_error(args[0], err));
  }
  pid_ = pid;
  stdin_fd_ = fds[1];
  return ok_status();
}

Status ChildProcess::write_all(const void* data, size_t size) {
  if (!running() || stdin_fd_ < 0) return fail("internal: child process not running");
  // Block SIGPIPE in this thread while writing: a child that died gives EPIPE, not a dead parent.
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  const char* p = static_cast<const char*>(data);
  int err = 0;
  while (size > 0) {
    const ssize_t n = ::write(stdin_fd_, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    p += n;
    size -= size_t(n);
  }
  if (err == EPIPE) {
    // Consume the pending SIGPIPE so it is not delivered when the mask is restored.
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_set, nullptr, &zero) > 0) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (err == EPIPE) return fail("the encoder exited early");
  if (err != 0) return fail("cannot write to the encoder: ", std::strerror(err));
  return ok_status();
}

int ChildProcess::close_and_wait() {
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  stdin_fd_ = -1;
  if (!running()) return -1;
  const int status = wait_for(pid_);
  pid_ = -1;
  return status;
}

void ChildProcess::kill_now() {
  if (running()) ::kill(pid_, SIGKILL);
  close_and_wait();
}

void ChildProcess::send_signal(int signal_number) {
  if (running()) ::kill(pid_, signal_number);
}

Result<std::string> run_and_capture(const std::vector<std::string>& args) {
  if (args.empty()) return fail("internal: no program");
  char out_name[] = "/tmp/cine-capture-XXXXXX";
  const int out_fd = ::mkstemp(out_name);
  if (out_fd < 0) return fail("cannot create a temporary file: ", std::strerror(errno));
  char err_name[] = "/tmp/cine-capture-err-XXXXXX";
  const int err_fd = ::mkstemp(err_name);
  if (err_fd < 0) {
    ::close(out_fd);
    ::unlink(out_name);
    return fail("cannot create a temporary file: ", std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_fd, 1);
  posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
  std::vector<char*> argv = argv_of(args);
  pid_t pid = -1;
  const int err = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_fd);
  ::close(err_fd);
  std::string out, errors;
  int status = -1;
  if (err == 0) status = wait_for(pid);
  {
    std::ifstream f(out_name, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    out = s.str();
  }
  errors = tail_of_file(err_name);
  ::unlink(out_name);
  ::unlink(err_name);
  if (err != 0) return fail(spawn_error(args[0], err));
  if (status != 0) return fail(args[0], " failed (exit status ", status, "): ", errors);
  return out;
}

std::string tail_of_file(const std::filesystem::path& path, int max_lines) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(f, line);)
    if (!line.empty()) lines.push_back(line);
  std::string out;
  const size_t first = lines.size() > size_t(max_lines) ? lines.size() - size_t(max_lines) : 0;
  for (size_t i = first; i < lines.size(); ++i) out += (out.empty() ? "" : " | ") + lines[i];
  return out.empty() ? std::string("(no message)") : out;
}

}  // namespace cine::gpu
