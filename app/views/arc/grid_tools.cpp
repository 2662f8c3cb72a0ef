#include "app/views/arc/grid_tools.h"

#include <algorithm>
#include <tuple>

#include "app/ui/keys.h"
#include "widgets/arc_palette.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {
namespace {

// After an item: the next one of `width` goes on the same line when it fits there, so
// that a narrow canvas wraps the toolbar instead of cutting it off.
void SameLineIfFits(float width, float spacing = -1.0f) {
    const float gap = spacing >= 0 ? spacing : ImGui::GetStyle().ItemSpacing.x;
    const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    if (ImGui::GetItemRectMax().x + gap + width <= right) ImGui::SameLine(0, gap);
}

float RadioWidth(const char* label) {
    return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
}

// A colour picked: the brush's, and in Select mode the selected cells take it.
void PickColour(PaintTool& tool, GridEditor& editor, std::uint8_t colour) {
    tool.colour = colour;
    if (tool.mode == PaintMode::Select && tool.selection) editor.FillRect(*tool.selection, colour);
}

void SetMode(PaintTool& tool, PaintMode mode) {
    tool.mode = mode;
    if (mode != PaintMode::Select) {
        tool.selection.reset();
        tool.move_from.reset();
        tool.selecting = false;
    }
}

// Select mode on the grid just drawn: a drag outside the selection draws a new one,
// a drag from inside it moves its cells (one undo step, on release).
void SelectOnGrid(PaintTool& tool, GridEditor& editor, const widgets::GridHover& hover, float cell) {
    const ImVec2 origin = ImGui::GetItemRectMin();
    const Grid& grid = editor.Current();
    const ImVec2 mouse = ImGui::GetMousePos();
    const int row = std::clamp(static_cast<int>((mouse.y - origin.y) / cell), 0, grid.rows - 1);
    const int col = std::clamp(static_cast<int>((mouse.x - origin.x) / cell), 0, grid.cols - 1);
    if (hover.hovered && hover.row >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        if (tool.selection && tool.selection->Contains(hover.row, hover.col)) {
            tool.move_from = {hover.row, hover.col};
        } else {
            tool.selection = CellRect{hover.row, hover.col, hover.row, hover.col};
            tool.selecting = true;
        }
    }
    if (tool.selecting && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        tool.selection->row1 = row;
        tool.selection->col1 = col;
    }
    int drow = 0, dcol = 0;
    if (tool.move_from) {
        drow = row - tool.move_from->first;
        dcol = col - tool.move_from->second;
    }
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        if (tool.move_from && tool.selection && (drow || dcol)) {
            editor.MoveRect(*tool.selection, drow, dcol);
            CellRect& s = *tool.selection;
            s = {s.Top() + drow, s.Left() + dcol, s.Bottom() + drow, s.Right() + dcol};
        }
        tool.move_from.reset();
        tool.selecting = false;
        drow = dcol = 0;
    }
    if (!tool.selection) return;
    // The selection's outline, where its cells would land while they are dragged.
    const CellRect& s = *tool.selection;
    const ImVec2 a(origin.x + static_cast<float>(s.Left() + dcol) * cell, origin.y + static_cast<float>(s.Top() + drow) * cell);
    const ImVec2 b(origin.x + static_cast<float>(s.Right() + dcol + 1) * cell,
                   origin.y + static_cast<float>(s.Bottom() + drow + 1) * cell);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRect(a, b, IM_COL32(0, 0, 0, 255), 0, 0, 4.0f);
    draw->AddRect(a, b, IM_COL32_WHITE, 0, 0, 2.0f);
}

}  // namespace

void GridToolbar(const std::string& prefix, PaintTool& tool, GridEditor& editor) {
    const float side = ImGui::GetFrameHeight();
    ImGui::PushID(prefix.c_str());
    for (int c = 0; c < 10; ++c) {
        ImGui::PushID(c);
        const ImVec2 p = ImGui::GetCursorScreenPos();
        if (ImGui::InvisibleButton("##colour", ImVec2(side, side))) PickColour(tool, editor, static_cast<std::uint8_t>(c));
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
        if (c < 9) SameLineIfFits(side, 4);
    }
    const auto modes = {std::tuple{PaintMode::Brush, "Brush (B)", "brush"}, std::tuple{PaintMode::Fill, "Fill (F)", "fill"},
                        std::tuple{PaintMode::Select, "Select (S)", "select"}};
    bool first = true;
    for (const auto& [mode, label, name] : modes) {
        SameLineIfFits(RadioWidth(label), first ? 12.0f : -1.0f);
        first = false;
        if (ImGui::RadioButton(label, tool.mode == mode)) SetMode(tool, mode);
        widgets::RecordItem(prefix + "/" + name);
        if (mode == PaintMode::Select && ImGui::IsItemHovered())
            widgets::Tooltip("drag to select cells, drag them to move them; a colour fills them, Delete clears them, "
                             "Ctrl+C / Ctrl+V copy and paste");
    }
    int rows = editor.Current().rows, cols = editor.Current().cols;
    const float size_field = ImGui::CalcTextSize("000").x + side * 2;
    SameLineIfFits(size_field * 2 + ImGui::CalcTextSize("x").x + 8);
    ImGui::SetNextItemWidth(size_field);
    if (ImGui::InputInt("##rows", &rows)) editor.Resize(rows, cols);
    widgets::RecordItem(prefix + "/rows");
    ImGui::SameLine(0, 2);
    ImGui::TextUnformatted("x");
    ImGui::SameLine(0, 2);
    ImGui::SetNextItemWidth(size_field);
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
    const float cell = widgets::GridCellSize(editor.Current(), box, options);
    const widgets::GridHover hover = widgets::DrawGrid((prefix + "/grid").c_str(), editor.Current(), box, options);
    widgets::RecordItem(prefix + "/grid");
    if (tool.mode == PaintMode::Select) return SelectOnGrid(tool, editor, hover, cell);
    if (hover.hovered && hover.row >= 0 && hover.col >= 0) {
        if (tool.mode == PaintMode::Fill) {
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
        if (pressed('0' + digit) && !ctrl) PickColour(tool, editor, static_cast<std::uint8_t>(digit));
    if (pressed('B') && !ctrl) SetMode(tool, PaintMode::Brush);
    if (pressed('F') && !ctrl) SetMode(tool, tool.mode == PaintMode::Fill ? PaintMode::Brush : PaintMode::Fill);
    if (pressed('S') && !ctrl) SetMode(tool, PaintMode::Select);
    if (ctrl && pressed('Z')) ImGui::GetIO().KeyShift ? editor.Redo() : editor.Undo();
    if (tool.mode == PaintMode::Select && tool.selection) {
        if (pressed(keys::kDelete) || pressed(keys::kBackspace)) editor.FillRect(*tool.selection, 0);
        if (ctrl && pressed('C')) tool.clipboard = editor.Copy(*tool.selection);
    }
    // Pasted with its top-left cell at the selection's (the selection becomes the pasted cells).
    if (tool.mode == PaintMode::Select && tool.selection && tool.clipboard && ctrl && pressed('V')) {
        const CellRect& s = *tool.selection;
        editor.Paste(*tool.clipboard, s.Top(), s.Left());
        tool.selection = CellRect{s.Top(), s.Left(), s.Top() + tool.clipboard->rows - 1, s.Left() + tool.clipboard->cols - 1};
    }
}

}  // namespace gpm
