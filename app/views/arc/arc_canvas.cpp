// The ARC canvas: the examples in prompt order as input -> output cards, then the test
// input, the model's prediction (with wrong cells crossed out when the answer is shown)
// and the expected output, hidden until asked for.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <imgui.h>

#include "app/views/arc/arc_panels.h"
#include "app/views/arc/arc_view.h"
#include "app/views/arc/grid_tools.h"
#include "app/ui/colours.h"
#include "app/ui/text.h"
#include "app/ui/symbols.h"
#include "tasks/transform/arc_confidence.h"
#include "widgets/arc_palette.h"
#include "widgets/grid_view.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {
namespace {

using ui::kGreen;
using ui::kAmber;
using ui::kRed;
const ImVec4 kMergeColour(0.95f, 0.55f, 0.25f, 1.0f);

// How many examples the prompt holds: the query is grid 2n of the merge marks.
size_t ExamplesInPrompt(const ArcViewState& s, const ArcTask& task) {
    if (s.order.empty()) return task.train.size();
    return static_cast<size_t>(std::count_if(s.order.begin(), s.order.end(), [](const auto& slot) { return slot.included; }));
}


// An arrow centred vertically in a column `height` tall, drawn without moving the
// layout baseline so the grids beside it stay top-aligned.
void Arrow(float height) {
    const ImVec2 size = ImGui::CalcTextSize(symbols::kArrow);
    const ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::Dummy(ImVec2(size.x, height));
    ImGui::GetWindowDrawList()->AddText(ImVec2(p.x, p.y + (height - size.y) * 0.5f), ImGui::GetColorU32(ImGuiCol_Text),
                                        symbols::kArrow);
}

// One example as a card: caption, input grid, arrow, output grid.
// The marks of grid `index` when they fit it, else nullptr.
const std::vector<std::uint8_t>* MarksOf(const ArcMergeMarks* marks, size_t index, const Grid& grid) {
    if (!marks || index >= marks->grids.size() || marks->grids[index].size() != grid.cells.size()) return nullptr;
    return &marks->grids[index];
}

void PairCard(const char* id, int number, const Grid& input, const Grid& output, float card_width,
              float max_height, widgets::GridViewOptions options, const std::vector<std::uint8_t>* input_marks,
              const std::vector<std::uint8_t>* output_marks) {
    const float arrow_w = ImGui::CalcTextSize(symbols::kArrow).x + ImGui::GetStyle().ItemSpacing.x * 2;
    const ImVec2 box((card_width - arrow_w) * 0.5f, max_height);
    ImGui::BeginGroup();
    // The caption shrinks with the card so cards never push each other out of view.
    char caption[96];
    std::snprintf(caption, sizeof caption, "Example %d   %dx%d %s %dx%d", number, input.rows, input.cols,
                  symbols::kArrow, output.rows, output.cols);
    if (ImGui::CalcTextSize(caption).x > card_width) std::snprintf(caption, sizeof caption, "#%d", number);
    ImGui::TextDisabled("%s", caption);
    const float h = std::max(widgets::GridPixelSize(input, box, options).y, widgets::GridPixelSize(output, box, options).y);
    ImGui::PushID(id);
    options.merged = input_marks;
    widgets::DrawGrid("in", input, box, options);
    ImGui::SameLine();
    Arrow(h);
    ImGui::SameLine();
    options.merged = output_marks;
    widgets::DrawGrid("out", output, box, options);
    ImGui::PopID();
    ImGui::Dummy(ImVec2(card_width, 0.0f));  // every card takes exactly its width
    ImGui::EndGroup();
}

// "Answer yourself": the painting tools, Copy input, Submit (Enter) and Stop.
void AnswerToolbar(ArcView& arc, ViewHost& host, GridEditor& editor, const Grid& input) {
    GridToolbar("arc/answer", arc.Panels().human.tool, editor);
    ImGui::SameLine();
    if (ImGui::Button("Copy input")) editor.Set(input);
    widgets::RecordItem("arc/answer/copy_input");
    ImGui::SameLine();
    if (ImGui::Button("Submit (Enter)"))
        if (const std::string error = arc.SubmitHumanAnswer(host); !error.empty()) host.SetError(error);
    widgets::RecordItem("arc/answer/submit");
    if (ImGui::IsItemHovered())
        widgets::Tooltip("Scores your answers like a model's and stores them as a run of the model \"human\"\n"
                          "(gpm runs list shows it next to the models' runs)");
    ImGui::SameLine();
    if (ImGui::Button("Stop")) arc.SetAnswering(false);
    widgets::RecordItem("arc/answer/stop");
}

void TestSection(ArcView& arc, ViewHost& host, const ArcTask& task, float width, const widgets::GridViewOptions& base) {
    ArcViewState& s = arc.State();
    const int t = s.test_index;
    const ArcPair& test = task.test[static_cast<size_t>(t)];
    const ArcShown* shown = arc.Shown(task.id);
    const ArcTestResult* tr = shown ? shown->Test(t) : nullptr;
    const std::string stale = tr ? arc.StaleReason(host) : "";

    ImGui::Separator();
    ImGui::Text("Test input %d of %zu", t + 1, task.test.size());
    if (task.test.size() > 1) {
        for (int i = 0; i < static_cast<int>(task.test.size()); ++i) {
            ImGui::SameLine();
            char label[32];
            std::snprintf(label, sizeof label, "%d##test", i + 1);
            if (ImGui::RadioButton(label, i == t)) arc.SelectTestInput(i);
            widgets::RecordItem("arc/test/" + std::to_string(i));
        }
    }
    // Per-cell confidence where the answer came with token logprobs.
    std::optional<std::vector<double>> confidence;
    if (tr && tr->prediction)
        if (const GridFormat* format = FindGridFormat(s.format))
            confidence = CellConfidence(tr->completion, *tr->prediction, *format, arc.CurrentAlphabet());
    // The width of the buttons and boxes that follow, as ImGui will lay them out.
    const ImGuiStyle& style = ImGui::GetStyle();
    const auto button = [&](const char* text) { return ImGui::CalcTextSize(text).x + 2 * style.FramePadding.x + style.ItemSpacing.x; };
    const auto checkbox = [&](const char* text) {
        return ImGui::GetFrameHeight() + style.ItemInnerSpacing.x + ImGui::CalcTextSize(text).x + style.ItemSpacing.x;
    };
    const float right = button("Predict (F5)") + (arc.Answering() ? 0.0f : button("Answer yourself")) +
                        (test.output ? checkbox("Show answer (T)") : button("no answer in the file")) +
                        (confidence ? checkbox("Confidence") : 0.0f) + 4.0f;
    // Right-aligned after the caption; on a line of their own when there is no room.
    const float caption_end = ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x + ImGui::GetScrollX() + 10.0f;
    if (width - right >= caption_end) ImGui::SameLine(width - right);
    if (ImGui::Button("Predict (F5)")) arc.PredictSelected(host);
    widgets::RecordItem("arc/predict");
    ImGui::SameLine();
    if (!arc.Answering() && ImGui::Button("Answer yourself")) arc.SetAnswering(true);
    widgets::RecordItem("arc/answer");
    if (ImGui::IsItemHovered())
        widgets::Tooltip("Paint the answer yourself, scored and stored like a model's (as the model \"human\")");
    ImGui::SameLine();
    if (test.output) {
        if (ImGui::Checkbox("Show answer (T)", &s.show_truth)) {}
        widgets::RecordItem("arc/show_truth");
    } else {
        ImGui::TextDisabled("no answer in the file");
    }
    if (confidence) {
        ImGui::SameLine();
        ImGui::Checkbox("Confidence", &s.show_confidence);
        widgets::RecordItem("arc/show_confidence");
        if (ImGui::IsItemHovered())
            widgets::Tooltip("Veil each predicted cell by how unsure the model was of it:\n"
                              "exp(sum of the logprobs of the tokens that wrote the cell)");
    }

    GridEditor* editor = arc.AnswerEditor();
    if (editor) AnswerToolbar(arc, host, *editor, test.input);
    const float arrow_w = ImGui::CalcTextSize(symbols::kArrow).x + ImGui::GetStyle().ItemSpacing.x * 2;
    // Room under the grids for the verdict, and for where the answer came from.
    const int lines_below = 2 + (tr ? 1 : 0) + (stale.empty() ? 0 : 1);
    const float box_h = ImGui::GetContentRegionAvail().y - ImGui::GetFrameHeightWithSpacing() * lines_below - 4.0f;
    const ImVec2 box((width - 2 * arrow_w) / 3.0f - 4.0f, std::max(40.0f, box_h));
    const bool reveal = s.show_truth && test.output.has_value();
    widgets::GridViewOptions pred_options = base;
    if (reveal) pred_options.truth = &*test.output;
    if (confidence && s.show_confidence) pred_options.confidence = &*confidence;

    ImGui::BeginGroup();
    widgets::GridCaption("Input", test.input);
    widgets::GridViewOptions input_options = base;
    input_options.merged = MarksOf(arc.CurrentMergeMarks(), 2 * ExamplesInPrompt(s, task), test.input);
    widgets::DrawGrid("test_in", test.input, box, input_options);
    ImGui::EndGroup();
    ImGui::SameLine();
    Arrow(ImGui::GetTextLineHeightWithSpacing() + widgets::GridPixelSize(test.input, box, base).y);
    ImGui::SameLine();
    ImGui::BeginGroup();
    if (editor) {
        PaintableGrid("arc/answer", "Your answer", arc.Panels().human.tool, *editor, box, base);
    } else if (tr && tr->prediction) {
        widgets::GridCaption("Prediction", *tr->prediction);
        if (pred_options.confidence && !confidence->empty()) {
            double mean = 0;
            for (double v : *confidence) mean += v;
            mean /= static_cast<double>(confidence->size());
            const auto lowest = std::min_element(confidence->begin(), confidence->end());
            const int at = static_cast<int>(lowest - confidence->begin());
            ImGui::SameLine();
            ImGui::TextDisabled("%.0f%% sure", 100 * mean);
            if (ImGui::IsItemHovered())
                widgets::Tooltip("mean confidence %.1f%%; least sure: row %d, col %d at %.1f%%", 100 * mean,
                                  at / tr->prediction->cols, at % tr->prediction->cols, 100 * *lowest);
        }
        widgets::DrawGrid("prediction", *tr->prediction, box, pred_options);
        if (!stale.empty()) {  // veiled: it answers something that is no longer on screen
            ImVec4 veil = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
            veil.w = 0.65f;
            ImGui::GetWindowDrawList()->AddRectFilled(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), ImGui::GetColorU32(veil));
        }
    } else {
        ImGui::TextDisabled("Prediction");
        ImGui::Dummy(ImVec2(box.x, 1));
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + box.x);
        if (tr) ui::WrappedText(kRed, !tr->completion.error.empty() ? tr->completion.error : tr->decode_error);
        else ui::WrappedText(ImGui::GetStyle().Colors[ImGuiCol_TextDisabled], "Press Predict to ask " + host.PanelModel().name + ".");
        ImGui::PopTextWrapPos();
    }
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + box.x);
    if (editor) tr = nullptr;  // no verdict while painting
    if (tr) {
        ui::WrappedText(ImGui::GetStyle().Colors[ImGuiCol_TextDisabled],
                        shown->origin.model + (shown->run.empty() ? ", predicted (F5)" : ", run " + shown->run));
        widgets::RecordItem("arc/origin");
    }
    DrawStaleNote(stale, "F5 to predict again", "arc/stale");
    if (tr && tr->correct) {
        char verdict[128];
        if (*tr->correct) std::snprintf(verdict, sizeof verdict, "%s correct", symbols::kSolved);
        else if (tr->prediction && tr->prediction->SameShape(*test.output))
            std::snprintf(verdict, sizeof verdict, "%s %d of %d cells wrong", symbols::kFailed,
                          CountDifferences(*tr->prediction, *test.output), test.output->rows * test.output->cols);
        else
            std::snprintf(verdict, sizeof verdict, "%s wrong size: %dx%d, expected %dx%d", symbols::kFailed,
                          tr->prediction ? tr->prediction->rows : 0, tr->prediction ? tr->prediction->cols : 0,
                          test.output->rows, test.output->cols);
        const ImVec4 colour = !stale.empty() ? ImGui::GetStyle().Colors[ImGuiCol_TextDisabled] : *tr->correct ? kGreen : kRed;
        if (*tr->correct || tr->prediction) ui::WrappedText(colour, verdict);
    }
    ImGui::PopTextWrapPos();
    ImGui::Dummy(ImVec2(box.x, 0.0f));
    ImGui::EndGroup();
    ImGui::SameLine(0, arrow_w);
    ImGui::BeginGroup();
    if (reveal) {
        widgets::GridCaption("Expected", *test.output);
        widgets::DrawGrid("truth", *test.output, box, base);
    } else if (test.output) {
        ImGui::TextDisabled("Expected");
        const ImVec2 p = ImGui::GetCursorScreenPos();
        const ImVec2 size = widgets::GridPixelSize(*test.output, box, base);
        ImGui::Dummy(size);
        ImGui::GetWindowDrawList()->AddRect(p, ImVec2(p.x + size.x, p.y + size.y), ImGui::GetColorU32(ImGuiCol_Border));
        const char* hint = "hidden";
        const ImVec2 ts = ImGui::CalcTextSize(hint);
        ImGui::GetWindowDrawList()->AddText(ImVec2(p.x + (size.x - ts.x) * 0.5f, p.y + (size.y - ts.y) * 0.5f),
                                            ImGui::GetColorU32(ImGuiCol_TextDisabled), hint);
    }
    ImGui::EndGroup();
}

}  // namespace

