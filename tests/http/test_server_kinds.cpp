// The four kinds of server as they really answer (tests/http/fake_server.h has the
// shapes and where they come from), and what the client does with each: the kind it
// finds when asked, the requests it shapes, the request errors it does not retry, the
// truncation it notices, the logprobs it keeps, the context it reads.
#include <doctest/doctest.h>

#include <set>

#include "app/models/llm/openai_model.h"
#include "app/models/panel_server_config.h"
#include "app/models/model_factory.h"
#include "app/models/truncation_check.h"
#include "app/sources/tokenizer_source.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/transform/arc_constraint.h"
#include "tests/http/fake_server.h"
#include "tests/http/raw_http_server.h"
#include "tests/http/test_support.h"
#include "tests/skip.h"

using namespace gpm;
using namespace gpm::testing;
using nlohmann::json;

namespace {

OpenAiConfig AutoConfig(const std::string& base_url) {
    OpenAiConfig config = FastConfig(base_url);
    config.probe_server = true;
    return config;
}

void Answer(httplib::Response& r, int status, const std::string& body) {
    r.status = status;
    r.set_content(body, "application/json");
}

int CompletionRequestsTo(const FakeOpenAiServer& server, const std::string& path) {
    int n = 0;
    for (const auto& r : server.Received()) n += r.path == path;
    return n;
}

}  // namespace

// ---- the kind: asked once, never guessed from the port -------------------------------

TEST_CASE("server kinds: auto asks the server what it is, on whatever port it listens") {
    const struct {
        ServerShape shape;
        ServerKind kind;
        const char* found;
    } cases[] = {
        {ServerShape::LlamaCpp, ServerKind::LlamaCpp, "GET /props answered, 4096 tokens per slot, 1 slot"},
        {ServerShape::Vllm, ServerKind::Vllm, "owned_by \"vllm\""},
        {ServerShape::Ollama, ServerKind::Ollama, "Ollama 0.12.6"},
        {ServerShape::OpenAi, ServerKind::OpenAi, "plain OpenAI protocol"},
    };
    for (const auto& c : cases) {
        CAPTURE(ServerKindName(c.kind));
        FakeOpenAiServer server(c.shape);
        REQUIRE(server.Port() != 8080);
        OpenAiModel model(AutoConfig(server.BaseUrl()));
        const ServerProbe probe = model.Probe();
        CHECK(probe.ok());
        CHECK(probe.kind == c.kind);
        CHECK(probe.found.find(c.found) != std::string::npos);
        CHECK(model.Kind() == c.kind);
    }
}

TEST_CASE("server kinds: a probe of a port nothing listens on says so") {
    FakeOpenAiServer* gone = new FakeOpenAiServer();
    const std::string url = gone->BaseUrl();
    delete gone;
    OpenAiModel model(AutoConfig(url));
    const ServerProbe probe = model.Probe();
    CHECK_FALSE(probe.ok());
    CHECK(probe.error.find("cannot connect to") == 0);
}

TEST_CASE("server kinds: the model factory takes the kind and refuses an unknown one") {
    ModelSpec spec;
    spec.name = "openai:test-model";
    spec.base_url = "http://127.0.0.1:9/v1";
    std::string error;
    for (const char* kind : {"openai", "vllm", "llamacpp", "ollama", "auto"}) {
        spec.server = kind;
        CHECK(CreateModel(spec, &error) != nullptr);
    }
    spec.server = "llama";
    CHECK(CreateModel(spec, &error) == nullptr);
    CHECK(error == "openai:test-model: server must be openai, vllm, llamacpp, ollama or auto, got \"llama\"");
}

