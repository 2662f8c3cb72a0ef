#include "tasks/improve/cartpole.h"

#include <cmath>

namespace gpm {

int NormaliseTo100(double value, double range) {
    const double level = std::floor((value + range) / (2.0 * range) * 100.0 + 0.5);
    if (!(level > 0.0)) return 0;  // also NaN
    if (level > 100.0) return 100;
    return static_cast<int>(level);
}

void CartPole::Reset(Rng& rng) {
    auto draw = [&] { return rng.Unit() * 0.1 - 0.05; };
    CartPoleState s;
    s.x = draw();
    s.x_dot = draw();
    s.theta = draw();
    s.theta_dot = draw();
    ResetTo(s);
}

void CartPole::ResetTo(const CartPoleState& state) {
    m_state = state;
    m_steps = 0;
    m_return = 0;
    m_terminated = false;
}

int CartPole::Step(int action) {
    if (Done()) return 0;
    constexpr double kTotalMass = kMassCart + kMassPole;
    constexpr double kPoleMassLength = kMassPole * kLength;
    const double force = action == kRight ? kForce : -kForce;
    CartPoleState& s = m_state;
    const double cos_theta = std::cos(s.theta);
    const double sin_theta = std::sin(s.theta);
    const double temp = (force + kPoleMassLength * s.theta_dot * s.theta_dot * sin_theta) / kTotalMass;
    const double theta_acc = (kGravity * sin_theta - cos_theta * temp) /
                             (kLength * (4.0 / 3.0 - kMassPole * cos_theta * cos_theta / kTotalMass));
    const double x_acc = temp - kPoleMassLength * theta_acc * cos_theta / kTotalMass;
    // Gym's "euler" integrator: positions move with the old velocities.
    s.x += kTau * s.x_dot;
    s.x_dot += kTau * x_acc;
    s.theta += kTau * s.theta_dot;
    s.theta_dot += kTau * theta_acc;
    ++m_steps;
    ++m_return;
    m_terminated = OutOfBounds(s);
    return 1;
}

bool CartPole::OutOfBounds(const CartPoleState& s) {
    return s.x < -kXLimit || s.x > kXLimit || s.theta < -kThetaLimit || s.theta > kThetaLimit;
}

CartPoleObservation CartPole::ObserveState(const CartPoleState& state) {
    return {NormaliseTo100(state.theta, kThetaLimit), NormaliseTo100(state.theta_dot, kVelocityRange)};
}

}  // namespace gpm
