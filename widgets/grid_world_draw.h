#pragma once
// The 9 x 9 Grid of sequence improvement: the cells with their coordinates (x to the
// right, y up, as the actions move: 2 = up is y + 1), the goal, the start (the
// centre) and the agent's paths. Paths are drawn oldest first, each a little fainter
// than the next, so the recent ones stand out; the last one (`current`, e.g. the
// episode running now) is drawn brightest with its end marked. Hovering a cell shows
// its coordinates and its distance's return.
#include <vector>

#include <imgui.h>

#include "tasks/improve/grid_world.h"
#include "tasks/improve/trajectory.h"

namespace gpm::widgets {

struct GridWorldView {
    GridPosition goal;
    std::vector<const Trajectory*> paths;  // oldest first; states "x y" (dims 2)
    const Trajectory* current = nullptr;   // drawn last, brightest
};

struct GridWorldHover {
    bool hovered = false;
    GridPosition cell;
};

// Draws at the cursor, square, fitted into `size` (<= 0 = the available space).
GridWorldHover DrawGridWorld(const char* id, const GridWorldView& view, ImVec2 size);

}  // namespace gpm::widgets
