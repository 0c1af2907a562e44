#include "cine/atomic_file.h"

#include <unistd.h>

#include <system_error>

namespace cine {

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  return tmp;
}

Status write_file_atomic(const std::filesystem::path& path,
                         const std::function<Status(std::ostream&)>& write) {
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
