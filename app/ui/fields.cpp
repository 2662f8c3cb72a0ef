#include "app/ui/fields.h"

#include <algorithm>
#include <vector>

#include <imgui.h>

#include "app/view_host.h"
#include "tasks/model/builtin_models.h"
#include "widgets/item_registry.h"

namespace gpm::ui {

float LabelColumn() { return std::min(118.0f, std::max(70.0f, ImGui::GetContentRegionAvail().x * 0.42f)); }

void FieldLabel(const char* label) {
    // A label wider than the column pushes its field right rather than under it.
    const float column = std::max(LabelColumn(), ImGui::CalcTextSize(label).x + ImGui::GetStyle().WindowPadding.x + 6.0f);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(label);
    ImGui::SameLine(column);
    ImGui::SetNextItemWidth(-1);
}

bool NumberField(const char* label, double& value, double step, const char* format) {
    FieldLabel(label);
    ImGui::PushID(label);
    const bool changed = ImGui::InputDouble("##v", &value, step, step * 10.0, format);
    ImGui::PopID();
    return changed;
}

bool IntField(const char* label, int& value, int lo, int hi) {
    FieldLabel(label);
    ImGui::PushID(label);
    const bool changed = ImGui::InputInt("##v", &value);
    widgets::RecordItem(std::string("field/") + label);  // for tests: its + button is at the right end
    ImGui::PopID();
    value = std::clamp(value, lo, hi);
    return changed;
}

bool ModelPicker(ViewHost& host, const char* id, std::string& model) {
    bool changed = false;
    ImGui::PushID(id);
    FieldLabel("model");
    if (ImGui::BeginCombo("##model", model.c_str())) {
        // The built-ins and the server model set up in the model panel.
        std::vector<std::string> names = host.ModelNames();
        if (std::find(names.begin(), names.end(), model) == names.end()) names.push_back(model);
        for (const std::string& name : names) {
            if (ImGui::Selectable(name.c_str(), name == model)) {
                model = name;
                changed = true;
            }
        }
        ImGui::EndCombo();
    }
    widgets::RecordItem(std::string(id) + "/model");
    ImGui::PopID();
    if (IsBuiltinModelName(model)) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("A built-in baseline, not a language model: it runs in process%s.",
                            model == "builtin:sinefit" ? " and fits a sinusoid to the context by least squares" : "");
        ImGui::PopTextWrapPos();
    }
    return changed;
}

}  // namespace gpm::ui
