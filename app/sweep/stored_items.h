#pragma once
// The worker loop every stored sweep shares (ARC, PCFG): items are run on N
// workers, each result is committed to the store the moment it finishes, and
// cancelling stops new items while the ones in flight finish.
#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "app/store/experiment_store.h"

namespace gpm {

struct SweepProgress {
    int done = 0;  // finished items, stored earlier and now
    int total = 0;
    int solved = 0;   // finished items answered correctly
    int resumed = 0;  // of done, found in the store when the sweep started
    int cached = 0;   // of done now, answered from the completion cache
    int errors = 0;   // finished items whose model call failed
};

struct SweepControl {
    int concurrency = 1;
    // Checked before each item starts; items in flight finish and are stored. To end
    // the requests in flight too, call Model::Cancel() after setting it: items that
    // fail once the flag is set are not stored (a resume runs them again).
    const std::atomic<bool>* cancel = nullptr;
    // Called after each item is stored (or found stored by another process that
    // resumed the same run), on the worker that ran it, one call at a time.
    std::function<void(const SweepProgress&)> on_progress;
    std::function<void(const ResultRecord&)> on_result;
};

// Runs run_item(todo[0..]) on control.concurrency workers. Each record gets run_id
// and is inserted into `store` (nullptr: kept nowhere, e.g. a scene's run) before
// on_result sees it; `progress` counts the new items on top of what it holds. The
// first exception (a StoreError, say) stops every worker and is rethrown.
void RunStoredItems(const std::string& run_id, const std::vector<size_t>& todo,
                    const std::function<ResultRecord(size_t)>& run_item, ExperimentStore* store,
                    const SweepControl& control, SweepProgress& progress);

}  // namespace gpm
