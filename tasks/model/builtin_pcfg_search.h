#pragma once
// builtin:pcfg-search answers a sequence task by program search over the ten PCFG
// operations (tasks/transform/pcfg_search.h): the smallest program consistent with
// every example, found within a time budget per request, applied to the query. It
// is the in-process stand-in for the paper's "DreamCoder w/ PCFG Ops" baseline.
//
// It reads the structured prompt: the examples' grids and the query are flattened
// row-major into sequences (one-row grids, as BuildPcfgRequest makes them), and the
// answer is written with encode_answer, so it goes through the same decoder as a
// server's text. When no program is found within the budget (or none can exist,
// e.g. example inputs of different lengths) the completion has empty text and
// finish_reason "no_program"; it does not fall back to the identity, so a sweep
// counts what the search solved, as the paper counts DreamCoder's solved tasks.
// Every sample of a request gets the same answer. Complete() keeps no state between
// requests, so one instance may serve several threads once its limits are set. To
// show the program found, call SearchPcfgProgram on the task directly.
#include <cstdint>
#include <string>
#include <vector>

#include "tasks/model/model.h"
#include "tasks/transform/pcfg_search.h"

namespace gpm {

class PcfgSearchModel : public Model {
public:
    static constexpr const char* kName = "builtin:pcfg-search";
    static constexpr double kDefaultBudgetMs = 200.0;
    // Sweeps (`gpm eval pcfg`, the PCFG sweep view) stop after this many search
    // steps instead of the time budget, so that the same sweep gives the same table
    // under any load. A release build takes 100..350 ms for that many on k = 32,
    // w >= 7, and finds about as many programs on the paper's grid as with the time
    // budget (measured on 20 tasks a cell).
    static constexpr std::int64_t kSweepSteps = 50000;
    // These limits: no time budget, kSweepSteps steps.
    void UseSweepLimits() {
        m_limits.time_budget_ms = 0;
        m_limits.max_expansions = kSweepSteps;
    }

    PcfgSearchModel() { m_limits.time_budget_ms = kDefaultBudgetMs; }
    explicit PcfgSearchModel(const PcfgSearchLimits& limits) : m_limits(limits) {}

    std::string Name() const override { return kName; }
    bool IsBaseline() const override { return true; }
    std::vector<Completion> Complete(const CompletionRequest& request) override;

    const PcfgSearchLimits& Limits() const { return m_limits; }
    void SetLimits(const PcfgSearchLimits& limits) { m_limits = limits; }

private:
    PcfgSearchLimits m_limits;
};

}  // namespace gpm
