#pragma once
// A fake `vllm run-batch` for the tests: reads a batch requests file and writes the
// results file, answering each line's body as the loopback server (fake_server.h)
// answers the same body over HTTP, in OpenAI's output shape or vLLM's.
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace gpm::testing {

// What a server answers a completion body: an HTTP status and a JSON body.
struct FakeAnswer {
    int status = 200;
    nlohmann::json body;
};
using AnswerFunction = std::function<FakeAnswer(const nlohmann::json& request_body, bool chat)>;

enum class BatchOutputShape {
    OpenAi,             // {"id", "custom_id", "response": {"status_code", "request_id", "body"}, "error": null}
    VllmWithStatus,     // {"id", "custom_id", "response": {"status_code", "request_id", "body"}, "error": null}
    VllmWithoutStatus,  // {"id", "custom_id", "response": {the body}}
};

// One results line for one request line.
std::string AnswerBatchLine(const std::string& request_line, const AnswerFunction& answer, BatchOutputShape shape);
// Every line of `in` answered into `out`; returns the number of lines.
int RunFakeBatch(const std::string& in, const std::string& out, const AnswerFunction& answer,
                 BatchOutputShape shape = BatchOutputShape::OpenAi);

}  // namespace gpm::testing
