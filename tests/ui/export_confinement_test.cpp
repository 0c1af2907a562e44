// Exports the editor starts from the project's own export path stay inside the project's folder,
// as `cinesplat-cli animate` requires (cine/project/output_path.h); a path the user typed or
// picked in the Export dialog may go anywhere.
#include <gtest/gtest.h>

#include "cine/ui/export_dialog.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

TEST(ExportConfinement, TheProjectsPathStaysInItsFolderTheUsersMayNot) {
  const fs::path dir = cine::test::scratch_dir("export_confinement");
  cine::Cinemagraph loop;
  loop.project_path = dir / "p.cine.json";
  loop.loop.frames = 12;
  for (const char* rel : {"../escape.mp4", "/tmp/escape.mp4", "renders/../../escape.mp4"}) {
    loop.project.export_settings.path = rel;
    const cine::ui::ExportForm form = cine::ui::export_form(loop.project);
    EXPECT_TRUE(form.path_from_project);
    auto r = cine::ui::export_request(loop, loop.project, form);
    ASSERT_FALSE(r) << rel << " was allowed: " << r->path;
    EXPECT_NE(r.message().find("/export/path: "), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("only write inside its own folder (type the path in the Export dialog"), std::string::npos)
        << r.message();
    // The same path typed (or picked) by the user: their choice.
    cine::ui::ExportForm typed = form;
    typed.path_from_project = false;
    auto ok = cine::ui::export_request(loop, loop.project, typed);
    ASSERT_TRUE(ok) << ok.message();
    EXPECT_EQ(ok->path, fs::path(rel).is_absolute() ? fs::path(rel) : dir / rel);
  }
  // Inside the folder the project's own path is fine, with the format's extension.
  loop.project.export_settings.path = "renders/loop.mp4";
  cine::ui::ExportForm form = cine::ui::export_form(loop.project);
  form.format = cine::gpu::VideoFormat::gif;
  auto r = cine::ui::export_request(loop, loop.project, form);
  ASSERT_TRUE(r) << r.message();
  EXPECT_EQ(r->path, dir / "renders/loop.gif");
}

}  // namespace
