#include "widgets/file_browser.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <system_error>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "widgets/item_registry.h"

namespace gpm::widgets {
namespace {

namespace fs = std::filesystem;

bool Wanted(const fs::path& file, const std::vector<std::string>& extensions) {
    const std::string ext = file.extension().string();
    return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

void List(FileBrowserState& s, const FileBrowserOptions& options) {
    s.listed = s.folder;
    s.entries.clear();
    s.error.clear();
    std::error_code ec;
    const fs::path folder = s.folder.empty() ? fs::current_path(ec) : fs::path(s.folder);
    // Bounded: a folder of a million files lists its first 5,000 entries.
    constexpr size_t kMaxEntries = 5000;
    fs::directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
    if (ec) {
        s.error = folder.string() + ": " + ec.message();
        return;
    }
    for (; it != fs::directory_iterator() && s.entries.size() < kMaxEntries; it.increment(ec)) {
        if (ec) break;
        const std::string name = it->path().filename().string();
        if (name.empty() || name[0] == '.') continue;  // hidden files stay hidden
        const bool is_folder = it->is_directory(ec);
        if (is_folder || Wanted(it->path(), options.extensions)) s.entries.push_back({name, is_folder});
    }
    std::sort(s.entries.begin(), s.entries.end(), [](const auto& a, const auto& b) {
        return a.folder != b.folder ? a.folder : a.name < b.name;
    });
}

void Open(FileBrowserState& s, const fs::path& folder) {
    std::error_code ec;
    const fs::path absolute = fs::weakly_canonical(fs::absolute(folder, ec), ec);
    s.folder = absolute.string();
    s.path = s.folder;
}

}  // namespace

bool DrawFileBrowser(const char* id, FileBrowserState& s, const FileBrowserOptions& options) {
    ImGui::PushID(id);
    if (s.folder.empty()) Open(s, ".");
    if (s.listed != s.folder) List(s, options);
    bool chosen = false;
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText("##path", &s.path, ImGuiInputTextFlags_EnterReturnsTrue)) chosen = true;
    RecordItem(std::string(id) + "/path");
    ImGui::TextDisabled("%s", s.folder.c_str());
    ImGui::BeginChild("##entries", ImVec2(0, options.height), true);
    if (ImGui::Selectable(".. (up)", false, ImGuiSelectableFlags_AllowDoubleClick)) Open(s, fs::path(s.folder).parent_path());
    RecordItem(std::string(id) + "/up");
    if (!s.error.empty()) ImGui::TextColored(ImVec4(0.95f, 0.4f, 0.35f, 1), "%s", s.error.c_str());
    const std::string folder = s.folder;  // Open() below changes it
    for (const auto& e : s.entries) {
        const std::string full = (fs::path(folder) / e.name).string();
        const std::string label = e.folder ? e.name + "/" : e.name;
        if (ImGui::Selectable(label.c_str(), s.path == full, ImGuiSelectableFlags_AllowDoubleClick)) {
            s.path = full;
            if (ImGui::IsMouseDoubleClicked(0)) {
                if (e.folder) Open(s, full);
                else chosen = true;
            }
        }
        RecordItem(std::string(id) + "/entry/" + e.name);
    }
    if (s.entries.empty() && s.error.empty()) ImGui::TextDisabled("(nothing to show here)");
    ImGui::EndChild();
    // Enter after a click on an entry (the path field does not have the keyboard then):
    // the caller opens a folder, takes a file.
    if (!ImGui::GetIO().WantTextInput && ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) &&
        (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter)) ||
         ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_KeyPadEnter))))
        chosen = true;
    ImGui::PopID();
    return chosen;
}

void OpenFolder(FileBrowserState& state, const std::string& folder) { Open(state, folder); }

bool BrowseButton(const char* id, std::string& path, const FileBrowserOptions& options) {
    // One browser state per button (by its ImGui id), kept for the session so that a
    // second Browse opens where the first one left.
    static std::map<ImGuiID, FileBrowserState> states;
    ImGui::PushID(id);
    FileBrowserState& s = states[ImGui::GetID("state")];
    if (ImGui::Button("Browse")) {
        if (!path.empty()) {
            std::error_code ec;
            const fs::path given = fs::absolute(path, ec);
            Open(s, fs::is_directory(given, ec) ? given : given.parent_path());
            s.path = given.string();
        }
        ImGui::OpenPopup("Choose a file");
    }
    RecordItem(std::string(id) + "/browse");
    bool chosen = false;
    if (ImGui::BeginPopupModal("Choose a file", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::BeginChild("##browser", ImVec2(560, options.height + 70.0f), false);
        bool pick = DrawFileBrowser((std::string(id) + "/browser").c_str(), s, options);
        ImGui::EndChild();
        pick = ImGui::Button("Choose") || pick;
        RecordItem(std::string(id) + "/choose");
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) ImGui::CloseCurrentPopup();
        std::error_code ec;
        if (pick && !s.path.empty() && !fs::is_directory(s.path, ec)) {
            path = s.path;
            chosen = true;
            ImGui::CloseCurrentPopup();
        } else if (pick && fs::is_directory(s.path, ec)) {
            Open(s, s.path);  // Enter on a folder opens it
        }
        ImGui::EndPopup();
    }
    ImGui::PopID();
    return chosen;
}

}  // namespace gpm::widgets
