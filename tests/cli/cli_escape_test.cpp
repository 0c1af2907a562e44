// Strings from files reach the terminal escaped (cine/escape.h): `cinesplat-cli info` on a PLY whose
// property and element names carry terminal escape sequences prints them as \xNN, in its listing,
// its notices and its error messages, and never the control bytes themselves. Skips if the CLI is
// not built.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "test_support.h"

namespace {
namespace fs = std::filesystem;

using cine::test::cli_binary;

// Runs the CLI through the shell (arguments single-quoted; the scratch paths hold no quotes) and
// returns its exit status, stdout and stderr together in `output`.
int run_cli(const std::vector<std::string>& args, std::string& output) {
  std::string command;  // appended piece by piece: GCC 12's -Wrestrict misfires on "'" + string
  command.append("'").append(cli_binary().string()).append("'");
  for (const auto& a : args) command.append(" '").append(a).append("'");
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  output.clear();
  char buf[4096];
  for (size_t n; pipe && (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
  const int status = pipe ? pclose(pipe) : -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void expect_no_control_bytes(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = text[i];
    EXPECT_FALSE((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) << "control byte " << int(c) << " at " << i << ":\n" << text;
  }
}

// An OSC sequence that would retitle the terminal, and a CSI one that would clear it.
const std::string kRetitle = "\x1b]0;owned\x07", kClear = "\x1b[2J";

TEST(CliEscape, InfoShowsPropertyAndElementNamesFromTheFileEscaped) {
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path dir = cine::test::scratch_dir("cli_escape_info");
  std::ofstream(dir / "evil.ply", std::ios::binary)
      << "ply\nformat ascii 1.0\ncomment " << kClear << "\nelement tag" << kClear << " 1\nproperty float v\n"
      << "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float f_dc_0\n"
      << "property float f_dc_1\nproperty float f_dc_2\nproperty float opacity\nproperty float scale_0\n"
      << "property float scale_1\nproperty float scale_2\nproperty float rot_0\nproperty float rot_1\n"
      << "property float rot_2\nproperty float rot_3\nproperty float label" << kRetitle << "\nend_header\n"
      << "7\n0 0 0 0.5 0.5 0.5 1 -3 -3 -3 1 0 0 0 9\n";
  std::string out;
  ASSERT_EQ(run_cli({"info", (dir / "evil.ply").string()}, out), 0) << out;
  EXPECT_NE(out.find("label\\x1b]0;owned\\x07"), std::string::npos) << out;  // the ignored property
  EXPECT_NE(out.find("tag\\x1b[2J"), std::string::npos) << out;             // the skipped element
  expect_no_control_bytes(out);
  // --json: JSON's own escapes (\u001b), no raw bytes either.
  ASSERT_EQ(run_cli({"info", "--json", (dir / "evil.ply").string()}, out), 0) << out;
  EXPECT_NE(out.find("label\\u001b]0;owned\\u0007"), std::string::npos) << out;
  expect_no_control_bytes(out);
}

TEST(CliEscape, ErrorMessagesQuotingTheFileAreEscaped) {
  if (!fs::exists(cli_binary())) GTEST_SKIP() << cli_binary() << " is not built";
  const fs::path dir = cine::test::scratch_dir("cli_escape_error");
  std::ofstream(dir / "bad.ply", std::ios::binary) << "ply\nformat " << kRetitle << " 1.0\nend_header\n";
  std::string out;
  EXPECT_NE(run_cli({"info", (dir / "bad.ply").string()}, out), 0) << out;
  EXPECT_NE(out.find("\\x1b]0;owned\\x07"), std::string::npos) << out;
  expect_no_control_bytes(out);
}

}  // namespace
