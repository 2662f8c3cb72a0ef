#include "app/views/arc/grid_tools.h"

#include "app/ui/keys.h"
#include "widgets/arc_palette.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {

void GridToolbar(const std::string& prefix, PaintTool& tool, GridEditor& editor) {
    const float side = ImGui::GetFrameHeight();
    ImGui::PushID(prefix.c_str());
    for (int c = 0; c < 10; ++c) {
        ImGui::PushID(c);
        const ImVec2 p = ImGui::GetCursorScreenPos();
        if (ImGui::InvisibleButton("##colour", ImVec2(side, side))) tool.colour = static_cast<std::uint8_t>(c);
        widgets::RecordItem(prefix + "/colour/" + std::to_string(c));
        if (ImGui::IsItemHovered()) widgets::Tooltip("%d: %s", c, widgets::ArcColourName(c));
        ImDrawList* draw = ImGui::GetWindowDrawList();
        draw->AddRectFilled(p, ImVec2(p.x + side, p.y + side), widgets::ArcColour(c));
        if (tool.colour == c) {
            draw->AddRect(ImVec2(p.x - 2, p.y - 2), ImVec2(p.x + side + 2, p.y + side + 2), IM_COL32_WHITE, 0, 0, 2.0f);
        } else {
            draw->AddRect(p, ImVec2(p.x + side, p.y + side), ImGui::GetColorU32(ImGuiCol_Border));
        }
        ImGui::PopID();
        ImGui::SameLine(0, 4);
    }
    ImGui::SameLine(0, 12);
    ImGui::Checkbox("Fill (F)", &tool.fill);
    widgets::RecordItem(prefix + "/fill");
    ImGui::SameLine();
    int rows = editor.Current().rows, cols = editor.Current().cols;
    ImGui::SetNextItemWidth(ImGui::CalcTextSize("000").x + side * 2);
    if (ImGui::InputInt("##rows", &rows)) editor.Resize(rows, cols);
    widgets::RecordItem(prefix + "/rows");
    ImGui::SameLine(0, 2);
    ImGui::TextUnformatted("x");
    ImGui::SameLine(0, 2);
    ImGui::SetNextItemWidth(ImGui::CalcTextSize("000").x + side * 2);
    if (ImGui::InputInt("##cols", &cols)) editor.Resize(rows, cols);
    widgets::RecordItem(prefix + "/cols");
    if (ImGui::Button("Clear")) editor.Set(Grid(editor.Current().rows, editor.Current().cols));
    widgets::RecordItem(prefix + "/clear");
    ImGui::SameLine();
    ImGui::BeginDisabled(!editor.CanUndo());
    if (ImGui::Button("Undo")) editor.Undo();
    widgets::RecordItem(prefix + "/undo");
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!editor.CanRedo());
    if (ImGui::Button("Redo")) editor.Redo();
    widgets::RecordItem(prefix + "/redo");
    ImGui::EndDisabled();
    ImGui::PopID();
}

void PaintableGrid(const std::string& prefix, const char* caption, PaintTool& tool, GridEditor& editor, ImVec2 box,
                   const widgets::GridViewOptions& options) {
    widgets::GridCaption(caption, editor.Current());
    const widgets::GridHover hover = widgets::DrawGrid((prefix + "/grid").c_str(), editor.Current(), box, options);
    widgets::RecordItem(prefix + "/grid");
    if (hover.hovered && hover.row >= 0 && hover.col >= 0) {
        if (tool.fill) {
            if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) editor.Fill(hover.row, hover.col, tool.colour);
        } else if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
            if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) editor.BeginStroke();
            editor.Paint(hover.row, hover.col, tool.colour);
        }
    }
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) editor.EndStroke();
}

void GridToolKeys(PaintTool& tool, GridEditor& editor, bool typing) {
    if (typing) return;
    const bool ctrl = ImGui::GetIO().KeyCtrl;
    auto pressed = [](int key) { return ImGui::IsKeyPressed(key, true); };
    for (int digit = 0; digit < 10; ++digit)
        if (pressed('0' + digit) && !ctrl) tool.colour = static_cast<std::uint8_t>(digit);
    if (pressed('F') && !ctrl) tool.fill = !tool.fill;
    if (ctrl && pressed('Z')) ImGui::GetIO().KeyShift ? editor.Redo() : editor.Undo();
}

}  // namespace gpm
