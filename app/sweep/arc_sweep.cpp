// ARC sweeps: planning a run, running its items on workers, resuming, summarising.
//
// Sections: names · the run record (spec <-> JSON) · planning · one item · the sweep ·
// summaries · the model chain
#include "app/sweep/arc_sweep.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "tasks/core/json_read.h"

#include "app/store/stable_hash.h"
#include "app/models/model_wrappers.h"
#include "app/sweep/run_params.h"
#include "app/version.h"
#include "tasks/transform/arc_confidence.h"
#include "tasks/transform/arc_constraint.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_models.h"

namespace gpm {

// ---- names --------------------------------------------------------------------------

std::string ArcItemKey(const ArcTask& task, int test_index) {
    return (task.split.empty() ? "" : task.split + "/") + task.id + ":" + std::to_string(test_index);
}

std::string ArcTaskHash(const ArcTask& task) {
    nlohmann::json content = nlohmann::json::array();
    for (const auto* pairs : {&task.train, &task.test}) {
        nlohmann::json list = nlohmann::json::array();
        for (const ArcPair& pair : *pairs)
            list.push_back({GridToRows(pair.input), pair.output ? nlohmann::json(GridToRows(*pair.output)) : nullptr});
        content.push_back(std::move(list));
    }
    return HashHex(StableHash64(content.dump()));
}

ArcPromptSettings ArcSweepSettings(const ArcSweepSpec& spec) {
    ArcPromptSettings settings;
    settings.format = spec.format;
    settings.alphabet = spec.alphabet;
    return settings;
}

// ---- the run record -----------------------------------------------------------------

namespace {

using nlohmann::json;


ArcPromptSettings SettingsOf(const ArcSweepSpec& spec) { return ArcSweepSettings(spec); }

RunRecord RunRecordOf(const ArcSweepSpec& spec, const std::string& source_path, int items) {
    RunRecord run;
    run.family = "arc";
    run.split = spec.split;
    run.model = spec.model.name;
    run.server = ServerLabel(spec.model);
    json params = json::object();
    WriteSamplingParams(params, spec.params, spec.model);
    params["samples"] = spec.params.samples;
    params["limit"] = spec.limit;
    params["tasks"] = spec.task_ids;
    params["constrain"] = spec.constrain;
    params["counter"] = spec.counter;
    if (!spec.constraint_warning.empty()) params["constraint_warning"] = spec.constraint_warning;
    run.parameters = params.dump();
    run.alphabet = json{{"name", spec.alphabet.Name()}, {"tokens", spec.alphabet.Tokens()}}.dump();
    run.format = spec.format;
    run.seeds = json{{"sampling", spec.params.seed}}.dump();
    run.source = source_path;
    run.program_version = ProgramVersion();
    run.item_count = items;
    return run;
}

ArcSweepSpec SpecOf(const RunRecord& run) {
    ArcSweepSpec spec;
    try {
        const json params = ReadJson(run.parameters, "stored parameters");
        const json alphabet = ReadJson(run.alphabet, "stored alphabet");
        spec.arc_dir = run.source;
        spec.split = run.split;
        spec.limit = params.at("limit").get<int>();
        // Runs stored before task lists existed have none: all tasks.
        if (params.contains("tasks")) spec.task_ids = params.at("tasks").get<std::vector<std::string>>();
        if (params.contains("constrain")) spec.constrain = params.at("constrain").get<bool>();
        if (params.contains("counter")) spec.counter = params.at("counter").get<std::string>();
        if (params.contains("constraint_warning"))
            spec.constraint_warning = params.at("constraint_warning").get<std::string>();
        spec.model.name = run.model;
        if (run.server != "builtin") spec.model.base_url = run.server;
        spec.format = run.format;
        spec.alphabet =
            Alphabet(alphabet.at("tokens").get<std::vector<std::string>>(), alphabet.at("name").get<std::string>());
        ReadSamplingParams(params, spec.params, spec.model);
        spec.params.samples = params.at("samples").get<int>();
    } catch (const std::exception& e) {
        throw InputError("run " + run.id + ": its stored settings are damaged (" + e.what() + ")");
    }
    return spec;
}

// ---- planning -----------------------------------------------------------------------

std::vector<ArcSweepItem> PlanItems(const ArcTaskSet& set, int limit, const std::vector<std::string>& task_ids) {
    const size_t count = limit > 0 ? std::min(set.tasks.size(), static_cast<size_t>(limit)) : set.tasks.size();
    const std::set<std::string> only(task_ids.begin(), task_ids.end());
    std::vector<ArcSweepItem> items;
    for (size_t t = 0; t < count; ++t) {
        const ArcTask& task = set.tasks[t];
        if (!only.empty() && !only.count(task.id)) continue;
        for (int i = 0; i < static_cast<int>(task.test.size()); ++i)
            items.push_back({static_cast<int>(t), i, ArcItemKey(task, i)});
    }
    return items;
}

}  // namespace

std::string SourcePathKey(const std::string& path) {
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    if (ec) return path;
    absolute = absolute.lexically_normal();
    if (!absolute.has_filename() && absolute.has_parent_path() && absolute != absolute.root_path())
        absolute = absolute.parent_path();
    return absolute.string();
}

ArcSweep CreateArcSweep(ExperimentStore& store, const ArcSweepSpec& requested) {
    ArcSweep sweep;
    sweep.spec = requested;
    if (!FindGridFormat(sweep.spec.format))
        throw InputError("unknown format \"" + sweep.spec.format + "\", expected one of: " + GridFormatNames());
    if (sweep.spec.params.samples < 1) throw InputError("samples must be at least 1");
    sweep.source = LoadArcSource(sweep.spec.arc_dir, "", sweep.spec.split);
    // Stored as used, so a replay does not depend on today's defaults.
    if (sweep.spec.params.max_tokens <= 0) sweep.spec.params.max_tokens = ArcMaxAnswerTokens(SettingsOf(sweep.spec));
    sweep.spec.arc_dir = SourcePathKey(sweep.source.path);
    if (sweep.spec.constrain) sweep.spec.params.constraint = ArcAnswerConstraint(*FindGridFormat(sweep.spec.format), sweep.spec.alphabet);
    for (const std::string& id : sweep.spec.task_ids) {
        const auto& tasks = sweep.source.set.tasks;
        if (std::none_of(tasks.begin(), tasks.end(), [&](const ArcTask& t) { return t.id == id; }))
            throw InputError("task \"" + id + "\" is not in " + sweep.source.label);
    }
    sweep.items = PlanItems(sweep.source.set, sweep.spec.limit, sweep.spec.task_ids);
    if (sweep.items.empty()) throw InputError("no task to evaluate in " + sweep.source.label);
    sweep.run = store.CreateRun(RunRecordOf(sweep.spec, sweep.spec.arc_dir, sweep.Total()));
    return sweep;
}

namespace {

// "a, b, c and 4 more"
std::string FewNames(const std::set<std::string>& names) {
    std::string text;
    int shown = 0;
    for (const std::string& name : names) {
        if (shown == 5) return text + " and " + std::to_string(names.size() - 5) + " more";
        text += (shown++ ? ", " : "") + name;
    }
    return text;
}

void AddWarning(std::string& warning, const std::string& text) { warning += (warning.empty() ? "" : "; ") + text; }

// The resume side of "runs know their inputs" (see ReopenArcSweep).
void ForgetStaleResults(ExperimentStore& store, ArcSweep& sweep) {
    std::unordered_map<std::string, const ArcSweepItem*> planned;
    for (const ArcSweepItem& item : sweep.items) planned.emplace(item.key, &item);
    std::vector<std::string> hashes(sweep.source.set.tasks.size());
    std::vector<std::string> stale;
    std::set<std::string> changed, gone;
    for (const ResultRecord& r : store.Results(sweep.run.id)) {
        const auto found = planned.find(r.item_key);
        const std::string task_name = (r.split.empty() ? "" : r.split + "/") + r.task_id;
        if (found == planned.end()) {
            stale.push_back(r.item_key);
            gone.insert(task_name);
            continue;
        }
        if (r.input_hash.empty()) continue;  // stored before hashes were: nothing to compare
        std::string& hash = hashes[static_cast<size_t>(found->second->task)];
        if (hash.empty()) hash = ArcTaskHash(sweep.source.set.tasks[static_cast<size_t>(found->second->task)]);
        if (r.input_hash != hash) {
            stale.push_back(r.item_key);
            changed.insert(task_name);
        }
    }
    if (stale.empty()) return;
    store.DeleteResults(sweep.run.id, stale);
    if (!changed.empty())
        AddWarning(sweep.warning, std::to_string(changed.size()) + (changed.size() == 1 ? " task" : " tasks") +
                                      " changed since the run started (" + FewNames(changed) +
                                      "): their stored results are dropped and they are run and scored again");
    if (!gone.empty())
        AddWarning(sweep.warning, std::to_string(gone.size()) + (gone.size() == 1 ? " task is" : " tasks are") +
                                      " no longer in " + sweep.source.path + " (" + FewNames(gone) +
                                      "): their results are dropped from the run");
}

}  // namespace

StoredArcRun ReadArcRun(ExperimentStore& store, const std::string& run_id_or_last) {
    const std::optional<RunRecord> run = store.FindRun(run_id_or_last, "arc");
    if (!run) {
        throw InputError(run_id_or_last == "last" ? "no ARC run in " + store.Path()
                                                  : "no run \"" + run_id_or_last + "\" in " + store.Path());
    }
    if (run->family != "arc") throw InputError("run " + run->id + " is a " + run->family + " run, not an ARC run");
    return {*run, SpecOf(*run)};
}

ArcSweep ReopenArcSweep(ExperimentStore& store, const std::string& run_id_or_last) {
    StoredArcRun stored = ReadArcRun(store, run_id_or_last);
    const RunRecord* run = &stored.run;
    ArcSweep sweep;
    sweep.run = stored.run;
    sweep.spec = std::move(stored.spec);
    if (const GridFormat* format = FindGridFormat(sweep.spec.format); format && sweep.spec.constrain)
        sweep.spec.params.constraint = ArcAnswerConstraint(*format, sweep.spec.alphabet);
    sweep.source = LoadArcSource(sweep.spec.arc_dir, "", sweep.spec.split);
    if (SourcePathKey(DemoArcDir()) == sweep.spec.arc_dir) sweep.source.label = "demo tasks";
    sweep.items = PlanItems(sweep.source.set, sweep.spec.limit, sweep.spec.task_ids);
    ForgetStaleResults(store, sweep);
    if (sweep.Total() != run->item_count) {
        AddWarning(sweep.warning, "run " + run->id + " had " + std::to_string(run->item_count) + " items, " + sweep.source.path +
                        " now gives " + std::to_string(sweep.Total()) + ": the tasks changed since the run started");
        store.SetItemCount(run->id, sweep.Total());
        sweep.run.item_count = sweep.Total();
    }
    return sweep;
}

std::vector<ArcTaskResult> ArcResultsOver(const std::vector<ResultRecord>& results, const ArcSource& source,
                                          std::string* warning) {
    std::unordered_map<std::string, size_t> by_name;  // "split/id" (or "id") -> task index
    for (size_t i = 0; i < source.set.tasks.size(); ++i) {
        const ArcTask& t = source.set.tasks[i];
        by_name.emplace((t.split.empty() ? "" : t.split + "/") + t.id, i);
    }
    std::vector<std::string> hashes(source.set.tasks.size());
    std::map<size_t, ArcTaskResult> found;
    std::set<std::string> changed, gone;
    for (const ResultRecord& r : results) {
        const std::string name = (r.split.empty() ? "" : r.split + "/") + r.task_id;
        const auto it = by_name.find(name);
        if (it == by_name.end()) {
            gone.insert(name);
            continue;
        }
        const ArcTask& task = source.set.tasks[it->second];
        std::string& hash = hashes[it->second];
        if (!r.input_hash.empty()) {
            if (hash.empty()) hash = ArcTaskHash(task);
            if (r.input_hash != hash) {
                changed.insert(name);
                continue;
            }
        }
        ArcTaskResult& held = found[it->second];
        held.task_id = task.id;
        held.split = task.split;
        held.tests.push_back(ArcTestResultFromRecord(r));
    }
    std::vector<ArcTaskResult> out;
    for (auto& [index, result] : found) {
        std::sort(result.tests.begin(), result.tests.end(),
                  [](const ArcTestResult& a, const ArcTestResult& b) { return a.test_index < b.test_index; });
        out.push_back(std::move(result));
    }
    if (warning) {
        warning->clear();
        if (!changed.empty())
            AddWarning(*warning, std::to_string(changed.size()) + (changed.size() == 1 ? " task" : " tasks") +
                                     " changed since the run stored its answer (" + FewNames(changed) +
                                     "): shown without it");
        if (!gone.empty())
            AddWarning(*warning, std::to_string(gone.size()) + (gone.size() == 1 ? " task of the run is" : " tasks of the run are") +
                                     " not in " + source.label + " (" + FewNames(gone) + ")");
    }
    return out;
}

// ---- one item -----------------------------------------------------------------------

ResultRecord RunArcItem(const ArcTask& task, int test_index, const ArcPromptSettings& settings,
                        const CompletionRequest& params, Model& model) {
    ResultRecord record;
    record.item_key = ArcItemKey(task, test_index);
    record.input_hash = ArcTaskHash(task);
    record.split = task.split;
    record.task_id = task.id;
    record.test_index = test_index;
    record.seed = params.seed;
    CompletionRequest request;
    const GridFormat* format = FindGridFormat(settings.format);
    try {
        if (!format) throw InputError("unknown format \"" + settings.format + "\"");
        request = BuildArcRequest(task, test_index, settings);
    } catch (const std::exception& e) {
        // A task this alphabet cannot write is that item's error, not the sweep's end.
        record.error = e.what();
        record.error_kind = ErrorKindName(ErrorKind::Other);
        record.finish_reason = "error";
        return record;
    }
    ApplySamplingParams(request, params);
    record.prompt_hash = HashHex(StableHash64(request.prompt));

    const Completion c = FirstCompletion(model, request);
    record.completion = c.text;
    record.finish_reason = c.finish_reason;
    record.latency_ms = c.latency_ms;
    record.prompt_tokens = c.prompt_tokens;
    record.completion_tokens = c.completion_tokens;
    record.error = c.error;
    record.error_kind = c.error.empty() ? "" : ErrorKindName(c.error_kind == ErrorKind::None ? ErrorKind::Other : c.error_kind);
    record.truncated = c.server_truncated;
    record.tokens = TokenLogprobsToJson(c.tokens);
    record.cached = c.cached;
    std::optional<Grid> prediction;
    if (c.error.empty()) {
        DecodeResult decoded = DecodeGrid(c.text, *format, settings.alphabet);
        prediction = std::move(decoded.grid);
        record.decode_error = std::move(decoded.error);
    }
    record.answer = prediction ? json(GridToRows(*prediction)).dump() : "null";
    const auto& expected = task.test[static_cast<size_t>(test_index)].output;
    if (expected) {
        record.correct = prediction.has_value() && *prediction == *expected;
        record.score = *record.correct ? 1.0 : 0.0;
    }
    return record;
}

ArcTestResult ArcTestResultFromRecord(const ResultRecord& record) {
    ArcTestResult test;
    test.test_index = record.test_index;
    test.completion.text = record.completion;
    test.completion.finish_reason = record.finish_reason;
    test.completion.latency_ms = record.latency_ms;
    test.completion.prompt_tokens = record.prompt_tokens;
    test.completion.completion_tokens = record.completion_tokens;
    test.completion.error = record.error;
    test.completion.error_kind = ParseErrorKind(record.error_kind);
    test.completion.server_truncated = record.truncated;
    test.completion.cached = record.cached;
    test.decode_error = record.decode_error;
    test.correct = record.correct;
    try {
        const json answer = ReadJson(record.answer, "stored answer");
        if (!answer.is_null()) test.prediction = GridFromRows(answer.get<std::vector<std::vector<int>>>());
    } catch (const std::exception& e) {
        test.decode_error = "stored answer unreadable: " + std::string(e.what());
    }
    try {
        test.completion.tokens = TokenLogprobsFromJson(record.tokens);
    } catch (const std::exception&) {
        // Damaged logprobs lose the confidence only, not the answer.
    }
    return test;
}

// ---- the sweep ----------------------------------------------------------------------

ArcSweepOutcome RunArcSweep(ArcSweep& sweep, Model& model, ExperimentStore& store, const SweepControl& control) {
    const std::string& run_id = sweep.run.id;
    const ArcPromptSettings settings = SettingsOf(sweep.spec);

    SweepProgress progress;
    progress.total = sweep.Total();
    std::vector<size_t> todo;
    {
        std::unordered_map<std::string, const ResultRecord*> stored;
        const std::vector<ResultRecord> results = store.Results(run_id);
        for (const auto& r : results) stored.emplace(r.item_key, &r);
        for (size_t i = 0; i < sweep.items.size(); ++i) {
            const auto found = stored.find(sweep.items[i].key);
            // A model error is asked again; a wrong answer or a decode error stays.
            if (found == stored.end() || !found->second->error.empty()) {
                todo.push_back(i);
                continue;
            }
            ++progress.done;
            if (found->second->correct.value_or(false)) ++progress.solved;
        }
        progress.resumed = progress.done;
    }
    if (sweep.run.status != kRunRunning) {
        store.SetRunStatus(run_id, kRunRunning);
        sweep.run.status = kRunRunning;
    }

    std::exception_ptr failure;
    try {
        RunStoredItems(
            run_id, todo,
            [&](size_t i) {
                const ArcSweepItem& item = sweep.items[i];
                return RunArcItem(sweep.source.set.tasks[static_cast<size_t>(item.task)], item.test, settings,
                                  sweep.spec.params, model);
            },
            &store, control, progress);
    } catch (...) {
        failure = std::current_exception();
    }

    const std::vector<ResultRecord> results = store.Results(run_id);
    ArcSweepOutcome outcome = SummarizeArcSweep(sweep, results);
    outcome.progress.resumed = progress.resumed;
    outcome.progress.cached = progress.cached;
    outcome.progress.unreached = progress.unreached;
    outcome.progress.server_lost = progress.server_lost;
    outcome.status = outcome.progress.done >= outcome.progress.total ? kRunFinished : kRunCancelled;
    try {
        store.SetRunStatus(run_id, outcome.status);
        sweep.run.status = outcome.status;
    } catch (const StoreError&) {
        if (!failure) throw;
    }
    if (failure) std::rethrow_exception(failure);
    return outcome;
}

// ---- summaries ----------------------------------------------------------------------

namespace {

void AddTests(ArcSummary& summary, const ArcTaskResult& result) {
    for (const auto& test : result.tests) {
        ++summary.tests;
        if (test.correct) ++summary.tests_scored;
        if (test.correct.value_or(false)) ++summary.tests_solved;
        if (!test.decode_error.empty()) ++summary.decode_errors;
        if (!test.completion.error.empty()) ++summary.model_errors;
        if (test.completion.server_truncated) ++summary.truncated;
    }
}

}  // namespace

ArcSweepOutcome SummarizeArcSweep(const ArcSweep& sweep, const std::vector<ResultRecord>& results) {
    std::unordered_map<std::string, const ResultRecord*> by_key;
    for (const auto& r : results) by_key.emplace(r.item_key, &r);

    const GridFormat* format = FindGridFormat(sweep.spec.format);
    ArcSweepOutcome outcome;
    outcome.status = sweep.run.status;
    outcome.progress.total = sweep.Total();
    size_t i = 0;
    while (i < sweep.items.size()) {
        const int task_index = sweep.items[i].task;
        const ArcTask& task = sweep.source.set.tasks[static_cast<size_t>(task_index)];
        ArcTaskResult result;
        result.task_id = task.id;
        result.split = task.split;
        int planned = 0;
        for (; i < sweep.items.size() && sweep.items[i].task == task_index; ++i) {
            ++planned;
            const auto found = by_key.find(sweep.items[i].key);
            if (found == by_key.end()) continue;
            result.tests.push_back(ArcTestResultFromRecord(*found->second));
            ArcTestResult& test = result.tests.back();
            if (test.prediction && !test.completion.tokens.empty() && format)
                test.cell_confidence = CellConfidence(test.completion, *test.prediction, *format, sweep.spec.alphabet)
                                           .value_or(std::vector<double>{});
            ++outcome.progress.done;
            if (found->second->correct.value_or(false)) ++outcome.progress.solved;
            if (!found->second->error.empty()) ++outcome.progress.errors;
        }
        if (result.tests.empty()) continue;
        const bool complete = static_cast<int>(result.tests.size()) == planned;
        ArcSummary& split = outcome.by_split[task.split.empty() ? "tasks" : task.split];
        if (complete) {
            split.Add(result);
            outcome.total.Add(result);
        } else {
            AddTests(split, result);
            AddTests(outcome.total, result);
        }
        outcome.tasks.push_back(std::move(result));
        outcome.complete.push_back(complete);
    }
    return outcome;
}

}  // namespace gpm
