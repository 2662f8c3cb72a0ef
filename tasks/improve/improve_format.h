#pragma once
// How sequence-improvement trajectories become prompt text, exactly as the paper's
// listings, and how a model's answer becomes an action or a trajectory.
//
//   CartPole  "52: 40 50, 1, 40 54, 2, 41 49, 1, ..."      return, then state "a b",
//             action, alternating, joined by ", "; a finished line ends with the
//             final state. The query: "98: 44 50, 1, 44 55, 2, 45 50, " (the target
//             return, the partial trajectory up to the current state, then ", " so
//             the model writes the next action).
//   Grid      the same with "x y" positions and actions 1..5.
//   Marker    "71: 104 83 123, 104 83 123, ..." states "x y z" joined by ", "; the
//             query is "100: 104 83 123" (the target and the start state, no
//             separator) and the model writes the rest of the line.
//
// Without reward labels a line is the same text without the "NN: " prefix
// ("40 50, 1, 40 54, ...") and the query is the bare partial trajectory
// ("44 50, 1, 44 55, 2, 45 50, " or "104 83 123").
// Lines are joined by "\n"; the query is the last line and has no newline.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/improve/trajectory.h"

namespace gpm {

enum class ImproveTask { CartPole, Grid, MarkerInCup };

const char* ImproveTaskName(ImproveTask task);  // "cartpole", "grid", "marker"
std::optional<ImproveTask> ParseImproveTask(std::string_view name);
int StateDims(ImproveTask task);    // 2, 2, 3
int ActionCount(ImproveTask task);  // 2, 5, 0 (Marker has no actions)

// `label` null = no "NN: " prefix. No newline is written.
void AppendTrajectoryLine(std::string& out, const Trajectory& trajectory, const int* label);
std::string TrajectoryLine(const Trajectory& trajectory, std::optional<int> label);
// The last line of a prompt, as described above. `asks_action` (CartPole, Grid):
// the partial trajectory (states = actions + 1) and a trailing ", "; else (Marker)
// its states only.
void AppendQueryLine(std::string& out, const Trajectory& partial, const int* target, bool asks_action);
std::string QueryLine(const Trajectory& partial, std::optional<int> target, bool asks_action);

// The action a model wrote. The rule: leading spaces and tabs are skipped; the
// first token must be a decimal action number 1..action_count, written without
// leading zeros, and followed by the end of the text, ',', whitespace or a newline.
// So "1", " 2", "1, 45 50" and "2\n" are actions; "", "3" (CartPole), "left", "01"
// and "1abc" are not. Nothing is thrown: an invalid answer carries the reason, so
// the caller can count it and substitute a random action.
struct ActionAnswer {
    std::optional<int> action;
    std::string reason;  // empty when action is set
};
ActionAnswer DecodeAction(std::string_view completion, int action_count);

// The states a model wrote after a Marker query ("100: 104 83 123"): an optional
// leading ",", then states "x y z" (integers 0..200, separated by spaces) joined by
// ","; the text ends at the first newline. Parsing stops at the first malformed
// state (reason says which and why); states beyond max_states are dropped and
// counted. A trailing "," is allowed.
struct MarkerAnswer {
    std::vector<int> states;  // 3 per parsed state
    int extra_states = 0;
    std::string reason;       // empty when every state parsed
    int StateCount() const { return static_cast<int>(states.size()) / 3; }
};
MarkerAnswer DecodeMarkerContinuation(std::string_view completion, int max_states);

}  // namespace gpm
