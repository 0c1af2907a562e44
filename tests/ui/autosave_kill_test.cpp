// The editor's autosave survives a kill (tests/support/kill_during_writes.h): a process autosaving
// over and over, SIGKILLed at 20+ random moments, leaves the old side file or the complete new one,
// never a truncated one that recovery would refuse; the next autosave removes the dead one's temporary.
#include <gtest/gtest.h>

#include "cine/ui/document.h"
#include "kill_during_writes.h"

namespace {
namespace fs = std::filesystem;

TEST(KillDuringWrite, AutosaveLeavesTheOldOrTheNewSideFile) {
  cine::ui::EditorState states[2];
  for (int v = 0; v < 2; ++v) {
    cine::ui::open_path(cine::test::source_path("assets/plant.cine.json")).apply(states[v]);
    ASSERT_TRUE(states[v].has_document()) << states[v].message.text;
    cine::ui::set_key("/physics/C_k", v ? 0.7 : 0.3).apply(states[v]);
  }
  // Each round's side file is <folder>/plant.cine.json.autosave: the document is moved there.
  cine::test::kill_during_writes("autosave", "plant.cine.json.autosave", [&](const fs::path& side, int v) {
    states[v].path = side.parent_path() / "plant.cine.json";
    return cine::ui::write_autosave(states[v]);
  });
}

}  // namespace
