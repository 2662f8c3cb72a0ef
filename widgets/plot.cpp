// Plot widget (see plot.h).
//
// Index of this file:
//   [ticks]       NiceTicks, TickDecimals, number labels
//   [decimation]  DecimateMinMax
//   [context]     the plot being built between BeginPlot and EndPlot
//   [series]      PlotLine, PlotScatter, PlotErrorBars, PlotShadedX
//   [fit]         fitting the limits to the data
//   [drawing]     solid and dashed polylines, axes, legend, hover
//   [end]         EndPlot: fit, interaction, drawing
//   [heatmap]     PlotHeatmap and its colour scale
#include "widgets/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <imgui_internal.h>  // SetItemUsingMouseWheel: the wheel zooms instead of scrolling

namespace gpm::widgets {

namespace {
constexpr float kHoverRadius = 24.0f;
constexpr float kTick = 4.0f;
const ImU32 kAxisColour = IM_COL32(150, 155, 165, 255);
const ImU32 kGridColour = IM_COL32(255, 255, 255, 22);
const ImU32 kTextColour = IM_COL32(205, 208, 214, 255);
const ImU32 kDimTextColour = IM_COL32(160, 164, 172, 255);
}  // namespace

ImU32 WithAlpha(ImU32 colour, float alpha) {
    const float a = static_cast<float>((colour >> IM_COL32_A_SHIFT) & 0xFF) * std::clamp(alpha, 0.0f, 1.0f);
    return (colour & ~IM_COL32_A_MASK) | (static_cast<ImU32>(a + 0.5f) << IM_COL32_A_SHIFT);
}

// ---- [ticks] -------------------------------------------------------------------------

namespace {

// The smallest of 1, 2, 5 x 10^k that is >= rough.
double NiceStepAtLeast(double rough) {
    const double power = std::pow(10.0, std::floor(std::log10(rough)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * power >= rough * (1.0 - 1e-9)) return m * power;
    return 10.0 * power;
}

// The next smaller nice step: 10 -> 5 -> 2 -> 1.
double NiceStepBelow(double step) {
    const double power = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double m = step / power;
    if (m > 4.5) return 2.0 * power;
    if (m > 1.5) return power;
    return 0.5 * power;
}

std::vector<double> TicksWithStep(double lo, double hi, double step) {
    std::vector<double> ticks;
    const double first = std::ceil(lo / step - 1e-9);
    const double last = std::floor(hi / step + 1e-9);
    for (double k = first; k <= last && ticks.size() < 1000; k += 1.0) {
        double v = k * step;
        if (std::abs(v) < step * 1e-9) v = 0.0;  // no "-0"
        ticks.push_back(v);
    }
    return ticks;
}

std::string FormatNumber(double v, int decimals) {
    char buffer[64];
    if (std::abs(v) >= 1e7 || (v != 0.0 && std::abs(v) < 1e-6)) std::snprintf(buffer, sizeof buffer, "%.3g", v);
    else std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    return buffer;
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int max_ticks) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
    if (hi < lo) std::swap(lo, hi);
    const double range = hi - lo;
    if (range <= 0.0) return {lo};
    max_ticks = std::max(2, max_ticks);
    double step = NiceStepAtLeast(range / (max_ticks - 1));
    std::vector<double> ticks = TicksWithStep(lo, hi, step);
    // The range rarely starts on a tick: one step smaller often still fits.
    if (const std::vector<double> denser = TicksWithStep(lo, hi, NiceStepBelow(step));
        static_cast<int>(denser.size()) <= max_ticks) {
        step = NiceStepBelow(step);
        ticks = denser;
    }
    // Never a lone tick when two fit.
    while (ticks.size() < 2) {
        const double smaller = NiceStepBelow(step);
        const std::vector<double> more = TicksWithStep(lo, hi, smaller);
        if (static_cast<int>(more.size()) > max_ticks) break;
        step = smaller;
        ticks = more;
    }
    return ticks;
}

int TickDecimals(double step) {
    step = std::abs(step);
    if (!(step > 0.0) || !std::isfinite(step)) return 0;
    for (int d = 0; d < 10; ++d) {
        const double scaled = step * std::pow(10.0, d);
        if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
    }
    return 10;
}

// ---- [decimation] ----------------------------------------------------------------------

std::vector<DecimatedColumn> DecimateMinMax(const double* xs, const double* ys, int count, double x0, double dx,
                                            double view_min, double view_max, int columns) {
    std::vector<DecimatedColumn> out;
    if (count <= 0 || columns <= 0 || !(view_max > view_min)) return out;
    auto x_at = [&](int i) { return xs ? xs[i] : x0 + dx * i; };
    // The visible index range, one point wider on each side.
    int begin = 0, end = count;
    if (xs) {
        begin = static_cast<int>(std::lower_bound(xs, xs + count, view_min) - xs);
        end = static_cast<int>(std::upper_bound(xs, xs + count, view_max) - xs);
    } else if (dx > 0.0) {
        begin = static_cast<int>(std::clamp(std::floor((view_min - x0) / dx), 0.0, static_cast<double>(count)));
        end = static_cast<int>(std::clamp(std::ceil((view_max - x0) / dx) + 1.0, 0.0, static_cast<double>(count)));
    }
    begin = std::max(0, begin - 1);
    end = std::min(count, end + 1);
    const double scale = columns / (view_max - view_min);
    bool gap = false;
    for (int i = begin; i < end; ++i) {
        const double y = ys[i];
        if (std::isnan(y) || std::isnan(x_at(i))) {
            gap = true;
            continue;
        }
        const int column = static_cast<int>(std::clamp(std::floor((x_at(i) - view_min) * scale), -1.0,
                                                       static_cast<double>(columns)));
        if (out.empty() || out.back().column != column || gap) {
            DecimatedColumn c;
            c.column = column;
            c.first = c.last = c.min = c.max = i;
            c.gap_before = gap && !out.empty();
            out.push_back(c);
            gap = false;
            continue;
        }
        DecimatedColumn& c = out.back();
        c.last = i;
        if (y < ys[c.min]) c.min = i;
        if (y > ys[c.max]) c.max = i;
    }
    return out;
}

// ---- [context] -------------------------------------------------------------------------

namespace {

enum class SeriesKind { Line, Scatter, ErrorBars };

struct PlotSeries {
    SeriesKind kind = SeriesKind::Line;
    std::string label;  // what the legend shows ("" = not in the legend)
    const double* xs = nullptr;
    const double* ys = nullptr;
    const double* hi = nullptr;  // error bars: ys is lo
    int count = 0;
    double x0 = 0.0, dx = 1.0;   // when xs is null
    PlotStyle style;
    double X(int i) const { return xs ? xs[i] : x0 + dx * i; }
};

struct PlotShade {
    double x0, x1;
    std::string label;
    ImU32 colour;
};

struct PlotContext {
    bool open = false;
    PlotState* state = nullptr;
    PlotOptions options;
    ImVec2 frame_min, frame_max;
    bool hovered = false, active = false, double_clicked = false;
    std::vector<PlotSeries> series;
    std::vector<PlotShade> shades;
};

PlotContext g_plot;  // one plot at a time, as ImGui has one current window

// "name##id" -> "name"; "##id" -> "".
std::string DisplayLabel(const char* label) {
    if (!label) return "";
    const std::string s = label;
    return s.substr(0, s.find("##"));
}

// A series whose x values only grow can be decimated by column.
bool Increasing(const PlotSeries& s) {
    if (!s.xs) return s.dx > 0.0;
    for (int i = 1; i < s.count; ++i)
        if (s.xs[i] < s.xs[i - 1]) return false;
    return true;
}

struct Transform {
    ImVec2 min, max;
    double x_min, x_max, y_min, y_max;
    float Px(double x) const { return min.x + static_cast<float>((x - x_min) / (x_max - x_min)) * (max.x - min.x); }
    float Py(double y) const { return max.y - static_cast<float>((y - y_min) / (y_max - y_min)) * (max.y - min.y); }
    double X(float px) const { return x_min + (px - min.x) / (max.x - min.x) * (x_max - x_min); }
    double Y(float py) const { return y_min + (max.y - py) / (max.y - min.y) * (y_max - y_min); }
};

}  // namespace

ImVec2 PlotResult::ToPixels(const PlotState& s, double x, double y) const {
    const Transform t{area_min, area_max, s.x_min, s.x_max, s.y_min, s.y_max};
    return ImVec2(t.Px(x), t.Py(y));
}

bool BeginPlot(const char* id, ImVec2 size, PlotState& state, const PlotOptions& options) {
    IM_ASSERT(!g_plot.open && "BeginPlot without EndPlot");
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    if (size.x <= 0.0f) size.x = std::max(avail.x, 1.0f);
    if (size.y <= 0.0f) size.y = std::max(avail.y, 1.0f);
    const ImVec2 pos = ImGui::GetCursorScreenPos();
    ImGui::PushID(id);
    ImGui::InvisibleButton("##plot", size, ImGuiButtonFlags_MouseButtonLeft);
    ImGui::SetItemUsingMouseWheel();
    const bool hovered = ImGui::IsItemHovered();
    const bool active = ImGui::IsItemActive();
    ImGui::PopID();
    if (size.x < 60.0f || size.y < 40.0f || !ImGui::IsItemVisible()) return false;
    g_plot = PlotContext{};
    g_plot.open = true;
    g_plot.state = &state;
    g_plot.options = options;
    g_plot.frame_min = pos;
    g_plot.frame_max = ImVec2(pos.x + size.x, pos.y + size.y);
    g_plot.hovered = hovered;
    g_plot.active = active;
    g_plot.double_clicked = hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
    return true;
}

// ---- [series] --------------------------------------------------------------------------

void PlotLine(const char* label, const double* xs, const double* ys, int count, const PlotStyle& style) {
    IM_ASSERT(g_plot.open);
    PlotSeries s;
    s.label = DisplayLabel(label);
    s.xs = xs;
    s.ys = ys;
    s.count = std::max(0, count);
    s.style = style;
    g_plot.series.push_back(s);
}

void PlotLine(const char* label, const double* ys, int count, double x0, double dx, const PlotStyle& style) {
    IM_ASSERT(g_plot.open);
    PlotSeries s;
    s.label = DisplayLabel(label);
    s.ys = ys;
    s.count = std::max(0, count);
    s.x0 = x0;
    s.dx = dx;
    s.style = style;
    g_plot.series.push_back(s);
}

void PlotScatter(const char* label, const double* xs, const double* ys, int count, const PlotStyle& style) {
    PlotLine(label, xs, ys, count, style);
    g_plot.series.back().kind = SeriesKind::Scatter;
}

void PlotErrorBars(const char* label, const double* xs, const double* lo, const double* hi, int count,
                   const PlotStyle& style) {
    PlotLine(label, xs, lo, count, style);
    g_plot.series.back().kind = SeriesKind::ErrorBars;
    g_plot.series.back().hi = hi;
}

void PlotShadedX(double x0, double x1, const char* label, ImU32 colour) {
    IM_ASSERT(g_plot.open);
    g_plot.shades.push_back({std::min(x0, x1), std::max(x0, x1), DisplayLabel(label), colour});
}

// ---- [fit] -----------------------------------------------------------------------------

namespace {

void FitToData(PlotState& st, const PlotContext& p, ImVec2 area_size) {
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
    auto take_x = [&](double x) {
        if (std::isfinite(x)) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
    };
    auto take_y = [&](double y) {
        if (std::isfinite(y)) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    };
    for (const PlotSeries& s : p.series) {
        if (s.count == 0) continue;
        if (!s.xs) {
            take_x(s.X(0));
            take_x(s.X(s.count - 1));
        }
        for (int i = 0; i < s.count; ++i) {
            if (s.xs) take_x(s.xs[i]);
            take_y(s.ys[i]);
            if (s.hi) take_y(s.hi[i]);
        }
    }
    for (const PlotShade& sh : p.shades) take_x(sh.x0), take_x(sh.x1);
    take_y(p.options.fit_y_min);
    take_y(p.options.fit_y_max);
    if (!(x_hi >= x_lo) || !(y_hi >= y_lo)) return;  // no data: keep the limits
    auto widen = [](double& lo, double& hi, double pad) {
        if (hi - lo <= 0.0) {
            const double half = std::max(0.5, std::abs(lo) * 0.1);
            lo -= half;
            hi += half;
        }
        const double margin = (hi - lo) * pad;
        lo -= margin;
        hi += margin;
    };
    widen(x_lo, x_hi, 0.02);
    widen(y_lo, y_hi, 0.06);
    if (p.options.equal_aspect && area_size.x > 0 && area_size.y > 0) {
        const double unit = std::max((x_hi - x_lo) / area_size.x, (y_hi - y_lo) / area_size.y);
        const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
        x_lo = cx - unit * area_size.x * 0.5;
        x_hi = cx + unit * area_size.x * 0.5;
        y_lo = cy - unit * area_size.y * 0.5;
        y_hi = cy + unit * area_size.y * 0.5;
    }
    st.x_min = x_lo;
    st.x_max = x_hi;
    st.y_min = y_lo;
    st.y_max = y_hi;
}

// Limits that cannot be drawn (zoomed to nothing, NaN) go back to the data.
bool LimitsUsable(const PlotState& s) {
    const double xr = s.x_max - s.x_min, yr = s.y_max - s.y_min;
    return std::isfinite(xr) && std::isfinite(yr) && xr > 1e-12 * (1.0 + std::abs(s.x_min)) &&
           yr > 1e-12 * (1.0 + std::abs(s.y_min));
}

// ---- [drawing] -------------------------------------------------------------------------

// Long polylines in pieces, so that no single call nears the 16-bit vertex limit.
void Polyline(ImDrawList* draw, const std::vector<ImVec2>& pts, ImU32 colour, float thickness) {
    constexpr size_t kChunk = 2048;
    for (size_t start = 0; start + 1 < pts.size(); start += kChunk) {
        const size_t n = std::min(kChunk + 1, pts.size() - start);
        draw->AddPolyline(pts.data() + start, static_cast<int>(n), colour, ImDrawFlags_None, thickness);
    }
}

void DashedPolyline(ImDrawList* draw, const std::vector<ImVec2>& pts, ImU32 colour, float thickness) {
    const float dash = 7.0f, gap = 5.0f;
    float phase = 0.0f;  // distance into the current dash+gap period
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
        const ImVec2 a = pts[i], b = pts[i + 1];
        const float len = std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y));
        float t = 0.0f;
        while (t < len) {
            const bool on = phase < dash;
            const float left = on ? dash - phase : dash + gap - phase;
            const float step = std::min(left, len - t);
            if (on) {
                const ImVec2 p0(a.x + (b.x - a.x) * t / len, a.y + (b.y - a.y) * t / len);
                const ImVec2 p1(a.x + (b.x - a.x) * (t + step) / len, a.y + (b.y - a.y) * (t + step) / len);
                draw->AddLine(p0, p1, colour, thickness);
            }
            t += step;
            phase += step;
            if (phase >= dash + gap) phase = 0.0f;
        }
    }
}

