// The inspector: how the prompt is made (format and separators, alphabet, which
// examples in which order) and which model answers it.
#include <algorithm>
#include <cstdio>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/views/arc/arc_panels.h"
#include "app/views/arc/arc_view.h"
#include "app/ui/colours.h"
#include "app/ui/symbols.h"
#include "tasks/core/rng.h"
#include "tasks/model/builtin_identity.h"
#include "tasks/prompt/grid_format.h"
#include "widgets/arc_palette.h"
#include "widgets/context_list.h"
#include "widgets/glyph_check.h"
#include "widgets/grid_view.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"
#include "widgets/file_browser.h"

namespace gpm {
namespace {

using ui::kRed;
using ui::kAmber;

// Separators written so that spaces and newlines are visible.
std::string Visible(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else out += c;
    }
    return out + "\"";
}

void FormatSection(ArcView& arc, ViewHost& host) {
    ArcViewState& s = arc.State();
    const GridFormat* current = FindGridFormat(s.format);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##format", s.format.c_str())) {
        for (const GridFormat& f : GridFormats()) {
            if (ImGui::Selectable(f.name.c_str(), f.name == s.format)) s.format = f.name;
            if (ImGui::IsItemHovered()) widgets::Tooltip("%s", f.description.c_str());
        }
        ImGui::EndCombo();
    }
    widgets::RecordItem("inspector/format");
    if (!current) return;
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("%s", current->description.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::BeginTable("##separators", 2, ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg)) {
        const std::pair<const char*, const std::string*> rows[] = {
            {"cell prefix", &current->cell_prefix},         {"between cells", &current->cell_separator},
            {"between rows", &current->row_separator},      {"input label", &current->input_label},
            {"output label", &current->output_label},       {"between examples", &current->example_separator}};
        for (const auto& [name, value] : rows) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextDisabled("%s", name);
            ImGui::TableNextColumn();
            if (host.Fonts().mono) ImGui::PushFont(host.Fonts().mono);
            ImGui::TextUnformatted(Visible(*value).c_str());
            if (host.Fonts().mono) ImGui::PopFont();
        }
        ImGui::EndTable();
    }
}

// Presets, a random alphabet from a seed, and alphabet files (JSON or one token per line).
void AlphabetPresets(ArcView& arc, ViewHost& host) {
    int& random_seed = arc.Panels().random_alphabet_seed;
    std::string& file_path = arc.Panels().alphabet_file;
    const auto apply = [&](const std::string& spec) {
        if (std::string error = arc.ApplyAlphabetSpec(spec); !error.empty()) arc.Panels().alphabet_error = error;
        else host.SetStatus("alphabet: " + spec);
    };
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 7.0f);
    if (ImGui::BeginCombo("##preset", "preset")) {
        for (const char* preset : {"digits", "spaced-digits", "letters", "paper"})
            if (ImGui::Selectable(preset)) apply(preset);
        ImGui::EndCombo();
    }
    widgets::RecordItem("inspector/alphabet_preset");
    if (ImGui::IsItemHovered()) widgets::Tooltip("paper: the paper's words {0: offence, 1: Subject, ..., 9: Chromebook}");
    ImGui::SameLine();
    if (ImGui::Button("Random")) apply("random:" + std::to_string(random_seed));
    widgets::RecordItem("inspector/alphabet_random");
    if (ImGui::IsItemHovered()) widgets::Tooltip("Ten words of the dictionary drawn with this seed (the same on every machine)");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputInt("##random_seed", &random_seed)) random_seed = std::max(0, random_seed);
    widgets::RecordItem("inspector/alphabet_seed");

    // The path on a line of its own (paths are long), its buttons under it.
    ImGui::SetNextItemWidth(-1);
    ImGui::InputTextWithHint("##alphabet_file", "alphabet file (.json or .txt)", &file_path);
    widgets::RecordItem("inspector/alphabet_file");
    if (widgets::BrowseButton("alphabet", file_path, {.extensions = {".json", ".txt"}})) apply(file_path);
    ImGui::SameLine();
    if (ImGui::Button("Load")) apply(file_path.empty() ? std::string("(no file name)") : file_path);
    widgets::RecordItem("inspector/alphabet_load");
    ImGui::SameLine();
    if (ImGui::Button("Save")) {
        if (std::string error = arc.SaveAlphabet(file_path); !error.empty()) arc.Panels().alphabet_error = error;
        else host.SetStatus("alphabet saved to " + file_path);
    }
    widgets::RecordItem("inspector/alphabet_save");
}

