#pragma once
// The words of clicker training (the paper's section 5, "Online human-guided
// trajectory optimization"): what the robot observes, how it moves, and the
// (reward, observation, action) tuple a step leaves behind. The scene, the loop, the
// context and the built-in baseline all speak in these.
//
//   observation  end-effector (x, y, z) then the approximate block (x, y, z), each an
//                integer 0..300 (kObservationMax)
//   action       a movement per axis, each an integer 0..100 (kActionMax);
//                50,50,50 (kNoMove) is no movement; the scene says how far 0 and 100 go
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace gpm {

inline constexpr int kObservationMax = 300;
inline constexpr int kActionMax = 100;
inline constexpr int kActionCentre = 50;

struct ClickerObservation {
    std::array<int, 3> effector{};
    std::array<int, 3> block{};
    bool operator==(const ClickerObservation&) const = default;
};

struct ClickerAction {
    std::array<int, 3> move{kActionCentre, kActionCentre, kActionCentre};
    bool operator==(const ClickerAction&) const = default;
};

inline constexpr ClickerAction kNoMove{};

// Who chose a step's action: random exploration (the first episodes), the model, or
// a seeded random action standing in for a model answer that could not be decoded.
enum class ClickerActionSource { Explore, Model, Fallback };
const char* ClickerActionSourceName(ClickerActionSource source);  // "explore", "model", "fallback"
std::optional<ClickerActionSource> ParseClickerActionSource(std::string_view name);

// One step of a run, complete once its reward is known (at the next step).
struct ClickerTuple {
    int reward = 0;                  // 1 when the person clicked during the step, else 0
    ClickerObservation observation;  // before the action
    ClickerAction action;
    double time = 0.0;  // scene seconds when the action was taken
    int episode = 0;    // 0-based
    ClickerActionSource source = ClickerActionSource::Explore;
    bool operator==(const ClickerTuple&) const = default;
};

}  // namespace gpm