void StrokeRun(ImDrawList* draw, std::vector<ImVec2>& run, const PlotStyle& style) {
    if (run.size() >= 2) {
        if (style.line == PlotLineStyle::Dashed) DashedPolyline(draw, run, style.colour, style.thickness);
        else Polyline(draw, run, style.colour, style.thickness);
    } else if (run.size() == 1) {
        draw->AddCircleFilled(run[0], std::max(1.0f, style.thickness), style.colour, 8);
    }
    run.clear();
}

void DrawLineSeries(ImDrawList* draw, const PlotSeries& s, const Transform& t) {
    std::vector<ImVec2> run;
    const int width = static_cast<int>(t.max.x - t.min.x);
    if (s.count > 2 * width && Increasing(s)) {
        const std::vector<DecimatedColumn> columns =
            DecimateMinMax(s.xs, s.ys, s.count, s.x0, s.dx, t.x_min, t.x_max, std::max(1, width));
        run.reserve(columns.size() * 4);
        for (const DecimatedColumn& c : columns) {
            if (c.gap_before) StrokeRun(draw, run, s.style);
            const bool one = c.first == c.last;
            if (one) {
                run.emplace_back(t.Px(s.X(c.first)), t.Py(s.ys[c.first]));
                continue;
            }
            // A column of many points: its x is the column's centre.
            const float x = t.min.x + static_cast<float>(c.column) + 0.5f;
            const int lo_first = std::min(c.min, c.max), hi_second = std::max(c.min, c.max);
            run.emplace_back(x, t.Py(s.ys[c.first]));
            run.emplace_back(x, t.Py(s.ys[lo_first]));
            run.emplace_back(x, t.Py(s.ys[hi_second]));
            run.emplace_back(x, t.Py(s.ys[c.last]));
        }
        StrokeRun(draw, run, s.style);
        return;
    }
    run.reserve(static_cast<size_t>(s.count));
    ImVec2 last_px(-1e9f, -1e9f);
    for (int i = 0; i < s.count; ++i) {
        const double x = s.X(i), y = s.ys[i];
        if (!std::isfinite(x) || !std::isfinite(y)) {
            StrokeRun(draw, run, s.style);
            continue;
        }
        const ImVec2 p(t.Px(x), t.Py(y));
        // Points on the pixel of the previous one add nothing (except the last).
        if (std::abs(p.x - last_px.x) < 0.5f && std::abs(p.y - last_px.y) < 0.5f && i + 1 < s.count) continue;
        run.push_back(p);
        last_px = p;
    }
    StrokeRun(draw, run, s.style);
}

