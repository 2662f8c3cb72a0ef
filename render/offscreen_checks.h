#pragma once
// Private to render/: what every offscreen backend checks before it is made.
#include <string>

#include "render/backend.h"

namespace gpm::render::detail {

// The size (1..16384 a side) and an ImGui context to bind to.
inline constexpr int kMaxOffscreenSide = 16384;
bool CanCreateOffscreen(Size size, std::string* error);

}  // namespace gpm::render::detail
