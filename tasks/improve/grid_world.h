#pragma once
// The paper's Grid navigation task (after Dark Room, with a continuous reward):
//
//   board     9 x 9, positions x, y in 0..8; the agent starts at the centre (4, 4)
//   goal      one cell drawn from a gpm::Rng, never the centre (an episode that
//             scores without moving teaches nothing)
//   actions   1 = right (x + 1), 2 = up (y + 1), 3 = left (x - 1), 4 = down (y - 1),
//             5 = no-op; a move into the wall leaves the agent where it is
//   horizon   20 steps, always all of them (reaching the goal does not end it)
//   return    round(100 - 10 * d), d the EUCLIDEAN distance from the final position
//             to the goal, rounded to nearest (halves away from zero). Euclidean
//             because the paper's buffer "contains trajectories with rewards ranging
//             from 6-78", which a Manhattan distance (multiples of 10) cannot give.
//             At the goal 100; the far corner from an opposite corner: -13.
#include "tasks/core/rng.h"

namespace gpm {

struct GridPosition {
    int x = 4;
    int y = 4;
    bool operator==(const GridPosition&) const = default;
};

int GridReturn(GridPosition final_position, GridPosition goal);

class GridWorld {
public:
    static constexpr int kSize = 9;
    static constexpr int kHorizon = 20;
    static constexpr int kRight = 1, kUp = 2, kLeft = 3, kDown = 4, kNoOp = 5;
    static constexpr int kActionCount = 5;
    static constexpr GridPosition kStart{4, 4};

    explicit GridWorld(GridPosition goal = {0, 0});

    // A goal uniform over the 80 cells other than the centre.
    static GridPosition RandomGoal(Rng& rng);

    void Reset();  // back to the centre, step 0; the goal stays
    // Applies action 1..5 (anything else is treated as the no-op; callers decode
    // model answers first). Does nothing once the 20 steps are done.
    void Step(int action);

    bool Done() const { return m_steps >= kHorizon; }
    int Steps() const { return m_steps; }
    GridPosition Position() const { return m_position; }
    GridPosition Goal() const { return m_goal; }
    // The return if the episode ended here.
    int Return() const { return GridReturn(m_position, m_goal); }

private:
    GridPosition m_goal;
    GridPosition m_position = kStart;
    int m_steps = 0;
};

}  // namespace gpm
