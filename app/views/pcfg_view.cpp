// The "pcfg" view (see pcfg_view.h).
//
// Index: parameters | chips | generation and prediction | navigator | canvas |
// inspector | prompt pane | scene state
#include "app/views/pcfg_view.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <imgui.h>

#include "app/ui/text.h"

#include "app/views/complete_common.h"
#include "app/view_host.h"
#include "app/ui/latency_text.h"
#include "app/ui/colours.h"
#include "tasks/core/error.h"
#include "tasks/prompt/alphabet_presets.h"
#include "widgets/arc_palette.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {

using complete_ui::kAmber;
using complete_ui::kGreen;
using complete_ui::kRed;

namespace {

// The view draws every symbol as a chip: k and the examples are bounded so that a
// frame stays cheap (an answer can be 4k symbols long).
constexpr int kMaxK = kPcfgViewMaxK;
constexpr int kMaxExamples = kPcfgViewMaxExamples;
constexpr long long kMaxSeed = kPcfgViewMaxSeed;
constexpr const char* kFormat = "paper";
constexpr const char* kArrow = "\u2192";

// The paper's grid: k in {1..32}, w in {0..31}, w < k.
std::vector<PcfgCell> PaperCells() { return PcfgSweepCells(PcfgSweepOptions{}); }

}  // namespace

// ---- parameters ----------------------------------------------------------------------


// ---- chips -------------------------------------------------------------------------

