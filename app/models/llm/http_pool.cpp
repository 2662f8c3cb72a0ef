// Slots, rate limit and cancellable transfers over libcurl. Sections:
//   1. slots and libcurl set-up
//   2. waiting: slots, the token bucket, pauses, cancellation
//   3. one transfer: options, callbacks, the multi loop, classification
#include "app/models/llm/http_pool.h"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <ctime>
#include <mutex>

namespace gpm::llm {

// ---- 1. slots and libcurl set-up ---------------------------------------------------

struct HttpPool::Slot {
    CURLM* multi = nullptr;
    CURL* easy = nullptr;
    bool busy = false;
    ~Slot() {
        if (easy) curl_easy_cleanup(easy);
        if (multi) curl_multi_cleanup(multi);
    }
};

namespace {

void InitCurlOnce() {
    // curl_global_init is not thread-safe before 7.84; once for the process, never undone.
    static std::once_flag once;
    std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

std::string LowerCopy(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

}  // namespace

bool IsLoopbackUrl(const std::string& url) {
    InitCurlOnce();
    CURLU* parsed = curl_url();
    if (!parsed) return false;
    bool loopback = false;
    char* host = nullptr;
    if (curl_url_set(parsed, CURLUPART_URL, url.c_str(), 0) == CURLUE_OK &&
        curl_url_get(parsed, CURLUPART_HOST, &host, 0) == CURLUE_OK && host) {
        const std::string h = LowerCopy(host);
        loopback = h == "localhost" || (h.size() > 10 && h.ends_with(".localhost")) || h.starts_with("127.") ||
                   h == "[::1]" || h == "::1";
    }
    curl_free(host);
    curl_url_cleanup(parsed);
    return loopback;
}

HttpPool::HttpPool(HttpPoolOptions options) : m_options(std::move(options)) {
    InitCurlOnce();
    m_options.concurrency = std::max(1, m_options.concurrency);
    for (int i = 0; i < m_options.concurrency; ++i) m_slots.push_back(std::make_unique<Slot>());
    if (m_options.requests_per_minute > 0) {
        m_rate_per_s = m_options.requests_per_minute / 60.0;
        // A burst of one second's worth: over any window of T seconds at most
        // rate * (T + 1) requests start.
        m_capacity = std::max(1.0, m_rate_per_s);
        m_tokens = m_capacity;
    }
    m_refilled = Clock::now();
}

HttpPool::~HttpPool() { Cancel(); }

// ---- 2. waiting --------------------------------------------------------------------

void HttpPool::Cancel() {
    {
        std::lock_guard lock(m_mutex);
        m_stopped.store(true);
        m_generation.fetch_add(1);
        for (auto& slot : m_slots)
            if (slot->busy && slot->multi) curl_multi_wakeup(slot->multi);
    }
    m_changed.notify_all();
}

bool HttpPool::SleepUntil(Clock::time_point until, std::uint64_t generation) {
    std::unique_lock lock(m_mutex);
    m_changed.wait_until(lock, until, [&] { return Cancelled(generation); });
    return !Cancelled(generation);
}

void HttpPool::PauseUntil(Clock::time_point until) {
    std::lock_guard lock(m_mutex);
    m_paused_until = std::max(m_paused_until, until);
}

HttpPool::Slot* HttpPool::Acquire(std::uint64_t generation, Clock::time_point deadline, TransferStatus* why) {
    std::unique_lock lock(m_mutex);
    Slot* slot = nullptr;
    const auto give_up = [&](TransferStatus status) -> Slot* {
        if (slot) {
            slot->busy = false;
            m_changed.notify_all();
        }
        *why = status;
        return nullptr;
    };
    for (;;) {
        if (Cancelled(generation)) return give_up(TransferStatus::Cancelled);
        const auto now = Clock::now();
        if (!slot) {
            for (auto& s : m_slots)
                if (!s->busy) {
                    slot = s.get();
                    slot->busy = true;
                    break;
                }
            if (!slot) {
                if (now >= deadline) return give_up(TransferStatus::TimedOut);
                m_changed.wait_until(lock, deadline);
                continue;
            }
        }
        if (now < m_paused_until) {
            if (m_paused_until >= deadline) return give_up(TransferStatus::TimedOut);
            m_changed.wait_until(lock, m_paused_until);
            continue;
        }
        if (m_rate_per_s <= 0) break;
        const double elapsed = std::chrono::duration<double>(now - m_refilled).count();
        m_tokens = std::min(m_capacity, m_tokens + elapsed * m_rate_per_s);
        m_refilled = now;
        if (m_tokens >= 1.0) {
            m_tokens -= 1.0;
            break;
        }
        const auto next = now + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>((1.0 - m_tokens) / m_rate_per_s));
        if (next > deadline) return give_up(TransferStatus::TimedOut);
        m_changed.wait_until(lock, next);
    }
    if (!slot->multi) {
        slot->multi = curl_multi_init();
        slot->easy = curl_easy_init();
    }
    return slot;
}

void HttpPool::Release(Slot* slot) {
    {
        std::lock_guard lock(m_mutex);
        slot->busy = false;
    }
    m_changed.notify_all();
}

HttpResponse HttpPool::Exchange(const HttpRequest& request, std::uint64_t generation, Clock::time_point deadline) {
    HttpResponse response;
    TransferStatus why = TransferStatus::Failed;
    Slot* slot = Acquire(generation, deadline, &why);
    if (!slot) {
        response.status = why;
        if (why == TransferStatus::TimedOut) response.detail = "waited for a free connection or a rate-limit slot";
        return response;
    }
    if (!slot->multi || !slot->easy) {
        response.detail = "libcurl could not create a handle";
    } else {
        Transfer(*slot, request, generation, response);
    }
    Release(slot);
    return response;
}

// ---- 3. one transfer ---------------------------------------------------------------

namespace {

struct Sink {
    std::string* body = nullptr;
    std::size_t limit = 0;
    bool too_large = false;
    long long content_length = -1;
    double retry_after_s = -1;
};

std::size_t OnBody(char* data, std::size_t size, std::size_t count, void* user) {
    auto* sink = static_cast<Sink*>(user);
    const std::size_t n = size * count;
    if (sink->body->size() + n > sink->limit) {
        sink->too_large = true;
        return 0;  // makes libcurl stop with CURLE_WRITE_ERROR
    }
    sink->body->append(data, n);
    return n;
}

std::string Trim(std::string_view text) {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string_view::npos) return "";
    const auto last = text.find_last_not_of(" \t\r\n");
    return std::string(text.substr(first, last - first + 1));
}

double ParseRetryAfter(const std::string& value) {
    if (value.empty()) return -1;
    if (std::isdigit(static_cast<unsigned char>(value[0]))) {
        char* end = nullptr;
        const double seconds = std::strtod(value.c_str(), &end);
        if (end && *end == '\0' && seconds >= 0) return seconds;
    }
    const time_t when = curl_getdate(value.c_str(), nullptr);  // the HTTP-date form
    if (when < 0) return -1;
    return std::max(0.0, std::difftime(when, std::time(nullptr)));
}

std::size_t OnHeader(char* data, std::size_t size, std::size_t count, void* user) {
    auto* sink = static_cast<Sink*>(user);
    const std::size_t n = size * count;
    const std::string_view line(data, n);
    if (line.starts_with("HTTP/")) {  // a new answer (after a 100 Continue): forget the last one's headers
        sink->content_length = -1;
        sink->retry_after_s = -1;
        return n;
    }
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) return n;
    const std::string name = LowerCopy(std::string(line.substr(0, colon)));
    const std::string value = Trim(line.substr(colon + 1));
    if (name == "retry-after") sink->retry_after_s = ParseRetryAfter(value);
    else if (name == "content-length") sink->content_length = std::atoll(value.c_str());
    return n;
}

TransferStatus Classify(CURLcode code, const Sink& sink) {
    switch (code) {
        case CURLE_OK: return TransferStatus::Answered;
        case CURLE_COULDNT_CONNECT:
        case CURLE_COULDNT_RESOLVE_HOST:
        case CURLE_COULDNT_RESOLVE_PROXY: return TransferStatus::ConnectFailed;
        case CURLE_OPERATION_TIMEDOUT: return TransferStatus::TimedOut;
        case CURLE_PARTIAL_FILE: return TransferStatus::Truncated;
        case CURLE_FILESIZE_EXCEEDED: return TransferStatus::TooLarge;
        case CURLE_WRITE_ERROR: return sink.too_large ? TransferStatus::TooLarge : TransferStatus::Failed;
        case CURLE_GOT_NOTHING:
        case CURLE_RECV_ERROR:
        case CURLE_SEND_ERROR: return TransferStatus::ConnectionLost;
        default: return TransferStatus::Failed;
    }
}

}  // namespace

