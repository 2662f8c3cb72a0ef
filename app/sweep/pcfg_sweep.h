#pragma once
// PCFG sweeps kept in the experiment store (the window's PCFG sweep view).
//
// A run is one model over the k x w grid, once per alphabet (several random
// alphabets give the paper's token-invariance spread). Its spec is stored with the
// run (family "pcfg"), so a run reopened after a restart regenerates exactly the
// same tasks; each finished task is one result, keyed "a0/k8/w3/17" (alphabet 0,
// cell k = 8, w = 3, the 18th task of the cell, seed first_seed + 17). The answer
// column holds the decoded symbols as a JSON array, or null.
//
// A run need not be stored: RunPcfgRun with store = nullptr keeps nothing (scenes
// run their sweeps that way, so a snapshot never depends on the store).
#include <optional>
#include <string>
#include <vector>

#include "app/models/model_factory.h"
#include "app/store/experiment_store.h"
#include "app/sweep/stored_items.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/transform/pcfg.h"
#include "tasks/transform/pcfg_eval.h"

namespace gpm {

// Bounds shared by `gpm eval pcfg` and the sweep view.
inline constexpr int kPcfgMaxK = 1024;  // GeneratePcfgTask seeds a cell by k * 1024 + w
inline constexpr int kPcfgMaxTasksPerCell = 100000;
inline constexpr int kPcfgMaxExamples = 1000;
// k x (examples + 1), the symbols of the largest prompt: k 1024 with 1000 examples
// (a million) took about 100 s a task.
inline constexpr long long kPcfgMaxPromptSymbols = 65536;
// "" when the largest k with `examples` examples is within kPcfgMaxPromptSymbols,
// else the reason ("k 1024 with 1000 examples makes prompts of 1,025,024 symbols ...").
std::string PcfgPromptSizeProblem(const std::vector<int>& ks, int examples);
inline constexpr int kPcfgMaxAlphabets = kMaxRandomAlphabets;
inline constexpr long long kPcfgMaxRunTasks = 10000000;  // cells x tasks a cell x alphabets

// "1,2,4" -> {1, 2, 4}: whole numbers lo..hi, each once. Throws InputError
// prefixed by `what` ("--k", "k values").
std::vector<int> ParsePcfgIntList(const std::string& text, const std::string& what, int lo, int hi);
// "1,2,4"
std::string PcfgIntListText(const std::vector<int>& values);

struct PcfgRunSpec {
    ModelSpec model;
    // One pass over the grid per alphabet spec (ParseAlphabetSpec: digits, paper,
    // random:7, ...).
    std::vector<std::string> alphabets = {"digits"};
    PcfgSweepOptions grid;
    // temperature, top_p, seed, logprobs; max_tokens 0 = each task's own bound.
    CompletionRequest params = [] {
        CompletionRequest p;
        p.max_tokens = 0;
        return p;
    }();
};

// "digits", "random:3", "random:0..4" (five consecutive seeds), else "3 alphabets (a .. c)".
std::string PcfgAlphabetsLabel(const std::vector<std::string>& specs);

struct PcfgRun {
    RunRecord run;  // id "" when not stored
    PcfgRunSpec spec;
    std::vector<Alphabet> alphabets;  // as written in the prompts
    std::vector<PcfgTask> tasks;      // GeneratePcfgSweep(spec.grid)
    int Total() const { return static_cast<int>(alphabets.size() * tasks.size()); }
};

// Checks the spec (InputError naming the field: k values, alphabet, ...), makes the
// alphabets (a refused one is an error) and generates the tasks. Nothing is stored.
PcfgRun PlanPcfgRun(const PcfgRunSpec& spec);
// PlanPcfgRun, then a new run in the store (status running).
PcfgRun CreatePcfgRun(ExperimentStore& store, const PcfgRunSpec& spec);
// A stored PCFG run with its tasks; the alphabets are the stored tokens, not the
// specs made again. Throws InputError when the record is not a PCFG run or damaged.
PcfgRun ReopenPcfgRun(const RunRecord& run);
// The PCFG runs of the store, newest first.
std::vector<RunListing> ListPcfgRuns(ExperimentStore& store);

struct PcfgItemId {
    int alphabet = 0;
    int k = 0;
    int w = 0;
    int index = 0;  // in its cell: the task's seed is first_seed + index
};
std::string PcfgItemKey(const PcfgItemId& id);
std::optional<PcfgItemId> ParsePcfgItemKey(const std::string& key);

// The item key of task `task` under alphabet `alphabet` of the run.
std::string PcfgRunItemKey(const PcfgRun& run, size_t alphabet, size_t task);

// One task under one alphabet, as it will be stored.
ResultRecord RunPcfgItem(const PcfgRun& run, size_t alphabet, size_t task, Model& model);

// Runs the items `stored` does not hold as answers (all of them for a new run; its
// model errors again), then marks a stored run finished or cancelled. Returns that
// status; *progress_out gets the counts (whether the server was lost). `model` must
// be thread-safe when control.concurrency > 1. Rethrows a StoreError.
std::string RunPcfgRun(PcfgRun& run, Model& model, ExperimentStore* store, const SweepControl& control,
                       const std::vector<ResultRecord>& stored = {}, SweepProgress* progress_out = nullptr);

// One summary per alphabet over the run's grid, from its results.
std::vector<PcfgSummary> SummarizePcfgRun(const PcfgRun& run, const std::vector<ResultRecord>& results);

// A stored result back as the task's result: the task regenerated from the run's
// spec, its prompt rebuilt, the answer decoded from the record. nullopt when the key
// is not one of the run's tasks.
std::optional<PcfgTaskResult> PcfgTaskResultFromRecord(const PcfgRun& run, const ResultRecord& record);

}  // namespace gpm
