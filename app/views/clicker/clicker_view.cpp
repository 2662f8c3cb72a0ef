// The "clicker" view (see clicker_view.h).
//
// Index: settings | runs (reset, reopen, store) | the clock and the model | inputs |
// navigator | canvas | inspector | prompt pane | scene state
#include "app/views/clicker/clicker_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <imgui.h>

#include "app/ui/text.h"

#include "app/ui/keys.h"
#include "app/sweep/clicker_store.h"
#include "app/views/complete_common.h"
#include "app/view_host.h"
#include "render/gamepad.h"
#include "tasks/core/error.h"
#include "tasks/improve/clicker_nearest_model.h"
#include "tasks/improve/clicker_rewarder.h"
#include "tasks/improve/clicker_run.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {

using complete_ui::kAmber;
using complete_ui::kGreen;
using complete_ui::kRed;

namespace {

constexpr int kSpaceKey = 32;  // GLFW_KEY_SPACE (app/ui/keys.h: ASCII codes)
constexpr int kMaxScriptedSteps = 5000;
constexpr long long kMaxSeed = 9007199254740991LL;  // what a scene's JSON number holds exactly

const ImU32 kTableColour = IM_COL32(44, 48, 56, 255);
const ImU32 kTableEdge = IM_COL32(90, 96, 110, 255);
const ImU32 kTargetColour = IM_COL32(80, 200, 110, 255);
const ImU32 kBlockColour = IM_COL32(235, 150, 60, 255);
const ImU32 kEffectorColour = IM_COL32(90, 170, 255, 255);
const ImU32 kTrailColour = IM_COL32(90, 170, 255, 150);
const ImU32 kRewardColour = IM_COL32(255, 220, 70, 255);
const ImU32 kText = IM_COL32(220, 222, 228, 255);
const ImU32 kDim = IM_COL32(150, 154, 164, 255);

ImVec4 Colour(ImU32 c) { return ImGui::ColorConvertU32ToFloat4(c); }


}  // namespace

// ---- settings --------------------------------------------------------------------------

ClickerLoopConfig ClickerConfigOf(const ClickerViewSettings& s) {
    ClickerLoopConfig c;
    c.seed = s.seed;
    c.scene.seed = s.seed;
    c.step_seconds = s.step_seconds;
    c.episode_seconds = s.episode_seconds;
    c.explore_episodes = s.explore_episodes;
    return c;
}

ClickerView::ClickerView() : m_loop(std::make_unique<ClickerLoop>(ClickerConfigOf(m_settings))) { m_edit = m_settings; }

ClickerView::~ClickerView() { m_job.Stop(); }

// ---- runs ----------------------------------------------------------------------------------

void ClickerView::Replace(std::unique_ptr<ClickerLoop> loop) {
    m_job.Discard();
    m_loop = std::move(loop);
    m_flash = 0;
    m_last_press.clear();
    m_last_answer.clear();
    m_last_answer_error.clear();
    m_context_steps = ~0ull;
    m_plot = {};
}

void ClickerView::Reset(ViewHost& host) {
    try {
        auto loop = std::make_unique<ClickerLoop>(ClickerConfigOf(m_edit));
        m_settings = m_edit;
        Replace(std::move(loop));
    } catch (const InputError& e) {
        return host.SetError(std::string("cannot reset: ") + e.what());
    }
    m_record = true;
    m_run_id.clear();
    m_stored = 0;
    m_store_failed = false;
    m_scripted_steps = 0;
    m_list_runs = true;  // a stored run: the navigator lists the store
    m_runs_loaded = false;
    host.SetStatus("new clicker run: it is stored from its first reward decision; Resume (or Space) to start");
}

void ClickerView::Reopen(ViewHost& host, const std::string& run_id) {
    ExperimentStore* store = host.Store();
    if (!store) return;
    try {
        const std::optional<RunRecord> record = store->FindRun(run_id, kClickerFamily);
        if (!record) return host.SetError("no clicker run " + run_id + " in " + store->Path());
        const ClickerStoredRun run = ReopenClickerRun(*record);
        const std::vector<ClickerTuple> tuples = StoredClickerTuples(store->Results(record->id));
        auto loop = std::make_unique<ClickerLoop>(ClickerLoop::Rebuild(run.spec.config, tuples));
        ClickerViewSettings s = m_settings;
        s.seed = run.spec.config.seed;
        s.step_seconds = run.spec.config.step_seconds;
        s.episode_seconds = run.spec.config.episode_seconds;
        s.explore_episodes = run.spec.config.explore_episodes;
        m_settings = s;
        m_edit = s;
        Replace(std::move(loop));
        m_record = true;
        m_run_id = record->id;
        m_stored = tuples.size();
        m_store_failed = false;
        m_paused = true;
        m_scripted_steps = 0;
        host.SetStatus("reopened clicker run " + record->id + " after " + std::to_string(tuples.size()) +
                       " tuples: Resume to go on");
    } catch (const std::exception& e) {
        host.SetError("cannot reopen run " + run_id + ": " + e.what());
    }
}

