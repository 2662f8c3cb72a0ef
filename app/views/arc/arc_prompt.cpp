// The prompt pane: the exact prompt text sent to the model, the raw completion, and
// what the decoder and scorer made of it. With "Tokens" on, the prompt is drawn as
// the tokens of an encoding (widgets/token_strip.h), counted against a context
// length, with the tokens that join or split cells marked and explained.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/views/arc/arc_panels.h"
#include "app/views/arc/arc_view.h"
#include "app/models/panel_server_config.h"
#include "app/ui/colours.h"
#include "app/ui/latency_text.h"
#include "app/ui/text.h"
#include "app/ui/symbols.h"
#include "app/sources/tokenizer_source.h"
#include "tasks/core/error.h"
#include "tasks/core/number_text.h"
#include "tasks/prompt/merge_check.h"
#include "tasks/prompt/merge_check_prompt.h"
#include "widgets/item_registry.h"
#include "widgets/token_strip.h"
#include "widgets/tooltip.h"
#include "widgets/file_browser.h"

namespace gpm {
namespace {

using ui::kGreen;
using ui::kAmber;
using ui::kRed;

int CountLines(const std::string& text) {
    int lines = text.empty() ? 0 : 1;
    for (char c : text) lines += c == '\n';
    return lines;
}




// The encodings on disk, looked up once (a frame must not touch the file system);
// looked up again when the encoding menu opens.
const std::vector<std::string>& Encodings(ArcView& arc, bool refresh = false) {
    ArcPanelState& panels = arc.Panels();
    if (!panels.encodings_looked || refresh) {
        panels.encodings = AvailableEncodings();
        panels.encodings_looked = true;
    }
    return panels.encodings;
}

// The setting if that encoding is installed (or it is a file), else the first one
// that is ("" if none).
std::string EffectiveEncoding(ArcView& arc, const std::string& wanted) {
    if (IsTokenizerPath(wanted)) return wanted;
    const auto& names = Encodings(arc);
    for (const auto& n : names)
        if (n == wanted) return n;
    return names.empty() ? "" : names.front();
}

void UpdateTokenView(ArcView& arc, TokenView& view, const std::string& prompt, const std::string& encoding) {
    if (view.valid && view.prompt == prompt && view.encoding == encoding && arc.HasMergeMarksFor(prompt, encoding)) return;
    view.valid = true;
    view.prompt = prompt;
    view.encoding = encoding;
    ++view.generation;
    view.error.clear();
    view.explanation.clear();
    view.suggestion.clear();
    view.tokens = {};
    view.check = {};
    if (!view.tokenizer || view.loaded_from != encoding) {
        view.tokenizer = LoadTokenizerSetting(encoding, &view.error);
        view.loaded_from = encoding;
    }
    if (!view.tokenizer) return;
    view.tokens = view.tokenizer->EncodeWithOffsets(prompt);
    // The cells' byte ranges come from the same settings as the prompt; if the two
    // texts ever differed the marks would be wrong, so then there are none.
    const ArcTask* task = arc.SelectedTask();
    if (!task) return;
    try {
        const ArcPromptSettings settings = arc.CurrentSettings();
        const PromptWithSpans spans = BuildArcPromptWithSpans(*task, arc.State().test_index, settings);
        if (spans.text != prompt) return;
        view.check = CheckMerges(spans.cells, view.tokens.offsets);
        ArcMergeMarks marks;
        marks.prompt = prompt;
        marks.encoding = encoding;
        const std::vector<std::uint8_t> flags = CellMergeFlags(view.check, spans.cells, view.tokens.offsets);
        const auto& offsets = view.tokens.offsets;
        marks.symbols.resize(static_cast<size_t>(settings.alphabet.Size()));
        for (size_t i = 0; i < spans.cells.size(); ++i) {
            const CellSpan& cell = spans.cells[i];
            if (marks.grids.size() <= cell.grid) marks.grids.resize(cell.grid + 1u);
            auto& grid = marks.grids[cell.grid];
            grid.push_back(flags[i]);  // cells of a grid come row-major, in prompt order
            if (cell.symbol >= marks.symbols.size()) continue;
            // Tokens overlapping the cell: those starting before its end whose end is after its begin.
            const auto first = std::upper_bound(offsets.begin(), offsets.end(), cell.begin);
            const auto last = std::lower_bound(offsets.begin(), offsets.end(), cell.end);
            auto& cost = marks.symbols[cell.symbol];
            ++cost.cells;
            cost.flagged += flags[i] != 0;
            cost.max_tokens = std::max(cost.max_tokens, static_cast<int>(last - first) + 1);
        }
        if (!view.check.Clean()) marks.explanation = ExplainMerges(view.check, prompt, spans.cells, view.tokens.offsets);
        arc.SetMergeMarks(std::move(marks));
        if (view.check.Clean()) return;
        view.explanation = ExplainMerges(view.check, prompt, spans.cells, view.tokens.offsets);
        const ArcPromptGrids grids = ArcPromptGridsFor(*task, arc.State().test_index, settings);
        const GridFormat* format = FindGridFormat(settings.format);
        if (format)
            view.suggestion = SuggestCleanFormat(*view.tokenizer, grids.examples, grids.query, *format, settings.alphabet).text;
    } catch (const InputError&) {
        // The prompt pane already shows why the settings give no prompt.
    }
}

// With a llama.cpp or vLLM server chosen: ask it to tokenise the same prompt and
// say where its tokens differ from the local encoding's (a different vocabulary
// differs at once; the count still tells how much context the prompt takes there).
void ServerComparison(ViewHost& host, TokenView& view, const std::string& prompt, const std::string& encoding) {
    const ModelSettings& m = host.PanelModel();
    if (m.name.rfind("openai:", 0) != 0) return;
    const OpenAiConfig config = PanelServerConfig(m);
    if (config.server != ServerKind::LlamaCpp && config.server != ServerKind::Vllm) return;
    const bool busy = view.server_pending.valid();
    if (busy) ImGui::BeginDisabled();
    if (ImGui::SmallButton("Compare with the server")) {
        view.server_prompt = prompt;
        view.server_pending = std::async(std::launch::async, [config, prompt] { return OpenAiModel(config).Tokenize(prompt); });
    }
    widgets::RecordItem("prompt/compare_server");
    if (busy) ImGui::EndDisabled();
    using namespace std::chrono_literals;
    if (view.server_pending.valid() && view.server_pending.wait_for(0s) == std::future_status::ready) {
        const TokenizeResult r = view.server_pending.get();
        view.server_agrees = false;
        if (!r.ok()) {
            view.server_answer = r.error;
        } else {
            const auto& local = view.tokens.ids;
            size_t same = 0;
            while (same < local.size() && same < r.tokens.size() && static_cast<long long>(local[same]) == r.tokens[same]) ++same;
            view.server_agrees = same == local.size() && same == r.tokens.size();
            char line[256];
            if (view.server_agrees)
                std::snprintf(line, sizeof line, "the server's %zu tokens are %s's, id for id", r.tokens.size(), encoding.c_str());
            else
                std::snprintf(line, sizeof line, "the server reads %zu tokens (%s: %zu); the ids differ from token %zu on",
                              r.tokens.size(), encoding.c_str(), local.size(), same);
            view.server_answer = line;
        }
    }
    if (!view.server_answer.empty()) {
        ImGui::SameLine();
        ImGui::PushTextWrapPos(0.0f);
        const bool stale = view.server_prompt != prompt;
        ImGui::TextColored(view.server_agrees ? kGreen : kRed, "%s%s", view.server_answer.c_str(),
                           stale ? " (for an earlier prompt)" : "");
        ImGui::PopTextWrapPos();
    }
}

// The toolbar line and the strip, in the space left in the prompt child.
void DrawTokenView(ArcView& arc, ViewHost& host, const std::string& prompt) {
    TokenViewSettings& settings = arc.State().tokens;
    TokenView& view = arc.Panels().tokens;
    const std::string encoding = EffectiveEncoding(arc, settings.encoding);
    if (encoding.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(kRed, "%s %s", symbols::kWarning, TokenizerInstallHint().c_str());
        ImGui::PopTextWrapPos();
        return;
    }
    UpdateTokenView(arc, view, prompt, encoding);

    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 7.5f);
    const std::string shown = IsTokenizerPath(encoding) ? std::filesystem::path(encoding).filename().string() : encoding;
    if (ImGui::BeginCombo("##encoding", shown.c_str())) {
        for (const auto& name : Encodings(arc, ImGui::IsWindowAppearing())) {
            if (ImGui::Selectable(name.c_str(), name == encoding)) settings.encoding = name;
        }
        // Any tokenizer file: a tiktoken JSON, a .tiktoken file or a Hugging Face tokenizer.json.
        std::string& file = arc.Panels().tokenizer_file;
        ImGui::Separator();
        ImGui::SetNextItemWidth(ImGui::GetFontSize() * 16.0f);
        ImGui::InputTextWithHint("##tokenizer_file", "or a tokenizer file (tokenizer.json, .tiktoken)", &file);
        const bool browsed = widgets::BrowseButton("tokenizer", file, {.extensions = {".json", ".tiktoken"}});
        ImGui::SameLine();
        if ((ImGui::Button("Use this file") || browsed) && !file.empty()) {
            settings.encoding = std::filesystem::absolute(file).lexically_normal().string();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndCombo();
    }
    widgets::RecordItem("prompt/encoding");
    if (ImGui::IsItemHovered()) widgets::Tooltip("Encoding: p50k_base is text-davinci-003's, cl100k_base gpt-4's");
    if (!view.tokenizer) {
        // One short line that says what to do; the whole message (where gpm looked) on hover.
        ImGui::SameLine();
        const bool missing = view.error.find("not found") != std::string::npos;
        ImGui::TextColored(kRed, "%s", missing ? (encoding + " is not installed: run scripts/setup").c_str() : view.error.c_str());
        widgets::RecordItem("prompt/encoding_error");
        if (missing && ImGui::IsItemHovered()) {
            ImGui::BeginTooltip();
            ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
            ImGui::TextUnformatted(view.error.c_str());
            ImGui::PopTextWrapPos();
            ImGui::EndTooltip();
        }
        return;
    }
    const size_t count = view.tokens.ids.size();
    int context_setting = host.PanelModel().context;
    const auto context = static_cast<size_t>(context_setting);
    ImGui::SameLine();
    const ImVec4 count_colour = count > context ? kRed : ImGui::GetStyleColorVec4(ImGuiCol_Text);
    ImGui::TextColored(count_colour, "%s of", WithCommas(count).c_str());
    ImGui::SameLine();
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 4.0f);
    if (ImGui::InputInt("##context", &context_setting, 0, 0)) host.SetContextLength(context_setting);
    widgets::RecordItem("prompt/context");
    if (ImGui::IsItemHovered()) widgets::Tooltip("Context length in tokens (4097 for text-davinci-003)");
    ImGui::SameLine();
    if (count <= context) ImGui::TextDisabled("tokens, %s left", WithCommas(context - count).c_str());
    else ImGui::TextColored(kRed, "tokens, %s over", WithCommas(count - context).c_str());
    if (!view.explanation.empty()) {
        // Wrapped: the pane is narrow and the line names the offending token.
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(kRed, "%s %s", symbols::kWarning, view.explanation.c_str());
        if (!view.suggestion.empty()) ImGui::TextDisabled("%s %s", symbols::kArrow, view.suggestion.c_str());
        ImGui::PopTextWrapPos();
    }

