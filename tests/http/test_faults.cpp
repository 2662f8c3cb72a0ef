// Faults a real server produces, and the errors a user reads about them: retries that
// succeed, retries that give up, bodies that are not JSON, resets, keys that must
// never be shown.
#include <doctest/doctest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>

#include "app/models/llm/openai_protocol.h"
#include "tests/http/fake_server.h"
#include "tests/http/raw_http_server.h"
#include "tests/http/test_support.h"

using namespace gpm;
using namespace gpm::testing;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kErrorJson = R"({"error": {"message": "overloaded", "type": "server_error"}})";

void Answer(httplib::Response& r, int status, const std::string& body) {
    r.status = status;
    r.set_content(body, "application/json");
}

Completion CompleteOne(OpenAiModel& model, const CompletionRequest& request = SimpleRequest()) {
    auto out = model.Complete(request);
    REQUIRE(out.size() == static_cast<std::size_t>(std::max(1, request.samples)));
    return out[0];
}

// A port nothing listens on: bound, then closed.
int ClosedPort() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    socklen_t len = sizeof addr;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
    ::close(fd);
    return ntohs(addr.sin_port);
}

const std::string kCompletionJson =
    R"({"choices": [{"index": 0, "text": "ok", "finish_reason": "stop"}], "usage": {"prompt_tokens": 1, "completion_tokens": 1}})";

}  // namespace

TEST_CASE("faults: 500 twice, then an answer: retried and succeeds") {
    FakeOpenAiServer server;
    server.SetBehaviour([](int call, const httplib::Request&, httplib::Response& r) {
        if (call < 2) Answer(r, 500, kErrorJson);
    });
    OpenAiModel model(FastConfig(server.BaseUrl()));
    const Completion c = CompleteOne(model);
    CHECK(c.error.empty());
    CHECK(c.text == "answer 0");
    CHECK(server.CompletionCalls() == 3);
}

TEST_CASE("faults: 503 every time: gives up after max_retries with the server's words") {
    FakeOpenAiServer server;
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) { Answer(r, 503, kErrorJson); });
    OpenAiModel model(FastConfig(server.BaseUrl()));
    const Completion c = CompleteOne(model);
    CHECK(server.CompletionCalls() == 4);
    CHECK(c.finish_reason == "error");
    CHECK(c.error.find("failed (HTTP 503) (4 attempts): overloaded") != std::string::npos);
}

// Waits the protocol demands are checked as lower bounds on when the server saw the
// requests (a busy machine only makes them longer); how long anything takes is a
// benchmark's business (tests/bench/bench_http.cpp).
TEST_CASE("faults: 429 with Retry-After is honoured, then succeeds") {
    FakeOpenAiServer server;
    std::vector<Clock::time_point> arrivals;  // the server handles one request at a time here
    server.SetBehaviour([&](int call, const httplib::Request&, httplib::Response& r) {
        arrivals.push_back(Clock::now());
        if (call == 0) {
            Answer(r, 429, R"({"error": {"message": "slow down"}})");
            r.set_header("Retry-After", "1");
        }
    });
    OpenAiModel model(FastConfig(server.BaseUrl()));
    const Completion c = CompleteOne(model);
    CHECK(c.error.empty());
    CHECK(server.CompletionCalls() == 2);
    REQUIRE(arrivals.size() == 2);
    CHECK(std::chrono::duration<double>(arrivals[1] - arrivals[0]).count() >= 0.99);  // the second after Retry-After: 1
}

TEST_CASE("faults: 429 every time: a rate-limit error after the retries") {
    FakeOpenAiServer server;
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 429, R"({"error": {"message": "Rate limit reached for requests"}})");
        r.set_header("Retry-After", "0");
    });
    OpenAiModel model(FastConfig(server.BaseUrl()));
    const Completion c = CompleteOne(model);
    CHECK(server.CompletionCalls() == 4);
    CHECK(c.error.find("rate limited by the server (HTTP 429) (4 attempts): lower the concurrency") == 0);
    CHECK(c.error.find("Rate limit reached") != std::string::npos);
}

