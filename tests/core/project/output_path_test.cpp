// A project file from a stranger cannot make cinesplat write outside the project's folder.
#include <gtest/gtest.h>

#include <fstream>

#include "cine/project/output_path.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

TEST(ProjectOutputPath, InsideTheFolderIsAllowed) {
  const fs::path dir = cine::test::scratch_dir("output_path_ok");
  fs::create_directories(dir / "renders");
  const fs::path project = dir / "p.cine.json";
  for (const std::string rel : {"loop.mp4", "renders/loop.mp4", "renders/../loop.mp4", "./frames", "new/folder/x.png"}) {
    auto out = cine::project_output_path(project, rel);
    ASSERT_TRUE(out) << rel << ": " << out.message();
    EXPECT_EQ(*out, dir / rel);
  }
}

TEST(ProjectOutputPath, AbsoluteDotDotAndSymlinksOutAreRefused) {
  const fs::path dir = cine::test::scratch_dir("output_path_refused");
  const fs::path outside = cine::test::scratch_dir("output_path_elsewhere");
  fs::create_directories(dir / "project");
  fs::create_directory_symlink(outside, dir / "project" / "link");
  std::ofstream(outside / "target.mp4") << "x";
  fs::create_symlink(outside / "target.mp4", dir / "project" / "file_link.mp4");
  const fs::path project = dir / "project" / "p.cine.json";
  for (const std::string rel : {"/tmp/loop.mp4", "../loop.mp4", "renders/../../loop.mp4", "link/loop.mp4",
                                "file_link.mp4", "..", "."}) {
    auto out = cine::project_output_path(project, rel);
    ASSERT_FALSE(out) << rel << " was allowed: " << out->string();
    EXPECT_NE(out.message().find(project.string() + ": /export/path: "), std::string::npos) << out.message();
    EXPECT_NE(out.message().find("only write inside its own folder"), std::string::npos) << out.message();
  }
  auto escaped = cine::project_output_path(project, "/tmp/\x1b[2Jx.mp4");
  ASSERT_FALSE(escaped);
  EXPECT_NE(escaped.message().find("\\x1b[2J"), std::string::npos) << escaped.message();
  EXPECT_EQ(escaped.message().find('\x1b'), std::string::npos);
}

}  // namespace
