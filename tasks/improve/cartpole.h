#pragma once
// Cart-pole balancing with the constants and Euler integration of Gym's CartPole-v1,
// seen through the paper's two-number observation (sequence improvement):
//
//   state        x, x_dot, theta, theta_dot (metres, m/s, radians, rad/s)
//   reset        each of the four uniform in [-0.05, 0.05) from a gpm::Rng
//   actions      1 = push left (-10 N), 2 = push right (+10 N); 1-indexed because
//                the paper found a "0" action biased the models
//   termination  |x| > 2.4 or |theta| > 12 degrees (0.20944 rad), or 200 steps
//   reward       +1 for every step taken, the one that ends the episode included
//                (as Gym counts it), so a return is the episode's length, 0..200
//   observation  pole angle and angular velocity as integers 0..100:
//                  angle    [-0.20944, +0.20944] rad -> 0..100
//                  velocity [-3, +3] rad/s           -> 0..100
//                linear, rounded to nearest (halves up), clamped to 0..100. One push
//                changes the velocity by about 0.29 rad/s, about 5 levels, as in the
//                paper's listing ("40 50, 1, 40 54, 2, 41 49").
//
// Step() allocates nothing: a million steps take a few milliseconds.
#include <array>

#include "tasks/core/rng.h"

namespace gpm {

struct CartPoleState {
    double x = 0.0;
    double x_dot = 0.0;
    double theta = 0.0;
    double theta_dot = 0.0;
};

struct CartPoleObservation {
    int angle = 50;
    int velocity = 50;
    bool operator==(const CartPoleObservation&) const = default;
};

class CartPole {
public:
    static constexpr double kGravity = 9.8;
    static constexpr double kMassCart = 1.0;
    static constexpr double kMassPole = 0.1;
    static constexpr double kLength = 0.5;  // half the pole's length, as in Gym
    static constexpr double kForce = 10.0;
    static constexpr double kTau = 0.02;
    static constexpr double kXLimit = 2.4;
    static constexpr double kThetaLimit = 12.0 * 2.0 * 3.14159265358979323846 / 360.0;
    static constexpr double kVelocityRange = 3.0;  // observed angular velocity: +-3 rad/s
    static constexpr int kHorizon = 200;
    static constexpr int kLeft = 1;
    static constexpr int kRight = 2;
    static constexpr int kActionCount = 2;

    CartPole() = default;

    // A new episode: uniform +-0.05 on every state variable, drawn from rng in the
    // order x, x_dot, theta, theta_dot.
    void Reset(Rng& rng);
    // Starts from a given state (tests, replays).
    void ResetTo(const CartPoleState& state);

    // One Euler step with action 1 or 2 (anything else is a programming error:
    // callers decode model answers first). Returns the reward (1), or 0 when the
    // episode had already ended.
    int Step(int action);

    bool Done() const { return m_terminated || m_steps >= kHorizon; }
    // True when the pole fell or the cart left the track (not when time ran out).
    bool Terminated() const { return m_terminated; }
    int Steps() const { return m_steps; }
    int Return() const { return m_return; }
    const CartPoleState& State() const { return m_state; }
    CartPoleObservation Observe() const { return ObserveState(m_state); }

    static CartPoleObservation ObserveState(const CartPoleState& state);
    // The Gym termination test on a state.
    static bool OutOfBounds(const CartPoleState& state);

private:
    CartPoleState m_state;
    int m_steps = 0;
    int m_return = 0;
    bool m_terminated = false;
};

// Maps value in [-range, range] linearly onto 0..100, rounded, clamped.
int NormaliseTo100(double value, double range);

}  // namespace gpm
