#pragma once
// The model a sweep or a view's job calls (docs/ARCHITECTURE.md, "Models"): the model
// the factory makes, wrapped in the decorators it needs, and the small facts about a
// model spec that runs and caches are keyed by.
#include <memory>
#include <string>
#include <vector>

#include "app/models/caching_model.h"
#include "app/models/model_factory.h"
#include "app/models/request_log.h"
#include "app/store/experiment_store.h"

namespace gpm {

// "builtin" for in-process models, else the base URL without a trailing slash.
std::string ServerLabel(const ModelSpec& model);
bool IsBuiltinModel(const ModelSpec& model);
// 1 for built-ins, ModelSpec::concurrency (8 by default) for servers.
int DefaultConcurrency(const ModelSpec& model);

// The model a sweep calls: CreateModel's model, behind a lock for built-ins (which
// need not be thread-safe), the GPM_TEST_MODEL_DELAY_MS test hook when set, and the
// completion cache.
class SweepModelChain {
public:
    // nullptr with *error when the model cannot be made.
    // With `log`, every request (cached ones too) also goes to the window's request log.
    static std::unique_ptr<SweepModelChain> Create(const ModelSpec& spec, ExperimentStore& store, CachePolicy policy,
                                                   std::string* error, std::shared_ptr<RequestLog> log = nullptr);
    Model& Get() { return m_logged ? *m_logged : *m_cache; }
    // The model itself, under the lock, cache and log: to set its limits before a
    // sweep starts (e.g. builtin:pcfg-search's step budget).
    Model& Base() { return *m_layers.front(); }
    CachingModel& Cache() { return *m_cache; }

private:
    std::vector<std::unique_ptr<Model>> m_layers;  // innermost first
    std::unique_ptr<CachingModel> m_cache;
    std::unique_ptr<Model> m_logged;  // outermost, when logging
};

}  // namespace gpm
