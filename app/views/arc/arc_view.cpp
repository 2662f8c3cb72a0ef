// Sections: construction and scene | selection | prompt | prediction | evaluate-all
// job | merge marks and budget | keys, menu and text the fonts must cover.
#include "app/views/arc/arc_view.h"
#include "app/views/arc/grid_tools.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>

#include <imgui.h>

#include "app/store/atomic_file.h"
#include "app/jobs/stored_sweep_job.h"
#include "app/models/llm/openai_protocol.h"
#include "app/models/context_budget.h"
#include "app/models/truncation_check.h"
#include "app/sources/tokenizer_source.h"
#include "app/ui/keys.h"
#include "app/store/experiment_store.h"
#include "app/views/arc/arc_panels.h"
#include "app/models/model_chain.h"
#include "tasks/core/error.h"
#include "tasks/prompt/alphabet_file.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/transform/arc_constraint.h"

namespace gpm {

// ---- construction and scene ------------------------------------------------------------

ArcView::ArcView(std::shared_ptr<const ArcSource> source) : m_source(std::move(source)) {
    if (!m_source) m_source = std::make_shared<const ArcSource>();
    if (const ArcTask* task = SelectedTask()) m_state.task = task->id;
}

// The job's worker stops (and joins) before the results it writes into go.
ArcView::~ArcView() { m_job.Stop(); }

nlohmann::json ArcView::SaveState() const { return ArcStateToJson(m_state); }

void ArcView::LoadState(JsonFields& fields) {
    ArcViewState state = ArcStateFromJson(fields);
    CheckAgainstTasks(state, fields.Where());
    m_state = std::move(state);
    m_selected = m_state.task.empty() ? 0 : FindTask(m_state.task);
    if (const ArcTask* task = SelectedTask()) m_state.task = task->id;
    m_panels.alphabet_edit.clear();
    m_panels.alphabet_error.clear();
    m_panels.scroll_to_selected = true;
    // A scene that names no run keeps the run shown; one that names another has it
    // read on the next Tick.
    if (m_state.run.empty()) m_state.run = m_run.run.id;
    InvalidatePrompt();
}

void ArcView::OnSceneOpened(ViewHost& host) {
    if (m_state.predict) PredictSelected(host);
}

int ArcView::FindTask(const std::string& id) const {
    const auto& tasks = m_source->set.tasks;
    for (size_t i = 0; i < tasks.size(); ++i)
        if (tasks[i].id == id) return static_cast<int>(i);
    return -1;
}

// `where` is the section's path: "s.json: arc".
void ArcView::CheckAgainstTasks(const ArcViewState& s, const std::string& where) const {
    if (m_source->path.empty()) return;  // a view made to check the section alone
    int index = 0;
    if (!s.task.empty()) {
        index = FindTask(s.task);
        if (index < 0)
            throw InputError(where + ".task: task \"" + s.task + "\" is not in " + m_source->label + " (" +
                             std::to_string(m_source->set.tasks.size()) + " tasks)");
    }
    if (m_source->set.tasks.empty()) return;
    const ArcTask& task = m_source->set.tasks[static_cast<size_t>(index)];
    if (s.test_index >= static_cast<int>(task.test.size()))
        throw InputError(where + ".test: task " + task.id + " has " + std::to_string(task.test.size()) +
                         " test inputs, index " + std::to_string(s.test_index) + " does not exist");
    for (const auto& slot : s.order)
        if (slot.index >= static_cast<int>(task.train.size()))
            throw InputError(where + ".order: task " + task.id + " has " + std::to_string(task.train.size()) +
                             " train pairs, example " + std::to_string(slot.index) + " does not exist");
}

std::string ArcView::DataLabel() const { return m_source->label; }

std::string ArcView::OpenTaskFolder(ViewHost& host, const std::string& dir, const std::string& split) {
    if (m_job.Running()) return "a job is running: wait for it or cancel it (Esc)";
    std::shared_ptr<const ArcSource> loaded;
    try {
        loaded = std::make_shared<const ArcSource>(LoadArcSource(dir, "", split));
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
    if (loaded->set.tasks.empty()) return dir + ": no ARC task files here";
    m_budget.Forget();  // its worker reads the old tasks
    m_source = std::move(loaded);
    m_selected = 0;
    m_state.task = m_source->set.tasks.front().id;
    m_state.test_index = 0;
    m_state.order.clear();
    m_state.filter.clear();
    m_state.run.clear();
    m_run = ArcShownRun{};
    m_run_loaded.clear();
    m_predictions.clear();
    m_panels.human = HumanAnswerState{};
    m_panels.example_tokens_key.clear();
    m_panels.scroll_to_selected = true;
    InvalidatePrompt();
    host.SetDataSource(m_source->path, m_source->split, m_source->label);
    host.SetStatus(std::to_string(m_source->set.tasks.size()) + " tasks from " + m_source->label +
                   (m_source->set.errors.empty() ? "" : ", " + std::to_string(m_source->set.errors.size()) + " files skipped"));
    return "";
}

void ArcView::DrawNavigator(ViewHost& host) { DrawArcNavigator(*this, host); }
void ArcView::DrawCanvas(ViewHost& host) {
    DrawArcCanvas(*this, host);
    DrawTaskEditorDialog(*this, host);
}
void ArcView::DrawInspector(ViewHost& host) { DrawArcInspector(*this, host); }
void ArcView::DrawPromptPane(ViewHost& host) { DrawArcPromptPane(*this, host); }

// ---- selection -------------------------------------------------------------------------

const ArcTask* ArcView::SelectedTask() const {
    const auto& tasks = m_source->set.tasks;
    if (m_selected < 0 || m_selected >= static_cast<int>(tasks.size())) return nullptr;
    return &tasks[static_cast<size_t>(m_selected)];
}

void ArcView::SelectTask(int index) {
    if (index < 0 || index >= static_cast<int>(m_source->set.tasks.size()) || index == m_selected) return;
    m_selected = index;
    m_state.task = m_source->set.tasks[static_cast<size_t>(index)].id;
    m_state.test_index = 0;
    m_state.order.clear();  // a new task starts with its pairs in file order
    m_panels.scroll_to_selected = true;
    const PaintTool tool = m_panels.human.tool;  // the colour chosen stays chosen
    m_panels.human = HumanAnswerState{};
    m_panels.human.tool = tool;
    InvalidatePrompt();
}

void ArcView::SelectTestInput(int test_index) {
    const ArcTask* task = SelectedTask();
    if (!task || test_index < 0 || test_index >= static_cast<int>(task->test.size())) return;
    m_state.test_index = test_index;
    InvalidatePrompt();
}

std::vector<int> ArcView::FilteredTasks() const {
    std::string needle = m_state.filter;
    std::transform(needle.begin(), needle.end(), needle.begin(), [](unsigned char c) { return std::tolower(c); });
    // "solved" / "unsolved" / "failed" filter by result as well as by name.
    std::vector<int> out;
    const auto& tasks = m_source->set.tasks;
    for (size_t i = 0; i < tasks.size(); ++i) {
        const ArcTask& t = tasks[i];
        bool keep = needle.empty() || t.id.find(needle) != std::string::npos ||
                    (!t.split.empty() && t.split.rfind(needle, 0) == 0);
        if (!keep && (needle == "solved" || needle == "failed" || needle == "unsolved")) {
            const ArcTaskResult* r = RunResultFor(t.id);
            keep = needle == "solved" ? (r && r->Solved()) : (r && r->Scored() && !r->Solved());
        }
        // "over" / "fits": by the context budget, when it is shown and counted.
        if (!keep && (needle == "over" || needle == "fits") && BudgetShown() && m_budget.Ready())
            keep = m_budget.Over(i) == (needle == "over");
        if (keep) out.push_back(static_cast<int>(i));
    }
    return out;
}

// ---- prompt ----------------------------------------------------------------------------

Alphabet ArcView::CurrentAlphabet() const {
    return m_state.alphabet.empty() ? Alphabet::Digits() : Alphabet(m_state.alphabet);
}

ArcPromptSettings ArcView::CurrentSettings() const {
    ArcPromptSettings settings;
    settings.format = m_state.format;
    settings.alphabet = CurrentAlphabet();
    for (const auto& slot : m_state.order)
        if (slot.included) settings.train_order.push_back(slot.index);
    return settings;
}

bool ArcView::AllExamplesLeftOut() const {
    const auto& order = m_state.order;
    return !order.empty() && std::none_of(order.begin(), order.end(), [](const auto& s) { return s.included; });
}

const std::string& ArcView::CurrentPrompt() {
    const ArcTask* task = SelectedTask();
    std::string key = m_state.task + "|" + std::to_string(m_state.test_index) + "|" + m_state.format;
    for (const auto& t : m_state.alphabet) key += "|" + t;
    for (const auto& s : m_state.order) key += "|" + std::to_string(s.index) + (s.included ? "+" : "-");
    if (key == m_prompt_key) return m_prompt;
    m_prompt_key = key;
    m_prompt.clear();
    m_prompt_error.clear();
    if (!task) return m_prompt;
    const ArcPromptSettings settings = CurrentSettings();
    if (AllExamplesLeftOut()) {
        m_prompt_error = "every example is left out: tick at least one in the inspector";
        return m_prompt;
    }
    try {
        m_prompt = BuildArcPrompt(*task, m_state.test_index, settings);
    } catch (const InputError& e) {
        m_prompt_error = e.what();
    }
    return m_prompt;
}

const std::string& ArcView::PromptError() {
    CurrentPrompt();
    return m_prompt_error;
}

std::string ArcView::SetToken(int symbol, const std::string& token) {
    std::vector<std::string> tokens = CurrentAlphabet().Tokens();
    if (symbol < 0 || symbol >= static_cast<int>(tokens.size())) return std::string("no such symbol");
    if (token.empty()) return "symbol " + std::to_string(symbol) + ": a token cannot be empty";
    for (size_t i = 0; i < tokens.size(); ++i)
        if (static_cast<int>(i) != symbol && tokens[i] == token)
            return "symbol " + std::to_string(symbol) + ": \"" + token + "\" is already the token of symbol " +
                   std::to_string(i);
    tokens[static_cast<size_t>(symbol)] = token;
    m_state.alphabet = tokens == Alphabet::Digits().Tokens() ? std::vector<std::string>{} : tokens;
    InvalidatePrompt();
    return "";
}

std::string ArcView::ApplyAlphabetSpec(const std::string& spec) {
    try {
        const Alphabet alphabet = ParseAlphabetSpec(spec);
        const std::vector<AlphabetIssue> issues =
            ValidateAlphabet(alphabet, GridAlphabetRules(*FindGridFormat(m_state.format)));
        if (HasRefusal(issues)) return spec + ": " + DescribeIssues(issues);
        m_state.alphabet = alphabet.Tokens() == Alphabet::Digits().Tokens() ? std::vector<std::string>{} : alphabet.Tokens();
        m_panels.alphabet_edit.clear();
        m_panels.alphabet_error.clear();
        InvalidatePrompt();
        return "";
    } catch (const InputError& e) {
        return std::string(e.what());
    }
}

std::string ArcView::SaveAlphabet(const std::string& path) const {
    if (path.empty()) return std::string("type a file name first (.json for JSON, else one token per line)");
    try {
        const Alphabet alphabet = CurrentAlphabet();
        const bool json = path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
        WriteFileAtomically(path, json ? AlphabetToJson(alphabet) : AlphabetToText(alphabet));
        return "";
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
}

std::vector<AlphabetIssue> ArcView::AlphabetIssues() const {
    const GridFormat* format = FindGridFormat(m_state.format);
    return format ? ValidateAlphabet(CurrentAlphabet(), GridAlphabetRules(*format)) : std::vector<AlphabetIssue>{};
}

void ArcView::ResetOrder() {
    m_state.order.clear();
    InvalidatePrompt();
}

// ---- prediction --------------------------------------------------------------------------

namespace {
CompletionRequest SamplingParams(const ModelSettings& m) {
    CompletionRequest params;
    params.temperature = m.temperature;
    params.top_p = m.top_p;
    params.max_tokens = m.max_tokens;
    params.seed = m.seed;
    params.logprobs = m.logprobs;
    return params;
}

// With the constraint, for one format and alphabet.
CompletionRequest SamplingParams(const ModelSettings& m, const ArcPromptSettings& settings) {
    CompletionRequest params = SamplingParams(m);
    if (const GridFormat* format = FindGridFormat(settings.format); format && m.constrain)
        params.constraint = ArcAnswerConstraint(*format, settings.alphabet);
    return params;
}
}  // namespace

void ArcView::PredictSelected(ViewHost& host) {
    const ArcTask* task = SelectedTask();
    if (!task) return;
    if (AllExamplesLeftOut()) return host.SetError("cannot predict: every example is left out of the prompt");
    if (m_job.Running()) return host.SetError("a job is running: wait for it or cancel it (Esc)");
    std::string unchecked;
    if (const std::string refused = BudgetRefusal(host, CurrentPrompt(), &unchecked); !refused.empty())
        return host.SetError(refused);
    std::string error;
    std::shared_ptr<Model> model = host.CreateModel(&error);
    if (!model) return host.SetError(error);
    const ArcPromptSettings settings = CurrentSettings();
    Model* raw = model.get();
    const ArcTask task_copy = *task;
    const CompletionRequest params = SamplingParams(host.PanelModel(), settings);
    // A baseline answers in place, a server on the worker so the window stays live.
    const std::string refused =
        m_job.Start({.name = "Asking " + model->Name(), .total = 1, .model = model, .quick = true},
                    [raw, task_copy, settings, params](Job<ArcTaskResult>::Context& job) {
                        job.Emit(RunArcTask(task_copy, settings, *raw, params));
                        job.AddProgress();
                    });
    if (!refused.empty()) return host.SetError(refused);
    m_predicting = model->Name();
    m_predicting_origin = OriginOf(host.CurrentModelSpec());
    m_predicted_task = task->id;
    if (!unchecked.empty()) host.SetStatus("prompt length not checked against the context: " + unchecked);
    PollJob(host);
}

std::string ArcView::BudgetRefusal(ViewHost& host, const std::string& prompt, std::string* unchecked) {
    const ModelSpec spec = host.CurrentModelSpec();
    if (IsBuiltinModel(spec) || prompt.empty()) return "";  // baselines have no context to overflow
    const std::string& encoding = m_state.tokens.encoding;
    if (m_counter_encoding != encoding) {
        m_counter_encoding = encoding;
        m_counter_error.clear();
        m_counter = LoadEncoding(encoding, &m_counter_error);
    }
    if (!m_counter) {
        if (unchecked) *unchecked = m_counter_error;
        return "";
    }
    const ModelSettings& m = host.PanelModel();
    const size_t tokens = m_counter->Count(prompt);
    if (tokens + static_cast<size_t>(m.reserve) <= static_cast<size_t>(m.context)) return "";
    return "not sent: the prompt has " + std::to_string(tokens) + " tokens (" + encoding + ") and the answer needs " +
           std::to_string(m.reserve) + ", more than the model's context of " + std::to_string(m.context) +
           ". Leave examples out, use a denser format, or set the context and answer room in the model panel";
}

// ---- results on screen ---------------------------------------------------------------------

const ArcShown* ArcView::Shown(const std::string& task_id) const {
    const auto p = m_predictions.find(task_id);
    const auto r = m_run.tasks.find(task_id);
    const ArcShown* prediction = p == m_predictions.end() ? nullptr : &p->second;
    const ArcShown* stored = r == m_run.tasks.end() ? nullptr : &r->second;
    if (!prediction || !stored) return prediction ? prediction : stored;
    return prediction->sequence > stored->sequence ? prediction : stored;
}

const ArcTaskResult* ArcView::ResultFor(const std::string& task_id) const {
    const ArcShown* shown = Shown(task_id);
    return shown ? &shown->result : nullptr;
}

const ArcTaskResult* ArcView::RunResultFor(const std::string& task_id) const {
    const auto it = m_run.tasks.find(task_id);
    return it == m_run.tasks.end() ? nullptr : &it->second.result;
}

std::string ArcView::StaleReason(ViewHost& host) {
    const ArcTask* task = SelectedTask();
    const ArcShown* shown = task ? Shown(task->id) : nullptr;
    if (!shown || !shown->Test(m_state.test_index)) return "";
    return gpm::StaleReason(*shown, m_state.test_index, CurrentPrompt(), OriginOf(host.CurrentModelSpec()));
}

std::vector<RunListing> ArcView::RunsHere(ViewHost& host) {
    std::vector<RunListing> here;
    ExperimentStore* store = host.Store();
    if (!store || m_source->path.empty()) return here;
    const std::string key = SourcePathKey(m_source->path);
    try {
        for (RunListing& listing : store->ListRuns())
            if (listing.run.family == "arc" && listing.run.source == key) here.push_back(std::move(listing));
    } catch (const std::exception& e) {
        host.SetError(e.what());
    }
    return here;
}

std::string ArcView::ShowRun(ViewHost& host, const std::string& id_or_last) {
    if (m_job.Running()) return "a job is running: wait for it or cancel it (Esc)";
    if (id_or_last.empty()) {
        m_run = ArcShownRun{};
        m_state.run.clear();
        m_run_loaded.clear();
        return "";
    }
    ExperimentStore* store = host.Store();
    if (!store) return "no experiment store";
    try {
        std::optional<RunRecord> run = store->FindRun(id_or_last, "arc");
        if (!run) return "no ARC run \"" + id_or_last + "\" in " + store->Path();
        if (m_source->path.empty() || run->source != SourcePathKey(m_source->path))
            return "run " + run->id + " is over " + run->source + ", not over " + m_source->label +
                   ": open that folder (gpm --arc-dir) to see it";
        m_run = LoadShownRun(*store, *run, ++m_sequence);
        m_state.run = run->id;
        m_run_loaded = run->id;
        return "";
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
}

// ---- undo and redo of prompt edits ---------------------------------------------------------

void ArcView::TrackPromptEdit() {
    const PromptEdit now = CurrentEdit();
    if (m_edit_task != m_state.task) {  // another task: its own history
        m_edit_task = m_state.task;
        m_undo.clear();
        m_redo.clear();
    } else if (now != m_last_edit) {
        constexpr size_t kMaxSteps = 200;
        m_undo.push_back(m_last_edit);
        if (m_undo.size() > kMaxSteps) m_undo.erase(m_undo.begin());
        m_redo.clear();
    }
    m_last_edit = now;
}

void ArcView::ApplyEdit(const PromptEdit& edit) {
    m_state.format = edit.format;
    m_state.alphabet = edit.alphabet;
    m_state.order = edit.order;
    m_last_edit = edit;
    m_panels.alphabet_edit.clear();
    m_panels.alphabet_error.clear();
    InvalidatePrompt();
}

void ArcView::UndoPromptEdit() {
    TrackPromptEdit();  // an edit made this frame is undone too
    if (m_undo.empty()) return;
    m_redo.push_back(CurrentEdit());
    ApplyEdit(m_undo.back());
    m_undo.pop_back();
}

void ArcView::RedoPromptEdit() {
    TrackPromptEdit();
    if (m_redo.empty()) return;
    m_undo.push_back(CurrentEdit());
    ApplyEdit(m_redo.back());
    m_redo.pop_back();
}

void ArcView::DrawEditMenu(ViewHost&) {
    if (ImGui::MenuItem("Undo prompt edit", "Ctrl+Z", false, CanUndoPromptEdit() && !Answering())) UndoPromptEdit();
    if (ImGui::MenuItem("Redo prompt edit", "Ctrl+Shift+Z", false, CanRedoPromptEdit() && !Answering())) RedoPromptEdit();
    ImGui::Separator();
    if (ImGui::MenuItem("Edit task as a new task...", nullptr, false, SelectedTask() != nullptr)) OpenTaskEditor();
}

void ArcView::OpenTaskEditor() {
    const ArcTask* task = SelectedTask();
    if (!task) return;
    TaskEditorState& s = m_panels.task_editor;
    s.editor.emplace(*task);
    s.error.clear();
    if (s.path.empty() || s.path.ends_with(".json")) {
        // In the working folder, not beside the task: the corpus's folders are not ours to write in.
        std::error_code ec;
        s.path = (std::filesystem::current_path(ec) / (task->id + "_edited.json")).string();
    }
    s.open = true;
}

// ---- answer yourself ------------------------------------------------------------------------

void ArcView::SetAnswering(bool on) {
    HumanAnswerState& h = m_panels.human;
    h.on = on;
    const ArcTask* task = SelectedTask();
    if (!on || !task || h.task == task->id) return;
    h.task = task->id;
    h.grids.clear();
    for (size_t t = 0; t < task->test.size(); ++t) h.grids.emplace(static_cast<int>(t), GridEditor(task->test[t].input));
}

GridEditor* ArcView::AnswerEditor() {
    HumanAnswerState& h = m_panels.human;
    const ArcTask* task = SelectedTask();
    if (!h.on || !task || h.task != task->id) return nullptr;
    const auto it = h.grids.find(m_state.test_index);
    return it == h.grids.end() ? nullptr : &it->second;
}

std::string ArcView::SubmitHumanAnswer(ViewHost& host) {
    const ArcTask* task = SelectedTask();
    if (!task || !AnswerEditor()) return "nothing to submit: press Answer yourself first";
    if (m_job.Running()) return "a job is running: wait for it or cancel it (Esc)";
    ExperimentStore* store = host.Store();
    if (!store) return "no experiment store to keep the answer in";
    std::vector<std::pair<Grid, Grid>> answers;
    for (const auto& [t, editor] : m_panels.human.grids)
        answers.emplace_back(task->test[static_cast<size_t>(t)].input, editor.Current());
    ArcSweepSpec spec;
    spec.arc_dir = m_source->path;
    spec.split = m_source->split;
    spec.model.name = kHumanModel;
    spec.model.base_url.clear();
    const ArcPromptSettings settings = CurrentSettings();
    spec.format = settings.format;
    spec.alphabet = settings.alphabet;
    spec.counter = m_state.tokens.encoding;
    spec.task_ids = {task->id};
    try {
        ArcSweep sweep = CreateArcSweep(*store, spec);
        HumanModel human(std::move(answers));
        const ArcSweepOutcome outcome = RunArcSweep(sweep, human, *store, SweepControl{});
        if (outcome.tasks.empty()) return "the answer was not stored (run " + sweep.run.id + ")";
        ArcShown& shown = m_predictions[task->id];
        shown = ArcShown{};
        shown.origin = {kHumanModel, sweep.run.server};
        shown.run = sweep.run.id;
        shown.sequence = ++m_sequence;
        MergeInto(shown, outcome.tasks.front());
        const ArcTaskResult& r = shown.result;
        host.SetStatus(task->id + ": " + (r.Scored() ? (r.Solved() ? "solved" : "not solved") : "answered (no answer to score against)") +
                       " by you; stored as run " + sweep.run.id + " (model human)");
        m_panels.human.on = false;
        return "";
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
}

void ArcView::ShowStoredResults(const RunRecord& run, const std::vector<ArcTaskResult>& results) {
    m_run = ArcShownRun{};
    m_run.run = run;
    const std::uint64_t sequence = ++m_sequence;
    for (const ArcTaskResult& r : results) {
        ArcShown& shown = m_run.tasks[r.task_id];
        shown.origin = {run.model, run.server};
        shown.run = run.id;
        shown.sequence = sequence;
        MergeInto(shown, r);
    }
    m_state.run = m_run_loaded = run.id;
}

// ---- evaluate-all job --------------------------------------------------------------------

void ArcView::StartEvaluateFiltered(ViewHost& host) {
    if (m_job.Running()) return host.SetError("a job is running: wait for it or cancel it (Esc)");
    std::vector<int> indices = FilteredTasks();
    if (indices.empty()) return host.SetError("no task is shown: clear the filter to evaluate");
    ExperimentStore* store = host.Store();
    if (!store) return;
    ArcSweepSpec spec;
    spec.arc_dir = m_source->path;
    spec.split = m_source->split;
    spec.model = host.CurrentModelSpec();
    const ArcPromptSettings settings = CurrentSettings();
    spec.format = settings.format;
    spec.alphabet = settings.alphabet;  // every task uses its own pairs in file order
    spec.counter = m_state.tokens.encoding;
    spec.params = SamplingParams(host.PanelModel());
    spec.params.samples = 1;
    spec.constrain = host.PanelModel().constrain;
    // Where the preset's kind cannot honour the grid constraint, the run says so (the
    // model panel shows it too); with "custom" the kind is only known once asked.
    if (spec.constrain && !IsBuiltinModel(spec.model))
        if (const auto kind = ParseServerKind(spec.model.server); kind)
            if (const GridFormat* format = FindGridFormat(spec.format))
                spec.constraint_warning = llm::ConstraintProblem(*kind, ArcAnswerConstraint(*format, spec.alphabet));
    if (!spec.constraint_warning.empty()) host.SetStatus("--constrain: " + spec.constraint_warning);
    for (int index : indices) spec.task_ids.push_back(m_source->set.tasks[static_cast<size_t>(index)].id);
    try {
        StartSweep(host, std::make_shared<ArcSweep>(CreateArcSweep(*store, spec)));
    } catch (const std::exception& e) {
        host.SetError(e.what());
    }
}

void ArcView::ResumeLastRun(ViewHost& host) {
    if (m_job.Running()) return host.SetError("a job is running: wait for it or cancel it (Esc)");
    ExperimentStore* store = host.Store();
    if (!store) return;
    try {
        auto sweep = std::make_shared<ArcSweep>(ReopenArcSweep(*store, "last"));
        if (sweep->spec.arc_dir != SourcePathKey(m_source->path))
            return host.SetError("the last ARC run (" + sweep->run.id + ") is over " + sweep->spec.arc_dir +
                                 ": open that folder (gpm --arc-dir) to resume it");
        StartSweep(host, std::move(sweep));
    } catch (const std::exception& e) {
        host.SetError(e.what());
    }
}

void ArcView::StartSweep(ViewHost& host, std::shared_ptr<ArcSweep> sweep) {
    ExperimentStore* store = host.Store();  // outlives the job: the host destroys its views first
    std::string error;
    std::shared_ptr<SweepModelChain> chain =
        SweepModelChain::Create(sweep->spec.model, *store, CachePolicy::Auto, &error, host.SharedLog());
    if (!chain) return host.SetError(error);
    m_sweep_chain = chain;
    m_run_id = sweep->run.id;
    // The navigator shows this run alone from now on: what a resume already has, then
    // each item as it finishes.
    m_run = ArcShownRun{};
    m_run.run = sweep->run;
    m_state.run = m_run_loaded = sweep->run.id;
    const ModelSettings& panel = host.PanelModel();
    const int context = panel.context, reserve = panel.reserve;
    const int concurrency = DefaultConcurrency(sweep->spec.model);
    // The prompts' own token counts notice the server truncating them (loaded on the job).
    const std::string encoding = IsBuiltinModel(sweep->spec.model) ? "" : m_state.tokens.encoding;
    const std::string name = (sweep->run.status == kRunRunning && sweep->Total() > 0 ? "Run " : "Resuming run ") +
                             sweep->run.id;
    m_job.Start({.name = name, .total = sweep->Total(), .model = ChainModel(chain)},
                [sweep, chain, store, concurrency, encoding, context, reserve](Job<ArcTaskResult>::Context& job) {
                    std::string missing;
                    std::shared_ptr<const Tokenizer> counter = encoding.empty() ? nullptr : LoadTokenizerSetting(encoding, &missing);
                    // As `gpm eval arc --context`: a prompt over the budget is stored as
                    // not sent (over_context), never sent anyway.
                    std::optional<ContextBudgetModel> budget;
                    if (counter) budget.emplace(chain->Get(), counter, context, reserve);
                    std::optional<TruncationCheckModel> checked;
                    if (counter) checked.emplace(*budget, counter);
                    Model& model = checked ? static_cast<Model&>(*checked) : chain->Get();
                    RunStoredSweep<ArcTaskResult>(
                        job, concurrency,
                        [&](const SweepControl& control) {
                            const ArcSweepOutcome outcome = RunArcSweep(*sweep, model, *store, control);
                            // Items stored by an earlier attempt: shown too.
                            for (const ArcTaskResult& r : outcome.tasks) job.Emit(r);
                        },
                        [](const ResultRecord& record) {
                            ArcTaskResult result;
                            result.task_id = record.task_id;
                            result.split = record.split;
                            result.tests.push_back(ArcTestResultFromRecord(record));
                            return result;
                        });
                });
    host.SetStatus("run " + m_run_id + ": " + std::to_string(sweep->Total()) + " test inputs, stored in " + store->Path());
}

void ArcView::PollJob(ViewHost& host) {
    Job<ArcTaskResult>::Update update = m_job.Poll();
    for (ArcTaskResult& r : update.results) {
        // A sweep reports test inputs one at a time: merged by index.
        ArcShown& held = m_predicting.empty() ? m_run.tasks[r.task_id] : m_predictions[r.task_id];
        if (m_predicting.empty()) {
            held.origin = {m_run.run.model, m_run.run.server};
            held.run = m_run.run.id;
        } else {
            held = ArcShown{};  // a prediction replaces the last one whole
            held.origin = m_predicting_origin;
        }
        held.sequence = ++m_sequence;
        MergeInto(held, std::move(r));
    }
    if (update.finished && !m_predicting.empty()) {
        if (!update.failure.empty()) {
            host.SetError(update.failure);
        } else if (const ArcTaskResult* r = ResultFor(m_predicted_task)) {
            host.SetStatus(m_predicted_task + ": " +
                           (r->Scored() ? (r->Solved() ? "solved" : "not solved") : "predicted (no answer to score against)") +
                           " by " + m_predicting);
        }
        m_predicting.clear();
    }
    if (update.finished && m_sweep_chain) {
        int solved = 0, scored = 0;
        for (const auto& [id, shown] : m_run.tasks) {
            scored += shown.result.Scored();
            solved += shown.result.Solved();
        }
        std::string status = std::to_string(solved) + " of " + std::to_string(scored) + " scored tasks solved";
        if (!m_run_id.empty()) {
            status += "  (run " + m_run_id + ": " + std::to_string(m_run.Answered()) + " of " +
                      std::to_string(m_job.Total()) + " test inputs" +
                      (m_job.Done() < m_job.Total() ? ", cancelled: Run > Resume continues it" : "") + "; " +
                      std::to_string(m_sweep_chain->Cache().Hits()) + " from the cache)";
        }
        host.SetStatus(status);
        if (!update.failure.empty()) host.SetError("the sweep stopped: " + update.failure);
        m_sweep_chain.reset();
    }
}

void ArcView::Tick(ViewHost& host) {
    PollJob(host);
    TrackPromptEdit();
    // A scene or the session names the run to show: read once from the store.
    if (!m_state.run.empty() && m_state.run != m_run_loaded && !m_job.Running()) {
        const std::string wanted = m_state.run;
        m_run_loaded = wanted;  // tried once, whatever the answer
        if (const std::string error = ShowRun(host, wanted); !error.empty()) {
            m_state.run.clear();
            host.SetError("the ARC run of the session is not shown: " + error);
        }
    }
    UpdateBudget(host.PanelModel());
}

std::optional<ViewProgress> ArcView::Progress() const {
    if (!m_job.Running()) return std::nullopt;
    return ViewProgress{m_job.Fraction(), m_job.Label()};
}

// ---- merge marks and budget ----------------------------------------------------------------

const ArcMergeMarks* ArcView::CurrentMergeMarks() {
    if (!BudgetShown() || m_merge_marks.grids.empty()) return nullptr;
    return m_merge_marks.prompt == CurrentPrompt() ? &m_merge_marks : nullptr;
}

void ArcView::UpdateBudget(const ModelSettings& model) {
    if (!BudgetShown()) return;
    BudgetSettings settings;
    settings.format = m_state.format;
    settings.alphabet = CurrentAlphabet();
    settings.encoding = m_state.tokens.encoding;
    settings.context = model.context;
    settings.reserve = model.reserve;
    m_budget.Update(m_source->set.tasks, settings);
    m_budget.Poll();
}

// ---- keys, menu and text the fonts must cover ----------------------------------------------

void ArcView::HandleShortcuts(ViewHost& host, bool typing) {
    const bool ctrl = ImGui::GetIO().KeyCtrl;
    auto pressed = [](int key) { return ImGui::IsKeyPressed(key, true); };
    if (ctrl && pressed('E') && !JobRunning()) StartEvaluateFiltered(host);
    if (typing) return;  // plain keys belong to the text field
    const std::vector<int> shown = FilteredTasks();
    const bool down = pressed(keys::kDown) || pressed('J');
    if (!shown.empty() && (down || pressed(keys::kUp) || pressed('K'))) {
        auto it = std::find(shown.begin(), shown.end(), m_selected);
        size_t pos = it == shown.end() ? 0 : static_cast<size_t>(it - shown.begin());
        if (it != shown.end()) pos = down ? std::min(pos + 1, shown.size() - 1) : (pos == 0 ? 0 : pos - 1);
        SelectTask(shown[pos]);
    }
    if (pressed('T') && !ctrl) m_state.show_truth = !m_state.show_truth;
    if (ctrl && pressed('Z') && !AnswerEditor()) ImGui::GetIO().KeyShift ? RedoPromptEdit() : UndoPromptEdit();
    if (GridEditor* editor = AnswerEditor()) {
        GridToolKeys(m_panels.human.tool, *editor, typing);
        if (pressed(keys::kEnter) && !ctrl)
            if (const std::string error = SubmitHumanAnswer(host); !error.empty()) host.SetError(error);
    }
}

void ArcView::DrawRunMenu(ViewHost& host) {
    if (ImGui::MenuItem("Evaluate tasks shown", "Ctrl+E", false, !JobRunning())) StartEvaluateFiltered(host);
    if (ImGui::MenuItem("Resume the last ARC run", nullptr, false, !JobRunning())) ResumeLastRun(host);
}

std::vector<Shortcut> ArcView::Shortcuts() const {
    return {{"Up / Down, K / J", "previous / next task"},
            {"F5, Ctrl+Enter", "predict the selected task"},
            {"T", "show or hide the expected answer"},
            {"Ctrl+E", "evaluate every task shown"},
            {"Ctrl+Z, Ctrl+Shift+Z", "undo, redo a change of format, alphabet or example order"},
            {"0 ... 9; B, F, S", "answering yourself: pick a colour; brush, fill or select"},
            {"drag; Delete, Ctrl+C, Ctrl+V", "answering yourself, cells selected: move, clear, copy, paste them"},
            {"Ctrl+Z, Ctrl+Shift+Z", "answering yourself: undo, redo"},
            {"Enter", "answering yourself: submit, scored and stored as \"human\""}};
}

std::string ArcView::TextToDraw() const {
    std::string text;
    const Alphabet alphabet = CurrentAlphabet();  // Tokens() is a reference into it
    for (const auto& token : alphabet.Tokens()) text += token;
    text += m_state.filter;
    if (const ArcTask* task = SelectedTask())
        if (const ArcTaskResult* r = ResultFor(task->id))
            for (const auto& t : r->tests) text += t.completion.text.substr(0, 4096);
    text += m_run.run.model;
    return text;
}

}  // namespace gpm