namespace {

const ImU32 kMarkColour = IM_COL32(255, 64, 64, 255);

enum class ChipMark { None, Wrong, Missing };

// One chip of a row, or the arrow between an input and its output.
struct Chip {
    std::string text;
    int symbol = -1;  // -1: the arrow or a placeholder
    float width = 0;
    ChipMark mark = ChipMark::None;
};

// The token as drawn: spaces around it (spaced digits) would only shift the text.
std::string ChipText(const Alphabet& alphabet, int symbol) {
    if (symbol < 0 || symbol >= alphabet.Size()) return "?";
    const std::string& token = alphabet.Token(symbol);
    const size_t first = token.find_first_not_of(" \t");
    if (first == std::string::npos) return token.empty() ? "?" : "_";
    const size_t last = token.find_last_not_of(" \t");
    return token.substr(first, last - first + 1);
}

float ChipHeight() { return ImGui::GetTextLineHeight() + 6.0f; }
float ChipWidth(const std::string& text) { return std::max(ChipHeight(), ImGui::CalcTextSize(text.c_str()).x + 10.0f); }
constexpr float kChipGap = 4.0f;
constexpr float kRowGap = 6.0f;

// Dark ink on light symbols, light ink on dark ones (perceived luminance).
ImU32 InkFor(ImU32 fill) {
    const float r = static_cast<float>((fill >> IM_COL32_R_SHIFT) & 0xFF);
    const float g = static_cast<float>((fill >> IM_COL32_G_SHIFT) & 0xFF);
    const float b = static_cast<float>((fill >> IM_COL32_B_SHIFT) & 0xFF);
    const float luminance = (0.299f * r + 0.587f * g + 0.114f * b) / 255.0f;
    return luminance > 0.5f ? IM_COL32(18, 18, 22, 255) : IM_COL32(248, 248, 248, 255);
}

std::vector<Chip> SequenceChips(const std::vector<int>& sequence, const Alphabet& alphabet) {
    std::vector<Chip> chips;
    for (int symbol : sequence) {
        Chip c;
        c.symbol = symbol;
        c.text = ChipText(alphabet, symbol);
        c.width = ChipWidth(c.text);
        chips.push_back(std::move(c));
    }
    return chips;
}

Chip ArrowChip() {
    Chip c;
    c.text = kArrow;
    c.width = ImGui::CalcTextSize(kArrow).x + 8.0f;
    return c;
}

// Positions of the chips from the row's origin, wrapping at `width` back to
// `indent` (the label column). Returns the row's height.
float LayoutChips(const std::vector<Chip>& chips, float indent, float width, std::vector<ImVec2>* positions) {
    const float h = ChipHeight();
    float x = indent, y = 0.0f;
    for (const Chip& c : chips) {
        if (x > indent && x + c.width > width) {
            x = indent;
            y += h + kChipGap;
        }
        if (positions) positions->push_back(ImVec2(x, y));
        x += c.width + kChipGap;
    }
    return y + h;
}

void DrawChip(ImDrawList* dl, ImVec2 at, const Chip& c) {
    const float h = ChipHeight();
    const ImVec2 end(at.x + c.width, at.y + h);
    const ImU32 text_colour = ImGui::GetColorU32(ImGuiCol_Text);
    if (c.symbol < 0 && c.mark == ChipMark::None) {  // the arrow
        const ImVec2 size = ImGui::CalcTextSize(c.text.c_str());
        dl->AddText(ImVec2(at.x + (c.width - size.x) * 0.5f, at.y + (h - size.y) * 0.5f), text_colour, c.text.c_str());
        return;
    }
    if (c.symbol >= 0) {
        const ImU32 fill = widgets::ArcColour(c.symbol);
        dl->AddRectFilled(at, end, fill, 4.0f);
        // A faint rim keeps black chips visible on the dark canvas.
        dl->AddRect(at, end, IM_COL32(255, 255, 255, 60), 4.0f);
        const ImVec2 size = ImGui::CalcTextSize(c.text.c_str());
        dl->AddText(ImVec2(at.x + (c.width - size.x) * 0.5f, at.y + (h - size.y) * 0.5f), InkFor(fill), c.text.c_str());
    }
    if (c.mark != ChipMark::None) {
        // Outside the chip with a gap, so that it shows on a red chip too.
        dl->AddRect(ImVec2(at.x - 2.5f, at.y - 2.5f), ImVec2(end.x + 2.5f, end.y + 2.5f), kMarkColour, 5.0f, 0, 2.0f);
        if (c.mark == ChipMark::Missing) {  // nothing where a symbol was due: a cross
            dl->AddLine(ImVec2(at.x + 5, at.y + 5), ImVec2(end.x - 5, end.y - 5), kMarkColour, 2.0f);
            dl->AddLine(ImVec2(end.x - 5, at.y + 5), ImVec2(at.x + 5, end.y - 5), kMarkColour, 2.0f);
        }
    }
}

// One labelled row of chips at the cursor; `record` names it for tests.
void ChipRow(const char* label, const ImVec4& label_colour, const std::vector<Chip>& chips, float indent,
             const std::string& record) {
    const float width = ImGui::GetContentRegionAvail().x;
    std::vector<ImVec2> positions;
    const float height = LayoutChips(chips, indent, width, &positions);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    // Leave room for the marks' outline above the first line.
    const ImVec2 top(origin.x, origin.y + 3.0f);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddText(ImVec2(top.x, top.y + 3.0f), ImGui::ColorConvertFloat4ToU32(label_colour), label);
    for (size_t i = 0; i < chips.size(); ++i)
        DrawChip(dl, ImVec2(top.x + positions[i].x, top.y + positions[i].y), chips[i]);
    ImGui::Dummy(ImVec2(width, height + kRowGap));
    widgets::RecordItem(record);
}

// The model's row against the truth's: each position as wide as the wider of the
// two tokens so they line up; wrong positions marked, missing ones crossed.
void ComparedChips(const std::vector<int>& predicted, const std::vector<int>& truth, const Alphabet& alphabet,
                   std::vector<Chip>& model_row, std::vector<Chip>& truth_row) {
    model_row = SequenceChips(predicted, alphabet);
    truth_row = SequenceChips(truth, alphabet);
    for (size_t i = 0; i < std::max(predicted.size(), truth.size()); ++i) {
        if (i >= predicted.size()) {
            Chip missing;
            missing.width = truth_row[i].width;
            missing.mark = ChipMark::Missing;
            model_row.push_back(missing);
            continue;
        }
        if (i >= truth.size() || predicted[i] != truth[i]) model_row[i].mark = ChipMark::Wrong;
        if (i < truth.size()) truth_row[i].width = model_row[i].width = std::max(model_row[i].width, truth_row[i].width);
    }
}

}  // namespace


