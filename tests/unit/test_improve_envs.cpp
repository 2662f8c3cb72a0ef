// The sequence-improvement environments: CartPole's dynamics against steps worked
// out by hand from Gym's equations, its limits and observation; Grid moves, walls
// and returns; Marker in Cup's expert, cut copies and returns.
#include <doctest/doctest.h>

#include "tasks/core/rng.h"
#include "tasks/improve/cartpole.h"
#include "tasks/improve/grid_world.h"
#include "tasks/improve/marker_in_cup.h"

using namespace gpm;

TEST_CASE("improve: a CartPole push right from rest, worked out by hand") {
    // force 10, total mass 1.1: temp = 10/1.1 = 100/11; theta_acc = -temp /
    // (0.5 * (4/3 - 0.1/1.1)) = -600/41; x_acc = 100/11 + 0.05 * 600/41 / 1.1 = 4400/451.
    // Euler: positions move with the old (zero) velocities, velocities by tau * acc.
    CartPole pole;
    pole.ResetTo({});
    CHECK(pole.Step(CartPole::kRight) == 1);
    const CartPoleState& s = pole.State();
    CHECK(s.x == 0.0);
    CHECK(s.theta == 0.0);
    CHECK(s.x_dot == doctest::Approx(88.0 / 451.0).epsilon(1e-12));   // 0.195122
    CHECK(s.theta_dot == doctest::Approx(-12.0 / 41.0).epsilon(1e-12));  // -0.292683
    // Angle 0 is level 50; -0.2927 rad/s is (3 - 0.2927) / 6 * 100 = 45.1 -> 45.
    CHECK(pole.Observe() == CartPoleObservation{50, 45});
    CHECK(pole.Return() == 1);
    CHECK_FALSE(pole.Done());
}

TEST_CASE("improve: a CartPole push left from a tilted, moving state") {
    CartPole pole;
    pole.ResetTo({0.01, -0.02, 0.03, 0.04});
    pole.Step(CartPole::kLeft);
    const CartPoleState& s = pole.State();
    CHECK(s.x == doctest::Approx(0.0096));
    CHECK(s.x_dot == doctest::Approx(-0.215539017));
    CHECK(s.theta == doctest::Approx(0.0308));
    CHECK(s.theta_dot == doctest::Approx(0.341995224));
    CHECK(pole.Observe() == CartPoleObservation{57, 56});
}

TEST_CASE("improve: CartPole ends past 12 degrees or 2.4 m, and at 200 steps") {
    CartPole pole;
    pole.ResetTo({0.0, 0.0, 0.2094, 0.0});  // just inside 12 degrees
    CHECK_FALSE(pole.Done());
    pole.Step(CartPole::kLeft);              // the pole keeps its angle this step...
    CHECK_FALSE(pole.Done());
    pole.Step(CartPole::kLeft);              // ...and pulled left, falls past 0.2094 rad
    CHECK(pole.Terminated());
    CHECK(pole.Return() == 2);
    CHECK(pole.Step(CartPole::kRight) == 0);  // nothing happens after the end
    CHECK(pole.Return() == 2);

    pole.ResetTo({2.39, 1.0, 0.0, 0.0});
    pole.Step(CartPole::kRight);             // x = 2.41
    CHECK(pole.Terminated());
    CHECK(CartPole::OutOfBounds({-2.41, 0, 0, 0}));
    CHECK_FALSE(CartPole::OutOfBounds({2.4, 0, -0.2, 0}));

    // Pushing the way the pole falls keeps it up for the whole horizon.
    pole.ResetTo({});
    for (int i = 0; i < 300 && !pole.Done(); ++i) {
        const CartPoleState& s = pole.State();
        pole.Step(s.theta + 0.5 * s.theta_dot > 0 ? CartPole::kRight : CartPole::kLeft);
    }
    CHECK_FALSE(pole.Terminated());
    CHECK(pole.Steps() == 200);
    CHECK(pole.Return() == 200);
}

TEST_CASE("improve: CartPole observations are clamped to 0..100") {
    CHECK(CartPole::ObserveState({0, 0, -CartPole::kThetaLimit, -3.0}) == CartPoleObservation{0, 0});
    CHECK(CartPole::ObserveState({0, 0, CartPole::kThetaLimit, 3.0}) == CartPoleObservation{100, 100});
    CHECK(CartPole::ObserveState({0, 0, 0.5, 7.0}) == CartPoleObservation{100, 100});
    CHECK(CartPole::ObserveState({0, 0, -0.5, -7.0}) == CartPoleObservation{0, 0});
    CHECK(NormaliseTo100(0.03, 3.0) == 51);   // 50.5 rounds up
    CHECK(NormaliseTo100(-0.03, 3.0) == 50);  // 49.5 rounds up too
}

