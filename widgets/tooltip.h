#pragma once
// ImGui::SetTooltip with its lines wrapped: a tooltip never grows wider than about 32
// characters of the font (or the window), so ImGui can keep it on screen (it moves a
// tooltip that fits; one wider than the window would run off its edge).
#include <imgui.h>

namespace gpm::widgets {

void Tooltip(const char* format, ...) IM_FMTARGS(1);

}  // namespace gpm::widgets
