#pragma once
// Sweeps over ARC tasks, used by `gpm eval arc` and the window's sweep job.
//
// An item is one test input of one task. A run is planned once (CreateArcSweep
// stores its model, server, parameters, alphabet, format, seeds and source), then
// RunArcSweep works through the items not yet in the store with N workers, storing
// each item the moment it finishes. A run that was cancelled or killed is picked up
// again with ReopenArcSweep + RunArcSweep: stored items are skipped, so the final
// results are those of an uninterrupted run.
//
// In the window, a sweep is the body of a Job (app/jobs/job.h) through
// RunStoredSweep (app/jobs/stored_sweep_job.h), which wires the job's cancel flag,
// progress and results into SweepControl; the job is given ChainModel(chain), so
// that Cancel also ends the requests in flight (those are not stored). Store, sweep
// and chain must outlive the job: the job's owner keeps them.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/sources/arc_source.h"
#include "app/models/model_chain.h"
#include "app/models/model_factory.h"
#include "app/models/request_log.h"
#include "app/models/caching_model.h"
#include "app/store/experiment_store.h"
#include "app/sweep/stored_items.h"
#include "tasks/transform/arc_eval.h"

namespace gpm {

// Everything that defines an ARC run; stored with it, read back on resume.
struct ArcSweepSpec {
    std::string arc_dir;        // "" = $GPM_ARC_DIR, else the demo tasks
    std::string split = "all";  // training | evaluation | all
    int limit = 0;              // the first N tasks; 0 = all
    std::vector<std::string> task_ids;  // only these tasks (the window's filter); empty = all
    ModelSpec model;            // name, base_url, endpoint (api_key_env is never stored)
    std::string format = "listing";
    Alphabet alphabet;
    // Ask the server to answer only with a well-formed grid (ArcAnswerConstraint);
    // params.constraint is set from it when the sweep is planned or reopened.
    bool constrain = false;
    // Why the server cannot honour the constraint ("" when it can): stored with the run,
    // so that a constrained run that was not is never taken for one that was.
    std::string constraint_warning;
    // What counts the prompt's tokens (an encoding name, or a tokenizer file's path):
    // the check for prompts a server truncated, and --context. Stored, so that a batch
    // import checks with the run's own counter. Runs stored before it: p50k_base.
    std::string counter = "p50k_base";
    // max_tokens (0 = enough for the largest ARC answer), temperature, top_p, seed,
    // samples, logprobs.
    CompletionRequest params = [] {
        CompletionRequest p;
        p.max_tokens = 0;
        return p;
    }();
};

struct ArcSweepItem {
    int task = 0;     // index into source.set.tasks
    int test = 0;     // test input index
    std::string key;  // ArcItemKey
};

// The form a run stores its ARC folder in: absolute, normalised, no trailing "/".
std::string SourcePathKey(const std::string& path);

// "training/007bbfb7:0"; without the split for loose files ("mirror:0").
std::string ArcItemKey(const ArcTask& task, int test_index);

// 16 hex digits over the task's content (every train and test grid, expected
// outputs included): stored with each result, so that a resume tells a changed task.
std::string ArcTaskHash(const ArcTask& task);

struct ArcSweep {
    RunRecord run;
    ArcSweepSpec spec;
    ArcSource source;
    std::vector<ArcSweepItem> items;  // every item of the run, in source order
    std::string warning;              // e.g. the ARC folder changed since the run started
    int Total() const { return static_cast<int>(items.size()); }
};

// Loads the tasks and stores a new run (status running). Throws InputError for bad
// settings or tasks, StoreError when the store refuses.
ArcSweep CreateArcSweep(ExperimentStore& store, const ArcSweepSpec& spec);
// A stored run by id or "last" (the newest ARC run), with its spec and tasks.
// Throws InputError when there is no such run or its tasks cannot be loaded.
// Runs know their inputs: a stored result whose task changed since (ArcTaskHash) is
// removed so that the item is run and scored again, one whose task is gone is
// removed from the run; `warning` names both. Counts never exceed the items planned.
ArcSweep ReopenArcSweep(ExperimentStore& store, const std::string& run_id_or_last);

// A stored run read without changing the store (export, snapshot --run): the run and
// its spec. Throws InputError when there is no such ARC run or its settings are damaged.
struct StoredArcRun {
    RunRecord run;
    ArcSweepSpec spec;
};
StoredArcRun ReadArcRun(ExperimentStore& store, const std::string& run_id_or_last);
// A run's stored results over the tasks of `source`, one entry per task with its tests
// by index, as the ARC view shows them. A result whose task is not in `source`, or
// changed since it was stored (ArcTaskHash), is left out and named in *warning.
std::vector<ArcTaskResult> ArcResultsOver(const std::vector<ResultRecord>& results, const ArcSource& source,
                                          std::string* warning);

struct ArcSweepOutcome {
    // Every task with a finished test input, in source order, tests by index.
    std::vector<ArcTaskResult> tasks;
    std::vector<bool> complete;  // per entry of tasks: all its test inputs finished
    // Complete tasks count in tasks / tasks_solved; every finished item in tests.
    std::map<std::string, ArcSummary> by_split;  // "training", "evaluation", "tasks" (loose files)
    ArcSummary total;
    SweepProgress progress;
    std::string status;  // as stored: finished or cancelled
    bool Cancelled() const { return status == kRunCancelled; }
};

// Runs the items the store does not have yet, then marks the run finished (or
// cancelled when stopped early) and summarises everything stored for it. `model`
// must be thread-safe when concurrency > 1 (SweepModelChain makes it so). Throws
// StoreError when a result cannot be stored (after marking the run cancelled).
ArcSweepOutcome RunArcSweep(ArcSweep& sweep, Model& model, ExperimentStore& store, const SweepControl& control);

// The summary of what the store holds for the sweep's run, without running anything.
ArcSweepOutcome SummarizeArcSweep(const ArcSweep& sweep, const std::vector<ResultRecord>& results);

// The prompt settings of the spec (format and alphabet), as its items are run with.
ArcPromptSettings ArcSweepSettings(const ArcSweepSpec& spec);

// One item: BuildArcRequest with the spec's parameters, the model call (an exception
// becomes the item's error), decoding and scoring; as it will be stored.
ResultRecord RunArcItem(const ArcTask& task, int test_index, const ArcPromptSettings& settings,
                        const CompletionRequest& params, Model& model);
// Back from the store to the domain type (the prompt is not stored: empty).
ArcTestResult ArcTestResultFromRecord(const ResultRecord& record);


}  // namespace gpm