void AlphabetSection(ArcView& arc, ViewHost& host) {
    const Alphabet alphabet = arc.CurrentAlphabet();
    if (arc.Panels().alphabet_edit.size() != static_cast<size_t>(alphabet.Size())) arc.Panels().alphabet_edit = alphabet.Tokens();
    // With the token view on: what each symbol costs in this prompt.
    const ArcMergeMarks* marks = arc.CurrentMergeMarks();
    const bool costs = marks && marks->symbols.size() == static_cast<size_t>(alphabet.Size());
    if (ImGui::BeginTable("##alphabet", costs ? 4 : 3, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) {
        ImGui::TableSetupColumn("symbol", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("token", ImGuiTableColumnFlags_WidthStretch);
        if (costs) ImGui::TableSetupColumn("cost", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed);
        for (int i = 0; i < alphabet.Size(); ++i) {
            ImGui::PushID(i);
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            const ImVec2 p = ImGui::GetCursorScreenPos();
            const float side = ImGui::GetFrameHeight() - 4.0f;
            ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(p.x, p.y + 2), ImVec2(p.x + side, p.y + 2 + side),
                                                      widgets::ArcColour(i));
            ImGui::Dummy(ImVec2(side, ImGui::GetFrameHeight()));
            ImGui::SameLine();
            ImGui::AlignTextToFramePadding();
            ImGui::Text("%d", i);
            if (ImGui::IsItemHovered()) widgets::Tooltip("%s", widgets::ArcColourName(i));
            ImGui::TableNextColumn();
            ImGui::SetNextItemWidth(-1);
            std::string& buffer = arc.Panels().alphabet_edit[static_cast<size_t>(i)];
            if (ImGui::InputText("##token", &buffer)) {
                if (std::string error = arc.SetToken(i, buffer); !error.empty()) arc.Panels().alphabet_error = error;
                else arc.Panels().alphabet_error.clear();
            }
            widgets::RecordItem("inspector/token/" + std::to_string(i));
            if (costs) {
                ImGui::TableNextColumn();
                const auto& cost = marks->symbols[static_cast<size_t>(i)];
                if (cost.cells == 0) {
                    ImGui::TextDisabled("-");
                    if (ImGui::IsItemHovered()) widgets::Tooltip("not in this prompt");
                } else if (cost.flagged == 0) {
                    ImGui::TextDisabled("1 tok");
                    if (ImGui::IsItemHovered()) widgets::Tooltip("one token for each of its %d cells (%s)", cost.cells, marks->encoding.c_str());
                } else {
                    ImGui::TextColored(kAmber, cost.max_tokens > 1 ? "%d tok" : "joins", cost.max_tokens);
                    if (ImGui::IsItemHovered())
                        widgets::Tooltip("%d of its %d cells share a token with other cells or take several tokens\n"
                                          "(up to %d) under %s: the model does not see this symbol on its own",
                                          cost.flagged, cost.cells, cost.max_tokens, marks->encoding.c_str());
                }
            }
            ImGui::TableNextColumn();
            const std::string undrawable = widgets::UndrawableMessage(buffer);
            if (!undrawable.empty()) {
                ImGui::TextColored(kAmber, "%s", symbols::kWarning);
                if (ImGui::IsItemHovered()) widgets::Tooltip("%s", undrawable.c_str());
            } else {
                ImGui::TextDisabled(" ");
            }
            ImGui::PopID();
        }
        ImGui::EndTable();
    }
    if (!arc.Panels().alphabet_error.empty()) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextColored(kRed, "%s; the previous alphabet is kept", arc.Panels().alphabet_error.c_str());
        ImGui::PopTextWrapPos();
    }
    // What the format thinks of the alphabet: separators inside tokens, prefixes.
    for (const AlphabetIssue& issue : arc.AlphabetIssues()) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextColored(issue.severity == AlphabetSeverity::Refused ? kRed : kAmber, "%s %s", symbols::kWarning,
                           issue.message.c_str());
        ImGui::PopTextWrapPos();
    }
    AlphabetPresets(arc, host);
}