void DrawScatterSeries(ImDrawList* draw, const PlotSeries& s, const Transform& t) {
    ImVec2 last(-1e9f, -1e9f);
    const int segments = s.count > 2000 ? 6 : 12;
    for (int i = 0; i < s.count; ++i) {
        const double x = s.X(i), y = s.ys[i];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        const ImVec2 p(t.Px(x), t.Py(y));
        if (std::abs(p.x - last.x) < 1.0f && std::abs(p.y - last.y) < 1.0f) continue;
        draw->AddCircleFilled(p, s.style.marker_radius, s.style.colour, segments);
        last = p;
    }
}

void DrawErrorBars(ImDrawList* draw, const PlotSeries& s, const Transform& t) {
    for (int i = 0; i < s.count; ++i) {
        const double x = s.X(i), lo = s.ys[i], hi = s.hi[i];
        if (!std::isfinite(x) || !std::isfinite(lo) || !std::isfinite(hi)) continue;
        const float px = t.Px(x), p0 = t.Py(lo), p1 = t.Py(hi);
        draw->AddLine(ImVec2(px, p0), ImVec2(px, p1), s.style.colour, s.style.thickness);
        draw->AddLine(ImVec2(px - 4, p0), ImVec2(px + 5, p0), s.style.colour, s.style.thickness);
        draw->AddLine(ImVec2(px - 4, p1), ImVec2(px + 5, p1), s.style.colour, s.style.thickness);
    }
}

