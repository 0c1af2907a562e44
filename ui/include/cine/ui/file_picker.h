#pragma once
// A file picker inside the window (there is no file-dialog package): a folder listing with the
// folders first, then the files whose names end with one of the accepted suffixes, a path field,
// and OK / Cancel. The listing is plain data (list_folder), tested without a window.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cine::ui {

struct FolderEntry {
  std::string name;
  bool folder = false;
};
// Folders (sorted, ".." first unless at the root) then matching files (sorted); hidden names skipped.
// An empty `suffixes` accepts every file.
std::vector<FolderEntry> list_folder(const std::filesystem::path& folder, const std::vector<std::string>& suffixes);

struct FilePicker {
  bool open = false;
  std::string title;                   // "Open", "Save as", ...
  std::filesystem::path folder;        // listed folder
  std::string name;                    // the path field (a name in `folder`, or any path)
  std::vector<std::string> suffixes;   // accepted endings, ".ply", ".cine.json"
  bool must_exist = true;              // Open: yes; Save as: no
  std::vector<FolderEntry> entries;    // listing of `folder`, refreshed when it changes
  std::filesystem::path listed;
  // Opens the picker in `start` (a folder, or a file whose folder is listed and name prefilled).
  void show(std::string title, const std::filesystem::path& start, std::vector<std::string> suffixes, bool must_exist);
};

// Draws the picker when open; returns the chosen path once (OK or a double-clicked file).
std::optional<std::filesystem::path> file_picker(FilePicker& picker);

}  // namespace cine::ui