void ClickerView::StoreTuples(ViewHost& host) {
    if (!m_record || m_store_failed || m_stored >= m_loop->Tuples().size()) return;
    ExperimentStore* store = host.Store();
    if (!store) {
        m_store_failed = true;  // the error bar says why; not asked again every frame
        return;
    }
    try {
        if (m_run_id.empty()) {
            ClickerRunSpec spec;
            spec.config = m_loop->Config();
            spec.model = host.CurrentModelSpec().name;
            spec.server = host.CurrentModelSpec().base_url.empty() ? "builtin" : host.CurrentModelSpec().base_url;
            spec.rewarder = kClickerPerson;
            m_run_id = CreateClickerRun(*store, spec).run.id;
            m_runs_loaded = false;  // the navigator lists it
        }
        StoreNewClickerTuples(*store, m_run_id, *m_loop, &m_stored);
    } catch (const std::exception& e) {
        m_store_failed = true;
        host.SetError(std::string("clicker run not stored: ") + e.what());
    }
}

// ---- the clock and the model -------------------------------------------------------------

bool ClickerView::AskModel(ViewHost& host) {
    if (m_job.Running()) return true;
    const std::optional<ClickerModelRequest> pending = m_loop->PendingRequest();
    if (!pending) return true;
    const std::string name = host.CurrentModelSpec().name;
    if (!m_model || m_model_name != name) {
        std::string error;
        std::unique_ptr<Model> model = host.CreateModel(&error);
        if (!model) {
            m_paused = true;
            host.SetError("the clicker loop needs a model: " + error);
            return false;
        }
        m_model = std::move(model);
        m_model_name = name;
    }
    std::shared_ptr<Model> model = m_model;
    const std::uint64_t step = pending->step;
    const CompletionRequest request = pending->request;
    const std::string error = m_job.Start({.name = "Asking " + name, .total = 1, .model = model, .quick = true},
                                          [model, step, request](Job<Answer>::Context& job) {
                                              job.Emit({step, FirstCompletion(*model, request)});
                                              job.AddProgress();
                                          });
    if (!error.empty()) host.SetError(error);
    return true;
}

void ClickerView::PollModel(ViewHost& host) {
    Job<Answer>::Update update = m_job.Poll();
    for (const Answer& a : update.results) {
        const ClickerAnswerResult r = m_loop->ApplyCompletion(a.step, a.completion);
        if (!r.accepted) continue;
        m_last_answer = a.completion.text;
        m_last_answer_error = r.valid ? "" : r.error;
    }
    if (update.finished && !update.failure.empty()) host.SetError("model: " + update.failure);
}

void ClickerView::Advance(ViewHost& host, double seconds) {
    PollModel(host);
    double left = std::max(0.0, seconds);
    for (int guard = 0; guard < 64; ++guard) {
        if (m_loop->WaitingForModel()) {
            if (!AskModel(host)) break;
            PollModel(host);  // a built-in has answered already
            if (m_loop->WaitingForModel()) break;  // a server: the clock waits for it
        }
        // A step due exactly now is taken even by Advance(0).
        left = m_loop->Advance(left);
        if (!m_loop->WaitingForModel()) break;  // all of `seconds` used
    }
    StoreTuples(host);
}

void ClickerView::Tick(ViewHost& host) {
    if (ImGui::GetFrameCount() == m_last_frame) return;
    m_last_frame = ImGui::GetFrameCount();
    if (m_flash > 0) --m_flash;
    PollInputs();
    const double dt = m_paused ? 0.0 : static_cast<double>(ImGui::GetIO().DeltaTime) * m_settings.speed;
    if (m_paused) {
        PollModel(host);  // an answer asked before the pause is still taken
        StoreTuples(host);
    } else {
        Advance(host, dt);
    }
}

// ---- inputs --------------------------------------------------------------------------------

bool ClickerView::Press(const char* via) {
    const std::uint64_t move = m_loop->StepsTaken();
    const bool counted = m_loop->Press();
    if (counted) {
        m_flash = kFlashFrames;
        m_last_press = "rewarded move " + std::to_string(move) + " (" + via + ")";
    } else if (m_loop->PendingTuple() && m_loop->PendingTuple()->reward == 1) {
        m_last_press = "move " + std::to_string(move) + " is rewarded already: a second press counts once";
    } else if (m_loop->WaitingForModel()) {
        m_last_press = "the model is choosing the next move: nothing to reward";
    } else {
        m_last_press = "no move to reward yet";
    }
    return counted;
}