// The train pairs as rows of the context-ordering editor: drag to reorder, untick to
// leave one out, sort by the output's size or shuffle (seeded, so a session can say
// how it came about). An order is stored as ExampleSlots; back to "file order, all
// in" is stored as no order at all.
void ExamplesSection(ArcView& arc) {
    const ArcTask* task = arc.SelectedTask();
    if (!task) return;
    ArcViewState& s = arc.State();
    std::vector<ExampleSlot> slots = s.order;
    if (slots.empty())
        for (int i = 0; i < static_cast<int>(task->train.size()); ++i) slots.push_back({i, true});
    const Alphabet alphabet = arc.CurrentAlphabet();
    const GridFormat* format = FindGridFormat(s.format);
    auto cells = [&](int index) {
        const Grid& out = *task->train[static_cast<size_t>(index)].output;
        return out.rows * out.cols;
    };

    // Token estimates per train pair, made again only when the task, format or
    // alphabet changed (a 30x30 task's pairs are thousands of characters each).
    ArcPanelState& panels = arc.Panels();
    std::string key = task->id + '\n' + s.format;
    for (const std::string& t : alphabet.Tokens()) key += '\n' + t;
    if (panels.example_tokens_key != key) {
        panels.example_tokens.clear();
        for (const ArcPair& pair : task->train)
            panels.example_tokens.push_back(format ? ApproximateTokenCount(EncodeGrid(pair.input, *format, alphabet) +
                                                                           EncodeGrid(*pair.output, *format, alphabet))
                                                   : 0);
        panels.example_tokens_key = key;
    }
    std::vector<widgets::ContextEntry> entries;
    bool natural = true, ascending = true, descending = true;
    for (size_t i = 0; i < slots.size(); ++i) {
        const ExampleSlot& slot = slots[i];
        const ArcPair& pair = task->train[static_cast<size_t>(slot.index)];
        widgets::ContextEntry e;
        e.id = slot.index;
        e.label = "#" + std::to_string(slot.index + 1);
        e.value = cells(slot.index);
        e.length = pair.output->rows;
        e.tokens = panels.example_tokens[static_cast<size_t>(slot.index)];
        e.included = slot.included;
        entries.push_back(e);
        natural = natural && slot.index == static_cast<int>(i) && slot.included;
        if (i > 0) {
            ascending = ascending && cells(slots[i - 1].index) <= cells(slot.index);
            descending = descending && cells(slots[i - 1].index) >= cells(slot.index);
        }
    }
    widgets::GridViewOptions grid_options;
    grid_options.alphabet = &alphabet;
    grid_options.borders = false;
    grid_options.interactive = false;  // a press on the picture drags the row
    const float row_h = 30.0f;
    const ImVec2 box(row_h * 1.4f, row_h - 2.0f);
    const float arrow_w = ImGui::CalcTextSize(symbols::kArrow).x + ImGui::GetStyle().ItemSpacing.x * 2.0f;

    widgets::ContextListOptions options;
    options.value_name = "cells";
    options.length_name = "rows";
    options.show_labels_toggle = false;
    options.row_height = row_h;
    options.ordering = natural ? "file order" : ascending ? "ascending" : descending ? "descending" : "custom";
    options.preview_width = box.x * 2.0f + arrow_w;
    options.preview = [&](int index, ImVec2) {
        const ArcPair& pair = task->train[static_cast<size_t>(index)];
        widgets::DrawGrid("pin", pair.input, box, grid_options);
        ImGui::SameLine();
        ImGui::TextDisabled("%s", symbols::kArrow);
        ImGui::SameLine();
        widgets::DrawGrid("pout", *pair.output, box, grid_options);
    };
    const widgets::ContextEdit edit = widgets::ContextList("examples", entries, panels.examples, options);

    if (edit.order) {
        std::vector<ExampleSlot> moved;
        for (int id : *edit.order)
            for (const ExampleSlot& slot : slots)
                if (slot.index == id) moved.push_back(slot);
        slots = moved;
    }
    if (edit.toggled)
        for (ExampleSlot& slot : slots)
            if (slot.index == *edit.toggled) slot.included = edit.included;
    if (edit.sort == widgets::ContextSort::Ascending || edit.sort == widgets::ContextSort::Descending) {
        const bool up = edit.sort == widgets::ContextSort::Ascending;
        std::stable_sort(slots.begin(), slots.end(), [&](const ExampleSlot& a, const ExampleSlot& b) {
            return up ? cells(a.index) < cells(b.index) : cells(a.index) > cells(b.index);
        });
    } else if (edit.sort == widgets::ContextSort::Shuffle) {
        Rng rng(static_cast<std::uint64_t>(++panels.shuffles));
        rng.Shuffle(slots);
    }
    if (edit.Any()) {
        bool back_to_natural = true;
        for (size_t i = 0; i < slots.size(); ++i)
            back_to_natural = back_to_natural && slots[i].index == static_cast<int>(i) && slots[i].included;
        s.order = back_to_natural ? std::vector<ExampleSlot>{} : slots;
    }
    if (arc.AllExamplesLeftOut()) ImGui::TextColored(kRed, "Every example is left out: the prompt is empty.");
    if (ImGui::Button("Reset order")) arc.ResetOrder();
    widgets::RecordItem("inspector/reset_order");
    ImGui::SameLine();
    ImGui::TextDisabled("tokens: estimate (word runs)");
}

}  // namespace

void DrawArcInspector(ArcView& arc, ViewHost& host) {
    const ImGuiTreeNodeFlags open = ImGuiTreeNodeFlags_DefaultOpen;
    if (ImGui::CollapsingHeader("Prompt format", open)) FormatSection(arc, host);
    if (ImGui::CollapsingHeader("Alphabet", open)) AlphabetSection(arc, host);
    if (ImGui::CollapsingHeader("Examples", open)) ExamplesSection(arc);
    if (ImGui::CollapsingHeader("Model", open)) host.DrawModelPanel();
}

}  // namespace gpm
