#include "app/views/arc/arc_results.h"

#include <algorithm>

#include "app/sweep/arc_sweep.h"
#include "app/views/arc/human_answer.h"

namespace gpm {

const ArcTestResult* ArcShown::Test(int test_index) const {
    for (const auto& t : result.tests)
        if (t.test_index == test_index) return &t;
    return nullptr;
}

int ArcShownRun::Answered() const {
    int n = 0;
    for (const auto& [id, shown] : tasks) n += static_cast<int>(shown.result.tests.size());
    return n;
}

void MergeInto(ArcShown& shown, ArcTaskResult result) {
    if (shown.result.task_id != result.task_id) shown.result = ArcTaskResult{result.task_id, result.split, {}};
    for (ArcTestResult& t : result.tests) {
        if (!t.prompt.empty()) shown.prompt_hashes[t.test_index] = PromptHash(t.prompt);
        auto& tests = shown.result.tests;
        auto it = std::find_if(tests.begin(), tests.end(), [&](const ArcTestResult& h) { return h.test_index == t.test_index; });
        if (it != tests.end()) *it = std::move(t);
        else tests.push_back(std::move(t));
    }
    std::sort(shown.result.tests.begin(), shown.result.tests.end(),
              [](const ArcTestResult& a, const ArcTestResult& b) { return a.test_index < b.test_index; });
}

ArcShownRun LoadShownRun(ExperimentStore& store, const RunRecord& run, std::uint64_t sequence) {
    ArcShownRun shown;
    shown.run = run;
    for (const ResultRecord& record : store.Results(run.id)) {
        ArcShown& entry = shown.tasks[record.task_id];
        entry.origin = {run.model, run.server};
        entry.run = run.id;
        entry.sequence = sequence;
        MergeInto(entry, ArcTaskResult{record.task_id, record.split, {ArcTestResultFromRecord(record)}});
        entry.prompt_hashes[record.test_index] = record.prompt_hash;
    }
    return shown;
}

std::string StaleReason(const ArcShown& shown, int test_index, const std::string& current_prompt,
                        const ModelOrigin& current_model) {
    // A person's answer depends on neither the prompt's text nor the model panel.
    if (shown.origin.model == kHumanModel) return "";
    const auto hash = shown.prompt_hashes.find(test_index);
    if (hash != shown.prompt_hashes.end() && hash->second != PromptHash(current_prompt))
        return "answers an earlier prompt";
    return ModelDifference(shown.origin, current_model);
}

}  // namespace gpm
