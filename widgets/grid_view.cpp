#include "widgets/grid_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "widgets/arc_palette.h"

namespace gpm::widgets {

float GridCellSize(const gpm::Grid& grid, ImVec2 box, const GridViewOptions& options) {
    if (grid.Empty()) return options.min_cell;
    const float fit = std::min(box.x / static_cast<float>(grid.cols), box.y / static_cast<float>(grid.rows));
    // Whole pixels keep borders crisp and snapshots stable.
    return std::max(options.min_cell, std::floor(std::min(fit, options.max_cell)));
}

ImVec2 GridPixelSize(const gpm::Grid& grid, ImVec2 box, const GridViewOptions& options) {
    const float cell = GridCellSize(grid, box, options);
    return ImVec2(cell * static_cast<float>(grid.cols) + 1.0f, cell * static_cast<float>(grid.rows) + 1.0f);
}

namespace {

void DrawCross(ImDrawList* draw, ImVec2 a, ImVec2 b, float cell) {
    const float pad = std::max(1.0f, cell * 0.2f);
    const float thick = std::max(1.0f, cell * 0.12f);
    const ImVec2 p0(a.x + pad, a.y + pad), p1(b.x - pad, b.y - pad);
    const ImVec2 q0(a.x + pad, b.y - pad), q1(b.x - pad, a.y + pad);
    // A dark halo under a white cross reads on every palette colour.
    draw->AddLine(p0, p1, IM_COL32(0, 0, 0, 255), thick + 2.0f);
    draw->AddLine(q0, q1, IM_COL32(0, 0, 0, 255), thick + 2.0f);
    draw->AddLine(p0, p1, IM_COL32(255, 255, 255, 255), thick);
    draw->AddLine(q0, q1, IM_COL32(255, 255, 255, 255), thick);
}

}  // namespace

GridHover DrawGrid(const char* id, const gpm::Grid& grid, ImVec2 box, const GridViewOptions& options) {
    GridHover hover;
    const float cell = GridCellSize(grid, box, options);
    const ImVec2 size = GridPixelSize(grid, box, options);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    if (options.interactive) ImGui::InvisibleButton(id, size);
    else ImGui::Dummy(size);
    ImDrawList* draw = ImGui::GetWindowDrawList();

    const bool borders = options.borders && cell >= 5.0f;
    const ImU32 border = IM_COL32(0x55, 0x55, 0x55, 255);
    const bool diff = options.truth && options.truth->SameShape(grid);
    for (int r = 0; r < grid.rows; ++r) {
        for (int c = 0; c < grid.cols; ++c) {
            const ImVec2 a(origin.x + static_cast<float>(c) * cell, origin.y + static_cast<float>(r) * cell);
            const ImVec2 b(a.x + cell, a.y + cell);
            draw->AddRectFilled(a, b, ArcColour(grid.At(r, c)));
        }
    }
    const bool veil = options.confidence && options.confidence->size() == grid.cells.size();
    if (veil) {
        for (int r = 0; r < grid.rows; ++r)
            for (int c = 0; c < grid.cols; ++c) {
                const double sure = std::clamp((*options.confidence)[static_cast<size_t>(r * grid.cols + c)], 0.0, 1.0);
                const ImVec2 a(origin.x + static_cast<float>(c) * cell, origin.y + static_cast<float>(r) * cell);
                draw->AddRectFilled(a, ImVec2(a.x + cell, a.y + cell), IM_COL32(0, 0, 0, static_cast<int>(210 * (1.0 - sure))));
            }
    }
    const bool marked = options.merged && options.merged->size() == grid.cells.size();
    if (marked && cell >= 4.0f) {
        // White with a dark edge: unlike every ARC colour (orange, the old mark's
        // colour, was too close to colour 7).
        const ImU32 mark = IM_COL32(0xFF, 0xFF, 0xFF, 255);
        const ImU32 edge = IM_COL32(0x10, 0x10, 0x10, 255);
        const float m = std::max(3.0f, cell * 0.35f);
        for (int r = 0; r < grid.rows; ++r)
            for (int c = 0; c < grid.cols; ++c) {
                if (!(*options.merged)[static_cast<size_t>(r * grid.cols + c)]) continue;
                // A corner triangle: visible on every colour, leaves the cell readable.
                const ImVec2 tr(origin.x + static_cast<float>(c + 1) * cell, origin.y + static_cast<float>(r) * cell);
                draw->AddTriangleFilled(ImVec2(tr.x - m, tr.y), tr, ImVec2(tr.x, tr.y + m), mark);
                draw->AddLine(ImVec2(tr.x - m, tr.y), ImVec2(tr.x, tr.y + m), edge);
            }
    }
    if (borders) {
        for (int r = 0; r <= grid.rows; ++r) {
            const float y = origin.y + static_cast<float>(r) * cell + 0.5f;
            draw->AddLine(ImVec2(origin.x, y), ImVec2(origin.x + size.x - 1.0f, y), border);
        }
        for (int c = 0; c <= grid.cols; ++c) {
            const float x = origin.x + static_cast<float>(c) * cell + 0.5f;
            draw->AddLine(ImVec2(x, origin.y), ImVec2(x, origin.y + size.y - 1.0f), border);
        }
    }
    if (diff) {
        for (int r = 0; r < grid.rows; ++r)
            for (int c = 0; c < grid.cols; ++c)
                if (grid.At(r, c) != options.truth->At(r, c)) {
                    const ImVec2 a(origin.x + static_cast<float>(c) * cell, origin.y + static_cast<float>(r) * cell);
                    DrawCross(draw, a, ImVec2(a.x + cell, a.y + cell), cell);
                }
    }
    if (options.truth && !diff) {
        // Wrong size: the whole grid is wrong; frame it.
        draw->AddRect(origin, ImVec2(origin.x + size.x, origin.y + size.y), IM_COL32(0xFF, 0x41, 0x36, 255), 0.0f, 0, 3.0f);
    }

    if (options.interactive && ImGui::IsItemHovered() && !grid.Empty()) {
        const ImVec2 mouse = ImGui::GetIO().MousePos;
        const int c = static_cast<int>((mouse.x - origin.x) / cell);
        const int r = static_cast<int>((mouse.y - origin.y) / cell);
        if (r >= 0 && r < grid.rows && c >= 0 && c < grid.cols) {
            hover = {true, r, c};
            const ImVec2 a(origin.x + static_cast<float>(c) * cell, origin.y + static_cast<float>(r) * cell);
            draw->AddRect(a, ImVec2(a.x + cell + 1.0f, a.y + cell + 1.0f), IM_COL32(255, 255, 255, 255), 0.0f, 0, 2.0f);
            const int value = grid.At(r, c);
            ImGui::BeginTooltip();
            ImGui::Text("row %d, col %d: %d (%s)", r, c, value, ArcColourName(value));
            if (options.alphabet && value < options.alphabet->Size())
                ImGui::Text("token \"%s\"", options.alphabet->Token(value).c_str());
            if (veil) ImGui::Text("confidence %.0f%%", 100.0 * (*options.confidence)[static_cast<size_t>(r * grid.cols + c)]);
            if (marked) {
                const std::uint8_t flags = (*options.merged)[static_cast<size_t>(r * grid.cols + c)];
                if (flags & 1) ImGui::Text("its token also holds other cells");
                if (flags & 2) ImGui::Text("it is split across tokens");
            }
            if (diff && options.truth->At(r, c) != value)
                ImGui::Text("expected %d (%s)", options.truth->At(r, c), ArcColourName(options.truth->At(r, c)));
            ImGui::EndTooltip();
        }
    }
    return hover;
}

void GridCaption(const char* label, const gpm::Grid& grid) {
    ImGui::TextDisabled("%s %dx%d", label, grid.rows, grid.cols);
}

}  // namespace gpm::widgets
