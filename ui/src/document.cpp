#include "cine/ui/document.h"

#include <cstdlib>
#include <fstream>
#include <system_error>

#include "cine/atomic_file.h"
#include "cine/default_view.h"
#include "cine/io/splat_io.h"

namespace cine::ui {

namespace fs = std::filesystem;

bool is_project_path(const fs::path& path) { return path.extension() == ".json"; }

namespace {

fs::path absolute_or(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal();
}

// Installs a loaded document: fresh history, saved state, camera framed on the scene.
void install(EditorState& s, Project project, fs::path path, fs::path scene_path, SplatScene scene) {
  s.scene = std::make_shared<const SplatScene>(std::move(scene));
  s.doc = Snapshot{std::move(project), Selection{}, s.next_revision++};
  s.saved_revision = s.doc.revision;
  s.path = std::move(path);
  s.scene_path = std::move(scene_path);
  s.history = UndoStack<Snapshot>();
  s.undo_labels.clear();
  s.redo_labels.clear();
  s.open_gesture = 0;
  ++s.change_count;
  frame_scene(s, s.doc.project.camera.up.normalized());
  if (!s.recent_list.empty()) add_recent(s.recent_list, s.path.empty() ? s.scene_path : s.path);
}

fs::path cache_dir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return fs::path(x) / "cinesplat";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "cinesplat";
  return fs::temp_directory_path() / "cinesplat";
}

}  // namespace

void frame_scene(EditorState& s, const Eigen::Vector3f& up) {
  const Aabb box = s.scene && s.scene->size() ? robust_bounds(*s.scene) : Aabb{};
  s.view.home = OrbitCamera::framing(box, std::max(s.view.viewport_w, 1), std::max(s.view.viewport_h, 1),
                                     s.doc.project.camera.fov_y_deg, up);
  s.view.orbit = s.view.home;
}

Action open_path(fs::path path) {
  return {"Open " + path.string(), [path](EditorState& s) {
            if (is_project_path(path)) {
              auto project = read_project(path);
              if (!project) return void(s.message = {project.message(), true});
              const fs::path scene_path = absolute_or(project_relative(path, project->scene));
              auto scene = read_splat_file(scene_path);
              if (!scene) return void(s.message = {path.filename().string() + ": " + scene.message(), true});
              install(s, std::move(*project), absolute_or(path), scene_path, std::move(*scene));
            } else {
              auto scene = read_splat_file(path);
              if (!scene) return void(s.message = {scene.message(), true});
              Project p;
              p.scene = absolute_or(path).string();
              install(s, std::move(p), fs::path(), absolute_or(path), std::move(*scene));
            }
            s.message = {"Opened " + path.string(), false};
          }};
}

Action save_as(fs::path path) {
  return {"Save as " + path.string(), [path](EditorState& s) {
            if (!s.has_document()) return void(s.message = {"Nothing to save: open a scene or a project first", true});
            const fs::path target = absolute_or(path);
            // The scene path is written relative to the project's folder (lexically: a linked
            // scene stays the link the user chose).
            const fs::path rel = s.scene_path.lexically_relative(target.parent_path());
            Project p = s.doc.project;
            p.scene = rel.empty() ? s.scene_path.string() : rel.string();
            if (auto st = write_project(target, p); !st) return void(s.message = {st.message(), true});
            remove_autosave(s);
            s.doc.project.scene = p.scene;
            s.path = target;
            s.saved_revision = s.doc.revision;
            if (!s.recent_list.empty()) add_recent(s.recent_list, s.path);
            s.message = {"Saved " + target.string(), false};
          }};
}

Action save() {
  return {"Save", [](EditorState& s) {
            if (s.path.empty()) return void(s.message = {"Untitled: use File > Save as to choose a path", true});
            save_as(s.path).apply(s);
          }};
}

fs::path untitled_autosave_path() { return cache_dir() / "untitled.autosave.cine.json"; }

fs::path autosave_path(const EditorState& s) {
  return s.path.empty() ? untitled_autosave_path() : fs::path(s.path.string() + ".autosave");
}

Status write_autosave(const EditorState& s) {
  if (!s.has_document()) return ok_status();
  const fs::path target = autosave_path(s);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  Project p = s.doc.project;
  p.scene = s.scene_path.string();  // absolute: the side file may live elsewhere
  return write_project(target, p);
}

void remove_autosave(const EditorState& s) {
  std::error_code ec;
  fs::remove(autosave_path(s), ec);
}

std::optional<fs::path> recovery_file(const fs::path& project_path) {
  const fs::path side = project_path.empty() ? untitled_autosave_path() : fs::path(project_path.string() + ".autosave");
  std::error_code ec;
  if (!fs::exists(side, ec)) return std::nullopt;
  if (!project_path.empty() && fs::exists(project_path, ec) &&
      fs::last_write_time(side, ec) < fs::last_write_time(project_path, ec))
    return std::nullopt;  // older than the saved project: nothing to recover
  return side;
}

Action recover(fs::path autosave) {
  return {"Recover", [autosave](EditorState& s) {
            auto p = read_project(autosave);
            if (!p) return void(s.message = {p.message(), true});
            if (!s.has_document()) {  // an untitled session: open the scene it names
              open_path(autosave).apply(s);
              if (!s.has_document()) return;
              s.path.clear();
              s.saved_revision = 0;  // unsaved
              return;
            }
            Project recovered = std::move(*p);
            recovered.scene = s.doc.project.scene;
            edit("Recover autosave", [recovered](Project& out) { out = recovered; }).apply(s);
            s.message = {"Recovered unsaved changes from " + autosave.string(), false};
          }};
}

fs::path recent_files_path() {
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return fs::path(x) / "cinesplat" / "recent.txt";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".config" / "cinesplat" / "recent.txt";
  return {};
}

std::vector<std::string> read_recent(const fs::path& list_file) {
  std::vector<std::string> out;
  std::ifstream in(list_file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

void add_recent(const fs::path& list_file, const fs::path& opened, size_t keep) {
  if (list_file.empty() || opened.empty()) return;
  std::vector<std::string> list = read_recent(list_file);
  const std::string entry = absolute_or(opened).string();
  std::erase(list, entry);
  list.insert(list.begin(), entry);
  if (list.size() > keep) list.resize(keep);
  std::string text;
  for (const auto& l : list) text += l + "\n";
  std::error_code ec;
  fs::create_directories(list_file.parent_path(), ec);
  (void)write_file_atomic(list_file, text);  // a lost recent-files list is no reason to fail an open
}

}  // namespace cine::ui
