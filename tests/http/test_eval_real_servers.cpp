// `gpm eval` against loopback servers that answer as llama.cpp, vLLM and OpenAI do
// (tests/http/fake_server.h), one case per item of what a researcher saw with a real
// llama.cpp server: the sweep that loses its server, resume with the run's own
// arguments, truncated prompts, the server kind on any port, constraints, logprobs,
// the server's context, and a CartPole run that sends its action constraint as a grammar.
#include <doctest/doctest.h>

#include <fstream>
#include <iterator>
#include <optional>
#include <set>

#include "app/store/experiment_store.h"
#include "app/sources/tokenizer_source.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tasks/transform/arc_constraint.h"
#include "tests/http/fake_server.h"
#include "tests/skip.h"
#include "tests/store/store_test_support.h"

using namespace gpm;
using gpm::test::Child;
using gpm::test::RunGpm;
using gpm::test::RunIdOf;
using gpm::test::TempDir;
using gpm::testing::FakeOpenAiServer;
using gpm::testing::ServerShape;
using nlohmann::json;

namespace {

std::vector<json> JsonLines(const std::string& path) {
    std::ifstream in(path);
    std::vector<json> lines;
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) lines.push_back(json::parse(line));
    return lines;
}

const std::string kGrid = "1, 2\n3, 4\n";

// Every completion is the 2x2 grid kGrid, after `delay_ms`; with logprobs asked, its
// tokens as llama.cpp sends them (content[] with top_logprobs).
void AnswerWithGrid(FakeOpenAiServer& server, int delay_ms = 0, int prompt_tokens = 50) {
    server.SetBehaviour([&server, delay_ms, prompt_tokens](int, const httplib::Request& q, httplib::Response& r) {
        if (delay_ms > 0) server.Sleep(delay_ms);
        json choice = {{"index", 0}, {"text", kGrid}, {"finish_reason", "stop"}};
        const json request = json::parse(q.body);
        if (request.value("logprobs", 0) > 0) {
            json content = json::array();
            for (const char* token : {"1", ",", " 2", "\n", "3", ",", " 4", "\n"}) {
                const double lp = std::string(token) == " 4" ? -0.7 : -0.01;
                content.push_back({{"token", token},
                                   {"logprob", lp},
                                   {"top_logprobs", json::array({{{"token", token}, {"logprob", lp}},
                                                                 {{"token", " 7"}, {"logprob", -3.0}}})}});
            }
            choice["logprobs"] = {{"content", content}};
        }
        const json body = {{"id", "cmpl-grid"},
                           {"object", "text_completion"},
                           {"choices", {choice}},
                           {"usage", {{"prompt_tokens", prompt_tokens}, {"completion_tokens", 8}}}};
        r.set_content(body.dump(), "application/json");
    });
}

std::vector<std::string> EvalArgs(const std::string& arc_dir, const std::string& base_url, const std::string& store,
                                  const std::string& out) {
    return {"eval", "arc", "--arc-dir", arc_dir, "--model", "openai:test-model", "--base-url", base_url,
            "--store", store, "--quiet", "--out", out};
}

std::vector<std::string> With(std::vector<std::string> args, const std::vector<std::string>& more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

int CompletionRequests(const FakeOpenAiServer& server) {
    int n = 0;
    for (const auto& r : server.Received()) n += r.path == "/v1/completions";
    return n;
}

}  // namespace

// ---- 1. a sweep that loses its server ------------------------------------------------

