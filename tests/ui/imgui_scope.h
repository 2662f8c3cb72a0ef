#pragma once
// An ImGui context for a test's scope, set up for deterministic frames: fixed time
// step, no .ini or log file.
#include <imgui.h>

namespace gpm::test {

class ImGuiScope {
public:
    ImGuiScope() : m_context(ImGui::CreateContext()) {
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        io.LogFilename = nullptr;
        io.DeltaTime = 1.0f / 60.0f;
    }
    ~ImGuiScope() { ImGui::DestroyContext(m_context); }
    ImGuiScope(const ImGuiScope&) = delete;
    ImGuiScope& operator=(const ImGuiScope&) = delete;

private:
    ImGuiContext* m_context;
};

}  // namespace gpm::test
