// `gpm eval sinusoid` stored in the experiment store, and `gpm batch export sinusoid`
// (see command_eval_complete.h; the run itself is app/sweep/sinusoid_run.h).
//
// One run per model, stored as it starts; every trial is committed as it finishes
// (through the completion cache), and the table is printed from what the run holds,
// so a resumed run prints the table an uninterrupted one would.
//
// Index: options | the spec from the options | --resume conflicts | the table |
// running one model | RunSinusoid | batch export | AddEvalSinusoidCommands
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/command_batch.h"
#include "app/cli/command_eval_complete.h"
#include "app/cli/complete_cli.h"
#include "app/cli/exit_codes.h"
#include "app/cli/interrupt.h"
#include "app/cli/listed_models.h"
#include "app/cli/open_store.h"
#include "app/cli/options.h"
#include "app/cli/output_guard.h"
#include "app/cli/progress_line.h"
#include "app/cli/sweep_report.h"
#include "app/models/context_budget.h"
#include "app/models/llm/openai_model.h"
#include "app/models/model_chain.h"
#include "app/sources/tokenizer_source.h"
#include "app/sweep/sinusoid_run.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_models.h"

namespace gpm {
namespace {

using namespace complete_cli;

// ---- options ----------------------------------------------------------------------

struct SinusoidOptions {
    CommonOptions common;
    std::vector<std::string> families = {"sin"};
    std::vector<double> periods = {3, 5};
    double a = 1.0, b = 6.283185307179586, step = 0.05, horizon = 2.0;
    int concurrency = 0;  // 0 = 1 for built-ins, the model's default for servers
    std::string store;    // "" = $GPM_STORE or the default path
    std::string resume;   // a sinusoid run id or "last"
    bool no_cache = false;
    bool quiet = false;
    // --context N|server (eval only): prompts leaving fewer than `reserve` tokens are
    // stored as over context, not sent; counted with --tokenizer or --encoding.
    int context = 0;
    bool context_from_server = false;
    int reserve = 1000;
    std::string encoding = "p50k_base", tokenizer;
    std::vector<std::string> given;  // the options on the command line ("--family", ...)
};

constexpr const char* kCommand = "gpm eval sinusoid";

// ValidateSinusoidParams and PlanSinusoidRun name their fields ("--.b",
// "--.context_periods"): say the option.
std::string OptionWording(std::string what) {
    for (const auto& [field, option] : {std::pair{"--.context_periods", "--periods"}, {"--.horizon_periods", "--horizon"},
                                        {"--.family", "--family"}, {"--.", "--"}}) {
        if (what.starts_with(field)) return option + what.substr(std::string_view(field).size());
    }
    return what;
}

// ---- the spec from the options ----------------------------------------------------

// The run's spec without its model; throws InputError naming the option.
SinusoidRunSpec SpecOf(const SinusoidOptions& o) {
    SinusoidRunSpec spec;
    spec.settings = Settings(o.common, 1);
    spec.families.clear();
    for (const std::string& f : o.families) spec.families.push_back(*ParseSinusoidFamily(f));
    spec.periods = o.periods;
    spec.shape.a = o.a;
    spec.shape.b = o.b;
    spec.shape.step = o.step;
    spec.shape.horizon_periods = o.horizon;
    return spec;
}

// ---- --resume conflicts -------------------------------------------------------------

bool Given(const SinusoidOptions& o, const char* option) {
    return std::find(o.given.begin(), o.given.end(), option) != o.given.end();
}

std::string Join(const std::vector<std::string>& items) {
    std::string text;
    for (const std::string& s : items) text += (text.empty() ? "" : ",") + s;
    return text;
}

std::string FamiliesText(const std::vector<SinusoidFamily>& families) {
    std::vector<std::string> names;
    for (SinusoidFamily f : families) names.push_back(SinusoidFamilyName(f));
    return Join(names);
}

std::string PeriodsListText(const std::vector<double>& periods) {
    std::vector<std::string> texts;
    for (double p : periods) texts.push_back(PeriodsText(p));
    return Join(texts);
}

// The first option given with --resume whose value differs from the run's, as
// "--seed \"3\", but the run used \"0\""; "" when they all agree.
std::string ResumeConflict(const SinusoidOptions& o, const SinusoidRun& run) {
    const SinusoidRunSpec& s = run.spec;
    const auto differs = [&](const char* option, const std::string& given, const std::string& stored) -> std::string {
        if (!Given(o, option) || given == stored) return "";
        return std::string(option) + " \"" + given + "\", but the run used \"" + stored + "\"";
    };
    std::vector<std::string> conflicts;
    std::vector<SinusoidFamily> families;
    for (const std::string& f : o.families) families.push_back(*ParseSinusoidFamily(f));
    conflicts.push_back(differs("--family", FamiliesText(families), FamiliesText(s.families)));
    conflicts.push_back(differs("--periods", PeriodsListText(o.periods), PeriodsListText(s.periods)));
    conflicts.push_back(differs("--a", PeriodsText(o.a), PeriodsText(s.shape.a)));
    conflicts.push_back(differs("--b", PeriodsText(o.b), PeriodsText(s.shape.b)));
    conflicts.push_back(differs("--step", PeriodsText(o.step), PeriodsText(s.shape.step)));
    conflicts.push_back(differs("--horizon", PeriodsText(o.horizon), PeriodsText(s.shape.horizon_periods)));
    const CompletionSettings& st = s.settings;
    conflicts.push_back(differs("--trials", std::to_string(o.common.trials), std::to_string(st.trials)));
    conflicts.push_back(differs("--seed", std::to_string(o.common.seed), std::to_string(st.seed)));
    conflicts.push_back(differs("--temperature", PeriodsText(o.common.temperature), PeriodsText(st.temperature)));
    conflicts.push_back(differs("--separator", o.common.separator == "\\n" ? "\\n" : SeparatorOf(o.common.separator),
                                st.format.step_separator == "\n" ? "\\n" : st.format.step_separator));
    conflicts.push_back(differs("--spaced-digits", o.common.spaced_digits ? "yes" : "no", st.format.spaced_digits ? "yes" : "no"));
    conflicts.push_back(differs("--fill", o.common.fill, FillPolicyName(st.fill)));
    conflicts.push_back(differs("--band", std::to_string(o.common.band), std::to_string(st.dtw.band)));
    conflicts.push_back(differs("--model", Join(o.common.models), s.model.name));
    if (!IsBuiltinModel(s.model)) {
        ModelSpec given = s.model;
        given.base_url = o.common.base_url;
        conflicts.push_back(differs("--base-url", ServerLabel(given), ServerLabel(s.model)));
        conflicts.push_back(differs("--endpoint", o.common.endpoint, s.model.endpoint));
        if (o.common.server.server != "auto" && s.model.server != "auto")
            conflicts.push_back(differs("--server", o.common.server.server, s.model.server));
    }
    for (const std::string& c : conflicts)
        if (!c.empty()) return c;
    return "";
}

// The run of --resume (of the family and with the options given), or InputError
// saying why not.
SinusoidRun ResumedRun(const SinusoidOptions& o, ExperimentStore& store) {
    const std::optional<RunRecord> record = store.FindRun(o.resume, kSinusoidRunFamily);
    if (!record)
        throw InputError(o.resume == "last" ? "--resume: no sinusoid run in " + store.Path()
                                            : "--resume: no run \"" + o.resume + "\" in " + store.Path());
    if (record->family != kSinusoidRunFamily)
        throw InputError("--resume: run " + record->id + " is a " + record->family + " run, not a sinusoid run");
    SinusoidRun run = ReopenSinusoidRun(*record);
    if (const std::string conflict = ResumeConflict(o, run); !conflict.empty())
        throw InputError("--resume " + record->id + ": " + conflict + "; leave it out or start a new run");
    return run;
}

// ---- the table ----------------------------------------------------------------------

void PrintTitle(const SinusoidRunSpec& spec) {
    std::printf("sinusoid completion: a %g, b %.4g, step %g, %g periods to predict, %d trials, seed %llu, values 0..100\n",
                spec.shape.a, spec.shape.b, spec.shape.step, spec.shape.horizon_periods, spec.settings.trials,
                static_cast<unsigned long long>(spec.settings.seed));
    std::printf("DTW to the ground truth (lower is better); sd = sample standard deviation over trials;\n"
                "vs sinefit = median DTW minus builtin:sinefit's (least-squares regression) on the same prompts\n\n");
    PrintHeader("family periods", true);
    std::fflush(stdout);
}

// builtin:sinefit's median DTW on every setting of the run, asked in process (the
// "vs sinefit" column; not stored).
std::vector<double> FitMedians(const SinusoidRun& run, ProgressLine& progress, size_t* done, size_t total) {
    std::vector<double> medians;
    auto fit = CreateBuiltinModel("builtin:sinefit");
    for (const SinusoidSetting& s : run.settings) {
        medians.push_back(Summarise(RunTrials(s.task, *fit, run.spec.settings)).dtw.median);
        ++*done;
        progress.Show("builtin:sinefit baseline: " + std::to_string(*done) + " of " + std::to_string(total) + " settings",
                      *done == total);
    }
    return medians;
}

// The rows of one model's run, from what it holds.
void PrintRows(const SinusoidRun& run, const std::vector<ResultRecord>& results,
                                    const std::vector<double>& fit_median) {
    for (size_t i = 0; i < run.settings.size(); ++i) {
        const SinusoidSetting& s = run.settings[i];
        char setting[64];
        std::snprintf(setting, sizeof setting, "%-6s %g", SinusoidFamilyName(s.family), s.periods);
        PrintRow(run.spec.model.name, setting, Summarise(SinusoidSettingTrials(run, i, results)), fit_median[i]);
    }
    std::fflush(stdout);
}

// Trials stored with another prompt than the run makes now (an older program wrote
// them) are dropped, so that a resume asks them again, live or in a batch.
void DropStaleTrials(ExperimentStore& store, const SinusoidRun& run, const char* command) {
    const std::vector<std::string> stale = SinusoidStaleKeys(run, store.Results(run.run.id));
    if (stale.empty()) return;
    store.DeleteResults(run.run.id, stale);
    std::fprintf(stderr, "%s: warning: run %s: %zu stored trials were asked with other prompts than this program "
                 "writes (first %s): asked again\n", command, run.run.id.c_str(), stale.size(), stale.front().c_str());
}

// ---- running one model --------------------------------------------------------------

struct ModelRun {
    SinusoidRun run;
    std::vector<ResultRecord> stored;  // results it had before this command
    std::unique_ptr<SweepModelChain> chain;
    int context = 0;  // tokens (--context), 0 = not checked
};

struct Ended {
    std::string line;  // "stored: run ID (...)"
    bool go_on = true;  // false: cancelled or the server was lost
};

Ended RunOne(ModelRun& m, const SinusoidOptions& o, ExperimentStore& store, const std::shared_ptr<const Tokenizer>& counter,
             const std::vector<double>& fit_median, ProgressLine& progress, std::vector<TrialSummary>& summaries,
             int* code) {
    SinusoidRun& run = m.run;
    const ModelSpec& spec = run.spec.model;
    // Over --context: refused before sending, stored as the trial's outcome.
    std::unique_ptr<ContextBudgetModel> budget;
    if (m.context > 0) budget = std::make_unique<ContextBudgetModel>(m.chain->Get(), counter, m.context, o.reserve);
    Model& model = budget ? static_cast<Model&>(*budget) : m.chain->Get();
    SweepControl control;
    control.concurrency = o.concurrency > 0 ? o.concurrency : DefaultConcurrency(spec);
    control.cancel = &InterruptScope::Flag();
    int done = static_cast<int>(m.stored.size());
    control.on_result = [&](const ResultRecord&) {
        ++done;
        progress.Show(spec.name + ": trial " + std::to_string(done) + " of " + std::to_string(run.Total()),
                      done >= run.Total());
    };
    FirstErrors first_errors(kCommand);
    control.on_error = [&](const ResultRecord& r) {
        if (r.finish_reason != kOverContext) first_errors.Note(r);
    };
    control.on_server_lost = [&] { m.chain->Base().Cancel(); };
    std::string status;
    SweepProgress swept;
    try {
        InterruptScope interrupt(kCommand, [&] { m.chain->Base().Cancel(); });
        status = RunSinusoidRun(run, model, &store, control, m.stored, &swept);
    } catch (const std::exception& e) {
        progress.Clear();
        std::fprintf(stderr, "%s: %s\n", kCommand, e.what());
        *code = kExitFailure;
        return {"", false};
    }
    progress.Clear();
    const std::vector<ResultRecord> results = store.Results(run.run.id);
    PrintRows(run, results, fit_median);
    // What the exit code counts, per setting: trials sent, and those that failed (a
    // trial over --context was not sent, so it is neither).
    std::vector<TrialSummary> sent(run.settings.size());
    int model_errors = 0, over_context = 0;
    for (const ResultRecord& r : results) {
        const long n = run.ItemIndex(r.item_key);
        if (n < 0) continue;
        TrialSummary& s = sent[static_cast<size_t>(n) / static_cast<size_t>(run.spec.settings.trials)];
        if (r.finish_reason == kOverContext) {
            ++over_context;
            continue;
        }
        ++s.trials;
        s.model_errors += !r.error.empty();
        model_errors += !r.error.empty();
    }
    summaries.insert(summaries.end(), sent.begin(), sent.end());
    Ended ended;
    char line[512];
    std::snprintf(line, sizeof line, "stored: run %s (%s, %s, %zu of %d trials) in %s", run.run.id.c_str(), spec.name.c_str(),
                  status.c_str(), results.size(), run.Total(), store.Path().c_str());
    ended.line = line;
    if (m.context > 0 || over_context > 0)
        ended.line += "\n  over context " + std::to_string(over_context) + " trials (not sent, counted under errors; " +
                      std::to_string(m.context) + " tokens with " + std::to_string(o.reserve) + " left for the answer)";
    if (m.chain->Cache().Hits() > 0 || !m.stored.empty())
        ended.line += "\n  from earlier attempts " + std::to_string(m.stored.size()) + "   from the cache " +
                      std::to_string(m.chain->Cache().Hits());
    const std::string resume = std::string(kCommand) + " --resume " + run.run.id + (o.store.empty() ? "" : " --store " + o.store);
    SweepEnd end;
    end.cancelled = status == kRunCancelled && InterruptScope::Flag().load();
    end.model_errors = model_errors;
    end.resume = resume;
    if (end.cancelled)
        ended.line += "\n  cancelled after " + std::to_string(results.size()) + " of " + std::to_string(run.Total()) +
                      " trials; go on with: " + resume;
    const int sweep_code = ReportSweepEnd(kCommand, swept, end);
    // ExitFor below says 1 for a model whose every trial failed; 3 for some.
    if (sweep_code != kExitOk && *code == kExitOk) *code = sweep_code;
    ended.go_on = sweep_code != kExitCancelled && sweep_code != kExitServerLost;
    return ended;
}

// The model chain of a run's model with the command's server options; InputError when
// it cannot be made.
std::unique_ptr<SweepModelChain> ChainOf(ModelSpec spec, const SinusoidOptions& o, ExperimentStore& store) {
    spec.api_key_env = o.common.api_key_env;
    if (o.concurrency > 0) spec.concurrency = o.concurrency;
    ApplyServerOptions(o.common.server, spec);
    std::string error;
    auto chain = SweepModelChain::Create(spec, store, o.no_cache ? CachePolicy::Off : CachePolicy::Auto, &error);
    if (!chain) throw InputError("--model: " + error);
    return chain;
}

// ---- RunSinusoid --------------------------------------------------------------------

int RunSinusoid(const SinusoidOptions& o) {
    OpenedStore opened = OpenStore(o.store, StoreUse::Create, kCommand);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    try {
        // Planned (or reopened) and every model made before anything is printed, so a
        // bad value or name stops the command at once.
        std::vector<ModelRun> runs;
        SinusoidRunSpec spec;
        std::vector<ModelSpec> models;
        if (!o.resume.empty()) {
            ModelRun m{ResumedRun(o, store), {}, nullptr};
            DropStaleTrials(store, m.run, kCommand);
            m.stored = store.Results(m.run.run.id);
            spec = m.run.spec;
            ModelSpec model = spec.model;
            if (!IsBuiltinModel(model))
                if (const std::string unreachable = ResolveServerKind(model, kCommand); !unreachable.empty())
                    throw InputError("--base-url: " + unreachable);
            m.chain = ChainOf(model, o, store);
            runs.push_back(std::move(m));
        } else {
            spec = SpecOf(o);
            PlanSinusoidRun(spec, "--");
            models = ListedModelSpecs(o.common.models, o.common.base_url, o.common.endpoint, o.common.api_key_env,
                                      o.common.server);
            for (ModelSpec& model : models) {
                // Asked before any run is stored, so that each run records the kind it spoke to.
                if (const std::string unreachable = ResolveServerKind(model, kCommand); !unreachable.empty())
                    throw InputError("--base-url: " + unreachable);
                ModelRun m{SinusoidRun{}, {}, ChainOf(model, o, store)};
                m.run.spec = spec;
                m.run.spec.model = model;
                runs.push_back(std::move(m));
            }
        }
        // The prompt counter and each model's context, before any run is stored.
        std::shared_ptr<const Tokenizer> counter;
        if (o.context > 0 || o.context_from_server) {
            std::string error;
            counter = LoadTokenizerChoice(o.tokenizer, o.encoding, &error);
            if (!counter) throw InputError("--context: " + error);
            for (ModelRun& m : runs) {
                m.context = o.context;
                if (!o.context_from_server) continue;
                auto* server = dynamic_cast<OpenAiModel*>(&m.chain->Base());
                if (!server)
                    throw InputError("--context server needs a server model (openai:MODEL), not " + m.run.spec.model.name);
                const ContextLengthResult length = server->ContextLength();
                if (!length.ok()) throw InputError("--context server: " + length.error);
                m.context = length.tokens;
                std::fprintf(stderr, "%s: %s: context %d tokens, from the server's %s\n", kCommand,
                             m.run.spec.model.name.c_str(), m.context, length.source.c_str());
            }
        }
        PrintTitle(spec);
        // The baseline's settings, then each model's trials: a progress line on a terminal.
        ProgressLine progress(o.quiet, ProgressLine::Piped::EveryFiveSeconds);
        size_t done = 0;
        const SinusoidRun planned = runs.front().run.run.id.empty() ? PlanSinusoidRun(spec, "--") : runs.front().run;
        const std::vector<double> fit_median = FitMedians(planned, progress, &done, planned.settings.size());
        progress.Clear();
        int code = kExitOk;
        std::vector<TrialSummary> summaries;
        std::vector<std::string> ended, ran;
        for (ModelRun& m : runs) {
            // Each run is stored as it starts, so that Ctrl+C leaves no empty runs behind.
            if (m.run.run.id.empty()) {
                m.run = CreateSinusoidRun(store, m.run.spec, "--");
            }
            ran.push_back(m.run.spec.model.name);
            const Ended e = RunOne(m, o, store, counter, fit_median, progress, summaries, &code);
            if (!e.line.empty()) ended.push_back(e.line);
            if (!e.go_on) break;
        }
        for (const std::string& name : ran)
            if (IsBuiltinModelName(name)) std::printf("\n%s is a built-in baseline, not a language model.", name.c_str());
        std::printf("\n");
        for (const std::string& line : ended) std::printf("%s\n", line.c_str());
        std::fflush(stdout);
        const int all_failed = ExitFor(summaries);
        if (all_failed != kExitOk && (code == kExitOk || code == kExitModelErrors)) return all_failed;
        return code;
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", kCommand, OptionWording(e.what()).c_str());
        return kExitBadInput;
    } catch (const StoreError& e) {
        std::fprintf(stderr, "%s: %s\n", kCommand, e.what());
        return kExitFailure;
    }
}

// ---- batch export -------------------------------------------------------------------

// `gpm batch export sinusoid`: one model's run planned as `gpm eval sinusoid` plans it
// (or --resume RUN for its pending trials), then its request lines (command_batch.h).
int RunBatchExportSinusoid(const SinusoidOptions& o, const std::string& out) {
    const char* command = "gpm batch export sinusoid";
    OpenedStore opened = OpenStore(o.store, StoreUse::Create, command);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    const auto bad = [&](const std::string& message) {
        std::fprintf(stderr, "%s: %s\n", command, OptionWording(message).c_str());
        return kExitBadInput;
    };
    if (out.empty()) return bad("--out: give the requests file to write");
    if (const std::string conflict = OutputConflict("--out", out, {.store = store.Path()}); !conflict.empty())
        return bad(conflict);
    std::string run_id;
    try {
        if (!o.resume.empty()) {
            const SinusoidRun run = ResumedRun(o, store);
            DropStaleTrials(store, run, command);
            run_id = run.run.id;
        } else {
            const SinusoidRunSpec spec = SpecOf(o);
            PlanSinusoidRun(spec, "--");
            std::vector<ModelSpec> models = ListedModelSpecs(o.common.models, o.common.base_url, o.common.endpoint,
                                                             o.common.api_key_env, o.common.server);
            if (models.size() != 1) throw InputError("--model: a batch export is one model's run; give one model");
            ModelSpec& model = models.front();
            if (IsBuiltinModel(model))
                throw InputError("--model " + model.name + " is a built-in: batch files are for server models (openai:MODEL)");
            if (const std::string unreachable = ResolveServerKind(model, command); !unreachable.empty())
                throw InputError("--server auto could not ask the server (" + unreachable +
                                 "); say which kind will answer the batch: --server openai|vllm|llamacpp|ollama");
            SinusoidRunSpec with_model = spec;
            with_model.model = model;
            run_id = CreateSinusoidRun(store, with_model, "--").run.id;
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
    options.cache = o.no_cache ? CachePolicy::Off : CachePolicy::Auto;
    options.new_run = o.resume.empty();
    return RunBatchExport(store, run_id, options);
}

// The options of `gpm eval sinusoid`, also those of `gpm batch export sinusoid`.
void AddSinusoidOptions(CLI::App* s, const std::shared_ptr<SinusoidOptions>& o) {
    AddCommon(s, o->common, 11);
    s->add_option("--family", o->families, "sin = a·sin(bx), xsin = a·x·sin(bx), decay = a/2^x·sin(bx); comma-separated")
        ->delimiter(',')
        ->capture_default_str()
        ->check(CLI::IsMember({"sin", "xsin", "decay"}));
    s->add_option("--periods", o->periods, "Periods of context, comma-separated")
        ->delimiter(',')
        ->capture_default_str()
        ->check(PositiveNumberUpTo(kSinusoidMaxPeriods));
    s->add_option("--a", o->a, "Amplitude")->capture_default_str();
    s->add_option("--b", o->b, "Angular frequency (one period = 2π/b in x)")->capture_default_str();
    s->add_option("--step", o->step, "x between samples")->capture_default_str()->check(PositiveNumberUpTo(1e6));
    s->add_option("--horizon", o->horizon, "Periods to predict")->capture_default_str()->check(PositiveNumberUpTo(kSinusoidMaxPeriods));
    AddConcurrencyOption(s, o->concurrency);
    AddStoreOption(s, o->store);
    AddResumeOption(s, o->resume,
                    "Continue sinusoid run RUN (or the last one): its stored trials stay, its model errors are asked "
                    "again; the options that made it may be repeated");
    AddNoCacheFlag(s, o->no_cache);
    AddQuietFlag(s, o->quiet);
}

}  // namespace

// ---- AddEvalSinusoidCommands --------------------------------------------------------

void AddEvalSinusoidCommands(CliRegistry& cli) {
    auto sinusoid = std::make_shared<SinusoidOptions>();
    CLI::App* s = cli.eval->add_subcommand("sinusoid", "Sequence completion of sinusoids (DTW per model and setting)");
    AddSinusoidOptions(s, sinusoid);
    s->add_option_function<std::string>(
         "--context",
         [sinusoid](const std::string& value) {
             sinusoid->context_from_server = value == "server";
             if (!sinusoid->context_from_server) sinusoid->context = std::stoi(value);
         },
         "Context length, or \"server\" to ask the server: prompts leaving fewer than --reserve tokens are stored as "
         "over context, not sent")
        ->type_name("N|server")
        ->check([](const std::string& value) -> std::string {
            if (value == "server") return "";
            if (value.empty() || value.size() > 9 || value.find_first_not_of("0123456789") != std::string::npos ||
                std::stoi(value) < 1)
                return "expected a number of tokens 1..100000000 or server, got \"" + value + "\"";
            return "";
        });
    s->add_option("--reserve", sinusoid->reserve, "Tokens left for the answer under --context")
        ->capture_default_str()
        ->check(CLI::Range(0, 100000000));
    s->add_option("--encoding", sinusoid->encoding, "Encoding that counts prompt tokens for --context")->capture_default_str();
    s->add_option("--tokenizer", sinusoid->tokenizer, "Tokenizer file that counts prompt tokens, instead of --encoding")
        ->check(CLI::ExistingFile);
    cli.OnRun(s, [sinusoid, s] {
        sinusoid->given = GivenOptions(*s);
        return RunSinusoid(*sinusoid);
    });
    if (!cli.batch_export) return;
    auto b = std::make_shared<SinusoidOptions>();
    auto out = std::make_shared<std::string>();
    CLI::App* batch = cli.batch_export->add_subcommand(
        "sinusoid", "Write a sinusoid run's requests as OpenAI batch files (the options of gpm eval sinusoid; --out is the file)");
    AddSinusoidOptions(batch, b);
    batch->get_option("--resume")->description("Write the lines of run RUN's pending trials (not those of a batch still running)");
    batch->add_option("--out", *out, "The requests file (JSONL); larger runs are split into FILE-1.jsonl, ...");
    cli.OnRun(batch, [b, batch, out] {
        b->given = GivenOptions(*batch);
        return RunBatchExportSinusoid(*b, *out);
    });
}

}  // namespace gpm
