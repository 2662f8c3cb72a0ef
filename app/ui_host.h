#pragma once
// Owns what drawing a Workbench needs: an ImGui context, the fonts, and a render
// backend (a window, or offscreen: render::CreateOffscreenBackend). Shared by the GUI,
// `gpm snapshot` and the UI tests, so all three draw exactly the same frames.
#include <memory>
#include <string>

#include <imgui.h>

#include "render/backend.h"
#include "render/fonts.h"

namespace gpm {

class Workbench;

class UiHost {
public:
    // Offscreen frames are deterministic: fixed DeltaTime, no ini file, no cursor blink,
    // no real input (tests inject it through IO()).
    static std::unique_ptr<UiHost> CreateOffscreen(render::Size size, std::string* error);
    static std::unique_ptr<UiHost> CreateWindow(render::Size size, std::string* error);
    ~UiHost();
    UiHost(const UiHost&) = delete;
    UiHost& operator=(const UiHost&) = delete;

    // Runs one frame of `workbench`. Returns false when the window was closed. With
    // draw = false ImGui lays the frame out but nothing reaches GL: snapshots use that
    // for the frames that only let the layout settle.
    bool Frame(Workbench& workbench, bool draw = true);
    // Offscreen: starts again as a host just created (a fresh ImGui context, style,
    // fonts and input), keeping the backend (and its GL context, if any), so that the
    // next image is drawn as by a new host without the cost of a backend (batch export).
    // Returns false and sets *error when the backend cannot; the host is then unusable.
    bool Reset(std::string* error);
    // Reads back the frame just drawn (call before Present).
    render::Image Capture();
    // `workbench` drawn at another size, as a new host of that size would draw it (a
    // fresh ImGui context sharing the fonts, `frames` frames, the last one drawn), into
    // an offscreen framebuffer; the window and its ImGui context are left as they were.
    // An empty image with *error set when the GL cannot.
    render::Image CaptureAt(Workbench& workbench, render::Size size, int frames, std::string* error);
    void Present();

    ImGuiIO& IO();
    render::Backend& Backend() { return *m_backend; }
    // Made on a thread of its own: that thread makes the renderer's device objects
    // and lets go of the backend (a GL context is current on one thread at a time);
    // the thread that joins it uses the host from then on.
    void HandToAnotherThread() {
        m_backend->PrepareDeviceObjects();
        m_backend->ReleaseThread();
    }
    render::FontSet& Fonts() { return *m_fonts; }
    bool IsWindow() const { return m_backend->IsWindow(); }

private:
    UiHost() = default;
    bool Init(render::Size size, bool window, std::string* error);
    // The ImGui context with its settings, style and fonts (Init and Reset).
    void MakeImGuiContext();
    void PrepareOffscreenInput();

    ImGuiContext* m_context = nullptr;
    std::unique_ptr<render::FontSet> m_fonts;
    std::unique_ptr<render::Backend> m_backend;
};

// Colours and spacing of the workbench (dark theme with the ARC palette's contrast).
void ApplyWorkbenchStyle();

}  // namespace gpm
