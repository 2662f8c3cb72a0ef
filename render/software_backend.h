#pragma once
// Offscreen frames drawn on the CPU by render/software_raster.h: no GL library is
// opened, so a snapshot costs neither Mesa's and LLVM's load nor their memory.
#include <memory>
#include <string>

#include "render/backend.h"

namespace gpm::render::detail {

std::unique_ptr<Backend> CreateSoftwareBackend(Size size, std::string* error);

}  // namespace gpm::render::detail