void DrawArcCanvas(ArcView& arc, ViewHost& host) {
    const ArcTask* task = arc.SelectedTask();
    if (!task) {
        ImGui::TextDisabled("No task loaded.");
        return;
    }
    ArcViewState& s = arc.State();
    const Alphabet alphabet = arc.CurrentAlphabet();
    widgets::GridViewOptions options;
    options.alphabet = &alphabet;

    ImGui::Text("%s", task->id.c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("%s%s%zu train pairs, %zu test input%s", task->split.c_str(), task->split.empty() ? "" : " · ",
                        task->train.size(), task->test.size(), task->test.size() == 1 ? "" : "s");

    // Examples in the order the prompt uses them; left-out ones are not shown here.
    std::vector<int> order;
    if (s.order.empty()) {
        for (int i = 0; i < static_cast<int>(task->train.size()); ++i) order.push_back(i);
    } else {
        for (const auto& slot : s.order)
            if (slot.included) order.push_back(slot.index);
    }
    // The test row keeps a fixed share of the height; the examples scroll above it.
    const float width = ImGui::GetContentRegionAvail().x;
    const float height = ImGui::GetContentRegionAvail().y;
    const float line = ImGui::GetFrameHeightWithSpacing();
    const float test_h = std::clamp(height * 0.45f, 4 * line + 40.0f, 4 * line + 260.0f);
    const float spacing = ImGui::GetStyle().ItemSpacing.x * 3;
    const float examples_h = std::max(line * 2, height - test_h);
    const float arrow_w = ImGui::CalcTextSize(symbols::kArrow).x + ImGui::GetStyle().ItemSpacing.x * 2;
    // Pick the number of columns that gives the grids the most room.
    int columns = 1;
    float grid_h = 50.0f, best = -1.0f;
    const int n = std::max<int>(1, static_cast<int>(order.size()));
    for (int c = 1; c <= std::min(n, 6); ++c) {
        const int rows = (n + c - 1) / c;
        const float card = (width - spacing * static_cast<float>(c - 1)) / static_cast<float>(c);
        const float side_w = (card - arrow_w) * 0.5f;
        const float side_h = (examples_h - line) / static_cast<float>(rows) - line - 6.0f;
        const float score = std::min(side_w, side_h);
        if (score > best + 1.0f) {
            best = score;
            columns = c;
            grid_h = std::clamp(side_h, 50.0f, 160.0f);
        }
    }
    const float card_w = (width - spacing * static_cast<float>(columns - 1)) / static_cast<float>(columns) - 2.0f;
    ImGui::BeginChild("##examples", ImVec2(0, examples_h), false);
    ImGui::TextDisabled("Examples in the prompt (%zu of %zu)", order.size(), task->train.size());
    const ArcMergeMarks* marks = arc.CurrentMergeMarks();
    if (marks && !marks->explanation.empty()) {
        ImGui::SameLine();
        ImGui::TextColored(kMergeColour, "%s marked cells share or split tokens (%s)", symbols::kWarning,
                           marks->encoding.c_str());
        if (ImGui::IsItemHovered()) widgets::Tooltip("%s", marks->explanation.c_str());
    }
    for (size_t k = 0; k < order.size(); ++k) {
        const ArcPair& pair = task->train[static_cast<size_t>(order[k])];
        char id[24];
        std::snprintf(id, sizeof id, "pair%d", order[k]);
        PairCard(id, order[k] + 1, pair.input, *pair.output, card_w, grid_h, options, MarksOf(marks, 2 * k, pair.input),
                 MarksOf(marks, 2 * k + 1, *pair.output));
        if ((k + 1) % static_cast<size_t>(columns) != 0 && k + 1 < order.size()) ImGui::SameLine(0, spacing);
    }
    ImGui::EndChild();
    options.max_cell = 40.0f;
    TestSection(arc, host, *task, width, options);
}

}  // namespace gpm
