#pragma once
// Blocking HTTP exchanges over libcurl for many threads at once:
//   - at most `concurrency` transfers in flight: each runs in one of that many slots, a
//     curl multi handle with one easy handle, so every slot keeps its connection alive;
//   - one token bucket for requests per minute, shared by every thread;
//   - Cancel() ends every transfer and every wait within milliseconds: a transfer runs
//     on its caller's thread inside curl_multi_poll, which curl_multi_wakeup interrupts
//     from any thread, and every wait is on one condition variable.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace gpm::llm {

using Clock = std::chrono::steady_clock;

struct HttpRequest {
    bool post = true;  // POST `body` (as `content_type`), else GET
    std::string url;
    std::string body;
    std::string content_type = "application/json";  // e.g. multipart/form-data; boundary=... for a file upload
    std::vector<std::string> headers;                // more "Name: value" lines
    std::string bearer_token;  // empty: no Authorization header
    double timeout_s = 120;
};

enum class TransferStatus {
    Answered,        // an HTTP answer arrived complete (any status)
    ConnectFailed,   // refused, unreachable, name not resolved
    TimedOut,        // the request's timeout, or the deadline while waiting for a slot
    ConnectionLost,  // reset, or closed before an answer
    Truncated,       // closed before Content-Length bytes arrived
    TooLarge,        // body over the size limit: cut off
    Cancelled,
    Failed,          // anything else libcurl reports (TLS, bad URL, ...)
};

struct HttpResponse {
    TransferStatus status = TransferStatus::Failed;
    long http_status = 0;
    std::string body;
    double retry_after_s = -1;       // Retry-After, in seconds from now; -1 when absent
    long long content_length = -1;   // as announced
    double elapsed_ms = 0;           // of the transfer, not of the waits before it
    std::string detail;              // what libcurl says about a failed transfer
    int os_errno = 0;
};

struct HttpPoolOptions {
    int concurrency = 8;
    double requests_per_minute = 0;  // 0 = no limit
    std::size_t max_body_bytes = std::size_t{16} << 20;
    std::string user_agent = "gpm";
};

class HttpPool {
public:
    explicit HttpPool(HttpPoolOptions options);
    ~HttpPool();
    HttpPool(const HttpPool&) = delete;
    HttpPool& operator=(const HttpPool&) = delete;

    // Cancel() ends the work in flight and makes new work fail at once, until Resume();
    // work started before a Cancel() stays cancelled after the Resume().
    std::uint64_t Generation() const { return m_generation.load(); }
    bool Cancelled(std::uint64_t generation) const { return m_stopped.load() || m_generation.load() != generation; }
    void Cancel();
    void Resume() { m_stopped.store(false); }

    // Waits for a free slot and a rate token (both bounded by `deadline`), then transfers.
    HttpResponse Exchange(const HttpRequest& request, std::uint64_t generation, Clock::time_point deadline);
    // Sleeps until `until`; false when cancelled first.
    bool SleepUntil(Clock::time_point until, std::uint64_t generation);
    // Holds every exchange that has not started until `until` (the server said Retry-After).
    void PauseUntil(Clock::time_point until);

    const HttpPoolOptions& Options() const { return m_options; }

private:
    struct Slot;
    Slot* Acquire(std::uint64_t generation, Clock::time_point deadline, TransferStatus* why);
    void Release(Slot* slot);
    void Transfer(Slot& slot, const HttpRequest& request, std::uint64_t generation, HttpResponse& response);
    void TransferOnce(Slot& slot, const HttpRequest& request, std::uint64_t generation, HttpResponse& response);

    HttpPoolOptions m_options;
    std::atomic<std::uint64_t> m_generation{0};
    std::atomic<bool> m_stopped{false};
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::vector<std::unique_ptr<Slot>> m_slots;
    // The token bucket and the pause, guarded by m_mutex.
    double m_rate_per_s = 0;
    double m_capacity = 0;
    double m_tokens = 0;
    Clock::time_point m_refilled;
    Clock::time_point m_paused_until;
};

// localhost, 127.0.0.0/8 and ::1: these bypass any proxy.
bool IsLoopbackUrl(const std::string& url);

}  // namespace gpm::llm