void LegendSample(ImDrawList* draw, ImVec2 at, float width, const PlotSeries& s) {
    const float y = at.y;
    if (s.kind == SeriesKind::Scatter) {
        draw->AddCircleFilled(ImVec2(at.x + width * 0.5f, y), std::max(2.5f, s.style.marker_radius),
                              WithAlpha(s.style.colour, 1.0f), 12);
        return;
    }
    // Trials are drawn light; their legend sample is at least 60% opaque to be seen.
    const ImU32 alpha = std::max<ImU32>((s.style.colour >> IM_COL32_A_SHIFT) & 0xFF, 153);
    const ImU32 colour = (s.style.colour & ~IM_COL32_A_MASK) | (alpha << IM_COL32_A_SHIFT);
    const std::vector<ImVec2> pts = {ImVec2(at.x, y), ImVec2(at.x + width, y)};
    const float thick = std::max(1.5f, s.style.thickness);
    if (s.style.line == PlotLineStyle::Dashed) DashedPolyline(draw, pts, colour, thick);
    else draw->AddLine(pts[0], pts[1], colour, thick);
}

// How much of the data (sampled) and of the band labels a legend at [min, max] would hide.
int Occlusion(const PlotContext& p, const Transform& t, ImVec2 min, ImVec2 max) {
    auto inside = [&](ImVec2 q) { return q.x >= min.x && q.x <= max.x && q.y >= min.y && q.y <= max.y; };
    int hidden = 0;
    for (const PlotSeries& s : p.series) {
        const int stride = std::max(1, s.count / 2000);
        for (int i = 0; i < s.count; i += stride) {
            const double x = s.X(i), y = s.ys[i];
            if (std::isfinite(x) && std::isfinite(y) && inside(ImVec2(t.Px(x), t.Py(y)))) hidden += stride;
        }
    }
    for (const PlotShade& sh : p.shades) {
        if (sh.label.empty()) continue;
        const ImVec2 at(std::max(t.min.x, t.Px(sh.x0)) + 5.0f, t.min.y + 3.0f);
        const ImVec2 ts = ImGui::CalcTextSize(sh.label.c_str());
        if (at.x < max.x && at.x + ts.x > min.x && at.y < max.y && at.y + ts.y > min.y) hidden += 1000000;
    }
    return hidden;
}

