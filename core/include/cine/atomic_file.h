#pragma once
// Writes that never leave a half-written file under the final name: data goes to a temporary
// file beside the target, is flushed, and is renamed over the target only when complete.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string_view>

#include "cine/result.h"

namespace cine {

// Calls write(stream) on a temporary file; if it returns ok and the stream is good, the file is
// renamed to path. Otherwise the temporary is removed and path is left as it was.
Status write_file_atomic(const std::filesystem::path& path,
                         const std::function<Status(std::ostream&)>& write);
Status write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// The temporary name used for path (same folder, so the final rename is atomic): path + ".tmp-<pid>".
// Temporaries left by a process that was killed mid-write are never read, and the first write
// into their folder by a later process removes them.
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

// Removes the temporaries in path's folder ("<name>.tmp-<pid>", a file or a folder of PNG frames,
// and the video encoder's "<name>.tmp-<pid>.log") whose process no longer exists. Once per folder
// per process; write_file_atomic calls it, and so does every writer that makes its own temporary.
void remove_stale_temporaries(const std::filesystem::path& path);

}  // namespace cine
