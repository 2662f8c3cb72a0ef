#include "render/offscreen_backend.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

namespace gpm::render::detail {

bool OffscreenBackend::StartRenderer(GetProcAddressFn get_proc, std::string* error, const std::string& description_note) {
    m_get_proc = get_proc;
    if (!InitRenderer(get_proc, error)) {
        *error = std::string(m_label) + ": " + *error;
        return false;
    }
    m_renderer_ready = true;
    m_description = DescribeContext() + description_note;
    return true;
}

void OffscreenBackend::ShutdownRendering() {
    if (!m_renderer_ready) return;
    MakeCurrent();
    ShutdownRenderer();
    m_renderer_ready = false;
}

bool OffscreenBackend::NewFrame() {
    MakeCurrent();
    if (m_target.Active()) {
        m_target.NewFrame();
        return true;
    }
    BindFrame();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(m_size.width), static_cast<float>(m_size.height));
    io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
    ImGui_ImplOpenGL3_NewFrame();
    m_frame_started = true;
    return true;
}

void OffscreenBackend::RenderDrawData(ImDrawData* draw_data) {
    MakeCurrent();
    if (m_target.Active()) return m_target.Draw(draw_data);
    BindFrame();
    DrawFrame(draw_data, m_size);
    g_gl.Finish();
}

void OffscreenBackend::ReloadFontTexture() {
    // Before the first frame the renderer has no device objects yet, and creates the
    // font texture along with them.
    if (!m_frame_started) return;
    MakeCurrent();
    ReloadFonts();
}

bool OffscreenBackend::Rebind(ImGuiContext* previous, std::string* error) {
    ImGuiContext* fresh = ImGui::GetCurrentContext();
    MakeCurrent();
    if (m_renderer_ready) {
        ImGui::SetCurrentContext(previous);
        ShutdownRenderer();
        ImGui::SetCurrentContext(fresh);
        m_renderer_ready = false;
    }
    m_frame_started = false;  // the font texture comes with the device objects again
    if (!InitRenderer(m_get_proc, error)) {
        *error = std::string(m_label) + ": " + *error;
        return false;
    }
    m_renderer_ready = true;
    return true;
}

void OffscreenBackend::PrepareDeviceObjects() {
    MakeCurrent();
    ImGui_ImplOpenGL3_CreateDeviceObjects();
    m_frame_started = true;
}

bool OffscreenBackend::BeginTarget(Size size, std::string* error) {
    MakeCurrent();
    return m_target.Begin(m_get_proc, size, error);
}

Image OffscreenBackend::EndTarget() {
    MakeCurrent();
    return m_target.End();
}

}  // namespace gpm::render::detail
