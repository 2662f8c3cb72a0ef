// Clicker training scene: the action scale, pushing the block, the table's limits
// and the seeded noise of the block's observed position.
#include <doctest/doctest.h>

#include "tasks/core/error.h"
#include "tasks/improve/clicker_scene.h"

using namespace gpm;

namespace {

ClickerSceneConfig Quiet() {
    ClickerSceneConfig config;
    config.observation_noise = 0;
    return config;
}

ClickerAction Act(int x, int y, int z) { return {{x, y, z}}; }

}  // namespace

TEST_CASE("clicker scene: an action moves up to max_move units per axis, 50 is still") {
    const ClickerSceneConfig config;  // max_move 30
    CHECK(ActionDisplacement(config, Act(0, 25, 100)) == ClickerVec3{-30, -15, 30});
    CHECK(ActionDisplacement(config, Act(75, 50, 50)) == ClickerVec3{15, 0, 0});
    CHECK(ActionDisplacement(config, kNoMove) == ClickerVec3{0, 0, 0});
}

TEST_CASE("clicker scene: an episode starts with the end-effector beside the block, the target 110 units away") {
    const ClickerScene scene(Quiet());
    CHECK(scene.State().effector == ClickerVec3{80, 150, 10});
    CHECK(scene.State().block == ClickerVec3{110, 150, 20});  // a 40-unit block: its centre is 20 up
    CHECK(scene.BlockToTarget() == 110.0);
    CHECK(scene.Observe() == ClickerObservation{{80, 150, 10}, {110, 150, 20}});
}

TEST_CASE("clicker scene: moving into the block at table height pushes it along") {
    ClickerScene scene(Quiet());
    // +30 in x: the end-effector meets the block's edge at x 95 and drives it on to
    // x 110, so the block's centre ends 15 units ahead, at 125.
    scene.Move(Act(100, 50, 50));
    CHECK(scene.State().effector == ClickerVec3{110, 150, 10});
    CHECK(scene.State().block == ClickerVec3{125, 150, 20});
    CHECK(scene.BlockToTarget() == 95.0);
    scene.Move(Act(100, 50, 50));
    CHECK(scene.State().block == ClickerVec3{155, 150, 20});
    CHECK(scene.Observe().block == std::array<int, 3>{155, 150, 20});
}

TEST_CASE("clicker scene: a glancing contact pushes the block away from the end-effector") {
    ClickerSceneConfig config = Quiet();
    config.effector_start = {80, 140, 10};  // 10 units off the block's centre line
    ClickerScene scene(config);
    scene.Move(Act(100, 50, 50));
    const ClickerSceneState& state = scene.State();
    CHECK(state.effector == ClickerVec3{110, 140, 10});
    CHECK(state.block.x > 110.0);
    CHECK(state.block.y > 150.0);  // sideways, away from the end-effector
    CHECK(EffectorToBlock({state.effector, {state.block.x, state.block.y, 10}}) == doctest::Approx(15.0));
}

TEST_CASE("clicker scene: above the block's top the end-effector passes over it") {
    ClickerScene scene(Quiet());
    scene.Move(Act(50, 50, 100));  // up 30: z 40, level with the 40-unit block's top
    scene.Move(Act(100, 50, 50));
    scene.Move(Act(100, 50, 50));
    CHECK(scene.State().effector == ClickerVec3{140, 150, 40});
    CHECK(scene.State().block == ClickerVec3{110, 150, 20});
}

TEST_CASE("clicker scene: the end-effector stays in the workspace and above the table; Reset restores the start") {
    ClickerScene scene(Quiet());
    for (int i = 0; i < 4; ++i) scene.Move(Act(0, 100, 0));
    CHECK(scene.State().effector == ClickerVec3{0, 270, 0});
    scene.Reset();
    CHECK(scene.State().effector == ClickerVec3{80, 150, 10});
    CHECK(scene.Moves() == 4);  // the noise stream goes on across resets
}

TEST_CASE("clicker scene: the block's observed position is the true one plus seeded noise of at most 2 units") {
    ClickerSceneConfig config;
    config.seed = 5;
    ClickerScene a(config);
    ClickerScene b(config);
    for (int i = 0; i < 6; ++i) {
        const ClickerObservation seen = a.Observe();
        CHECK(seen == b.Observe());
        CHECK(seen.effector == std::array<int, 3>{80, 150, 10});  // the end-effector is known exactly
        CHECK(std::abs(seen.block[0] - 110) <= 2);
        CHECK(std::abs(seen.block[1] - 150) <= 2);
        CHECK(std::abs(seen.block[2] - 20) <= 2);
        a.Move(kNoMove);
        b.Move(kNoMove);
    }
    // Pinned: seed 5's first draw on every machine.
    CHECK(ClickerScene(config).Observe().block == std::array<int, 3>{111, 150, 22});
}

TEST_CASE("clicker scene: settings out of range are rejected naming the field") {
    ClickerSceneConfig config;
    config.max_move = 0;
    CHECK_THROWS_WITH_AS(ClickerScene{config}, "scene.max_move: 0 must be greater than 0 and at most 150", InputError);
    config = {};
    config.block_start_x = 5;
    CHECK_THROWS_WITH_AS(ValidateClickerSceneConfig(config), "scene.block_start_x: 5 is outside 15..285", InputError);
    config = {};
    config.observation_noise = 30;
    CHECK_THROWS_WITH_AS(ValidateClickerSceneConfig(config), "scene.observation_noise: 30 is outside 0..20",
                         InputError);
}