void ClickerView::PollInputs() {
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantTextInput) {
        if (m_settings.inputs.space && ImGui::IsKeyPressed(kSpaceKey, false)) Press("Space");
        if (m_settings.inputs.presenter &&
            (ImGui::IsKeyPressed(keys::kPageDown, false) || ImGui::IsKeyPressed(keys::kRight, false)))
            Press("presenter");
    }
    const render::GamepadButtons pads = render::PollGamepadButtons();
    m_gamepads = pads.available ? pads.connected : -1;
    if (m_settings.inputs.gamepad && pads.any_down && !m_gamepad_down) Press("gamepad");
    m_gamepad_down = pads.any_down;
}

// ---- navigator ----------------------------------------------------------------------------

void ClickerView::DrawNavigator(ViewHost& host) {
    ImGui::TextDisabled("CURRENT RUN");
    if (!m_record) ImGui::TextDisabled("from the scene (not stored)");
    else if (m_run_id.empty()) ImGui::TextDisabled("new: stored from its first tuple");
    else ImGui::TextDisabled("%s, %zu tuples", m_run_id.c_str(), m_stored);
    ImGui::Spacing();
    ImGui::TextDisabled("STORED CLICKER RUNS");
    if (!m_list_runs) {
        if (ImGui::SmallButton("List stored runs")) {
            m_list_runs = true;
            m_runs_loaded = false;
        }
        widgets::RecordItem("clicker/list_runs");
        return;
    }
    if (!m_runs_loaded) {
        m_runs_loaded = true;
        m_runs.clear();
        if (ExperimentStore* store = host.Store()) {
            try {
                m_runs = ListClickerRuns(*store);
            } catch (const std::exception& e) {
                host.SetError(std::string("cannot list clicker runs: ") + e.what());
            }
        }
    }
    if (m_runs.empty()) ImGui::TextDisabled("none yet");
    for (const RunListing& r : m_runs) {
        const bool current = r.run.id == m_run_id;
        const int done = current ? static_cast<int>(m_stored) : r.stats.done;
        const std::string label = r.run.id + "\n  " + std::to_string(done) + " tuples, " + r.run.source;
        if (ui::FittedSelectable(label, r.run.id, current) && !current) Reopen(host, r.run.id);
        widgets::RecordItem("clicker/run/" + r.run.id);
        if (ImGui::IsItemHovered())
            widgets::Tooltip("%s\n%s, %s: click to reopen and continue", label.c_str(), r.run.model.c_str(),
                              r.run.created_at.c_str());
    }
    if (ImGui::SmallButton("Refresh")) m_runs_loaded = false;
}

// ---- canvas -----------------------------------------------------------------------------------

