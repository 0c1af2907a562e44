#pragma once
// Shared by the libFuzzer targets: cinesplat's readers take paths (that is how the CLI and the
// editor call them), so each input is written to a file first, in a scratch folder of this process
// (on /dev/shm when there is one, so the write costs little).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cine::fuzz {

// The scratch folder of this process, created on first use; log notices are silenced then too.
const std::filesystem::path& scratch();

// Writes bytes to scratch()/name (replacing it) and returns the path.
std::filesystem::path write_file(const std::string& name, std::string_view bytes);

// Splits an input at every occurrence of the separator, into exactly `parts` pieces (missing pieces
// are empty, extra separators stay in the last piece). Targets that read several files at once
// (a COLMAP model) take them from one input this way.
inline constexpr std::string_view kSeparator = "\n~~CINEFUZZ~~\n";
std::vector<std::string_view> split(const uint8_t* data, size_t size, size_t parts);

}  // namespace cine::fuzz