TEST_CASE("faults: a Retry-After past the total timeout ends at once") {
    FakeOpenAiServer server;
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 429, R"({"error": {"message": "quota"}})");
        r.set_header("Retry-After", "120");
    });
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.total_timeout_s = 2;
    OpenAiModel model(config);
    const Completion c = CompleteOne(model);
    CHECK(server.CompletionCalls() == 1);  // no second attempt: it did not wait
    CHECK(c.error.find("rate limited") == 0);
    CHECK(c.error.find("asked to wait 120 s, past the total timeout") != std::string::npos);
}

TEST_CASE("faults: other 4xx are not retried") {
    FakeOpenAiServer server;
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 400, R"({"error": {"message": "temperature must be at most 2"}})");
    });
    OpenAiModel model(FastConfig(server.BaseUrl()));
    const Completion c = CompleteOne(model);
    CHECK(server.CompletionCalls() == 1);
    CHECK(c.error == "the server rejected the request (HTTP 400): temperature must be at most 2");
}

TEST_CASE("faults: 401 says which variable to set or check") {
    FakeOpenAiServer server;
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 401, R"({"error": {"message": "Incorrect API key provided"}})");
    });
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.api_key_env = "GPM_HTTP_TEST_KEY_401";
    ::unsetenv("GPM_HTTP_TEST_KEY_401");
    OpenAiModel model(config);
    CHECK(CompleteOne(model).error.find("no API key: set $GPM_HTTP_TEST_KEY_401") == 0);
    ::setenv("GPM_HTTP_TEST_KEY_401", "sk-wrong-key-401", 1);
    const Completion c = CompleteOne(model);
    ::unsetenv("GPM_HTTP_TEST_KEY_401");
    CHECK(c.error.find("the server refused the key: check $GPM_HTTP_TEST_KEY_401") == 0);
    CHECK(server.CompletionCalls() == 2);  // not retried
}

TEST_CASE("faults: 404 for an unknown model lists the server's models") {
    FakeOpenAiServer server;
    server.SetModels({"llama-3-8b", "qwen2.5-7b"});
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 404, R"({"object": "error", "message": "The model `gpt-5` does not exist.", "code": 404})");
    });
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.model = "gpt-5";
    OpenAiModel model(config);
    const Completion c = CompleteOne(model);
    CHECK(c.error == "model \"gpt-5\" not found on the server at " + server.BaseUrl() + "; it has: llama-3-8b, qwen2.5-7b");
}

TEST_CASE("faults: 404 for a known model points at the URL") {
    FakeOpenAiServer server;
    OpenAiConfig config = FastConfig(server.RootUrl() + "/api");  // no such path: httplib answers 404
    OpenAiModel model(config);
    const Completion c = CompleteOne(model);
    CHECK(c.error.find("HTTP 404 from " + server.RootUrl() + "/api/completions") == 0);
}

TEST_CASE("faults: context length exceeded, with the token counts") {
    FakeOpenAiServer server;
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 400, R"({"error": {"message": "This model's maximum context length is 4097 tokens. However, your messages resulted in 5000 tokens.", "code": "context_length_exceeded"}})");
    });
    OpenAiModel model(FastConfig(server.BaseUrl()));
    const Completion c = CompleteOne(model);
    CHECK(c.error.find("the prompt does not fit the model's context: it needs 5000 tokens, the context holds 4097") == 0);
}

TEST_CASE("faults: llama.cpp's context error as HTTP 500 is not retried") {
    FakeOpenAiServer server;
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 500, R"({"error": {"code": 500, "message": "the request exceeds the available context size", "type": "exceed_context_size_error", "n_prompt_tokens": 1407, "n_ctx": 256}})");
    });
    OpenAiModel model(FastConfig(server.BaseUrl(), ServerKind::LlamaCpp));
    const Completion c = CompleteOne(model);
    CHECK(server.CompletionCalls() == 1);
    CHECK(c.error.find("it needs 1407 tokens, the context holds 256") != std::string::npos);
}