void DrawLegend(ImDrawList* draw, const PlotContext& p, const Transform& t) {
    std::vector<const PlotSeries*> entries;
    for (const PlotSeries& s : p.series) {
        if (s.label.empty()) continue;
        const bool seen = std::any_of(entries.begin(), entries.end(), [&](const PlotSeries* e) { return e->label == s.label; });
        if (!seen) entries.push_back(&s);
    }
    if (entries.empty()) return;
    const float line_h = ImGui::GetTextLineHeight() + 3.0f;
    const float sample_w = 22.0f, pad = 6.0f;
    float text_w = 0.0f;
    for (const PlotSeries* e : entries) text_w = std::max(text_w, ImGui::CalcTextSize(e->label.c_str()).x);
    const ImVec2 size(pad * 3 + sample_w + text_w, pad * 2 + line_h * static_cast<float>(entries.size()) - 3.0f);
    if (t.max.x - t.min.x < size.x + 16.0f || t.max.y - t.min.y < size.y + 16.0f) return;  // no room: none over the data
    // The corner that hides the least: top right, top left, bottom right, bottom left.
    const ImVec2 corners[] = {ImVec2(t.max.x - 8.0f - size.x, t.min.y + 8.0f), ImVec2(t.min.x + 8.0f, t.min.y + 8.0f),
                              ImVec2(t.max.x - 8.0f - size.x, t.max.y - 8.0f - size.y),
                              ImVec2(t.min.x + 8.0f, t.max.y - 8.0f - size.y)};
    ImVec2 min = corners[0];
    int best = -1;
    for (const ImVec2& c : corners) {
        const int hidden = Occlusion(p, t, c, ImVec2(c.x + size.x, c.y + size.y));
        if (best < 0 || hidden < best) best = hidden, min = c;
    }
    const ImVec2 max(min.x + size.x, min.y + size.y);
    draw->AddRectFilled(min, max, IM_COL32(24, 26, 31, 225), 3.0f);
    draw->AddRect(min, max, IM_COL32(80, 84, 92, 255), 3.0f);
    for (size_t i = 0; i < entries.size(); ++i) {
        const float y = min.y + pad + line_h * static_cast<float>(i);
        LegendSample(draw, ImVec2(min.x + pad, y + ImGui::GetTextLineHeight() * 0.5f), sample_w, *entries[i]);
        draw->AddText(ImVec2(min.x + pad * 2 + sample_w, y), kTextColour, entries[i]->label.c_str());
    }
}

// The nearest point to `mouse` within kHoverRadius pixels, over every line and scatter.
void FindNearest(const PlotContext& p, const Transform& t, ImVec2 mouse, PlotResult& r) {
    float best = kHoverRadius * kHoverRadius;
    for (size_t si = 0; si < p.series.size(); ++si) {
        const PlotSeries& s = p.series[si];
        if (s.kind == SeriesKind::ErrorBars || s.count == 0) continue;
        int begin = 0, end = s.count;
        if (!s.xs && s.dx > 0.0) {
            // Evenly spaced: only the indices within the radius in x.
            const double x_lo = t.X(mouse.x - kHoverRadius), x_hi = t.X(mouse.x + kHoverRadius);
            begin = static_cast<int>(std::clamp(std::floor((x_lo - s.x0) / s.dx), 0.0, static_cast<double>(s.count)));
            end = static_cast<int>(std::clamp(std::ceil((x_hi - s.x0) / s.dx) + 1.0, 0.0, static_cast<double>(s.count)));
        }
        for (int i = begin; i < end; ++i) {
            const double x = s.X(i), y = s.ys[i];
            if (!std::isfinite(x) || !std::isfinite(y)) continue;
            const float dx = t.Px(x) - mouse.x, dy = t.Py(y) - mouse.y;
            const float d2 = dx * dx + dy * dy;
            if (d2 < best) {
                best = d2;
                r.has_point = true;
                r.series = static_cast<int>(si);
                r.index = i;
                r.x = x;
                r.y = y;
                r.label = s.label;
            }
        }
    }
}

}  // namespace

// ---- [end] -----------------------------------------------------------------------------

