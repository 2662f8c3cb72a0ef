#pragma once
// The simulated table of clicker training: an end-effector (a point) above a table,
// a cylindrical block standing on it, and a round target area the block should be
// pushed into.
//
// Units: the scene is measured on the observation's own scale, so the workspace is
// the cube [0, 300]^3 and normalising a position is rounding it (and clamping it to
// 0..300). The table top is z = 0; the block is a cylinder of radius block_radius and
// height block_height standing on it, so its centre is at z = block_height / 2.
// Default layout (ClickerSceneConfig): each episode starts with the end-effector at
// (80, 150, 10), low and 15 units short of the block's edge, so even random moves
// touch the block often; the block (radius 15, height 40) at (110, 150); the target
// (radius 20) at (220, 150), 110 units along +x.
//
// Action scale: per axis, value a in 0..100 moves the end-effector by
//   (a - 50) / 50 * max_move  units       (default max_move 30:
//   0 -> -30, 25 -> -15, 50 -> 0, 75 -> +15, 100 -> +30)
// The end-effector is clamped to the workspace (it cannot go below the table).
//
// Contact (deterministic, in the x-y plane at table height): a move is walked in
// substeps of at most 1 unit. After each substep, if the end-effector is lower than
// the block's top (z < block_height) and its x-y distance to the block's centre is
// less than block_radius, the block slides away from the end-effector along the line
// between them (along the move when they coincide) until that distance is exactly
// block_radius. The block stays on the table (its centre within [r, 300 - r]); a
// block held at the table's edge does not push back, so the end-effector may enter
// it there. No friction, no rotation, no lifting.
//
// Approximate block position: the observed block (x, y, z) is the true centre plus a
// seeded integer error in [-observation_noise, +observation_noise] per axis, drawn
// from Rng::Derive(seed, moves so far): a pure function of the state, so replaying a
// run's moves gives its observations back.
#include <cstdint>

#include "tasks/improve/clicker_tuple.h"

namespace gpm {

struct ClickerVec3 {
    double x = 0.0, y = 0.0, z = 0.0;
    bool operator==(const ClickerVec3&) const = default;
};

struct ClickerSceneConfig {
    double max_move = 30.0;                 // units moved by action 0 or 100 on an axis
    ClickerVec3 effector_start{80, 150, 10};  // where each episode starts
    double block_start_x = 110.0, block_start_y = 150.0;
    double block_radius = 15.0;
    double block_height = 40.0;
    double target_x = 220.0, target_y = 150.0;
    double target_radius = 20.0;
    int observation_noise = 2;  // units, per axis of the block's observed position
    std::uint64_t seed = 0;     // of the observation noise
    bool operator==(const ClickerSceneConfig&) const = default;
};
// Throws InputError naming `where`.field and the range expected.
void ValidateClickerSceneConfig(const ClickerSceneConfig& config, const char* where = "scene");

// Where things really are (what a person watching sees; the observation is rounded
// and noisy).
struct ClickerSceneState {
    ClickerVec3 effector;
    ClickerVec3 block;  // centre
    bool operator==(const ClickerSceneState&) const = default;
};

// The block's x-y distance from the target's centre, in units.
double BlockToTarget(const ClickerSceneConfig& config, const ClickerSceneState& state);
// The end-effector's distance from the block's centre (3-D), in units.
double EffectorToBlock(const ClickerSceneState& state);
// The displacement an action asks for, in units, before clamping.
ClickerVec3 ActionDisplacement(const ClickerSceneConfig& config, const ClickerAction& action);

class ClickerScene {
public:
    explicit ClickerScene(const ClickerSceneConfig& config);  // validates; starts reset

    const ClickerSceneConfig& Config() const { return m_config; }
    const ClickerSceneState& State() const { return m_state; }
    double BlockToTarget() const { return gpm::BlockToTarget(m_config, m_state); }
    bool BlockInTarget() const { return BlockToTarget() <= m_config.target_radius; }
    // Moves applied since construction, across resets (the noise stream's index).
    std::uint64_t Moves() const { return m_moves; }

    ClickerObservation Observe() const;
    // Applies the action (values outside 0..100 are clamped) with the contact rule.
    void Move(const ClickerAction& action);
    // Back to the start positions; Moves() keeps counting.
    void Reset();

private:
    void PushBlock(double along_x, double along_y);

    ClickerSceneConfig m_config;
    ClickerSceneState m_state;
    std::uint64_t m_moves = 0;
};

}  // namespace gpm
