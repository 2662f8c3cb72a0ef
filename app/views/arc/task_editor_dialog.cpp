// The ARC view's "Edit task as a new task" dialog (Edit menu): the task's grids in a
// list, the chosen one painted with the tools of Answer yourself, pairs added and
// removed, and the task saved as a new ARC JSON file (app/views/arc/task_editor.h).
#include <algorithm>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/ui/colours.h"
#include "app/ui/text.h"
#include "app/view_host.h"
#include "app/views/arc/arc_panels.h"
#include "app/views/arc/arc_view.h"
#include "app/views/arc/grid_tools.h"
#include "widgets/file_browser.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {
namespace {

constexpr const char* kTitle = "Edit task as a new task";

// The task's grids, each a line; a click chooses one to paint.
void GridList(TaskEditor& editor) {
    const ArcTask& task = editor.Source();
    auto row = [&](TaskGridRef ref, bool present) {
        const std::string label = TaskEditor::Label(ref) + (present ? "" : " (none: click to add)");
        if (ImGui::Selectable(label.c_str(), editor.Chosen() == ref)) editor.Choose(ref);
        widgets::RecordItem("task_editor/grid/" + TaskEditor::Label(ref));
    };
    for (int p = 0; p < static_cast<int>(task.train.size()); ++p) {
        row({false, p, false}, true);
        row({false, p, true}, true);
    }
    ImGui::Separator();
    for (int p = 0; p < static_cast<int>(task.test.size()); ++p) {
        row({true, p, false}, true);
        row({true, p, true}, task.test[static_cast<size_t>(p)].output.has_value() || editor.Chosen() == TaskGridRef{true, p, true});
    }
}

}  // namespace

void DrawTaskEditorDialog(ArcView& arc, ViewHost& host) {
    TaskEditorState& s = arc.Panels().task_editor;
    if (s.open) {
        ImGui::OpenPopup(kTitle);
        s.open = false;
    }
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowSize(ImVec2(std::min(900.0f, display.x - 40.0f), std::min(620.0f, display.y - 40.0f)),
                             ImGuiCond_Appearing);
    if (!ImGui::BeginPopupModal(kTitle, nullptr, ImGuiWindowFlags_NoSavedSettings)) return;
    if (!s.editor) {
        ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
        return;
    }
    TaskEditor& editor = *s.editor;
    if (!ImGui::GetIO().WantTextInput) GridToolKeys(s.tool, editor.Editor(), false);
    ImGui::TextDisabled("from %s: the task's grids are copied; the file it came from is not changed",
                        editor.Source().id.c_str());
    const float bottom = ImGui::GetFrameHeightWithSpacing() * 3.0f + 8.0f;
    const float list_w = ImGui::GetFontSize() * 12.0f;
    ImGui::BeginChild("##grids", ImVec2(list_w, -bottom), true);
    GridList(editor);
    ImGui::EndChild();
    ImGui::SameLine();
    ImGui::BeginChild("##paint", ImVec2(0, -bottom), false);
    GridToolbar("task_editor", s.tool, editor.Editor());
    if (ImGui::Button("+ train pair")) editor.AddPair(false);
    widgets::RecordItem("task_editor/add_train");
    ImGui::SameLine();
    if (ImGui::Button("+ test input")) editor.AddPair(true);
    widgets::RecordItem("task_editor/add_test");
    ImGui::SameLine();
    if (ImGui::Button("Remove this pair")) s.error = editor.RemoveChosenPair();
    widgets::RecordItem("task_editor/remove");
    const TaskGridRef chosen = editor.Chosen();
    if (chosen.test && chosen.output) {
        ImGui::SameLine();
        if (ImGui::Button("No expected output")) editor.DropTestOutput(chosen.pair);
        widgets::RecordItem("task_editor/drop_output");
        if (ImGui::IsItemHovered()) widgets::Tooltip("Saved without an output: a prediction of it is then not scored");
    }
    const ImVec2 box = ImGui::GetContentRegionAvail();
    const Alphabet alphabet = arc.CurrentAlphabet();
    widgets::GridViewOptions options;
    options.alphabet = &alphabet;
    options.max_cell = 40.0f;
    PaintableGrid("task_editor", TaskEditor::Label(chosen).c_str(), s.tool, editor.Editor(),
                  ImVec2(box.x, box.y - ImGui::GetTextLineHeightWithSpacing()), options);
    ImGui::EndChild();

    if (!s.error.empty()) ui::WrappedText(ui::kRed, s.error);
    ImGui::TextUnformatted("save as");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-ImGui::GetFontSize() * 14.0f);
    ImGui::InputTextWithHint("##task_path", "path/to/my_task.json", &s.path);
    widgets::RecordItem("task_editor/path");
    ImGui::SameLine();
    widgets::BrowseButton("task_editor", s.path, {.extensions = {".json"}});
    ImGui::SameLine();
    if (ImGui::Button("Save")) {
        s.error = editor.SaveAs(s.path);
        if (s.error.empty()) {
            host.SetStatus("saved the task to " + s.path + " (File > Open task folder shows it with the others there)");
            ImGui::CloseCurrentPopup();
        }
    }
    widgets::RecordItem("task_editor/save");
    ImGui::SameLine();
    if (ImGui::Button("Close") || (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)) && !ImGui::GetIO().WantTextInput)) {
        ImGui::CloseCurrentPopup();
    }
    widgets::RecordItem("task_editor/close");
    ImGui::EndPopup();
}

}  // namespace gpm
