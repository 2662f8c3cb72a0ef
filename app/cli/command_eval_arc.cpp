// `gpm eval arc`: a sweep over ARC tasks (app/sweep/arc_sweep.h) recorded in the
// experiment store, with a table like the paper's, per-task results as JSONL, a
// progress line, resume (--resume RUN|last, which also asks the model errors again) and
// Ctrl+C that stops cleanly: the requests in flight are cancelled, what finished is
// stored, the run is marked cancelled, exit code 130. A sweep that loses its server
// stops (exit 4); one that finished with model errors exits 3 (exit_codes.h).
//
// stdout: "run: ID" first, then the table, then where the results are.
#include "app/cli/command_eval_arc.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "app/store/atomic_file.h"
#include "app/cli/command_batch.h"
#include "app/cli/exit_codes.h"
#include "app/cli/interrupt.h"
#include "app/cli/open_store.h"
#include "app/cli/options.h"
#include "app/cli/output_guard.h"
#include "app/cli/progress_line.h"
#include "app/cli/sweep_report.h"
#include "app/models/llm/openai_model.h"
#include "app/models/truncation_check.h"
#include "app/store/experiment_store.h"
#include "app/sweep/arc_sweep.h"
#include "app/models/context_budget.h"
#include "app/sources/tokenizer_source.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/core/error.h"
#include "tasks/core/json_read.h"
#include "tasks/core/number_text.h"
#include "tasks/transform/arc_constraint.h"
#include "tasks/transform/arc_eval.h"

