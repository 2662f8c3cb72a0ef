#pragma once
// Private to render/: what the two offscreen backends (OSMesa, EGL surfaceless) share,
// everything but making their context and holding their frame. The ImGui OpenGL 3
// renderer's life (its device objects made in the first frame or ahead of it, again
// in a fresh ImGui context), the display size, frames at another size
// (OffscreenTarget) and the calls that make the context current first, so that any
// thread may draw once the one that made the backend has let go (ReleaseThread).
#include <string>

#include "render/backend.h"
#include "render/gl_functions.h"

namespace gpm::render::detail {

class OffscreenBackend : public Backend {
public:
    bool NewFrame() override;
    void RenderDrawData(ImDrawData* draw_data) override;
    void Present() override {}
    void ReloadFontTexture() override;
    bool Rebind(ImGuiContext* previous, std::string* error) override;
    Size FramebufferSize() const override { return m_size; }
    bool IsWindow() const override { return false; }
    std::string ContextDescription() const override { return m_description; }
    void PrepareDeviceObjects() override;
    bool BeginTarget(Size size, std::string* error) override;
    Image EndTarget() override;

protected:
    OffscreenBackend(Size size, const char* label) : m_size(size), m_label(label) {}
    // Call from the derived destructor, with the context still alive.
    void ShutdownRendering();
    // With the context current: the renderer and the description ("" or *error set,
    // prefixed with the label).
    bool StartRenderer(GetProcAddressFn get_proc, std::string* error, const std::string& description_note = "");

    virtual bool MakeCurrent() = 0;
    // Before a frame is drawn: the framebuffer it goes to (OSMesa: the default one).
    virtual void BindFrame() {}

    const Size m_size;

private:
    const char* m_label;  // "OSMesa", "EGL": the start of its errors
    GetProcAddressFn m_get_proc = nullptr;
    bool m_renderer_ready = false;
    bool m_frame_started = false;  // the device objects exist: a rebuilt atlas is uploaded again
    std::string m_description;
    OffscreenTarget m_target;
};

}  // namespace gpm::render::detail
