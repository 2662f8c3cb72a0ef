// Stored sinusoid completion runs (see sinusoid_run.h).
//
// Sections: keys · the run record (spec <-> JSON) · planning · items · the sweep ·
// stored trials
#include "app/sweep/sinusoid_run.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "app/models/caching_model.h"
#include "app/models/model_chain.h"
#include "app/store/stable_hash.h"
#include "app/sweep/run_params.h"
#include "app/version.h"
#include "tasks/core/error.h"
#include "tasks/core/json_read.h"

namespace gpm {

using nlohmann::json;

// ---- keys ---------------------------------------------------------------------------

std::string PeriodsText(double periods) {
    char text[64];
    const auto result = std::to_chars(text, text + sizeof text, periods);
    return std::string(text, result.ptr);
}

std::string SinusoidItemKey(SinusoidFamily family, double periods, int trial) {
    return std::string(SinusoidFamilyName(family)) + "/p" + PeriodsText(periods) + "/t" + std::to_string(trial);
}

std::string SinusoidRun::ItemKey(size_t n) const {
    const size_t trials = static_cast<size_t>(spec.settings.trials);
    const SinusoidSetting& s = settings[n / trials];
    return SinusoidItemKey(s.family, s.periods, static_cast<int>(n % trials));
}

long SinusoidRun::ItemIndex(const std::string& key) const {
    const auto it = index.find(key);
    return it == index.end() ? -1 : static_cast<long>(it->second);
}

long SinusoidRun::SettingIndex(SinusoidFamily family, double periods) const {
    for (size_t i = 0; i < settings.size(); ++i)
        if (settings[i].family == family && settings[i].periods == periods) return static_cast<long>(i);
    return -1;
}

// ---- the run record -----------------------------------------------------------------

namespace {

CompletionRequest SamplingOf(const CompletionSettings& s) {
    CompletionRequest r;
    r.temperature = s.temperature;
    r.seed = s.seed;
    r.max_tokens = s.max_tokens;
    return r;
}

RunRecord RunRecordOf(const SinusoidRun& plan) {
    const SinusoidRunSpec& spec = plan.spec;
    const CompletionSettings& s = spec.settings;
    RunRecord run;
    run.family = kSinusoidRunFamily;
    std::vector<std::string> families;
    for (SinusoidFamily f : spec.families) families.push_back(SinusoidFamilyName(f));
    for (const std::string& f : families) run.split += (run.split.empty() ? "" : ",") + f;
    run.model = spec.model.name;
    run.server = ServerLabel(spec.model);
    json params = json::object();
    WriteSamplingParams(params, SamplingOf(s), spec.model);
    params["families"] = families;
    params["periods"] = spec.periods;
    params["a"] = spec.shape.a;
    params["b"] = spec.shape.b;
    params["step"] = spec.shape.step;
    params["horizon_periods"] = spec.shape.horizon_periods;
    params["scale"] = spec.shape.scale;
    params["range"] = {spec.shape.range.lo, spec.shape.range.hi};
    params["trials"] = s.trials;
    params["fill"] = FillPolicyName(s.fill);
    params["band"] = s.dtw.band;
    run.parameters = params.dump();
    run.format = json{{"step_separator", s.format.step_separator},
                      {"dim_separator", s.format.dim_separator},
                      {"spaced_digits", s.format.spaced_digits}}
                     .dump();
    run.seeds = json{{"sampling", s.seed}, {"trial", "seed + trial"}}.dump();
    run.source = "sinusoid series";
    run.program_version = ProgramVersion();
    run.item_count = plan.Total();
    return run;
}

}  // namespace

// ---- planning -----------------------------------------------------------------------

SinusoidParams SinusoidSettingParams(const SinusoidRunSpec& spec, SinusoidFamily family, double periods) {
    SinusoidParams p = spec.shape;
    p.family = family;
    p.context_periods = periods;
    return p;
}

SinusoidRun PlanSinusoidRun(const SinusoidRunSpec& spec, const std::string& where) {
    if (spec.families.empty()) throw InputError(where + ".family: give at least one family");
    if (spec.periods.empty()) throw InputError(where + ".context_periods: give at least one number of periods");
    for (size_t i = 0; i < spec.families.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (spec.families[i] == spec.families[j])
                throw InputError(where + ".family: " + SinusoidFamilyName(spec.families[i]) + " is given twice");
    for (size_t i = 0; i < spec.periods.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (spec.periods[i] == spec.periods[j])
                throw InputError(where + ".context_periods: " + PeriodsText(spec.periods[i]) + " is given twice");
    // The settings' own checks say "settings.trials"; a run names its fields itself.
    try {
        ValidateCompletionSettings(spec.settings, 1);
    } catch (const InputError& e) {
        std::string what = e.what();
        if (what.rfind("settings.", 0) == 0) what = where + "." + what.substr(9);
        throw InputError(what);
    }
    SinusoidRun run;
    run.spec = spec;
    for (SinusoidFamily family : spec.families)
        for (double periods : spec.periods) {
            const SinusoidParams p = SinusoidSettingParams(spec, family, periods);
            ValidateSinusoidParams(p, where);
            SinusoidSetting s;
            s.family = family;
            s.periods = periods;
            s.task = MakeSinusoidTask(p);
            s.prompt = EncodeSeriesPrompt(s.task.context, spec.settings.format);
            run.settings.push_back(std::move(s));
        }
    for (size_t n = 0; n < static_cast<size_t>(run.Total()); ++n) run.index.emplace(run.ItemKey(n), n);
    return run;
}

SinusoidRun CreateSinusoidRun(ExperimentStore& store, const SinusoidRunSpec& spec, const std::string& where) {
    SinusoidRun run = PlanSinusoidRun(spec, where);
    run.run = store.CreateRun(RunRecordOf(run));
    return run;
}

SinusoidRun ReopenSinusoidRun(const RunRecord& record) {
    if (record.family != kSinusoidRunFamily)
        throw InputError("run " + record.id + " is a " + record.family + " run, not a sinusoid run");
    SinusoidRunSpec spec;
    try {
        const json params = ReadJson(record.parameters, "stored parameters");
        const json format = ReadJson(record.format, "stored format");
        spec.model.name = record.model;
        if (record.server != "builtin") spec.model.base_url = record.server;
        CompletionRequest sampling;
        ReadSamplingParams(params, sampling, spec.model);
        CompletionSettings& s = spec.settings;
        s.temperature = sampling.temperature;
        s.seed = sampling.seed;
        s.max_tokens = sampling.max_tokens;
        spec.families.clear();
        for (const std::string& name : params.at("families").get<std::vector<std::string>>()) {
            const auto family = ParseSinusoidFamily(name);
            if (!family) throw InputError("stored family \"" + name + "\" is not sin, xsin or decay");
            spec.families.push_back(*family);
        }
        spec.periods = params.at("periods").get<std::vector<double>>();
        spec.shape.a = params.at("a").get<double>();
        spec.shape.b = params.at("b").get<double>();
        spec.shape.step = params.at("step").get<double>();
        spec.shape.horizon_periods = params.at("horizon_periods").get<double>();
        spec.shape.scale = params.at("scale").get<double>();
        spec.shape.range.lo = params.at("range").at(0).get<int>();
        spec.shape.range.hi = params.at("range").at(1).get<int>();
        s.trials = params.at("trials").get<int>();
        const std::string fill = params.at("fill").get<std::string>();
        const auto policy = ParseFillPolicy(fill);
        if (!policy) throw InputError("stored fill \"" + fill + "\" is not repeat, nan or cut");
        s.fill = *policy;
        s.dtw.band = params.at("band").get<int>();
        s.format.step_separator = format.at("step_separator").get<std::string>();
        s.format.dim_separator = format.at("dim_separator").get<std::string>();
        s.format.spaced_digits = format.at("spaced_digits").get<bool>();
    } catch (const json::exception& e) {
        throw InputError("run " + record.id + ": its stored settings are damaged (" + e.what() + ")");
    } catch (const InputError& e) {
        throw InputError("run " + record.id + ": " + e.what());
    }
    SinusoidRun run;
    try {
        run = PlanSinusoidRun(spec, "stored");
    } catch (const InputError& e) {
        throw InputError("run " + record.id + ": " + e.what());
    }
    run.run = record;
    return run;
}

// ---- items --------------------------------------------------------------------------

namespace {

// The decoded series as JSON: one number a step, null for a gap.
std::string AnswerJson(const TrialResult& t) {
    if (!t.completion.error.empty()) return "null";
    json values = json::array();
    for (double v : t.decoded.values.values) values.push_back(std::isfinite(v) ? json(v) : json(nullptr));
    return values.dump();
}

}  // namespace

ResultRecord RunSinusoidItem(const SinusoidRun& run, size_t item, Model& model) {
    const int trials = run.spec.settings.trials;
    const SinusoidSetting& setting = run.settings[item / static_cast<size_t>(trials)];
    const int trial = static_cast<int>(item % static_cast<size_t>(trials));
    const TrialResult t = RunTrial(setting.task, model, run.spec.settings, trial);
    ResultRecord record;
    record.item_key = SinusoidItemKey(setting.family, setting.periods, trial);
    record.split = SinusoidFamilyName(setting.family);
    record.task_id = record.split + " " + PeriodsText(setting.periods);
    record.test_index = trial;
    record.prompt_hash = HashHex(StableHash64(setting.prompt));
    record.seed = run.spec.settings.seed + static_cast<std::uint64_t>(trial);
    record.completion = t.completion.text;
    record.finish_reason = t.completion.finish_reason;
    record.answer = AnswerJson(t);
    if (std::isfinite(t.dtw)) record.score = t.dtw;
    record.latency_ms = t.completion.latency_ms;
    record.prompt_tokens = t.completion.prompt_tokens;
    record.completion_tokens = t.completion.completion_tokens;
    record.error = t.completion.error;
    if (!record.error.empty())
        record.error_kind = ErrorKindName(t.completion.error_kind == ErrorKind::None ? ErrorKind::Other : t.completion.error_kind);
    else if (t.decoded.ValidSteps() < t.decoded.horizon)
        record.decode_error = t.decoded.Summary();
    record.truncated = t.completion.server_truncated;
    record.tokens = TokenLogprobsToJson(t.completion.tokens);
    record.cached = t.completion.cached;
    return record;
}

std::vector<std::string> SinusoidStaleKeys(const SinusoidRun& run, const std::vector<ResultRecord>& results) {
    std::vector<std::string> hashes;
    for (const SinusoidSetting& s : run.settings) hashes.push_back(HashHex(StableHash64(s.prompt)));
    std::vector<std::string> stale;
    for (const ResultRecord& r : results) {
        const long n = run.ItemIndex(r.item_key);
        if (n >= 0 && r.prompt_hash != hashes[static_cast<size_t>(n) / static_cast<size_t>(run.spec.settings.trials)])
            stale.push_back(r.item_key);
    }
    return stale;
}

// ---- the sweep ----------------------------------------------------------------------

std::string RunSinusoidRun(SinusoidRun& run, Model& model, ExperimentStore* store, const SweepControl& control,
                           const std::vector<ResultRecord>& stored, SweepProgress* progress_out) {
    // A stored model error is asked again; any other stored trial stays.
    std::unordered_set<std::string> have;
    for (const ResultRecord& r : stored)
        if (r.error.empty()) have.insert(r.item_key);
    SweepProgress progress;
    progress.total = run.Total();
    std::vector<size_t> todo;
    for (size_t n = 0; n < static_cast<size_t>(run.Total()); ++n) {
        if (!have.count(run.ItemKey(n))) todo.push_back(n);
        else ++progress.done;
    }
    progress.resumed = progress.done;
    const bool stored_run = store && !run.run.id.empty();
    if (stored_run && run.run.status != kRunRunning) store->SetRunStatus(run.run.id, kRunRunning);
    run.run.status = kRunRunning;

    std::exception_ptr failure;
    try {
        RunStoredItems(
            run.run.id, todo, [&](size_t n) { return RunSinusoidItem(run, n, model); }, stored_run ? store : nullptr,
            control, progress);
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

// ---- stored trials ------------------------------------------------------------------

std::optional<TrialResult> SinusoidTrialFromRecord(const SinusoidRun& run, const ResultRecord& record) {
    const long n = run.ItemIndex(record.item_key);
    if (n < 0) return std::nullopt;
    const int trials = run.spec.settings.trials;
    const SinusoidSetting& setting = run.settings[static_cast<size_t>(n) / static_cast<size_t>(trials)];
    Completion c;
    c.text = record.completion;
    c.finish_reason = record.finish_reason;
    c.latency_ms = record.latency_ms;
    c.prompt_tokens = record.prompt_tokens;
    c.completion_tokens = record.completion_tokens;
    c.error = record.error;
    c.cached = record.cached;
    c.server_truncated = record.truncated;
    return ScoreTrial(setting.task, run.spec.settings, static_cast<int>(n % trials), std::move(c));
}

std::vector<TrialResult> SinusoidSettingTrials(const SinusoidRun& run, size_t setting,
                                               const std::vector<ResultRecord>& results) {
    const size_t trials = static_cast<size_t>(run.spec.settings.trials);
    std::vector<std::optional<TrialResult>> by_trial(trials);
    for (const ResultRecord& r : results) {
        const long n = run.ItemIndex(r.item_key);
        if (n < 0 || static_cast<size_t>(n) / trials != setting) continue;
        by_trial[static_cast<size_t>(n) % trials] = SinusoidTrialFromRecord(run, r);
    }
    std::vector<TrialResult> out;
    for (auto& t : by_trial)
        if (t) out.push_back(std::move(*t));
    return out;
}

}  // namespace gpm
