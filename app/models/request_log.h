#pragma once
// The request log of the window: every request a model answered, with status,
// latency, tokens and whether it came from the cache. LoggedModel wraps any Model and
// records into a RequestLog; both are thread-safe (sweeps call from worker threads).
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tasks/model/model.h"

namespace gpm {

struct RequestRecord {
    int id = 0;
    std::string model;
    std::string label;   // what it was for, e.g. "corners test 1"
    std::string prompt;
    std::vector<Completion> completions;
    double latency_ms = 0;
    bool ok = true;
    bool cached = false;
};

class RequestLog {
public:
    explicit RequestLog(size_t capacity = 2000) : m_capacity(capacity) {}
    void Add(RequestRecord record);
    std::vector<RequestRecord> Snapshot() const;  // newest last
    size_t Size() const;
    void Clear();

private:
    mutable std::mutex m_mutex;
    std::deque<RequestRecord> m_records;
    size_t m_capacity;
    int m_next_id = 1;
};

class LoggedModel : public Model {
public:
    LoggedModel(std::unique_ptr<Model> inner, std::shared_ptr<RequestLog> log)
        : m_owned(std::move(inner)), m_inner(*m_owned), m_log(std::move(log)) {}
    // Not owning: `inner` must outlive this.
    LoggedModel(Model& inner, std::shared_ptr<RequestLog> log) : m_inner(inner), m_log(std::move(log)) {}
    std::string Name() const override { return m_inner.Name(); }
    bool IsBaseline() const override { return m_inner.IsBaseline(); }
    // Failed calls are logged too (ok = false, the reason as the error), then rethrown.
    std::vector<Completion> Complete(const CompletionRequest& request) override;
    void Cancel() override { m_inner.Cancel(); }
    Model& Inner() { return m_inner; }

private:
    std::unique_ptr<Model> m_owned;
    Model& m_inner;
    std::shared_ptr<RequestLog> m_log;
};

}  // namespace gpm
