#include "app/workbench.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "app/atomic_file.h"
#include "app/jobs/stored_sweep_job.h"
#include "app/panels/panels.h"
#include "app/scene.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_models.h"
#include "tasks/prompt/alphabet_file.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/transform/arc_constraint.h"

namespace gpm {

// ---- construction and scenes ---------------------------------------------------------

Workbench::Workbench(AppState state, ArcSource source, WorkbenchFonts fonts)
    : m_source(std::move(source)), m_fonts(fonts) {
    ValidateSceneAgainstTasks(state);
    m_views = LoadViews(state);
    m_state = std::move(state);
    m_selected = m_state.arc.task.empty() ? 0 : FindTask(m_state.arc.task);
    if (const ArcTask* task = SelectedTask()) m_state.arc.task = task->id;
    if (m_state.arc.predict) PredictSelected();
    for (auto& view : m_views) view->OnSceneOpened(*this);
}

std::vector<std::unique_ptr<View>> Workbench::LoadViews(const AppState& state) const {
    std::vector<std::unique_ptr<View>> views = CreateViews();
    for (auto& view : views) {
        auto it = state.views.find(view->Name());
        if (it == state.views.end()) continue;
        JsonFields fields(it->second, "scene: " + view->Name());
        view->LoadState(fields);
        fields.RejectUnknown();
    }
    return views;
}

void Workbench::OpenView(const std::string& name, const nlohmann::json& selection) {
    for (const auto& view : m_views) {
        if (view->Name() != name) continue;
        try {
            view->Select(*this, selection);
            m_state.view = name;
        } catch (const InputError& e) {
            SetError(e.what());
        }
        return;
    }
    SetError("no view \"" + name + "\" (views: " + ViewNameList() + ")");
}

View* Workbench::ActiveView() const {
    for (const auto& view : m_views)
        if (view->Name() == m_state.view) return view.get();
    return nullptr;
}

AppState Workbench::StateForSaving() const {
    AppState s = m_state;
    for (const auto& view : m_views) s.views[view->Name()] = view->SaveState();
    return s;
}

Workbench::~Workbench() {
    m_job.Stop();
    // Views may run sweeps into the store: they stop (and join) before it closes.
    m_views.clear();
}

int Workbench::FindTask(const std::string& id) const {
    const auto& tasks = m_source.set.tasks;
    for (size_t i = 0; i < tasks.size(); ++i)
        if (tasks[i].id == id) return static_cast<int>(i);
    return -1;
}

void Workbench::ValidateSceneAgainstTasks(const AppState& s) const {
    if (m_source.set.tasks.empty()) throw InputError(m_source.label + ": no tasks loaded");
    int index = 0;
    if (!s.arc.task.empty()) {
        index = FindTask(s.arc.task);
        if (index < 0)
            throw InputError("arc.task: task \"" + s.arc.task + "\" is not in " + m_source.label + " (" +
                             std::to_string(m_source.set.tasks.size()) + " tasks)");
    }
    const ArcTask& task = m_source.set.tasks[static_cast<size_t>(index)];
    if (s.arc.test_index >= static_cast<int>(task.test.size()))
        throw InputError("arc.test: task " + task.id + " has " + std::to_string(task.test.size()) +
                         " test inputs, index " + std::to_string(s.arc.test_index) + " does not exist");
    for (const auto& slot : s.arc.order)
        if (slot.index >= static_cast<int>(task.train.size()))
            throw InputError("arc.order: task " + task.id + " has " + std::to_string(task.train.size()) +
                             " train pairs, example " + std::to_string(slot.index) + " does not exist");
}

std::optional<std::string> Workbench::ApplyScene(const AppState& scene) {
    if (m_job.Running()) return std::string("a job is running: cancel it before opening a scene");
    std::vector<std::unique_ptr<View>> views;
    try {
        ValidateSceneAgainstTasks(scene);
        views = LoadViews(scene);
    } catch (const InputError& e) {
        return std::string(e.what());
    }
    m_views = std::move(views);
    m_state = scene;
    alphabet_edit.clear();
    alphabet_error.clear();
    m_selected = m_state.arc.task.empty() ? 0 : FindTask(m_state.arc.task);
    m_state.arc.task = m_source.set.tasks[static_cast<size_t>(m_selected)].id;
    scroll_to_selected = true;
    InvalidatePrompt();
    if (m_state.arc.predict) PredictSelected();
    for (auto& view : m_views) view->OnSceneOpened(*this);
    return std::nullopt;
}

void Workbench::OpenSceneFile(const std::string& path) {
    try {
        const AppState scene = LoadSceneFile(path);
        if (auto error = ApplyScene(scene)) SetError(path + ": " + *error);
        else SetStatus("opened " + path);
    } catch (const std::exception& e) {
        SetError(e.what());
    }
}

void Workbench::SaveSceneAs(const std::string& path) {
    try {
        SaveSceneFile(path, StateForSaving());
        SetStatus("saved " + path);
    } catch (const std::exception& e) {
        SetError(e.what());
    }
}

// ---- selection -----------------------------------------------------------------------

const ArcTask* Workbench::SelectedTask() const {
    const auto& tasks = m_source.set.tasks;
    if (m_selected < 0 || m_selected >= static_cast<int>(tasks.size())) return nullptr;
    return &tasks[static_cast<size_t>(m_selected)];
}

void Workbench::SelectTask(int index) {
    if (index < 0 || index >= static_cast<int>(m_source.set.tasks.size()) || index == m_selected) return;
    m_selected = index;
    m_state.arc.task = m_source.set.tasks[static_cast<size_t>(index)].id;
    m_state.arc.test_index = 0;
    m_state.arc.order.clear();  // a new task starts with its pairs in file order
    scroll_to_selected = true;
    InvalidatePrompt();
}

void Workbench::SelectTestInput(int test_index) {
    const ArcTask* task = SelectedTask();
    if (!task || test_index < 0 || test_index >= static_cast<int>(task->test.size())) return;
    m_state.arc.test_index = test_index;
    InvalidatePrompt();
}

std::vector<int> Workbench::FilteredTasks() const {
    std::string needle = m_state.arc.filter;
    std::transform(needle.begin(), needle.end(), needle.begin(), [](unsigned char c) { return std::tolower(c); });
    // "solved" / "unsolved" / "failed" filter by result as well as by name.
    std::vector<int> out;
    const auto& tasks = m_source.set.tasks;
    for (size_t i = 0; i < tasks.size(); ++i) {
        const ArcTask& t = tasks[i];
        bool keep = needle.empty() || t.id.find(needle) != std::string::npos ||
                    (!t.split.empty() && t.split.rfind(needle, 0) == 0);
        if (!keep && (needle == "solved" || needle == "failed" || needle == "unsolved")) {
            const ArcTaskResult* r = ResultFor(t.id);
            keep = needle == "solved" ? (r && r->Solved()) : (r && r->Scored() && !r->Solved());
        }
        // "over" / "fits": by the context budget, when it is shown and counted.
        if (!keep && (needle == "over" || needle == "fits") && BudgetShown() && m_budget.Ready())
            keep = m_budget.Over(i) == (needle == "over");
        if (keep) out.push_back(static_cast<int>(i));
    }
    return out;
}

// ---- prompt --------------------------------------------------------------------------

Alphabet Workbench::CurrentAlphabet() const {
    return m_state.arc.alphabet.empty() ? Alphabet::Digits() : Alphabet(m_state.arc.alphabet);
}

ArcPromptSettings Workbench::CurrentSettings() const {
    ArcPromptSettings settings;
    settings.format = m_state.arc.format;
    settings.alphabet = CurrentAlphabet();
    for (const auto& slot : m_state.arc.order)
        if (slot.included) settings.train_order.push_back(slot.index);
    return settings;
}

bool Workbench::AllExamplesLeftOut() const {
    const auto& order = m_state.arc.order;
    return !order.empty() && std::none_of(order.begin(), order.end(), [](const auto& s) { return s.included; });
}

const std::string& Workbench::CurrentPrompt() {
    const ArcTask* task = SelectedTask();
    std::string key = m_state.arc.task + "|" + std::to_string(m_state.arc.test_index) + "|" + m_state.arc.format;
    for (const auto& t : m_state.arc.alphabet) key += "|" + t;
    for (const auto& s : m_state.arc.order) key += "|" + std::to_string(s.index) + (s.included ? "+" : "-");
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
        m_prompt = BuildArcPrompt(*task, m_state.arc.test_index, settings);
    } catch (const InputError& e) {
        m_prompt_error = e.what();
    }
    return m_prompt;
}

