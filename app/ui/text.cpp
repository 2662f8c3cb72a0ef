#include "app/ui/text.h"

#include "app/view_host.h"

namespace gpm::ui {

void MonoText(const ViewHost& host, std::string_view text, bool wrap) {
    if (host.Fonts().mono) ImGui::PushFont(host.Fonts().mono);
    if (wrap) ImGui::PushTextWrapPos(0);
    ImGui::TextUnformatted(text.data(), text.data() + text.size());
    if (wrap) ImGui::PopTextWrapPos();
    if (host.Fonts().mono) ImGui::PopFont();
}

void WrappedText(const ImVec4& colour, std::string_view text) {
    // TextWrapped wraps at the pushed position, else at the window's edge.
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%.*s", static_cast<int>(text.size()), text.data());
    ImGui::PopStyleColor();
}

}  // namespace gpm::ui

namespace gpm::ui {

bool CopyButton(ViewHost& host, const std::string& text, const std::string& what, const char* label) {
    const bool clicked = ImGui::SmallButton(label);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Copy %s to the clipboard", what.c_str());
    if (!clicked) return false;
    ImGui::SetClipboardText(text.c_str());
    host.SetStatus("copied " + what + " to the clipboard: " + std::to_string(text.size()) + " characters");
    return true;
}

}  // namespace gpm::ui
