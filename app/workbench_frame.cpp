// The workbench window: menu bar, navigator | canvas over prompt pane | inspector,
// status bar, popups and keyboard shortcuts. One full-window ImGui window (ImGui 1.86
// has no docking) split by draggable bars whose positions live in AppState.layout.
#include <algorithm>
#include <filesystem>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/store/experiment_store.h"
#include "app/ui/keys.h"
#include "app/ui/text.h"
#include "app/version.h"
#include "app/panels/panels.h"
#include "app/ui/symbols.h"
#include "app/workbench.h"
#include "widgets/item_registry.h"
#include "widgets/splitter.h"
#include "widgets/tooltip.h"
#include "widgets/file_browser.h"

namespace gpm {
namespace {

constexpr float kBar = 5.0f;  // splitter thickness

bool Ctrl() { return ImGui::GetIO().KeyCtrl; }
bool Pressed(int key) { return ImGui::IsKeyPressed(key, true); }

}  // namespace

void Workbench::HandleShortcuts() {
    const ImGuiIO& io = ImGui::GetIO();
    if (Ctrl() && Pressed('S')) {
        if (!session_path.empty()) SaveSceneAs(session_path);
        else m_save_popup = true;
    }
    if (Ctrl() && Pressed('O')) m_open_popup = true;
    if (Ctrl() && Pressed('Q')) quit_requested = true;
    if (Ctrl() && Pressed('1')) m_state.layout.show_navigator = !m_state.layout.show_navigator;
    if (Ctrl() && Pressed('2')) m_state.layout.show_inspector = !m_state.layout.show_inspector;
    if (Pressed(keys::kF1)) m_help_popup = true;
    View* view = ActiveView();
    if (!view) return;
    // A dialog (or an open menu) has the keys: its own Esc closes it, its fields take
    // the letters, and the view under it waits.
    if (ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel)) return;
    if (Pressed(keys::kF5) || (Ctrl() && Pressed(keys::kEnter))) view->Predict(*this);
    // Esc stops whatever runs, in every view: the first Esc is obeyed.
    if (!io.WantTextInput && Pressed(keys::kEscape)) CancelAll();
    view->HandleShortcuts(*this, io.WantTextInput);
}

void Workbench::DrawMenuBar() {
    if (!ImGui::BeginMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
        if (ImGui::MenuItem("Open task folder...")) m_folder_popup = true;
        if (!m_state.data.recent.empty() && ImGui::BeginMenu("Recent task folders")) {
            for (const std::string& dir : m_state.data.recent)
                if (ImGui::MenuItem(dir.c_str()))
                    if (const std::string error = OpenTaskFolder(dir, m_state.data.split); !error.empty()) SetError(error);
            ImGui::EndMenu();
        }
        if (ImGui::MenuItem("Open scene...", "Ctrl+O")) m_open_popup = true;
        if (ImGui::MenuItem("Save session", "Ctrl+S", false, !session_path.empty())) SaveSceneAs(session_path);
        if (ImGui::MenuItem("Save scene as...")) m_save_popup = true;
        ImGui::Separator();
        if (ImGui::MenuItem("Export view as PNG...")) OpenPngExportDialog();
        const View* shown = ActiveView();
        if (ImGui::MenuItem("Export run results...", nullptr, false, shown && !shown->ShownRunId().empty()))
            m_results_popup = true;
        if (ImGui::MenuItem("Import batch results...")) m_batch_import.Open(shown ? shown->ShownRunId() : "");
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) quit_requested = true;
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        View* view = ActiveView();
        if (view) view->DrawEditMenu(*this);
        ImGui::MenuItem("(text fields: Ctrl+Z inside the field)", nullptr, false, false);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        ImGui::MenuItem("Navigator", "Ctrl+1", &m_state.layout.show_navigator);
        ImGui::MenuItem("Inspector", "Ctrl+2", &m_state.layout.show_inspector);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Run")) {
        View* view = ActiveView();
        if (ImGui::MenuItem("Predict", "F5", false, view != nullptr)) view->Predict(*this);
        if (view) view->DrawRunMenu(*this);
        if (ImGui::MenuItem("Cancel", "Esc", false, AnyBusy())) CancelAll();
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Help")) {
        if (ImGui::MenuItem("Keyboard shortcuts", "F1")) m_help_popup = true;
        if (ImGui::MenuItem("About GPM Workbench")) m_about_popup = true;
        ImGui::EndMenu();
    }
    ImGui::EndMenuBar();
}

