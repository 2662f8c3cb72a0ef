// The ARC view's navigator items: the loaded tasks with a filter box, solved/failed
// marks, prompt token counts against the model's context, and a sweep over the
// tasks shown.
#include <algorithm>
#include <cstdio>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/models/context_budget.h"
#include "app/ui/text.h"
#include "app/views/arc/arc_panels.h"
#include "app/views/arc/arc_view.h"
#include "app/ui/colours.h"
#include "app/ui/symbols.h"
#include "tasks/core/number_text.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {
namespace {

using ui::kGreen;
using ui::kRed;
const ImVec4 kGrey(0.55f, 0.55f, 0.55f, 1.0f);
const ImVec4 kOverColour(0.95f, 0.55f, 0.25f, 1.0f);

// One line under the task count: how many prompts do not fit, or why there are no counts.
void DrawBudgetLine(ArcView& arc, ViewHost& host) {
    const TaskBudget& budget = arc.Budget();
    const TokenViewSettings& t = arc.State().tokens;
    const ModelSettings& m = host.PanelModel();
    if (!budget.Error().empty()) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextColored(kRed, "no token counts: %s", budget.Error().c_str());
        ImGui::PopTextWrapPos();
    } else if (!budget.Ready()) {
        ImGui::TextDisabled("counting prompt tokens (%s)...", t.encoding.c_str());
    } else {
        const int over = budget.OverCount();
        const std::string limits = WithCommas(m.context) + " context, " + WithCommas(m.reserve) + " answer";
        if (over > 0) ImGui::TextColored(kOverColour, "%d over budget: %s", over, limits.c_str());
        else ImGui::TextDisabled("all fit: %s", limits.c_str());
        if (ImGui::IsItemHovered())
            widgets::Tooltip("Prompt tokens per task (%s, every example, first test input) against the context\n"
                              "length with room left for the answer; set both in the model panel.\n"
                              "Filter \"over\" or \"fits\" to list them.", budget.Counted().encoding.c_str());
    }
}

bool NotSent(const ArcTaskResult& r) {
    return std::any_of(r.tests.begin(), r.tests.end(), [](const ArcTestResult& t) { return t.completion.finish_reason == kOverContext; });
}

void DrawMark(const ArcTaskResult* r) {
    if (!r) ImGui::TextColored(kGrey, "%s", symbols::kNotRun);
    else if (NotSent(*r)) ImGui::TextColored(kOverColour, "%s", symbols::kWarning);  // over the budget: never asked
    else if (std::any_of(r->tests.begin(), r->tests.end(), [](const ArcTestResult& t) { return t.completion.server_truncated; }))
        ImGui::TextColored(kRed, "%s", symbols::kWarning);  // truncated by the server: neither right nor wrong
    else if (!r->Scored()) ImGui::TextColored(kGrey, "%s", symbols::kUnscored);
    else if (r->Solved()) ImGui::TextColored(kGreen, "%s", symbols::kSolved);
    else ImGui::TextColored(kRed, "%s", symbols::kFailed);
}