// What was seen, 5: on a port other than 8080, --samples 2 sent "n": 2, which llama.cpp refuses.
TEST_CASE("server kinds: llama.cpp found on any port gets one request per sample, without n") {
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    OpenAiModel model(AutoConfig(server.BaseUrl()));
    CompletionRequest request = SimpleRequest();
    request.samples = 2;
    request.seed = 7;
    const auto out = model.Complete(request);
    REQUIRE(out.size() == 2);
    CHECK(JoinErrors(out) == "\n\n");
    CHECK(CompletionRequestsTo(server, "/v1/completions") == 2);
    std::set<std::uint64_t> seeds;
    for (const auto& r : server.Received()) {
        if (r.path != "/v1/completions") continue;
        CHECK_FALSE(r.body.contains("n"));
        CHECK(r.body.contains("cache_prompt"));
        seeds.insert(r.body["seed"].get<std::uint64_t>());
    }
    CHECK(seeds == std::set<std::uint64_t>{7, 8});
}

TEST_CASE("server kinds: the window's preset is the kind its sweeps' requests are shaped for") {
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    REQUIRE(server.Port() != 8080);
    ModelSettings panel;
    panel.name = "openai:test-model";
    panel.base_url = server.BaseUrl();
    panel.preset = "llamacpp";
    panel.timeout_s = 5;
    panel.retries = 0;
    const ModelSpec spec = PanelModelSpec(panel);
    CHECK(spec.server == "llamacpp");
    CHECK(spec.request_timeout_s == 5);
    CHECK(spec.retries == 0);
    std::string error;
    auto model = CreateModel(spec, &error);
    REQUIRE(model);
    CompletionRequest request = SimpleRequest();
    request.samples = 2;
    const auto out = model->Complete(request);
    CHECK(JoinErrors(out) == "\n\n");
    CHECK(CompletionRequestsTo(server, "/v1/completions") == 2);
    CHECK(CompletionRequestsTo(server, "/props") == 0);  // named, not asked
    for (const auto& r : server.Received())
        if (r.path == "/v1/completions") CHECK_FALSE(r.body.contains("n"));

    // "custom" asks the server what it is, once.
    panel.preset = "custom";
    CHECK(PanelModelSpec(panel).server == "auto");
    model = CreateModel(PanelModelSpec(panel), &error);
    REQUIRE(model);
    CHECK(JoinErrors(model->Complete(request)) == "\n\n");
    CHECK(CompletionRequestsTo(server, "/props") == 1);
    CHECK(CompletionRequestsTo(server, "/v1/completions") == 4);
}

TEST_CASE("server kinds: llama.cpp takes logit_bias as [[id, bias]] pairs, the others as an object") {
    for (const ServerShape shape : {ServerShape::LlamaCpp, ServerShape::Vllm}) {
        FakeOpenAiServer server(shape);
        OpenAiConfig config = AutoConfig(server.BaseUrl());
        config.logit_bias = {{"198", -100.0}, {"15", 5.0}};
        OpenAiModel model(config);
        REQUIRE(model.Complete(SimpleRequest()).at(0).error.empty());
        const json sent = server.LastCompletion().body["logit_bias"];
        if (shape == ServerShape::LlamaCpp) CHECK(sent == json::parse("[[15, 5.0], [198, -100.0]]"));
        else CHECK(sent == json{{"198", -100.0}, {"15", 5.0}});
    }
}

// ---- request errors: said at once, with the server's words and what to change ------

// What was seen, 4: llama.cpp says these with HTTP 500 "server_error"; each was sent 5 times.
TEST_CASE("errors: llama.cpp's request errors in 500 bodies are not retried, and say what to change") {
    const struct {
        const char* message;
        const char* hint;
    } cases[] = {
        {"Only one completion choice is allowed", "--server llamacpp"},
        {"context shift is disabled", "--context server"},
        {"Unsupported param: echo", "check --server"},
        {"[json.exception.parse_error.101] parse error at line 1, column 1: syntax error while parsing value - "
         "invalid literal; last read: 'x'",
         "could not read the request"},
    };
    for (const auto& c : cases) {
        CAPTURE(c.message);
        FakeOpenAiServer server(ServerShape::LlamaCpp);
        const std::string body =
            json{{"error", {{"code", 500}, {"message", c.message}, {"type", "server_error"}}}}.dump();
        server.SetBehaviour([&](int, const httplib::Request&, httplib::Response& r) { Answer(r, 500, body); });
        OpenAiModel model(FastConfig(server.BaseUrl(), ServerKind::LlamaCpp));
        const Completion got = model.Complete(SimpleRequest()).at(0);
        CHECK(server.CompletionCalls() == 1);
        CHECK(got.error_kind == ErrorKind::Request);
        CHECK(got.error.find(std::string("the server refused the request (HTTP 500): ") + c.message) == 0);
        CHECK(got.error.find(c.hint) != std::string::npos);
    }
}

