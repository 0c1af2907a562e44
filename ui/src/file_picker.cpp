#include "cine/ui/file_picker.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <system_error>

namespace cine::ui {

namespace fs = std::filesystem;

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

std::vector<FolderEntry> list_folder(const fs::path& folder, const std::vector<std::string>& suffixes) {
  std::vector<FolderEntry> folders, files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code e2;
    if (it->is_directory(e2)) {
      folders.push_back({name, true});
    } else if (suffixes.empty() ||
               std::any_of(suffixes.begin(), suffixes.end(), [&](const std::string& s) { return ends_with(name, s); })) {
      files.push_back({name, false});
    }
  }
  auto by_name = [](const FolderEntry& a, const FolderEntry& b) { return a.name < b.name; };
  std::sort(folders.begin(), folders.end(), by_name);
  std::sort(files.begin(), files.end(), by_name);
  std::vector<FolderEntry> out;
  if (folder.has_parent_path() && folder.parent_path() != folder) out.push_back({"..", true});
  out.insert(out.end(), folders.begin(), folders.end());
  out.insert(out.end(), files.begin(), files.end());
  return out;
}

void FilePicker::show(std::string t, const fs::path& start, std::vector<std::string> sfx, bool exist) {
  open = true;
  title = std::move(t);
  suffixes = std::move(sfx);
  must_exist = exist;
  std::error_code ec;
  const fs::path abs = fs::absolute(start.empty() ? fs::current_path(ec) : start, ec).lexically_normal();
  if (fs::is_directory(abs, ec)) {
    folder = abs;
    name.clear();
  } else {
    folder = abs.parent_path();
    name = abs.filename().string();
  }
  listed.clear();
}

std::optional<fs::path> file_picker(FilePicker& p) {
  if (!p.open) return std::nullopt;
  if (p.listed != p.folder) {
    p.entries = list_folder(p.folder, p.suffixes);
    p.listed = p.folder;
  }
  std::optional<fs::path> chosen;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Size.x * 0.5f, vp->Size.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
  const std::string window = p.title + "###file_picker";
  if (ImGui::Begin(window.c_str(), &p.open, ImGuiWindowFlags_NoCollapse)) {
    ImGui::TextWrapped("%s", p.folder.string().c_str());
    ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 2.2f), true);
    for (const FolderEntry& e : p.entries) {
      const std::string label = (e.folder ? "[" + e.name + "]" : e.name);
      if (ImGui::Selectable(label.c_str(), !e.folder && e.name == p.name, ImGuiSelectableFlags_AllowDoubleClick)) {
        if (e.folder) {
          p.folder = e.name == ".." ? p.folder.parent_path() : p.folder / e.name;
        } else {
          p.name = e.name;
          if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) chosen = p.folder / p.name;
        }
      }
    }
    ImGui::EndChild();
    char buf[1024];
    std::snprintf(buf, sizeof buf, "%s", p.name.c_str());
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText("##name", buf, sizeof buf)) p.name = buf;
    std::error_code ec;
    const fs::path target = fs::path(p.name).is_absolute() ? fs::path(p.name) : p.folder / p.name;
    const bool usable = !p.name.empty() && (!p.must_exist || fs::is_regular_file(target, ec));
    ImGui::BeginDisabled(!usable);
    if (ImGui::Button("OK", ImVec2(100, 0))) chosen = target;
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) p.open = false;
  }
  ImGui::End();
  if (chosen) p.open = false;
  return chosen;
}

}  // namespace cine::ui
