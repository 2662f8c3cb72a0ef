#include "tasks/improve/clicker_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "tasks/core/error.h"
#include "tasks/core/number_text.h"
#include "tasks/core/rng.h"

namespace gpm {

namespace {

constexpr double kWorkspace = kObservationMax;
// Substep length of the contact walk: small against the block so no move tunnels
// through it.
constexpr double kSubstep = 1.0;

void RequireRange(double value, double lo, double hi, const char* where, const char* field) {
    if (!std::isfinite(value) || value < lo || value > hi) {
        throw InputError(std::string(where) + "." + field + ": " + Typed(value) + " is outside " + Typed(lo) + ".." + Typed(hi));
    }
}

void RequirePositive(double value, double hi, const char* where, const char* field) {
    if (!std::isfinite(value) || value <= 0.0 || value > hi) {
        throw InputError(std::string(where) + "." + field + ": " + Typed(value) + " must be greater than 0 and at most " +
                         Typed(hi));
    }
}

int Normalise(double value) {
    return static_cast<int>(std::clamp(std::lround(value), 0L, static_cast<long>(kObservationMax)));
}

}  // namespace

void ValidateClickerSceneConfig(const ClickerSceneConfig& c, const char* where) {
    RequirePositive(c.max_move, kWorkspace / 2, where, "max_move");
    RequirePositive(c.block_radius, kWorkspace / 4, where, "block_radius");
    RequirePositive(c.block_height, kWorkspace, where, "block_height");
    RequirePositive(c.target_radius, kWorkspace / 2, where, "target_radius");
    RequireRange(c.effector_start.x, 0, kWorkspace, where, "effector_start.x");
    RequireRange(c.effector_start.y, 0, kWorkspace, where, "effector_start.y");
    RequireRange(c.effector_start.z, 0, kWorkspace, where, "effector_start.z");
    RequireRange(c.block_start_x, c.block_radius, kWorkspace - c.block_radius, where, "block_start_x");
    RequireRange(c.block_start_y, c.block_radius, kWorkspace - c.block_radius, where, "block_start_y");
    RequireRange(c.target_x, 0, kWorkspace, where, "target_x");
    RequireRange(c.target_y, 0, kWorkspace, where, "target_y");
    if (c.observation_noise < 0 || c.observation_noise > 20) {
        throw InputError(std::string(where) + ".observation_noise: " + std::to_string(c.observation_noise) +
                         " is outside 0..20");
    }
}

double BlockToTarget(const ClickerSceneConfig& config, const ClickerSceneState& state) {
    return std::hypot(state.block.x - config.target_x, state.block.y - config.target_y);
}

double EffectorToBlock(const ClickerSceneState& state) {
    return std::sqrt((state.effector.x - state.block.x) * (state.effector.x - state.block.x) +
                     (state.effector.y - state.block.y) * (state.effector.y - state.block.y) +
                     (state.effector.z - state.block.z) * (state.effector.z - state.block.z));
}

ClickerVec3 ActionDisplacement(const ClickerSceneConfig& config, const ClickerAction& action) {
    const auto axis = [&](int value) {
        const int v = std::clamp(value, 0, kActionMax);
        return static_cast<double>(v - kActionCentre) / kActionCentre * config.max_move;
    };
    return {axis(action.move[0]), axis(action.move[1]), axis(action.move[2])};
}

ClickerScene::ClickerScene(const ClickerSceneConfig& config) : m_config(config) {
    ValidateClickerSceneConfig(config);
    Reset();
}

void ClickerScene::Reset() {
    m_state.effector = m_config.effector_start;
    m_state.block = {m_config.block_start_x, m_config.block_start_y, m_config.block_height / 2};
}

ClickerObservation ClickerScene::Observe() const {
    ClickerObservation observation;
    const ClickerVec3& e = m_state.effector;
    observation.effector = {Normalise(e.x), Normalise(e.y), Normalise(e.z)};
    // A stream of its own per move, so the noise never depends on who else drew numbers.
    Rng noise = Rng::Derive(m_config.seed, m_moves);
    const int n = m_config.observation_noise;
    const ClickerVec3& b = m_state.block;
    const double bx = b.x + noise.Between(-n, n);
    const double by = b.y + noise.Between(-n, n);
    const double bz = b.z + noise.Between(-n, n);
    observation.block = {Normalise(bx), Normalise(by), Normalise(bz)};
    return observation;
}

void ClickerScene::Move(const ClickerAction& action) {
    const ClickerVec3 d = ActionDisplacement(m_config, action);
    ClickerVec3& e = m_state.effector;
    const ClickerVec3 goal{std::clamp(e.x + d.x, 0.0, kWorkspace), std::clamp(e.y + d.y, 0.0, kWorkspace),
                           std::clamp(e.z + d.z, 0.0, kWorkspace)};
    const ClickerVec3 from = e;
    const double length = std::sqrt((goal.x - from.x) * (goal.x - from.x) + (goal.y - from.y) * (goal.y - from.y) +
                                    (goal.z - from.z) * (goal.z - from.z));
    const int substeps = std::max(1, static_cast<int>(std::ceil(length / kSubstep)));
    for (int i = 1; i <= substeps; ++i) {
        const double t = static_cast<double>(i) / substeps;
        e = {from.x + (goal.x - from.x) * t, from.y + (goal.y - from.y) * t, from.z + (goal.z - from.z) * t};
        PushBlock(goal.x - from.x, goal.y - from.y);
    }
    ++m_moves;
}

void ClickerScene::PushBlock(double along_x, double along_y) {
    ClickerVec3& e = m_state.effector;
    ClickerVec3& b = m_state.block;
    if (e.z >= m_config.block_height) return;
    const double r = m_config.block_radius;
    double dx = b.x - e.x;
    double dy = b.y - e.y;
    double distance = std::hypot(dx, dy);
    if (distance >= r) return;
    if (distance == 0.0) {
        // Centred exactly: push along the move (a vertical move has no x-y direction,
        // so +x, a fixed choice to stay deterministic).
        const double along = std::hypot(along_x, along_y);
        dx = along > 0.0 ? along_x / along : 1.0;
        dy = along > 0.0 ? along_y / along : 0.0;
        distance = 1.0;
    }
    b.x = std::clamp(e.x + dx / distance * r, r, kWorkspace - r);
    b.y = std::clamp(e.y + dy / distance * r, r, kWorkspace - r);
}

}  // namespace gpm