// Which run the marks and counts are from, and a menu to show another.
void DrawRunLine(ArcView& arc, ViewHost& host) {
    const ArcShownRun& run = arc.ShownRun();
    std::string label = "marks: no run";
    if (!run.run.id.empty()) {
        label = "marks: run " + run.run.id + ", " + run.run.model;
        if (run.run.item_count > 0)
            label += ", " + std::to_string(run.Answered()) + " of " + std::to_string(run.run.item_count) + " answered";
    }
    ImGui::SetNextItemWidth(-1);
    const bool open = ImGui::BeginCombo("##run", label.c_str(), ImGuiComboFlags_HeightLarge);
    widgets::RecordItem("nav/run");
    if (!open && ImGui::IsItemHovered())
        widgets::Tooltip("The ticks and crosses, the counts and the solved/failed filters come from this run\n"
                          "alone (the experiment store keeps every run); choose another to compare.");
    if (!open) return;
    auto& runs = arc.Panels().runs;
    if (ImGui::IsWindowAppearing()) runs = arc.RunsHere(host);  // the combo just opened
    if (ImGui::Selectable("no run (clear the marks)", run.run.id.empty()))
        if (const std::string error = arc.ShowRun(host, ""); !error.empty()) host.SetError(error);
    for (const RunListing& listing : runs) {
        const std::string item = listing.run.id + "  " + listing.run.model + "  " + std::to_string(listing.stats.done) +
                                 "/" + std::to_string(listing.run.item_count) + ", " + std::to_string(listing.stats.solved) +
                                 " solved, " + listing.run.status;
        if (ImGui::Selectable(item.c_str(), listing.run.id == run.run.id))
            if (const std::string error = arc.ShowRun(host, listing.run.id); !error.empty()) host.SetError(error);
    }
    if (runs.empty()) ImGui::TextDisabled("no ARC run over %s in the store yet", arc.Source().label.c_str());
    ImGui::EndCombo();
}

}  // namespace