const std::string& Workbench::PromptError() {
    CurrentPrompt();
    return m_prompt_error;
}

std::optional<std::string> Workbench::SetToken(int symbol, const std::string& token) {
    std::vector<std::string> tokens = CurrentAlphabet().Tokens();
    if (symbol < 0 || symbol >= static_cast<int>(tokens.size())) return std::string("no such symbol");
    if (token.empty()) return "symbol " + std::to_string(symbol) + ": a token cannot be empty";
    for (size_t i = 0; i < tokens.size(); ++i)
        if (static_cast<int>(i) != symbol && tokens[i] == token)
            return "symbol " + std::to_string(symbol) + ": \"" + token + "\" is already the token of symbol " +
                   std::to_string(i);
    tokens[static_cast<size_t>(symbol)] = token;
    m_state.arc.alphabet = tokens == Alphabet::Digits().Tokens() ? std::vector<std::string>{} : tokens;
    InvalidatePrompt();
    return std::nullopt;
}

std::optional<std::string> Workbench::ApplyAlphabetSpec(const std::string& spec) {
    try {
        const Alphabet alphabet = ParseAlphabetSpec(spec);
        const std::vector<AlphabetIssue> issues =
            ValidateAlphabet(alphabet, GridAlphabetRules(*FindGridFormat(m_state.arc.format)));
        if (HasRefusal(issues)) return spec + ": " + DescribeIssues(issues);
        m_state.arc.alphabet = alphabet.Tokens() == Alphabet::Digits().Tokens() ? std::vector<std::string>{} : alphabet.Tokens();
        alphabet_edit.clear();
        alphabet_error.clear();
        InvalidatePrompt();
        return std::nullopt;
    } catch (const InputError& e) {
        return std::string(e.what());
    }
}

