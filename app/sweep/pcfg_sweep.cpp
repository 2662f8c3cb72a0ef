// Stored PCFG sweeps (see pcfg_sweep.h).
//
// Sections: lists and labels · the run record (spec <-> JSON) · planning · items ·
// the sweep · summaries
#include "app/sweep/pcfg_sweep.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "tasks/core/json_read.h"

#include "app/store/stable_hash.h"
#include "app/sweep/arc_sweep.h"
#include "app/sweep/run_params.h"
#include "app/version.h"
#include "tasks/core/error.h"
#include "tasks/core/number_text.h"
#include "tasks/prompt/alphabet_presets.h"

namespace gpm {

using nlohmann::json;

namespace {
constexpr const char* kFamily = "pcfg";
constexpr const char* kFormat = "paper";
}  // namespace

// ---- lists and labels ---------------------------------------------------------------

std::vector<int> ParsePcfgIntList(const std::string& text, const std::string& what, int lo, int hi) {
    const std::string expected = "expected whole numbers " + std::to_string(lo) + ".." + std::to_string(hi) +
                                 " separated by commas, got \"" + text + "\"";
    std::vector<int> values;
    size_t start = 0;
    while (start <= text.size()) {
        const size_t comma = std::min(text.find(',', start), text.size());
        std::string item = text.substr(start, comma - start);
        // Spaces after a comma are what people type; they mean nothing.
        item.erase(0, item.find_first_not_of(' ') == std::string::npos ? item.size() : item.find_first_not_of(' '));
        while (!item.empty() && item.back() == ' ') item.pop_back();
        if (item.empty() || item.size() > 9 || item.find_first_not_of("0123456789") != std::string::npos)
            throw InputError(what + ": " + expected);
        const int value = std::stoi(item);
        if (value < lo || value > hi) throw InputError(what + ": " + expected);
        if (std::find(values.begin(), values.end(), value) != values.end())
            throw InputError(what + ": " + item + " is given twice");
        values.push_back(value);
        start = comma + 1;
    }
    return values;
}

std::string PcfgIntListText(const std::vector<int>& values) {
    std::string text;
    for (int v : values) text += (text.empty() ? "" : ",") + std::to_string(v);
    return text;
}

std::string PcfgAlphabetsLabel(const std::vector<std::string>& specs) {
    if (specs.size() == 1) return specs[0];
    if (specs.empty()) return "no alphabet";
    // random:3, random:4, random:5 -> "random:3..5"
    bool consecutive = true;
    unsigned long long first = 0;
    for (size_t i = 0; i < specs.size() && consecutive; ++i) {
        unsigned long long seed = 0;
        int used = 0;
        consecutive = std::sscanf(specs[i].c_str(), "random:%llu%n", &seed, &used) == 1 &&
                      used == static_cast<int>(specs[i].size()) && (i == 0 || seed == first + i);
        if (i == 0) first = seed;
    }
    if (consecutive) return "random:" + std::to_string(first) + ".." + std::to_string(first + specs.size() - 1);
    return std::to_string(specs.size()) + " alphabets (" + specs.front() + " .. " + specs.back() + ")";
}

// ---- the run record -----------------------------------------------------------------

std::string PcfgPromptSizeProblem(const std::vector<int>& ks, int examples) {
    if (ks.empty()) return "";
    const int k = *std::max_element(ks.begin(), ks.end());
    const long long symbols = static_cast<long long>(k) * (examples + 1);
    if (symbols <= kPcfgMaxPromptSymbols) return "";
    return "k " + std::to_string(k) + " with " + std::to_string(examples) + " examples makes prompts of " +
           WithCommas(symbols) + " symbols, more than the limit of " + WithCommas(kPcfgMaxPromptSymbols) +
           " (k x (examples + 1))";
}

namespace {

RunRecord RunRecordOf(const PcfgRun& plan) {
    const PcfgRunSpec& spec = plan.spec;
    RunRecord run;
    run.family = kFamily;
    run.split = "grid";
    run.model = spec.model.name;
    run.server = ServerLabel(spec.model);
    json params = json::object();
    WriteSamplingParams(params, spec.params, spec.model);
    params["ks"] = spec.grid.ks;
    params["ws"] = spec.grid.ws;
    params["tasks_per_cell"] = spec.grid.tasks_per_cell;
    params["examples"] = spec.grid.task.examples;
    run.parameters = params.dump();
    json tokens = json::array();
    for (const Alphabet& a : plan.alphabets) tokens.push_back(a.Tokens());
    run.alphabet = json{{"specs", spec.alphabets}, {"tokens", tokens}}.dump();
    run.format = kFormat;
    run.seeds = json{{"tasks", spec.grid.first_seed}, {"sampling", spec.params.seed}}.dump();
    run.source = "pcfg grid";
    run.program_version = ProgramVersion();
    run.item_count = plan.Total();
    return run;
}

void CheckSpec(const PcfgRunSpec& spec) {
    if (spec.grid.ks.empty()) throw InputError("k values: give at least one k");
    for (int k : spec.grid.ks)
        if (k < 1 || k > kPcfgMaxK) throw InputError("k values: expected 1.." + std::to_string(kPcfgMaxK) + ", got " + std::to_string(k));
    for (int w : spec.grid.ws)
        if (w < 0 || w >= kPcfgMaxK)
            throw InputError("w values: expected 0.." + std::to_string(kPcfgMaxK - 1) + ", got " + std::to_string(w));
    if (PcfgSweepCells(spec.grid).empty())
        throw InputError("w values: expected at least one w below a k (a cell needs w < k)");
    if (spec.grid.tasks_per_cell < 1 || spec.grid.tasks_per_cell > kPcfgMaxTasksPerCell)
        throw InputError("tasks per cell: expected 1.." + std::to_string(kPcfgMaxTasksPerCell) + ", got " +
                         std::to_string(spec.grid.tasks_per_cell));
    if (spec.grid.task.examples < 0 || spec.grid.task.examples > kPcfgMaxExamples)
        throw InputError("examples: expected 0.." + std::to_string(kPcfgMaxExamples) + ", got " +
                         std::to_string(spec.grid.task.examples));
    if (const std::string problem = PcfgPromptSizeProblem(spec.grid.ks, spec.grid.task.examples); !problem.empty())
        throw InputError("examples: " + problem);
    if (spec.alphabets.empty() || spec.alphabets.size() > static_cast<size_t>(kPcfgMaxAlphabets))
        throw InputError("alphabets: expected 1.." + std::to_string(kPcfgMaxAlphabets) + " alphabets, got " +
                         std::to_string(spec.alphabets.size()));
    const long long total = static_cast<long long>(PcfgSweepCells(spec.grid).size()) * spec.grid.tasks_per_cell *
                            static_cast<long long>(spec.alphabets.size());
    if (total > kPcfgMaxRunTasks)
        throw InputError("the run would have " + std::to_string(total) + " tasks (cells x tasks per cell x alphabets); at most " +
                         std::to_string(kPcfgMaxRunTasks));
}

// Refused alphabets stop the run before its first request.
void CheckAlphabet(const Alphabet& alphabet, const std::string& label, int symbols) {
    const PcfgPromptSettings settings{kFormat, alphabet};
    for (const AlphabetIssue& issue : ValidatePcfgAlphabet(settings, symbols))
        if (issue.severity == AlphabetSeverity::Refused)
            throw InputError("alphabet " + label + " cannot be used: " + issue.message);
}

}  // namespace

// ---- planning -----------------------------------------------------------------------

PcfgRun PlanPcfgRun(const PcfgRunSpec& spec) {
    CheckSpec(spec);
    PcfgRun run;
    run.spec = spec;
    for (const std::string& name : spec.alphabets) {
        Alphabet alphabet;
        try {
            alphabet = ParseAlphabetSpec(name);
        } catch (const InputError& e) {
            throw InputError("alphabet " + name + ": " + e.what());
        }
        CheckAlphabet(alphabet, name, spec.grid.task.symbols);
        run.alphabets.push_back(std::move(alphabet));
    }
    run.tasks = GeneratePcfgSweep(spec.grid);
    return run;
}

PcfgRun CreatePcfgRun(ExperimentStore& store, const PcfgRunSpec& spec) {
    PcfgRun run = PlanPcfgRun(spec);
    run.run = store.CreateRun(RunRecordOf(run));
    return run;
}

PcfgRun ReopenPcfgRun(const RunRecord& record) {
    if (record.family != kFamily)
        throw InputError("run " + record.id + " is a " + record.family + " run, not a PCFG run");
    PcfgRun run;
    run.run = record;
    PcfgRunSpec& spec = run.spec;
    try {
        const json params = ReadJson(record.parameters, "stored parameters");
        const json alphabet = ReadJson(record.alphabet, "stored alphabet");
        const json seeds = ReadJson(record.seeds, "stored seeds");
        spec.model.name = record.model;
        if (record.server != "builtin") spec.model.base_url = record.server;
        ReadSamplingParams(params, spec.params, spec.model);
        spec.grid.ks = params.at("ks").get<std::vector<int>>();
        spec.grid.ws = params.at("ws").get<std::vector<int>>();
        spec.grid.tasks_per_cell = params.at("tasks_per_cell").get<int>();
        spec.grid.task.examples = params.at("examples").get<int>();
        spec.grid.first_seed = seeds.at("tasks").get<std::uint64_t>();
        spec.alphabets = alphabet.at("specs").get<std::vector<std::string>>();
        for (const auto& tokens : alphabet.at("tokens"))
            run.alphabets.emplace_back(tokens.get<std::vector<std::string>>(), "stored");
    } catch (const json::exception& e) {
        throw InputError("run " + record.id + ": its stored settings are damaged (" + e.what() + ")");
    }
    try {
        CheckSpec(spec);
        if (run.alphabets.size() != spec.alphabets.size()) throw InputError("alphabet specs and tokens differ in number");
    } catch (const InputError& e) {
        throw InputError("run " + record.id + ": " + e.what());
    }
    run.tasks = GeneratePcfgSweep(spec.grid);
    return run;
}

std::vector<RunListing> ListPcfgRuns(ExperimentStore& store) {
    std::vector<RunListing> runs = store.ListRuns(0);
    runs.erase(std::remove_if(runs.begin(), runs.end(), [](const RunListing& r) { return r.run.family != kFamily; }),
               runs.end());
    return runs;
}

// ---- items --------------------------------------------------------------------------

std::string PcfgItemKey(const PcfgItemId& id) {
    return "a" + std::to_string(id.alphabet) + "/k" + std::to_string(id.k) + "/w" + std::to_string(id.w) + "/" +
           std::to_string(id.index);
}

std::optional<PcfgItemId> ParsePcfgItemKey(const std::string& key) {
    PcfgItemId id;
    int used = 0;
    if (std::sscanf(key.c_str(), "a%d/k%d/w%d/%d%n", &id.alphabet, &id.k, &id.w, &id.index, &used) != 4 ||
        used != static_cast<int>(key.size()) || id.alphabet < 0 || id.k < 1 || id.w < 0 || id.index < 0)
        return std::nullopt;
    if (PcfgItemKey(id) != key) return std::nullopt;  // "a01/..." and the like
    return id;
}

namespace {

PcfgItemId IdOf(const PcfgRun& run, size_t alphabet, const PcfgTask& task) {
    return {static_cast<int>(alphabet), task.k, task.w, static_cast<int>(task.seed - run.spec.grid.first_seed)};
}

// The index into run.tasks of the task an id names, or -1.
long TaskIndex(const PcfgRun& run, const PcfgItemId& id) {
    const std::vector<PcfgCell> cells = PcfgSweepCells(run.spec.grid);
    const auto cell = std::find(cells.begin(), cells.end(), PcfgCell{id.k, id.w});
    if (cell == cells.end() || id.index >= run.spec.grid.tasks_per_cell ||
        id.alphabet >= static_cast<int>(run.alphabets.size()))
        return -1;
    return static_cast<long>(cell - cells.begin()) * run.spec.grid.tasks_per_cell + id.index;
}

}  // namespace

ResultRecord RunPcfgItem(const PcfgRun& run, size_t alphabet, size_t task_index, Model& model) {
    const PcfgTask& task = run.tasks[task_index];
    const PcfgPromptSettings settings{kFormat, run.alphabets[alphabet]};
    const PcfgTaskResult r = RunPcfgTask(task, settings, model, run.spec.params);
    const PcfgItemId id = IdOf(run, alphabet, task);
    ResultRecord record;
    record.item_key = PcfgItemKey(id);
    record.split = "a" + std::to_string(alphabet);
    record.task_id = "k" + std::to_string(task.k) + " w" + std::to_string(task.w);
    record.test_index = id.index;
    record.prompt_hash = HashHex(StableHash64(r.prompt));
    record.seed = run.spec.params.seed;
    record.completion = r.completion.text;
    record.finish_reason = r.completion.finish_reason;
    record.answer = r.prediction ? json(*r.prediction).dump() : "null";
    record.correct = r.correct;
    record.score = r.correct ? 1.0 : 0.0;
    record.latency_ms = r.completion.latency_ms;
    record.prompt_tokens = r.completion.prompt_tokens;
    record.completion_tokens = r.completion.completion_tokens;
    record.error = r.completion.error;
    if (!record.error.empty())
        record.error_kind = ErrorKindName(r.completion.error_kind == ErrorKind::None ? ErrorKind::Other : r.completion.error_kind);
    record.truncated = r.completion.server_truncated;
    record.tokens = TokenLogprobsToJson(r.completion.tokens);
    record.decode_error = r.decode_error;
    record.cached = r.completion.cached;
    return record;
}

std::string PcfgRunItemKey(const PcfgRun& run, size_t alphabet, size_t task) {
    return PcfgItemKey(IdOf(run, alphabet, run.tasks[task]));
}

// ---- the sweep ----------------------------------------------------------------------

std::string RunPcfgRun(PcfgRun& run, Model& model, ExperimentStore* store, const SweepControl& control,
                       const std::vector<ResultRecord>& stored, SweepProgress* progress_out) {
    // A stored model error is asked again; a wrong answer stays.
    std::unordered_set<std::string> have;
    for (const ResultRecord& r : stored)
        if (r.error.empty()) have.insert(r.item_key);
    SweepProgress progress;
    progress.total = run.Total();
    std::vector<size_t> todo;
    for (size_t a = 0; a < run.alphabets.size(); ++a)
        for (size_t t = 0; t < run.tasks.size(); ++t) {
            if (!have.count(PcfgItemKey(IdOf(run, a, run.tasks[t])))) todo.push_back(a * run.tasks.size() + t);
            else ++progress.done;
        }
    progress.resumed = progress.done;
    const bool stored_run = store && !run.run.id.empty();
    if (stored_run && run.run.status != kRunRunning) store->SetRunStatus(run.run.id, kRunRunning);
    run.run.status = kRunRunning;

    std::exception_ptr failure;
    try {
        RunStoredItems(
            run.run.id, todo,
            [&](size_t n) { return RunPcfgItem(run, n / run.tasks.size(), n % run.tasks.size(), model); },
            stored_run ? store : nullptr, control, progress);
    } catch (...) {
        failure = std::current_exception();
    }
    run.run.status = progress.done >= progress.total ? kRunFinished : kRunCancelled;
    if (stored_run) {
        try {
            store->SetRunStatus(run.run.id, run.run.status);
        } catch (const StoreError&) {
            if (!failure) throw;
        }
    }
    if (progress_out) *progress_out = progress;
    if (failure) std::rethrow_exception(failure);
    return run.run.status;
}

// ---- summaries ----------------------------------------------------------------------

std::vector<PcfgSummary> SummarizePcfgRun(const PcfgRun& run, const std::vector<ResultRecord>& results) {
    const std::vector<PcfgCell> cells = PcfgSweepCells(run.spec.grid);
    std::vector<PcfgSummary> out(run.alphabets.size(), PcfgSummary(cells));
    for (const ResultRecord& record : results) {
        const std::optional<PcfgItemId> id = ParsePcfgItemKey(record.item_key);
        if (!id || TaskIndex(run, *id) < 0) continue;
        PcfgTaskResult r;
        r.k = id->k;
        r.w = id->w;
        r.correct = record.correct.value_or(false);
        r.decode_error = record.decode_error;
        r.completion.error = record.error;
        r.completion.finish_reason = record.finish_reason;
        out[static_cast<size_t>(id->alphabet)].Add(r);
    }
    return out;
}

std::optional<PcfgTaskResult> PcfgTaskResultFromRecord(const PcfgRun& run, const ResultRecord& record) {
    const std::optional<PcfgItemId> id = ParsePcfgItemKey(record.item_key);
    if (!id) return std::nullopt;
    const long index = TaskIndex(run, *id);
    if (index < 0) return std::nullopt;
    const PcfgTask& task = run.tasks[static_cast<size_t>(index)];
    const PcfgPromptSettings settings{kFormat, run.alphabets[static_cast<size_t>(id->alphabet)]};
    PcfgTaskResult r;
    r.k = task.k;
    r.w = task.w;
    r.seed = task.seed;
    r.program = PcfgToPrefix(task.program);
    r.prompt = BuildPcfgPrompt(task, settings);
    r.completion.text = record.completion;
    r.completion.finish_reason = record.finish_reason;
    r.completion.latency_ms = record.latency_ms;
    r.completion.prompt_tokens = record.prompt_tokens;
    r.completion.completion_tokens = record.completion_tokens;
    r.completion.error = record.error;
    r.completion.cached = record.cached;
    r.expected = task.query.output;
    r.decode_error = record.decode_error;
    r.correct = record.correct.value_or(false);
    try {
        const json answer = ReadJson(record.answer, "stored answer");
        if (!answer.is_null()) r.prediction = answer.get<std::vector<int>>();
    } catch (const std::exception& e) {
        r.decode_error = "stored answer unreadable: " + std::string(e.what());
    }
    return r;
}

}  // namespace gpm
