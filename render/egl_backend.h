#pragma once
// Private to render/ and its tests: the EGL surfaceless backend with the library name
// as a parameter (see osmesa_backend.h).
#include <memory>
#include <string>

#include "render/backend.h"

namespace gpm::render::detail {

inline constexpr const char* kEglLibrary = "libEGL.so.1";

std::unique_ptr<Backend> CreateEglBackend(Size size, const char* library, std::string* error);

}  // namespace gpm::render::detail