std::optional<std::string> Workbench::SaveAlphabet(const std::string& path) const {
    if (path.empty()) return std::string("type a file name first (.json for JSON, else one token per line)");
    try {
        const Alphabet alphabet = CurrentAlphabet();
        const bool json = path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
        WriteFileAtomically(path, json ? AlphabetToJson(alphabet) : AlphabetToText(alphabet));
        return std::nullopt;
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
}

std::vector<AlphabetIssue> Workbench::AlphabetIssues() const {
    const GridFormat* format = FindGridFormat(m_state.arc.format);
    return format ? ValidateAlphabet(CurrentAlphabet(), GridAlphabetRules(*format)) : std::vector<AlphabetIssue>{};
}

void Workbench::ResetOrder() {
    m_state.arc.order.clear();
    InvalidatePrompt();
}

// ---- models and prediction ---------------------------------------------------------

void Workbench::DrawModelPanel() { DrawModelSettings(*this); }

std::vector<std::string> Workbench::ModelNames() const {
    std::vector<std::string> names = KnownModelNames();
    if (std::find(names.begin(), names.end(), m_state.model.name) == names.end()) names.push_back(m_state.model.name);
    return names;
}

ModelSpec Workbench::CurrentModelSpec() const {
    ModelSpec spec;
    spec.name = m_state.model.name;
    spec.base_url = m_state.model.base_url;
    spec.endpoint = m_state.model.endpoint;
    spec.api_key_env = m_state.model.api_key_env;
    spec.concurrency = m_state.model.concurrency;
    return spec;
}

std::unique_ptr<Model> Workbench::CreateModel(std::string* error) const {
    auto model = gpm::CreateModel(CurrentModelSpec(), error);
    if (!model) return nullptr;
    return std::make_unique<LoggedModel>(std::move(model), m_log);
}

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

void Workbench::PredictSelected() {
    const ArcTask* task = SelectedTask();
    if (!task) return;
    std::string error;
    std::shared_ptr<Model> model = CreateModel(&error);
    if (!model) {
        SetError(error);
        return;
    }
    const ArcPromptSettings settings = CurrentSettings();
    if (AllExamplesLeftOut()) {
        SetError("cannot predict: every example is left out of the prompt");
        return;
    }
    Model* raw = model.get();
    const ArcTask task_copy = *task;
    const CompletionRequest params = SamplingParams(m_state.model, settings);
    // A baseline answers in place, a server on the worker so the window stays live.
    const std::string refused =
        m_job.Start({.name = "Asking " + model->Name(), .total = 1, .model = model, .quick = true},
                    [raw, task_copy, settings, params](Job<ArcTaskResult>::Context& job) {
                        job.Emit(RunArcTask(task_copy, settings, *raw, params));
                        job.AddProgress();
                    });
    if (!refused.empty()) return SetError(refused);
    m_predicting = model->Name();
    m_predicted_task = task->id;
    PollJob();
}

const ArcTaskResult* Workbench::ResultFor(const std::string& task_id) const {
    auto it = m_results.find(task_id);
    return it == m_results.end() ? nullptr : &it->second;
}

// ---- evaluate-all job ------------------------------------------------------------------

ExperimentStore* Workbench::Store() {
    if (m_store) return m_store.get();
    try {
        m_store = std::make_unique<ExperimentStore>(ResolveStorePath(""));
    } catch (const std::exception& e) {
        SetError(std::string("cannot open the experiment store: ") + e.what() + " (set $GPM_STORE to another file)");
    }
    return m_store.get();
}

void Workbench::StartEvaluateFiltered() {
    if (m_job.Running()) return SetError("a job is running: wait for it or cancel it (Esc)");
    std::vector<int> indices = FilteredTasks();
    if (indices.empty()) return SetError("no task is shown: clear the filter to evaluate");
    ExperimentStore* store = Store();
    if (!store) return;
    ArcSweepSpec spec;
    spec.arc_dir = m_source.path;
    spec.split = m_state.data.split;
    spec.model = CurrentModelSpec();
    const ArcPromptSettings settings = CurrentSettings();
    spec.format = settings.format;
    spec.alphabet = settings.alphabet;  // every task uses its own pairs in file order
    spec.params = SamplingParams(m_state.model);
    spec.params.samples = 1;
    spec.constrain = m_state.model.constrain;
    for (int index : indices) spec.task_ids.push_back(m_source.set.tasks[static_cast<size_t>(index)].id);
    try {
        StartSweep(std::make_shared<ArcSweep>(CreateArcSweep(*store, spec)));
    } catch (const std::exception& e) {
        SetError(e.what());
    }
}

void Workbench::ResumeLastRun() {
    if (m_job.Running()) return SetError("a job is running: wait for it or cancel it (Esc)");
    ExperimentStore* store = Store();
    if (!store) return;
    try {
        auto sweep = std::make_shared<ArcSweep>(ReopenArcSweep(*store, "last"));
        if (sweep->spec.arc_dir != SourcePathKey(m_source.path))
            return SetError("the last ARC run (" + sweep->run.id + ") is over " + sweep->spec.arc_dir +
                            ": open that folder (gpm --arc-dir) to resume it");
        StartSweep(std::move(sweep));
    } catch (const std::exception& e) {
        SetError(e.what());
    }
}

void Workbench::StartSweep(std::shared_ptr<ArcSweep> sweep) {
    std::string error;
    std::shared_ptr<SweepModelChain> chain =
        SweepModelChain::Create(sweep->spec.model, *m_store, CachePolicy::Auto, &error, m_log);
    if (!chain) return SetError(error);
    m_sweep_chain = chain;
    m_run_id = sweep->run.id;
    ExperimentStore* store = m_store.get();  // outlives the job: ~Workbench stops it first
    const int concurrency = DefaultConcurrency(sweep->spec.model);
    const std::string name = (sweep->run.status == kRunRunning && sweep->Total() > 0 ? "Run " : "Resuming run ") +
                             sweep->run.id;
    m_job.Start({.name = name, .total = sweep->Total(), .model = ChainModel(chain)},
                [sweep, chain, store, concurrency](Job<ArcTaskResult>::Context& job) {
                    RunStoredSweep<ArcTaskResult>(
                        job, concurrency,
                        [&](const SweepControl& control) {
                            const ArcSweepOutcome outcome = RunArcSweep(*sweep, chain->Get(), *store, control);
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
    SetStatus("run " + m_run_id + ": " + std::to_string(sweep->Total()) + " test inputs, stored in " + m_store->Path());
}

// Requests in flight end too; the items they leave are not stored (a resume redoes them).
void Workbench::CancelJob() { m_job.Cancel(); }

std::string Workbench::JobLabel() const { return m_job.Label(); }

void Workbench::PollJob() {
    Job<ArcTaskResult>::Update update = m_job.Poll();
    for (ArcTaskResult& r : update.results) {
        // A sweep reports test inputs one at a time: merge them by index.
        ArcTaskResult& held = m_results[r.task_id];
        if (held.task_id != r.task_id) held = ArcTaskResult{r.task_id, r.split, {}};
        for (ArcTestResult& t : r.tests) {
            auto it = std::find_if(held.tests.begin(), held.tests.end(),
                                   [&](const ArcTestResult& h) { return h.test_index == t.test_index; });
            if (it != held.tests.end()) *it = std::move(t);
            else held.tests.push_back(std::move(t));
        }
        std::sort(held.tests.begin(), held.tests.end(),
                  [](const ArcTestResult& a, const ArcTestResult& b) { return a.test_index < b.test_index; });
    }
    if (update.finished && !m_predicting.empty()) {
        if (!update.failure.empty()) {
            SetError(update.failure);
        } else if (const ArcTaskResult* r = ResultFor(m_predicted_task)) {
            SetStatus(m_predicted_task + ": " +
                      (r->Scored() ? (r->Solved() ? "solved" : "not solved") : "predicted (no answer to score against)") +
                      " by " + m_predicting);
        }
        m_predicting.clear();
    }
    if (update.finished && m_sweep_chain) {
        int solved = 0, scored = 0;
        for (const auto& [id, r] : m_results) {
            scored += r.Scored();
            solved += r.Solved();
        }
        std::string status = std::to_string(solved) + " of " + std::to_string(scored) + " scored tasks solved";
        if (!m_run_id.empty() && m_sweep_chain) {
            status += "  (run " + m_run_id + (m_job.Done() < m_job.Total() ? ", cancelled: Run > Resume continues it" : "") +
                      "; " + std::to_string(m_sweep_chain->Cache().Hits()) + " from the cache)";
        }
        SetStatus(status);
        if (!update.failure.empty()) SetError("the sweep stopped: " + update.failure);
        m_sweep_chain.reset();
    }
}

// ---- merge marks ----------------------------------------------------------------------

const Workbench::MergeMarks* Workbench::CurrentMergeMarks() {
    if (!BudgetShown() || m_merge_marks.grids.empty()) return nullptr;
    return m_merge_marks.prompt == CurrentPrompt() ? &m_merge_marks : nullptr;
}

// ---- context budget -------------------------------------------------------------------

void Workbench::UpdateBudget() {
    if (!BudgetShown()) return;
    BudgetSettings settings;
    settings.format = m_state.arc.format;
    settings.alphabet = CurrentAlphabet();
    settings.encoding = m_state.arc.tokens.encoding;
    settings.context = m_state.arc.tokens.context;
    settings.reserve = m_state.arc.tokens.reserve;
    m_budget.Update(m_source.set.tasks, settings);
    m_budget.Poll();
}

// ---- text the fonts must cover ----------------------------------------------------------

std::string Workbench::TextToDraw() const {
    std::string text;
    const Alphabet alphabet = CurrentAlphabet();
    for (const auto& token : alphabet.Tokens()) text += token;
    text += m_state.arc.filter;
    text += m_error;
    text += m_status;
    if (const View* view = ActiveView()) text += view->TextToDraw();
    if (const ArcTask* task = SelectedTask())
        if (const ArcTaskResult* r = ResultFor(task->id))
            for (const auto& t : r->tests) text += t.completion.text.substr(0, 4096);
    return text;
}

}  // namespace gpm
