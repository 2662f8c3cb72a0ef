// `gpm eval pcfg` (see command_eval_pcfg.h).
//
// Index: options | reading the options | tables | running a model | RunEvalPcfg |
// AddEvalPcfgCommands
#include "app/cli/command_eval_pcfg.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli/exit_codes.h"
#include "app/cli/interrupt.h"
#include "app/cli/listed_models.h"
#include "app/cli/command_batch.h"
#include "app/cli/open_store.h"
#include "app/cli/output_guard.h"
#include "app/cli/options.h"
#include "app/cli/progress_line.h"
#include "app/cli/sweep_report.h"
#include "app/models/model_factory.h"
#include "app/store/experiment_store.h"
#include "app/sweep/arc_sweep.h"
#include "app/sweep/pcfg_spread_table.h"
#include "app/sweep/pcfg_sweep.h"
#include "tasks/core/error.h"
#include "tasks/core/number_text.h"
#include "tasks/model/builtin_models.h"
#include "tasks/model/builtin_pcfg_search.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/transform/pcfg_eval.h"

namespace gpm {
namespace {

// ---- options ---------------------------------------------------------------------

struct PcfgCliOptions {
    std::string ks = "1,2,4,8,16,32";  // parsed here, so that errors say what was expected
    std::string ws = "0,1,3,7,15,31";
    int runs = 100;
    int examples = PcfgTaskOptions{}.examples;
    std::vector<std::string> models = {"builtin:identity"};
    std::string alphabet = "digits";
    std::string alphabets;  // "random:N", or "" for the one --alphabet
    unsigned long long seed = 0;
    double temperature = 0.0;
    std::string base_url, endpoint = "completions", api_key_env = "OPENAI_API_KEY";
    int concurrency = 0;     // 0 = 1 for built-ins, the model's default for servers
    ServerOptions server;    // --server, --timeout, --retries
    std::string store;       // "" = $GPM_STORE or the default path
    std::string resume;      // a PCFG run id or "last"
    bool no_cache = false;
    bool quiet = false;
    std::vector<std::string> given;  // the options on the command line ("--k", ...)
};

constexpr const char* kFormat = "paper";
constexpr int kMaxK = kPcfgMaxK;
constexpr int kMaxRuns = kPcfgMaxTasksPerCell;
constexpr int kMaxExamples = kPcfgMaxExamples;

// What the sweep runs, read from the options before anything is printed.
struct PcfgPlan {
    PcfgSweepOptions sweep;
    std::vector<Alphabet> alphabets;
    std::vector<std::string> specs;  // as given: "paper", "random:3", a file
    bool spread = false;  // --alphabets: print mean ± sd over the alphabets
};

// ---- reading the options ---------------------------------------------------------

// The alphabet, refused (InputError naming `option`) when the paper's format
// cannot carry it; warnings go to stderr, since the run still works.
Alphabet UsableAlphabet(const std::string& spec, const std::string& option, int symbols) {
    Alphabet alphabet;
    // The file reader would call a folder "no such file".
    std::error_code ec;
    if (std::filesystem::is_directory(spec, ec)) throw InputError(option + ": " + spec + " is a folder, expected an alphabet file");
    try {
        alphabet = ParseAlphabetSpec(spec == "spaced" ? "spaced-digits" : spec);
    } catch (const InputError& e) {
        throw InputError(option + ": " + e.what());
    }
    PcfgPromptSettings settings{kFormat, alphabet};
    const std::vector<AlphabetIssue> issues = ValidatePcfgAlphabet(settings, symbols);
    for (const AlphabetIssue& issue : issues)
        if (issue.severity == AlphabetSeverity::Refused)
            throw InputError(option + ": alphabet " + spec + " cannot be used: " + issue.message);
    // A few warnings say what is wrong; ten alike (" 0".." 9") would bury the table.
    constexpr size_t kShown = 2;
    for (size_t i = 0; i < issues.size() && i < kShown; ++i)
        std::fprintf(stderr, "gpm eval pcfg: warning: alphabet %s: %s\n", spec.c_str(), issues[i].message.c_str());
    if (issues.size() > kShown)
        std::fprintf(stderr, "gpm eval pcfg: warning: alphabet %s: %zu more warnings\n", spec.c_str(), issues.size() - kShown);
    return alphabet;
}

PcfgPlan MakePlan(const PcfgCliOptions& o) {
    PcfgPlan plan;
    plan.sweep.ks = ParsePcfgIntList(o.ks, "--k", 1, kMaxK);
    plan.sweep.ws = ParsePcfgIntList(o.ws, "--w", 0, kMaxK - 1);
    if (PcfgSweepCells(plan.sweep).empty())
        throw InputError("--w: expected at least one w below a k of --k (a cell needs w < k), got \"" + o.ws + "\"");
    if (o.runs < 1 || o.runs > kMaxRuns)
        throw InputError("--runs: expected 1.." + std::to_string(kMaxRuns) + " tasks a cell, got " + std::to_string(o.runs));
    if (o.examples < 0 || o.examples > kMaxExamples)
        throw InputError("--examples: expected 0.." + std::to_string(kMaxExamples) + " examples a task, got " +
                         std::to_string(o.examples));
    if (const std::string problem = PcfgPromptSizeProblem(plan.sweep.ks, o.examples); !problem.empty())
        throw InputError("--examples: " + problem);
    plan.sweep.tasks_per_cell = o.runs;
    plan.sweep.first_seed = o.seed;
    plan.sweep.task.examples = o.examples;
    const int symbols = plan.sweep.task.symbols;
    if (o.alphabets.empty()) {
        plan.alphabets.push_back(UsableAlphabet(o.alphabet, "--alphabet", symbols));
        plan.specs.push_back(o.alphabet == "spaced" ? "spaced-digits" : o.alphabet);
        return plan;
    }
    plan.spread = true;
    const int count = ParseRandomAlphabetCount(o.alphabets, "--alphabets");
    for (int i = 0; i < count; ++i) {
        plan.specs.push_back("random:" + std::to_string(o.seed + static_cast<unsigned>(i)));
        plan.alphabets.push_back(UsableAlphabet(plan.specs.back(), "--alphabets", symbols));
    }
    return plan;
}

// ---- tables ----------------------------------------------------------------------

std::string Join(const std::vector<int>& values) {
    std::string out;
    for (int v : values) out += (out.empty() ? "" : ",") + std::to_string(v);
    return out;
}

// What happened to the tasks of every alphabet's run, apart from right and wrong.
struct Tally {
    int tasks = 0, solved = 0, model_errors = 0, undecodable = 0, no_program = 0;
    std::string first_error;  // says why, e.g. a server that cannot be reached

