// `gpm eval arc` against a loopback OpenAI-compatible server, as a user runs it: the
// run is stored, a repeat is answered from the cache without a request, a run killed
// with SIGKILL resumes without losing or repeating an item, and the API key appears
// in nothing the program writes.
#include <doctest/doctest.h>

#include <fstream>
#include <iterator>
#include <set>

#include "app/store/experiment_store.h"
#include "tests/http/fake_server.h"
#include "tests/store/store_test_support.h"

using namespace gpm;
using gpm::test::Child;
using gpm::test::RunGpm;
using gpm::test::RunIdOf;
using gpm::test::TempDir;

namespace {

constexpr const char* kSecret = "sk-test-SECRET-4f1c9";

std::string FileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// Every completion is a 2x2 grid in the listing format, after `delay_ms`.
void AnswerWithGrid(gpm::testing::FakeOpenAiServer& server, int delay_ms) {
    server.SetBehaviour([&server, delay_ms](int, const httplib::Request&, httplib::Response& response) {
        if (delay_ms > 0) server.Sleep(delay_ms);
        const nlohmann::json body = {
            {"id", "cmpl-grid"},
            {"object", "text_completion"},
            {"choices", {{{"index", 0}, {"text", "1, 2\n3, 4\n"}, {"finish_reason", "stop"}}}},
            {"usage", {{"prompt_tokens", 50}, {"completion_tokens", 8}, {"total_tokens", 58}}}};
        response.set_content(body.dump(), "application/json");
    });
}

}  // namespace

TEST_CASE("eval arc with a server: stored, a repeat comes from the cache, the key is never written") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    AnswerWithGrid(server, 0);
    const std::string store = dir / "store.sqlite";
    const std::map<std::string, std::string> env{{"OPENAI_API_KEY", kSecret}};
    const std::vector<std::string> args{"eval",    "arc",   "--arc-dir", gpm::test::DemoArcDir(), "--model",
                                        "openai:test-model", "--base-url", server.BaseUrl(), "--store",  store,
                                        "--quiet", "--out"};

    auto first = args;
    first.push_back(dir / "first.jsonl");
    const auto r1 = RunGpm(first, dir.Path(), env);
    INFO(r1.err);
    REQUIRE(r1.code == 0);
    const int calls = server.CompletionCalls();
    CHECK(calls == 8);  // 7 demo tasks, one with two test inputs
    CHECK(server.LastCompletion().authorization == std::string("Bearer ") + kSecret);
    CHECK(r1.out.find("from the cache 8") == std::string::npos);

    auto second = args;
    second.push_back(dir / "second.jsonl");
    const auto r2 = RunGpm(second, dir.Path(), env);
    REQUIRE(r2.code == 0);
    CHECK(server.CompletionCalls() == calls);  // no request: every answer was cached
    CHECK(r2.out.find("from the cache 8") != std::string::npos);
    CHECK(RunIdOf(r2.out) != RunIdOf(r1.out));

    for (const std::string& written :
         {r1.out, r1.err, r2.out, r2.err, FileBytes(dir / "first.jsonl"), FileBytes(store), FileBytes(store + "-wal")})
        CHECK(written.find(kSecret) == std::string::npos);
}

TEST_CASE("eval arc with a server: killed mid-sweep, resumed, every item stored once") {
    TempDir dir;
    const std::string tasks = dir / "tasks";
    gpm::test::WriteGeneratedArcTasks(tasks, 60, 7);
    gpm::testing::FakeOpenAiServer server;
    AnswerWithGrid(server, 15);
    const std::string store_path = dir / "store.sqlite";
    const std::map<std::string, std::string> env{{"OPENAI_API_KEY", kSecret}, {"GPM_STORE", dir / "unused.sqlite"}};

    std::string id;
    int total = 0;
    {
        Child child({"eval", "arc", "--arc-dir", tasks, "--model", "openai:test-model", "--base-url", server.BaseUrl(),
                     "--store", store_path, "--quiet", "--concurrency", "4", "--out", dir / "killed.jsonl"},
                    env, dir.Path(), "killed");
        // Wait for a dozen stored answers, then kill it where it stands.
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        for (;;) {
            REQUIRE(child.Running());
            REQUIRE(std::chrono::steady_clock::now() < deadline);
            const std::string out = child.Stdout();
            if (out.find('\n') != std::string::npos) {
                id = RunIdOf(out);
                ExperimentStore store(store_path);
                if (store.Stats(id).done >= 12) break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        child.Signal(SIGKILL);
        CHECK(child.Wait() == 128 + SIGKILL);
        ExperimentStore store(store_path);
        total = store.FindRun(id)->item_count;
        CHECK(store.Stats(id).done < total);
    }
    const int calls_before_resume = server.CompletionCalls();
    const auto r = RunGpm({"eval", "arc", "--resume", id, "--store", store_path, "--quiet", "--out", dir / "resumed.jsonl"},
                          dir.Path(), env);
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(RunIdOf(r.out) == id);
    ExperimentStore store(store_path);
    CHECK(store.FindRun(id)->status == kRunFinished);
    const auto keys = store.ResultKeys(id);
    CHECK(static_cast<int>(keys.size()) == total);
    CHECK(std::set<std::string>(keys.begin(), keys.end()).size() == keys.size());
    // The resume asked only for what was missing (answers in flight at the kill may be asked again).
    CHECK(server.CompletionCalls() - calls_before_resume <= total - 12);
}