namespace {

// Dimmed text after the previous item, or a new line when this one has no room for
// it (a narrow pane would clip it mid-word); true when it was drawn.
bool SameLineIfFits(const char* text) {
    ImGui::SameLine();
    if (ImGui::CalcTextSize(text).x <= ImGui::GetContentRegionAvail().x) {
        ImGui::TextDisabled("%s", text);
        return true;
    }
    ImGui::NewLine();
    return false;
}

// Pieces of a prefix program that a line may end after: "append(", "x[0:3], ", ")".
std::vector<std::string> ProgramPieces(const std::string& prefix) {
    std::vector<std::string> pieces(1);
    for (size_t i = 0; i < prefix.size(); ++i) {
        pieces.back() += prefix[i];
        const bool after_comma = prefix[i] == ',' && i + 1 < prefix.size() && prefix[i + 1] == ' ';
        if (after_comma) pieces.back() += prefix[++i];
        if (prefix[i] == '(' || after_comma) pieces.emplace_back();
    }
    return pieces;
}

// The program in prefix notation, wrapped after "(" and ", " (ImGui wraps only at
// spaces, and a deep program has long runs without one); at most four lines, the
// whole text as a tooltip.
void ProgramLines(ViewHost& host, const std::string& prefix) {
    if (host.Fonts().mono) ImGui::PushFont(host.Fonts().mono);
    // Room for the " ..." of a cut program, and a margin from the edge.
    const float width = std::max(60.0f, ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize(" ...").x - 4.0f);
    std::vector<std::string> lines(1);
    for (const std::string& piece : ProgramPieces(prefix)) {
        if (!lines.back().empty() && ImGui::CalcTextSize((lines.back() + piece).c_str()).x > width) lines.emplace_back();
        lines.back() += piece;
    }
    constexpr size_t kMaxLines = 4;
    const bool cut = lines.size() > kMaxLines;
    if (cut) {
        lines.resize(kMaxLines);
        lines.back() += " ...";
    }
    ImGui::BeginGroup();
    for (const std::string& line : lines) ImGui::TextUnformatted(line.c_str());
    ImGui::EndGroup();
    if (host.Fonts().mono) ImGui::PopFont();
    if (cut && ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
        ImGui::TextUnformatted(prefix.c_str());
        ImGui::PopTextWrapPos();
        ImGui::EndTooltip();
    }
}

// The label column of the chip rows: the widest label.
float LabelIndent() { return ImGui::CalcTextSize("query").x + 12.0f; }

}  // namespace

// ---- generation and prediction ---------------------------------------------------------

PcfgView::PcfgView() { Refresh(); }

void PcfgView::Choose(const PcfgViewParams& params) {
    m_params = params;
    m_edit = params;
    Refresh();
}

void PcfgView::Refresh() {
    if (m_generated && m_params == m_generated_for) return;
    m_generated_for = m_params;
    m_generated = true;
    m_error = PcfgParamsProblem(m_params);
    m_warnings.clear();
    m_prompt.clear();
    m_prefix.clear();
    m_tree.clear();
    m_task = PcfgTask{};
    if (m_error.empty()) {
        try {
            PcfgTaskOptions options;
            options.examples = m_params.examples;
            m_task = GeneratePcfgTask(m_params.k, m_params.w, m_params.seed, options);
            m_prefix = PcfgToPrefix(m_task.program);
            m_tree = PcfgToTreeLines(m_task.program);
            m_settings = PcfgPromptSettings{kFormat, ParseAlphabetSpec(PcfgAlphabetSpec(m_params))};
            const std::vector<AlphabetIssue> issues = ValidatePcfgAlphabet(m_settings, options.symbols);
            if (HasRefusal(issues)) throw InputError("the alphabet cannot be used:\n" + DescribeIssues(issues));
            m_warnings = DescribeIssues(issues);
            m_prompt = BuildPcfgPrompt(m_task, m_settings);
        } catch (const InputError& e) {
            m_error = e.what();
            m_prompt.clear();
        }
    }
    // An answer to another prompt would be scored against the wrong truth.
    if (m_result && m_result->prompt != m_prompt) m_result.reset();
    if (m_job.Running()) CancelPrediction();
}

void PcfgView::Poll(ViewHost& host) {
    Job<PcfgTaskResult>::Update update = m_job.Poll();
    for (PcfgTaskResult& r : update.results)
        if (r.prompt == m_prompt) {
            m_result = std::move(r);
            m_result_origin = m_job_origin;
            bool good = false;
            host.SetStatus(m_task.Id() + ": " + PcfgVerdict(*m_result, &good) + " (" + m_result_origin.model + ")");
        }
    if (!update.failure.empty()) host.SetError(update.failure);
}