TEST_CASE("errors: a 500 that is not a request error is still retried, and is a server error") {
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 500, R"({"error":{"code":500,"message":"slot unavailable","type":"server_error"}})");
    });
    OpenAiModel model(FastConfig(server.BaseUrl(), ServerKind::LlamaCpp));
    const Completion got = model.Complete(SimpleRequest()).at(0);
    CHECK(server.CompletionCalls() == 4);  // 1 + max_retries
    CHECK(got.error_kind == ErrorKind::Server);
}

TEST_CASE("errors: llama.cpp's 400 'exceeds the available context size' is one attempt that points to --context server") {
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 400,
               R"({"error":{"code":400,"message":"the request exceeds the available context size, try increasing it",)"
               R"("type":"exceed_context_size_error","n_prompt_tokens":1462,"n_ctx":1024}})");
    });
    OpenAiModel model(FastConfig(server.BaseUrl(), ServerKind::LlamaCpp));
    const Completion got = model.Complete(SimpleRequest()).at(0);
    CHECK(server.CompletionCalls() == 1);
    CHECK(got.error_kind == ErrorKind::Request);
    CHECK(got.error.find("it needs 1462 tokens, the context holds 1024") != std::string::npos);
    CHECK(got.error.find("--context server") != std::string::npos);
}

TEST_CASE("errors: a refused connection is a connection error; 429 to the end is rate-limited") {
    FakeOpenAiServer* gone = new FakeOpenAiServer();
    const std::string url = gone->BaseUrl();
    delete gone;
    OpenAiModel down(FastConfig(url));
    CHECK(down.Complete(SimpleRequest()).at(0).error_kind == ErrorKind::Connection);

    FakeOpenAiServer server;
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 429, R"({"error":{"message":"slow down","type":"rate_limit_error"}})");
    });
    OpenAiModel limited(FastConfig(server.BaseUrl()));
    CHECK(limited.Complete(SimpleRequest()).at(0).error_kind == ErrorKind::RateLimited);
}

// What was seen, 9: a base URL without /v1 reached llama.cpp's own /completions.
TEST_CASE("errors: a base URL without /v1 says to add it") {
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    OpenAiModel model(FastConfig(server.RootUrl(), ServerKind::LlamaCpp));
    const Completion got = model.Complete(SimpleRequest()).at(0);
    CHECK(server.Received().back().path == "/completions");
    CHECK(got.error.find("the server's answer has no choices") == 0);
    CHECK(got.error.find("has no /v1, so the server's own endpoint answered: use " + server.RootUrl() + "/v1") !=
          std::string::npos);
}

// ---- truncation ----------------------------------------------------------------------