void HttpPool::TransferOnce(Slot& slot, const HttpRequest& request, std::uint64_t generation,
                            HttpResponse& response) {
    CURL* easy = slot.easy;

    Sink sink;
    sink.body = &response.body;
    sink.limit = m_options.max_body_bytes;
    char error_buffer[CURL_ERROR_SIZE] = {0};

    struct HeaderList {
        curl_slist* list = nullptr;
        ~HeaderList() { curl_slist_free_all(list); }
    } header_list;
    curl_slist*& headers = header_list.list;
    // No Accept-Encoding: answers are small, compressing them costs the server CPU, and
    // the size limit then counts the bytes on the wire.
    headers = curl_slist_append(headers, "Accept: application/json");
    headers = curl_slist_append(headers, "Expect:");  // no 100-continue round trip for large prompts
    if (request.post) headers = curl_slist_append(headers, ("Content-Type: " + request.content_type).c_str());
    for (const std::string& header : request.headers) headers = curl_slist_append(headers, header.c_str());
    if (!request.bearer_token.empty())
        headers = curl_slist_append(headers, ("Authorization: Bearer " + request.bearer_token).c_str());

    const long timeout_ms = std::max(1L, static_cast<long>(request.timeout_s * 1000.0));
    curl_easy_setopt(easy, CURLOPT_URL, request.url.c_str());
    curl_easy_setopt(easy, CURLOPT_PROTOCOLS_STR, "http,https");
    curl_easy_setopt(easy, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(easy, CURLOPT_USERAGENT, m_options.user_agent.c_str());
    curl_easy_setopt(easy, CURLOPT_HTTPHEADER, headers);
    curl_easy_setopt(easy, CURLOPT_TCP_KEEPALIVE, 1L);
    curl_easy_setopt(easy, CURLOPT_TIMEOUT_MS, timeout_ms);
    curl_easy_setopt(easy, CURLOPT_CONNECTTIMEOUT_MS, std::min(timeout_ms, 30000L));
    curl_easy_setopt(easy, CURLOPT_MAXFILESIZE_LARGE, static_cast<curl_off_t>(m_options.max_body_bytes));
    curl_easy_setopt(easy, CURLOPT_ERRORBUFFER, error_buffer);
    curl_easy_setopt(easy, CURLOPT_WRITEFUNCTION, OnBody);
    curl_easy_setopt(easy, CURLOPT_WRITEDATA, &sink);
    curl_easy_setopt(easy, CURLOPT_HEADERFUNCTION, OnHeader);
    curl_easy_setopt(easy, CURLOPT_HEADERDATA, &sink);
    // A proxy from the environment must not see requests to a local server.
    if (IsLoopbackUrl(request.url)) curl_easy_setopt(easy, CURLOPT_NOPROXY, "*");
    if (request.post) {
        curl_easy_setopt(easy, CURLOPT_POST, 1L);
        curl_easy_setopt(easy, CURLOPT_POSTFIELDS, request.body.data());
        curl_easy_setopt(easy, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(request.body.size()));
    } else {
        curl_easy_setopt(easy, CURLOPT_HTTPGET, 1L);
    }

    const auto started = Clock::now();
    CURLcode result = CURLE_OK;
    bool done = false, cancelled = false;
    std::string multi_error;
    if (curl_multi_add_handle(slot.multi, easy) != CURLM_OK) {
        multi_error = "libcurl could not start the transfer";
    } else {
        while (!done) {
            int running = 0;
            CURLMcode mc = curl_multi_perform(slot.multi, &running);
            int queued = 0;
            while (CURLMsg* msg = curl_multi_info_read(slot.multi, &queued))
                if (msg->msg == CURLMSG_DONE && msg->easy_handle == easy) {
                    result = msg->data.result;
                    done = true;
                }
            if (done) break;
            if (mc != CURLM_OK || running == 0) {
                multi_error = curl_multi_strerror(mc);
                break;
            }
            // Checked after each wake: Cancel() bumps the generation before it wakes us,
            // and a wakeup sent before we poll makes the poll return at once.
            if (Cancelled(generation)) {
                cancelled = true;
                break;
            }
            mc = curl_multi_poll(slot.multi, nullptr, 0, 1000, nullptr);
            if (mc != CURLM_OK) {
                multi_error = curl_multi_strerror(mc);
                break;
            }
            if (Cancelled(generation)) {
                cancelled = true;
                break;
            }
        }
        curl_multi_remove_handle(slot.multi, easy);  // mid-transfer: the connection is closed
    }
    response.elapsed_ms = std::chrono::duration<double, std::milli>(Clock::now() - started).count();
    response.content_length = sink.content_length;
    response.retry_after_s = sink.retry_after_s;

    if (cancelled) {
        response.status = TransferStatus::Cancelled;
        return;
    }
    if (!done) {
        response.status = TransferStatus::Failed;
        response.detail = multi_error;
        return;
    }
    response.status = Classify(result, sink);
    curl_easy_getinfo(easy, CURLINFO_RESPONSE_CODE, &response.http_status);
    long os_errno = 0;
    curl_easy_getinfo(easy, CURLINFO_OS_ERRNO, &os_errno);
    response.os_errno = static_cast<int>(os_errno);
    if (result != CURLE_OK) response.detail = error_buffer[0] ? error_buffer : curl_easy_strerror(result);
    if (response.status == TransferStatus::TooLarge) response.body.clear();
}

void HttpPool::Transfer(Slot& slot, const HttpRequest& request, std::uint64_t generation, HttpResponse& response) {
    TransferOnce(slot, request, generation, response);
    // The handle must not keep pointers into this call's stack (error buffer, sink,
    // headers); a reset keeps the slot's connection.
    curl_easy_reset(slot.easy);
}

}  // namespace gpm::llm
