#pragma once
// A cart and its pole for a CartPole state, in a rectangle: the track with its
// limits (x = +-2.4 m, where an episode ends), the cart at x, the pole at theta (0 =
// upright, positive leaning right) drawn to scale with the cart, and the angle limit
// (+-12 degrees) as a faint wedge. The pole turns orange near its limit and red past
// it. A caption line under the track gives x and the angle.
#include <imgui.h>

namespace gpm::widgets {

struct CartPoleView {
    double x = 0.0;      // metres, the cart's position on the track
    double theta = 0.0;  // radians from upright
    int step = -1;       // shown in the caption when >= 0
    int action = 0;      // the last push: 1 left, 2 right (an arrow on the cart); 0 none
};

struct CartPoleDrawOptions {
    bool caption = true;
};

// The pole angle (radians) an observed angle 0..100 stands for (cartpole.h's scale).
double CartPoleThetaFromObservation(int angle);

// Draws at the cursor in `size` (<= 0 on an axis = the available space); returns
// whether the pointer is over it.
bool DrawCartPole(const char* id, const CartPoleView& view, ImVec2 size, const CartPoleDrawOptions& options = {});

}  // namespace gpm::widgets