void PcfgView::Predict(ViewHost& host) {
    Refresh();
    if (!m_error.empty()) {
        host.SetError("cannot predict: " + m_error);
        return;
    }
    if (m_job.Running()) {
        host.SetError("a prediction is running: wait for it or cancel it");
        return;
    }
    std::string error;
    std::shared_ptr<Model> model = host.CreateModel(&error);
    if (!model) {
        host.SetError(error);
        return;
    }
    const ModelSettings& m = host.PanelModel();
    CompletionRequest params;
    params.temperature = m.temperature;
    params.top_p = m.top_p;
    params.seed = m.seed;
    params.logprobs = m.logprobs;
    // The task's own bound unless the user asked for fewer tokens.
    params.max_tokens = std::min(m.max_tokens > 0 ? m.max_tokens : 1 << 20, PcfgMaxAnswerTokens(m_task, m_settings));
    m_job_origin = OriginOf(host.CurrentModelSpec());
    m_result.reset();
    Model* raw = model.get();
    const PcfgTask task = m_task;
    const PcfgPromptSettings settings = m_settings;
    const std::string prompt = m_prompt;
    // A baseline answers in place (the result is there this frame), a server on the
    // worker; Cancel ends a request in flight.
    m_job.Start({.name = "Asking " + model->Name(), .total = 1, .model = model, .quick = true},
                [raw, task, settings, params, prompt](Job<PcfgTaskResult>::Context& job) {
                    try {
                        job.Emit(RunPcfgTask(task, settings, *raw, params));
                    } catch (const std::exception& e) {
                        // Shown like a failed request, so the pane says why.
                        PcfgTaskResult failed;
                        failed.prompt = prompt;
                        failed.expected = task.query.output;
                        failed.completion.error = e.what();
                        job.Emit(std::move(failed));
                    }
                    job.AddProgress();
                });
    Poll(host);
}

void PcfgView::CancelPrediction() { m_job.Cancel(); }

PcfgView::~PcfgView() { m_job.Stop(); }

void PcfgView::OnSceneOpened(ViewHost& host) {
    if (m_predict_on_open) Predict(host);
}

// ---- navigator -----------------------------------------------------------------------

void PcfgView::DrawNavigator(ViewHost&) {
    ImGui::TextDisabled("PAPER GRID (k, w)");
    for (const PcfgCell& cell : PaperCells()) {
        char label[48];
        std::snprintf(label, sizeof label, "k %d, w %d", cell.k, cell.w);
        if (ImGui::Selectable(label, m_params.k == cell.k && m_params.w == cell.w)) {
            PcfgViewParams p = m_params;
            p.k = cell.k;
            p.w = cell.w;
            Choose(p);
        }
        widgets::RecordItem("pcfg/cell/k" + std::to_string(cell.k) + "w" + std::to_string(cell.w));
    }
}

// ---- canvas ---------------------------------------------------------------------------

void PcfgView::DrawCanvas(ViewHost& host) {
    Refresh();
    Poll(host);
    char title[96];
    std::snprintf(title, sizeof title, "k %d, w %d, seed %llu", m_params.k, m_params.w,
                  static_cast<unsigned long long>(m_params.seed));
    char detail[96];
    std::snprintf(detail, sizeof detail, "%d example%s, %s alphabet", m_params.examples, m_params.examples == 1 ? "" : "s",
                  m_settings.alphabet.Name().c_str());
    ui::HeaderLine(title, m_error.empty() ? detail : "", 130.0f);
    bool cancel = false;
    if (ui::RunButton("pcfg/predict", m_job.Running(), &cancel, "Predict (F5)")) Predict(host);
    if (cancel) CancelPrediction();
    if (!m_error.empty()) {
        ui::WrappedText(kRed, m_error);
        return;
    }

    ImGui::TextDisabled("program");
    ImGui::SameLine();
    ProgramLines(host, m_prefix);
    widgets::RecordItem("pcfg/program");
    DrawPrediction(host);
    ImGui::Separator();
    DrawExamples(host);
}

