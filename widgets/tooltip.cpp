#include "widgets/tooltip.h"

#include <algorithm>
#include <cstdarg>

namespace gpm::widgets {

void Tooltip(const char* format, ...) {
    const float padding = ImGui::GetStyle().WindowPadding.x;
    const float width = std::min(ImGui::GetFontSize() * 32.0f, ImGui::GetIO().DisplaySize.x - 4.0f * padding);
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(std::max(width, ImGui::GetFontSize() * 8.0f));
    va_list args;
    va_start(args, format);
    ImGui::TextV(format, args);
    va_end(args);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
}

}  // namespace gpm::widgets
