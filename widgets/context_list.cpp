#include "widgets/context_list.h"

#include <algorithm>
#include <cstdio>

#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm::widgets {

namespace {

const ImU32 kText = IM_COL32(205, 208, 214, 255);
const ImU32 kDim = IM_COL32(130, 134, 142, 255);
const ImU32 kBar = IM_COL32(90, 170, 255, 200);
const ImU32 kBarDim = IM_COL32(90, 110, 140, 120);
const ImU32 kOver = IM_COL32(235, 150, 60, 255);
const ImU32 kTrack = IM_COL32(255, 255, 255, 18);

std::string Name(const char* id, const char* what) { return std::string(id) + "/" + what; }

bool SortButton(const char* label, const char* tooltip, bool active, const std::string& record) {
    if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    const bool pressed = ImGui::SmallButton(label);
    if (active) ImGui::PopStyleColor();
    RecordItem(record);
    if (ImGui::IsItemHovered()) widgets::Tooltip("%s", tooltip);
    return pressed;
}

}  // namespace

std::vector<int> MovedOrder(const std::vector<ContextEntry>& entries, int from, int to) {
    std::vector<int> ids;
    for (const ContextEntry& e : entries) ids.push_back(e.id);
    const int n = static_cast<int>(ids.size());
    if (from < 0 || from >= n || to < 0 || to >= n) return ids;
    const int moved = ids[static_cast<size_t>(from)];
    ids.erase(ids.begin() + from);
    ids.insert(ids.begin() + to, moved);
    return ids;
}

