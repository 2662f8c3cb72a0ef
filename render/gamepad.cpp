#include "render/gamepad.h"

#include <cstring>

#include <GLFW/glfw3.h>
#include <imgui.h>

namespace gpm::render {

GamepadButtons PollGamepadButtons() {
    GamepadButtons out;
    // The GLFW backend names itself here; offscreen there is no GLFW (and glfwInit
    // was never called, so no GLFW function may be).
    const char* platform = ImGui::GetCurrentContext() ? ImGui::GetIO().BackendPlatformName : nullptr;
    if (!platform || std::strcmp(platform, "imgui_impl_glfw") != 0) return out;
    out.available = true;
    for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid) {
        if (!glfwJoystickIsGamepad(jid)) continue;
        ++out.connected;
        GLFWgamepadstate state;
        if (!glfwGetGamepadState(jid, &state)) continue;
        for (unsigned char button : state.buttons) out.any_down |= button == GLFW_PRESS;
    }
    return out;
}

}  // namespace gpm::render