PlotResult EndPlot() {
    IM_ASSERT(g_plot.open && "EndPlot without a BeginPlot that returned true");
    PlotContext& p = g_plot;
    PlotState& st = *p.state;
    const ImGuiIO& io = ImGui::GetIO();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float text_h = ImGui::GetTextLineHeight();

    // Margins: the y tick labels of the limits the data will get (or has).
    if (p.double_clicked) st.auto_fit = true;
    const ImVec2 frame_size(p.frame_max.x - p.frame_min.x, p.frame_max.y - p.frame_min.y);
    const float top = p.frame_min.y + (p.options.y_label ? text_h + 8.0f : text_h * 0.5f + 2.0f);
    const float bottom = p.frame_max.y - (text_h + kTick + 4.0f) - (p.options.x_label ? text_h + 4.0f : 0.0f);
    if (st.auto_fit || !LimitsUsable(st)) FitToData(st, p, ImVec2(frame_size.x - 60.0f, bottom - top));
    const int y_max_ticks = std::max(2, static_cast<int>((bottom - top) / (text_h * 2.2f)));
    std::vector<double> y_ticks = NiceTicks(st.y_min, st.y_max, y_max_ticks);
    int y_decimals = y_ticks.size() > 1 ? TickDecimals(y_ticks[1] - y_ticks[0]) : 0;
    float label_w = 0.0f;
    for (double v : y_ticks) label_w = std::max(label_w, ImGui::CalcTextSize(FormatNumber(v, y_decimals).c_str()).x);
    const float left = p.frame_min.x + label_w + kTick + 6.0f;
    const float right = p.frame_max.x - 10.0f;
    Transform t{ImVec2(left, top), ImVec2(right, bottom), st.x_min, st.x_max, st.y_min, st.y_max};
    if (p.options.equal_aspect && st.auto_fit) {
        FitToData(st, p, ImVec2(right - left, bottom - top));
        t = Transform{ImVec2(left, top), ImVec2(right, bottom), st.x_min, st.x_max, st.y_min, st.y_max};
    }

    PlotResult r;
    r.area_min = t.min;
    r.area_max = t.max;
    const ImVec2 mouse = io.MousePos;
    const bool in_area = mouse.x >= t.min.x && mouse.x <= t.max.x && mouse.y >= t.min.y && mouse.y <= t.max.y;
    r.hovered = p.hovered && in_area;

    // Interaction: wheel zoom about the pointer, drag to pan.
    if (p.hovered && io.MouseWheel != 0.0f && in_area) {
        const double factor = std::pow(1.2, -static_cast<double>(io.MouseWheel));
        const double mx = t.X(mouse.x), my = t.Y(mouse.y);
        st.x_min = mx - (mx - st.x_min) * factor;
        st.x_max = mx + (st.x_max - mx) * factor;
        st.y_min = my - (my - st.y_min) * factor;
        st.y_max = my + (st.y_max - my) * factor;
        st.auto_fit = false;
    }
    if (p.active && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f) && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f)) {
        const double ux = (st.x_max - st.x_min) / (t.max.x - t.min.x);
        const double uy = (st.y_max - st.y_min) / (t.max.y - t.min.y);
        st.x_min -= io.MouseDelta.x * ux;
        st.x_max -= io.MouseDelta.x * ux;
        st.y_min += io.MouseDelta.y * uy;
        st.y_max += io.MouseDelta.y * uy;
        st.auto_fit = false;
    }
    if (!LimitsUsable(st)) FitToData(st, p, ImVec2(right - left, bottom - top));
    t = Transform{ImVec2(left, top), ImVec2(right, bottom), st.x_min, st.x_max, st.y_min, st.y_max};

    // Background, shaded bands and grid.
    // A faint fill marks the data area; shaded bands do that themselves (llvmpipe
    // time is fill area, so the area is not filled twice).
    if (p.shades.empty()) draw->AddRectFilled(t.min, t.max, IM_COL32(255, 255, 255, 8));
    draw->PushClipRect(t.min, t.max, true);
    for (const PlotShade& sh : p.shades) {
        const float x0 = std::max(t.min.x, t.Px(sh.x0)), x1 = std::min(t.max.x, t.Px(sh.x1));
        if (x1 <= x0) continue;
        draw->AddRectFilled(ImVec2(x0, t.min.y), ImVec2(x1, t.max.y), sh.colour);
        if (!sh.label.empty()) {
            const ImVec2 ts = ImGui::CalcTextSize(sh.label.c_str());
            if (ts.x + 8.0f < x1 - x0) draw->AddText(ImVec2(x0 + 5.0f, t.min.y + 3.0f), kDimTextColour, sh.label.c_str());
        }
    }
    const int x_max_ticks = std::max(2, static_cast<int>((t.max.x - t.min.x) / 90.0f));
    const std::vector<double> x_ticks = NiceTicks(st.x_min, st.x_max, x_max_ticks);
    const int x_decimals = x_ticks.size() > 1 ? TickDecimals(x_ticks[1] - x_ticks[0]) : 0;
    y_ticks = NiceTicks(st.y_min, st.y_max, y_max_ticks);
    y_decimals = y_ticks.size() > 1 ? TickDecimals(y_ticks[1] - y_ticks[0]) : 0;
    for (double v : x_ticks) draw->AddLine(ImVec2(std::round(t.Px(v)) + 0.5f, t.min.y), ImVec2(std::round(t.Px(v)) + 0.5f, t.max.y), kGridColour);
    for (double v : y_ticks) draw->AddLine(ImVec2(t.min.x, std::round(t.Py(v)) + 0.5f), ImVec2(t.max.x, std::round(t.Py(v)) + 0.5f), kGridColour);

    // Series in submission order: later ones on top.
    for (const PlotSeries& s : p.series) {
        if (s.count == 0) continue;
        switch (s.kind) {
            case SeriesKind::Line: DrawLineSeries(draw, s, t); break;
            case SeriesKind::Scatter: DrawScatterSeries(draw, s, t); break;
            case SeriesKind::ErrorBars: DrawErrorBars(draw, s, t); break;
        }
    }
    if (r.hovered) {
        FindNearest(p, t, mouse, r);
        if (r.has_point) {
            const ImVec2 at(t.Px(r.x), t.Py(r.y));
            draw->AddCircle(at, 5.0f, IM_COL32(255, 255, 255, 255), 16, 2.0f);
        }
    }
    draw->PopClipRect();

    // Axes, ticks and their labels.
    draw->AddLine(ImVec2(t.min.x, t.max.y + 0.5f), ImVec2(t.max.x, t.max.y + 0.5f), kAxisColour);
    draw->AddLine(ImVec2(t.min.x - 0.5f, t.min.y), ImVec2(t.min.x - 0.5f, t.max.y), kAxisColour);
    float last_label_end = -1e9f;
    for (double v : x_ticks) {
        const float x = std::round(t.Px(v)) + 0.5f;
        draw->AddLine(ImVec2(x, t.max.y), ImVec2(x, t.max.y + kTick), kAxisColour);
        const std::string label = FormatNumber(v, x_decimals);
        const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
        const float lx = std::clamp(x - ts.x * 0.5f, p.frame_min.x, p.frame_max.x - ts.x);
        if (lx < last_label_end + 6.0f) continue;  // never overlapping labels
        draw->AddText(ImVec2(lx, t.max.y + kTick + 2.0f), kTextColour, label.c_str());
        last_label_end = lx + ts.x;
    }
    for (double v : y_ticks) {
        const float y = std::round(t.Py(v)) + 0.5f;
        draw->AddLine(ImVec2(t.min.x - kTick, y), ImVec2(t.min.x, y), kAxisColour);
        const std::string label = FormatNumber(v, y_decimals);
        const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
        draw->AddText(ImVec2(t.min.x - kTick - 3.0f - ts.x, y - ts.y * 0.5f), kTextColour, label.c_str());
    }
    if (p.options.x_label) {
        const ImVec2 ts = ImGui::CalcTextSize(p.options.x_label);
        draw->AddText(ImVec2(0.5f * (t.min.x + t.max.x - ts.x), t.max.y + kTick + text_h + 5.0f), kDimTextColour,
                      p.options.x_label);
    }
    if (p.options.y_label) draw->AddText(ImVec2(p.frame_min.x + 2.0f, p.frame_min.y + 1.0f), kDimTextColour, p.options.y_label);

    if (p.options.legend) DrawLegend(draw, p, t);

    if (r.has_point) {
        const int dx = x_ticks.size() > 1 ? TickDecimals(x_ticks[1] - x_ticks[0]) + 1 : 2;
        const int dy = y_ticks.size() > 1 ? TickDecimals(y_ticks[1] - y_ticks[0]) + 1 : 2;
        ImGui::BeginTooltip();
        if (!r.label.empty()) ImGui::TextUnformatted(r.label.c_str());
        ImGui::Text("x %s   y %s", FormatNumber(r.x, dx).c_str(), FormatNumber(r.y, dy).c_str());
        ImGui::TextDisabled("point %d", r.index);
        ImGui::EndTooltip();
    }
    p.open = false;
    p.series.clear();
    p.shades.clear();
    return r;
}

