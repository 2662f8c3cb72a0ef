#pragma once
// Sinusoid completion runs kept in the experiment store (`gpm eval sinusoid`).
//
// A run is one model over every (family, periods of context) setting, each asked
// `trials` times (trial i with seed + i). Its spec is stored with the run (family
// "sinusoid"): the series, the prompt format, the fill policy, the DTW band and the
// sampling, so a run reopened later regenerates exactly the same prompts. Each
// finished trial is one result, keyed "sin/p3/t7" (family, periods as the shortest
// text that reads back the same number, trial); its answer column holds the decoded
// series as a JSON array (a gap is null) and its score the DTW to the ground truth.
//
// A stored trial comes back as the trial it was (SinusoidTrialFromRecord): the stored
// completion decoded and scored again with the run's settings, which the decoder and
// DTW do deterministically; the sinusoid view shows stored trials that way.
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "app/models/model_factory.h"
#include "app/store/experiment_store.h"
#include "app/sweep/stored_items.h"
#include "tasks/complete/series_tasks.h"

namespace gpm {

inline constexpr const char* kSinusoidRunFamily = "sinusoid";

struct SinusoidRunSpec {
    ModelSpec model;
    std::vector<SinusoidFamily> families = {SinusoidFamily::Sin};
    std::vector<double> periods = {3, 5};  // of context
    // a, b, step, horizon_periods, scale and range; family and context_periods are
    // each setting's.
    SinusoidParams shape;
    CompletionSettings settings;
};

// One (family, periods) setting of a run.
struct SinusoidSetting {
    SinusoidFamily family = SinusoidFamily::Sin;
    double periods = 3;
    SeriesTask task;
    std::string prompt;  // EncodeSeriesPrompt of the context with the run's format
};

struct SinusoidRun {
    RunRecord run;  // id "" when not stored
    SinusoidRunSpec spec;
    std::vector<SinusoidSetting> settings;  // family-major: families x periods
    int Total() const { return static_cast<int>(settings.size()) * spec.settings.trials; }
    // Item n is trial n % trials of setting n / trials.
    std::string ItemKey(size_t n) const;
    // The item a key names, or -1.
    long ItemIndex(const std::string& key) const;
    // The setting of `family` and `periods`, or -1.
    long SettingIndex(SinusoidFamily family, double periods) const;

    std::unordered_map<std::string, size_t> index;  // key -> item
};

// "3", "2.5", "0.1": the shortest text that reads back as the same double.
std::string PeriodsText(double periods);
// "sin/p3/t7"
std::string SinusoidItemKey(SinusoidFamily family, double periods, int trial);

// The series parameters of one setting.
SinusoidParams SinusoidSettingParams(const SinusoidRunSpec& spec, SinusoidFamily family, double periods);

// Checks the spec and makes the settings' tasks and prompts; nothing is stored.
// Throws InputError: a series problem names its field after `where` (ValidateSinusoidParams:
// "--.b: ..."), a family or periods given twice "--family: sin is given twice" (and
// "--periods").
SinusoidRun PlanSinusoidRun(const SinusoidRunSpec& spec, const std::string& where = "sinusoid");
// PlanSinusoidRun, then a new run in the store (status running).
SinusoidRun CreateSinusoidRun(ExperimentStore& store, const SinusoidRunSpec& spec, const std::string& where = "sinusoid");
// A stored sinusoid run with its settings. Throws InputError when the record is not a
// sinusoid run or its settings are damaged.
SinusoidRun ReopenSinusoidRun(const RunRecord& record);

// The stored results whose prompt is not the one the run makes now (their prompt hash
// differs: a program that writes the series otherwise): a resume asks them again.
std::vector<std::string> SinusoidStaleKeys(const SinusoidRun& run, const std::vector<ResultRecord>& results);

// One trial as it will be stored.
ResultRecord RunSinusoidItem(const SinusoidRun& run, size_t item, Model& model);

// Runs the items `stored` does not hold as answers (all of them for a new run; its
// model errors again), then marks a stored run finished or cancelled. Returns that
// status. Rethrows a StoreError.
std::string RunSinusoidRun(SinusoidRun& run, Model& model, ExperimentStore* store, const SweepControl& control,
                           const std::vector<ResultRecord>& stored = {}, SweepProgress* progress_out = nullptr);

// A stored trial back as the trial: the stored completion decoded and scored with the
// run's settings. nullopt when the key is not one of the run's items.
std::optional<TrialResult> SinusoidTrialFromRecord(const SinusoidRun& run, const ResultRecord& record);
// The stored trials of one setting, in trial order (missing ones left out).
std::vector<TrialResult> SinusoidSettingTrials(const SinusoidRun& run, size_t setting,
                                               const std::vector<ResultRecord>& results);

}  // namespace gpm
