#include "render/gl_functions.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>

namespace gpm::render::detail {

GlFunctions g_gl;

namespace {

std::atomic<bool> g_backend_alive{false};

template <typename Fn>
bool Load(GetProcAddressFn get_proc, const char* name, Fn* slot, std::string* missing) {
    GlProc proc = get_proc(name);
    *slot = reinterpret_cast<Fn>(proc);
    if (!proc) {
        if (!missing->empty()) *missing += ", ";
        *missing += name;
    }
    return proc != nullptr;
}

const char* GlString(GLenum name) {
    const GLubyte* text = g_gl.GetString ? g_gl.GetString(name) : nullptr;
    return text ? reinterpret_cast<const char*>(text) : "";
}

// GL version as major*100 + minor*10, from the version string: "4.5 (Core Profile) ...".
int GlVersionNumber() {
    int major = 0;
    int minor = 0;
    if (std::sscanf(GlString(kGlVersion), "%d.%d", &major, &minor) != 2) return 0;
    return major * 100 + minor * 10;
}

}  // namespace

bool InitRenderer(GetProcAddressFn get_proc, std::string* error) {
    std::string missing;
    GlFunctions table;
    Load(get_proc, "glViewport", &table.Viewport, &missing);
    Load(get_proc, "glClearColor", &table.ClearColor, &missing);
    Load(get_proc, "glClear", &table.Clear, &missing);
    Load(get_proc, "glReadPixels", &table.ReadPixels, &missing);
    Load(get_proc, "glReadBuffer", &table.ReadBuffer, &missing);
    Load(get_proc, "glFinish", &table.Finish, &missing);
    Load(get_proc, "glPixelStorei", &table.PixelStorei, &missing);
    Load(get_proc, "glGetString", &table.GetString, &missing);
    Load(get_proc, "glGetError", &table.GetError, &missing);
    Load(get_proc, "glGetIntegerv", &table.GetIntegerv, &missing);
    Load(get_proc, "glGenFramebuffers", &table.GenFramebuffers, &missing);
    Load(get_proc, "glDeleteFramebuffers", &table.DeleteFramebuffers, &missing);
    Load(get_proc, "glBindFramebuffer", &table.BindFramebuffer, &missing);
    Load(get_proc, "glCheckFramebufferStatus", &table.CheckFramebufferStatus, &missing);
    Load(get_proc, "glGenRenderbuffers", &table.GenRenderbuffers, &missing);
    Load(get_proc, "glDeleteRenderbuffers", &table.DeleteRenderbuffers, &missing);
    Load(get_proc, "glBindRenderbuffer", &table.BindRenderbuffer, &missing);
    Load(get_proc, "glRenderbufferStorage", &table.RenderbufferStorage, &missing);
    Load(get_proc, "glFramebufferRenderbuffer", &table.FramebufferRenderbuffer, &missing);
    if (!missing.empty()) {
        *error = "the GL library lacks " + missing;
        return false;
    }
    g_gl = table;

    const int version = GlVersionNumber();
    if (version < 300) {
        *error = std::string("OpenGL 3.0 or newer is needed; the context is \"") + GlString(kGlVersion) + "\"";
        return false;
    }
    // glBindSampler and glDrawElementsBaseVertex may be absent before 3.3 / 3.2; the
    // renderer only calls them on versions that have them.
    if (const int absent = LoadImGuiGlProcs(get_proc); absent > 0 && version >= 330) {
        *error = std::to_string(absent) + " OpenGL entry points the ImGui renderer needs are missing from \"" +
                 GlString(kGlVersion) + "\"";
        return false;
    }
    // "#version 150" suits 3.2+ core and compatibility profiles alike; older 3.x
    // contexts get the renderer's 1.30 shaders.
    const char* glsl = version >= 320 ? "#version 150" : "#version 130";
    if (!ImGui_ImplOpenGL3_Init(glsl)) {
        *error = "the ImGui OpenGL 3 renderer failed to initialise";
        return false;
    }
    return true;
}

void ShutdownRenderer() {
    // The ImGui context should outlive the backend; if it did not, the GL objects go
    // with the GL context and there is nothing left to unbind.
    if (ImGui::GetCurrentContext() && ImGui::GetIO().BackendRendererUserData) ImGui_ImplOpenGL3_Shutdown();
}

std::string DescribeContext() {
    return std::string(GlString(kGlVersion)) + ", " + GlString(kGlRenderer);
}

void DrawFrame(ImDrawData* draw_data, Size framebuffer) {
    g_gl.Viewport(0, 0, framebuffer.width, framebuffer.height);
    g_gl.ClearColor(kBackground.r / 255.0f, kBackground.g / 255.0f, kBackground.b / 255.0f, 1.0f);
    g_gl.Clear(kGlColorBufferBit);
    if (draw_data) ImGui_ImplOpenGL3_RenderDrawData(draw_data);
}

Image ReadFrame(Size framebuffer) {
    Image image;
    image.width = std::max(framebuffer.width, 0);
    image.height = std::max(framebuffer.height, 0);
    const std::size_t row = static_cast<std::size_t>(image.width) * 4;
    image.rgba.resize(row * static_cast<std::size_t>(image.height));
    if (image.rgba.empty()) return image;

    g_gl.PixelStorei(kGlPackAlignment, 1);
    g_gl.ReadPixels(0, 0, image.width, image.height, kGlRgba, kGlUnsignedByte, image.rgba.data());

    // GL's first row is the bottom one.
    std::vector<std::uint8_t> scratch(row);
    for (int top = 0, bottom = image.height - 1; top < bottom; ++top, --bottom) {
        std::uint8_t* a = image.rgba.data() + row * static_cast<std::size_t>(top);
        std::uint8_t* b = image.rgba.data() + row * static_cast<std::size_t>(bottom);
        std::memcpy(scratch.data(), a, row);
        std::memcpy(a, b, row);
        std::memcpy(b, scratch.data(), row);
    }
    // The renderer blends alpha like colour, so window interiors keep alpha < 255.
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
}

Image ImageFromGlRows(const std::uint8_t* rgba, Size framebuffer) {
    Image image;
    image.width = std::max(framebuffer.width, 0);
    image.height = std::max(framebuffer.height, 0);
    const std::size_t row = static_cast<std::size_t>(image.width) * 4;
    image.rgba.resize(row * static_cast<std::size_t>(image.height));
    for (int y = 0; y < image.height; ++y) {
        std::uint8_t* dst = image.rgba.data() + row * static_cast<std::size_t>(y);
        std::memcpy(dst, rgba + row * static_cast<std::size_t>(image.height - 1 - y), row);
        for (std::size_t i = 3; i < row; i += 4) dst[i] = 255;  // alpha blended like colour: see ReadFrame
    }
    return image;
}

void ReloadFonts() {
    ImGui_ImplOpenGL3_DestroyFontsTexture();
    ImGui_ImplOpenGL3_CreateFontsTexture();
}

bool ClaimBackendSlot(std::string* error) {
    bool expected = false;
    if (!g_backend_alive.compare_exchange_strong(expected, true)) {
        *error = "a render backend already exists in this process; destroy it first";
        return false;
    }
    return true;
}

void ReleaseBackendSlot() {
    g_backend_alive = false;
}

// ---- our own framebuffers ---------------------------------------------------------------

bool Framebuffer::Create(Size size, std::string* error) {
    GLint largest = 0;
    g_gl.GetIntegerv(kGlMaxRenderbufferSize, &largest);
    if (size.width < 1 || size.height < 1 || size.width > largest || size.height > largest) {
        *error = "the size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                 " is outside what this GL draws offscreen (1.." + std::to_string(largest) + " a side)";
        return false;
    }
    g_gl.GenFramebuffers(1, &m_framebuffer);
    g_gl.GenRenderbuffers(1, &m_renderbuffer);
    g_gl.BindRenderbuffer(kGlRenderbuffer, m_renderbuffer);
    g_gl.RenderbufferStorage(kGlRenderbuffer, kGlRgba8, size.width, size.height);
    g_gl.BindFramebuffer(kGlFramebuffer, m_framebuffer);
    g_gl.FramebufferRenderbuffer(kGlFramebuffer, kGlColorAttachment0, kGlRenderbuffer, m_renderbuffer);
    m_size = size;
    if (g_gl.CheckFramebufferStatus(kGlFramebuffer) != kGlFramebufferComplete) {
        *error = "the GL cannot draw a " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                 " frame offscreen (out of memory?)";
        Delete();
        return false;
    }
    return true;
}

void Framebuffer::Bind() const { g_gl.BindFramebuffer(kGlFramebuffer, m_framebuffer); }

Image Framebuffer::Read() const {
    Bind();
    g_gl.ReadBuffer(kGlColorAttachment0);
    return ReadFrame(m_size);
}

void Framebuffer::Delete() {
    g_gl.BindFramebuffer(kGlFramebuffer, 0);
    if (m_framebuffer) g_gl.DeleteFramebuffers(1, &m_framebuffer);
    if (m_renderbuffer) g_gl.DeleteRenderbuffers(1, &m_renderbuffer);
    m_framebuffer = m_renderbuffer = 0;
}

// ---- frames at another size -----------------------------------------------------------

bool OffscreenTarget::Begin(GetProcAddressFn get_proc, Size size, std::string* error) {
    if (Active()) {
        *error = "an export at another size is already being drawn";
        return false;
    }
    m_atlas_texture = ImGui::GetIO().Fonts->TexID;
    if (!InitRenderer(get_proc, error)) {
        ImGui::GetIO().Fonts->SetTexID(m_atlas_texture);
        return false;
    }
    if (!m_frame.Create(size, error)) {
        ShutdownRenderer();
        ImGui::GetIO().Fonts->SetTexID(m_atlas_texture);
        return false;
    }
    return true;
}

void OffscreenTarget::NewFrame() {
    m_frame.Bind();
    ImGui_ImplOpenGL3_NewFrame();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(m_frame.FrameSize().width), static_cast<float>(m_frame.FrameSize().height));
    io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
}

void OffscreenTarget::Draw(ImDrawData* draw_data) {
    m_frame.Bind();
    DrawFrame(draw_data, m_frame.FrameSize());
    g_gl.Finish();
}

Image OffscreenTarget::End() {
    Image image = m_frame.Read();
    m_frame.Delete();
    ShutdownRenderer();
    ImGui::GetIO().Fonts->SetTexID(m_atlas_texture);
    return image;
}

}  // namespace gpm::render::detail