void LegendStrip(const std::vector<LegendEntry>& entries) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float h = ImGui::GetTextLineHeight();
    for (size_t i = 0; i < entries.size(); ++i) {
        if (i) ImGui::SameLine(0, 14.0f);
        const ImVec2 p = ImGui::GetCursorScreenPos();
        ImGui::Dummy(ImVec2(22.0f, h));
        PlotSeries s;
        s.style = entries[i].style;
        LegendSample(draw, ImVec2(p.x, p.y + h * 0.5f), 22.0f, s);
        ImGui::SameLine(0, 5.0f);
        ImGui::TextUnformatted(entries[i].label.c_str());
    }
}

// ---- [heatmap] -------------------------------------------------------------------------

ImU32 HeatmapColour(double t) {
    // Samples of matplotlib's viridis, linearly interpolated.
    static const float stops[][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
    const int i = std::min(3, static_cast<int>(t));
    const float f = static_cast<float>(t - i);
    auto mix = [&](int c) { return static_cast<int>(stops[i][c] + (stops[i + 1][c] - stops[i][c]) * f + 0.5f); };
    return IM_COL32(mix(0), mix(1), mix(2), 255);
}

HeatmapResult PlotHeatmap(const char* id, ImVec2 size, const HeatmapSpec& spec) {
    HeatmapResult r;
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    if (size.x <= 0.0f) size.x = std::max(avail.x, 1.0f);
    if (size.y <= 0.0f) size.y = std::max(avail.y, 1.0f);
    const ImVec2 pos = ImGui::GetCursorScreenPos();
    ImGui::PushID(id);
    ImGui::InvisibleButton("##heatmap", size);
    const bool hovered = ImGui::IsItemHovered();
    ImGui::PopID();
    if (spec.rows <= 0 || spec.cols <= 0 || !spec.values || size.x < 60.0f || size.y < 40.0f) return r;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float text_h = ImGui::GetTextLineHeight();
    auto row_label = [&](int i) { return i < static_cast<int>(spec.row_labels.size()) ? spec.row_labels[static_cast<size_t>(i)] : std::to_string(i); };
    auto col_label = [&](int i) { return i < static_cast<int>(spec.col_labels.size()) ? spec.col_labels[static_cast<size_t>(i)] : std::to_string(i); };
    float row_w = spec.row_title ? ImGui::CalcTextSize(spec.row_title).x : 0.0f;
    for (int i = 0; i < spec.rows; ++i) row_w = std::max(row_w, ImGui::CalcTextSize(row_label(i).c_str()).x);
    const float bar_w = 14.0f;
    char tmp[64];
    std::snprintf(tmp, sizeof tmp, spec.format, spec.v_max);
    const float scale_text_w = std::max(ImGui::CalcTextSize(tmp).x, spec.scale_label ? ImGui::CalcTextSize(spec.scale_label).x : 0.0f);
    const ImVec2 min(pos.x + row_w + 10.0f, pos.y + (spec.row_title || spec.scale_label ? text_h + 6.0f : 2.0f));
    const ImVec2 max(pos.x + size.x - bar_w - scale_text_w - 18.0f,
                     pos.y + size.y - text_h - 6.0f - (spec.col_title ? text_h + 2.0f : 0.0f));
    if (max.x - min.x < 20.0f || max.y - min.y < 20.0f) return r;
    const float cw = (max.x - min.x) / spec.cols, ch = (max.y - min.y) / spec.rows;
    const double span = spec.v_max - spec.v_min;
    auto scaled = [&](double v) {
        const double u = span != 0.0 ? (v - spec.v_min) / span : 0.5;
        return spec.reverse_scale ? 1.0 - u : u;
    };
    for (int row = 0; row < spec.rows; ++row) {
        for (int col = 0; col < spec.cols; ++col) {
            const double v = spec.values[static_cast<size_t>(row) * spec.cols + col];
            const ImVec2 a(min.x + col * cw, min.y + row * ch), b(a.x + cw, a.y + ch);
            const bool missing = !std::isfinite(v);
            const ImU32 fill = missing ? IM_COL32(48, 50, 56, 255) : HeatmapColour(scaled(v));
            draw->AddRectFilled(ImVec2(a.x + 1, a.y + 1), b, fill);
            if (missing) std::snprintf(tmp, sizeof tmp, "-");
            else std::snprintf(tmp, sizeof tmp, spec.format, v);
            const ImVec2 ts = ImGui::CalcTextSize(tmp);
            if (ts.x + 4.0f <= cw && ts.y <= ch) {
                const int red = (fill >> IM_COL32_R_SHIFT) & 0xFF, green = (fill >> IM_COL32_G_SHIFT) & 0xFF,
                          blue = (fill >> IM_COL32_B_SHIFT) & 0xFF;
                const bool light = 0.299 * red + 0.587 * green + 0.114 * blue > 150.0;
                draw->AddText(ImVec2(a.x + (cw - ts.x) * 0.5f, a.y + (ch - ts.y) * 0.5f),
                              missing ? kDimTextColour : light ? IM_COL32(20, 20, 20, 255) : IM_COL32(245, 245, 245, 255), tmp);
            }
            if (row == spec.selected_row && col == spec.selected_col)
                draw->AddRect(ImVec2(a.x + 1, a.y + 1), b, IM_COL32(255, 255, 255, 255), 0.0f, 0, 2.0f);
        }
        const std::string label = row_label(row);
        const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
        draw->AddText(ImVec2(min.x - 6.0f - ts.x, min.y + row * ch + (ch - ts.y) * 0.5f), kTextColour, label.c_str());
    }
    for (int col = 0; col < spec.cols; ++col) {
        const std::string label = col_label(col);
        const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
        draw->AddText(ImVec2(min.x + col * cw + (cw - ts.x) * 0.5f, max.y + 3.0f), kTextColour, label.c_str());
    }
    if (spec.col_title) {
        const ImVec2 ts = ImGui::CalcTextSize(spec.col_title);
        draw->AddText(ImVec2(0.5f * (min.x + max.x - ts.x), max.y + text_h + 5.0f), kDimTextColour, spec.col_title);
    }
    if (spec.row_title) draw->AddText(ImVec2(pos.x + 2.0f, pos.y + 1.0f), kDimTextColour, spec.row_title);
    // The colour scale: v_max at the top.
    const float bx = max.x + 12.0f;
    const int steps = 32;
    for (int i = 0; i < steps; ++i) {
        const float y0 = min.y + (max.y - min.y) * i / steps, y1 = min.y + (max.y - min.y) * (i + 1) / steps;
        const double u = 1.0 - (i + 0.5) / steps;
        draw->AddRectFilled(ImVec2(bx, y0), ImVec2(bx + bar_w, y1 + 0.5f), HeatmapColour(spec.reverse_scale ? 1.0 - u : u));
    }
    draw->AddRect(ImVec2(bx, min.y), ImVec2(bx + bar_w, max.y), kAxisColour);
    for (double v : NiceTicks(spec.v_min, spec.v_max, std::max(2, static_cast<int>((max.y - min.y) / (text_h * 2.2f))))) {
        const float y = max.y - static_cast<float>(span != 0.0 ? (v - spec.v_min) / span : 0.5) * (max.y - min.y);
        std::snprintf(tmp, sizeof tmp, spec.format, v);
        draw->AddLine(ImVec2(bx + bar_w, y), ImVec2(bx + bar_w + 3.0f, y), kAxisColour);
        draw->AddText(ImVec2(bx + bar_w + 5.0f, y - text_h * 0.5f), kTextColour, tmp);
    }
    if (spec.scale_label) draw->AddText(ImVec2(bx, pos.y + 1.0f), kDimTextColour, spec.scale_label);

    const ImVec2 mouse = ImGui::GetIO().MousePos;
    if (hovered && mouse.x >= min.x && mouse.x < max.x && mouse.y >= min.y && mouse.y < max.y) {
        r.hovered = true;
        r.col = std::clamp(static_cast<int>((mouse.x - min.x) / cw), 0, spec.cols - 1);
        r.row = std::clamp(static_cast<int>((mouse.y - min.y) / ch), 0, spec.rows - 1);
        const double v = spec.values[static_cast<size_t>(r.row) * spec.cols + r.col];
        draw->AddRect(ImVec2(min.x + r.col * cw, min.y + r.row * ch), ImVec2(min.x + (r.col + 1) * cw, min.y + (r.row + 1) * ch),
                      IM_COL32(255, 255, 255, 255), 0.0f, 0, 2.0f);
        ImGui::BeginTooltip();
        ImGui::Text("%s %s, %s %s", spec.row_title ? spec.row_title : "row", row_label(r.row).c_str(),
                    spec.col_title ? spec.col_title : "column", col_label(r.col).c_str());
        if (std::isfinite(v)) {
            std::snprintf(tmp, sizeof tmp, spec.format, v);
            ImGui::Text("%s%s%s", spec.scale_label ? spec.scale_label : "", spec.scale_label ? ": " : "", tmp);
        } else {
            ImGui::TextDisabled("no value");
        }
        ImGui::EndTooltip();
    }
    return r;
}

}  // namespace gpm::widgets
