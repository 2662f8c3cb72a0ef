#pragma once
// A stored run planned as batch files and its results taken back (`gpm batch`).
//
// Export and import run each pending item through the live sweep's own item
// function (RunArcItem, RunPcfgItem), with a model in place of the HTTP client:
//   export: BatchRecorder takes the requests the client would send (its own request
//           builder: OpenAiModel::PlannedRequests and RequestBody) and answers
//           nothing, so nothing is stored for those items; an item the completion
//           cache answers (or one refused before sending) is stored as a live sweep
//           stores it, and gets no line;
//   import: BatchAnswerer answers each request from the item's result lines through
//           the client's own answer reader (OpenAiModel::ReadAnswer), so an imported
//           item is decoded, scored, cached and stored exactly as a live one.
// The chain around both is the family's live one: the completion cache, then (ARC)
// the truncation check when its tokenizer is installed.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/batch/batch_file.h"
#include "app/models/caching_model.h"
#include "app/models/model_factory.h"
#include "app/store/experiment_store.h"

namespace gpm {

// What batch commands need of a stored run, whatever its family.
struct BatchPlan {
    RunRecord run;
    ModelSpec model;                                      // as stored: a server model with a known kind
    std::vector<std::string> keys;                        // every item of the run, in order
    std::function<ResultRecord(size_t, Model&)> run_item;  // the live sweep's item function
    // The live sweep checks for prompts the server truncated (`gpm eval arc` does, with
    // the default encoding when it is installed; `gpm eval pcfg` does not).
    bool truncation_check = false;
    std::string counter = "p50k_base";  // what counts the prompt's tokens: an encoding or a tokenizer file
    std::string warning;                                  // e.g. the ARC folder changed since
    std::shared_ptr<void> holds;                          // the sweep the functions refer to
};

// An ARC, PCFG or sinusoid run by id (or "last"). Throws InputError when there is none, it is
// another family, its model is a built-in, or its server kind was never found.
BatchPlan OpenBatchPlan(ExperimentStore& store, const std::string& run_id_or_last);

// "/v1/completions" or "/v1/chat/completions".
std::string BatchUrl(const ModelSpec& model);

struct BatchExport {
    std::vector<std::string> lines;  // request lines, in item order
    int items = 0;                   // items with lines
    int stored = 0;                  // items stored now without a line (the cache, over context)
    int present = 0;                 // items the run already had
};

// The lines for every item the store does not hold as an answer (a model error is
// asked again), storing what the cache answers. Throws InputError when the model
// cannot be made, StoreError when the store fails.
BatchExport ExportBatch(const BatchPlan& plan, ExperimentStore& store, CachePolicy policy);

struct BatchImportReport {
    int imported = 0;    // items stored now (answers and model errors)
    int answers = 0;     // of imported, without a model error
    int present = 0;     // items the run already had (or lines that changed nothing)
    int pending = 0;     // items with no (or not every) result line: still to be asked
    int duplicates = 0;  // lines whose custom id came before
    int unknown = 0;     // lines of this run naming no item (or a request the item does not make)
    // Items whose lines answer another request than the item makes now (the program
    // writes its prompts differently since the export): not imported, still pending.
    int stale = 0;
    std::vector<std::string> unchecked;  // request files that could not be read back: "FILE: why"
    std::map<std::string, int> errors;      // imported model errors by kind
    std::map<std::string, int> other_runs;  // lines of other runs, by run id
    std::vector<std::string> first_errors;  // the first model error of each kind
    std::string status;                     // the run's status after the import
};

// Throws InputError naming the file when one holds lines, but none of them of run
// `run_id` (the wrong file, not an empty import). `paths[i]` names files[i].
void RequireLinesOfRun(const std::vector<BatchOutputFile>& files, const std::vector<std::string>& paths,
                       const std::string& run_id);

// One line: "imported 12 items (10 answers, 2 model errors), already present 0,
// pending 3; run ID: finished".
std::string DescribeImport(const BatchImportReport& report, const std::string& run_id);

// Imports the result lines of `files` (already parsed) into the plan's run.
// Idempotent: an item stored with an answer is never replaced. Stops between items
// when *cancel is set. Each answer is checked against the request file it was exported
// in (the store names the run's files): an item that would now be asked differently
// is left pending, so that a result never names a prompt it did not answer.
BatchImportReport ImportBatch(const BatchPlan& plan, ExperimentStore& store, const std::vector<BatchOutputFile>& files,
                              CachePolicy policy, const std::atomic<bool>* cancel = nullptr);

}  // namespace gpm
