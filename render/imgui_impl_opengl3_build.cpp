// The ImGui OpenGL 3 renderer, compiled from the source Debian ships as documentation
// (libimgui.a has a copy, but its loader takes entry points from libGL, which is wrong
// under OSMesa: docs/ARCHITECTURE.md, platform facts). Here the stripped gl3w loader that comes
// with it is filled from the backend's own get-proc-address instead. Because this
// object defines every ImGui_ImplOpenGL3_* and imgl3w* symbol, the archive's
// imgui_impl_opengl3.o is never pulled into a link.
#include "render/gl_functions.h"

#include <cstring>

#define IMGL3W_IMPL
#include <imgui_impl_opengl3_loader.h>
#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM
#include "imgui_impl_opengl3.cpp"  // compiles cleanly with our warning flags

namespace gpm::render::detail {

// Not imgl3wInit2: in 1.86's loader, GL3WProcs::ptr has 53 slots for 54 names, so its
// loop writes glViewport through ptr[53] (undefined behaviour; UBSan reports it). The
// named struct covers all 54 in the same order, so we fill that storage instead.
static_assert(sizeof(imgl3wProcs.gl) == sizeof(GL3WglProc) * ARRAY_SIZE(proc_names),
              "the loader's proc names and its function table disagree");

int LoadImGuiGlProcs(GetProcAddressFn get_proc) {
    int missing = 0;
    auto* table = reinterpret_cast<unsigned char*>(&imgl3wProcs.gl);
    for (std::size_t i = 0; i < ARRAY_SIZE(proc_names); ++i) {
        GL3WglProc proc = get_proc(proc_names[i]);
        if (!proc) ++missing;
        std::memcpy(table + i * sizeof(GL3WglProc), &proc, sizeof(proc));
    }
    return missing;
}

}  // namespace gpm::render::detail
