#pragma once
// A small file browser for the window's path fields (no file dialog is packaged for
// ImGui): the folder's sub-folders, then its files with the wanted extensions, a
// line to go up, and the path typed or picked. In the style of ImGui: the caller owns
// the state, the widget returns what the user did.
#include <string>
#include <vector>

namespace gpm::widgets {

struct FileBrowserState {
    std::string folder;  // the folder listed ("" = the current directory)
    std::string path;    // the path typed or picked
    // What the listing holds, read when the folder changes.
    struct Entry {
        std::string name;
        bool folder = false;
    };
    std::vector<Entry> entries;
    std::string listed;  // the folder the entries are of
    std::string error;   // why it cannot be listed
};

struct FileBrowserOptions {
    std::vector<std::string> extensions;  // files shown: ".json"; empty = folders only
    float height = 260.0f;
};

// Draws the path field and the listing. Returns true when the user chose: Enter (in
// the field, or after clicking an entry), or a double click on a file (a double click
// on a folder opens it). What Enter chose may be a folder: the caller opens it or,
// choosing folders, takes it.
bool DrawFileBrowser(const char* id, FileBrowserState& state, const FileBrowserOptions& options);

// Lists `folder` next (absolute, normalised), with it as the path.
void OpenFolder(FileBrowserState& state, const std::string& folder);

// A "Browse" button for a path field (drawn where the caller puts it) that opens the
// browser in a dialog, at the folder of `path` (or the current directory). True on
// the frame the user chose a file: `path` holds it. Cancel or Esc changes nothing.
// Recorded for tests as ID/browse; the dialog's items as ID/browser/...
bool BrowseButton(const char* id, std::string& path, const FileBrowserOptions& options);

}  // namespace gpm::widgets
