#pragma once
// ARC results as the view holds them: each with what produced it (model, server,
// run, the hash of each prompt), so that what is drawn can say where it came from
// and be marked stale when the prompt or the model on screen differs
// (docs/ARCHITECTURE.md, "Results carry their origin").
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "app/store/experiment_store.h"
#include "app/views/result_origin.h"
#include "tasks/transform/arc_eval.h"

namespace gpm {

struct ArcShown {
    ArcTaskResult result;
    ModelOrigin origin;
    std::string run;  // the run it is stored in; "" for a Predict (F5), which is not stored
    std::map<int, std::string> prompt_hashes;  // per test index: PromptHash of what was sent
    std::uint64_t sequence = 0;                // larger = newer, across predictions and runs
    const ArcTestResult* Test(int test_index) const;
};

// The run whose marks and counts the navigator shows: one run, never a mix.
struct ArcShownRun {
    RunRecord run;  // id "" = none
    std::map<std::string, ArcShown> tasks;  // by task id
    int Answered() const;  // test inputs with a stored result
};

// Everything the store holds for one ARC run, by task.
ArcShownRun LoadShownRun(ExperimentStore& store, const RunRecord& run, std::uint64_t sequence);
// A result that finished in a job adds to a shown entry: test inputs merged by index.
void MergeInto(ArcShown& shown, ArcTaskResult result);

// Why `shown` does not answer the prompt and model on screen now ("" when it does):
// "answers an earlier prompt" or "from builtin:ngram, not builtin:identity".
std::string StaleReason(const ArcShown& shown, int test_index, const std::string& current_prompt,
                        const ModelOrigin& current_model);

}  // namespace gpm
