// Which offscreen backend draws (GPM_OFFSCREEN), and what each checks before it is made.
#include <imgui.h>

#include <cstdlib>

#include "render/backend.h"
#include "render/egl_backend.h"
#include "render/offscreen_checks.h"
#include "render/osmesa_backend.h"
#include "render/software_backend.h"

namespace gpm::render {
namespace {

std::string ChosenOffscreen() {
    const char* chosen = std::getenv("GPM_OFFSCREEN");
    return chosen ? chosen : "";
}

}  // namespace

bool OffscreenIsSoftware() {
    const std::string wanted = ChosenOffscreen();
    return wanted.empty() || wanted == "software";
}

std::unique_ptr<Backend> CreateOffscreenBackend(Size size, std::string* error) {
    std::string scratch;
    if (!error) error = &scratch;
    if (OffscreenIsSoftware()) return detail::CreateSoftwareBackend(size, error);
    const std::string wanted = ChosenOffscreen();
    if (wanted == "osmesa") return detail::CreateOsMesaBackend(size, detail::kOsMesaLibrary, error);
    if (wanted == "egl") return detail::CreateEglBackend(size, detail::kEglLibrary, error);
    *error = "GPM_OFFSCREEN=" + wanted + ": expected software, osmesa or egl";
    return nullptr;
}

namespace detail {

bool CanCreateOffscreen(Size size, std::string* error) {
    if (size.width <= 0 || size.height <= 0 || size.width > kMaxOffscreenSide || size.height > kMaxOffscreenSide) {
        *error = "offscreen size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                 " is outside 1.." + std::to_string(kMaxOffscreenSide);
        return false;
    }
    if (!ImGui::GetCurrentContext()) {
        *error = "create the ImGui context before the render backend";
        return false;
    }
    return true;
}

}  // namespace detail
}  // namespace gpm::render