TEST_CASE("improve: a CartPole reset draws each variable in +-0.05 from the seed") {
    Rng a(7), b(7);
    CartPole p, q;
    p.Reset(a);
    q.Reset(b);
    CHECK(p.State().theta == q.State().theta);
    for (const double v : {p.State().x, p.State().x_dot, p.State().theta, p.State().theta_dot}) {
        CHECK(v >= -0.05);
        CHECK(v < 0.05);
    }
}

TEST_CASE("improve: Grid moves right, up (+y), left, down, waits, and walls block") {
    GridWorld grid({8, 8});
    CHECK(grid.Position() == GridPosition{4, 4});
    grid.Step(GridWorld::kRight);
    CHECK(grid.Position() == GridPosition{5, 4});
    grid.Step(GridWorld::kUp);
    CHECK(grid.Position() == GridPosition{5, 5});
    grid.Step(GridWorld::kLeft);
    CHECK(grid.Position() == GridPosition{4, 5});
    grid.Step(GridWorld::kDown);
    CHECK(grid.Position() == GridPosition{4, 4});
    grid.Step(GridWorld::kNoOp);
    CHECK(grid.Position() == GridPosition{4, 4});
    for (int i = 0; i < 6; ++i) grid.Step(GridWorld::kRight);  // the wall at x = 8 stops it
    CHECK(grid.Position() == GridPosition{8, 4});
    CHECK(grid.Steps() == 11);
    for (int i = 0; i < 20; ++i) grid.Step(GridWorld::kUp);
    CHECK(grid.Done());
    CHECK(grid.Steps() == 20);
    CHECK(grid.Position() == GridPosition{8, 8});  // 9 ups were left of the 20 steps
    CHECK(grid.Return() == 100);
}

TEST_CASE("improve: a Grid return is 100 - 10 x the Euclidean distance, rounded") {
    CHECK(GridReturn({4, 4}, {4, 4}) == 100);
    CHECK(GridReturn({4, 4}, {7, 4}) == 70);
    CHECK(GridReturn({4, 4}, {5, 6}) == 78);  // sqrt 5 = 2.236
    CHECK(GridReturn({0, 0}, {8, 8}) == -13);  // 11.31
    CHECK(GridReturn({1, 0}, {8, 5}) == 14);   // sqrt 74 = 8.602
}

TEST_CASE("improve: a random Grid goal is never the start") {
    Rng rng(1);
    for (int i = 0; i < 500; ++i) {
        const GridPosition goal = GridWorld::RandomGoal(rng);
        CHECK(goal.x >= 0);
        CHECK(goal.x <= 8);
        CHECK(goal.y >= 0);
        CHECK(goal.y <= 8);
        CHECK_FALSE(goal == GridWorld::kStart);
    }
}

TEST_CASE("improve: Marker in Cup's expert scores 100, its cut copies 70-90") {
    const MarkerInCup task(MarkerGoals()[0]);
    const Trajectory expert = task.Expert();
    CHECK(expert.dims == 3);
    CHECK(expert.StateCount() == 50);
    CHECK(expert.State(0)[0] == 104);
    CHECK(expert.State(1)[0] == 104);  // a smooth start: the first steps barely move
    CHECK(expert.State(49)[0] == 118);
    CHECK(expert.State(49)[1] == 78);
    CHECK(expert.State(49)[2] == 109);
    CHECK(task.Return(expert) == 100);

    const auto context = task.CutContext();
    REQUIRE(context.size() == 4);
    std::vector<int> returns;
    for (const auto& c : context) {
        CHECK(c.trajectory.StateCount() == 50);
        CHECK(c.ret >= 70);
        CHECK(c.ret <= 90);
        returns.push_back(c.ret);
    }
    CHECK(returns[0] == 73);
    CHECK(returns[1] == 77);
    CHECK(returns[2] == 80);  // 81 before the cut point is rounded to integers
    CHECK(returns[3] == 86);
    // A cut copy stays at its cut point for the rest of the 50 states.
    const Trajectory& half = context[1].trajectory;
    CHECK(half.State(30)[0] == half.State(49)[0]);
    // Never moving scores the offset's floor, 70.
    CHECK(task.ReturnAt(kMarkerStart) == 70);
    for (const auto& goal : MarkerGoals()) {
        const MarkerInCup other(goal);
        CHECK(other.Return(other.Expert()) == 100);
        for (const auto& c : other.CutContext()) {
            CHECK(c.ret >= 70);
            CHECK(c.ret <= 90);
        }
    }
}
