// Frames in a window through GLFW. GLFW opens libGL itself; our GL tables are filled
// from glfwGetProcAddress, so nothing is linked against libGL (docs/ARCHITECTURE.md).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <atomic>
#include <cstdlib>
#include <mutex>

#include "render/backend.h"
#include "render/gl_functions.h"

namespace gpm::render {
namespace {

// True while a window backend holds GLFW initialised.
std::atomic<bool> g_glfw_in_use{false};

std::string GlfwErrorText(const char* what) {
    const char* description = nullptr;
    glfwGetError(&description);
    return std::string(what) + (description ? std::string(": ") + description : std::string());
}

class GlfwBackend final : public Backend {
public:
    ~GlfwBackend() override {
        if (m_window) glfwMakeContextCurrent(m_window);
        if (m_renderer_ready) detail::ShutdownRenderer();
        if (m_platform_ready && ImGui::GetCurrentContext() && ImGui::GetIO().BackendPlatformUserData)
            ImGui_ImplGlfw_Shutdown();
        if (m_window) glfwDestroyWindow(m_window);
        glfwTerminate();
        g_glfw_in_use = false;
        detail::ReleaseBackendSlot();
    }

    // Called with the backend slot claimed and GLFW initialised; the destructor
    // gives both back.
    static std::unique_ptr<GlfwBackend> Create(Size size, const std::string& title, std::string* error) {
        std::unique_ptr<GlfwBackend> backend(new GlfwBackend());
        if (!backend->Init(size, title, error)) return nullptr;
        return backend;
    }

    const char* Name() const override { return "glfw"; }

    bool NewFrame() override {
        if (m_target.Active()) {
            glfwMakeContextCurrent(m_window);
            m_target.NewFrame();
            return true;
        }
        glfwPollEvents();
        if (glfwWindowShouldClose(m_window)) return false;
        glfwMakeContextCurrent(m_window);
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        m_frame_started = true;
        return true;
    }

    void RenderDrawData(ImDrawData* draw_data) override {
        glfwMakeContextCurrent(m_window);
        if (m_target.Active()) return m_target.Draw(draw_data);
        detail::DrawFrame(draw_data, FramebufferSize());
    }

    bool BeginTarget(Size size, std::string* error) override {
        glfwMakeContextCurrent(m_window);
        return m_target.Begin(glfwGetProcAddress, size, error);
    }

    Image EndTarget() override {
        glfwMakeContextCurrent(m_window);
        return m_target.End();
    }

    Image Capture() override {
        glfwMakeContextCurrent(m_window);
        detail::g_gl.ReadBuffer(detail::kGlBack);
        return detail::ReadFrame(FramebufferSize());
    }

    void Present() override { glfwSwapBuffers(m_window); }

    void ReloadFontTexture() override {
        if (!m_frame_started) return;  // the first NewFrame creates the texture
        glfwMakeContextCurrent(m_window);
        detail::ReloadFonts();
    }

    Size FramebufferSize() const override {
        Size size{0, 0};
        glfwGetFramebufferSize(m_window, &size.width, &size.height);
        return size;
    }

    bool IsWindow() const override { return true; }
    std::string ContextDescription() const override { return m_description; }

private:
    GlfwBackend() = default;

    bool Init(Size size, const std::string& title, std::string* error) {
        // 3.3 core, forward compatible (what macOS would insist on, and what Mesa
        // gives under Xvfb); if the driver refuses, whatever it offers by default.
        glfwDefaultWindowHints();
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        m_window = glfwCreateWindow(size.width, size.height, title.c_str(), nullptr, nullptr);
        if (!m_window) {
            glfwDefaultWindowHints();
            m_window = glfwCreateWindow(size.width, size.height, title.c_str(), nullptr, nullptr);
        }
        if (!m_window) {
            *error = GlfwErrorText("GLFW could not open a window with an OpenGL 3 context");
            return false;
        }
        glfwMakeContextCurrent(m_window);
        glfwSwapInterval(1);
        if (!detail::InitRenderer(glfwGetProcAddress, error)) {
            *error = "GLFW: " + *error;
            return false;
        }
        m_renderer_ready = true;
        if (!ImGui_ImplGlfw_InitForOpenGL(m_window, true)) {
            *error = "the ImGui GLFW binding failed to initialise";
            return false;
        }
        m_platform_ready = true;
        m_description = detail::DescribeContext();
        return true;
    }

    GLFWwindow* m_window = nullptr;
    bool m_renderer_ready = false;
    bool m_platform_ready = false;
    bool m_frame_started = false;
    std::string m_description;
    detail::OffscreenTarget m_target;
};

bool DisplayVariableSet() {
    const char* x11 = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    return (x11 && *x11) || (wayland && *wayland);
}

}  // namespace

std::unique_ptr<Backend> CreateWindowBackend(Size size, const std::string& title, std::string* error) {
    std::string scratch;
    if (!error) error = &scratch;
    if (size.width <= 0 || size.height <= 0) {
        *error = "window size " + std::to_string(size.width) + "x" + std::to_string(size.height) + " is empty";
        return nullptr;
    }
    if (!ImGui::GetCurrentContext()) {
        *error = "create the ImGui context before the render backend";
        return nullptr;
    }
    if (!detail::ClaimBackendSlot(error)) return nullptr;
    glfwGetError(nullptr);  // forget errors of earlier attempts
    if (!glfwInit()) {
        *error = GlfwErrorText("GLFW could not initialise (no display?)");
        detail::ReleaseBackendSlot();
        return nullptr;
    }
    g_glfw_in_use = true;
    return GlfwBackend::Create(size, title, error);
}

bool WindowSystemAvailable() {
    static std::mutex mutex;
    static int cached = -1;
    std::lock_guard<std::mutex> lock(mutex);
    if (cached < 0) {
        if (!DisplayVariableSet()) {
            cached = 0;
        } else if (g_glfw_in_use) {
            cached = 1;
        } else {
            // A failed glfwInit cleans up after itself; a successful one is undone so
            // that no window backend finds GLFW already half set up.
            cached = glfwInit() ? 1 : 0;
            if (cached) glfwTerminate();
        }
    }
    return cached == 1;
}

}  // namespace gpm::render
