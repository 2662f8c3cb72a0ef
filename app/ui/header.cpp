#include "app/ui/header.h"

#include <algorithm>

#include <imgui.h>

#include "app/ui/text.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm::ui {

void HeaderLine(const std::string& title, const std::string& detail, float reserve) {
    const float right = ImGui::GetCursorPosX() + ImGui::GetContentRegionAvail().x - reserve - 12.0f;
    const std::string shown_title = FitText(title, right - ImGui::GetCursorPosX());
    ImGui::TextUnformatted(shown_title.empty() ? " " : shown_title.c_str());
    if (ImGui::IsItemHovered() && shown_title != title) widgets::Tooltip("%s", title.c_str());
    if (detail.empty() || shown_title != title) return;
    ImGui::SameLine();
    const std::string text = FitText(detail, right - ImGui::GetCursorPosX());
    if (text.empty()) return;
    ImGui::TextDisabled("%s", text.c_str());
    if (ImGui::IsItemHovered() && text != detail) widgets::Tooltip("%s", detail.c_str());
}

bool RunButton(const char* record_as, bool running, bool* cancel, const char* label) {
    const float w = std::max(110.0f, ImGui::CalcTextSize(label).x + 16.0f);
    // Beside the header when it fits, else on a line of its own.
    const float after_header = ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x + ImGui::GetScrollX() +
                               ImGui::GetStyle().ItemSpacing.x;
    const float x = ImGui::GetWindowContentRegionMax().x - w;
    if (after_header <= x) ImGui::SameLine(x);
    bool run = false;
    if (running) {
        if (ImGui::Button("Cancel", ImVec2(w, 0)) && cancel) *cancel = true;
    } else {
        run = ImGui::Button(label, ImVec2(w, 0));
    }
    widgets::RecordItem(record_as);
    return run;
}

// ---- [trial table] ----------------------------------------------------------------------
}  // namespace gpm::ui
