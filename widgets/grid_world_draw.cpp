#include "widgets/grid_world_draw.h"
#include "widgets/tooltip.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gpm::widgets {

namespace {
const ImU32 kCell = IM_COL32(44, 47, 54, 255);
const ImU32 kBorder = IM_COL32(70, 74, 82, 255);
const ImU32 kGoal = IM_COL32(60, 200, 110, 255);
const ImU32 kStart = IM_COL32(205, 208, 214, 255);
const ImU32 kDim = IM_COL32(150, 155, 165, 255);
const ImU32 kPath = IM_COL32(90, 170, 255, 255);
const ImU32 kCurrent = IM_COL32(255, 200, 80, 255);

ImU32 Alpha(ImU32 colour, float alpha) {
    const float a = static_cast<float>((colour >> IM_COL32_A_SHIFT) & 0xFF) * std::clamp(alpha, 0.0f, 1.0f);
    return (colour & ~IM_COL32_A_MASK) | (static_cast<ImU32>(a + 0.5f) << IM_COL32_A_SHIFT);
}
}  // namespace

GridWorldHover DrawGridWorld(const char* id, const GridWorldView& view, ImVec2 size) {
    GridWorldHover hover;
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    if (size.x <= 0.0f) size.x = avail.x;
    if (size.y <= 0.0f) size.y = avail.y;
    const float line = ImGui::GetTextLineHeight();
    const int n = GridWorld::kSize;
    // Room for the coordinate labels left and below when there is space for them.
    const float side = std::max(std::min(size.x, size.y), 40.0f);
    const bool labels = side >= 180.0f;  // smaller, the digits crowd the cells
    const float margin = labels ? ImGui::CalcTextSize("8").x + 6.0f : 1.0f;
    const float cell = std::max(3.0f, std::floor((side - margin - (labels ? line + 2.0f : 1.0f)) / static_cast<float>(n)));
    const float board = cell * static_cast<float>(n);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 total(margin + board + 1.0f, board + (labels ? line + 4.0f : 2.0f));
    ImGui::InvisibleButton(id, total);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 b0(origin.x + margin, origin.y);
    // Cell (x, y) has y = 0 at the bottom.
    const auto cell_min = [&](int x, int y) {
        return ImVec2(b0.x + static_cast<float>(x) * cell, b0.y + static_cast<float>(n - 1 - y) * cell);
    };
    const auto centre = [&](double x, double y) {
        return ImVec2(b0.x + (static_cast<float>(x) + 0.5f) * cell, b0.y + (static_cast<float>(n - 1) - static_cast<float>(y) + 0.5f) * cell);
    };
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const ImVec2 a = cell_min(x, y);
            draw->AddRectFilled(a, ImVec2(a.x + cell, a.y + cell), kCell);
            if (cell >= 6.0f) draw->AddRect(a, ImVec2(a.x + cell + 1.0f, a.y + cell + 1.0f), kBorder);
        }
    if (labels) {
        char text[8];
        for (int i = 0; i < n; ++i) {
            std::snprintf(text, sizeof text, "%d", i);
            const ImVec2 ts = ImGui::CalcTextSize(text);
            draw->AddText(ImVec2(b0.x + (static_cast<float>(i) + 0.5f) * cell - ts.x * 0.5f, b0.y + board + 2.0f), kDim, text);
            draw->AddText(ImVec2(origin.x + margin - ts.x - 4.0f, cell_min(0, i).y + (cell - ts.y) * 0.5f), kDim, text);
        }
    }

    // Goal: a filled cell with a ring; start: a ring in the centre cell.
    {
        const ImVec2 a = cell_min(view.goal.x, view.goal.y);
        draw->AddRectFilled(ImVec2(a.x + 1.0f, a.y + 1.0f), ImVec2(a.x + cell, a.y + cell), Alpha(kGoal, 0.35f));
        draw->AddCircle(centre(view.goal.x, view.goal.y), cell * 0.32f, kGoal, 20, std::max(1.5f, cell * 0.08f));
        draw->AddCircleFilled(centre(view.goal.x, view.goal.y), cell * 0.12f, kGoal, 12);
        const ImVec2 s = centre(GridWorld::kStart.x, GridWorld::kStart.y);
        draw->AddCircle(s, cell * 0.28f, kStart, 20, std::max(1.0f, cell * 0.06f));
    }

    // Paths: oldest faintest, each offset a little so overlapping ones stay visible.
    const auto draw_path = [&](const Trajectory& t, ImU32 colour, float thickness, float offset, bool mark_end) {
        if (t.dims != 2 || t.StateCount() == 0) return;
        std::vector<ImVec2> points;
        for (int i = 0; i < t.StateCount(); ++i) {
            const auto s = t.State(i);
            ImVec2 p = centre(s[0], s[1]);
            p.x += offset;
            p.y += offset;
            if (points.empty() || points.back().x != p.x || points.back().y != p.y) points.push_back(p);
        }
        if (points.size() > 1)
            draw->AddPolyline(points.data(), static_cast<int>(points.size()), colour, 0, thickness);
        if (mark_end) draw->AddCircleFilled(points.back(), std::max(2.5f, cell * 0.14f), colour, 12);
    };
    const int count = static_cast<int>(view.paths.size());
    for (int i = 0; i < count; ++i) {
        if (!view.paths[static_cast<size_t>(i)]) continue;
        const float age = count > 1 ? static_cast<float>(count - 1 - i) / static_cast<float>(count - 1) : 0.0f;
        const float alpha = 0.9f - 0.75f * age;
        const float offset = (static_cast<float>(i % 5) - 2.0f) * cell * 0.05f;
        draw_path(*view.paths[static_cast<size_t>(i)], Alpha(kPath, alpha), std::max(1.0f, cell * 0.06f), offset, age == 0.0f);
    }
    if (view.current) draw_path(*view.current, kCurrent, std::max(2.0f, cell * 0.1f), 0.0f, true);

    if (ImGui::IsItemHovered()) {
        const ImVec2 m = ImGui::GetIO().MousePos;
        const int x = static_cast<int>(std::floor((m.x - b0.x) / cell));
        const int y = n - 1 - static_cast<int>(std::floor((m.y - b0.y) / cell));
        if (x >= 0 && x < n && y >= 0 && y < n) {
            hover.hovered = true;
            hover.cell = {x, y};
            const ImVec2 a = cell_min(x, y);
            draw->AddRect(a, ImVec2(a.x + cell + 1.0f, a.y + cell + 1.0f), IM_COL32(255, 255, 255, 200), 0.0f, 0, 1.5f);
            widgets::Tooltip("(%d, %d)%s\nreturn if an episode ends here: %d", x, y,
                              GridPosition{x, y} == view.goal ? " goal" : GridPosition{x, y} == GridWorld::kStart ? " start" : "",
                              GridReturn({x, y}, view.goal));
        }
    }
    return hover;
}

}  // namespace gpm::widgets
