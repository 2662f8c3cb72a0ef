#pragma once
// Gamepad buttons for the clicker view, through GLFW's gamepad input
// (glfwGetGamepadState). Only render/ touches GLFW: views call this once a frame.
// Offscreen (snapshots, tests) there is no GLFW window and so no gamepad:
// `available` is false and nothing is polled.
namespace gpm::render {

struct GamepadButtons {
    bool available = false;  // a GLFW window exists, so gamepads can be polled
    int connected = 0;       // joysticks GLFW recognises as gamepads
    bool any_down = false;   // any button of any of them is held
};

GamepadButtons PollGamepadButtons();

}  // namespace gpm::render
