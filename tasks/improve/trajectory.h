#pragma once
// A trajectory of a sequence-improvement task: integer states (already normalised
// the way the prompt writes them) and, for tasks with actions, the action taken in
// each state.
//
//   CartPole, Grid   states = actions + 1: state i, action i, ..., the final state
//                    (the one the last action led to). A partial trajectory in a
//                    prompt has states = actions + 1 too: it ends with the current
//                    state, whose action the model is asked for.
//   Marker in Cup    states only (50 of them), no actions.
#include <cstddef>
#include <span>
#include <vector>

namespace gpm {

struct Trajectory {
    int dims = 2;                 // numbers per state
    std::vector<int> states;      // dims per state, row-major
    std::vector<int> actions;     // one per step taken (empty for Marker in Cup)

    int StateCount() const { return dims > 0 ? static_cast<int>(states.size()) / dims : 0; }
    std::span<const int> State(int i) const {
        return std::span<const int>(states).subspan(static_cast<size_t>(i) * static_cast<size_t>(dims),
                                                    static_cast<size_t>(dims));
    }
    std::span<const int> LastState() const { return State(StateCount() - 1); }
    void AddState(std::span<const int> state) { states.insert(states.end(), state.begin(), state.end()); }
    bool operator==(const Trajectory&) const = default;
};

// A finished trajectory with the return it achieved: what the context buffer holds
// and what a prompt's "NN: " label says.
struct LabelledTrajectory {
    Trajectory trajectory;
    int ret = 0;
    bool operator==(const LabelledTrajectory&) const = default;
};

}  // namespace gpm