void ClickerView::DrawControls(ViewHost& host) {
    const ClickerLoop& loop = *m_loop;
    const float line = ImGui::GetFrameHeight();
    const float button_h = std::max(2.0f * line + ImGui::GetStyle().ItemSpacing.y, 48.0f);
    const float button_w = std::clamp(ImGui::GetContentRegionAvail().x * 0.22f, 110.0f, 200.0f);
    const bool flash = m_flash > 0;
    ImGui::PushStyleColor(ImGuiCol_Button, flash ? ImVec4(1.0f, 0.82f, 0.25f, 1.0f) : ImVec4(0.18f, 0.45f, 0.25f, 1.0f));
    ImGui::PushStyleColor(ImGuiCol_ButtonHovered, flash ? ImVec4(1.0f, 0.86f, 0.35f, 1.0f) : ImVec4(0.22f, 0.55f, 0.30f, 1.0f));
    ImGui::PushStyleColor(ImGuiCol_ButtonActive, ImVec4(1.0f, 0.82f, 0.25f, 1.0f));
    ImGui::PushStyleColor(ImGuiCol_Text, flash ? ImVec4(0.1f, 0.1f, 0.1f, 1.0f) : ImVec4(1, 1, 1, 1));
    if (ImGui::Button("Reward##clicker_reward", ImVec2(button_w, button_h))) Press("button");
    ImGui::PopStyleColor(4);
    widgets::RecordItem("clicker/reward");
    if (ImGui::IsItemHovered()) widgets::Tooltip("rewards the most recent move; also Space, PageDown / Right, a gamepad button");
    ImGui::SameLine();
    ImGui::BeginGroup();
    // Which move a press rewards, and how long it can still be rewarded.
    const double left = loop.TimeLeftInStep();
    const float fraction = static_cast<float>(std::clamp(left / loop.Config().step_seconds, 0.0, 1.0));
    const int step_in_episode = loop.StepsTaken() == 0 ? 0
                                                       : static_cast<int>((loop.StepsTaken() - 1) % static_cast<std::uint64_t>(loop.StepsPerEpisode())) + 1;
    char overlay[96];
    if (loop.WaitingForModel()) std::snprintf(overlay, sizeof overlay, "the model is choosing move %llu", static_cast<unsigned long long>(loop.StepsTaken()));
    else std::snprintf(overlay, sizeof overlay, "move %d/%d: %.1f s left", step_in_episode, loop.StepsPerEpisode(), left);
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram, loop.PendingTuple() && loop.PendingTuple()->reward ? Colour(kRewardColour) : ImVec4(0.35f, 0.6f, 0.95f, 1.0f));
    ImGui::ProgressBar(fraction, ImVec2(-1, line), overlay);
    ImGui::PopStyleColor();
    widgets::RecordItem("clicker/time_left");
    ImGui::TextColored(Colour(kRewardColour), "%d reward%s this episode", loop.RewardsThisEpisode(), loop.RewardsThisEpisode() == 1 ? "" : "s");
    ImGui::SameLine();
    if (!m_last_press.empty()) ImGui::TextDisabled("%s", m_last_press.c_str());
    ImGui::EndGroup();

    if (ImGui::Button(m_paused ? "Resume" : "Pause")) {
        m_paused = !m_paused;
        host.SetStatus(m_paused ? "clicker: paused (the scene clock stands still)" : "clicker: running");
    }
    widgets::RecordItem("clicker/pause");
    ImGui::SameLine();
    if (ImGui::Button("Reset")) Reset(host);
    widgets::RecordItem("clicker/reset");
    if (ImGui::IsItemHovered()) widgets::Tooltip("a new run with the inspector's settings");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(std::clamp(ImGui::GetContentRegionAvail().x * 0.45f, 60.0f, 140.0f));
    float speed = static_cast<float>(m_settings.speed);
    if (ImGui::SliderFloat("##speed", &speed, 0.25f, 4.0f, "%.2fx")) {
        m_settings.speed = std::clamp(static_cast<double>(speed), 0.25, 4.0);
        m_edit.speed = m_settings.speed;
    }
    widgets::RecordItem("clicker/speed");
    if (ImGui::IsItemHovered()) widgets::Tooltip("speed of the scene clock");
    char clock[48];
    std::snprintf(clock, sizeof clock, "scene time %.1f s", loop.Now());
    const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    if (right - ImGui::GetItemRectMax().x > ImGui::CalcTextSize(clock).x + 2 * ImGui::GetStyle().ItemSpacing.x) {
        ImGui::SameLine();
        ImGui::TextDisabled("%s", clock);
    }
}

void ClickerView::DrawCanvas(ViewHost& host) {
    Tick(host);
    const ClickerLoop& loop = *m_loop;
    std::string title = "Episode " + std::to_string(loop.Episode() + 1);
    std::string detail;
    if (loop.WaitingForModel()) detail = "waiting for " + host.CurrentModelSpec().name;
    else if (loop.Exploring()) detail = "exploring at random (first " + std::to_string(loop.Config().explore_episodes) + " episodes)";
    else detail = "moves from " + host.CurrentModelSpec().name;
    if (m_paused) detail += ", paused";
    ui::HeaderLine(title, detail, 0.0f);
    DrawControls(host);
    ImGui::Separator();

    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float legend_h = ImGui::GetTextLineHeightWithSpacing();
    const bool narrow = avail.x < 500.0f;
    const float strip_w = narrow ? 44.0f : 60.0f;
    // The table (square) and its height strip on the left, the plot beside them
    // (a narrow canvas gives the plot more of its width, so that it still draws).
    float side = std::min(avail.y - legend_h, (avail.x - strip_w) * (narrow ? 0.42f : 0.55f));
    side = std::max(60.0f, side);
    ImGui::BeginGroup();
    DrawTable(ImVec2(side, side));
    ImGui::SameLine(0, 6);
    DrawHeightStrip(ImVec2(strip_w, side));
    ImGui::EndGroup();
    ImGui::SameLine(0, 10);
    DrawDistancePlot(ImVec2(0, side));
    // The legend of the table.
    ImDrawList* dl = ImGui::GetWindowDrawList();
    auto key = [&](ImU32 colour, const char* label, bool ring) {
        const ImVec2 p = ImGui::GetCursorScreenPos();
        const float r = ImGui::GetTextLineHeight() * 0.3f;
        const ImVec2 c(p.x + r + 1, p.y + ImGui::GetTextLineHeight() * 0.5f);
        if (ring) dl->AddCircle(c, r, colour, 0, 2.0f);
        else dl->AddCircleFilled(c, r, colour);
        ImGui::Dummy(ImVec2(2 * r + 4, ImGui::GetTextLineHeight()));
        ImGui::SameLine(0, 2);
        ImGui::TextDisabled("%s", label);
        ImGui::SameLine(0, 10);
    };
    key(kEffectorColour, "hand", false);
    key(kBlockColour, "block", false);
    key(kTargetColour, "target", true);
    key(kRewardColour, "rewarded move", true);
    ImGui::NewLine();
}

