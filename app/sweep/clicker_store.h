#pragma once
// Clicker-training runs kept in the experiment store, for the window's clicker view
// and `gpm eval clicker` (one format for both, so either can reopen the other's run).
//
// A run: family "clicker", split "clicker", model and server as for other runs, and
// in the parameters JSON everything needed to rebuild the loop:
//   {"seed", "scene_seed", "step_seconds", "episode_seconds", "explore_episodes",
//    "answer_max_tokens", "token_budget", "negatives_without_positives",
//    "rewarder" ("person" for the window's clicker, else a scripted rewarder's name),
//    "episodes" (the CLI's target; 0 = open-ended, the window's)}
// One result per final tuple, stored the moment its reward is known: item_key
// "s000042" (the step index, six digits, more past 999999), test_index the step
// index, score and correct the reward, and the completion column the tuple as JSON:
//   {"reward": 1, "observation": [ex, ey, ez, bx, by, bz], "action": [ax, ay, az],
//    "time": 84.0, "episode": 2, "source": "model"}
// Reopening = ClickerLoop::Rebuild(config, tuples 0..n-1): the run continues exactly
// where it stood (the loop's randomness is a function of seed and step).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/store/experiment_store.h"
#include "tasks/improve/clicker_loop.h"

namespace gpm {

inline constexpr const char* kClickerFamily = "clicker";
inline constexpr const char* kClickerPerson = "person";

struct ClickerRunSpec {
    ClickerLoopConfig config;
    std::string model = "builtin:clicker-nearest";
    std::string server = "builtin";
    std::string rewarder = kClickerPerson;  // or a ClickerRewarderName
    int episodes = 0;                       // 0 = open-ended
};

nlohmann::json ClickerConfigJson(const ClickerLoopConfig& config);
// Throws InputError naming the field ("step_seconds: ...").
ClickerLoopConfig ClickerConfigFromJson(const nlohmann::json& j);

nlohmann::json ClickerTupleJson(const ClickerTuple& tuple);
// Throws InputError "`where`: ..." naming the field.
ClickerTuple ClickerTupleFromJson(const nlohmann::json& j, const std::string& where);

struct ClickerStoredRun {
    RunRecord run;
    ClickerRunSpec spec;
};

// A new run in the store (status running).
ClickerStoredRun CreateClickerRun(ExperimentStore& store, const ClickerRunSpec& spec);
// The spec of a stored run; throws InputError when it is not a clicker run or damaged.
ClickerStoredRun ReopenClickerRun(const RunRecord& run);
// The clicker runs of the store, newest first.
std::vector<RunListing> ListClickerRuns(ExperimentStore& store);

std::string ClickerItemKey(std::uint64_t step);  // "s000042"
ResultRecord ClickerResultRecord(const std::string& run_id, std::uint64_t step, const ClickerTuple& tuple);
// The stored tuples in step order, the unbroken start 0..n-1 (a tuple after a gap
// is left out). Throws InputError naming a damaged item.
std::vector<ClickerTuple> StoredClickerTuples(const std::vector<ResultRecord>& results);

// Stores tuples [*stored, loop.Tuples().size()) and moves *stored on. Returns how
// many were new (a tuple the run already has is skipped, not stored twice).
int StoreNewClickerTuples(ExperimentStore& store, const std::string& run_id, const ClickerLoop& loop,
                          std::size_t* stored);

}  // namespace gpm