// Export view as PNG: the window as drawn, or the state drawn anew at another size.
void Workbench::DrawPngSizeChoice() {
    const ImVec2 window = ImGui::GetIO().DisplaySize;
    ImGui::TextUnformatted("The view as a PNG file:");
    char drawn[96];
    std::snprintf(drawn, sizeof drawn, "as the window is drawn now (%.0f x %.0f)", window.x, window.y);
    if (ImGui::RadioButton(drawn, !m_png_at_size)) m_png_at_size = false;
    widgets::RecordItem("export/window_size");
    if (ImGui::RadioButton("drawn anew at", m_png_at_size)) m_png_at_size = true;
    widgets::RecordItem("export/other_size");
    if (ImGui::IsItemHovered())
        widgets::Tooltip("as gpm snapshot --size draws the same state: laid out for that size, nothing hovered or open");
    ImGui::SameLine();
    ImGui::BeginDisabled(!m_png_at_size);
    for (int* side : {&m_png_size.width, &m_png_size.height}) {
        ImGui::PushID(side);
        // Room for the digits left of centre, where a click edits them.
        ImGui::SetNextItemWidth(ImGui::CalcTextSize("00000000").x + ImGui::GetFrameHeight() * 2);
        if (ImGui::InputInt("##side", side, 16, 128)) *side = std::clamp(*side, kMinExportSide, kMaxExportSide);
        widgets::RecordItem(side == &m_png_size.width ? "export/width" : "export/height");
        ImGui::PopID();
        if (side == &m_png_size.width) {
            ImGui::SameLine();
            ImGui::TextUnformatted("x");
            ImGui::SameLine();
        }
    }
    ImGui::EndDisabled();
}