void ClickerView::DrawTable(ImVec2 size) {
    const ClickerLoop& loop = *m_loop;
    const ClickerSceneConfig& c = loop.Scene().Config();
    const ClickerSceneState& s = loop.Scene().State();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##clicker_table", size);
    widgets::RecordItem("clicker/table");
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 p1(p0.x + size.x, p0.y + size.y);
    dl->AddRectFilled(p0, p1, kTableColour, 4.0f);
    dl->AddRect(p0, p1, kTableEdge, 4.0f);
    const float scale = size.x / static_cast<float>(kObservationMax);
    // Top-down: x to the right, y up (so the picture reads like a plan of the table).
    auto at = [&](double x, double y) {
        return ImVec2(p0.x + static_cast<float>(x) * scale, p1.y - static_cast<float>(y) * scale);
    };
    // A light grid every 50 units.
    for (int g = 50; g < kObservationMax; g += 50) {
        dl->AddLine(at(g, 0), at(g, kObservationMax), IM_COL32(255, 255, 255, 14));
        dl->AddLine(at(0, g), at(kObservationMax, g), IM_COL32(255, 255, 255, 14));
    }
    dl->AddCircleFilled(at(c.target_x, c.target_y), static_cast<float>(c.target_radius) * scale, IM_COL32(80, 200, 110, 50));
    dl->AddCircle(at(c.target_x, c.target_y), static_cast<float>(c.target_radius) * scale, kTargetColour, 0, 2.0f);
    dl->AddCircleFilled(at(s.block.x, s.block.y), static_cast<float>(c.block_radius) * scale, kBlockColour);
    // The trail of this episode, rewarded moves ringed.
    const std::vector<ClickerTrailPoint>& trail = loop.Trail();
    std::vector<ImVec2> points;
    std::vector<const ClickerTrailPoint*> shown;
    for (const ClickerTrailPoint& t : trail)
        if (t.episode == loop.Episode()) {
            points.push_back(at(t.effector.x, t.effector.y));
            shown.push_back(&t);
        }
    if (points.size() >= 2) dl->AddPolyline(points.data(), static_cast<int>(points.size()), kTrailColour, 0, 1.5f);
    const float mark = std::max(3.0f, 0.012f * size.x);
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (shown[i]->start) dl->AddRect(ImVec2(points[i].x - 3, points[i].y - 3), ImVec2(points[i].x + 3, points[i].y + 3), kDim);
        else dl->AddCircleFilled(points[i], 2.0f, kTrailColour);
        if (shown[i]->rewarded) dl->AddCircle(points[i], mark + 1.5f, kRewardColour, 0, 2.0f);
    }
    const ImVec2 e = at(s.effector.x, s.effector.y);
    dl->AddCircleFilled(e, mark + 1.0f, kEffectorColour);
    dl->AddCircle(e, mark + 1.0f, IM_COL32(255, 255, 255, 200), 0, 1.0f);
    if (m_flash > 0) dl->AddCircle(e, mark + 6.0f, kRewardColour, 0, 3.0f);
    char b[64];
    std::snprintf(b, sizeof b, size.x < 200 ? "to target %.1f" : "block to target %.1f", loop.Scene().BlockToTarget());
    dl->PushClipRect(p0, p1, true);
    dl->AddText(ImVec2(p0.x + 6, p0.y + 4), kText, b);
    dl->AddText(ImVec2(p0.x + 6, p1.y - ImGui::GetTextLineHeight() - 4), kDim, size.x < 200 ? "top view" : "top view, x-y (0..300)");
    dl->PopClipRect();
}

