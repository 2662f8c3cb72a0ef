#pragma once
// The GL entry points of our own code, and the renderer steps both backends share.
// Every pointer comes from the backend's get-proc-address (OSMesaGetProcAddress or
// glfwGetProcAddress), never from the link: see docs/ARCHITECTURE.md, platform facts. The
// ImGui OpenGL 3 renderer gets its own table (imgl3wProcs) from the same function.
//
// One table per process: only one backend exists at a time (see backend.cpp).
#include <string>

#include "render/backend.h"

namespace gpm::render::detail {

using GlProc = void (*)();
using GetProcAddressFn = GlProc (*)(const char* name);

// A few GL 1.x/2.x types and constants, spelled here so that this header does not
// pull in a GL header whose prototypes would invite link-time gl* symbols.
using GLenum = unsigned int;
using GLbitfield = unsigned int;
using GLint = int;
using GLsizei = int;
using GLfloat = float;
using GLubyte = unsigned char;

inline constexpr GLenum kGlNoError = 0;
inline constexpr GLenum kGlColorBufferBit = 0x00004000;
inline constexpr GLenum kGlBack = 0x0405;
inline constexpr GLenum kGlPackAlignment = 0x0D05;
inline constexpr GLenum kGlRgba = 0x1908;
inline constexpr GLenum kGlUnsignedByte = 0x1401;
inline constexpr GLenum kGlVendor = 0x1F00;
inline constexpr GLenum kGlRenderer = 0x1F01;
inline constexpr GLenum kGlVersion = 0x1F02;
inline constexpr GLenum kGlFramebuffer = 0x8D40;
inline constexpr GLenum kGlRenderbuffer = 0x8D41;
inline constexpr GLenum kGlRgba8 = 0x8058;
inline constexpr GLenum kGlColorAttachment0 = 0x8CE0;
inline constexpr GLenum kGlFramebufferComplete = 0x8CD5;
inline constexpr GLenum kGlMaxRenderbufferSize = 0x84E8;

struct GlFunctions {
    void (*Viewport)(GLint x, GLint y, GLsizei width, GLsizei height) = nullptr;
    void (*ClearColor)(GLfloat r, GLfloat g, GLfloat b, GLfloat a) = nullptr;
    void (*Clear)(GLbitfield mask) = nullptr;
    void (*ReadPixels)(GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type,
                       void* pixels) = nullptr;
    void (*ReadBuffer)(GLenum mode) = nullptr;
    void (*Finish)() = nullptr;
    void (*PixelStorei)(GLenum pname, GLint param) = nullptr;
    const GLubyte* (*GetString)(GLenum name) = nullptr;
    GLenum (*GetError)() = nullptr;
    void (*GetIntegerv)(GLenum pname, GLint* data) = nullptr;
    // Framebuffer objects (core since 3.0): OffscreenTarget.
    void (*GenFramebuffers)(GLsizei n, unsigned* ids) = nullptr;
    void (*DeleteFramebuffers)(GLsizei n, const unsigned* ids) = nullptr;
    void (*BindFramebuffer)(GLenum target, unsigned id) = nullptr;
    GLenum (*CheckFramebufferStatus)(GLenum target) = nullptr;
    void (*GenRenderbuffers)(GLsizei n, unsigned* ids) = nullptr;
    void (*DeleteRenderbuffers)(GLsizei n, const unsigned* ids) = nullptr;
    void (*BindRenderbuffer)(GLenum target, unsigned id) = nullptr;
    void (*RenderbufferStorage)(GLenum target, GLenum format, GLsizei width, GLsizei height) = nullptr;
    void (*FramebufferRenderbuffer)(GLenum target, GLenum attachment, GLenum renderbuffer_target, unsigned id) = nullptr;
};

// The table our code calls through; filled by InitRenderer.
extern GlFunctions g_gl;

// Defined in imgui_impl_opengl3_build.cpp: fills imgl3wProcs, the ImGui renderer's
// table. Returns how many entry points the library did not have.
int LoadImGuiGlProcs(GetProcAddressFn get_proc);

// With the backend's context current: loads both tables and initialises the ImGui
// OpenGL 3 renderer with a GLSL version that suits the context. On failure sets
// *error and leaves nothing initialised.
bool InitRenderer(GetProcAddressFn get_proc, std::string* error);
void ShutdownRenderer();

// "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)".
std::string DescribeContext();

// Viewport, clear to kBackground, draw ImGui's data.
void DrawFrame(ImDrawData* draw_data, Size framebuffer);
// Reads the bound read buffer: RGBA8, top row first, alpha 255.
// An image of the frame in `rgba`, GL's rows (bottom first), top first and opaque:
// the OSMesa backend's frame is in its own buffer, so no glReadPixels is needed.
Image ImageFromGlRows(const std::uint8_t* rgba, Size framebuffer);
Image ReadFrame(Size framebuffer);
// DestroyFontsTexture + CreateFontsTexture.
void ReloadFonts();

// Frames at another size than the backend's (the window's File > Export view as PNG at
// a chosen size): drawn by the renderer of the ImGui context current at Begin (a
// context of its own that shares the window's font atlas) into a framebuffer of its
// own. End reads the frame back, removes that renderer and gives the atlas its
// texture back, so that the window draws on as before.
// A colour buffer of our own (RGBA8) to draw into, with a context current: the EGL
// backend's frames (it has no window surface) and OffscreenTarget's.
class Framebuffer {
public:
    // Fails (with *error) for a size the GL cannot draw.
    bool Create(Size size, std::string* error);
    bool Exists() const { return m_framebuffer != 0; }
    Size FrameSize() const { return m_size; }
    void Bind() const;
    Image Read() const;  // binds it, reads it back
    void Delete();       // and binds the default framebuffer again

private:
    unsigned m_framebuffer = 0, m_renderbuffer = 0;
    Size m_size;
};

class OffscreenTarget {
public:
    // With the backend's GL context current.
    bool Begin(GetProcAddressFn get_proc, Size size, std::string* error);
    bool Active() const { return m_frame.Exists(); }
    void NewFrame();
    void Draw(ImDrawData* draw_data);
    Image End();

private:
    Framebuffer m_frame;
    void* m_atlas_texture = nullptr;
};


// dlsym into a typed slot; false when the library lacks the symbol.
template <typename Fn>
bool LibrarySymbol(void* library, const char* name, Fn* slot);

// One backend at a time per process: the GL tables above are global.
bool ClaimBackendSlot(std::string* error);
void ReleaseBackendSlot();

}  // namespace gpm::render::detail

#include <dlfcn.h>

template <typename Fn>
bool gpm::render::detail::LibrarySymbol(void* library, const char* name, Fn* slot) {
    *slot = reinterpret_cast<Fn>(dlsym(library, name));
    return *slot != nullptr;
}
