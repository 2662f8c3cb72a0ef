#include "app/ui/text.h"

#include "app/view_host.h"
#include "widgets/tooltip.h"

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

namespace {

std::string FitLine(const std::string& text, float room) {
    if (ImGui::CalcTextSize(text.c_str()).x <= room) return text;
    const std::string ellipsis = "\u2026";
    std::string cut = text;
    while (!cut.empty() && ImGui::CalcTextSize((cut + ellipsis).c_str()).x > room) {
        cut.pop_back();
        while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80) cut.pop_back();
    }
    return cut.empty() ? std::string() : cut + ellipsis;
}

}  // namespace

std::string FitText(const std::string& text, float room) {
    std::string out;
    size_t start = 0;
    for (;;) {
        const size_t end = text.find('\n', start);
        out += FitLine(text.substr(start, end == std::string::npos ? std::string::npos : end - start), room);
        if (end == std::string::npos) return out;
        out += '\n';
        start = end + 1;
    }
}

bool FittedSelectable(const std::string& label, const std::string& id, bool selected, ImGuiSelectableFlags flags) {
    const std::string shown = FitText(label, ImGui::GetContentRegionAvail().x);
    const bool clicked = ImGui::Selectable((shown + "##" + id).c_str(), selected, flags);
    if (shown != label && ImGui::IsItemHovered()) widgets::Tooltip("%s", label.c_str());
    return clicked;
}

}  // namespace gpm::ui

namespace gpm::ui {

bool CopyButton(ViewHost& host, const std::string& text, const std::string& what, const char* label) {
    const bool clicked = ImGui::SmallButton(label);
    if (ImGui::IsItemHovered()) widgets::Tooltip("Copy %s to the clipboard", what.c_str());
    if (!clicked) return false;
    ImGui::SetClipboardText(text.c_str());
    host.SetStatus("copied " + what + " to the clipboard: " + std::to_string(text.size()) + " characters");
    return true;
}

}  // namespace gpm::ui