void DrawArcNavigator(ArcView& arc, ViewHost& host) {
    ArcViewState& s = arc.State();
    ImGui::TextDisabled("ARC TASKS");
    ImGui::SameLine();
    ImGui::TextDisabled("(%s)", arc.Source().label.c_str());
    if (ImGui::IsItemHovered()) widgets::Tooltip("%s", arc.Source().path.c_str());
    ImGui::SetNextItemWidth(-1);
    ImGui::InputTextWithHint("##filter", arc.BudgetShown() ? "filter: id, split, solved, failed, over" : "filter: id, split, solved, failed", &s.filter);
    widgets::RecordItem("nav/filter");

    const std::vector<int> shown = arc.FilteredTasks();
    int solved = 0, failed = 0, truncated = 0, not_sent = 0;
    for (int index : shown) {
        if (const ArcTaskResult* r = arc.RunResultFor(arc.Source().set.tasks[static_cast<size_t>(index)].id)) {
            if (std::any_of(r->tests.begin(), r->tests.end(), [](const ArcTestResult& t) { return t.completion.server_truncated; }))
                ++truncated;  // counted apart: not a wrong answer
            else if (NotSent(*r)) ++not_sent;
            else if (r->Solved()) ++solved;
            else if (r->Scored()) ++failed;
        }
    }
    DrawRunLine(arc, host);
    ImGui::TextDisabled("%zu of %zu tasks", shown.size(), arc.Source().set.tasks.size());
    if (solved + failed > 0) {
        ImGui::SameLine();
        ImGui::TextColored(kGreen, "%s %d", symbols::kSolved, solved);
        ImGui::SameLine();
        ImGui::TextColored(kRed, "%s %d", symbols::kFailed, failed);
    }
    if (not_sent > 0) {
        ImGui::SameLine();
        ImGui::TextColored(kOverColour, "%s %d not sent", symbols::kWarning, not_sent);
        if (ImGui::IsItemHovered())
            widgets::Tooltip("Their prompts leave less than the answer room in the model's context: they were\n"
                              "stored as not sent (over_context), neither right nor wrong.");
    }
    if (truncated > 0) {
        ImGui::SameLine();
        ImGui::TextColored(kRed, "%s %d truncated", symbols::kWarning, truncated);
        if (ImGui::IsItemHovered())
            widgets::Tooltip("The server read fewer prompt tokens than these prompts have (it cut them to fit its\n"
                              "context): their answers are neither right nor wrong. Give the server a larger context.");
    }
    const bool budget = arc.BudgetShown();
    if (budget) DrawBudgetLine(arc, host);
    if (!arc.Source().set.errors.empty()) {
        ImGui::TextColored(kRed, "%s %zu files skipped", symbols::kWarning, arc.Source().set.errors.size());
        if (ImGui::IsItemHovered()) {
            ImGui::BeginTooltip();
            for (size_t i = 0; i < arc.Source().set.errors.size() && i < 20; ++i)
                ImGui::TextUnformatted(arc.Source().set.errors[i].c_str());
            ImGui::EndTooltip();
        }
    }

    if (const auto progress = arc.Progress()) {
        ImGui::ProgressBar(progress->fraction, ImVec2(-70, 0), progress->label.c_str());
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) arc.CancelJob();
        widgets::RecordItem("nav/cancel");
    } else {
        char label[64];
        std::snprintf(label, sizeof label, "Evaluate %zu shown", shown.size());
        if (ImGui::Button(label, ImVec2(-1, 0))) arc.StartEvaluateFiltered(host);
        widgets::RecordItem("nav/evaluate");
        if (ImGui::IsItemHovered())
            widgets::Tooltip("Run %s on every task shown (Ctrl+E), storing each answer in the experiment store;\nEsc cancels, Run > Resume the last ARC run continues", host.PanelModel().name.c_str());
    }

    ImGui::BeginChild("##tasks", ImVec2(0, 0), false);
    if (arc.Panels().scroll_to_selected) {
        // The clipper never submits rows out of view, so scroll by arithmetic.
        const auto it = std::find(shown.begin(), shown.end(), arc.SelectedTaskIndex());
        if (it != shown.end()) {
            const float row_h = ImGui::GetTextLineHeightWithSpacing();
            const float y = static_cast<float>(it - shown.begin()) * row_h;
            const float view_h = ImGui::GetWindowHeight();
            if (y < ImGui::GetScrollY() || y + row_h > ImGui::GetScrollY() + view_h)
                ImGui::SetScrollY(std::max(0.0f, y - view_h * 0.4f));
        }
        arc.Panels().scroll_to_selected = false;
    }
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(shown.size()));
    while (clipper.Step()) {
        for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
            const int index = shown[static_cast<size_t>(row)];
            const ArcTask& task = arc.Source().set.tasks[static_cast<size_t>(index)];
            ImGui::PushID(index);
            DrawMark(arc.RunResultFor(task.id));
            ImGui::SameLine();
            const bool selected = index == arc.SelectedTaskIndex();
            // A long file name is cut before the token count and the split at the right.
            const float right_w = (task.split.empty() ? 0.0f : ImGui::CalcTextSize("train").x + 8.0f) +
                                  (budget ? ImGui::CalcTextSize("00,000").x + 8.0f : 0.0f);
            const std::string id_shown = ui::FitText(task.id, ImGui::GetContentRegionAvail().x - right_w);
            if (ImGui::Selectable((id_shown + "##task").c_str(), selected)) {
                arc.SelectTask(index);
                arc.Panels().scroll_to_selected = false;  // it was clicked, so it is in view
            }
            widgets::RecordItem("nav/task/" + task.id);
            if (id_shown != task.id && ImGui::IsItemHovered()) widgets::Tooltip("%s", task.id.c_str());
            const float split_w = task.split.empty() ? 0.0f : ImGui::CalcTextSize("train").x + 8.0f;
            if (budget) {
                if (const auto tokens = arc.Budget().Tokens(static_cast<size_t>(index)); tokens && *tokens >= 0) {
                    const std::string count = WithCommas(*tokens);
                    ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - split_w - ImGui::CalcTextSize(count.c_str()).x);
                    if (arc.Budget().Over(static_cast<size_t>(index))) ImGui::TextColored(kOverColour, "%s", count.c_str());
                    else ImGui::TextDisabled("%s", count.c_str());
                    if (ImGui::IsItemHovered())
                        widgets::Tooltip("%s prompt tokens (%s, first test input)%s", count.c_str(),
                                          arc.Budget().Counted().encoding.c_str(),
                                          arc.Budget().Over(static_cast<size_t>(index)) ? ": too long for the context with room for the answer" : "");
                }
            }
            if (!task.split.empty()) {
                ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - ImGui::CalcTextSize("train").x);
                ImGui::TextDisabled("%s", task.split == "training" ? "train" : "eval");
            }
            ImGui::PopID();
        }
    }
    ImGui::EndChild();
}

}  // namespace gpm