TEST_CASE("faults: bodies that are not JSON") {
    FakeOpenAiServer server;
    std::string body;
    server.SetBehaviour([&body](int, const httplib::Request&, httplib::Response& r) { Answer(r, 200, body); });
    OpenAiModel model(FastConfig(server.BaseUrl()));

    body = "<html><body>502 Bad Gateway</body></html>";
    Completion c = CompleteOne(model);
    CHECK(c.error.find("the server's answer is not valid JSON: syntax error at byte 0") == 0);
    CHECK(c.error.find("<html>") != std::string::npos);

    body = "{\"choices\": [{\"text\": \"caf\xE9\"}]}";  // Latin-1, not UTF-8
    c = CompleteOne(model);
    CHECK(c.error.find("the server's answer is not valid JSON: invalid UTF-8 at byte 26") == 0);
    CHECK(llm::IsValidUtf8(c.error));  // the error text itself can be stored and drawn

    body = R"({"choices": [{"text": "unfinished)";
    c = CompleteOne(model);
    CHECK(c.error.find("the server's answer is not valid JSON: it ends after") == 0);

    body = "";
    c = CompleteOne(model);
    CHECK(c.error.find("the server's answer is not valid JSON: the answer is empty") == 0);

    body = R"({"id": "x", "object": "text_completion"})";
    c = CompleteOne(model);
    CHECK(c.error.find("the server's answer has no choices") == 0);
    CHECK(server.CompletionCalls() == 5);  // a 200 with a bad body is not retried
}

TEST_CASE("faults: a body shorter than its Content-Length") {
    RawHttpServer server([](const RawHttpServer::Request&) {
        RawHttpServer::Reply reply;
        reply.bytes = "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{\"choices\": [{\"text";
        reply.ending = RawHttpServer::Ending::Close;
        return reply;
    });
    OpenAiConfig config = FastConfig(server.Url("/v1"));
    config.max_retries = 1;
    OpenAiModel model(config);
    const Completion c = CompleteOne(model);
    CHECK(server.Requests() == 2);
    CHECK(c.error.find("the server's answer is not valid JSON: it was cut off after 19 of 100 bytes") == 0);
}

TEST_CASE("faults: connection reset, then an answer: retried and succeeds") {
    RawHttpServer server([](const RawHttpServer::Request&) {
        static std::atomic<int> calls{0};
        RawHttpServer::Reply reply;
        if (calls++ == 0) {
            reply.ending = RawHttpServer::Ending::Reset;  // RST without a byte of answer
        } else {
            reply.bytes = RawHttpServer::JsonReply(200, kCompletionJson);
        }
        return reply;
    });
    OpenAiModel model(FastConfig(server.Url("/v1")));
    const Completion c = CompleteOne(model);
    CHECK(c.error.empty());
    CHECK(c.text == "ok");
    CHECK(server.Requests() == 2);
}

TEST_CASE("faults: connection closed every time") {
    RawHttpServer server([](const RawHttpServer::Request&) {
        RawHttpServer::Reply reply;
        reply.ending = RawHttpServer::Ending::Close;
        return reply;
    });
    OpenAiConfig config = FastConfig(server.Url("/v1"));
    config.max_retries = 2;
    OpenAiModel model(config);
    const Completion c = CompleteOne(model);
    CHECK(server.Requests() == 3);
    CHECK(c.error.find("the connection to " + server.Url("/v1/completions") + " closed before an answer arrived") == 0);
    CHECK(c.error.find("(3 attempts)") != std::string::npos);
}

TEST_CASE("faults: a body over the size limit is cut off") {
    FakeOpenAiServer server;
    SUBCASE("announced by Content-Length, over the default 16 MB") {
        server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
            Answer(r, 200, "{\"choices\": [{\"text\": \"" + std::string(17u << 20, 'x') + "\"}]}");
        });
        OpenAiModel model(FastConfig(server.BaseUrl()));
        const Completion c = CompleteOne(model);
        CHECK(c.error == "the server's answer is larger than the 16 MB limit and was cut off");
    }
    SUBCASE("chunked, without a length") {
        server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
            r.status = 200;
            r.set_chunked_content_provider("application/json", [](std::size_t offset, httplib::DataSink& sink) {
                const std::string chunk(64 * 1024, 'x');
                if (offset > (4u << 20)) {
                    sink.done();
                    return true;
                }
                return sink.write(chunk.data(), chunk.size());
            });
        });
        OpenAiConfig config = FastConfig(server.BaseUrl());
        config.max_body_bytes = 1u << 20;
        OpenAiModel model(config);
        const Completion c = CompleteOne(model);
        CHECK(c.error == "the server's answer is larger than the 1 MB limit and was cut off");
        CHECK(server.CompletionCalls() == 1);
    }
}