    ServerComparison(host, view, prompt, encoding);

    widgets::TokenStripInput input;
    input.text = view.prompt;
    input.ids = &view.tokens.ids;
    input.offsets = &view.tokens.offsets;
    input.flags = &view.check.token_flags;
    input.tokenizer = view.tokenizer.get();
    input.warning = view.explanation;
    input.generation = view.generation;
    if (host.Fonts().mono) ImGui::PushFont(host.Fonts().mono);
    widgets::DrawTokenStrip("##prompt_tokens", input, view.strip);
    if (host.Fonts().mono) ImGui::PopFont();
}

}  // namespace

void DrawArcPromptPane(ArcView& arc, ViewHost& host) {
    const std::string& prompt = arc.CurrentPrompt();
    const float width = ImGui::GetContentRegionAvail().x;
    const float height = ImGui::GetContentRegionAvail().y;
    const float prompt_w = width * 0.58f;

    ImGui::BeginChild("##prompt", ImVec2(prompt_w, height), false);
    ImGui::TextDisabled("PROMPT");
    ImGui::SameLine();
    ui::CopyButton(host, prompt, "the prompt");
    widgets::RecordItem("prompt/copy");
    ImGui::SameLine();
    bool& show_tokens = arc.State().tokens.show;
    const bool installed = !Encodings(arc).empty();
    ImGui::Checkbox(installed ? "Tokens" : "Tokens (not installed)", &show_tokens);
    widgets::RecordItem("prompt/tokens");
    if (ImGui::IsItemHovered()) {
        if (installed) widgets::Tooltip("Show the prompt as the tokens a BPE encoding makes of it");
        else widgets::Tooltip("%s", TokenizerInstallHint().c_str());
    }
    if (!show_tokens) {  // the token view has a count line of its own
        ImGui::SameLine();
        ImGui::TextDisabled("%zu characters, %d lines, %s format", prompt.size(), CountLines(prompt),
                            arc.State().format.c_str());
    }
    if (show_tokens && arc.PromptError().empty()) {
        DrawTokenView(arc, host, prompt);
    } else {
        ImGui::BeginChild("##prompt_text", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
        if (!arc.PromptError().empty()) ImGui::TextColored(kRed, "%s", arc.PromptError().c_str());
        else ui::MonoText(host, prompt, /*wrap=*/false);
        ImGui::EndChild();
    }
    ImGui::EndChild();

    ImGui::SameLine();
    ImGui::BeginChild("##completion", ImVec2(0, height), false);
    ImGui::TextDisabled("COMPLETION");
    const ArcTask* task = arc.SelectedTask();
    const ArcShown* shown = task ? arc.Shown(task->id) : nullptr;
    const ArcTestResult* tr = shown ? shown->Test(arc.State().test_index) : nullptr;
    if (!tr) {
        ImGui::TextDisabled("Not predicted yet (F5).");
        ImGui::EndChild();
        return;
    }
    // Named by what produced it, not by the model chosen now.
    const std::string& model = shown->origin.model;
    ImGui::SameLine();
    ImGui::TextDisabled("%s%s, %s%s%s", model.c_str(), shown->run.empty() ? "" : (", run " + shown->run).c_str(),
                        ui::LatencyText(model, tr->completion.latency_ms).c_str(),
                        tr->completion.finish_reason.empty() ? "" : (", " + tr->completion.finish_reason).c_str(),
                        tr->completion.cached ? ", from the cache" : "");
    if (const std::string stale = arc.StaleReason(host); !stale.empty())
        ImGui::TextColored(kAmber, "%s %s: F5 to predict again", symbols::kWarning, stale.c_str());
    if (tr->completion.finish_reason == kFinishGuess)
        ImGui::TextColored(kAmber, "no rule fits the examples: a guess of the size, not an induced answer");
    else if (tr->completion.finish_reason == kFinishFallback && shown->origin.model != "builtin:ngram")
        ImGui::TextColored(kAmber, "no rule fits the examples: builtin:ngram's answer");
    if (tr->completion.server_truncated)
        ImGui::TextColored(kRed, "%s truncated by the server: it read %d prompt tokens, fewer than the prompt has; "
                           "the answer is to another question", symbols::kWarning, tr->completion.prompt_tokens);
    if (!tr->completion.error.empty()) ImGui::TextColored(kRed, "model error: %s", tr->completion.error.c_str());
    else if (!tr->decode_error.empty()) ImGui::TextColored(kRed, "could not decode: %s", tr->decode_error.c_str());
    else if (!tr->correct) ImGui::TextDisabled("decoded %dx%d; no answer to score against", tr->prediction->rows, tr->prediction->cols);
    else if (*tr->correct) ImGui::TextColored(kGreen, "%s exact match: score 1", symbols::kSolved);
    else ImGui::TextColored(kRed, "%s not an exact match: score 0", symbols::kFailed);
    ImGui::BeginChild("##completion_text", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
    ui::MonoText(host, tr->completion.text, /*wrap=*/false);
    ImGui::EndChild();
    ImGui::EndChild();
}

}  // namespace gpm