namespace gpm {
namespace {

int BadInput(const std::string& message) {
    std::fprintf(stderr, "gpm eval arc: %s\n", message.c_str());
    return kExitBadInput;
}

void PrintRow(const char* label, const ArcSummary& s) {
    // Over the scored only: an unknown answer is neither right nor wrong.
    const double pct = s.tasks_scored ? 100.0 * s.tasks_solved / s.tasks_scored : 0.0;
    std::printf("%-12s %5d / %-5d (%5.1f%%)   %5d / %-5d\n", label, s.tasks_solved, s.tasks_scored, pct, s.tests_solved,
                s.tests_scored);
}

bool Given(const EvalArcOptions& o, const char* option) {
    return std::find(o.given.begin(), o.given.end(), option) != o.given.end();
}

template <typename T>
std::string Text(const T& value) {
    if constexpr (std::is_same_v<T, std::string>) {
        return "\"" + value + "\"";
    } else {
        std::string s = std::to_string(value);
        if constexpr (std::is_floating_point_v<T>) {
            while (s.size() > 1 && s.back() == '0') s.pop_back();
            if (s.back() == '.') s.pop_back();
        }
        return s;
    }
}

// What differs between the tokens an --alphabet gives now and the run's: the count,
// else the first token that changed.
std::string AlphabetDifference(const std::vector<std::string>& now, const std::vector<std::string>& run) {
    if (now.size() != run.size())
        return "it now gives " + std::to_string(now.size()) + " tokens, the run's alphabet has " + std::to_string(run.size());
    for (size_t i = 0; i < now.size(); ++i)
        if (now[i] != run[i])
            return "token " + std::to_string(i) + " (colour " + std::to_string(i) + ") is now " + QuoteExcerpt(now[i], 40) +
                   ", the run's is " + QuoteExcerpt(run[i], 40);
    return "";
}

// --resume takes the run's own settings. Options that define a run may be repeated
// (the same command line plus --resume), but not changed: that would mix two runs.
// An alphabet file edited since the run started is refused the same way, naming the
// file and the first change: every prompt of the run depends on it, so there is no
// task to re-score apart (as a changed task file is); the run goes on with its stored
// tokens when --alphabet is left out.
std::string ResumeConflict(const EvalArcOptions& o, const ArcSweep& sweep) {
    const ArcSweepSpec& s = sweep.spec;
    std::string conflict;
    const auto check = [&](const char* option, const auto& given, const auto& stored) {
        if (conflict.empty() && Given(o, option) && given != stored)
            conflict = option + std::string(" ") + Text(given) + ", but the run used " + Text(stored);
    };
    check("--model", o.model, s.model.name);
    check("--split", o.split, s.split);
    check("--format", o.format, s.format);
    if (conflict.empty() && Given(o, "--alphabet")) {
        const std::vector<std::string> given = ParseAlphabetSpec(o.alphabet).Tokens();
        if (const std::string difference = AlphabetDifference(given, s.alphabet.Tokens()); !difference.empty()) {
            std::error_code ec;
            conflict = std::filesystem::is_regular_file(o.alphabet, ec)
                           ? "--alphabet " + o.alphabet + ": the file changed since the run started (" + difference + ")"
                           : "--alphabet " + o.alphabet + " differs from the run's alphabet (" + difference + ")";
        }
    }
    check("--temperature", o.temperature, s.params.temperature);
    check("--top-p", o.top_p, s.params.top_p);
    check("--seed", static_cast<std::uint64_t>(o.seed), s.params.seed);
    check("--samples", o.samples, s.params.samples);
    check("--limit", o.limit, s.limit);
    check("--constrain", o.constrain, s.constrain);
    check("--logprobs", o.logprobs, s.params.logprobs);
    if (o.max_tokens > 0) check("--max-tokens", o.max_tokens, s.params.max_tokens);
    check("--arc-dir", SourcePathKey(o.arc_dir), s.arc_dir);
    if (!IsBuiltinModel(s.model)) {
        // Compared as the run stores them: without a trailing slash.
        ModelSpec given = s.model;
        given.base_url = o.base_url;
        check("--base-url", ServerLabel(given), ServerLabel(s.model));
        check("--endpoint", o.endpoint, s.model.endpoint);
        // "auto" agrees with whatever kind the run found.
        if (o.server.server != "auto" && s.model.server != "auto") check("--server", o.server.server, s.model.server);
    }
    return conflict;
}

// "[12/800]   2%  solved 1  cached 0  errors 0  3.1 s"
std::string ProgressText(const SweepProgress& p, double seconds) {
    char line[160];
    const double pct = p.total ? 100.0 * p.done / p.total : 100.0;
    std::snprintf(line, sizeof line, "[%d/%d] %3.0f%%  solved %d  cached %d  errors %d  %.1f s", p.done, p.total, pct,
                  p.solved, p.cached, p.errors, seconds);
    return line;
}

// The spec of a new run from the options, with the alphabet `alphabet_spec`; throws
// InputError for a refused alphabet or a model that cannot be made (before a run is
// stored for it).
ArcSweepSpec SpecFromOptions(const EvalArcOptions& o, const std::string& alphabet_spec, const std::string& option) {
    ArcSweepSpec spec;
    spec.arc_dir = o.arc_dir;
    spec.split = o.split;
    spec.limit = o.limit;
    spec.model.name = o.model;
    spec.model.base_url = o.base_url;
    spec.model.endpoint = o.endpoint;
    ApplyServerOptions(o.server, spec.model);
    spec.format = o.format;
    // As LoadTokenizerChoice chooses: --tokenizer FILE over --encoding NAME.
    spec.counter = o.tokenizer.empty() ? o.encoding : std::filesystem::absolute(o.tokenizer).lexically_normal().string();
    spec.alphabet = ParseAlphabetSpec(alphabet_spec);
    RequireUsableAlphabet(spec.alphabet, GridAlphabetRules(*FindGridFormat(o.format)), option + " " + alphabet_spec);
    // Scenes refuse the same: an eleventh token would be silently unused.
    if (spec.alphabet.Size() != 10)
        throw InputError(option + " " + alphabet_spec + ": an ARC alphabet needs 10 tokens, one per colour, got " +
                         std::to_string(spec.alphabet.Size()));
    spec.params.temperature = o.temperature;
    spec.params.top_p = o.top_p;
    spec.params.max_tokens = o.max_tokens;
    spec.params.seed = o.seed;
    spec.params.samples = o.samples;
    spec.params.logprobs = o.logprobs;
    spec.constrain = o.constrain;
    std::string error;
    if (!CreateModel(spec.model, &error)) throw InputError("--model: " + error);
    return spec;
}

// With --constrain, why the server cannot honour the grid constraint, if it cannot:
// stored with the run and printed when it starts.
void NoteConstraintSupport(ArcSweepSpec& spec) {
    if (!spec.constrain || IsBuiltinModel(spec.model)) return;
    const auto kind = ParseServerKind(spec.model.server);
    const OutputConstraint constraint =
        ArcAnswerConstraint(*FindGridFormat(spec.format), spec.alphabet);
    spec.constraint_warning = kind ? llm::ConstraintProblem(*kind, constraint)
                                   : "the server kind is unknown, so the constraint may not be honoured";
}

// What the run reads, which --out must not overwrite.
ReadPaths ArcReadPaths(const EvalArcOptions& o, const std::string& tasks, const ExperimentStore& store) {
    ReadPaths read;
    read.store = store.Path();
    std::error_code ec;
    const bool folder = std::filesystem::is_directory(tasks, ec);
    if (folder) read.folders.push_back({tasks, ".json"});
    else read.files.push_back(tasks);
    for (const std::string& file : {o.alphabet, o.tokenizer})
        if (!file.empty() && std::filesystem::exists(file, ec)) read.files.push_back(file);
    return read;
}

// Runs a planned (new or reopened) sweep: "run: ID", the table, the JSONL file at
// `out`, the stored line. `outcome` receives the summary when it ran.
int RunPlannedSweep(const EvalArcOptions& o, ExperimentStore& store_ref, ArcSweep& sweep, const std::string& out,
                    ArcSweepOutcome* result) {
    ExperimentStore* store = &store_ref;
    // Checked again with the folder the run reads (a resumed run's, or the default).
    if (const std::string conflict = OutputConflict("--out", out, ArcReadPaths(o, sweep.source.path, *store));
        !conflict.empty()) {
        if (o.resume.empty()) store->SetRunStatus(sweep.run.id, kRunCancelled);
        return BadInput(conflict);
    }

    ModelSpec model_spec = sweep.spec.model;
    model_spec.api_key_env = o.api_key_env;
    if (o.concurrency > 0) model_spec.concurrency = o.concurrency;
    ApplyServerOptions(o.server, model_spec);
    std::string error;
    // A run stored before server kinds were recorded: ask the server now.
    if (const std::string unreachable = ResolveServerKind(model_spec, "gpm eval arc"); !unreachable.empty()) {
        store->SetRunStatus(sweep.run.id, kRunCancelled);
        std::fprintf(stderr, "gpm eval arc: %s\n", unreachable.c_str());
        return kExitServerLost;
    }
    auto chain = SweepModelChain::Create(model_spec, *store, o.no_cache ? CachePolicy::Off : CachePolicy::Auto, &error);
    if (!chain) {
        store->SetRunStatus(sweep.run.id, kRunCancelled);
        return BadInput("--model: " + error);
    }

    int context = o.context;
    if (o.context_from_server) {
        auto* server = dynamic_cast<OpenAiModel*>(&chain->Base());
        if (!server) {
            store->SetRunStatus(sweep.run.id, kRunCancelled);
            return BadInput("--context server needs a server model (openai:MODEL), not " + model_spec.name);
        }
        const ContextLengthResult length = server->ContextLength();
        if (!length.ok()) {
            store->SetRunStatus(sweep.run.id, kRunCancelled);
            std::fprintf(stderr, "gpm eval arc: --context server: %s\n", length.error.c_str());
            return length.error.starts_with("cannot connect") ? kExitServerLost : kExitBadInput;
        }
        context = length.tokens;
        std::fprintf(stderr, "gpm eval arc: context %d tokens, from the server's %s\n", context, length.source.c_str());
    }

    // Loaded before the run id is printed: a missing encoding is a bad value, not a run.
    // Without --context the counter only checks for prompts the server truncated, and
    // is left out quietly when the default encoding is not installed.
    const bool count_asked = context > 0 || Given(o, "--encoding") || Given(o, "--tokenizer");
    std::shared_ptr<const Tokenizer> counter;
    if (count_asked || !IsBuiltinModel(model_spec)) counter = LoadTokenizerChoice(o.tokenizer, o.encoding, &error);
    if (!counter && count_asked) {
        store->SetRunStatus(sweep.run.id, kRunCancelled);
        return BadInput(std::string(context > 0 ? "--context: " : "--encoding: ") + error);
    }
    std::unique_ptr<TruncationCheckModel> checked;
    if (counter && !IsBuiltinModel(model_spec)) checked = std::make_unique<TruncationCheckModel>(chain->Get(), counter);
    Model& answered = checked ? static_cast<Model&>(*checked) : chain->Get();
    std::unique_ptr<ContextBudgetModel> budget;
    if (counter && context > 0) budget = std::make_unique<ContextBudgetModel>(answered, counter, context, o.reserve);
    Model& model = budget ? static_cast<Model&>(*budget) : answered;

    std::printf("run: %s\n", sweep.run.id.c_str());
    std::fflush(stdout);
    for (const auto& e : sweep.source.set.errors) std::fprintf(stderr, "gpm: skipped %s\n", e.c_str());
    if (!sweep.warning.empty()) std::fprintf(stderr, "gpm eval arc: warning: %s\n", sweep.warning.c_str());
    if (!sweep.spec.constraint_warning.empty())
        std::fprintf(stderr, "gpm eval arc: warning: --constrain: %s\n", sweep.spec.constraint_warning.c_str());

    const std::string resume = "gpm eval arc --resume " + sweep.run.id + (o.store.empty() ? "" : " --store " + o.store);
    FirstErrors first_errors("gpm eval arc");
    SweepControl control;
    control.concurrency = o.concurrency > 0 ? o.concurrency : DefaultConcurrency(model_spec);
    control.cancel = &InterruptScope::Flag();
    control.on_error = [&](const ResultRecord& r) {
        if (r.finish_reason != kOverContext) first_errors.Note(r);
    };
    control.on_server_lost = [&] { chain->Base().Cancel(); };
    ProgressLine progress(o.quiet, ProgressLine::Piped::EveryFiveSeconds);
    control.on_progress = [&](const SweepProgress& p) { progress.Show(ProgressText(p, progress.Seconds())); };

    const auto start = std::chrono::steady_clock::now();
    ArcSweepOutcome outcome;
    try {
        InterruptScope interrupt("gpm eval arc", [&] { chain->Base().Cancel(); });
        outcome = RunArcSweep(sweep, model, *store, control);
    } catch (const std::exception& e) {
        progress.Clear();
        std::fprintf(stderr, "gpm eval arc: %s\n", e.what());
        return kExitFailure;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.Clear();

    const ArcSweepSpec& spec = sweep.spec;
    std::printf("ARC  model %s  server %s  format %s  alphabet %s\nsource %s\n\n", spec.model.name.c_str(),
                ServerLabel(spec.model).c_str(), spec.format.c_str(), spec.alphabet.Name().c_str(),
                sweep.source.label.c_str());
    std::printf("%-12s %-22s   %s\n", "split", "tasks solved", "test inputs solved");
    // The paper's order: training, then evaluation, then loose files.
    for (const char* split : {"training", "evaluation", "tasks"})
        if (outcome.by_split.count(split)) PrintRow(split, outcome.by_split[split]);
    if (outcome.by_split.size() > 1) PrintRow("all", outcome.total);
    const ArcSummary& total = outcome.total;
    int over_context = 0;  // refused before sending: counted apart from model errors
    for (const ArcTaskResult& task : outcome.tasks)
        for (const ArcTestResult& test : task.tests) over_context += test.completion.finish_reason == kOverContext;
    std::printf("\ndecode errors %d   model errors %d   unscored test inputs %d   %.2f s\n", total.decode_errors,
                total.model_errors - over_context, total.tests - total.tests_scored, seconds);
    if (total.truncated > 0)
        std::printf("truncated by the server %d test inputs (it read fewer prompt tokens than the prompt has: "
                    "not comparable answers; give it a larger context, or skip such prompts with --context server)\n",
                    total.truncated);
    if (context > 0 || over_context > 0)
        std::printf("over context %d test inputs (not sent; %d tokens with %d left for the answer)\n", over_context,
                    context, o.reserve);
    if (outcome.progress.resumed > 0 || outcome.progress.cached > 0)
        std::printf("from earlier attempts %d   from the cache %d\n", outcome.progress.resumed,
                    outcome.progress.cached);

    // Complete tasks only, in the order of the task set (split, then id).
    std::string jsonl;
    for (size_t i = 0; i < outcome.tasks.size(); ++i) {
        if (!outcome.complete[i]) continue;
        jsonl += ArcResultToJsonLine(outcome.tasks[i]);
        jsonl += '\n';
    }
    int code = kExitOk;
    try {
        WriteFileAtomically(out, jsonl);
        std::printf("per-task results: %s\n", out.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gpm eval arc: %s\n", e.what());
        code = kExitFailure;
    }
    std::printf("stored: run %s (%s, %d of %d items) in %s\n", sweep.run.id.c_str(), outcome.status.c_str(),
                outcome.progress.done, outcome.progress.total, store->Path().c_str());
    if (result) *result = outcome;
    const bool interrupted = InterruptScope::Flag().load();
    if (interrupted && outcome.Cancelled())
        std::printf("cancelled after %d of %d items; go on with: %s\n", outcome.progress.done, outcome.progress.total,
                    resume.c_str());
    SweepEnd end;
    end.cancelled = interrupted && outcome.Cancelled();
    end.model_errors = total.model_errors - over_context;
    end.resume = resume;
    const int sweep_code = ReportSweepEnd("gpm eval arc", outcome.progress, end);
    return sweep_code != kExitOk ? sweep_code : code;
}

std::string DefaultOut(const EvalArcOptions& o) { return o.out.empty() ? "eval-arc-" + o.split + ".jsonl" : o.out; }

// "eval-arc-all.jsonl" -> "eval-arc-all-random7.jsonl": one file per alphabet.
std::string OutForAlphabet(const std::string& out, const std::string& spec) {
    std::string tag = spec;
    tag.erase(std::remove(tag.begin(), tag.end(), ':'), tag.end());
    const size_t dot = out.rfind('.');
    const size_t slash = out.rfind('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return out + "-" + tag;
    return out.substr(0, dot) + "-" + tag + out.substr(dot);
}

// --alphabets random:N: one stored run per random alphabet random:(seed + i), each
// printed as usual, then per split the mean ± sample sd of the solve rates.
int RunOverAlphabets(const EvalArcOptions& o, ExperimentStore& store) {
    std::vector<ArcSweepSpec> specs;
    std::vector<std::string> names;
    try {
        if (!o.resume.empty())
            throw InputError("--alphabets makes one run per alphabet; --resume continues one run: give its id without --alphabets");
        const int count = ParseRandomAlphabetCount(o.alphabets, "--alphabets");
        // Every alphabet is checked before the first run starts.
        for (int i = 0; i < count; ++i) {
            names.push_back("random:" + std::to_string(o.seed + static_cast<unsigned>(i)));
            specs.push_back(SpecFromOptions(o, names.back(), "--alphabets"));
        }
    } catch (const InputError& e) {
        return BadInput(e.what());
    }
    if (const std::string unreachable = ResolveServerKind(specs.front().model, "gpm eval arc"); !unreachable.empty()) {
        std::fprintf(stderr, "gpm eval arc: %s\n", unreachable.c_str());
        return kExitServerLost;
    }
    for (ArcSweepSpec& spec : specs) {
        spec.model.server = specs.front().model.server;
        NoteConstraintSupport(spec);
    }
    std::map<std::string, std::vector<double>> task_rates, test_rates;  // per split, one per alphabet
    std::vector<std::string> order;
    int code = kExitOk;
    for (size_t i = 0; i < specs.size(); ++i) {
        std::printf("%s== alphabet %s (%zu of %zu)\n", i ? "\n" : "", names[i].c_str(), i + 1, specs.size());
        std::fflush(stdout);
        ArcSweep sweep;
        try {
            sweep = CreateArcSweep(store, specs[i]);
        } catch (const InputError& e) {
            return BadInput(e.what());
        } catch (const StoreError& e) {
            std::fprintf(stderr, "gpm eval arc: %s\n", e.what());
            return kExitFailure;
        }
        ArcSweepOutcome outcome;
        code = RunPlannedSweep(o, store, sweep, OutForAlphabet(DefaultOut(o), names[i]), &outcome);
        if (code == kExitCancelled) {
            std::printf("the alphabets after %s were not run\n", names[i].c_str());
            return code;
        }
        if (code != kExitOk) return code;
        std::vector<std::pair<std::string, ArcSummary>> splits(outcome.by_split.begin(), outcome.by_split.end());
        if (outcome.by_split.size() > 1) splits.emplace_back("all", outcome.total);
        for (const auto& [split, summary] : splits) {
            if (std::find(order.begin(), order.end(), split) == order.end()) order.push_back(split);
            task_rates[split].push_back(summary.tasks_scored ? 100.0 * summary.tasks_solved / summary.tasks_scored : 0.0);
            test_rates[split].push_back(summary.tests_scored ? 100.0 * summary.tests_solved / summary.tests_scored : 0.0);
        }
    }
    std::printf("\nover %zu random alphabets (%s .. %s): mean ± sample sd, percent\n", specs.size(), names.front().c_str(),
                names.back().c_str());
    std::printf("%-12s %-22s   %s\n", "split", "tasks solved", "test inputs solved");
    for (const char* split : {"training", "evaluation", "tasks", "all"})
        if (task_rates.count(split))
            std::printf("%-12s %-22s   %s\n", split, FormatMeanSd(task_rates[split]).c_str(),
                        FormatMeanSd(test_rates[split]).c_str());
    return code;
}

}  // namespace

int RunEvalArc(const EvalArcOptions& o) {
    OpenedStore opened = OpenStore(o.store, StoreUse::Create, "gpm eval arc");
    if (!opened.store) return opened.exit_code;
    ExperimentStore* store = opened.store.get();
    // Before a run is stored for it.
    if (const std::string conflict = OutputConflict("--out", DefaultOut(o), ArcReadPaths(o, o.arc_dir, *store));
        !conflict.empty())
        return BadInput(conflict);
    if (!o.alphabets.empty()) return RunOverAlphabets(o, *store);

    ArcSweep sweep;
    try {
        if (!o.resume.empty()) {
            sweep = ReopenArcSweep(*store, o.resume);
            if (const std::string conflict = ResumeConflict(o, sweep); !conflict.empty())
                return BadInput("--resume " + sweep.run.id + ": " + conflict + "; leave it out or start a new run");
        } else {
            ArcSweepSpec spec = SpecFromOptions(o, o.alphabet, "--alphabet");
            if (const std::string unreachable = ResolveServerKind(spec.model, "gpm eval arc"); !unreachable.empty()) {
                std::fprintf(stderr, "gpm eval arc: %s\n", unreachable.c_str());
                return kExitServerLost;
            }
            NoteConstraintSupport(spec);
            sweep = CreateArcSweep(*store, spec);
        }
    } catch (const InputError& e) {
        return BadInput(e.what());
    } catch (const StoreError& e) {
        std::fprintf(stderr, "gpm eval arc: %s\n", e.what());
        return kExitFailure;
    }
    return RunPlannedSweep(o, *store, sweep, DefaultOut(o), nullptr);
}

namespace {

// `gpm batch export arc`: the run planned as `gpm eval arc` would plan it (a new one,
// or --resume RUN for its pending items), then its request lines (app/cli/command_batch.h).
int RunBatchExportArc(const EvalArcOptions& o) {
    const char* command = "gpm batch export arc";
    OpenedStore opened = OpenStore(o.store, StoreUse::Create, command);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    const auto bad = [&](const std::string& message) {
        std::fprintf(stderr, "%s: %s\n", command, message.c_str());
        return kExitBadInput;
    };
    if (o.out.empty()) return bad("--out: give the requests file to write");
    if (!o.alphabets.empty()) return bad("--alphabets makes one run per alphabet; export one --alphabet at a time");
    if (o.context > 0 || o.context_from_server)
        return bad("--context is not taken by batch files: prompts over the context fail in the batch instead");
    if (const std::string conflict = OutputConflict("--out", o.out, ArcReadPaths(o, o.arc_dir, store)); !conflict.empty())
        return bad(conflict);
    std::string run_id;
    try {
        if (!o.resume.empty()) {
            ArcSweep sweep = ReopenArcSweep(store, o.resume);
            if (const std::string conflict = ResumeConflict(o, sweep); !conflict.empty())
                return bad("--resume " + sweep.run.id + ": " + conflict + "; leave it out or start a new run");
            run_id = sweep.run.id;
        } else {
            ArcSweepSpec spec = SpecFromOptions(o, o.alphabet, "--alphabet");
            if (IsBuiltinModel(spec.model))
                return bad("--model " + spec.model.name + " is a built-in: batch files are for server models (openai:MODEL)");
            if (const std::string unreachable = ResolveServerKind(spec.model, command); !unreachable.empty())
                return bad("--server auto could not ask the server (" + unreachable +
                           "); say which kind will answer the batch: --server openai|vllm|llamacpp|ollama");
            NoteConstraintSupport(spec);
            if (!spec.constraint_warning.empty())
                std::fprintf(stderr, "%s: warning: --constrain: %s\n", command, spec.constraint_warning.c_str());
            run_id = CreateArcSweep(store, spec).run.id;
        }
    } catch (const InputError& e) {
        return bad(e.what());
    } catch (const StoreError& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitFailure;
    }
    BatchExportOptions options;
    options.command = command;
    options.out = o.out;
    options.cache = o.no_cache ? CachePolicy::Off : CachePolicy::Auto;
    options.new_run = o.resume.empty();
    return RunBatchExport(store, run_id, options);
}

// The options of `gpm eval arc`, also those of `gpm batch export arc`.
void AddEvalArcOptions(CLI::App* cmd, const std::shared_ptr<EvalArcOptions>& o) {
    AddVersionFlag(cmd);
    AddArcDirOption(cmd, o->arc_dir);
    AddSplitOption(cmd, o->split)->capture_default_str();
    AddModelOption(cmd, o->model)->capture_default_str();
    AddPromptFormatOption(cmd, o->format)->capture_default_str();
    auto* alphabet = AddAlphabetOption(cmd, o->alphabet)->capture_default_str();
    cmd->add_option("--alphabets", o->alphabets,
                    "random:N: one run per random alphabet random:SEED..SEED+N-1, then mean ± sd per split")
        ->excludes(alphabet);
    cmd->add_option("--out", o->out, "Per-task results as JSONL (default: eval-arc-SPLIT.jsonl)");
    AddTemperatureOption(cmd, o->temperature);
    cmd->add_option("--top-p", o->top_p, "Nucleus sampling mass")->capture_default_str()->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--max-tokens", o->max_tokens, "Answer length limit (default: enough for a 30x30 grid)")
        ->check(CLI::Range(1, 1000000));
    cmd->add_option("--samples", o->samples, "Completions per test input (the first is scored)")
        ->capture_default_str()
        ->check(CLI::Range(1, 128));
    AddSeedOption(cmd, o->seed, "Seed for sampling models");
    cmd->add_option("--limit", o->limit, "Evaluate only the first N tasks")->check(CLI::Range(1, 1000000));
    AddBaseUrlOption(cmd, o->base_url);
    AddApiKeyEnvOption(cmd, o->api_key_env);
    AddEndpointOption(cmd, o->endpoint);
    AddConcurrencyOption(cmd, o->concurrency);
    AddServerOptions(cmd, o->server);
    AddResumeOption(cmd, o->resume,
                    "Continue run RUN (or the last one): its stored answers stay, its model errors are asked again");
    AddNoCacheFlag(cmd, o->no_cache);
    cmd->add_flag("--constrain", o->constrain,
                  "Ask the server to answer only with a well-formed grid (vLLM: a regex, llama.cpp: a GBNF grammar; "
                  "other servers say that they cannot)");
    cmd->add_option("--logprobs", o->logprobs, "Top-k logprobs per answer token to ask for and store")
        ->check(CLI::Range(0, 20));
    cmd->add_option_function<std::string>(
           "--context",
           [o](const std::string& value) {
               o->context_from_server = value == "server";
               if (!o->context_from_server) o->context = std::stoi(value);
           },
           "Context length, or \"server\" to ask the server (llama.cpp: per slot): prompts leaving fewer than "
           "--reserve tokens are reported as over context, not sent")
        ->type_name("N|server")
        ->check([](const std::string& value) -> std::string {
            if (value == "server") return "";
            if (value.empty() || value.size() > 9 || value.find_first_not_of("0123456789") != std::string::npos ||
                std::stoi(value) < 1)
                return "expected a number of tokens 1..100000000 or server, got \"" + value + "\"";
            return "";
        });
    cmd->add_option("--reserve", o->reserve, "Tokens left for the answer under --context")
        ->capture_default_str()
        ->check(CLI::Range(0, 100000000));
    cmd->add_option("--encoding", o->encoding,
                    "Encoding that counts prompt tokens (for --context, and to notice prompts the server truncated)")
        ->capture_default_str();
    cmd->add_option("--tokenizer", o->tokenizer, "Tokenizer file that counts prompt tokens, instead of --encoding")
        ->check(CLI::ExistingFile);
    AddStoreOption(cmd, o->store);
    AddQuietFlag(cmd, o->quiet);
}

}  // namespace

void AddEvalArcCommands(CliRegistry& cli) {
    auto o = std::make_shared<EvalArcOptions>();
    CLI::App* cmd = cli.eval->add_subcommand("arc", "Evaluate a model on ARC tasks");
    AddEvalArcOptions(cmd, o);
    cli.OnRun(cmd, [o, cmd] {
        o->given = GivenOptions(*cmd);
        return RunEvalArc(*o);
    });
    if (!cli.batch_export) return;
    auto b = std::make_shared<EvalArcOptions>();
    CLI::App* batch = cli.batch_export->add_subcommand(
        "arc", "Write an ARC run's requests as OpenAI batch files (the options of gpm eval arc; --out is the file)");
    AddEvalArcOptions(batch, b);
    batch->get_option("--out")->description("The requests file (JSONL); larger runs are split into FILE-1.jsonl, ...");
    batch->get_option("--resume")->description("Write the lines of run RUN's pending items (not those of a batch still running)");
    cli.OnRun(batch, [b, batch] {
        b->given = GivenOptions(*batch);
        return RunBatchExportArc(*b);
    });
}

}  // namespace gpm
