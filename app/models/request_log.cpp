#include "app/models/request_log.h"

#include <chrono>
#include <exception>

namespace gpm {

void RequestLog::Add(RequestRecord record) {
    std::lock_guard<std::mutex> lock(m_mutex);
    record.id = m_next_id++;
    m_records.push_back(std::move(record));
    while (m_records.size() > m_capacity) m_records.pop_front();
}

std::vector<RequestRecord> RequestLog::Snapshot() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    return {m_records.begin(), m_records.end()};
}

size_t RequestLog::Size() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_records.size();
}

void RequestLog::Clear() {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_records.clear();
}

std::vector<Completion> LoggedModel::Complete(const CompletionRequest& request) {
    const auto start = std::chrono::steady_clock::now();
    RequestRecord record;
    record.model = m_inner.Name();
    record.prompt = request.prompt;
    auto finish = [&] {
        record.latency_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        m_log->Add(record);
    };
    std::vector<Completion> completions;
    try {
        completions = m_inner.Complete(request);
    } catch (const std::exception& e) {
        Completion failed;
        failed.error = e.what();
        record.ok = false;
        record.completions.push_back(failed);
        finish();
        throw;
    }
    for (const auto& c : completions) {
        record.ok = record.ok && c.error.empty();
        record.cached = record.cached || c.cached;
    }
    record.completions = completions;
    finish();
    return completions;
}

}  // namespace gpm