void ClickerView::DrawHeightStrip(ImVec2 size) {
    const ClickerLoop& loop = *m_loop;
    const ClickerSceneConfig& c = loop.Scene().Config();
    const ClickerSceneState& s = loop.Scene().State();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::Dummy(size);
    widgets::RecordItem("clicker/height");
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float line_h = ImGui::GetTextLineHeight();
    const float label_w = ImGui::CalcTextSize("300").x + 6;
    const ImVec2 a0(p0.x + label_w, p0.y + 1.5f * line_h + 2), a1(p0.x + size.x - 4, p0.y + size.y - 0.5f * line_h);
    dl->AddRectFilled(a0, a1, kTableColour, 3.0f);
    dl->AddText(ImVec2(p0.x + 2, p0.y), kDim, "z");
    const double top = s.effector.z > 110 || c.block_height > 110 ? kObservationMax : 120.0;
    auto y = [&](double z) { return a1.y - static_cast<float>(z / top) * (a1.y - a0.y); };
    for (double z = 0; z <= top; z += top > 200 ? 100 : 40) {
        char b[16];
        std::snprintf(b, sizeof b, "%.0f", z);
        dl->AddLine(ImVec2(a0.x - 3, y(z)), ImVec2(a0.x, y(z)), kDim);
        dl->AddText(ImVec2(a0.x - 4 - ImGui::CalcTextSize(b).x, y(z) - line_h * 0.5f), kDim, b);
    }
    dl->AddRectFilled(ImVec2(a0.x + 4, y(c.block_height)), ImVec2(a1.x - 4, a1.y), IM_COL32(235, 150, 60, 150));
    const float ey = y(std::min(s.effector.z, top));
    dl->AddCircleFilled(ImVec2((a0.x + a1.x) * 0.5f, ey), 5.0f, kEffectorColour);
}

void ClickerView::DrawDistancePlot(ImVec2 size) {
    const ClickerLoop& loop = *m_loop;
    const std::vector<double>& d = loop.EpisodeEndDistances();
    std::vector<double> xs(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) xs[i] = static_cast<double>(i + 1);
    widgets::PlotOptions options;
    options.x_label = "episode";
    options.y_label = ImGui::GetContentRegionAvail().x < 240 ? "end distance" : "block to target, episode end";
    options.fit_y_min = 0.0;
    if (d.empty()) {
        m_plot.x_min = 0.5;
        m_plot.x_max = 3.5;
        m_plot.y_min = 0.0;
        m_plot.y_max = 150.0;
    }
    if (widgets::BeginPlot("##clicker_distance", size, m_plot, options)) {
        const int explore = std::min(loop.Config().explore_episodes, static_cast<int>(std::max<std::size_t>(d.size(), 1)));
        if (explore > 0) widgets::PlotShadedX(0.5, explore + 0.5, "exploring");
        const double radius = loop.Scene().Config().target_radius;
        const double rx[2] = {0.5, static_cast<double>(std::max<std::size_t>(d.size(), 3)) + 0.5};
        const double ry[2] = {radius, radius};
        widgets::PlotStyle edge;
        edge.colour = kTargetColour;
        edge.line = widgets::PlotLineStyle::Dashed;
        widgets::PlotLine("target's edge", rx, ry, 2, edge);
        widgets::PlotStyle line;
        line.colour = kBlockColour;
        line.thickness = 2.0f;
        if (!d.empty()) {
            widgets::PlotLine("block to target", xs.data(), d.data(), static_cast<int>(d.size()), line);
            widgets::PlotScatter("##ends", xs.data(), d.data(), static_cast<int>(d.size()), line);
        }
        widgets::EndPlot();
    }
    widgets::RecordItem("clicker/plot");
}

// ---- inspector ---------------------------------------------------------------------------------

void ClickerView::DrawInspector(ViewHost& host) {
    const ImGuiTreeNodeFlags open = ImGuiTreeNodeFlags_DefaultOpen;
    if (ImGui::CollapsingHeader("Inputs", open)) {
        ImGui::TextDisabled("Reward button: always");
        ImGui::Checkbox("Space", &m_settings.inputs.space);
        widgets::RecordItem("clicker/input/space");
        ImGui::Checkbox("Presenter (PageDown, Right)", &m_settings.inputs.presenter);
        widgets::RecordItem("clicker/input/presenter");
        ImGui::Checkbox("Gamepad, any button", &m_settings.inputs.gamepad);
        widgets::RecordItem("clicker/input/gamepad");
        ImGui::PushTextWrapPos(0);
        if (m_gamepads < 0) ImGui::TextDisabled("offscreen: no gamepad (only a window polls them)");
        else ImGui::TextDisabled("%d gamepad%s connected", m_gamepads, m_gamepads == 1 ? "" : "s");
        ImGui::PopTextWrapPos();
        m_edit.inputs = m_settings.inputs;
    }
    if (ImGui::CollapsingHeader("Run", open)) {
        ui::FieldLabel("seed");
        const std::uint64_t one = 1, ten = 10;
        ImGui::InputScalar("##seed", ImGuiDataType_U64, &m_edit.seed, &one, &ten, "%llu");
        m_edit.seed = std::min<std::uint64_t>(m_edit.seed, static_cast<std::uint64_t>(kMaxSeed));
        widgets::RecordItem("clicker/seed");
        ui::FieldLabel("step s");
        float step = static_cast<float>(m_edit.step_seconds);
        if (ImGui::SliderFloat("##step", &step, 0.25f, 10.0f, "%.2f s")) m_edit.step_seconds = std::clamp(static_cast<double>(step), 0.25, 10.0);
        widgets::RecordItem("clicker/step_seconds");
        ui::FieldLabel("episode s");
        float episode = static_cast<float>(m_edit.episode_seconds);
        if (ImGui::SliderFloat("##episode", &episode, 1.0f, 120.0f, "%.0f s")) m_edit.episode_seconds = static_cast<double>(episode);
        m_edit.episode_seconds = std::clamp(m_edit.episode_seconds, m_edit.step_seconds, 600.0);
        ui::FieldLabel("explore");
        ImGui::InputInt("##explore", &m_edit.explore_episodes);
        m_edit.explore_episodes = std::clamp(m_edit.explore_episodes, 0, 100);
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("Seed, step, episode and exploration episodes apply at Reset; speed and inputs at once.");
        ImGui::PopTextWrapPos();
    }
    if (ImGui::CollapsingHeader("Model", open)) host.DrawModelPanel();
}