void Workbench::DrawPopups() {
    if (m_open_popup) { ImGui::OpenPopup("Open scene"); m_open_popup = false; }
    if (m_save_popup) { ImGui::OpenPopup("Save scene as"); m_save_popup = false; }
    if (m_help_popup) { ImGui::OpenPopup("Keyboard shortcuts"); m_help_popup = false; }
    if (m_about_popup) { ImGui::OpenPopup("About GPM Workbench"); m_about_popup = false; }
    if (ImGui::BeginPopupModal("About GPM Workbench", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::Text("GPM Workbench %s", ProgramVersion());
        ImGui::TextDisabled("Large language models as general pattern machines, studied through their prompts:");
        ImGui::TextDisabled("Mirchandani et al., \"Large Language Models as General Pattern Machines\", CoRL 2023.");
        ImGui::Separator();
        const auto row = [](const char* what, const std::string& where) {
            ImGui::TextUnformatted(what);
            ImGui::SameLine(140);
            ImGui::TextDisabled("%s", where.empty() ? "(none)" : where.c_str());
        };
        std::string store;
        try {
            store = m_store ? m_store->Path() : ResolveStorePath("");
        } catch (const std::exception& e) {
            store = e.what();
        }
        row("experiment store", store);
        row("session", session_path);
        row("tasks", m_catalog.data_label);
        if (ImGui::Button("Close") || ImGui::IsKeyPressed(keys::kEscape)) ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
    if (m_png_popup || m_results_popup) {
        ImGui::OpenPopup(m_png_popup ? "Export view as PNG" : "Export run results");
        if (m_path_input.empty() || m_path_input.ends_with(".json")) m_path_input = m_png_popup ? "view.png" : "results.jsonl";
        m_png_popup = m_results_popup = false;
    }
    if (m_folder_popup) {
        ImGui::OpenPopup("Open task folder");
        m_folder_popup = false;
        m_folder_split = m_state.data.split;
        if (m_browser.folder.empty() && !m_state.data.arc_dir.empty()) m_browser.folder = m_state.data.arc_dir;
    }
    if (ImGui::BeginPopupModal("Open task folder", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted("A folder of ARC task files (.json, at any depth), or one task file:");
        ImGui::BeginChild("##browser", ImVec2(560, 330), false);
        bool open = widgets::DrawFileBrowser("folder", m_browser, {.extensions = {".json"}, .height = 260.0f});
        ImGui::EndChild();
        ImGui::TextUnformatted("split");
        for (const char* split : {"all", "training", "evaluation"}) {
            ImGui::SameLine();
            if (ImGui::RadioButton(split, m_folder_split == split)) m_folder_split = split;
        }
        if (ImGui::IsItemHovered()) widgets::Tooltip("For the ARC corpus's folders: training/ and evaluation/ inside the folder");
        open = ImGui::Button("Open") || open;
        widgets::RecordItem("folder/open");
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(keys::kEscape)) ImGui::CloseCurrentPopup();
        if (open) {
            const std::string error = OpenTaskFolder(m_browser.path, m_folder_split);
            if (error.empty()) ImGui::CloseCurrentPopup();
            else SetError(error);  // the dialog stays, with the path to correct
        }
        ImGui::EndPopup();
    }
    for (const char* name : {"Export view as PNG", "Export run results"}) {
        if (!ImGui::BeginPopupModal(name, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) continue;
        const bool png = std::string(name) == "Export view as PNG";
        const View* view = ActiveView();
        if (png) DrawPngSizeChoice();
        else ImGui::Text("The results of run %s, one line each (.jsonl) or as a table (.csv):", view ? view->ShownRunId().c_str() : "");
        ImGui::SetNextItemWidth(480);
        if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
        const bool enter = ImGui::InputText("##export_path", &m_path_input, ImGuiInputTextFlags_EnterReturnsTrue);
        widgets::RecordItem("export/path");
        ImGui::SameLine();
        // Picking an existing file is allowed: the export refuses to overwrite an input.
        widgets::BrowseButton("export", m_path_input,
                              {.extensions = png ? std::vector<std::string>{".png"} : std::vector<std::string>{".jsonl", ".csv"}});
        const bool ok = ImGui::Button("Export") || enter;
        widgets::RecordItem("export/ok");
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(keys::kEscape)) ImGui::CloseCurrentPopup();
        if (ok) {
            const std::string refused =
                png ? RequestPngExport(m_path_input, m_png_at_size ? std::optional<render::Size>(m_png_size) : std::nullopt)
                    : ExportRunResults(m_path_input);
            if (refused.empty()) ImGui::CloseCurrentPopup();
            else SetError(refused);  // the dialog stays open with the name to correct
        }
        ImGui::EndPopup();
    }
    m_batch_import.Draw(*this);
    for (const char* name : {"Open scene", "Save scene as"}) {
        if (ImGui::BeginPopupModal(name, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
            ImGui::TextUnformatted(name[0] == 'O' ? "The scene file (JSON) to open:" : "Save the scene as (JSON):");
            if (ImGui::IsWindowAppearing() && !m_path_input.empty() && m_path_input.ends_with(".json"))
                m_scene_browser.path = m_path_input;
            ImGui::BeginChild("##scene_browser", ImVec2(560, 330), false);
            const bool picked = widgets::DrawFileBrowser("scene", m_scene_browser, {.extensions = {".json"}, .height = 260.0f});
            ImGui::EndChild();
            const bool ok = ImGui::Button(name[0] == 'O' ? "Open" : "Save") || picked;
            widgets::RecordItem("scene/ok");
            ImGui::SameLine();
            if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(keys::kEscape)) ImGui::CloseCurrentPopup();
            std::error_code ec;
            const std::string& path = m_scene_browser.path;
            if (ok && std::filesystem::is_directory(path, ec)) widgets::OpenFolder(m_scene_browser, path);  // Enter on a folder
            else if (ok && !path.empty()) {
                m_path_input = path;
                if (name[0] == 'O') OpenSceneFile(path);
                else SaveSceneAs(path);
                ImGui::CloseCurrentPopup();
            }
            ImGui::EndPopup();
        }
    }
    if (ImGui::BeginPopupModal("Keyboard shortcuts", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        // The shown view's keys, then the window's.
        std::vector<Shortcut> rows;
        if (const View* view = ActiveView()) rows = view->Shortcuts();
        rows.insert(rows.end(), {{"Esc", "cancel a running evaluation or sweep"},
                                 {"Ctrl+O / Ctrl+S", "open a scene / save the session"},
                                 {"Ctrl+Q", "quit (the session is saved)"},
                                 {"Ctrl+1 / Ctrl+2", "hide or show the navigator / the inspector"},
                                 {"F1", "this list"}});
        if (ImGui::BeginTable("##keys", 2, ImGuiTableFlags_SizingFixedFit)) {
            for (const auto& row : rows) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(row.keys.c_str());
                ImGui::TableNextColumn();
                ImGui::TextDisabled("%s", row.action.c_str());
            }
            ImGui::EndTable();
        }
        if (ImGui::Button("Close") || ImGui::IsKeyPressed(keys::kEscape)) ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
}

void Workbench::DrawStatusBar() {
    // The first job running in any view (a sweep goes on while another view is shown).
    for (const auto& view : m_views) {
        if (const auto progress = view->Progress()) {
            ImGui::ProgressBar(progress->fraction, ImVec2(220, ImGui::GetTextLineHeight()), progress->label.c_str());
            ImGui::SameLine();
            break;
        }
    }
    const View* view = ActiveView();
    const std::string own = view ? view->OwnModel() : "";
    const std::string right = (own.empty() ? m_state.model.name : own) + "  |  " + m_catalog.data_label;
    // The model and data on the right keep their place; the message is cut before them.
    const float right_x = std::max(ImGui::GetCursorPosX() + 120.0f, ImGui::GetWindowWidth() - ImGui::CalcTextSize(right.c_str()).x - 16.0f);
    const std::string status = m_status.empty() ? "F1: keyboard shortcuts" : m_status;
    const std::string shown = ui::FitText(status, right_x - ImGui::GetCursorPosX() - 20.0f);
    ImGui::TextDisabled("%s", shown.c_str());
    if (shown != status && ImGui::IsItemHovered()) widgets::Tooltip("%s", status.c_str());
    ImGui::SameLine(right_x);
    ImGui::TextDisabled("%s", ui::FitText(right, ImGui::GetWindowWidth() - right_x - 8.0f).c_str());
}

void Workbench::Frame() {
    for (auto& view : m_views) view->Tick(*this);
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(io.DisplaySize);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0.0f);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_MenuBar |
                                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoBackground;
    // No background: the backend's clear colour is the window's, and on llvmpipe a
    // full-window fill costs a few milliseconds per frame.
    ImGui::Begin("GPM Workbench", nullptr, flags);
    ImGui::PopStyleVar(2);
    HandleShortcuts();
    DrawMenuBar();

    if (!m_error.empty()) {
        ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.45f, 0.12f, 0.10f, 1.0f));
        const float h = ImGui::GetFrameHeightWithSpacing() + 4;
        ImGui::BeginChild("##error", ImVec2(0, h), false, ImGuiWindowFlags_NoScrollbar);
        ImGui::SetCursorPos(ImVec2(8, 4));
        ImGui::AlignTextToFramePadding();
        ImGui::Text("%s %s", symbols::kWarning, m_error.c_str());
        ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 10, ImGui::GetWindowWidth() - 80));
        if (ImGui::Button("Dismiss")) ClearError();
        widgets::RecordItem("error/dismiss");
        ImGui::EndChild();
        ImGui::PopStyleColor();
    }

    // Sizes: both side panels visible, and the centre, where the pattern is, keeps at
    // least 45% of the width (and 200 px): side panels shrink in proportion first.
    LayoutState& L = m_state.layout;
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float status_h = ImGui::GetFrameHeightWithSpacing();
    const float body_h = std::max(100.0f, avail.y - status_h);
    const float sides_max = std::max(160.0f, std::min(avail.x - 2 * kBar - 200.0f, avail.x * 0.55f));
    // A hidden side panel (View menu, Ctrl+1 / Ctrl+2) keeps its width for when it comes back.
    const float nav_w = L.show_navigator ? L.navigator_width : 0.0f;
    const float inspector_w = L.show_inspector ? L.inspector_width : 0.0f;
    if (nav_w + inspector_w > sides_max) {
        const float scale = sides_max / (nav_w + inspector_w);
        L.navigator_width *= L.show_navigator ? scale : 1.0f;
        L.inspector_width *= L.show_inspector ? scale : 1.0f;
    }
    float centre_w = avail.x - (L.show_navigator ? L.navigator_width + kBar : 0.0f) -
                     (L.show_inspector ? L.inspector_width + kBar : 0.0f);
    L.prompt_height = std::clamp(L.prompt_height, 60.0f, std::max(60.0f, body_h - kBar - 120.0f));
    float canvas_h = body_h - L.prompt_height - kBar;

    View* view = ActiveView();
    if (L.show_navigator) {
        ImGui::BeginChild("##navigator", ImVec2(L.navigator_width, body_h), true);
        DrawViewList(*this);
        if (view) view->DrawNavigator(*this);
        ImGui::EndChild();
        ImGui::SameLine(0, 0);
        widgets::Splitter("##split_nav", true, ImVec2(kBar, body_h), &L.navigator_width, &centre_w, 120.0f, 200.0f);
        ImGui::SameLine(0, 0);
    }

    ImGui::BeginChild("##centre", ImVec2(centre_w, body_h), false);
    // Canvas, bar and prompt pane fill the centre exactly: the spacing between them
    // comes off the canvas, else the centre overflows and takes a scrollbar's width.
    const float gaps = 2 * ImGui::GetStyle().ItemSpacing.y;
    ImGui::BeginChild("##canvas", ImVec2(centre_w, std::max(40.0f, canvas_h - gaps)), true);
    if (view) view->DrawCanvas(*this);
    ImGui::EndChild();
    widgets::Splitter("##split_prompt", false, ImVec2(centre_w, kBar), &canvas_h, &L.prompt_height, 120.0f, 60.0f);
    ImGui::BeginChild("##prompt_pane", ImVec2(centre_w, L.prompt_height), true);
    if (ImGui::BeginTabBar("##pane_tabs")) {
        if (ImGui::BeginTabItem("Prompt")) {
            if (view) view->DrawPromptPane(*this);
            ImGui::EndTabItem();
        }
        const std::string requests = "Requests (" + std::to_string(m_log->Size()) + ")###requests";
        if (ImGui::BeginTabItem(requests.c_str())) {
            DrawRequestLog(*this);
            ImGui::EndTabItem();
        }
        widgets::RecordItem("pane/requests");
        ImGui::EndTabBar();
    }
    ImGui::EndChild();
    ImGui::EndChild();

    if (L.show_inspector) {
        ImGui::SameLine(0, 0);
        widgets::Splitter("##split_inspector", true, ImVec2(kBar, body_h), &centre_w, &L.inspector_width, 200.0f, 160.0f);
        ImGui::SameLine(0, 0);
        ImGui::BeginChild("##inspector", ImVec2(L.inspector_width, body_h), true);
        if (view) view->DrawInspector(*this);
        ImGui::EndChild();
    }

    DrawStatusBar();
    DrawPopups();
    ImGui::End();
}

}  // namespace gpm
