#include "cine/ui/viewport_overlay.h"

#include <algorithm>

#include "editor_session.h"

namespace cine::editor {

void viewport_overlay(EditorSession& s, float x, float y, const ui::DepthAt& depth_at, ImDrawList* draw) {
  const ui::ViewMode mode = s.state.view.mode;
  if (mode == ui::ViewMode::colour || !s.state.has_document()) return;
  if (!s.playing) {
    ui::draw_legend(draw, x, y, mode, {}, "waiting for the loop: the model colours the view");
    return;
  }
  const Cinemagraph& c = *s.playing->cinemagraph;
  if (mode == ui::ViewMode::glyphs) {
    // The selected field's arrows (a painted arrow selects its field), else every field's.
    const ui::Selection sel = s.state.doc.selection;
    const bool field = sel.kind == ui::Selection::Kind::field || sel.kind == ui::Selection::Kind::arrow;
    const EditorSession::GlyphKey key{s.loop_id, s.ui.frame, field ? sel.index : -1};
    constexpr int kCells = 7;
    if (!(key == s.glyph_key)) s.glyphs = ui::mode_glyphs(c, key.frame, key.only, kCells), s.glyph_key = key;
    const float cell = c.playback.bounds().size().maxCoeff() / kCells;
    ui::draw_glyphs(draw, s.view, depth_at, s.glyphs, 0.2f * cell);
  }
  // The scales are those of the picture on screen (its mode and loop).
  const bool ready = s.mode_picture.mode() == mode && s.last_render.mode == mode;
  ui::draw_legend(draw, x, y, mode, ready ? ui::mode_legend(mode, s.mode_picture.scales()) : std::vector<ui::LegendLine>{});
}

}  // namespace cine::editor