// What was seen, 3: llama.cpp cut prompts of 1,462 and 1,164 tokens to 950 and 652 and answered 200.
TEST_CASE("truncation: usage.prompt_tokens well below the prompt's own count marks the answer truncated") {
    CHECK(ServerReadFewerTokens(950, 1462));
    CHECK(ServerReadFewerTokens(652, 1164));
    CHECK_FALSE(ServerReadFewerTokens(1440, 1462));  // another tokenizer of the family: a little off
    CHECK_FALSE(ServerReadFewerTokens(1600, 1462));
    CHECK_FALSE(ServerReadFewerTokens(-1, 1462));  // the server did not say

    std::string error;
    const auto p50k = LoadTokenizerChoice("", "p50k_base", &error);
    if (!p50k) return gpm::test::Skip("the p50k_base encoding", TokenizerInstallHint());
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    const std::string prompt = [] {
        std::string text;
        for (int i = 0; i < 300; ++i) text += std::to_string(i % 10) + ", ";
        return text;
    }();
    const int own = static_cast<int>(p50k->Count(prompt));
    for (const int read : {own, own / 2}) {
        server.SetBehaviour([read](int, const httplib::Request&, httplib::Response& r) {
            Answer(r, 200,
                   json{{"choices", {{{"index", 0}, {"text", "1"}, {"finish_reason", "stop"}}}},
                        {"usage", {{"prompt_tokens", read}, {"completion_tokens", 1}}}}
                       .dump());
        });
        OpenAiModel model(FastConfig(server.BaseUrl(), ServerKind::LlamaCpp));
        TruncationCheckModel checked(model, p50k);
        const Completion got = checked.Complete(SimpleRequest(prompt)).at(0);
        CHECK(got.error.empty());
        CHECK(got.server_truncated == (read < own));
    }
}

TEST_CASE("truncation: an answer flagged \"truncated\": true by llama.cpp is marked whatever the counts") {
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& r) {
        Answer(r, 200,
               R"({"choices":[{"index":0,"text":"1","finish_reason":"stop"}],"truncated":true,)"
               R"("usage":{"prompt_tokens":7,"completion_tokens":1}})");
    });
    OpenAiModel model(FastConfig(server.BaseUrl(), ServerKind::LlamaCpp));
    CHECK(model.Complete(SimpleRequest()).at(0).server_truncated);
}

// ---- constraints ---------------------------------------------------------------------

// What was seen, 6: --constrain sent no grammar to llama.cpp and said nothing.
TEST_CASE("constraints: an ARC grid goes to llama.cpp as a GBNF grammar, to vLLM as a regex") {
    const GridFormat& format = *FindGridFormat("listing");
    const Alphabet digits = ParseAlphabetSpec("digits");
    CompletionRequest request = SimpleRequest();
    request.constraint = ArcAnswerConstraint(format, digits);
    const std::string grammar = ArcAnswerGbnf(format, digits);
    CHECK(grammar ==
          "root ::= row (\"\\n\" row){0,29} \"\\n\"\n"
          "row ::= cell (\", \" cell){0,29}\n"
          "cell ::= symbol\n"
          "symbol ::= \"0\" | \"1\" | \"2\" | \"3\" | \"4\" | \"5\" | \"6\" | \"7\" | \"8\" | \"9\"\n");

    FakeOpenAiServer llama(ServerShape::LlamaCpp);
    OpenAiModel to_llama(FastConfig(llama.BaseUrl(), ServerKind::LlamaCpp));
    CHECK(to_llama.ConstraintProblem(*request.constraint).empty());
    REQUIRE(to_llama.Complete(request).at(0).error.empty());
    CHECK(llama.LastCompletion().body["grammar"] == grammar);

    FakeOpenAiServer vllm(ServerShape::Vllm);
    OpenAiConfig config = FastConfig(vllm.BaseUrl(), ServerKind::Vllm);
    config.vllm_constraints = VllmConstraintSpelling::Guided;
    OpenAiModel to_vllm(config);
    REQUIRE(to_vllm.Complete(request).at(0).error.empty());
    CHECK(vllm.LastCompletion().body["guided_regex"] == ArcAnswerRegex(format, digits));
    CHECK_FALSE(vllm.LastCompletion().body.contains("grammar"));

    for (const ServerKind kind : {ServerKind::OpenAi, ServerKind::Ollama})
        CHECK(llm::ConstraintProblem(kind, *request.constraint).find("constraint not supported by this server") == 0);
}

// ---- logprobs ------------------------------------------------------------------------

