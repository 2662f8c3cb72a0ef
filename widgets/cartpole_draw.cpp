#include "widgets/cartpole_draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tasks/improve/cartpole.h"

namespace gpm::widgets {

namespace {
const ImU32 kTrack = IM_COL32(150, 155, 165, 255);
const ImU32 kLimit = IM_COL32(235, 90, 80, 220);
const ImU32 kCart = IM_COL32(90, 170, 255, 255);
const ImU32 kPole = IM_COL32(230, 200, 120, 255);
const ImU32 kWarn = IM_COL32(240, 150, 60, 255);
const ImU32 kFail = IM_COL32(235, 80, 70, 255);
const ImU32 kText = IM_COL32(205, 208, 214, 255);
const ImU32 kDim = IM_COL32(150, 155, 165, 255);
constexpr float kHalfPi = 1.57079632679f;
}  // namespace

double CartPoleThetaFromObservation(int angle) {
    return (static_cast<double>(std::clamp(angle, 0, 100)) / 50.0 - 1.0) * CartPole::kThetaLimit;
}

bool DrawCartPole(const char* id, const CartPoleView& view, ImVec2 size, const CartPoleDrawOptions& options) {
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    if (size.x <= 0.0f) size.x = avail.x;
    if (size.y <= 0.0f) size.y = avail.y;
    size.x = std::max(size.x, 60.0f);
    size.y = std::max(size.y, 40.0f);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton(id, size);
    const bool hovered = ImGui::IsItemHovered();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->PushClipRect(origin, ImVec2(origin.x + size.x, origin.y + size.y), true);
    draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y), IM_COL32(255, 255, 255, 8), 3.0f);

    const float line = ImGui::GetTextLineHeight();
    const float caption_h = options.caption ? line + 4.0f : 0.0f;
    const float pad = std::max(6.0f, size.x * 0.04f);
    // Metres to pixels: the track (+-2.4 m) and a little room past the limits.
    const float half_track = static_cast<float>(CartPole::kXLimit) + 0.3f;
    const float ppm_x = (size.x - 2.0f * pad) / (2.0f * half_track);
    // The pole is 1 m long (twice Gym's half length); keep it within the height.
    const float pole_m = static_cast<float>(2.0 * CartPole::kLength);
    const float usable_h = size.y - caption_h - pad * 2.0f;
    const float ppm = std::max(4.0f, std::min(ppm_x, usable_h / (pole_m + 0.35f)));
    const float cx0 = origin.x + size.x * 0.5f;
    const float track_y = origin.y + size.y - caption_h - pad - ppm * 0.1f;

    // Track and limits.
    const float lx = cx0 - static_cast<float>(CartPole::kXLimit) * ppm_x;
    const float rx = cx0 + static_cast<float>(CartPole::kXLimit) * ppm_x;
    draw->AddLine(ImVec2(origin.x + pad * 0.5f, track_y), ImVec2(origin.x + size.x - pad * 0.5f, track_y), kTrack, 2.0f);
    for (float x : {lx, rx}) draw->AddLine(ImVec2(x, track_y - ppm * 0.3f), ImVec2(x, track_y + ppm * 0.08f), kLimit, 2.0f);
    draw->AddLine(ImVec2(cx0, track_y - 3.0f), ImVec2(cx0, track_y + 3.0f), kDim, 1.0f);

    // Cart.
    const float x = std::clamp(static_cast<float>(view.x), -half_track, half_track);
    const float cart_w = std::max(14.0f, ppm * 0.5f), cart_h = std::max(8.0f, ppm * 0.25f);
    const float cx = cx0 + x * ppm_x;
    const ImVec2 cart_min(cx - cart_w * 0.5f, track_y - cart_h - 2.0f), cart_max(cx + cart_w * 0.5f, track_y - 2.0f);
    const bool off_track = std::abs(view.x) > CartPole::kXLimit;
    draw->AddRectFilled(cart_min, cart_max, off_track ? kFail : kCart, 2.0f);
    for (float wx : {cart_min.x + cart_w * 0.22f, cart_max.x - cart_w * 0.22f})
        draw->AddCircleFilled(ImVec2(wx, track_y - 1.0f), std::max(2.0f, cart_h * 0.18f), kTrack);
    if (view.action == CartPole::kLeft || view.action == CartPole::kRight) {
        const float dir = view.action == CartPole::kRight ? 1.0f : -1.0f;
        const float ay = (cart_min.y + cart_max.y) * 0.5f;
        const float ax = dir > 0 ? cart_min.x - 3.0f : cart_max.x + 3.0f;
        const float len = std::max(8.0f, cart_w * 0.45f);
        draw->AddLine(ImVec2(ax - dir * len, ay), ImVec2(ax, ay), kText, 2.0f);
        draw->AddTriangleFilled(ImVec2(ax, ay), ImVec2(ax - dir * 5.0f, ay - 4.0f), ImVec2(ax - dir * 5.0f, ay + 4.0f), kText);
    }

    // The angle limit wedge and the pole.
    const ImVec2 pivot(cx, cart_min.y);
    const float len = pole_m * ppm;
    const float limit = static_cast<float>(CartPole::kThetaLimit);
    draw->PathLineTo(pivot);
    draw->PathArcTo(pivot, len * 1.05f, -kHalfPi - limit, -kHalfPi + limit, 16);
    draw->PathFillConvex(IM_COL32(255, 255, 255, 14));
    for (float s : {-1.0f, 1.0f})
        draw->AddLine(pivot, ImVec2(pivot.x + std::sin(s * limit) * len * 1.05f, pivot.y - std::cos(s * limit) * len * 1.05f),
                      IM_COL32(235, 90, 80, 90), 1.0f);
    const float theta = static_cast<float>(view.theta);
    const float near = std::abs(theta) / limit;
    const ImU32 pole = near > 1.0f ? kFail : near > 0.75f ? kWarn : kPole;
    const ImVec2 tip(pivot.x + std::sin(theta) * len, pivot.y - std::cos(theta) * len);
    draw->AddLine(pivot, tip, pole, std::max(3.0f, ppm * 0.06f));
    draw->AddCircleFilled(pivot, std::max(2.5f, ppm * 0.04f), kText);

    if (options.caption) {
        char text[96];
        const double degrees = view.theta * 180.0 / 3.14159265358979323846;
        // The longest caption that fits: with the step, without it, then bare numbers.
        std::snprintf(text, sizeof text, "step %d   x %+.2f m   angle %+.1f\xC2\xB0", view.step, view.x, degrees);
        if (view.step < 0 || ImGui::CalcTextSize(text).x > size.x - 4.0f)
            std::snprintf(text, sizeof text, "x %+.2f m   angle %+.1f\xC2\xB0", view.x, degrees);
        if (ImGui::CalcTextSize(text).x > size.x - 4.0f)
            std::snprintf(text, sizeof text, "%+.2f m  %+.1f\xC2\xB0", view.x, degrees);
        const ImVec2 ts = ImGui::CalcTextSize(text);
        draw->AddText(ImVec2(origin.x + std::max(2.0f, (size.x - ts.x) * 0.5f), origin.y + size.y - caption_h), kDim, text);
    }
    draw->PopClipRect();
    return hovered;
}

}  // namespace gpm::widgets
