#include "tasks/improve/grid_world.h"

#include <algorithm>
#include <cmath>

namespace gpm {

GridWorld::GridWorld(GridPosition goal) : m_goal(goal) {}

GridPosition GridWorld::RandomGoal(Rng& rng) {
    // Cells 0..79 in row-major order, skipping the centre.
    int cell = static_cast<int>(rng.Below(kSize * kSize - 1));
    const int centre = kStart.y * kSize + kStart.x;
    if (cell >= centre) ++cell;
    return {cell % kSize, cell / kSize};
}

void GridWorld::Reset() {
    m_position = kStart;
    m_steps = 0;
}

void GridWorld::Step(int action) {
    if (Done()) return;
    GridPosition p = m_position;
    switch (action) {
        case kRight: ++p.x; break;
        case kUp: ++p.y; break;
        case kLeft: --p.x; break;
        case kDown: --p.y; break;
        default: break;
    }
    // Walls block: a move off the board is no move at all.
    if (p.x >= 0 && p.x < kSize && p.y >= 0 && p.y < kSize) m_position = p;
    ++m_steps;
}

int GridReturn(GridPosition final_position, GridPosition goal) {
    const double dx = final_position.x - goal.x, dy = final_position.y - goal.y;
    return static_cast<int>(std::lround(100.0 - 10.0 * std::sqrt(dx * dx + dy * dy)));
}

}  // namespace gpm
