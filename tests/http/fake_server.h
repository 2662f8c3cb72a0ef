#pragma once
// A loopback server speaking the OpenAI-compatible protocol (cpp-httplib), recording
// what it receives and counting requests in flight. A test replaces the completion
// behaviour to inject faults: latency, 429 with Retry-After, 5xx, bad bodies.
#include <httplib.h>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tasks/model/model.h"

namespace gpm::testing {

struct ReceivedRequest {
    std::string method;
    std::string path;
    nlohmann::json body;  // null when the body was not JSON
    std::string authorization;
    std::string user_agent;
};

// Which server the fake answers as, beyond the shared OpenAI protocol. The shapes are
// written from each server's documentation and, for llama.cpp, from answers recorded
// from a real llama-server (build b4748):
//   OpenAi    GET /props and /api/version are 404; /v1/models owned_by "openai".
//   LlamaCpp  GET /props {"default_generation_settings": {"n_ctx": N, ...}, "total_slots"}
//             (no top-level n_ctx); /v1/models lists the model file's path as its id,
//             owned_by "llamacpp", meta.n_ctx_train; n > 1 is refused with HTTP 500
//             "Only one completion choice is allowed" (type server_error); logprobs come
//             as content[] with top_logprobs; the server root's own POST /completions
//             answers {"content": ..., "tokens_predicted": ...}.
//   Vllm      /props is 404; /v1/models owned_by "vllm" with max_model_len; logprobs as
//             tokens / token_logprobs / top_logprobs.
//   Ollama    GET /api/version {"version": "0.12.6"}; /v1/models owned_by "library".
enum class ServerShape { OpenAi, LlamaCpp, Vllm, Ollama };

// The OpenAI Files and Batches API of the fake, as documented:
//   POST /v1/files (multipart: purpose, file)  GET /v1/files/{id}/content
//   POST /v1/batches {input_file_id, endpoint, completion_window}
//   GET /v1/batches/{id}                       POST /v1/batches/{id}/cancel
// A batch goes validating -> in_progress -> completed, one step per GET; when it
// completes, every line is answered as the completion endpoint would answer it (the
// behaviour, else the normal answer): 2xx into the output file, the rest (and lines
// that never ran) into the error file. Faults:
enum class BatchFault {
    None,
    Expired,    // in_progress -> expired: the first half answered, the rest batch_expired in the error file
    Failed,     // validating -> failed, with errors.data and no files
    Cancelled,  // in_progress -> cancelled on its own: the first half answered, the rest batch_cancelled
    RateLimitedPolls,  // the first polls of each batch are answered 429 with Retry-After: 0
};

class FakeOpenAiServer {
public:
    // call: 0-based count of completion requests so far. Fill `response`; leave it
    // untouched for the normal answer (a body without a status is sent as HTTP 200).
    using Behaviour = std::function<void(int call, const httplib::Request& request, httplib::Response& response)>;

    // port 0: any free port; else that one (a server "restarted" where the last one was).
    explicit FakeOpenAiServer(ServerShape shape = ServerShape::OpenAi, int port = 0);
    ~FakeOpenAiServer();
    FakeOpenAiServer(const FakeOpenAiServer&) = delete;
    FakeOpenAiServer& operator=(const FakeOpenAiServer&) = delete;

    std::string BaseUrl() const;  // http://127.0.0.1:PORT/v1
    std::string RootUrl() const;  // http://127.0.0.1:PORT
    int Port() const { return m_port; }

    void SetBehaviour(Behaviour behaviour);
    void SetModels(std::vector<std::string> models);
    // > 0: /props (llama.cpp) and every /v1/models entry (vLLM max_model_len) report it;
    // 0 (the default): /props is 404 and the entries say nothing.
    void SetContextLength(int tokens);

    // The batch API's behaviour; `count` is how many polls RateLimitedPolls refuses.
    void SetBatchFault(BatchFault fault, int count = 2);
    int BatchPolls() const { return m_batch_polls.load(); }
    std::string FileContent(const std::string& file_id) const;

    std::vector<ReceivedRequest> Received() const;
    ReceivedRequest LastCompletion() const;  // the last request to a completion endpoint
    int CompletionCalls() const { return m_calls.load(); }
    int MaxInFlight() const { return m_max_in_flight.load(); }

    // Sleeps in a handler; returns early when the server stops.
    void Sleep(int ms);

    // The normal answer to a completion request: n choices "answer 0", "answer 1", ...
    // with usage, finish_reason "stop", and logprobs when asked (in `shape`'s form).
    static nlohmann::json NormalAnswer(const nlohmann::json& request, bool chat,
                                       ServerShape shape = ServerShape::OpenAi);
    // The model id /v1/models lists for the llama.cpp shape.
    static constexpr const char* kLlamaCppModelPath = "/models/tiny-gpt2-vocab-Q8_0.gguf";

private:
    void Record(const httplib::Request& request);
    void HandleCompletion(const httplib::Request& request, httplib::Response& response, bool chat);
    // The completion answer without the bookkeeping of a request (the batch uses it).
    void AnswerCompletion(int call, const httplib::Request& request, httplib::Response& response, bool chat);
    void AddBatchApi();
    // Answers lines [0, answered) of the batch's input into its output and error files,
    // the rest into the error file with `never_ran` as their code ("" = leave them out).
    void FinishBatch(const std::string& batch_id, double answered_share, const std::string& never_ran);

    struct FakeBatch {
        nlohmann::json object;  // as GET answers it
        int steps = 0;
        int refused_polls = 0;
    };
    std::map<std::string, std::string> m_files;  // id -> content
    std::map<std::string, FakeBatch> m_batches;
    BatchFault m_batch_fault = BatchFault::None;
    int m_batch_fault_count = 2;
    std::atomic<int> m_batch_polls{0};
    int m_next_id = 0;

    ServerShape m_shape;
    httplib::Server m_server;
    std::thread m_thread;
    int m_port = 0;
    mutable std::mutex m_mutex;
    std::condition_variable m_stop_cv;
    bool m_stopping = false;
    Behaviour m_behaviour;
    std::vector<std::string> m_models{"test-model", "other-model"};
    int m_context_length = 0;
    std::vector<ReceivedRequest> m_received;
    std::atomic<int> m_calls{0};
    std::atomic<int> m_in_flight{0};
    std::atomic<int> m_max_in_flight{0};
};

// Every error of `completions`, joined, for scanning.
std::string JoinErrors(const std::vector<Completion>& completions);

}  // namespace gpm::testing
