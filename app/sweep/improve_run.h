#pragma once
// Online sequence-improvement runs kept in the experiment store (the paper's
// CartPole, Grid and Marker in Cup loops, tasks/improve/online_loop.h), for the
// window's improvement view and `gpm improve`.
//
// A run is `trials` independent trials of one OnlineLoop each, with one model and
// one set of settings. Its spec is stored with the run (family "improve", split the
// environment name, the spec in the parameters JSON), so a run reopened after a
// restart makes exactly the same loops. Every finished episode is one result, stored
// the moment it ends, keyed "t0/e012" (trial 0, episode 12; episodes zero-padded to
// three digits, more digits past 999). Its completion column holds the episode as
// JSON (ImproveEpisodeJson); score holds its return.
//
// Trials run one after another inside, episode by episode; with a server model up
// to `concurrency` trials run at once on threads (the model must be thread-safe:
// SweepModelChain makes it so); built-in models run every trial in place on the
// calling thread. Cancelling is checked before every environment step: an episode
// cut short is not stored, and a resume runs it again from its start.
//
// Resume: each trial's stored episodes 0..n-1 are read back (a damaged one is an
// InputError naming its item) and the loop is rebuilt with OnlineLoop::Resume, which
// continues with episode n exactly as an uninterrupted run would (everything random
// in an episode comes from (seed, trial, episode)). Episodes are never stored twice:
// InsertResult refuses a key the run already holds.
//
// A run need not be stored: RunImproveTrials with store = nullptr keeps nothing.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/models/model_factory.h"
#include "app/store/experiment_store.h"
#include "tasks/improve/context_buffer.h"
#include "tasks/improve/improve_format.h"
#include "tasks/improve/online_loop.h"
#include "tasks/improve/target_return.h"
#include "tasks/model/model.h"

