#include "widgets/marker_draw.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace gpm::widgets {

namespace {

const ImU32 kGoal = IM_COL32(60, 200, 110, 255);
const ImU32 kStart = IM_COL32(235, 235, 240, 255);
const ImU32 kDim = IM_COL32(160, 164, 172, 255);

struct Projected {
    std::vector<double> a, b;  // the two coordinates drawn
};

// One projection; returns the hovered line or -1.
PlotStyle StartStyle() {
    PlotStyle style;
    style.colour = kStart;
    style.marker_radius = 4.0f;
    return style;
}

PlotStyle GoalStyle() {
    PlotStyle style;
    style.colour = kGoal;
    style.marker_radius = 6.0f;
    return style;
}

int Projection(const char* id, const MarkerView& view, const std::vector<Projected>& lines, PlotState& state,
               ImVec2 size, const char* y_label, int axis) {
    PlotOptions options;
    options.x_label = "x";
    options.y_label = y_label;
    options.equal_aspect = true;
    options.legend = false;  // the strip under the projections: inside, it covers the paths
    if (!BeginPlot(id, size, state, options)) return -1;
    const double span = std::max(1, view.scale_max - view.scale_min);
    for (size_t i = 0; i < lines.size(); ++i) {
        const double t = std::clamp((view.lines[i].ret - view.scale_min) / span, 0.0, 1.0);
        PlotStyle style;
        style.colour = HeatmapColour(t);
        style.thickness = i + 1 == lines.size() ? 2.5f : 1.5f;
        // No legend entry: the colour scale says what the colours mean.
        const std::string label = "##return " + std::to_string(view.lines[i].ret) + " line " + std::to_string(i);
        const int n = static_cast<int>(lines[i].a.size());
        PlotLine(label.c_str(), lines[i].a.data(), lines[i].b.data(), n, style);
    }
    // Where each stopped, over all the lines: cut copies share the expert's path and
    // end along it.
    for (size_t i = 0; i < lines.size(); ++i) {
        const int n = static_cast<int>(lines[i].a.size());
        PlotStyle end;
        end.colour = HeatmapColour(std::clamp((view.lines[i].ret - view.scale_min) / span, 0.0, 1.0));
        end.marker_radius = 4.5f;
        const std::string label = "##end " + std::to_string(i);
        if (n > 0) PlotScatter(label.c_str(), &lines[i].a[static_cast<size_t>(n - 1)], &lines[i].b[static_cast<size_t>(n - 1)], 1, end);
        else PlotScatter(label.c_str(), nullptr, nullptr, 0, end);
    }
    const double start_a = view.start.x, start_b = axis == 1 ? view.start.y : view.start.z;
    const double goal_a = view.goal.x, goal_b = axis == 1 ? view.goal.y : view.goal.z;
    PlotScatter("start", &start_a, &start_b, 1, StartStyle());
    PlotScatter("cup (goal)", &goal_a, &goal_b, 1, GoalStyle());
    const PlotResult r = EndPlot();
    // Series 0..n-1 are the paths, n..2n-1 their ends.
    const int n = static_cast<int>(lines.size());
    if (r.has_point && r.series >= 0 && r.series < 2 * n) return r.series % n;
    return -1;
}

void ColourScale(const MarkerView& view, ImVec2 size) {
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::Dummy(size);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float line = ImGui::GetTextLineHeight();
    const float top = at.y + line * 1.5f + 6.0f, bottom = at.y + size.y - line - 4.0f;
    const float x0 = at.x + 4.0f, x1 = x0 + std::min(14.0f, size.x * 0.3f);
    draw->AddText(ImVec2(at.x, at.y), kDim, "return");
    const int steps = 32;
    for (int i = 0; i < steps; ++i) {
        const float y0 = bottom - (bottom - top) * static_cast<float>(i) / steps;
        const float y1 = bottom - (bottom - top) * static_cast<float>(i + 1) / steps;
        draw->AddRectFilled(ImVec2(x0, y1), ImVec2(x1, y0), HeatmapColour((i + 0.5) / steps));
    }
    draw->AddRect(ImVec2(x0, top), ImVec2(x1, bottom), IM_COL32(120, 124, 132, 255));
    const int ticks = bottom - top > 4.0f * line ? 4 : 1;
    for (int i = 0; i <= ticks; ++i) {
        const int value = view.scale_min + (view.scale_max - view.scale_min) * i / ticks;
        const float y = bottom - (bottom - top) * static_cast<float>(i) / static_cast<float>(ticks);
        char text[16];
        std::snprintf(text, sizeof text, "%d", value);
        draw->AddLine(ImVec2(x1, y), ImVec2(x1 + 3.0f, y), kDim);
        draw->AddText(ImVec2(x1 + 5.0f, y - line * 0.5f), kDim, text);
    }
}

}  // namespace

MarkerDrawResult DrawMarkerTrajectories(const char* id, const MarkerView& view, MarkerViewState& state, ImVec2 size) {
    MarkerDrawResult result;
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    if (size.x <= 0.0f) size.x = avail.x;
    if (size.y <= 0.0f) size.y = avail.y;
    std::vector<Projected> xy(view.lines.size()), xz(view.lines.size());
    for (size_t i = 0; i < view.lines.size(); ++i) {
        const Trajectory* t = view.lines[i].trajectory;
        if (!t || t->dims != 3) continue;
        for (int s = 0; s < t->StateCount(); ++s) {
            const auto p = t->State(s);
            xy[i].a.push_back(p[0]);
            xy[i].b.push_back(p[1]);
            xz[i].a.push_back(p[0]);
            xz[i].b.push_back(p[2]);
        }
    }
    ImGui::PushID(id);
    const float spacing = ImGui::GetStyle().ItemSpacing.x;
    const float scale_w = std::max(ImGui::CalcTextSize("return").x, 14.0f + 5.0f + ImGui::CalcTextSize("100").x) + 8.0f;
    const bool stacked = size.x < 420.0f;
    const float strip_h = ImGui::GetTextLineHeightWithSpacing();
    size.y = std::max(size.y - strip_h, 60.0f);
    const float plots_w = std::max(size.x - scale_w - spacing, 60.0f);
    const ImVec2 one = stacked ? ImVec2(plots_w, (size.y - ImGui::GetStyle().ItemSpacing.y) * 0.5f)
                               : ImVec2((plots_w - spacing) * 0.5f, size.y);
    ImGui::BeginGroup();
    ImGui::BeginGroup();
    int hovered = Projection("x-y", view, xy, state.xy, one, "y (from above)", 1);
    if (!stacked) ImGui::SameLine();
    const int side = Projection("x-z", view, xz, state.xz, one, "z (from the side)", 2);
    if (side >= 0) hovered = side;
    ImGui::EndGroup();
    ImGui::SameLine();
    ColourScale(view, ImVec2(scale_w, size.y));
    ImGui::EndGroup();
    LegendStrip({{"start", StartStyle()}, {"cup (goal)", GoalStyle()}});
    ImGui::PopID();
    result.hovered_line = hovered;
    return result;
}

}  // namespace gpm::widgets