TEST_CASE("faults: connection refused names the URL") {
    const int port = ClosedPort();
    OpenAiConfig config = FastConfig("http://127.0.0.1:" + std::to_string(port) + "/v1");
    config.max_retries = 2;
    OpenAiModel model(config);
    const Completion c = CompleteOne(model);
    CHECK(c.error == "cannot connect to http://127.0.0.1:" + std::to_string(port) +
                         "/v1/completions: connection refused; is the server running? (3 attempts)");
}

TEST_CASE("faults: latency within the timeout is waited for, beyond it is an error") {
    FakeOpenAiServer server;
    int delay_ms = 150;
    server.SetBehaviour([&](int, const httplib::Request&, httplib::Response&) { server.Sleep(delay_ms); });
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.request_timeout_s = 0.1;
    config.max_retries = 1;
    OpenAiModel model(config);
    const Completion late = CompleteOne(model);
    CHECK(late.error == "no answer from " + server.BaseUrl() + "/completions within 0.1 s (2 attempts)");

    config.request_timeout_s = 5;
    OpenAiModel patient(config);
    const Completion c = CompleteOne(patient);
    CHECK(c.error.empty());
    CHECK(c.latency_ms >= delay_ms);  // the answer came after the server's sleep
}

TEST_CASE("faults: the total timeout bounds all attempts") {
    FakeOpenAiServer server;
    server.SetBehaviour([&](int, const httplib::Request&, httplib::Response& r) {
        server.Sleep(100);
        Answer(r, 503, kErrorJson);
    });
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.max_retries = 100;
    config.total_timeout_s = 0.5;
    OpenAiModel model(config);
    const Completion c = CompleteOne(model);
    // 100 ms an attempt in 0.5 s: a handful of attempts, not the 101 allowed.
    CHECK(server.CompletionCalls() <= 6);
    CAPTURE(c.error);
    // The last failure the server gave, not the attempt the deadline cut short.
    if (server.CompletionCalls() > 1) CHECK(c.error.find("failed (HTTP 503)") != std::string::npos);
    CHECK(c.error.find("gave up at the total timeout of 0.5 s") != std::string::npos);
}

TEST_CASE("faults: the API key never appears in an error, even when the server echoes it") {
    const std::string secret = "sk-gpm-SECRET-5b9d2e7f0a";
    ::setenv("GPM_HTTP_TEST_SECRET", secret.c_str(), 1);
    FakeOpenAiServer server;
    server.SetModels({});
    // Each call answers with another fault, every one quoting the Authorization header.
    server.SetBehaviour([](int call, const httplib::Request& q, httplib::Response& r) {
        const std::string auth = q.get_header_value("Authorization");
        const std::string quoted = json{{"error", {{"message", "Incorrect API key provided: " + auth}}}}.dump();
        switch (call % 8) {
            case 0: Answer(r, 401, quoted); break;
            case 1: Answer(r, 403, quoted); break;
            case 2: Answer(r, 400, quoted); break;
            case 3: Answer(r, 500, quoted); break;
            case 4: Answer(r, 404, quoted); break;
            case 5: Answer(r, 200, "not json " + auth); break;
            case 6: Answer(r, 200, json{{"echo", auth}}.dump()); break;
            default: Answer(r, 429, quoted); break;
        }
    });
    OpenAiConfig config = FastConfig(server.BaseUrl());
    config.api_key_env = "GPM_HTTP_TEST_SECRET";
    config.max_retries = 0;
    OpenAiModel model(config);
    std::string all;
    for (int i = 0; i < 8; ++i) {
        const Completion c = CompleteOne(model);
        CHECK_FALSE(c.error.empty());
        all += c.error + "\n";
    }
    CHECK(server.LastCompletion().authorization == "Bearer " + secret);  // it was sent
    all += model.Tokenize("x").error + "\n";                            // not a tokenizing server
    ::unsetenv("GPM_HTTP_TEST_SECRET");
    CAPTURE(all);
    CHECK(all.find(secret) == std::string::npos);
    CHECK(all.find("sk-gpm-SECRET") == std::string::npos);
    CHECK(all.find("[redacted]") != std::string::npos);
}