// ---- prompt pane ----------------------------------------------------------------------------------

void ClickerView::RefreshContext() {
    if (m_context_steps == m_loop->StepsTaken() && m_context_tuples == m_loop->Tuples().size()) return;
    m_context_steps = m_loop->StepsTaken();
    m_context_tuples = m_loop->Tuples().size();
    m_context = BuildClickerContext(m_loop->Tuples(), m_loop->Scene().Observe(), m_loop->Config().context);
}

void ClickerView::DrawPromptPane(ViewHost& host) {
    RefreshContext();
    const float width = ImGui::GetContentRegionAvail().x;
    const float height = ImGui::GetContentRegionAvail().y;
    ImGui::BeginChild("##clicker_prompt", ImVec2(width * 0.6f, height), false);
    ImGui::TextDisabled("PROMPT");
    ImGui::SameLine();
    ui::CopyButton(host, m_context.prompt, "the prompt");
    ImGui::SameLine();
    ImGui::TextDisabled("%d tokens (%s)", m_context.tokens, ClickerTokenCountName(m_context.counted_by));
    ImGui::BeginChild("##clicker_prompt_text", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
    // One tuple a line, unwrapped: a wrapped tuple would read as two.
    if (host.Fonts().mono) ImGui::PushFont(host.Fonts().mono);
    ImGui::TextUnformatted(m_context.prompt.c_str());
    if (host.Fonts().mono) ImGui::PopFont();
    widgets::RecordItem("clicker/prompt");
    ImGui::EndChild();
    ImGui::EndChild();
    ImGui::SameLine();
    ImGui::BeginChild("##clicker_balance", ImVec2(0, height), false);
    ImGui::TextDisabled("CONTEXT 0/1 BALANCE");
    int positives = 0;
    for (const ClickerTuple& t : m_loop->Tuples()) positives += t.reward;
    const int negatives = static_cast<int>(m_loop->Tuples().size()) - positives;
    ImGui::PushTextWrapPos(0);
    ImGui::Text("kept %d negatives (0) and %d positives (1)", m_context.negatives, m_context.positives);
    ImGui::TextDisabled("of %d and %d so far", negatives, positives);
    if (positives == 0)
        ImGui::TextColored(kAmber, "No positives yet: the prompt holds the %d most recent negatives only, so the model "
                                   "sees the format and what earned no click.",
                           m_context.negatives);
    else
        ImGui::TextDisabled("Balanced: as many negatives as positives, the most recent of each, within %d tokens.",
                            m_loop->Config().context.token_budget);
    if (m_context.over_budget) ImGui::TextColored(kRed, "the query alone is over the token budget");
    if (!m_last_answer.empty() || !m_last_answer_error.empty()) {
        ImGui::Separator();
        ImGui::TextDisabled("last answer");
        ui::MonoText(host, m_last_answer.empty() ? std::string("(empty)") : m_last_answer);
        if (!m_last_answer_error.empty()) ImGui::TextColored(kRed, "invalid (%s): a seeded random move instead", m_last_answer_error.c_str());
    }
    if (m_loop->InvalidAnswerCount() > 0) ImGui::TextColored(kAmber, "%d invalid answers so far", m_loop->InvalidAnswerCount());
    ImGui::PopTextWrapPos();
    ImGui::EndChild();
}

// ---- scene state -----------------------------------------------------------------------------------

nlohmann::json ClickerView::SaveState() const {
    nlohmann::json j;
    j["seed"] = m_settings.seed;
    j["step_seconds"] = m_settings.step_seconds;
    j["episode_seconds"] = m_settings.episode_seconds;
    j["explore_episodes"] = m_settings.explore_episodes;
    j["speed"] = m_settings.speed;
    j["paused"] = m_paused;
    j["inputs"] = {{"space", m_settings.inputs.space}, {"presenter", m_settings.inputs.presenter}, {"gamepad", m_settings.inputs.gamepad}};
    if (m_record && !m_run_id.empty()) {
        j["run"] = m_run_id;  // a session: reopened from the store
    } else if (!m_record) {
        nlohmann::json tuples = nlohmann::json::array();
        for (const ClickerTuple& t : m_loop->Tuples()) tuples.push_back(ClickerTupleJson(t));
        j["tuples"] = tuples;
    }
    return j;
}

void ClickerView::LoadState(JsonFields& f) {
    ClickerViewSettings s;
    s.seed = static_cast<std::uint64_t>(f.Integer("seed", 0, 0, kMaxSeed));
    s.step_seconds = f.Number("step_seconds", s.step_seconds, 0.25, 10.0);
    s.episode_seconds = f.Number("episode_seconds", s.episode_seconds, s.step_seconds, 600.0);
    s.explore_episodes = static_cast<int>(f.Integer("explore_episodes", s.explore_episodes, 0, 100));
    s.speed = f.Number("speed", s.speed, 0.25, 4.0);
    const bool paused = f.Boolean("paused", true);
    if (f.Has("inputs")) {
        JsonFields in = f.Object("inputs");
        s.inputs.space = in.Boolean("space", true);
        s.inputs.presenter = in.Boolean("presenter", true);
        s.inputs.gamepad = in.Boolean("gamepad", true);
        in.RejectUnknown();
    }
    const std::string run = f.String("run", "");
    const std::string where = complete_ui::FieldsWhere(f);
    const ClickerLoopConfig config = ClickerConfigOf(s);
    std::vector<ClickerTuple> tuples;
    if (const nlohmann::json* list = f.Get("tuples")) {
        if (!list->is_array()) throw InputError(f.Path("tuples") + ": expected an array of tuples");
        for (std::size_t i = 0; i < list->size(); ++i)
            tuples.push_back(ClickerTupleFromJson((*list)[i], f.Path("tuples") + "[" + std::to_string(i) + "]"));
    }
    const int scripted = static_cast<int>(f.Integer("scripted_steps", 0, 0, kMaxScriptedSteps));
    const std::string rewarder = f.String("rewarder", "none");
    std::optional<ClickerRewarder> scripted_rewarder;
    if (rewarder != "none") {
        try {
            scripted_rewarder = ParseClickerRewarder(rewarder);
        } catch (const InputError&) {
            throw InputError(f.Path("rewarder") + ": unknown '" + rewarder + "'; expected none, closer-to-block or block-to-target");
        }
    }
    const bool press = f.Boolean("press", false);
    if (!run.empty() && (!tuples.empty() || scripted > 0))
        throw InputError(f.Path("run") + ": a stored run holds its own tuples; leave out tuples and scripted_steps");
    std::unique_ptr<ClickerLoop> loop;
    try {
        loop = std::make_unique<ClickerLoop>(tuples.empty() ? ClickerLoop(config) : ClickerLoop::Rebuild(config, tuples));
    } catch (const InputError& e) {
        throw InputError(where + "." + e.what());
    }
    if (scripted > 0) {
        // The person is played by the scene's rewarder, the model by the baseline.
        ClickerNearestModel model;
        RunClickerSteps(*loop, ClickerDriver{&model, scripted_rewarder, nullptr}, static_cast<std::uint64_t>(scripted));
    }
    if (press) loop->Press();
    // Nothing above threw: take it all.
    m_settings = s;
    m_edit = s;
    Replace(std::move(loop));
    if (press && m_loop->PendingTuple() && m_loop->PendingTuple()->reward) m_flash = kFlashFrames;
    m_paused = paused;
    m_record = !run.empty();
    m_open_run = run;
    m_run_id.clear();
    m_stored = 0;
    m_store_failed = false;
    m_list_runs = !run.empty();
    m_runs_loaded = false;
    m_scripted_steps = scripted;
    m_scripted_rewarder = rewarder;
}

void ClickerView::OnSceneOpened(ViewHost& host) {
    if (m_open_run.empty()) return;
    const std::string run = m_open_run;
    m_open_run.clear();
    Reopen(host, run);
}

std::string ClickerView::TextToDraw() const { return m_last_answer.substr(0, 1024) + m_last_answer_error + m_last_press; }

std::vector<Shortcut> ClickerView::Shortcuts() const {
    return {{"Space", "reward the last move (when Space is on in the inputs)"},
            {"Page Down, Right", "reward, from a presenter remote (when it is on)"},
            {"any gamepad button", "reward (when the gamepad is on)"},
            {"Esc", "pause the training"}};
}

}  // namespace gpm
