#pragma once
// Marker in Cup, simulated: the robot carries a marker from a start position to a
// cup (the goal) in 50 position-controlled states; the paper's context is an expert
// trajectory cut to stop early, and the model is asked for a 100-return one.
//
//   states     (x, y, z) integers in 0..200 (the paper's normalisation)
//   start      (104, 83, 123), the first state of the paper's listing
//   goals      the 11 fixed positions of MarkerGoals() (one per trial; the first is
//              where the paper's listed trajectory ends)
//   expert     50 states from start to goal along a smoothstep in time
//              (3t^2 - 2t^3: still at first, then moving, then settling, like the
//              paper's listing), state 0 = start, state 49 = goal, rounded
//   cut copy   the expert's states with progress capped at f "of the way" (of the
//              distance): every state after the cut stays at the cut point, so it
//              still has 50 states
//   return     offset minus the final distance d to the goal, on a square-root
//              scale of the start-to-goal distance d0:
//                  round(100 - 30 * sqrt(d / d0)), clamped to 0..100
//              The full trajectory scores 100 and one that never moves 70; cuts at
//              20/40/60/80% score about 73/77/81/87 (the first goal: 73/77/80/86,
//              the cut points being rounded), inside the paper's "roughly 70-90".
//              (A linear scale cannot put all four there: their remaining distances
//              differ by a factor of 4, their shortfalls in the paper by at most 3.)
#include <array>
#include <vector>

#include "tasks/improve/trajectory.h"

namespace gpm {

struct MarkerPoint {
    int x = 0;
    int y = 0;
    int z = 0;
    bool operator==(const MarkerPoint&) const = default;
};

inline constexpr int kMarkerSteps = 50;
inline constexpr int kMarkerMax = 200;
inline constexpr MarkerPoint kMarkerStart{104, 83, 123};

const std::array<MarkerPoint, 11>& MarkerGoals();

class MarkerInCup {
public:
    explicit MarkerInCup(MarkerPoint goal, MarkerPoint start = kMarkerStart);

    MarkerPoint Goal() const { return m_goal; }
    MarkerPoint Start() const { return m_start; }
    // The 50-state expert trajectory (dims 3, no actions).
    Trajectory Expert() const;
    // The expert stopped at `fraction` (0..1) of the way.
    Trajectory CutCopy(double fraction) const;
    // The return of a trajectory, from its final state (start when it is empty).
    int Return(const Trajectory& trajectory) const;
    int ReturnAt(MarkerPoint final_state) const;
    // The paper's context: cut copies at 20, 40, 60, 80% with their returns, in that
    // order.
    std::vector<LabelledTrajectory> CutContext() const;

private:
    MarkerPoint m_goal;
    MarkerPoint m_start;
};

}  // namespace gpm
