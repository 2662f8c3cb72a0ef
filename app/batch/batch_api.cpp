#include "app/batch/batch_api.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "app/models/llm/http_pool.h"
#include "app/models/llm/openai_protocol.h"
#include "app/version.h"
#include "tasks/core/json_read.h"

namespace gpm {

using nlohmann::json;

bool BatchState::Terminal() const {
    return status == "completed" || status == "failed" || status == "expired" || status == "cancelled";
}

BatchApi::BatchApi(BatchApiConfig config) : m_config(std::move(config)) {
    m_base = m_config.base_url;
    while (!m_base.empty() && m_base.back() == '/') m_base.pop_back();
    llm::HttpPoolOptions options;
    options.concurrency = 1;
    options.max_body_bytes = m_config.max_download_bytes;
    options.user_agent = std::string("gpm/") + ProgramVersion();
    m_pool = std::make_unique<llm::HttpPool>(std::move(options));
}

BatchApi::~BatchApi() = default;

void BatchApi::Cancel() { m_pool->Cancel(); }

bool BatchApi::Sleep(double seconds) {
    const auto until = llm::Clock::now() +
                       std::chrono::duration_cast<llm::Clock::duration>(std::chrono::duration<double>(std::max(0.0, seconds)));
    return m_pool->SleepUntil(until, m_pool->Generation());
}

std::string BatchApi::Call(bool post, const std::string& path, const std::string& body, const std::string& content_type,
                           const std::string& what, const std::vector<std::string>& headers) {
    const char* key_value = m_config.api_key_env.empty() ? nullptr : std::getenv(m_config.api_key_env.c_str());
    const std::string key = key_value ? key_value : "";
    const std::string url = m_base + path;
    const std::uint64_t generation = m_pool->Generation();
    for (int attempt = 0;; ++attempt) {
        llm::HttpRequest request;
        request.post = post;
        request.url = url;
        request.body = body;
        request.content_type = content_type;
        request.headers = headers;
        request.bearer_token = key;
        request.timeout_s = m_config.request_timeout_s;
        const auto deadline = llm::Clock::now() + std::chrono::duration_cast<llm::Clock::duration>(
                                                      std::chrono::duration<double>(m_config.request_timeout_s + 5));
        const llm::HttpResponse r = m_pool->Exchange(request, generation, deadline);
        if (r.status == llm::TransferStatus::Cancelled || m_pool->Cancelled(generation))
            throw BatchApiError(what + ": cancelled", true);
        const bool answered = r.status == llm::TransferStatus::Answered;
        if (answered && r.http_status >= 200 && r.http_status < 300) return r.body;
        const bool transient = !answered ? r.status != llm::TransferStatus::TooLarge && r.status != llm::TransferStatus::Failed
                                         : r.http_status == 429 || r.http_status >= 500;
        std::string problem;
        if (!answered) problem = "no answer from " + url + (r.detail.empty() ? "" : ": " + llm::Printable(r.detail, 200));
        else if (r.http_status == 401) problem = "the server refused the key (HTTP 401): check $" + m_config.api_key_env;
        else problem = "HTTP " + std::to_string(r.http_status) + " from " + url + ": " + llm::ServerMessage(r.body);
        problem = llm::Redact(problem, key);
        if (!transient || attempt >= m_config.retries)
            throw BatchApiError(what + ": " + problem + (attempt > 0 ? " (" + std::to_string(attempt + 1) + " attempts)" : ""));
        double wait = std::min(m_config.max_wait_s, m_config.backoff_initial_s * std::ldexp(1.0, attempt));
        if (answered && r.retry_after_s >= 0) wait = std::min(m_config.max_wait_s, std::max(wait, r.retry_after_s));
        if (!Sleep(wait)) throw BatchApiError(what + ": cancelled", true);
    }
}

namespace {

json ReadAnswer(const std::string& body, const std::string& what) {
    try {
        return ReadJson(body, what);
    } catch (const InputError& e) {
        throw BatchApiError(e.what());
    }
}

std::string Text(const json& j, const char* field) {
    const auto it = j.find(field);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

BatchState ParseBatchState(const std::string& body) {
    const json j = ReadAnswer(body, "the batch");
    if (!j.is_object() || Text(j, "id").empty() || Text(j, "status").empty())
        throw BatchApiError("the answer is not a batch (no id or status): " + JsonExcerpt(j));
    BatchState s;
    s.id = Text(j, "id");
    s.status = Text(j, "status");
    s.input_file_id = Text(j, "input_file_id");
    s.output_file_id = Text(j, "output_file_id");
    s.error_file_id = Text(j, "error_file_id");
    if (const auto counts = j.find("request_counts"); counts != j.end() && counts->is_object()) {
        s.total = counts->value("total", 0);
        s.completed = counts->value("completed", 0);
        s.failed = counts->value("failed", 0);
    }
    if (const auto errors = j.find("errors"); errors != j.end() && errors->is_object())
        if (const auto data = errors->find("data"); data != errors->end() && data->is_array())
            for (const json& e : *data) {
                if (!e.is_object()) continue;
                s.errors += (s.errors.empty() ? "" : "; ") + Text(e, "code") + ": " + Text(e, "message");
            }
    return s;
}

std::string BatchApi::UploadFile(const std::string& filename, const std::string& content, const std::string& model) {
    const std::string boundary = "gpm-batch-boundary-7f3a9c1e";
    std::string body;
    body.reserve(content.size() + 512);
    body += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"purpose\"\r\n\r\nbatch\r\n";
    body += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"file\"; filename=\"" + filename +
            "\"\r\nContent-Type: application/jsonl\r\n\r\n";
    body += content;
    body += "\r\n--" + boundary + "--\r\n";
    std::vector<std::string> headers;
    if (!model.empty()) headers.push_back("x-litellm-model: " + model);
    const std::string answer =
        Call(true, "/files", body, "multipart/form-data; boundary=" + boundary, "uploading " + filename, headers);
    const json j = ReadAnswer(answer, "the uploaded file");
    if (!j.is_object() || Text(j, "id").empty()) throw BatchApiError("uploading " + filename + ": the answer has no file id");
    return Text(j, "id");
}

BatchState BatchApi::CreateBatch(const std::string& input_file_id, const std::string& endpoint) {
    const json body = {{"input_file_id", input_file_id}, {"endpoint", endpoint}, {"completion_window", "24h"}};
    return ParseBatchState(Call(true, "/batches", body.dump(), "application/json", "creating the batch"));
}

BatchState BatchApi::GetBatch(const std::string& batch_id) {
    return ParseBatchState(Call(false, "/batches/" + batch_id, "", "application/json", "asking for batch " + batch_id));
}

BatchState BatchApi::CancelBatch(const std::string& batch_id) {
    return ParseBatchState(Call(true, "/batches/" + batch_id + "/cancel", "", "application/json", "cancelling batch " + batch_id));
}

std::string BatchApi::FileContent(const std::string& file_id) {
    return Call(false, "/files/" + file_id + "/content", "", "application/json", "downloading file " + file_id);
}

}  // namespace gpm
