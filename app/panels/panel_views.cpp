// The list of views at the top of the navigator; a click shows that view.
#include <imgui.h>

#include "app/panels/panels.h"
#include "app/workbench.h"
#include "widgets/item_registry.h"

namespace gpm {

void DrawViewList(Workbench& wb) {
    AppState& s = wb.State();
    const View* active = wb.ActiveView();
    // In a short window the list would leave the view's own navigator one row: one
    // line with a menu instead.
    const float list_h = ImGui::GetTextLineHeightWithSpacing() * static_cast<float>(wb.Views().size() + 2);
    if (ImGui::GetContentRegionAvail().y < 2.2f * list_h) {
        ImGui::AlignTextToFramePadding();
        ImGui::TextDisabled("VIEW");
        ImGui::SameLine();
        ImGui::SetNextItemWidth(-1);
        if (ImGui::BeginCombo("##view", active ? active->Title().c_str() : "", ImGuiComboFlags_HeightLarge)) {
            for (const auto& view : wb.Views()) {
                if (ImGui::Selectable(view->Title().c_str(), view.get() == active)) s.view = view->Name();
                widgets::RecordItem("nav/view/" + view->Name());
            }
            ImGui::EndCombo();
        }
        widgets::RecordItem("nav/views");
        ImGui::Separator();
        return;
    }
    ImGui::TextDisabled("VIEWS");
    for (const auto& view : wb.Views()) {
        if (ImGui::Selectable(view->Title().c_str(), view.get() == active)) s.view = view->Name();
        widgets::RecordItem("nav/view/" + view->Name());
    }
    ImGui::Separator();
}

}  // namespace gpm