TEST_CASE("eval arc, server killed mid-sweep: it stops with exit 4 and the error, stores no model error, and a resume "
          "on the restarted server finishes every item once") {
    TempDir dir;
    const std::string tasks = dir / "tasks";
    gpm::test::WriteGeneratedArcTasks(tasks, 40, 11);
    auto server = std::make_unique<FakeOpenAiServer>(ServerShape::LlamaCpp);
    AnswerWithGrid(*server, 20);
    const int port = server->Port();
    const std::string base_url = server->BaseUrl();
    const std::string store_path = dir / "store.sqlite";

    std::string id;
    {
        Child child(With(EvalArgs(tasks, base_url, store_path, dir / "killed.jsonl"), {"--concurrency", "2", "--retries", "1"}),
                    {}, dir.Path(), "killed");
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        for (;;) {
            REQUIRE(child.Running());
            REQUIRE(std::chrono::steady_clock::now() < deadline);
            const std::string out = child.Stdout();
            if (out.find('\n') != std::string::npos) {
                id = RunIdOf(out);
                if (ExperimentStore(store_path).Stats(id).done >= 6) break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        server.reset();  // nothing listens on the port any more
        CHECK(child.Wait() == 4);
        const std::string err = child.Stderr();
        CHECK(err.find("model error (connection)") != std::string::npos);
        CHECK(err.find("stopped: the server could not be reached for several items in a row: cannot connect to") !=
              std::string::npos);
        CHECK(err.find("go on with: gpm eval arc --resume " + id) != std::string::npos);
    }
    ExperimentStore store(store_path);
    const int total = store.FindRun(id)->item_count;
    const std::vector<ResultRecord> kept = store.Results(id);
    CHECK(static_cast<int>(kept.size()) < total);
    for (const ResultRecord& r : kept) CHECK(r.error == "");  // what was not really asked is not a model error

    server = std::make_unique<FakeOpenAiServer>(ServerShape::LlamaCpp, port);
    AnswerWithGrid(*server);
    const auto r = RunGpm({"eval", "arc", "--resume", "last", "--store", store_path, "--quiet", "--out", dir / "r.jsonl"},
                          dir.Path());
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(server->CompletionCalls() == total - static_cast<int>(kept.size()));
    const auto keys = store.ResultKeys(id);
    CHECK(static_cast<int>(keys.size()) == total);
    CHECK(std::set<std::string>(keys.begin(), keys.end()).size() == keys.size());
    CHECK(store.FindRun(id)->status == kRunFinished);
}

TEST_CASE("eval arc with nothing listening: exit 4 with the reason on the terminal, no run of errors") {
    TempDir dir;
    auto* gone = new FakeOpenAiServer();
    const std::string url = gone->BaseUrl();
    delete gone;
    const std::string store_path = dir / "store.sqlite";

    // auto asks first, and says why it cannot.
    auto r = RunGpm(EvalArgs(gpm::test::DemoArcDir(), url, store_path, dir / "a.jsonl"), dir.Path());
    CHECK(r.code == 4);
    CHECK(r.err.find("gpm eval arc: cannot connect to ") != std::string::npos);

    // A given kind is not asked: the sweep itself finds the server gone.
    r = RunGpm(With(EvalArgs(gpm::test::DemoArcDir(), url, store_path, dir / "b.jsonl"), {"--server", "llamacpp", "--concurrency", "1"}),
               dir.Path());
    CHECK(r.code == 4);
    CHECK(r.err.find("gpm eval arc: model error (connection) on ") != std::string::npos);
    CHECK(r.err.find("connection refused; is the server running?") != std::string::npos);
    CHECK(r.err.find("8 of 8 items were not asked") != std::string::npos);
    ExperimentStore store(store_path);
    CHECK(store.Results(RunIdOf(r.out)).empty());
}

// ---- 2. and 1. resume: the run's own arguments, model errors asked again --------------

TEST_CASE("eval arc --resume: takes the run's own arguments, asks its model errors again, refuses what differs") {
    TempDir dir;
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    const std::string store_path = dir / "store.sqlite";
    // Two requests fail with a request error the first time round (concurrency 1: calls 2 and 5).
    server.SetBehaviour([&](int call, const httplib::Request& q, httplib::Response& r) {
        if (call == 2 || call == 5) {
            r.status = 400;
            r.set_content(R"({"error":{"code":400,"message":"the request exceeds the available context size, try increasing it",)"
                          R"("type":"exceed_context_size_error"}})",
                          "application/json");
            return;
        }
        (void)q;
        r.set_content(json{{"choices", {{{"index", 0}, {"text", kGrid}, {"finish_reason", "stop"}}}}}.dump(),
                      "application/json");
    });
    const auto args = With(EvalArgs(gpm::test::DemoArcDir(), server.BaseUrl() + "/", store_path, dir / "o.jsonl"),
                           {"--concurrency", "1", "--server", "llamacpp"});
    auto r = RunGpm(args, dir.Path());
    CHECK(r.code == 3);
    CHECK(r.err.find("model error (request)") != std::string::npos);
    CHECK(r.err.find("--context server") != std::string::npos);
    CHECK(r.out.find("model errors 2") != std::string::npos);
    const std::string id = RunIdOf(r.out);
    CHECK(server.CompletionCalls() == 8);

    // The same arguments again, with --resume: accepted; only the two errors are asked.
    r = RunGpm(With(args, {"--resume", "last"}), dir.Path());
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(server.CompletionCalls() == 10);
    CHECK(r.out.find("model errors 0") != std::string::npos);
    ExperimentStore store(store_path);
    const auto results = store.Results(id);
    CHECK(results.size() == 8);
    for (const ResultRecord& result : results) CHECK(result.error == "");

    // A value that differs is refused, naming both.
    auto other = EvalArgs(gpm::test::DemoArcDir(), "http://127.0.0.1:1/v1", store_path, dir / "o.jsonl");
    r = RunGpm(With(other, {"--resume", id}), dir.Path());
    CHECK(r.code == 2);
    CHECK(r.err.find("--base-url \"http://127.0.0.1:1/v1\", but the run used \"" + server.BaseUrl() + "\"") !=
          std::string::npos);
    r = RunGpm(With(EvalArgs(gpm::test::DemoArcDir(), server.BaseUrl() + "/", store_path, dir / "o.jsonl"),
                    {"--concurrency", "1", "--server-kind", "vllm", "--resume", id}),
               dir.Path());
    CHECK(r.code == 2);
    CHECK(r.err.find("--server \"vllm\", but the run used \"llamacpp\"") != std::string::npos);
}

// ---- 3. truncation -------------------------------------------------------------------

TEST_CASE("eval arc: prompts the server read only in part are reported as truncated, not as wrong answers") {
    if (!AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", TokenizerInstallHint());
    TempDir dir;
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    AnswerWithGrid(server, 0, 20);  // the demo prompts have 174..254 p50k tokens
    const std::string store_path = dir / "store.sqlite";
    const auto r = RunGpm(EvalArgs(gpm::test::DemoArcDir(), server.BaseUrl(), store_path, dir / "o.jsonl"), dir.Path());
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(r.out.find("truncated by the server 8 test inputs") != std::string::npos);
    for (const json& task : JsonLines(dir / "o.jsonl"))
        for (const json& test : task["tests"]) CHECK(test["truncated_by_server"] == true);
    const auto exported = RunGpm({"runs", "export", "last", "--store", store_path}, dir.Path());
    REQUIRE(exported.code == 0);
    CHECK(json::parse(exported.out.substr(0, exported.out.find('\n')))["truncated"] == true);
}

// ---- 5. the kind on any port ---------------------------------------------------------

TEST_CASE("eval arc --samples 2 against llama.cpp on a port that is not 8080: found, one request per sample, stored") {
    TempDir dir;
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    AnswerWithGrid(server);
    REQUIRE(server.Port() != 8080);
    const std::string store_path = dir / "store.sqlite";
    const auto r = RunGpm(With(EvalArgs(gpm::test::DemoArcDir(), server.BaseUrl(), store_path, dir / "o.jsonl"),
                               {"--samples", "2", "--temperature", "0.5", "--seed", "3"}),
                          dir.Path());
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(r.err.find("server at " + server.BaseUrl() + ": llama.cpp (GET /props answered") != std::string::npos);
    CHECK(CompletionRequests(server) == 16);
    for (const auto& got : server.Received())
        if (got.path == "/v1/completions") CHECK_FALSE(got.body.contains("n"));
    ExperimentStore store(store_path);
    CHECK(json::parse(store.FindRun(RunIdOf(r.out))->parameters)["server_kind"] == "llamacpp");
}

// ---- 6. constraints ------------------------------------------------------------------

TEST_CASE("eval arc --constrain: a grammar for llama.cpp; a warning on the terminal and in the run where it cannot") {
    TempDir dir;
    const std::string store_path = dir / "store.sqlite";
    FakeOpenAiServer llama(ServerShape::LlamaCpp);
    AnswerWithGrid(llama);
    auto r = RunGpm(With(EvalArgs(gpm::test::DemoArcDir(), llama.BaseUrl(), store_path, dir / "l.jsonl"), {"--constrain"}),
                    dir.Path());
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(r.err.find("warning") == std::string::npos);
    CHECK(llama.LastCompletion().body["grammar"] ==
          ArcAnswerGbnf(*FindGridFormat("listing"), ParseAlphabetSpec("digits")));

    FakeOpenAiServer openai(ServerShape::OpenAi);
    AnswerWithGrid(openai);
    r = RunGpm(With(EvalArgs(gpm::test::DemoArcDir(), openai.BaseUrl(), store_path, dir / "o.jsonl"), {"--constrain"}),
               dir.Path());
    CHECK(r.code == 0);
    CHECK(r.err.find("gpm eval arc: warning: --constrain: constraint not supported by this server (openai)") !=
          std::string::npos);
    CHECK_FALSE(openai.LastCompletion().body.contains("grammar"));
    ExperimentStore store(store_path);
    const json params = json::parse(store.FindRun(RunIdOf(r.out))->parameters);
    CHECK(params["constrain"] == true);
    CHECK(params["constraint_warning"].get<std::string>().find("answers are not restricted") != std::string::npos);
}

// ---- 7. logprobs ---------------------------------------------------------------------

TEST_CASE("eval arc --logprobs: per-token logprobs with their alternatives and the per-cell confidence are exported") {
    TempDir dir;
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    AnswerWithGrid(server);
    const std::string store_path = dir / "store.sqlite";
    const auto r = RunGpm(With(EvalArgs(gpm::test::DemoArcDir(), server.BaseUrl(), store_path, dir / "o.jsonl"),
                               {"--logprobs", "2"}),
                          dir.Path());
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(server.LastCompletion().body["n_probs"] == 2);
    const json test = JsonLines(dir / "o.jsonl").front()["tests"][0];
    REQUIRE(test["tokens"].size() == 8);
    CHECK(test["tokens"][6]["token"] == " 4");
    CHECK(test["tokens"][6]["top"][1] == json{{"token", " 7"}, {"logprob", -3.0}});
    REQUIRE(test["cell_confidence"].size() == 4);
    CHECK(test["cell_confidence"][3].get<double>() < test["cell_confidence"][0].get<double>());

    const auto exported = RunGpm({"runs", "export", "last", "--store", store_path}, dir.Path());
    REQUIRE(exported.code == 0);
    const json line = json::parse(exported.out.substr(0, exported.out.find('\n')));
    CHECK(line["tokens"][6][2][1] == json::array({" 7", -3.0}));
}

// ---- 8. the server's context ---------------------------------------------------------

TEST_CASE("eval arc --context server: llama.cpp's per-slot context decides which prompts are sent") {
    if (!AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", TokenizerInstallHint());
    TempDir dir;
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    server.SetContextLength(300);
    AnswerWithGrid(server);
    const auto r = RunGpm(With(EvalArgs(gpm::test::DemoArcDir(), server.BaseUrl(), dir / "s.sqlite", dir / "o.jsonl"),
                               {"--context", "server", "--reserve", "100"}),
                          dir.Path());
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(r.err.find("context 300 tokens, from the server's llama.cpp /props default_generation_settings.n_ctx") !=
          std::string::npos);
    const size_t at = r.out.find("over context ");
    REQUIRE(at != std::string::npos);
    const int refused = std::stoi(r.out.substr(at + 13));
    CHECK(refused > 0);
    CHECK(CompletionRequests(server) == 8 - refused);
}

// ---- timeouts, retries, Ctrl+C -------------------------------------------------------

TEST_CASE("eval arc against a server that never answers: --timeout and --retries bound each item, then it stops") {
    TempDir dir;
    FakeOpenAiServer server(ServerShape::OpenAi);
    server.SetBehaviour([&](int, const httplib::Request&, httplib::Response&) { server.Sleep(60000); });
    const auto r = RunGpm(With(EvalArgs(gpm::test::DemoArcDir(), server.BaseUrl(), dir / "s.sqlite", dir / "o.jsonl"),
                               {"--server", "openai", "--timeout", "0.2", "--retries", "1", "--concurrency", "1"}),
                          dir.Path());
    CHECK(r.code == 4);
    CHECK(r.err.find("model error (timeout)") != std::string::npos);
    CHECK(r.err.find("no answer from " + server.BaseUrl() + "/completions within 0.2 s (2 attempts)") !=
          std::string::npos);
    // Three items in a row, two attempts each, then no more.
    CHECK(server.CompletionCalls() == 6);
}

TEST_CASE("eval arc, one Ctrl+C: the request in flight is cancelled, what finished is kept, exit 130") {
    TempDir dir;
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    // Two answers, then a server that takes its time.
    server.SetBehaviour([&](int call, const httplib::Request&, httplib::Response& r) {
        if (call >= 2) server.Sleep(60000);
        r.set_content(json{{"choices", {{{"index", 0}, {"text", kGrid}, {"finish_reason", "stop"}}}}}.dump(),
                      "application/json");
    });
    const std::string store_path = dir / "store.sqlite";
    Child child(With(EvalArgs(gpm::test::DemoArcDir(), server.BaseUrl(), store_path, dir / "o.jsonl"), {"--concurrency", "1"}),
                {}, dir.Path(), "interrupted");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (server.CompletionCalls() < 3) {
        REQUIRE(child.Running());
        REQUIRE(std::chrono::steady_clock::now() < deadline);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    child.Signal(SIGINT);
    // Far above the fraction of a second it takes: a guard against a hang, not a timing.
    CHECK(child.Wait(std::chrono::seconds(30)) == 130);
    CHECK(child.Stderr().find("the requests in flight are cancelled") != std::string::npos);
    const std::string id = RunIdOf(child.Stdout());
    ExperimentStore store(store_path);
    CHECK(store.Results(id).size() == 2);
    CHECK(store.FindRun(id)->status == kRunCancelled);
    CHECK(server.CompletionCalls() == 3);  // no retry after the Ctrl+C
}

// ---- CartPole end to end -------------------------------------------------------------

TEST_CASE("eval cartpole against llama.cpp on a port that is not 8080: the action constraint as a grammar, an action per step") {
    TempDir dir;
    FakeOpenAiServer server(ServerShape::LlamaCpp);
    REQUIRE(server.Port() != 8080);
    server.SetBehaviour([](int call, const httplib::Request&, httplib::Response& r) {
        r.set_content(json{{"choices", {{{"index", 0}, {"text", call % 2 ? "2" : "1"}, {"finish_reason", "stop"}}}},
                           {"usage", {{"prompt_tokens", 40}, {"completion_tokens", 1}}}}
                          .dump(),
                      "application/json");
    });
    const auto r = RunGpm({"eval", "cartpole", "--model", "openai:test-model", "--base-url", server.BaseUrl(),
                           "--episodes", "1", "--random-episodes", "3", "--trials", "1", "--seed", "5", "--store",
                           dir / "s.sqlite", "--quiet"},
                          dir.Path());
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("llama.cpp (GET /props answered") != std::string::npos);
    const int steps = CompletionRequests(server);
    CHECK(steps > 0);
    for (const auto& got : server.Received()) {
        if (got.path != "/v1/completions") continue;
        CHECK(got.body["grammar"] == R"(root ::= "1" | "2")");
        CHECK_FALSE(got.body.contains("n"));
        const std::string prompt = got.body["prompt"];
        CHECK(prompt.substr(prompt.size() - 2) == ", ");
    }
    // One model episode, one request per step, every answer a valid action.
    ExperimentStore store(dir / "s.sqlite");
    const auto results = store.Results(RunIdOf(r.out));
    REQUIRE(results.size() == 4);
    int model_steps = 0;
    for (const ResultRecord& stored : results) {
        const json episode = json::parse(stored.completion);
        if (episode.at("random").get<bool>()) continue;
        model_steps = static_cast<int>(episode["steps"].size());
        CHECK(episode["invalid_answers"] == 0);
        for (const json& step : episode["steps"]) CHECK(std::to_string(step["action"].get<int>()) == step["answer"]);
    }
    CHECK(model_steps == steps);
}
