#include "cine/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <mutex>
#include <set>
#include <string>
#include <system_error>

namespace cine {
namespace {

constexpr std::string_view kTempMarker = ".tmp-";

constexpr std::string_view kLogSuffix = ".log";  // the video encoder's ffmpeg log beside its temporary

// The pid in "<name>.tmp-<pid>" or "<name>.tmp-<pid>.log", or 0 when the name is not one of ours.
pid_t temporary_owner(const std::string& name) {
  const size_t at = name.rfind(kTempMarker);
  if (at == std::string::npos || at == 0 || at + kTempMarker.size() == name.size()) return 0;
  size_t end = name.size();
  if (std::string_view(name).ends_with(kLogSuffix)) end -= kLogSuffix.size();
  if (end <= at + kTempMarker.size()) return 0;
  pid_t pid = 0;
  for (size_t i = at + kTempMarker.size(); i < end; ++i) {
    if (name[i] < '0' || name[i] > '9' || pid > 100000000) return 0;
    pid = pid * 10 + (name[i] - '0');
  }
  return pid;
}

}  // namespace

// A process killed mid-write (SIGKILL, a crash) leaves its temporary behind. Readers never open
// temporaries, so they are harmless, and the first write into a folder by a later process removes
// those whose process is gone. Once per folder per process: a folder of PNG frames is scanned once.
void remove_stale_temporaries(const std::filesystem::path& target) {
  static std::mutex mutex;
  static std::set<std::filesystem::path> scanned;
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
  {
    std::lock_guard lock(mutex);
    if (!scanned.insert(dir).second) return;
  }
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t pid = temporary_owner(it->path().filename().string());
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask): keep
    std::error_code ignored;
    std::filesystem::remove_all(it->path(), ignored);  // a PNG sequence's temporary is a folder
  }
}

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  return tmp;
}

Status write_file_atomic(const std::filesystem::path& path,
                         const std::function<Status(std::ostream&)>& write) {
  remove_stale_temporaries(path);
  const std::filesystem::path tmp = temporary_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return fail(path.string(), ": cannot open for writing (", tmp.string(), ")");
    Status s = write(out);
    out.flush();
    if (!s.ok() || !out.good()) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return s.ok() ? Status(fail(path.string(), ": write failed (disk full?)")) : s;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return fail(path.string(), ": cannot replace file: ", ec.message());
  }
  return ok_status();
}

Status write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  return write_file_atomic(path, [bytes](std::ostream& out) -> Status {
    out.write(bytes.data(), std::streamsize(bytes.size()));
    return ok_status();
  });
}

}  // namespace cine