    void Add(const ResultRecord& r) {
        ++tasks;
        solved += r.correct.value_or(false);
        // builtin:pcfg-search's empty "no_program" answer is not a decoding failure.
        if (r.finish_reason == "no_program") {
            ++no_program;
        } else if (!r.error.empty()) {
            if (model_errors++ == 0) first_error = r.error;
        } else if (!r.decode_error.empty()) {
            ++undecodable;
        }
    }
    std::string Text() const {
        std::string out = std::to_string(tasks) + " tasks: " + std::to_string(solved) + " solved, " +
                          std::to_string(model_errors) + " model errors, " + std::to_string(undecodable) +
                          " undecodable answers";
        if (no_program > 0) out += ", " + std::to_string(no_program) + " with no program found";
        return out + "\n";
    }
};

// Cells with at least one task: what an average is over (a cancelled run has fewer).
size_t CellsWithTasks(const PcfgSummary& summary) {
    return static_cast<size_t>(std::count_if(summary.cells.begin(), summary.cells.end(),
                                             [](const PcfgCellSummary& c) { return c.tasks > 0; }));
}

void PrintModelResult(const std::string& name, const std::vector<PcfgSummary>& runs, const Tally& tally,
                      const PcfgPlan& plan) {
    size_t cells = 0;
    for (const PcfgSummary& summary : runs) cells = std::max(cells, CellsWithTasks(summary));
    std::printf("\n%s\n", name.c_str());
    if (!plan.spread) {
        std::printf("%s", FormatPcfgTable(runs.front(), plan.sweep.ks, plan.sweep.ws).c_str());
        std::printf("average solve rate: %.1f%% (mean over %zu cells)\n", runs.front().MeanAccuracy(), cells);
    } else {
        std::vector<double> averages;  // alphabets a cancelled run never reached are left out
        for (const PcfgSummary& summary : runs)
            if (summary.Tasks() > 0) averages.push_back(summary.MeanAccuracy());
        std::printf("%s", FormatPcfgSpreadTable(runs, plan.sweep.ks, plan.sweep.ws).c_str());
        std::printf("average solve rate: %s%% (mean over %zu cells; mean ± sample sd over %zu alphabets)\n",
                    FormatMeanSd(averages).c_str(), cells, averages.size());
    }
    std::printf("%s", tally.Text().c_str());
}

// ---- running a model -------------------------------------------------------------

void PrintHeader(const PcfgPlan& plan) {
    const PcfgSweepOptions& s = plan.sweep;
    const size_t cells = PcfgSweepCells(s).size();
    const auto plural = [](long long n) { return n == 1 ? "" : "s"; };
    std::printf("PCFG benchmark: %zu cell%s (k %s x w %s, w < k), %d task%s a cell (seeds %llu..%llu), %d example%s, format %s\n",
                cells, plural(static_cast<long long>(cells)), Join(s.ks).c_str(), Join(s.ws).c_str(), s.tasks_per_cell,
                plural(s.tasks_per_cell), static_cast<unsigned long long>(s.first_seed),
                static_cast<unsigned long long>(s.first_seed + static_cast<unsigned>(s.tasks_per_cell - 1)), s.task.examples,
                plural(s.task.examples), kFormat);
    if (plan.spread) std::printf("%zu random alphabets (words of the dictionary):\n", plan.alphabets.size());
    for (size_t i = 0; i < plan.alphabets.size(); ++i) {
        // The tokens as well as the name: a file's name does not say what is in it.
        std::printf("%s%s:", plan.spread ? "  " : "alphabet ", plan.specs[i].c_str());
        for (int symbol = 0; symbol < s.task.symbols; ++symbol)
            std::printf(" %s", QuoteToken(plan.alphabets[i].Token(symbol)).c_str());
        std::printf("\n");
    }
    std::printf("solve rate in percent: the query's output matched exactly; - where w >= k (no such cell)\n");
}

// ---- RunEvalPcfg -----------------------------------------------------------------

// The plan a stored run was made with (for --resume).
PcfgPlan PlanOf(const PcfgRun& run) {
    PcfgPlan plan;
    plan.sweep = run.spec.grid;
    plan.alphabets = run.alphabets;
    plan.specs = run.spec.alphabets;
    plan.spread = run.alphabets.size() > 1;
    return plan;
}

bool Given(const PcfgCliOptions& o, const char* option) {
    return std::find(o.given.begin(), o.given.end(), option) != o.given.end();
}

// The first option given with --resume whose value differs from the run's, as
// "--seed 3, but the run used 0"; "" when they all agree.
std::string ResumeConflict(const PcfgCliOptions& o, const PcfgRun& run) {
    const PcfgRunSpec& s = run.spec;
    const auto join = [](const std::vector<int>& values) {
        std::string text;
        for (int v : values) text += (text.empty() ? "" : ",") + std::to_string(v);
        return text;
    };
    const auto differs = [&](const char* option, const std::string& given, const std::string& stored) -> std::string {
        if (!Given(o, option) || given == stored) return "";
        return std::string(option) + " \"" + given + "\", but the run used \"" + stored + "\"";
    };
    std::vector<std::string> conflicts;
    // Parsed as a new run would be, so "1, 2" and "1,2" agree.
    PcfgSweepOptions given_grid = s.grid;
    try {
        if (Given(o, "--k")) given_grid.ks = ParsePcfgIntList(o.ks, "--k", 1, kMaxK);
        if (Given(o, "--w")) given_grid.ws = ParsePcfgIntList(o.ws, "--w", 0, kMaxK - 1);
    } catch (const InputError& e) {
        return e.what();
    }
    conflicts.push_back(differs("--k", join(given_grid.ks), join(s.grid.ks)));
    conflicts.push_back(differs("--w", join(given_grid.ws), join(s.grid.ws)));
    conflicts.push_back(differs("--runs", std::to_string(o.runs), std::to_string(s.grid.tasks_per_cell)));
    conflicts.push_back(differs("--examples", std::to_string(o.examples), std::to_string(s.grid.task.examples)));
    conflicts.push_back(differs("--seed", std::to_string(o.seed), std::to_string(s.grid.first_seed)));
    conflicts.push_back(differs("--temperature", std::to_string(o.temperature), std::to_string(s.params.temperature)));
    std::string models;
    for (const std::string& m : o.models) models += (models.empty() ? "" : ",") + m;
    conflicts.push_back(differs("--model", models, s.model.name));
    if (Given(o, "--alphabet"))
        conflicts.push_back(differs("--alphabet", o.alphabet == "spaced" ? "spaced-digits" : o.alphabet,
                                    s.alphabets.size() == 1 ? s.alphabets.front() : std::to_string(s.alphabets.size()) +
                                                                                         " alphabets"));
    if (Given(o, "--alphabets")) {
        const int count = ParseRandomAlphabetCount(o.alphabets, "--alphabets");
        conflicts.push_back(differs("--alphabets", std::to_string(count) + " alphabets",
                                    std::to_string(s.alphabets.size()) + " alphabets"));
    }
    if (!IsBuiltinModel(s.model)) {
        ModelSpec given = s.model;
        given.base_url = o.base_url;
        conflicts.push_back(differs("--base-url", ServerLabel(given), ServerLabel(s.model)));
        conflicts.push_back(differs("--endpoint", o.endpoint, s.model.endpoint));
        if (o.server.server != "auto" && s.model.server != "auto")
            conflicts.push_back(differs("--server", o.server.server, s.model.server));
    }
    for (const std::string& c : conflicts)
        if (!c.empty()) return c;
    return "";
}

// The stored run of one model: new (planned from the options) or reopened.
struct ModelRun {
    PcfgRun run;
    std::vector<ResultRecord> stored;  // results it had before this command
};

// Runs one model's run to its end (or to Ctrl+C); false when the store failed.
bool RunOne(ModelRun& m, const PcfgCliOptions& o, ExperimentStore& store, const PcfgPlan& plan, int* code) {
    ModelSpec spec = m.run.spec.model;
    spec.api_key_env = o.api_key_env;
    if (o.concurrency > 0) spec.concurrency = o.concurrency;
    ApplyServerOptions(o.server, spec);
    std::string error;
    if (const std::string unreachable = ResolveServerKind(spec, "gpm eval pcfg"); !unreachable.empty()) {
        if (m.stored.empty()) store.SetRunStatus(m.run.run.id, kRunCancelled);
        std::fprintf(stderr, "gpm eval pcfg: %s\n", unreachable.c_str());
        *code = kExitServerLost;
        return false;
    }
    auto chain = SweepModelChain::Create(spec, store, o.no_cache ? CachePolicy::Off : CachePolicy::Auto, &error);
    if (!chain) {
        if (m.stored.empty()) store.SetRunStatus(m.run.run.id, kRunCancelled);  // resumable once the model can be made
        throw InputError("--model: " + error);
    }
    // The same command prints the same table on a busy machine.
    if (auto* search = dynamic_cast<PcfgSearchModel*>(&chain->Base())) search->UseSweepLimits();

    SweepControl control;
    control.concurrency = o.concurrency > 0 ? o.concurrency : DefaultConcurrency(spec);
    control.cancel = &InterruptScope::Flag();
    ProgressLine progress(o.quiet, ProgressLine::Piped::EveryFiveSeconds);
    int done = static_cast<int>(m.stored.size());
    const std::string label = spec.name + (plan.spread ? " (" + std::to_string(plan.alphabets.size()) + " alphabets)" : "");
    control.on_result = [&](const ResultRecord&) {
        ++done;
        progress.Show(label + ": task " + std::to_string(done) + " of " + std::to_string(m.run.Total()),
                      done >= m.run.Total());
    };
    FirstErrors first_errors("gpm eval pcfg");
    control.on_error = [&](const ResultRecord& r) { first_errors.Note(r); };
    control.on_server_lost = [&] { chain->Base().Cancel(); };
    std::string status;
    SweepProgress swept;
    try {
        InterruptScope interrupt("gpm eval pcfg", [&] { chain->Base().Cancel(); });
        status = RunPcfgRun(m.run, chain->Get(), &store, control, m.stored, &swept);
    } catch (const std::exception& e) {
        progress.Clear();
        std::fprintf(stderr, "gpm eval pcfg: %s\n", e.what());
        *code = kExitFailure;
        return false;
    }
    progress.Clear();

    const std::vector<ResultRecord> results = store.Results(m.run.run.id);
    Tally tally;
    for (const ResultRecord& r : results) tally.Add(r);
    PrintModelResult(spec.name, SummarizePcfgRun(m.run, results), tally, plan);
    std::printf("stored: run %s (%s, %d of %d tasks) in %s\n", m.run.run.id.c_str(), status.c_str(),
                static_cast<int>(results.size()), m.run.Total(), store.Path().c_str());
    if (chain->Cache().Hits() > 0 || !m.stored.empty())
        std::printf("from earlier attempts %zu   from the cache %d\n", m.stored.size(), chain->Cache().Hits());
    std::fflush(stdout);
    if (tally.model_errors > 0)
        std::fprintf(stderr, "gpm eval pcfg: %s: %d model errors, the first: %s\n", spec.name.c_str(), tally.model_errors,
                     tally.first_error.c_str());
    const std::string resume =
        "gpm eval pcfg --resume " + m.run.run.id + (o.store.empty() ? "" : " --store " + o.store);
    SweepEnd end;
    end.cancelled = status == kRunCancelled && InterruptScope::Flag().load();
    end.model_errors = tally.model_errors;
    end.resume = resume;
    if (end.cancelled)
        std::printf("cancelled after %zu of %d tasks; go on with: %s\n", results.size(), m.run.Total(), resume.c_str());
    const int sweep_code = ReportSweepEnd("gpm eval pcfg", swept, end);
    // A model whose every task failed makes the command fail: its table is not a result.
    if (tally.tasks > 0 && tally.model_errors == tally.tasks && sweep_code == kExitModelErrors) *code = kExitFailure;
    else if (sweep_code != kExitOk && *code == kExitOk) *code = sweep_code;
    return sweep_code != kExitCancelled && sweep_code != kExitServerLost;
}

int RunEvalPcfg(const PcfgCliOptions& o) {
    OpenedStore opened = OpenStore(o.store, StoreUse::Create, "gpm eval pcfg");
    if (!opened.store) return opened.exit_code;
    ExperimentStore* store = opened.store.get();
    try {
        PcfgPlan plan;
        std::vector<ModelSpec> models;
        std::optional<ModelRun> resumed;
        if (!o.resume.empty()) {
            const std::optional<RunRecord> record = store->FindRun(o.resume, "pcfg");
            if (!record)
                throw InputError(o.resume == "last" ? "--resume: no PCFG run in " + store->Path()
                                                    : "--resume: no run \"" + o.resume + "\" in " + store->Path());
            resumed = ModelRun{ReopenPcfgRun(*record), store->Results(record->id)};
            plan = PlanOf(resumed->run);
            // The run holds every setting: the command line that made it may be given
            // again, but a value that differs would mix two runs.
            if (const std::string conflict = ResumeConflict(o, resumed->run); !conflict.empty())
                throw InputError("--resume " + record->id + ": " + conflict + "; leave it out or start a new run");
        } else {
            plan = MakePlan(o);
            models = ListedModelSpecs(o.models, o.base_url, o.endpoint, o.api_key_env, o.server);
            // Asked before any run is stored, so that each run records the kind it spoke to.
            for (ModelSpec& model : models)
                if (const std::string unreachable = ResolveServerKind(model, "gpm eval pcfg"); !unreachable.empty()) {
                    std::fprintf(stderr, "gpm eval pcfg: %s\n", unreachable.c_str());
                    return kExitServerLost;
                }
        }
        PrintHeader(plan);
        int code = kExitOk;
        bool first_baseline = true;
        const auto baseline_note = [&](const std::string& name) {
            if (!IsBuiltinModelName(name)) return;
            if (name == PcfgSearchModel::kName)
                std::printf("%s%s is a built-in baseline, not a language model (at most %lld search steps a task).\n",
                            first_baseline ? "\n" : "", name.c_str(), static_cast<long long>(PcfgSearchModel::kSweepSteps));
            else
                std::printf("%s%s is a built-in baseline, not a language model.\n", first_baseline ? "\n" : "", name.c_str());
            first_baseline = false;
        };
        if (resumed) {
            RunOne(*resumed, o, *store, plan, &code);
            baseline_note(resumed->run.spec.model.name);
            return code;
        }
        std::vector<std::string> ran;
        for (const ModelSpec& model : models) {
            PcfgRunSpec spec;
            spec.model = model;
            spec.alphabets = plan.specs;
            spec.grid = plan.sweep;
            spec.params.temperature = o.temperature;
            spec.params.seed = o.seed;
            // Each run is stored as it starts, so that Ctrl+C leaves no empty runs behind.
            ModelRun m{CreatePcfgRun(*store, spec), {}};
            ran.push_back(model.name);
            if (!RunOne(m, o, *store, plan, &code)) break;
        }
        for (const std::string& name : ran) baseline_note(name);
        return code;
    } catch (const InputError& e) {
        std::fprintf(stderr, "gpm eval pcfg: %s\n", e.what());
        return kExitBadInput;
    } catch (const StoreError& e) {
        std::fprintf(stderr, "gpm eval pcfg: %s\n", e.what());
        return kExitFailure;
    }
}

// `gpm batch export pcfg`: one model's run planned as `gpm eval pcfg` plans it (or
// --resume RUN for its pending tasks), then its request lines (app/cli/command_batch.h).
int RunBatchExportPcfg(const PcfgCliOptions& o, const std::string& out, bool no_cache) {
    const char* command = "gpm batch export pcfg";
    OpenedStore opened = OpenStore(o.store, StoreUse::Create, command);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    const auto bad = [&](const std::string& message) {
        std::fprintf(stderr, "%s: %s\n", command, message.c_str());
        return kExitBadInput;
    };
    if (out.empty()) return bad("--out: give the requests file to write");
    if (const std::string conflict = OutputConflict("--out", out, {.store = store.Path(), .files = {o.alphabet}});
        !conflict.empty())
        return bad(conflict);
    std::string run_id;
    try {
        if (!o.resume.empty()) {
            const std::optional<RunRecord> record = store.FindRun(o.resume, "pcfg");
            if (!record) throw InputError("--resume: no PCFG run \"" + o.resume + "\" in " + store.Path());
            const PcfgRun run = ReopenPcfgRun(*record);
            if (const std::string conflict = ResumeConflict(o, run); !conflict.empty())
                throw InputError("--resume " + record->id + ": " + conflict + "; leave it out or start a new run");
            run_id = record->id;
        } else {
            const PcfgPlan plan = MakePlan(o);
            std::vector<ModelSpec> models = ListedModelSpecs(o.models, o.base_url, o.endpoint, o.api_key_env, o.server);
            if (models.size() != 1) throw InputError("--model: a batch export is one model's run; give one model");
            ModelSpec& model = models.front();
            if (IsBuiltinModel(model))
                throw InputError("--model " + model.name + " is a built-in: batch files are for server models (openai:MODEL)");
            if (const std::string unreachable = ResolveServerKind(model, command); !unreachable.empty())
                throw InputError("--server auto could not ask the server (" + unreachable +
                                 "); say which kind will answer the batch: --server openai|vllm|llamacpp|ollama");
            PcfgRunSpec spec;
            spec.model = model;
            spec.alphabets = plan.specs;
            spec.grid = plan.sweep;
            spec.params.temperature = o.temperature;
            spec.params.seed = o.seed;
            run_id = CreatePcfgRun(store, spec).run.id;
        }
    } catch (const InputError& e) {
        return bad(e.what());
    } catch (const StoreError& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitFailure;
    }
    BatchExportOptions options;
    options.command = command;
    options.out = out;
    options.cache = no_cache ? CachePolicy::Off : CachePolicy::Auto;
    options.new_run = o.resume.empty();
    return RunBatchExport(store, run_id, options);
}

// The options of `gpm eval pcfg`, also those of `gpm batch export pcfg`.
void AddEvalPcfgOptions(CLI::App* cmd, const std::shared_ptr<PcfgCliOptions>& o) {
    cmd->add_option("--k", o->ks, "Input lengths, comma-separated (table rows)")->capture_default_str();
    cmd->add_option("--w", o->ws, "Operations per program, comma-separated (table columns; cells need w < k)")
        ->capture_default_str();
    cmd->add_option("--runs", o->runs, "Tasks per cell (task i has seed --seed + i)")->capture_default_str();
    cmd->add_option("--examples", o->examples, "In-context examples per task")->capture_default_str();
    AddModelListOption(cmd, o->models)->capture_default_str();
    auto* one = AddAlphabetOption(cmd, o->alphabet)->capture_default_str();
    auto* many = cmd->add_option("--alphabets", o->alphabets,
                                 "random:N: repeat over N random alphabets random:SEED..SEED+N-1, print mean ± sd");
    one->excludes(many);
    AddSeedOption(cmd, o->seed, "Seed of the first task of each cell and of the first random alphabet");
    AddTemperatureOption(cmd, o->temperature);
    AddBaseUrlOption(cmd, o->base_url);
    AddEndpointOption(cmd, o->endpoint);
    AddApiKeyEnvOption(cmd, o->api_key_env);
    AddConcurrencyOption(cmd, o->concurrency);
    AddServerOptions(cmd, o->server);
    AddStoreOption(cmd, o->store);
    AddResumeOption(cmd, o->resume,
                    "Continue PCFG run RUN (or the last one): its stored answers stay, its model errors are asked again; "
                    "the options that made it may be repeated");
    AddNoCacheFlag(cmd, o->no_cache);
    AddQuietFlag(cmd, o->quiet);
}

}  // namespace

// ---- AddEvalPcfgCommands ---------------------------------------------------------

void AddEvalPcfgCommands(CliRegistry& cli) {
    auto o = std::make_shared<PcfgCliOptions>();
    CLI::App* cmd = cli.eval->add_subcommand("pcfg", "PCFG sequence transformation: the k x w table of solve rates");
    AddEvalPcfgOptions(cmd, o);
    cli.OnRun(cmd, [o, cmd] {
        o->given = GivenOptions(*cmd);
        return RunEvalPcfg(*o);
    });
    if (!cli.batch_export) return;
    auto b = std::make_shared<PcfgCliOptions>();
    auto out = std::make_shared<std::string>();
    CLI::App* batch = cli.batch_export->add_subcommand(
        "pcfg", "Write a PCFG run's requests as OpenAI batch files (the options of gpm eval pcfg; --out is the file)");
    AddEvalPcfgOptions(batch, b);
    batch->get_option("--resume")->description("Write the lines of run RUN's pending tasks (not those of a batch still running)");
    batch->add_option("--out", *out, "The requests file (JSONL); larger runs are split into FILE-1.jsonl, ...");
    cli.OnRun(batch, [b, batch, out] {
        b->given = GivenOptions(*batch);
        return RunBatchExportPcfg(*b, *out, b->no_cache);
    });
}

}  // namespace gpm
