#include "tests/http/fake_server.h"

#include <chrono>
#include <stdexcept>

namespace gpm::testing {

using nlohmann::json;

namespace {

const char* OwnerOf(ServerShape shape) {
    switch (shape) {
        case ServerShape::LlamaCpp: return "llamacpp";
        case ServerShape::Vllm: return "vllm";
        case ServerShape::Ollama: return "library";
        case ServerShape::OpenAi: break;
    }
    return "openai";
}

void NotFound(httplib::Response& r) {
    r.status = 404;
    r.set_content(R"({"error":{"code":404,"message":"File Not Found","type":"not_found_error"}})", "application/json");
}

}  // namespace

FakeOpenAiServer::FakeOpenAiServer(ServerShape shape, int port) : m_shape(shape) {
    // Enough workers that a client exceeding its concurrency limit would be seen.
    m_server.new_task_queue = [] { return new httplib::ThreadPool(48); };
    m_server.set_keep_alive_max_count(100000);
    m_server.set_keep_alive_timeout(3);
    m_server.set_tcp_nodelay(true);  // else Nagle and delayed ACKs add 40 ms to every answer

    m_server.Post("/v1/completions", [this](const httplib::Request& q, httplib::Response& r) { HandleCompletion(q, r, false); });
    m_server.Post("/v1/chat/completions", [this](const httplib::Request& q, httplib::Response& r) { HandleCompletion(q, r, true); });
    m_server.Post("/completions", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        if (m_shape != ServerShape::LlamaCpp) return NotFound(r);
        // llama.cpp's own endpoint, reached by a base URL without /v1.
        r.set_content(R"({"index":0,"content":"1, 2\n","tokens":[],"id_slot":0,"stop":true,"model":"gpt-3.5-turbo",)"
                      R"("tokens_predicted":5,"tokens_evaluated":7,"truncated":false})",
                      "application/json");
    });
    m_server.Get("/v1/models", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        json data = json::array();
        std::lock_guard lock(m_mutex);
        if (m_shape == ServerShape::LlamaCpp) {
            // b4748: the model file's path as its id, the training context in meta.
            data.push_back({{"id", kLlamaCppModelPath}, {"object", "model"}, {"created", 1797495094},
                            {"owned_by", "llamacpp"},
                            {"meta", {{"vocab_type", 2}, {"n_vocab", 50257}, {"n_ctx_train", 4096}}}});
        } else {
            for (const auto& id : m_models) {
                json entry = {{"id", id}, {"object", "model"}, {"owned_by", OwnerOf(m_shape)}};
                if (m_context_length > 0) entry["max_model_len"] = m_context_length;
                data.push_back(entry);
            }
        }
        r.set_content(json{{"object", "list"}, {"data", data}}.dump(), "application/json");
    });
    m_server.Get("/props", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        std::lock_guard lock(m_mutex);
        if (m_shape != ServerShape::LlamaCpp && m_context_length <= 0) return NotFound(r);
        // b4748 nests n_ctx (per slot) in default_generation_settings; no top-level n_ctx.
        const int n_ctx = m_context_length > 0 ? m_context_length : 4096;
        r.set_content(json{{"default_generation_settings",
                            {{"id", 0}, {"id_task", -1}, {"n_ctx", n_ctx}, {"is_processing", false},
                             {"params", {{"n_predict", -1}, {"temperature", 0.8}}}}},
                           {"total_slots", 1},
                           {"model_path", kLlamaCppModelPath}}
                          .dump(),
                      "application/json");
    });
    m_server.Get("/api/version", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        if (m_shape != ServerShape::Ollama) return NotFound(r);
        r.set_content(R"({"version":"0.12.6"})", "application/json");
    });
    m_server.Get("/health", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        r.set_content(R"({"status":"ok"})", "application/json");
    });
    m_server.Post("/tokenize", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        const json body = json::parse(q.body, nullptr, false);
        // One id per byte of the text, whichever field (llama.cpp content, vLLM prompt) has it.
        std::string text = body.is_object() ? body.value("content", body.value("prompt", "")) : "";
        json tokens = json::array();
        for (unsigned char c : text) tokens.push_back(static_cast<int>(c));
        r.set_content(json{{"tokens", tokens}, {"count", tokens.size()}}.dump(), "application/json");
    });

    AddBatchApi();

    if (port > 0) {
        if (!m_server.bind_to_port("127.0.0.1", port)) throw std::runtime_error("FakeOpenAiServer: cannot bind the port");
        m_port = port;
    } else {
        m_port = m_server.bind_to_any_port("127.0.0.1");
    }
    if (m_port <= 0) throw std::runtime_error("FakeOpenAiServer: cannot bind 127.0.0.1");
    m_thread = std::thread([this] { m_server.listen_after_bind(); });
    // cpp-httplib 0.11 has no wait_until_ready().
    for (int i = 0; i < 2000 && !m_server.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

FakeOpenAiServer::~FakeOpenAiServer() {
    {
        std::lock_guard lock(m_mutex);
        m_stopping = true;
    }
    m_stop_cv.notify_all();
    m_server.stop();
    if (m_thread.joinable()) m_thread.join();
}

std::string FakeOpenAiServer::BaseUrl() const { return RootUrl() + "/v1"; }
std::string FakeOpenAiServer::RootUrl() const { return "http://127.0.0.1:" + std::to_string(m_port); }

void FakeOpenAiServer::SetBehaviour(Behaviour behaviour) {
    std::lock_guard lock(m_mutex);
    m_behaviour = std::move(behaviour);
}

void FakeOpenAiServer::SetContextLength(int tokens) {
    std::lock_guard lock(m_mutex);
    m_context_length = tokens;
}

void FakeOpenAiServer::SetModels(std::vector<std::string> models) {
    std::lock_guard lock(m_mutex);
    m_models = std::move(models);
}

std::vector<ReceivedRequest> FakeOpenAiServer::Received() const {
    std::lock_guard lock(m_mutex);
    return m_received;
}

ReceivedRequest FakeOpenAiServer::LastCompletion() const {
    std::lock_guard lock(m_mutex);
    for (auto it = m_received.rbegin(); it != m_received.rend(); ++it)
        if (it->path.find("completions") != std::string::npos) return *it;
    return {};
}

void FakeOpenAiServer::Sleep(int ms) {
    std::unique_lock lock(m_mutex);
    m_stop_cv.wait_for(lock, std::chrono::milliseconds(ms), [this] { return m_stopping; });
}

void FakeOpenAiServer::Record(const httplib::Request& request) {
    ReceivedRequest r;
    r.method = request.method;
    r.path = request.path;
    r.body = json::parse(request.body, nullptr, false);
    if (r.body.is_discarded()) r.body = nullptr;
    r.authorization = request.get_header_value("Authorization");
    r.user_agent = request.get_header_value("User-Agent");
    std::lock_guard lock(m_mutex);
    m_received.push_back(std::move(r));
}

json FakeOpenAiServer::NormalAnswer(const json& request, bool chat, ServerShape shape) {
    const int n = request.is_object() ? request.value("n", 1) : 1;
    const int logprobs = !request.is_object() ? 0
                         : chat ? (request.value("logprobs", false) ? request.value("top_logprobs", 1) : 0)
                                : request.value("logprobs", 0);
    json choices = json::array();
    // Listed last to first, so that a client must sort by index.
    for (int i = n - 1; i >= 0; --i) {
        const std::string text = "answer " + std::to_string(i);
        json choice = {{"index", i}, {"finish_reason", "stop"}};
        if (chat) choice["message"] = {{"role", "assistant"}, {"content", text}};
        else choice["text"] = text;
        if (logprobs > 0) {
            const std::string second = " " + std::to_string(i);
            if (chat || shape == ServerShape::LlamaCpp) {
                // llama.cpp answers /v1/completions in the chat form too, with ids and bytes.
                json first = {{"token", "answer"}, {"logprob", -0.25}};
                json last = {{"token", second}, {"logprob", -1.5}};
                if (shape == ServerShape::LlamaCpp) {
                    first["id"] = 41484;
                    last["id"] = 657;
                    first["top_logprobs"] = json::array({{{"id", 41484}, {"token", "answer"}, {"logprob", -0.25}},
                                                         {{"id", 1212}, {"token", "ans"}, {"logprob", -2.0}}});
                    last["top_logprobs"] = json::array({{{"id", 657}, {"token", second}, {"logprob", -1.5}},
                                                        {{"id", 352}, {"token", " 9"}, {"logprob", -1.75}}});
                }
                choice["logprobs"] = {{"content", json::array({first, last})}};
            } else {
                choice["logprobs"] = {{"tokens", {"answer", second}},
                                      {"token_logprobs", {-0.25, -1.5}},
                                      {"top_logprobs", json::array({{{"answer", -0.25}, {"ans", -2.0}},
                                                                    {{second, -1.5}, {" 9", -1.75}}})}};
            }
        }
        choices.push_back(choice);
    }
    return {{"id", "cmpl-1"},
            {"object", chat ? "chat.completion" : "text_completion"},
            {"choices", choices},
            {"usage", {{"prompt_tokens", 7}, {"completion_tokens", 2 * n}, {"total_tokens", 7 + 2 * n}}}};
}

void FakeOpenAiServer::HandleCompletion(const httplib::Request& request, httplib::Response& response, bool chat) {
    const int now = ++m_in_flight;
    for (int seen = m_max_in_flight.load(); now > seen && !m_max_in_flight.compare_exchange_weak(seen, now);) {
    }
    Record(request);
    AnswerCompletion(m_calls++, request, response, chat);
    --m_in_flight;
}

void FakeOpenAiServer::AnswerCompletion(int call, const httplib::Request& request, httplib::Response& response, bool chat) {
    Behaviour behaviour;
    {
        std::lock_guard lock(m_mutex);
        behaviour = m_behaviour;
    }
    response.status = -1;
    if (behaviour) behaviour(call, request, response);
    // A behaviour that wrote an answer without a status meant 200.
    if (response.status == -1 && !response.body.empty()) response.status = 200;
    const json body = json::parse(request.body, nullptr, false);
    if (response.status == -1 && m_shape == ServerShape::LlamaCpp && body.is_object() && body.value("n", 1) != 1) {
        // As b4748 answered n = 2 (recorded).
        response.status = 500;
        response.set_content(R"({"error":{"code":500,"message":"Only one completion choice is allowed","type":"server_error"}})",
                             "application/json");
    }
    if (response.status == -1) {
        response.status = 200;
        response.set_content(NormalAnswer(body, chat, m_shape).dump(), "application/json");
    }
}

// ---- the Files and Batches API ------------------------------------------------------

void FakeOpenAiServer::SetBatchFault(BatchFault fault, int count) {
    std::lock_guard lock(m_mutex);
    m_batch_fault = fault;
    m_batch_fault_count = count;
}

std::string FakeOpenAiServer::FileContent(const std::string& file_id) const {
    std::lock_guard lock(m_mutex);
    const auto found = m_files.find(file_id);
    return found == m_files.end() ? std::string() : found->second;
}

void FakeOpenAiServer::FinishBatch(const std::string& batch_id, double answered_share, const std::string& never_ran) {
    std::string input, endpoint;
    {
        std::lock_guard lock(m_mutex);
        const json& object = m_batches.at(batch_id).object;
        input = m_files.at(object.at("input_file_id").get<std::string>());
        endpoint = object.at("endpoint").get<std::string>();
    }
    std::vector<std::string> lines;
    for (size_t at = 0; at < input.size();) {
        size_t end = input.find('\n', at);
        if (end == std::string::npos) end = input.size();
        if (end > at) lines.push_back(input.substr(at, end - at));
        at = end + 1;
    }
    const size_t answered = static_cast<size_t>(static_cast<double>(lines.size()) * answered_share);
    std::string output, errors;
    int completed = 0, failed = 0;
    for (size_t i = 0; i < lines.size(); ++i) {
        const json line = json::parse(lines[i]);
        const std::string id = "batch_req_" + std::to_string(i);
        if (i >= answered) {
            if (never_ran.empty()) continue;
            errors += json{{"id", id}, {"custom_id", line.at("custom_id")}, {"response", nullptr},
                           {"error", {{"code", never_ran}, {"message", "This request was not executed."}}}}
                          .dump() + "\n";
            ++failed;
            continue;
        }
        httplib::Request q;
        q.method = "POST";
        q.path = line.at("url").get<std::string>();
        q.body = line.at("body").dump();
        httplib::Response r;
        AnswerCompletion(-1, q, r, endpoint == "/v1/chat/completions");
        json body = json::parse(r.body, nullptr, false);
        if (body.is_discarded()) body = r.body;
        const std::string text = json{{"id", id}, {"custom_id", line.at("custom_id")},
                                      {"response", {{"status_code", r.status}, {"request_id", "req_" + std::to_string(i)}, {"body", body}}},
                                      {"error", nullptr}}
                                     .dump() + "\n";
        if (r.status >= 200 && r.status < 300) {
            output += text;
            ++completed;
        } else {
            errors += text;
            ++failed;
        }
    }
    std::lock_guard lock(m_mutex);
    json& object = m_batches.at(batch_id).object;
    const std::string output_id = "file-out-" + std::to_string(++m_next_id);
    m_files[output_id] = output;
    object["output_file_id"] = output_id;
    if (!errors.empty()) {
        const std::string error_id = "file-err-" + std::to_string(++m_next_id);
        m_files[error_id] = errors;
        object["error_file_id"] = error_id;
    }
    object["request_counts"] = {{"total", lines.size()}, {"completed", completed}, {"failed", failed}};
}

void FakeOpenAiServer::AddBatchApi() {
    m_server.Post("/v1/files", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        if (!q.has_file("file") || !q.has_file("purpose") || q.get_file_value("purpose").content != "batch") {
            r.status = 400;
            r.set_content(R"({"error":{"message":"expected multipart fields purpose=batch and file","type":"invalid_request_error"}})",
                          "application/json");
            return;
        }
        const auto file = q.get_file_value("file");
        std::lock_guard lock(m_mutex);
        const std::string id = "file-" + std::to_string(++m_next_id);
        m_files[id] = file.content;
        r.set_content(json{{"id", id}, {"object", "file"}, {"bytes", file.content.size()}, {"created_at", 1797495094},
                           {"filename", file.filename}, {"purpose", "batch"}}
                          .dump(),
                      "application/json");
    });
    m_server.Get(R"(/v1/files/([^/]+)/content)", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        std::lock_guard lock(m_mutex);
        const auto found = m_files.find(q.matches[1].str());
        if (found == m_files.end()) return NotFound(r);
        r.set_content(found->second, "application/octet-stream");
    });
    m_server.Post("/v1/batches", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        const json body = json::parse(q.body, nullptr, false);
        std::lock_guard lock(m_mutex);
        if (!body.is_object() || !body.contains("input_file_id") || !m_files.count(body.value("input_file_id", "")) ||
            body.value("completion_window", "") != "24h" || !body.contains("endpoint")) {
            r.status = 400;
            r.set_content(R"({"error":{"message":"bad batch request","type":"invalid_request_error"}})", "application/json");
            return;
        }
        const std::string id = "batch_" + std::to_string(++m_next_id);
        FakeBatch batch;
        batch.object = {{"id", id}, {"object", "batch"}, {"endpoint", body.at("endpoint")}, {"errors", nullptr},
                        {"input_file_id", body.at("input_file_id")}, {"completion_window", "24h"},
                        {"status", "validating"}, {"output_file_id", nullptr}, {"error_file_id", nullptr},
                        {"created_at", 1797495094},
                        {"request_counts", {{"total", 0}, {"completed", 0}, {"failed", 0}}}};
        m_batches[id] = batch;
        r.set_content(batch.object.dump(), "application/json");
    });
    m_server.Get(R"(/v1/batches/([^/]+))", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        ++m_batch_polls;
        const std::string id = q.matches[1].str();
        std::string finish;  // what the batch does on this poll
        {
            std::lock_guard lock(m_mutex);
            const auto found = m_batches.find(id);
            if (found == m_batches.end()) return NotFound(r);
            FakeBatch& batch = found->second;
            if (m_batch_fault == BatchFault::RateLimitedPolls && batch.refused_polls < m_batch_fault_count) {
                ++batch.refused_polls;
                r.status = 429;
                r.set_header("Retry-After", "0");
                r.set_content(R"({"error":{"message":"Rate limit reached","type":"rate_limit_error"}})", "application/json");
                return;
            }
            std::string& status = batch.object["status"].get_ref<std::string&>();
            if (status == "validating") {
                if (m_batch_fault == BatchFault::Failed) {
                    status = "failed";
                    batch.object["errors"] = {{"object", "list"},
                                              {"data", {{{"code", "invalid_json_line"}, {"message", "line 1 is not valid"}, {"line", 1}}}}};
                } else {
                    status = "in_progress";
                }
            } else if (status == "in_progress") {
                status = m_batch_fault == BatchFault::Expired     ? "expired"
                         : m_batch_fault == BatchFault::Cancelled ? "cancelled"
                                                                  : "completed";
                finish = status;
            } else if (status == "cancelling") {
                status = "cancelled";
                finish = "cancelling";
            }
        }
        if (finish == "completed") FinishBatch(id, 1.0, "");
        else if (finish == "expired") FinishBatch(id, 0.5, "batch_expired");
        else if (finish == "cancelled") FinishBatch(id, 0.5, "batch_cancelled");
        else if (finish == "cancelling") FinishBatch(id, 0.0, "");
        std::lock_guard lock(m_mutex);
        r.set_content(m_batches.at(id).object.dump(), "application/json");
    });
    m_server.Post(R"(/v1/batches/([^/]+)/cancel)", [this](const httplib::Request& q, httplib::Response& r) {
        Record(q);
        std::lock_guard lock(m_mutex);
        const auto found = m_batches.find(q.matches[1].str());
        if (found == m_batches.end()) return NotFound(r);
        json& object = found->second.object;
        const std::string status = object.at("status").get<std::string>();
        if (status == "validating" || status == "in_progress") object["status"] = "cancelling";
        r.set_content(object.dump(), "application/json");
    });
}

std::string JoinErrors(const std::vector<gpm::Completion>& completions) {
    std::string all;
    for (const auto& c : completions) all += c.error + "\n";
    return all;
}

}  // namespace gpm::testing
