#pragma once
// Plots drawn with ImDrawList, in the style of ImPlot:
//
//   if (widgets::BeginPlot("sine", size, state, options)) {
//       widgets::PlotShadedX(0, 3, "context");
//       widgets::PlotLine("truth", ys.data(), n, x0, dx, dashed);
//       widgets::PlotLine("loop", xs.data(), ys.data(), n, solid);   // x-y
//       widgets::PlotScatter("points", xs.data(), ys.data(), n, style);
//       const widgets::PlotResult r = widgets::EndPlot();
//   }
//
// Series are drawn in EndPlot, so the data must stay alive until then (it usually
// lives in the caller's state). The widget keeps no data; PlotState holds only the
// view: the limits and whether they follow the data (auto_fit).
//
// Interaction: the mouse wheel zooms about the pointer, dragging pans, a double-click
// fits the data again; zoom and pan turn auto_fit off. Hovering shows the nearest
// point of any series (within 24 px) with its series label. Long series are drawn
// min/max-decimated per pixel column (first, extremes in order, last), so 100k points
// cost about as much as the plot is wide; x-y curves drop points that fall on the
// pixel of the previous one. NaN values break lines (gaps).
//
// Labels: "name" shows in the legend, "##id" does not, "name##id" shows "name";
// repeated names share one legend entry (eleven trials, one "trial"). The legend
// takes the corner of the plot where it hides the least data; a plot too small for
// it draws none (LegendStrip draws one on a line of its own).
//
// Heatmap mode (PlotHeatmap) draws a value grid with a colour scale and '-' in
// missing (NaN) cells, e.g. the PCFG k x w table.
#include <limits>
#include <string>
#include <vector>

#include <imgui.h>

namespace gpm::widgets {

struct PlotState {
    double x_min = 0.0, x_max = 1.0;
    double y_min = 0.0, y_max = 1.0;
    bool auto_fit = true;  // the limits follow the data until the user zooms or pans
};

enum class PlotLineStyle { Solid, Dashed };

struct PlotStyle {
    ImU32 colour = IM_COL32(90, 170, 255, 255);
    float thickness = 1.5f;
    PlotLineStyle line = PlotLineStyle::Solid;
    float marker_radius = 3.0f;  // PlotScatter
};
// The colour with its alpha scaled by `alpha` (0..1): light trial lines.
ImU32 WithAlpha(ImU32 colour, float alpha);

struct PlotOptions {
    const char* x_label = nullptr;  // under the x axis
    const char* y_label = nullptr;  // above the y axis
    bool equal_aspect = false;      // one unit is as many pixels on both axes (drawings)
    bool legend = true;
    // Limits the fit never goes inside, e.g. the value range 0..100 (NaN = none).
    double fit_y_min = std::numeric_limits<double>::quiet_NaN();
    double fit_y_max = std::numeric_limits<double>::quiet_NaN();
};

// Reserves `size` (<= 0 on an axis = the available space) at the cursor. Returns
// false when nothing needs drawing (too small); then do not call EndPlot.
bool BeginPlot(const char* id, ImVec2 size, PlotState& state, const PlotOptions& options = {});
// x-y line: points (xs[i], ys[i]).
void PlotLine(const char* label, const double* xs, const double* ys, int count, const PlotStyle& style = {});
// Evenly spaced line: points (x0 + i·dx, ys[i]).
void PlotLine(const char* label, const double* ys, int count, double x0, double dx, const PlotStyle& style = {});
void PlotScatter(const char* label, const double* xs, const double* ys, int count, const PlotStyle& style = {});
// Vertical whiskers from lo[i] to hi[i] at xs[i], with caps.
void PlotErrorBars(const char* label, const double* xs, const double* lo, const double* hi, int count,
                   const PlotStyle& style = {});
// A shaded band over x0..x1 (all of y) with its label at the top, e.g. "context".
void PlotShadedX(double x0, double x1, const char* label, ImU32 colour = IM_COL32(120, 140, 170, 40));

struct PlotResult {
    bool hovered = false;  // the pointer is over the plot area
    // The nearest point under the pointer, if any.
    bool has_point = false;
    std::string label;
    int series = -1, index = -1;
    double x = 0.0, y = 0.0;
    ImVec2 area_min, area_max;  // the data area in screen pixels
    ImVec2 ToPixels(const PlotState& state, double x, double y) const;
};
PlotResult EndPlot();

// A legend on one line of the layout, for small multiples too small for their own.
struct LegendEntry {
    std::string label;
    PlotStyle style;
};
void LegendStrip(const std::vector<LegendEntry>& entries);

// ---- pieces the plot is made of, public for tests --------------------------------

// Tick positions at multiples of a "nice" step (1, 2 or 5 times a power of ten)
// inside [lo, hi], at most max_ticks of them (and at least 2 when the range allows).
std::vector<double> NiceTicks(double lo, double hi, int max_ticks);
// Decimals a tick label needs for this step ("%.*f"): 0 for 10, 1 for 0.5, 2 for 0.25.
int TickDecimals(double step);

// One pixel column of a decimated line: the first and last point in the column and
// the extremes, as indices into the data, in the order the line visits them.
struct DecimatedColumn {
    int column = 0;
    int first = 0, last = 0, min = 0, max = 0;
    bool gap_before = false;  // a NaN lies between this column and the previous one
};
// For x increasing (evenly spaced when xs is null: x = x0 + i·dx), the columns of
// [view_min, view_max] split into `columns`, with one point either side of the view
// kept so lines run to the edges.
std::vector<DecimatedColumn> DecimateMinMax(const double* xs, const double* ys, int count, double x0, double dx,
                                            double view_min, double view_max, int columns);

// A heatmap: rows x cols values (row-major, NaN = missing, drawn as '-').
struct HeatmapSpec {
    const double* values = nullptr;
    int rows = 0, cols = 0;
    double v_min = 0.0, v_max = 1.0;
    std::vector<std::string> row_labels, col_labels;  // empty = indices
    const char* row_title = nullptr;                  // e.g. "k"
    const char* col_title = nullptr;                  // e.g. "w"
    const char* scale_label = nullptr;                // e.g. "accuracy %"
    const char* format = "%.0f";
    bool reverse_scale = false;                       // low values bright (distances)
    int selected_row = -1, selected_col = -1;         // outlined, e.g. the cell whose tasks are listed
};
struct HeatmapResult {
    bool hovered = false;
    int row = -1, col = -1;
};
HeatmapResult PlotHeatmap(const char* id, ImVec2 size, const HeatmapSpec& spec);
// The heatmap's colour for t in 0..1 (a viridis-like scale, dark blue to yellow).
ImU32 HeatmapColour(double t);

}  // namespace gpm::widgets
