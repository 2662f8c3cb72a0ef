#pragma once
// Marker in Cup trajectories in two projections side by side, x-y (seen from above)
// and x-z (from the side), each an equal-aspect plot (widgets/plot.h: zoom, pan,
// hover), the lines coloured by their return on a colour scale drawn at the right
// (HeatmapColour, low dark blue to high yellow), the start as a ring and the cup
// (the goal) as a filled marker. Narrower than ~420 px the projections stack.
#include <vector>

#include <imgui.h>

#include "tasks/improve/marker_in_cup.h"
#include "tasks/improve/trajectory.h"
#include "widgets/plot.h"

namespace gpm::widgets {

struct MarkerLine {
    const Trajectory* trajectory = nullptr;  // dims 3: x y z per state
    int ret = 0;
};

struct MarkerView {
    MarkerPoint start = kMarkerStart;
    MarkerPoint goal;
    std::vector<MarkerLine> lines;  // drawn in order: put the one to stand out last
    int scale_min = 70;             // the colour scale's ends (a return of 70 = never moved)
    int scale_max = 100;
};

struct MarkerViewState {
    PlotState xy, xz;
};

struct MarkerDrawResult {
    int hovered_line = -1;  // index into lines under the pointer, -1 = none
};

MarkerDrawResult DrawMarkerTrajectories(const char* id, const MarkerView& view, MarkerViewState& state, ImVec2 size);

}  // namespace gpm::widgets
