#include "tasks/improve/marker_in_cup.h"

#include <algorithm>
#include <cmath>

namespace gpm {

namespace {

double Distance(MarkerPoint a, MarkerPoint b) {
    const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

int Lerp(int a, int b, double t) { return static_cast<int>(std::lround(a + (b - a) * t)); }

}  // namespace

const std::array<MarkerPoint, 11>& MarkerGoals() {
    // 30 to 60 units from the start, spread over the directions, all inside 0..200.
    static const std::array<MarkerPoint, 11> goals = {{
        {118, 78, 109},
        {140, 100, 90},
        {80, 60, 150},
        {130, 110, 140},
        {70, 95, 100},
        {120, 50, 130},
        {90, 120, 110},
        {150, 80, 120},
        {100, 40, 100},
        {60, 70, 140},
        {115, 105, 80},
    }};
    return goals;
}

MarkerInCup::MarkerInCup(MarkerPoint goal, MarkerPoint start) : m_goal(goal), m_start(start) {}

Trajectory MarkerInCup::Expert() const { return CutCopy(1.0); }

Trajectory MarkerInCup::CutCopy(double fraction) const {
    Trajectory t;
    t.dims = 3;
    t.states.reserve(kMarkerSteps * 3);
    for (int i = 0; i < kMarkerSteps; ++i) {
        const double time = static_cast<double>(i) / (kMarkerSteps - 1);
        const double progress = std::min(time * time * (3.0 - 2.0 * time), fraction);
        t.states.push_back(Lerp(m_start.x, m_goal.x, progress));
        t.states.push_back(Lerp(m_start.y, m_goal.y, progress));
        t.states.push_back(Lerp(m_start.z, m_goal.z, progress));
    }
    return t;
}

int MarkerInCup::ReturnAt(MarkerPoint final_state) const {
    const double d0 = Distance(m_start, m_goal);
    const double d = Distance(final_state, m_goal);
    if (d0 <= 0.0) return d <= 0.0 ? 100 : 0;
    const long r = std::lround(100.0 - 30.0 * std::sqrt(d / d0));
    return static_cast<int>(std::clamp(r, 0L, 100L));
}

int MarkerInCup::Return(const Trajectory& trajectory) const {
    if (trajectory.dims != 3 || trajectory.StateCount() == 0) return ReturnAt(m_start);
    const auto last = trajectory.LastState();
    return ReturnAt({last[0], last[1], last[2]});
}

std::vector<LabelledTrajectory> MarkerInCup::CutContext() const {
    std::vector<LabelledTrajectory> context;
    for (const double f : {0.2, 0.4, 0.6, 0.8}) {
        Trajectory t = CutCopy(f);
        const int r = Return(t);
        context.push_back({std::move(t), r});
    }
    return context;
}

}  // namespace gpm