// The verdict line under the program: what the model answered, or how to ask it.
void PcfgView::DrawPrediction(ViewHost& host) {
    if (m_job.Running()) {
        ImGui::TextColored(kAmber, "asking %s ...", m_job_origin.model.c_str());
        return;
    }
    if (!m_result) {
        ImGui::TextDisabled("not predicted yet: Predict (F5) asks %s", host.PanelModel().name.c_str());
        return;
    }
    bool good = false;
    const std::string verdict = PcfgVerdict(*m_result, &good);
    const std::string stale = StaleReason(host);
    ImGui::TextColored(ui::kBlue, "%s", m_result_origin.model.c_str());
    ImGui::SameLine();
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(stale.empty() ? (good ? kGreen : kRed) : ImGui::GetStyle().Colors[ImGuiCol_TextDisabled], "%s",
                       verdict.c_str());
    ImGui::PopTextWrapPos();
    widgets::RecordItem("pcfg/verdict");
    DrawStaleNote(stale, "F5 to predict again", "pcfg/stale");
}

std::string PcfgView::StaleReason(ViewHost& host) const {
    if (!m_result) return "";
    return ModelDifference(m_result_origin, OriginOf(host.CurrentModelSpec()));
}

// The tree beside the chips when the canvas is wide enough, above them otherwise.
void PcfgView::DrawExamples(ViewHost& host) {
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    float tree_w = 0;
    if (host.Fonts().mono) ImGui::PushFont(host.Fonts().mono);
    for (const std::string& line : m_tree) tree_w = std::max(tree_w, ImGui::CalcTextSize(line.c_str()).x);
    if (host.Fonts().mono) ImGui::PopFont();
    tree_w += 2.0f * ImGui::GetStyle().WindowPadding.x + ImGui::GetStyle().ScrollbarSize;
    tree_w = std::max(tree_w, 110.0f);
    // A deep tree (w = 31) gets a column of at most a third and scrolls.
    const float column = std::min(tree_w, std::max(150.0f, avail.x * 0.34f));
    const bool side_by_side = avail.x - column >= 320.0f;
    auto tree = [&] {
        ImGui::TextDisabled("TREE");
        if (host.Fonts().mono) ImGui::PushFont(host.Fonts().mono);
        for (const std::string& line : m_tree) ImGui::TextUnformatted(line.c_str());
        if (host.Fonts().mono) ImGui::PopFont();
    };
    if (side_by_side) {
        ImGui::BeginChild("##pcfg_tree", ImVec2(column, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
        tree();
        ImGui::EndChild();
        ImGui::SameLine();
    } else {
        // Above the chips, and at most a third of the height so the query stays in view.
        const float line = ImGui::GetTextLineHeightWithSpacing();
        const float need = line * static_cast<float>(m_tree.size() + 1) + ImGui::GetStyle().ScrollbarSize;
        ImGui::BeginChild("##pcfg_tree", ImVec2(0, std::min(need, std::max(2.0f * line, avail.y * 0.33f))), false,
                          ImGuiWindowFlags_HorizontalScrollbar);
        tree();
        ImGui::EndChild();
        ImGui::Separator();
    }
    ImGui::BeginChild("##pcfg_chips", ImVec2(0, 0), false);
    const float indent = LabelIndent();
    const Alphabet& alphabet = m_settings.alphabet;
    const ImVec4 dim = ImGui::GetStyle().Colors[ImGuiCol_TextDisabled];
    // The query first: it is what the prediction is about, and stays in view.
    ImGui::TextDisabled("QUERY");
    std::vector<Chip> query = SequenceChips(m_task.query.input, alphabet);
    query.push_back(ArrowChip());
    Chip unknown;
    unknown.text = "?";
    unknown.width = ChipWidth("?");
    query.push_back(unknown);
    if (!m_result || !m_result->prediction) {
        ChipRow("query", dim, query, indent, "pcfg/query");
        ChipRow("truth", dim, SequenceChips(m_task.query.output, alphabet), indent, "pcfg/truth");
    } else {
        std::vector<Chip> model_row, truth_row;
        ComparedChips(*m_result->prediction, m_task.query.output, alphabet, model_row, truth_row);
        ChipRow("query", dim, query, indent, "pcfg/query");
        ChipRow("truth", dim, truth_row, indent, "pcfg/truth");
        ChipRow("model", m_result->correct ? kGreen : kRed, model_row, indent, "pcfg/model");
    }
    ImGui::Spacing();
    ImGui::TextDisabled("EXAMPLES (%zu)", m_task.examples.size());
    if (m_task.examples.empty()) ImGui::TextDisabled("none: the prompt is the query alone");
    for (size_t i = 0; i < m_task.examples.size(); ++i) {
        std::vector<Chip> row = SequenceChips(m_task.examples[i].input, alphabet);
        row.push_back(ArrowChip());
        for (Chip& c : SequenceChips(m_task.examples[i].output, alphabet)) row.push_back(std::move(c));
        ChipRow(std::to_string(i + 1).c_str(), dim, row, indent, "pcfg/example/" + std::to_string(i));
    }
    ImGui::EndChild();
}

// ---- inspector -------------------------------------------------------------------------

namespace {

bool IntRow(const char* label, int& value, const char* record, const char* help) {
    ui::FieldLabel(label);
    if (ImGui::IsItemHovered()) widgets::Tooltip("%s", help);
    ImGui::PushID(label);
    const bool changed = ImGui::InputInt("##v", &value);
    widgets::RecordItem(record);
    if (ImGui::IsItemHovered()) widgets::Tooltip("%s", help);
    ImGui::PopID();
    return changed;
}

bool SeedRow(const char* label, std::uint64_t& value, const char* record) {
    ui::FieldLabel(label);
    ImGui::PushID(label);
    const std::uint64_t one = 1, ten = 10;
    const bool changed = ImGui::InputScalar("##v", ImGuiDataType_U64, &value, &one, &ten, "%llu");
    widgets::RecordItem(record);
    ImGui::PopID();
    // A scene could not hold a larger seed exactly.
    value = std::min<std::uint64_t>(value, static_cast<std::uint64_t>(kMaxSeed));
    return changed;
}

}  // namespace

void PcfgView::DrawInspector(ViewHost& host) {
    const ImGuiTreeNodeFlags open = ImGuiTreeNodeFlags_DefaultOpen;
    if (ImGui::CollapsingHeader("Task", open)) {
        // Edits go to m_edit and reach the task only when they make one.
        // Short labels keep a narrow inspector readable; the tooltips say what they are.
        IntRow("k", m_edit.k, "pcfg/k", "input length: tokens in every input");
        IntRow("w", m_edit.w, "pcfg/w", "operations in the program (below k)");
        IntRow("examples", m_edit.examples, "pcfg/examples", "in-context examples before the query");
        SeedRow("seed", m_edit.seed, "pcfg/seed");
    }
    if (ImGui::CollapsingHeader("Alphabet", open)) {
        ui::FieldLabel("preset");
        if (ImGui::BeginCombo("##alphabet", PcfgAlphabetTitle(m_edit.alphabet))) {
            for (const std::string& name : PcfgViewAlphabets())
                if (ImGui::Selectable(PcfgAlphabetTitle(name), name == m_edit.alphabet)) m_edit.alphabet = name;
            ImGui::EndCombo();
        }
        widgets::RecordItem("pcfg/alphabet");
        if (m_edit.alphabet == "random") SeedRow("word seed", m_edit.random_seed, "pcfg/random_seed");
    }
    const std::string problem = PcfgParamsProblem(m_edit);
    if (problem.empty()) {
        m_params = m_edit;
        Refresh();
    } else {
        ui::WrappedText(kRed, problem);
        char kept[96];
        std::snprintf(kept, sizeof kept, "still showing k %d, w %d", m_params.k, m_params.w);
        ImGui::TextDisabled("%s", kept);
    }
    if (!m_warnings.empty()) ui::WrappedText(kAmber, m_warnings);
    if (m_error.empty()) {
        // Which token each symbol (chip colour) stands for, unless it is the digit itself.
        std::string tokens;
        bool digits = true;
        for (int s = 0; s < m_settings.alphabet.Size(); ++s) {
            const std::string text = ChipText(m_settings.alphabet, s);
            digits &= text == std::to_string(s);
            tokens += (s ? ", " : "") + std::to_string(s) + ": " + text;
        }
        if (!digits) ui::WrappedText(ImGui::GetStyle().Colors[ImGuiCol_TextDisabled], tokens);
    }
    if (ImGui::CollapsingHeader("Model", open)) host.DrawModelPanel();
}

// ---- prompt pane -------------------------------------------------------------------------

void PcfgView::DrawPromptPane(ViewHost& host) {
    Refresh();
    const float width = ImGui::GetContentRegionAvail().x;
    const float height = ImGui::GetContentRegionAvail().y;
    ImGui::BeginChild("##pcfg_prompt", ImVec2(width * 0.55f, height), false);
    ImGui::TextDisabled("PROMPT");
    ImGui::SameLine();
    ui::CopyButton(host, m_prompt, "the prompt");
    widgets::RecordItem("pcfg/copy");
    SameLineIfFits((std::to_string(m_prompt.size()) + " chars").c_str());
    ImGui::BeginChild("##pcfg_prompt_text", ImVec2(0, 0), true);
    ui::MonoText(host, m_prompt);
    widgets::RecordItem("pcfg/prompt");
    ImGui::EndChild();
    ImGui::EndChild();

    ImGui::SameLine();
    ImGui::BeginChild("##pcfg_completion", ImVec2(0, height), false);
    ImGui::TextDisabled("COMPLETION");
    if (!m_result) {
        SameLineIfFits(m_job.Running() ? "waiting for the model" : "not run yet (F5)");
        ImGui::EndChild();
        return;
    }
    SameLineIfFits(("from " + m_result_origin.model).c_str());
    ImGui::BeginChild("##pcfg_completion_text", ImVec2(0, 0), true);
    const PcfgTaskResult& r = *m_result;
    if (!r.completion.error.empty()) ui::WrappedText(kRed, "model error: " + r.completion.error);
    else if (r.completion.text.empty()) ImGui::TextDisabled("(empty)");
    else ui::MonoText(host, r.completion.text);
    bool good = false;
    const std::string verdict = PcfgVerdict(r, &good);
    ImGui::Separator();
    ImGui::TextDisabled("score");
    ImGui::SameLine();
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(good ? kGreen : kRed, "%s", verdict.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::IsItemHovered()) widgets::Tooltip("exact match with the program's output, length included");
    // Two items, so that a narrow pane moves the time to its own line instead of
    // wrapping it at its decimal point.
    ImGui::TextDisabled("finish %s", r.completion.finish_reason.empty() ? "-" : r.completion.finish_reason.c_str());
    const std::string latency = ui::LatencyText(m_result_origin.model, r.completion.latency_ms);
    if (!SameLineIfFits(latency.c_str())) ImGui::TextDisabled("%s", latency.c_str());
    if (!r.completion.tokens.empty()) {
        double sum = 0;
        for (const TokenLogprob& t : r.completion.tokens) sum += t.logprob;
        ImGui::TextDisabled("log p %.3f over %zu tokens", sum, r.completion.tokens.size());
    }
    ImGui::EndChild();
    ImGui::EndChild();
}

// ---- scene state -------------------------------------------------------------------------

nlohmann::json PcfgView::SaveState() const {
    nlohmann::json j;
    j["k"] = m_params.k;
    j["w"] = m_params.w;
    j["examples"] = m_params.examples;
    j["seed"] = m_params.seed;
    j["alphabet"] = m_params.alphabet;
    j["random_seed"] = m_params.random_seed;
    j["predict"] = m_predict_on_open;
    return j;
}

void PcfgView::LoadState(JsonFields& f) {
    PcfgViewParams p;
    p.k = static_cast<int>(f.Integer("k", p.k, 1, kMaxK));
    p.w = static_cast<int>(f.Integer("w", p.w, 0, kMaxK - 1));
    if (p.w >= p.k)
        throw InputError(f.Path("w") + ": expected w below k (" + std::to_string(p.k) + "), got " + std::to_string(p.w));
    p.examples = static_cast<int>(f.Integer("examples", p.examples, 0, kMaxExamples));
    p.seed = static_cast<std::uint64_t>(f.Integer("seed", 0, 0, kMaxSeed));
    p.alphabet = f.String("alphabet", p.alphabet);
    const auto& names = PcfgViewAlphabets();
    if (std::find(names.begin(), names.end(), p.alphabet) == names.end())
        throw InputError(f.Path("alphabet") + ": expected digits, spaced-digits, letters, paper or random, got \"" +
                         p.alphabet + "\"");
    p.random_seed = static_cast<std::uint64_t>(f.Integer("random_seed", 0, 0, kMaxSeed));
    const bool predict = f.Boolean("predict", false);
    // Nothing above threw: take it all.
    m_predict_on_open = predict;
    m_result.reset();
    Choose(p);
}

std::string PcfgView::TextToDraw() const {
    std::string text = kArrow;
    text += m_error + m_warnings + m_prefix;
    for (const std::string& token : m_settings.alphabet.Tokens()) text += token;
    if (m_result) {
        text += m_result->completion.text.substr(0, 4096) + m_result->completion.error + m_result->decode_error;
        text += m_result_origin.model;
    }
    return text;
}

}  // namespace gpm