// What was seen, 7: the top alternatives were dropped.
TEST_CASE("logprobs: the top alternatives per token are kept, from llama.cpp's content[] and OpenAI's top_logprobs") {
    for (const ServerShape shape : {ServerShape::LlamaCpp, ServerShape::Vllm}) {
        FakeOpenAiServer server(shape);
        OpenAiModel model(AutoConfig(server.BaseUrl()));
        CompletionRequest request = SimpleRequest();
        request.logprobs = 2;
        const Completion got = model.Complete(request).at(0);
        if (shape == ServerShape::LlamaCpp) CHECK(server.LastCompletion().body["n_probs"] == 2);
        REQUIRE(got.tokens.size() == 2);
        CHECK(got.tokens[1].token == " 0");
        CHECK(got.tokens[1].logprob == doctest::Approx(-1.5));
        REQUIRE(got.tokens[1].top.size() == 2);
        CHECK(got.tokens[1].top[0] == std::pair<std::string, double>{" 0", -1.5});
        CHECK(got.tokens[1].top[1] == std::pair<std::string, double>{" 9", -1.75});
    }
}

// ---- context length ------------------------------------------------------------------

// What was seen, 8: /v1/models needed an exact id (llama.cpp lists the file's path) and gave
// n_ctx_train, not the per-slot context of /props.
TEST_CASE("context: llama.cpp's per-slot n_ctx from /props, vLLM's max_model_len, whatever the model is called") {
    FakeOpenAiServer llama(ServerShape::LlamaCpp);
    llama.SetContextLength(1024);  // the slot's share of a 4096 context with 4 slots
    OpenAiModel from_llama(AutoConfig(llama.BaseUrl()));
    ContextLengthResult got = from_llama.ContextLength();
    CHECK(got.tokens == 1024);
    CHECK(got.source.find("default_generation_settings.n_ctx") != std::string::npos);

    FakeOpenAiServer vllm(ServerShape::Vllm);
    vllm.SetContextLength(8192);
    OpenAiModel from_vllm(AutoConfig(vllm.BaseUrl()));
    got = from_vllm.ContextLength();
    CHECK(got.tokens == 8192);

    // A llama.cpp server without /props: its one model's entry, whatever its id.
    const json models = json::parse(R"({"object":"list","data":[{"id":"MODEL.gguf","object":"model",)"
                                    R"("owned_by":"llamacpp","meta":{"n_ctx_train":4096}}]})");
    CHECK(llm::ParseModelContextLength(models, "test-model") == 4096);
}

TEST_CASE("Test connection: its own bound of one 10 s attempt, not the runs' timeout x retries, said in its line") {
    ModelSettings m;
    m.name = "openai:test-model";
    m.preset = "openai";
    m.timeout_s = 600;  // what runs would wait, with every retry
    m.retries = 5;
    SUBCASE("a server that accepts and never answers") {
        RawHttpServer silent([](const RawHttpServer::Request&) {
            RawHttpServer::Reply reply;
            reply.delay_ms = 3600 * 1000;
            return reply;
        });
        m.base_url = silent.Url("/v1");
        const ConnectionTest test = TestConnection(m);
        CHECK(!test.ok);
        CAPTURE(test.line);
        CHECK(test.line.rfind("error: ", 0) == 0);
        CHECK(test.line.find("(Test connection asks once, 10 s at most, no retry; runs use the timeout and retries above)") !=
              std::string::npos);
        CHECK(test.models.empty());
        // Before: Health and the model list were two requests, each with the panel's bound.
        CHECK(silent.Requests() == 1);
    }
    SUBCASE("a server that answers: ok with its models, from one request") {
        FakeOpenAiServer server;
        m.base_url = server.BaseUrl();
        const ConnectionTest test = TestConnection(m);
        CHECK(test.ok);
        CHECK(test.line == "ok: ok (2 models)");
        CHECK(test.models == std::vector<std::string>{"test-model", "other-model"});
        CHECK(server.Received().size() == 1);
    }
    SUBCASE("llama.cpp: /health, then the list") {
        FakeOpenAiServer server(ServerShape::LlamaCpp);
        m.preset = "llamacpp";
        m.base_url = server.BaseUrl();
        const ConnectionTest test = TestConnection(m);
        CHECK(test.ok);
        CAPTURE(test.line);
        CHECK(test.line.rfind("ok: ", 0) == 0);
        CHECK(test.models.size() == 1);
    }
}
