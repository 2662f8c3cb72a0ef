// `gpm eval pcfg` against a loopback OpenAI-compatible server: the paper's prompt
// with its stop strings reaches the server, the answer goes through the same
// decoder as the built-ins' (a server that copies the query scores exactly as
// builtin:identity), no more requests are in flight than --concurrency, and a
// repeat at temperature 0 is answered from the cache without a request.
#include <doctest/doctest.h>

#include "tests/http/fake_server.h"
#include "tests/store/store_test_support.h"

using gpm::test::RunGpm;
using gpm::test::TempDir;

namespace {

// The table lines of `model` (its name, the header, the rows and the average).
std::string TableOf(const std::string& out, const std::string& model) {
    const size_t start = out.find("\n" + model + "\n");
    REQUIRE_MESSAGE(start != std::string::npos, out);
    const size_t end = out.find("% (mean over", start);
    REQUIRE(end != std::string::npos);
    return out.substr(start + model.size() + 2, end - start - model.size() - 2);
}

// Answers every prompt with its query copied: the text after the last ';', which
// ends in ','.
void CopyTheQuery(gpm::testing::FakeOpenAiServer& server, int delay_ms) {
    server.SetBehaviour([&server, delay_ms](int, const httplib::Request& request, httplib::Response& response) {
        if (delay_ms > 0) server.Sleep(delay_ms);
        const std::string prompt = nlohmann::json::parse(request.body).at("prompt").get<std::string>();
        std::string query = prompt.substr(prompt.rfind(';') + 1);
        query.pop_back();  // the ',' that asks for the output
        const nlohmann::json body = {{"id", "cmpl-copy"},
                                     {"object", "text_completion"},
                                     {"choices", {{{"index", 0}, {"text", query + ";"}, {"finish_reason", "stop"}}}}};
        response.status = 200;
        response.set_content(body.dump(), "application/json");
    });
}

}  // namespace

TEST_CASE("eval pcfg with a server: the paper's prompt, the identity's table, --concurrency, the cache") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    CopyTheQuery(server, 20);
    const std::vector<std::string> grid = {"--k", "1,2,4", "--w", "0,1", "--runs", "6", "--quiet"};
    std::vector<std::string> args = {"eval", "pcfg", "--model", "openai:test-model", "--base-url", server.BaseUrl(),
                                     "--concurrency", "3"};
    args.insert(args.end(), grid.begin(), grid.end());
    const gpm::test::RunResult r = RunGpm(args, dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    CHECK(server.CompletionCalls() == 5 * 6);
    CHECK(server.MaxInFlight() <= 3);
    CHECK(server.MaxInFlight() >= 2);  // the requests did overlap

    const nlohmann::json body = server.LastCompletion().body;
    CHECK(body["model"] == "test-model");
    CHECK(body["temperature"] == 0.0);
    CHECK(body["stop"] == nlohmann::json::array({";", "\n"}));
    const std::string prompt = body["prompt"];
    CHECK(prompt.front() == ' ');  // symbols space-prefixed
    CHECK(prompt.back() == ',');   // the query asks for its output

    std::vector<std::string> identity = {"eval", "pcfg", "--model", "builtin:identity"};
    identity.insert(identity.end(), grid.begin(), grid.end());
    const gpm::test::RunResult baseline = RunGpm(identity, dir.Path());
    REQUIRE(baseline.code == 0);
    CHECK(TableOf(r.out, "openai:test-model") == TableOf(baseline.out, "builtin:identity"));

    // Asked again at temperature 0: every answer from the cache, no request.
    const gpm::test::RunResult again = RunGpm(args, dir.Path());
    REQUIRE(again.code == 0);
    CHECK(server.CompletionCalls() == 5 * 6);
    CHECK(again.out.find("from the cache 30") != std::string::npos);
    CHECK(TableOf(again.out, "openai:test-model") == TableOf(r.out, "openai:test-model"));
}