ContextEdit ContextList(const char* id, const std::vector<ContextEntry>& entries, ContextListState& state,
                        const ContextListOptions& options) {
    ContextEdit edit;
    ImGui::PushID(id);

    // ---- the buttons
    if (options.show_order_buttons) {
        const std::string ordering = options.ordering ? options.ordering : "";
        ImGui::AlignTextToFramePadding();
        ImGui::TextUnformatted("Order");
        ImGui::SameLine();
        if (SortButton("Ascending", "Lowest first: the best line next to the query (the paper's)",
                       ordering == "ascending", Name(id, "sort_up")))
            edit.sort = ContextSort::Ascending;
        ImGui::SameLine();
        if (SortButton("Descending", "Highest first", ordering == "descending", Name(id, "sort_down")))
            edit.sort = ContextSort::Descending;
        ImGui::SameLine();
        if (SortButton("Shuffle", "A random order", ordering == "random", Name(id, "shuffle")))
            edit.sort = ContextSort::Shuffle;
        if (!ordering.empty() && ordering != "ascending" && ordering != "descending" && ordering != "random") {
            // "(file order)" where it fits on the line; a narrow list goes without it.
            const std::string note = "(" + ordering + ")";
            ImGui::SameLine();
            if (ImGui::CalcTextSize(note.c_str()).x <= ImGui::GetContentRegionAvail().x) ImGui::TextDisabled("%s", note.c_str());
            else ImGui::NewLine();
        }
    }
    if (options.show_labels_toggle) {
        if (options.show_order_buttons) ImGui::SameLine(0.0f, ImGui::GetStyle().ItemSpacing.x * 3.0f);
        bool labels = options.labels;
        if (ImGui::Checkbox("Labels", &labels)) edit.labels = labels;
        RecordItem(Name(id, "labels"));
        if (ImGui::IsItemHovered())
            widgets::Tooltip("Write each line's %s before it (\"52: ...\"); off: the bare trajectories", options.value_name);
    }

    // ---- the rows
    const ImGuiStyle& style = ImGui::GetStyle();
    const float line = ImGui::GetTextLineHeight();
    const float row_h = options.row_height > 0.0f ? options.row_height : line + 6.0f;
    const float budget_h = options.budget > 0 ? line * 3.0f + 12.0f : 0.0f;
    const float rows_h = static_cast<float>(std::max<size_t>(entries.size(), 1)) * (row_h + style.ItemSpacing.y) +
                         line + style.ItemSpacing.y + style.WindowPadding.y * 2.0f;
    float list_h = options.list_height > 0.0f ? options.list_height
                                              : std::min(rows_h, ImGui::GetContentRegionAvail().y - budget_h);
    list_h = std::max(list_h, row_h * 2.0f + line);

    double max_value = 0.0;
    for (const ContextEntry& e : entries) max_value = std::max(max_value, e.value);
    double min_value = 0.0;
    for (const ContextEntry& e : entries) min_value = std::min(min_value, e.value);

    int move_from = -1, move_to = -1;
    if (ImGui::BeginChild("rows", ImVec2(0.0f, list_h), true)) {
        const float width = ImGui::GetContentRegionAvail().x;
        const float check_w = ImGui::GetFrameHeight();
        // Columns, from the left of the handle: label, value and bar, length, tokens, note.
        const float col_label = 0.0f;
        const float label_w = std::max(ImGui::CalcTextSize("#000").x + 8.0f, width * 0.08f);
        const float col_preview = label_w;
        const float preview_w = options.preview ? options.preview_width : 0.0f;
        const float col_value = label_w + (preview_w > 0.0f ? preview_w + 8.0f : 0.0f);
        const float bar_w = std::clamp(width * 0.22f, 24.0f, 140.0f);
        const float col_length = col_value + ImGui::CalcTextSize("-000").x + 6.0f + bar_w + 10.0f;
        const float col_tokens = col_length + ImGui::CalcTextSize("000 steps").x + 12.0f;
        const float col_note = col_tokens + ImGui::CalcTextSize("0000 tok").x + 12.0f;
        const float handle_w = std::max(width - check_w - style.ItemSpacing.x, 40.0f);
        // Narrow: the columns that would run into the note ("over budget") give way.
        const float note_w = ImGui::CalcTextSize("over budget").x + 4.0f;
        const float note_x = col_note + note_w <= handle_w     ? col_note
                             : col_tokens + note_w <= handle_w ? col_tokens
                                                               : col_length;
        const bool show_length = col_length < note_x;
        const bool show_tokens = col_tokens < note_x;

        // The column titles.
        {
            const ImVec2 at = ImGui::GetCursorScreenPos();
            ImDrawList* draw = ImGui::GetWindowDrawList();
            const float x0 = at.x + check_w + style.ItemSpacing.x;
            draw->AddText(ImVec2(x0 + col_label, at.y), kDim, "line");
            draw->AddText(ImVec2(x0 + col_value, at.y), kDim, options.value_name);
            if (show_length) draw->AddText(ImVec2(x0 + col_length, at.y), kDim, options.length_name);
            if (show_tokens) draw->AddText(ImVec2(x0 + col_tokens, at.y), kDim, "tokens");
            ImGui::Dummy(ImVec2(width, line));
        }
        if (entries.empty()) ImGui::TextDisabled("No entries yet");

        // Only the rows in view are laid out: a run's buffer can hold hundreds.
        ImGuiListClipper clipper;
        clipper.Begin(static_cast<int>(entries.size()));
        while (clipper.Step())
        for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
            const ContextEntry& e = entries[static_cast<size_t>(i)];
            ImGui::PushID(e.id);
            bool included = e.included;
            ImGui::SetCursorPosY(ImGui::GetCursorPosY() + (row_h - ImGui::GetFrameHeight()) * 0.5f);
            if (ImGui::Checkbox("##in", &included)) {
                edit.toggled = e.id;
                edit.included = included;
            }
            RecordItem(Name(id, "include/") + std::to_string(i));
            if (ImGui::IsItemHovered()) widgets::Tooltip(included ? "In the prompt: untick to leave it out" : "Left out: tick to include it");
            ImGui::SameLine();
            ImGui::SetCursorPosY(ImGui::GetCursorPosY() - (row_h - ImGui::GetFrameHeight()) * 0.5f);
            const ImVec2 row_min = ImGui::GetCursorScreenPos();
            if (ImGui::Selectable("##row", state.selected == e.id, ImGuiSelectableFlags_AllowItemOverlap,
                                  ImVec2(handle_w, row_h)))
                state.selected = e.id;
            RecordItem(Name(id, "entry/") + std::to_string(i));
            if (ImGui::BeginDragDropSource()) {
                ImGui::SetDragDropPayload("GPM_CONTEXT_ROW", &i, sizeof i);
                ImGui::Text("Move %s (%s %g)", e.label.c_str(), options.value_name, e.value);
                ImGui::EndDragDropSource();
            }
            if (ImGui::BeginDragDropTarget()) {
                if (const ImGuiPayload* payload = ImGui::AcceptDragDropPayload("GPM_CONTEXT_ROW")) {
                    move_from = *static_cast<const int*>(payload->Data);
                    move_to = i;
                }
                ImGui::EndDragDropTarget();
            }
            const bool hovered = ImGui::IsItemHovered();

            // The row's text and bar over the selectable.
            ImDrawList* draw = ImGui::GetWindowDrawList();
            const bool on = e.included && e.kept;
            const ImU32 text = on ? kText : kDim;
            const float ty = row_min.y + (row_h - line) * 0.5f;
            draw->AddText(ImVec2(row_min.x + col_label + 2.0f, ty), text, e.label.c_str());
            if (preview_w > 0.0f) {
                const ImVec2 after = ImGui::GetCursorScreenPos();
                ImGui::SetCursorScreenPos(ImVec2(row_min.x + col_preview, row_min.y + 1.0f));
                options.preview(e.id, ImVec2(preview_w, row_h - 2.0f));
                if (!on) {  // veiled like the row's text
                    ImVec4 veil = ImGui::GetStyleColorVec4(ImGuiCol_WindowBg);
                    veil.w = 0.6f;
                    draw->AddRectFilled(ImVec2(row_min.x + col_preview, row_min.y),
                                        ImVec2(row_min.x + col_preview + preview_w, row_min.y + row_h),
                                        ImGui::ColorConvertFloat4ToU32(veil));
                }
                ImGui::SetCursorScreenPos(after);
            }
            char value[32];
            std::snprintf(value, sizeof value, options.value_format, e.value);
            const float value_w = ImGui::CalcTextSize("-000").x;
            const float vx = row_min.x + col_value + value_w - ImGui::CalcTextSize(value).x;
            draw->AddText(ImVec2(vx, ty), options.labels ? text : kDim, value);
            const float bx = row_min.x + col_value + value_w + 6.0f;
            const float bar_h = std::max(4.0f, line * 0.45f);
            const float by = row_min.y + (row_h - bar_h) * 0.5f;
            if (bx + bar_w < row_min.x + handle_w) {
                draw->AddRectFilled(ImVec2(bx, by), ImVec2(bx + bar_w, by + bar_h), kTrack, 2.0f);
                const double span = max_value - min_value;
                const float fill = span > 0.0 ? static_cast<float>((e.value - min_value) / span) : 1.0f;
                draw->AddRectFilled(ImVec2(bx, by), ImVec2(bx + std::max(1.0f, bar_w * fill), by + bar_h),
                                    on ? kBar : kBarDim, 2.0f);
            }
            if (show_length) {
                char length[32];
                std::snprintf(length, sizeof length, "%d", e.length);
                draw->AddText(ImVec2(row_min.x + col_length, ty), text, length);
            }
            if (show_tokens) {
                char tokens[32];
                std::snprintf(tokens, sizeof tokens, "%d", e.tokens);
                draw->AddText(ImVec2(row_min.x + col_tokens, ty), text, tokens);
            }
            const char* note = !e.included ? "left out" : !e.kept ? "over budget" : nullptr;
            if (note) {
                draw->AddText(ImVec2(row_min.x + note_x, ty), e.included ? kOver : kDim, note);
                if (!e.included)
                    draw->AddLine(ImVec2(row_min.x + 2.0f, ty + line * 0.55f),
                                  ImVec2(row_min.x + col_value + value_w, ty + line * 0.55f), kDim);
            }
            if (hovered && !ImGui::IsMouseDragging(ImGuiMouseButton_Left))
                widgets::Tooltip("%s: %s %g, %d %s, %d tokens%s\nDrag to move it; the top line comes first in the prompt",
                                  e.label.c_str(), options.value_name, e.value, e.length, options.length_name, e.tokens,
                                  !e.included ? " (left out)" : !e.kept ? " (did not fit the budget)" : "");
            ImGui::PopID();
        }
    }
    ImGui::EndChild();
    if (move_from >= 0 && move_to >= 0 && move_from != move_to) edit.order = MovedOrder(entries, move_from, move_to);

    // ---- the budget bar
    if (options.budget > 0) {
        int left_out = 0, left_tokens = 0, excluded = 0;
        for (const ContextEntry& e : entries) {
            if (!e.included) ++excluded;
            else if (!e.kept) {
                ++left_out;
                left_tokens += e.tokens;
            }
        }
        const float width = ImGui::GetContentRegionAvail().x;
        const ImVec2 at = ImGui::GetCursorScreenPos();
        const float bar_h = std::max(6.0f, line * 0.6f);
        ImGui::InvisibleButton("budget", ImVec2(std::max(width, 1.0f), bar_h));
        RecordItem(Name(id, "budget"));
        ImDrawList* draw = ImGui::GetWindowDrawList();
        const float fraction = std::min(1.0f, static_cast<float>(options.used) / static_cast<float>(options.budget));
        const bool over = options.used > options.budget;
        draw->AddRectFilled(at, ImVec2(at.x + width, at.y + bar_h), IM_COL32(255, 255, 255, 24), 3.0f);
        draw->AddRectFilled(at, ImVec2(at.x + width * fraction, at.y + bar_h), over ? kOver : kBar, 3.0f);
        if (ImGui::IsItemHovered() && options.counter) widgets::Tooltip("Tokens counted by %s", options.counter);
        ImGui::Text("%d / %d tokens", options.used, options.budget);
        if (left_out > 0 || excluded > 0) {
            ImGui::SameLine();
            if (left_out > 0 && excluded > 0)
                ImGui::TextColored(ImColor(kOver).Value, "%d over budget (%d tokens), %d left out", left_out, left_tokens, excluded);
            else if (left_out > 0)
                ImGui::TextColored(ImColor(kOver).Value, "%d over budget (%d tokens)", left_out, left_tokens);
            else
                ImGui::TextDisabled("%d left out", excluded);
        }
        if (options.counter) {
            // On the same line when it fits, else on its own.
            const float room = ImGui::GetContentRegionMax().x - (ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x);
            if (ImGui::CalcTextSize(options.counter).x + style.ItemSpacing.x <= room) ImGui::SameLine();
            ImGui::TextDisabled("%s", options.counter);
        }
    }
    ImGui::PopID();
    return edit;
}

}  // namespace gpm::widgets