namespace gpm {

inline constexpr const char* kImproveFamily = "improve";
inline constexpr int kImproveMaxTrials = 1000;

struct ImproveRunSpec {
    ImproveTask environment = ImproveTask::CartPole;
    ModelSpec model;
    int episodes = -1;         // model episodes per trial; -1 = the paper's (CartPole 100, Grid 50, Marker 1)
    int random_episodes = -1;  // exploration episodes first; -1 = the task's (CartPole 100, Grid 20, Marker 0)
    int trials = 1;
    std::uint64_t seed = 0;    // the environments' and the random policy's
    BufferOrder ordering = BufferOrder::Ascending;  // not Manual (an editor's, not a run's)
    bool reward_labels = true;
    int token_budget = kPaperTokenBudget;
    // An encoding name ("cl100k_base") or a tokenizer file counts the budget; ""
    // uses the documented estimate (token_counter.h).
    std::string tokenizer;
    int concurrency = 0;  // trials at once; 0 = DefaultConcurrency(model) (1 for built-ins)
    CartPoleTargetSettings cartpole_target;
    // temperature (the loop's), top_p, seed, logprobs; max_tokens is the loop's own.
    CompletionRequest params = [] {
        CompletionRequest p;
        p.max_tokens = 0;
        return p;
    }();
};

// The loop settings of one trial.
OnlineSettings ImproveTrialSettings(const ImproveRunSpec& spec, int trial);
int ImproveEpisodesPerTrial(const ImproveRunSpec& spec);
// The spec as stored (the run's parameters JSON) and back. FromJson throws
// InputError naming the field.
nlohmann::json ImproveSpecJson(const ImproveRunSpec& spec);
ImproveRunSpec ImproveSpecFromJson(const nlohmann::json& j);
// "sorted" (ascending, labelled), "descending", "random order", "collected",
// "no rewards" (labels off; any ordering but ascending is added: "no rewards, random
// order"): the condition names of the paper's Marker in Cup figure.
std::string ImproveConditionLabel(const ImproveRunSpec& spec);

struct ImproveRun {
    RunRecord run;  // id "" when not stored
    ImproveRunSpec spec;
    int EpisodesPerTrial() const { return ImproveEpisodesPerTrial(spec); }
    int Total() const { return spec.trials * EpisodesPerTrial(); }
};

// Checks the spec (InputError naming the field: trials, ordering, tokenizer, ...).
// Nothing is stored.
ImproveRun PlanImproveRun(const ImproveRunSpec& spec);
// PlanImproveRun, then a new run in the store (status running).
ImproveRun CreateImproveRun(ExperimentStore& store, const ImproveRunSpec& spec);
// A stored run with its spec. Throws InputError when the record is not an improve run
// or its settings are damaged.
ImproveRun ReopenImproveRun(const RunRecord& run);
// The improve runs of the store, newest first.
std::vector<RunListing> ListImproveRuns(ExperimentStore& store);
// What `gpm runs list` shows of an improve run after its status:
// "cartpole, 3 trials x 200 episodes, ascending, labels". "" for other families.
std::string ImproveRunListNote(const RunRecord& run);

struct ImproveItemId {
    int trial = 0;
    int episode = 0;
    bool operator==(const ImproveItemId&) const = default;
};
std::string ImproveItemKey(const ImproveItemId& id);  // "t0/e012"
std::optional<ImproveItemId> ParseImproveItemKey(const std::string& key);

// The stored form of one finished episode:
//   {"trial", "episode", "random", "return", "target", "invalid_answers",
//    "dims", "states", "actions",
//    "steps": [{"action", "invalid", "reason", "answer", "prompt_hash" (16 hex digits,
//               FNV-1a 64 of the prompt; "" for a random step), "prompt_tokens"}]}
// Random steps store only their action.
nlohmann::json ImproveEpisodeJson(int trial, const EpisodeRecord& episode);
// Back; throws InputError "item t0/e012: its stored episode is damaged (...)".
EpisodeRecord ImproveEpisodeFromRecord(const ImproveRun& run, const ResultRecord& record);
// One finished episode as it will be stored.
ResultRecord ImproveResultRecord(const ImproveRun& run, int trial, const EpisodeRecord& episode, double latency_ms);

// Per trial, the stored episodes 0..n-1 (the unbroken start; an episode after a gap
// is left out and will be run again). Throws InputError naming a damaged item.
std::vector<std::vector<EpisodeRecord>> StoredImproveEpisodes(const ImproveRun& run,
                                                              const std::vector<ResultRecord>& results);

struct ImproveProgress {
    int done = 0;     // finished episodes, stored earlier and now
    int total = 0;
    int resumed = 0;  // of done, found in the store when the run started
    int invalid_answers = 0;  // in the episodes finished now
};

struct ImproveEpisodeEvent {
    int trial = 0;
    const EpisodeRecord* episode = nullptr;
    const ImproveProgress* progress = nullptr;
};

struct ImproveControl {
    int concurrency = 0;  // 0 = the spec's; built-in models always run in place (1)
    // Checked before every environment step; the episode cut short is not stored.
    const std::atomic<bool>* cancel = nullptr;
    // After each episode is stored, on the thread that ran it, one call at a time.
    std::function<void(const ImproveEpisodeEvent&)> on_episode;
    // After every environment step (the window's live view), on the trial's thread,
    // one call at a time. The loop is only valid during the call.
    std::function<void(int trial, const OnlineLoop& loop)> on_step;
    // Before every environment step, on the trial's thread, one call at a time: the
    // window's pause / single step (it may block) and its context edits (the loop's
    // buffer may be changed here; such edits are not part of what a resume rebuilds).
    // False stops the run as a cancel does.
    std::function<bool(int trial, OnlineLoop& loop)> before_step;
};

// Runs the episodes `stored` does not hold (all of them for a new run), storing each
// as it ends, then marks a stored run finished or cancelled and returns that status.
// Throws InputError for a damaged stored episode (before anything runs) and
// rethrows a StoreError or the first exception of a trial.
std::string RunImproveTrials(ImproveRun& run, Model& model, ExperimentStore* store, const ImproveControl& control,
                             const std::vector<ResultRecord>& stored = {});

// ---- summaries

struct ImproveTrialSummary {
    int trial = 0;
    std::vector<int> returns;      // per finished episode, in order (the unbroken start)
    std::vector<int> best_so_far;  // max return up to each episode
    int random_episodes = 0;       // of returns, the first ones
    int invalid_answers = 0;
    std::optional<double> random_mean;  // mean return of the random phase
    std::optional<double> model_mean;   // of the model phase
    int best = 0;
    bool complete = false;
};

struct MeanSd {
    double mean = 0.0;
    double sd = 0.0;  // sample standard deviation (n - 1); 0 for one value
    int n = 0;
};
MeanSd MeanAndSd(const std::vector<double>& values);

struct ImproveRunSummary {
    ImproveRunSpec spec;
    std::string condition;  // ImproveConditionLabel
    std::vector<ImproveTrialSummary> trials;  // every trial of the spec, finished episodes or not
    std::vector<double> mean_curve;           // mean return per episode over the trials that reached it
    std::vector<double> mean_best_so_far;     // mean of best_so_far likewise
    MeanSd random_mean, model_mean, best, invalid_answers;  // over trials that have the phase
    std::vector<std::string> damaged;  // item keys whose stored episode could not be read
};

ImproveRunSummary SummarizeImproveRun(const ImproveRun& run, const std::vector<ResultRecord>& results);

// The CLI's table (no "run:" line, the CLI prints that):
//
//   cartpole  builtin:nearest  3 trials x (20 random + 5 model) episodes  ascending, labels, budget 1024
//   trial  random  model   best  invalid  episodes
//       0    21.3   93.0    200        0     25/25
//   ...
//   mean   21.0 ± 0.4  ...
std::string FormatImproveSummary(const ImproveRunSummary& summary);

// The paper's Marker in Cup comparison: one row per condition (runs of the same
// condition pooled), the model phase's return mean ± sd over their trials.
struct ImproveConditionRow {
    std::string condition;
    int runs = 0;
    MeanSd model_return;
    MeanSd best;
};
std::vector<ImproveConditionRow> CompareImproveConditions(const std::vector<ImproveRunSummary>& runs);
std::string FormatImproveComparison(const std::vector<ImproveConditionRow>& rows);

}  // namespace gpm
