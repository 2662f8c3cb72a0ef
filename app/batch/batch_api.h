#pragma once
// The OpenAI Files and Batches API, as OpenAI and a LiteLLM proxy serve it:
//   POST {base}/files (multipart: purpose=batch, file)      -> {"id": "file-..."}
//   POST {base}/batches {input_file_id, endpoint, completion_window: "24h"}
//   GET  {base}/batches/{id}  status: validating, in_progress, finalizing, completed,
//        failed, expired, cancelling, cancelled; output_file_id, error_file_id,
//        request_counts {total, completed, failed}, errors {data: [{code, message}]}
//   POST {base}/batches/{id}/cancel
//   GET  {base}/files/{id}/content
// Every call is bounded (one attempt's timeout, a few retries for connection
// failures, 429 and 5xx, each wait at most `max_wait_s` and Retry-After honoured
// within it) and Cancel() ends the call in flight and every wait at once (Ctrl+C).
// The key comes from the environment variable `api_key_env`, read at each call, and
// is never part of a message.
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace gpm {

namespace llm {
class HttpPool;
}

class BatchApiError : public std::runtime_error {
public:
    BatchApiError(const std::string& message, bool cancelled = false) : std::runtime_error(message), cancelled(cancelled) {}
    bool cancelled;
};

struct BatchApiConfig {
    std::string base_url;  // ends in /v1
    std::string api_key_env = "OPENAI_API_KEY";
    double request_timeout_s = 120;  // one attempt; uploads and downloads of large files take a while
    int retries = 3;
    double backoff_initial_s = 1;
    double max_wait_s = 60;  // the longest wait between attempts
    std::size_t max_download_bytes = std::size_t{1} << 30;
};

struct BatchState {
    std::string id;
    std::string status;
    std::string input_file_id;
    std::string output_file_id;  // "" until there is one
    std::string error_file_id;
    int total = 0, completed = 0, failed = 0;
    std::string errors;  // the batch's own errors (a failed validation), "code: message; ..."
    bool Terminal() const;  // completed, failed, expired or cancelled
};

class BatchApi {
public:
    explicit BatchApi(BatchApiConfig config);
    ~BatchApi();

    // Each throws BatchApiError saying what went wrong (and cancelled after Cancel()).
    // `model` goes as the x-litellm-model header, which a LiteLLM proxy routes the file
    // by (others ignore it); "" for none.
    std::string UploadFile(const std::string& filename, const std::string& content, const std::string& model = "");
    BatchState CreateBatch(const std::string& input_file_id, const std::string& endpoint);
    BatchState GetBatch(const std::string& batch_id);
    BatchState CancelBatch(const std::string& batch_id);
    std::string FileContent(const std::string& file_id);

    // Sleeps `seconds`; false when cancelled first.
    bool Sleep(double seconds);
    void Cancel();

    const std::string& BaseUrl() const { return m_base; }

private:
    std::string Call(bool post, const std::string& path, const std::string& body, const std::string& content_type,
                     const std::string& what, const std::vector<std::string>& headers = {});
    BatchApiConfig m_config;
    std::string m_base;
    std::unique_ptr<llm::HttpPool> m_pool;
};

// The batch object of an answer; throws BatchApiError when it is not one.
BatchState ParseBatchState(const std::string& body);

}  // namespace gpm
