// `gpm batch export | import` end to end: a run exported, answered by a fake
// run-batch (batch_runner.h) with the loopback server's answers, imported, and
// compared item for item with the same run made live against the loopback server;
// the output shapes of OpenAI and vLLM, error lines, duplicates, unknown and foreign
// ids, a truncated last line, bad lines, and the resume that finishes pending items.
#include <doctest/doctest.h>

#include <fstream>
#include <set>

#include "app/batch/batch_file.h"
#include "app/store/experiment_store.h"
#include "app/store/stable_hash.h"
#include "tests/http/batch_runner.h"
#include "tests/http/fake_server.h"
#include "tests/store/store_test_support.h"

using namespace gpm;
using gpm::test::ReadText;
using gpm::test::RunGpm;
using gpm::test::RunIdOf;
using gpm::test::TempDir;
using gpm::test::WriteText;
using gpm::testing::BatchOutputShape;
using gpm::testing::FakeAnswer;
using nlohmann::json;

namespace {

std::string PromptOf(const json& body) {
    if (body.contains("prompt")) return body.at("prompt").get<std::string>();
    return body.at("messages").back().at("content").get<std::string>();
}

// Answers that depend on the prompt: a 2x2 grid, a wrong-shaped one, or words.
FakeAnswer GridAnswers(const json& body, bool chat) {
    const std::uint64_t h = StableHash64(PromptOf(body));
    const char* texts[] = {"1, 2\n3, 4\n", "5\n", "no grid here"};
    const std::string text = texts[h % 3];
    json choice = {{"index", 0}, {"finish_reason", "stop"}};
    if (chat) choice["message"] = {{"role", "assistant"}, {"content", text}};
    else choice["text"] = text;
    return {200,
            {{"id", "cmpl-x"},
             {"object", chat ? "chat.completion" : "text_completion"},
             {"choices", json::array({choice})},
             {"usage", {{"prompt_tokens", 40 + static_cast<int>(h % 7)}, {"completion_tokens", 5}, {"total_tokens", 50}}}}};
}

void ServeAnswers(gpm::testing::FakeOpenAiServer& server, const gpm::testing::AnswerFunction& answer) {
    server.SetBehaviour([answer](int, const httplib::Request& request, httplib::Response& response) {
        const FakeAnswer a = answer(json::parse(request.body), request.path.ends_with("/chat/completions"));
        response.status = a.status;
        response.set_content(a.body.dump(), "application/json");
    });
}

std::vector<std::string> Lines(const std::string& text) {
    std::vector<std::string> lines;
    for (size_t at = 0; at < text.size();) {
        size_t end = text.find('\n', at);
        if (end == std::string::npos) end = text.size();
        if (end > at) lines.push_back(text.substr(at, end - at));
        at = end + 1;
    }
    return lines;
}

// Everything a result says about its item, without when, how fast or whence it came.
std::string Comparable(const ResultRecord& r) {
    return json{{"item", r.item_key},         {"split", r.split},
                {"task", r.task_id},          {"test", r.test_index},
                {"prompt_hash", r.prompt_hash}, {"seed", r.seed},
                {"completion", r.completion}, {"finish", r.finish_reason},
                {"answer", r.answer},         {"correct", r.correct ? json(*r.correct) : json(nullptr)},
                {"score", r.score ? json(*r.score) : json(nullptr)},
                {"prompt_tokens", r.prompt_tokens}, {"completion_tokens", r.completion_tokens},
                {"error", r.error},           {"error_kind", r.error_kind},
                {"decode_error", r.decode_error}, {"truncated", r.truncated},
                {"tokens", r.tokens},         {"input_hash", r.input_hash}}
        .dump();
}

const std::map<std::string, std::string> kEnv{{"GPM_STORE", "/nonexistent/unused.sqlite"}};

}  // namespace

TEST_CASE("batch: export, a fake run-batch, import: the run equals the live run item for item") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    ServeAnswers(server, GridAnswers);
    for (const std::string endpoint : {"completions", "chat"}) {
        CAPTURE(endpoint);
        const std::string live_store = dir / ("live-" + endpoint + ".sqlite");
        const std::string batch_store = dir / ("batch-" + endpoint + ".sqlite");
        const std::vector<std::string> common{"--arc-dir", gpm::test::DemoArcDir(), "--model", "openai:test-model",
                                              "--base-url", server.BaseUrl(), "--server", "vllm", "--endpoint",
                                              endpoint, "--logprobs", "0", "--quiet"};
        auto live = std::vector<std::string>{"eval", "arc"};
        live.insert(live.end(), common.begin(), common.end());
        for (const std::string& a : std::vector<std::string>{"--store", live_store, "--out", dir / ("live-" + endpoint + ".jsonl")})
            live.push_back(a);
        const int before = server.CompletionCalls();
        const size_t received_before = server.Received().size();
        const auto r_live = RunGpm(live, dir.Path(), kEnv);
        INFO(r_live.err);
        REQUIRE(r_live.code == 0);
        std::set<std::string> live_bodies;
        const auto received = server.Received();
        for (size_t i = received_before; i < received.size(); ++i)
            if (received[i].path.ends_with("completions")) live_bodies.insert(received[i].body.dump());
        CHECK(server.CompletionCalls() - before == 8);
        {
            // Exported where the live run cached its answers: no line, every item stored.
            auto cached = std::vector<std::string>{"batch", "export", "arc"};
            cached.insert(cached.end(), common.begin(), common.end());
            for (const std::string& a : std::vector<std::string>{"--store", live_store, "--out", dir / ("cached-" + endpoint + ".jsonl")})
                cached.push_back(a);
            const auto r = RunGpm(cached, dir.Path(), kEnv);
            INFO(r.err);
            CHECK(r.code == 0);
            CHECK(r.out.find("requests: 0 lines for 0 items") != std::string::npos);
            CHECK(r.out.find("stored without a request: 8 items") != std::string::npos);
            ExperimentStore store(live_store);
            const std::string cached_id = RunIdOf(r.out);
            CHECK(store.FindRun(cached_id)->status == kRunFinished);
            CHECK(store.Stats(cached_id).cached == 8);
            CHECK(store.Batches(cached_id).empty());
        }

        auto exp = std::vector<std::string>{"batch", "export", "arc"};
        exp.insert(exp.end(), common.begin(), common.end());
        const std::string requests = dir / ("requests-" + endpoint + ".jsonl");
        for (const std::string& a : std::vector<std::string>{"--store", batch_store, "--out", requests}) exp.push_back(a);
        const int calls = server.CompletionCalls();
        const auto r_exp = RunGpm(exp, dir.Path(), kEnv);
        INFO(r_exp.err);
        REQUIRE(r_exp.code == 0);
        CHECK(server.CompletionCalls() == calls);  // an export asks nothing
        const std::string id = RunIdOf(r_exp.out);
        CHECK(r_exp.out.find("requests: 8 lines for 8 items") != std::string::npos);
        {
            ExperimentStore store(batch_store);
            CHECK(store.FindRun(id)->status == kRunExported);
            CHECK(store.Stats(id).done == 0);
            const auto batches = store.Batches(id);
            REQUIRE(batches.size() == 1);
            CHECK(batches[0].lines == 8);
        }
        // The bodies are the live client's, byte for byte (as JSON values).
        std::set<std::string> batch_bodies;
        std::set<std::string> ids;
        for (const std::string& line : Lines(ReadText(requests))) {
            const json j = json::parse(line);
            CHECK(j.at("method") == "POST");
            CHECK(j.at("url") == (endpoint == "chat" ? "/v1/chat/completions" : "/v1/completions"));
            batch_bodies.insert(j.at("body").dump());
            ids.insert(j.at("custom_id").get<std::string>());
            CHECK(j.at("custom_id").get<std::string>().starts_with(id + ":"));
        }
        CHECK(ids.size() == 8);
        CHECK(batch_bodies == live_bodies);

        const std::string results = dir / ("results-" + endpoint + ".jsonl");
        CHECK(gpm::testing::RunFakeBatch(requests, results, GridAnswers) == 8);
        const auto r_imp = RunGpm({"batch", "import", "--run", id, "--store", batch_store, results}, dir.Path(), kEnv);
        INFO(r_imp.out);
        INFO(r_imp.err);
        REQUIRE(r_imp.code == 0);
        CHECK(r_imp.out.find("imported 8 items (8 answers, 0 model errors)") != std::string::npos);

        ExperimentStore a(live_store), b(batch_store);
        const std::string live_id = RunIdOf(r_live.out);
        const auto live_results = a.Results(live_id);
        const auto batch_results = b.Results(id);
        REQUIRE(live_results.size() == 8);
        REQUIRE(batch_results.size() == live_results.size());
        for (size_t i = 0; i < live_results.size(); ++i) CHECK(Comparable(batch_results[i]) == Comparable(live_results[i]));
        CHECK(b.FindRun(id)->status == kRunFinished);
        CHECK(b.CacheSize() == 8);  // imported answers are cached as live ones are

        // The same file again changes nothing.
        const auto again = RunGpm({"batch", "import", "--run", id, "--store", batch_store, results}, dir.Path(), kEnv);
        CHECK(again.code == 0);
        CHECK(again.out.find("imported 0 items") != std::string::npos);
        CHECK(again.out.find("already present 8") != std::string::npos);

        // The tables the two runs print are the same.
        const auto t_live = RunGpm({"runs", "export", live_id, "--store", live_store}, dir.Path(), kEnv);
        const auto t_batch = RunGpm({"runs", "export", id, "--store", batch_store}, dir.Path(), kEnv);
        CHECK(t_live.code == 0);
        CHECK(t_batch.code == 0);
        CHECK(Lines(t_live.out).size() == Lines(t_batch.out).size());
    }
}

TEST_CASE("batch: samples go one line each where the server takes no n (llama.cpp), one line with n for vLLM") {
    TempDir dir;
    const std::string store = dir / "store.sqlite";
    for (const std::string kind : {"llamacpp", "vllm"}) {
        CAPTURE(kind);
        const std::string out = dir / (kind + ".jsonl");
        const auto r = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model",
                               "openai:test-model", "--base-url", "http://127.0.0.1:9/v1", "--server", kind,
                               "--samples", "2", "--temperature", "0.5", "--store", store, "--out", out},
                              dir.Path(), kEnv);
        INFO(r.err);
        REQUIRE(r.code == 0);
        const std::string id = RunIdOf(r.out);
        const auto lines = Lines(ReadText(out));
        if (kind == "llamacpp") {
            REQUIRE(lines.size() == 16);
            const json first = json::parse(lines[0]), second = json::parse(lines[1]);
            CHECK(first.at("custom_id").get<std::string>().ends_with("#0"));
            CHECK(second.at("custom_id").get<std::string>().ends_with("#1"));
            CHECK_FALSE(first.at("body").contains("n"));
            CHECK(second.at("body").at("seed").get<long long>() == first.at("body").at("seed").get<long long>() + 1);
            // Back in: an item needs every one of its lines; without its #1 it stays pending.
            std::string results;
            for (size_t i = 0; i < lines.size(); ++i)
                if (i != 1) results += gpm::testing::AnswerBatchLine(lines[i], GridAnswers, BatchOutputShape::OpenAi) + "\n";
            WriteText(dir / "samples.results.jsonl", results);
            const auto imp = RunGpm({"batch", "import", "--run", id, "--store", store, dir / "samples.results.jsonl"},
                                    dir.Path(), kEnv);
            INFO(imp.err);
            CHECK(imp.code == 0);
            CHECK(imp.out.find("imported 7 items (7 answers, 0 model errors)") != std::string::npos);
            CHECK(imp.out.find("pending 1") != std::string::npos);
            const auto listed = RunGpm({"runs", "list", "--store", store}, dir.Path(), kEnv);
            CHECK(listed.out.find("7/8") != std::string::npos);
            CHECK(listed.out.find("exported (partly imported)") != std::string::npos);
        } else {
            REQUIRE(lines.size() == 8);
            CHECK(json::parse(lines[0]).at("body").at("n") == 2);
            CHECK(json::parse(lines[0]).at("custom_id") == id + ":" + json::parse(lines[0]).at("custom_id").get<std::string>().substr(id.size() + 1));
        }
    }
    // A built-in model has nothing to send.
    const auto builtin = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--store", store,
                                 "--out", dir / "b.jsonl"},
                                dir.Path(), kEnv);
    CHECK(builtin.code == 2);
    CHECK(builtin.err.find("built-in") != std::string::npos);
    // An unreachable server of unknown kind: say which.
    const auto unknown = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model",
                                 "openai:m", "--base-url", "http://127.0.0.1:9/v1", "--store", store, "--out",
                                 dir / "u.jsonl"},
                                dir.Path(), kEnv);
    CHECK(unknown.code == 2);
    CHECK(unknown.err.find("--server openai|vllm") != std::string::npos);
    // --out may not be the store.
    const auto clobber = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model",
                                 "openai:m", "--base-url", "http://127.0.0.1:9/v1", "--server", "openai", "--store",
                                 store, "--out", store},
                                dir.Path(), kEnv);
    CHECK(clobber.code == 2);
    CHECK(clobber.err.find("experiment store") != std::string::npos);
}

TEST_CASE("batch import: both output shapes, error lines, HTTP errors, duplicates, unknown ids, a cut last line") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    ServeAnswers(server, GridAnswers);
    const std::string store_path = dir / "store.sqlite";
    const std::string requests = dir / "requests.jsonl";
    const auto r = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model",
                           "openai:test-model", "--base-url", server.BaseUrl(), "--server", "vllm", "--store",
                           store_path, "--out", requests},
                          dir.Path(), kEnv);
    INFO(r.err);
    REQUIRE(r.code == 0);
    const std::string id = RunIdOf(r.out);
    const auto lines = Lines(ReadText(requests));
    REQUIRE(lines.size() == 8);
    const auto custom = [&](size_t i) { return json::parse(lines[i]).at("custom_id").get<std::string>(); };

    std::string results;
    results += gpm::testing::AnswerBatchLine(lines[0], GridAnswers, BatchOutputShape::OpenAi) + "\n";
    results += gpm::testing::AnswerBatchLine(lines[1], GridAnswers, BatchOutputShape::VllmWithStatus) + "\n";
    results += gpm::testing::AnswerBatchLine(lines[2], GridAnswers, BatchOutputShape::VllmWithoutStatus) + "\r\n";
    // An error line (OpenAI's error file), an HTTP 400 in the response.
    results += json{{"id", "e1"}, {"custom_id", custom(3)}, {"response", nullptr},
                    {"error", {{"code", "invalid_request"}, {"message", "max_tokens is too large"}}}}
                   .dump() + "\n";
    results += json{{"id", "e2"}, {"custom_id", custom(4)},
                    {"response", {{"status_code", 400}, {"body", {{"error", {{"message", "prompt too long"}, {"type", "invalid_request_error"}}}}}}},
                    {"error", nullptr}}
                   .dump() + "\n";
    // An expired request never ran: the item stays pending.
    results += json{{"custom_id", custom(5)}, {"response", nullptr},
                    {"error", {{"code", "batch_expired"}, {"message", "This request could not be executed before the completion window expired."}}}}
                   .dump() + "\n";
    // A duplicate of line 0, an unknown item, another run's line, then a cut last line.
    results += gpm::testing::AnswerBatchLine(lines[0], GridAnswers, BatchOutputShape::OpenAi) + "\n";
    results += json{{"custom_id", id + ":training/nosuchtask:0"}, {"response", {{"status_code", 200}, {"body", GridAnswers(json{{"prompt", "x"}}, false).body}}}}.dump() + "\n";
    results += json{{"custom_id", "20260101-000000-abcd:training/x:0"}, {"response", {{"status_code", 200}, {"body", GridAnswers(json{{"prompt", "x"}}, false).body}}}}.dump() + "\n";
    // vLLM run-batch's failed request: a status, no body, the error beside it.
    results += json{{"id", "v1"}, {"custom_id", custom(7)},
                    {"response", {{"status_code", 500}, {"request_id", "r7"}, {"body", nullptr}}},
                    {"error", "Engine loop has died"}}
                   .dump() + "\n";
    const std::string cut = gpm::testing::AnswerBatchLine(lines[6], GridAnswers, BatchOutputShape::OpenAi);
    results += cut.substr(0, cut.size() / 2);
    const std::string file = dir / "results.jsonl";
    WriteText(file, results);

    const auto imp = RunGpm({"batch", "import", "--run", id, "--store", store_path, file}, dir.Path(), kEnv);
    INFO(imp.out);
    INFO(imp.err);
    CHECK(imp.code == 3);  // model errors stored, as a sweep with model errors
    CHECK(imp.out.find("imported 6 items (3 answers, 3 model errors)") != std::string::npos);
    CHECK(imp.out.find("pending 2") != std::string::npos);
    CHECK(imp.out.find("request 2") != std::string::npos);
    CHECK(imp.out.find("server 1") != std::string::npos);
    CHECK(imp.out.find("batch_expired 1") != std::string::npos);
    CHECK(imp.out.find("duplicate custom ids 1") != std::string::npos);
    CHECK(imp.out.find("unknown custom ids 1") != std::string::npos);
    CHECK(imp.out.find("lines of another run 20260101-000000-abcd: 1") != std::string::npos);
    CHECK(imp.err.find("line 11 stops inside its JSON") != std::string::npos);
    {
        ExperimentStore store(store_path);
        const auto run = store.FindRun(id);
        CHECK(run->status == kRunExported);  // partly imported
        const RunStats stats = store.Stats(id);
        CHECK(stats.done == 6);
        CHECK(stats.errors == 3);
        std::map<std::string, int> kinds;
        for (const ResultRecord& rec : store.Results(id))
            if (!rec.error.empty()) ++kinds[rec.error_kind];
        CHECK(kinds == std::map<std::string, int>{{"request", 2}, {"server", 1}});
    }
    const auto listed = RunGpm({"runs", "list", "--store", store_path}, dir.Path(), kEnv);
    CHECK(listed.out.find("6/8") != std::string::npos);
    CHECK(listed.out.find("exported") != std::string::npos);

    // Again: nothing changes.
    const auto again = RunGpm({"batch", "import", "--run", id, "--store", store_path, file}, dir.Path(), kEnv);
    CHECK(again.out.find("imported 0 items") != std::string::npos);
    CHECK(again.out.find("already present 6") != std::string::npos);

    // The rest live: the pending items and the two model errors are asked.
    const int calls = server.CompletionCalls();
    const auto resumed = RunGpm({"eval", "arc", "--resume", id, "--store", store_path, "--quiet", "--out",
                                 dir / "resumed.jsonl"},
                                dir.Path(), kEnv);
    INFO(resumed.err);
    CHECK(resumed.code == 0);
    CHECK(server.CompletionCalls() - calls == 5);
    ExperimentStore store(store_path);
    CHECK(store.FindRun(id)->status == kRunFinished);
    CHECK(store.Stats(id).done == 8);
    CHECK(store.Stats(id).errors == 0);
}

TEST_CASE("batch import: bad lines are refused naming the file, the line and the field; another run's file too") {
    TempDir dir;
    const std::string store_path = dir / "store.sqlite";
    const auto r = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model",
                           "openai:test-model", "--base-url", "http://127.0.0.1:9/v1", "--server", "openai",
                           "--store", store_path, "--out", dir / "requests.jsonl"},
                          dir.Path(), kEnv);
    REQUIRE(r.code == 0);
    const std::string id = RunIdOf(r.out);
    const std::string ok = json{{"custom_id", id + ":x"}, {"response", {{"status_code", 200}, {"body", json::object()}}}}.dump();
    const struct {
        std::string text;
        std::string message;
    } cases[] = {
        {ok + "\n{\"custom_id\": 3, \"response\": null}\n", "line 2: custom_id: expected a string"},
        {ok + "\n{\"response\": {}}\n", "line 2: custom_id: missing"},
        {"{not json\n" + ok + "\n", "line 1"},
        {ok + "\n{\"custom_id\": \"" + id + ":y\", \"response\": {\"status_code\": \"200\", \"body\": {}}}\n",
         "line 2: response.status_code: expected an HTTP status"},
        {ok + "\n{\"custom_id\": \"" + id + ":y\"}\n", "line 2: response: missing, and no error either"},
        {ok + "\n[1, 2]\n", "line 2: line: expected a JSON object"},
        {ok + "\n{\"custom_id\": \"" + id + ":y\", \"response\": {\"id\": \"x\"}}\n", "line 2: response: has neither body nor choices"},
    };
    int n = 0;
    for (const auto& c : cases) {
        CAPTURE(c.text);
        const std::string file = dir / ("bad" + std::to_string(n++) + ".jsonl");
        WriteText(file, c.text);
        const auto imp = RunGpm({"batch", "import", "--run", id, "--store", store_path, file}, dir.Path(), kEnv);
        CHECK(imp.code == 2);
        CHECK(imp.err.find(file) != std::string::npos);
        CHECK(imp.err.find(c.message) != std::string::npos);
    }
    const std::string other = dir / "other.jsonl";
    WriteText(other, json{{"custom_id", "20260101-000000-abcd:training/x:0"}, {"response", {{"status_code", 200}, {"body", json::object()}}}}.dump() + "\n");
    const auto imp = RunGpm({"batch", "import", "--run", id, "--store", store_path, other}, dir.Path(), kEnv);
    CHECK(imp.code == 2);
    CHECK(imp.err.find("results of run 20260101-000000-abcd, not of run " + id) != std::string::npos);
    ExperimentStore store(store_path);
    CHECK(store.Stats(id).done == 0);
}

TEST_CASE("batch files: split under the limits, custom ids, request lines") {
    std::vector<std::string> lines(7, std::string(9, 'x'));  // 10 bytes a line with its newline
    const BatchFileSplit by_lines = SplitBatchLines("out/req.jsonl", lines, 3, 1000);
    CHECK(by_lines.paths == std::vector<std::string>{"out/req-1.jsonl", "out/req-2.jsonl", "out/req-3.jsonl"});
    CHECK(by_lines.first_line == std::vector<size_t>{0, 3, 6});
    const BatchFileSplit by_bytes = SplitBatchLines("req.jsonl", lines, 100, 25);
    CHECK(by_bytes.first_line == std::vector<size_t>{0, 2, 4, 6});
    const BatchFileSplit one = SplitBatchLines("req.jsonl", lines);
    CHECK(one.paths == std::vector<std::string>{"req.jsonl"});
    CHECK(BatchCustomId("R", "training/a:0", 0, 1) == "R:training/a:0");
    CHECK(BatchCustomId("R", "training/a:0", 1, 2) == "R:training/a:0#1");
    CHECK(BatchRunOf("R:training/a:0") == "R");
    const json line = json::parse(BatchRequestLine("R:k", "/v1/completions", R"({"model":"m","prompt":"p"})"));
    CHECK(line == json{{"custom_id", "R:k"}, {"method", "POST"}, {"url", "/v1/completions"}, {"body", {{"model", "m"}, {"prompt", "p"}}}});
}

// ---- the Files and Batches API against the loopback server --------------------------------

namespace {

struct Submitted {
    std::string id;
    std::string store;
    std::string requests;
};

Submitted ExportAndSubmit(const TempDir& dir, gpm::testing::FakeOpenAiServer& server, const std::string& name) {
    Submitted s;
    s.store = dir / (name + ".sqlite");
    s.requests = dir / (name + ".jsonl");
    const auto exp = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model",
                             "openai:test-model", "--base-url", server.BaseUrl(), "--server", "openai", "--store",
                             s.store, "--out", s.requests},
                            dir.Path(), kEnv);
    INFO(exp.err);
    REQUIRE(exp.code == 0);
    s.id = RunIdOf(exp.out);
    const auto sub = RunGpm({"batch", "submit", "--run", s.id, "--base-url", server.BaseUrl(), "--store", s.store},
                            dir.Path(), kEnv);
    INFO(sub.err);
    REQUIRE(sub.code == 0);
    CHECK(sub.out.find(": validating") != std::string::npos);
    return s;
}

}  // namespace

TEST_CASE("batch submit, status, fetch: upload, validating -> in_progress -> completed, download, import") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    ServeAnswers(server, GridAnswers);
    const Submitted s = ExportAndSubmit(dir, server, "ok");
    {
        ExperimentStore store(s.store);
        CHECK(store.FindRun(s.id)->status == kRunSubmitted);
        const auto batches = store.Batches(s.id);
        REQUIRE(batches.size() == 1);
        CHECK(batches[0].batch_id.starts_with("batch_"));
        CHECK(server.FileContent(batches[0].input_file_id) == ReadText(s.requests));  // uploaded whole
    }
    const auto status = RunGpm({"batch", "status", s.id, "--store", s.store}, dir.Path(), kEnv);
    CHECK(status.code == 0);
    CHECK(status.out.find("in_progress") != std::string::npos);
    // While it runs, its items are not exported again.
    const auto twice = RunGpm({"batch", "export", "arc", "--resume", s.id, "--store", s.store, "--out", dir / "twice.jsonl"},
                              dir.Path(), kEnv);
    CHECK(twice.code == 2);
    CHECK(twice.err.find("in_progress: gpm batch fetch " + s.id + " first") != std::string::npos);
    const int calls = server.CompletionCalls();
    // The key from the environment goes in the Authorization header, nowhere else.
    const std::string secret = "sk-batch-SECRET-93ab1";
    auto env = kEnv;
    env["OPENAI_API_KEY"] = secret;
    const auto fetch = RunGpm({"batch", "fetch", s.id, "--wait", "60", "--store", s.store}, dir.Path(), env);
    INFO(fetch.out);
    INFO(fetch.err);
    CHECK(fetch.code == 0);
    CHECK(server.Received().back().authorization == "Bearer " + secret);
    for (const std::string& written : {fetch.out, fetch.err, ReadText(s.store), ReadText(dir / "ok.results.jsonl")})
        CHECK(written.find(secret) == std::string::npos);
    CHECK(server.CompletionCalls() == calls);  // answered by the batch, not live
    CHECK(fetch.out.find("completed, 8 of 8 requests done") != std::string::npos);
    CHECK(fetch.out.find("imported 8 items (8 answers, 0 model errors)") != std::string::npos);
    CHECK(std::filesystem::exists(dir / "ok.results.jsonl"));
    ExperimentStore store(s.store);
    CHECK(store.FindRun(s.id)->status == kRunFinished);
    CHECK(store.Stats(s.id).done == 8);
    // Fetching again changes nothing.
    const auto again = RunGpm({"batch", "fetch", s.id, "--store", s.store}, dir.Path(), kEnv);
    CHECK(again.out.find("imported 0 items") != std::string::npos);
}

TEST_CASE("batch fetch: expired, failed and cancelled batches; 429 while polling") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    ServeAnswers(server, GridAnswers);
    SUBCASE("expired: the answered half is imported, the rest stays pending") {
        server.SetBatchFault(gpm::testing::BatchFault::Expired);
        const Submitted s = ExportAndSubmit(dir, server, "expired");
        const auto fetch = RunGpm({"batch", "fetch", s.id, "--wait", "60", "--store", s.store}, dir.Path(), kEnv);
        INFO(fetch.out);
        CHECK(fetch.code == 0);
        CHECK(fetch.out.find(": expired") != std::string::npos);
        CHECK(fetch.out.find("imported 4 items (4 answers, 0 model errors)") != std::string::npos);
        CHECK(fetch.out.find("pending 4") != std::string::npos);
        CHECK(fetch.out.find("batch_expired 4") != std::string::npos);
        {
            ExperimentStore store(s.store);
            CHECK(store.FindRun(s.id)->status == kRunSubmitted);
            CHECK(store.Stats(s.id).done == 4);
        }
        // The pending half as a new batch file: submitted alone, then the run is whole.
        server.SetBatchFault(gpm::testing::BatchFault::None);
        const std::string more = dir / "more.jsonl";
        const auto exp = RunGpm({"batch", "export", "arc", "--resume", s.id, "--store", s.store, "--out", more},
                                dir.Path(), kEnv);
        INFO(exp.err);
        CHECK(exp.code == 0);
        CHECK(exp.out.find("requests: 4 lines for 4 items") != std::string::npos);
        const auto sub = RunGpm({"batch", "submit", "--run", s.id, "--base-url", server.BaseUrl(), "--store", s.store},
                                dir.Path(), kEnv);
        CHECK(sub.code == 0);
        CHECK(sub.out.find("part 1: already submitted") != std::string::npos);
        CHECK(sub.out.find("part 2 batch_") != std::string::npos);
        const auto rest = RunGpm({"batch", "fetch", s.id, "--wait", "60", "--store", s.store}, dir.Path(), kEnv);
        INFO(rest.out);
        CHECK(rest.out.find("imported 4 items") != std::string::npos);
        ExperimentStore store(s.store);
        CHECK(store.FindRun(s.id)->status == kRunFinished);
        CHECK(store.Stats(s.id).done == 8);
    }
    SUBCASE("cancelled by the server: the same") {
        server.SetBatchFault(gpm::testing::BatchFault::Cancelled);
        const Submitted s = ExportAndSubmit(dir, server, "cancelled");
        const auto fetch = RunGpm({"batch", "fetch", s.id, "--wait", "60", "--store", s.store}, dir.Path(), kEnv);
        CHECK(fetch.code == 0);
        CHECK(fetch.out.find(": cancelled") != std::string::npos);
        CHECK(fetch.out.find("imported 4 items") != std::string::npos);
    }
    SUBCASE("failed validation: its errors are shown, nothing is imported") {
        server.SetBatchFault(gpm::testing::BatchFault::Failed);
        const Submitted s = ExportAndSubmit(dir, server, "failed");
        const auto fetch = RunGpm({"batch", "fetch", s.id, "--wait", "60", "--store", s.store}, dir.Path(), kEnv);
        CHECK(fetch.code == 1);
        CHECK(fetch.out.find(": failed") != std::string::npos);
        CHECK(fetch.out.find("invalid_json_line: line 1 is not valid") != std::string::npos);
        ExperimentStore store(s.store);
        CHECK(store.Stats(s.id).done == 0);
    }
    SUBCASE("gpm batch cancel: passed on; what finished can be fetched") {
        const Submitted s = ExportAndSubmit(dir, server, "cancel");
        const auto cancel = RunGpm({"batch", "cancel", s.id, "--store", s.store}, dir.Path(), kEnv);
        CHECK(cancel.code == 0);
        CHECK(cancel.out.find(": cancelling") != std::string::npos);
        const auto fetch = RunGpm({"batch", "fetch", s.id, "--wait", "60", "--store", s.store}, dir.Path(), kEnv);
        CHECK(fetch.code == 0);
        CHECK(fetch.out.find(": cancelled") != std::string::npos);
        CHECK(fetch.out.find("pending 8") != std::string::npos);
    }
    SUBCASE("429 while polling: waited out, then the batch goes on") {
        server.SetBatchFault(gpm::testing::BatchFault::RateLimitedPolls, 2);
        const Submitted s = ExportAndSubmit(dir, server, "limited");
        const auto status = RunGpm({"batch", "status", s.id, "--store", s.store}, dir.Path(), kEnv);
        INFO(status.err);
        CHECK(status.code == 0);
        CHECK(status.out.find("in_progress") != std::string::npos);
        CHECK(server.BatchPolls() == 3);
    }
}

TEST_CASE("batch fetch --wait: the first Ctrl+C ends the wait, exit 130") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    server.SetBatchFault(gpm::testing::BatchFault::RateLimitedPolls, 1000000);
    const Submitted s = ExportAndSubmit(dir, server, "interrupted");
    gpm::test::Child child({"batch", "fetch", s.id, "--wait", "3600", "--store", s.store}, kEnv, dir.Path(), "fetch");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (server.BatchPolls() < 1) {
        REQUIRE(std::chrono::steady_clock::now() < deadline);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    child.Signal(SIGINT);
    CHECK(child.Wait() == 130);
}

namespace {

// The table `gpm eval arc` prints (split rows and the error counts), without the time.
std::string TableOf(const std::string& out) {
    std::string table;
    for (const std::string& line : Lines(out)) {
        if (line.starts_with("tasks ") || line.starts_with("training") || line.starts_with("evaluation") ||
            line.starts_with("all "))
            table += line + "\n";
        if (line.starts_with("decode errors")) table += line.substr(0, line.rfind("   ")) + "\n";
    }
    return table;
}

}  // namespace

TEST_CASE("batch: an 800-task ARC sweep exported, run by a fake run-batch, imported: the live run's table") {
    TempDir dir;
    const std::string tasks = dir / "tasks";
    gpm::test::WriteGeneratedArcTasks(tasks, 800, 17);
    gpm::testing::FakeOpenAiServer server;
    ServeAnswers(server, GridAnswers);
    const std::vector<std::string> common{"--arc-dir", tasks, "--model", "openai:test-model", "--base-url",
                                          server.BaseUrl(), "--server", "vllm", "--quiet"};
    auto live = std::vector<std::string>{"eval", "arc"};
    live.insert(live.end(), common.begin(), common.end());
    for (const std::string& a : std::vector<std::string>{"--store", dir / "live.sqlite", "--concurrency", "8", "--out",
                                 dir / "live.jsonl"})
        live.push_back(a);
    const auto r_live = RunGpm(live, dir.Path(), kEnv);
    INFO(r_live.err);
    REQUIRE(r_live.code == 0);

    auto exp = std::vector<std::string>{"batch", "export", "arc"};
    exp.insert(exp.end(), common.begin(), common.end());
    for (const std::string& a : std::vector<std::string>{"--store", dir / "batch.sqlite", "--out", dir / "requests.jsonl"})
        exp.push_back(a);
    const auto r_exp = RunGpm(exp, dir.Path(), kEnv);
    INFO(r_exp.err);
    REQUIRE(r_exp.code == 0);
    const std::string id = RunIdOf(r_exp.out);
    const int lines = gpm::testing::RunFakeBatch(dir / "requests.jsonl", dir / "results.jsonl", GridAnswers,
                                                 BatchOutputShape::VllmWithoutStatus);
    const auto r_imp = RunGpm({"batch", "import", "--run", id, "--store", dir / "batch.sqlite", dir / "results.jsonl"},
                              dir.Path(), kEnv);
    INFO(r_imp.err);
    REQUIRE(r_imp.code == 0);
    CHECK(r_imp.out.find("imported " + std::to_string(lines) + " items") != std::string::npos);

    ExperimentStore a(dir / "live.sqlite"), b(dir / "batch.sqlite");
    const auto live_results = a.Results(a.FindRun("last")->id);
    const auto batch_results = b.Results(id);
    REQUIRE(static_cast<int>(live_results.size()) == lines);
    REQUIRE(batch_results.size() == live_results.size());
    int differ = 0;
    for (size_t i = 0; i < live_results.size(); ++i) differ += Comparable(batch_results[i]) != Comparable(live_results[i]);
    CHECK(differ == 0);
    // Summarised: the finished batch run prints the live run's table, asking nothing.
    const int calls = server.CompletionCalls();
    const auto summary = RunGpm({"eval", "arc", "--resume", id, "--store", dir / "batch.sqlite", "--quiet", "--out",
                                 dir / "batch.jsonl"},
                                dir.Path(), kEnv);
    CHECK(summary.code == 0);
    CHECK(server.CompletionCalls() == calls);
    CHECK_FALSE(TableOf(r_live.out).empty());
    CHECK(TableOf(summary.out) == TableOf(r_live.out));
    // The per-task lines too, but for the latency (a batch has none of its own).
    const auto without_latency = [](const std::string& text) {
        std::vector<json> tasks;
        for (const std::string& line : Lines(text)) {
            json task = json::parse(line);
            for (json& test : task.at("tests")) test.erase("latency_ms");
            tasks.push_back(task);
        }
        return tasks;
    };
    CHECK(without_latency(ReadText(dir / "batch.jsonl")) == without_latency(ReadText(dir / "live.jsonl")));
}

namespace {

// PCFG: the prompt's last input as the answer (right where the program is the identity).
FakeAnswer IdentityAnswers(const json& body, bool chat) {
    FakeAnswer a = GridAnswers(body, chat);
    const std::string prompt = PromptOf(body);
    const std::string last = prompt.substr(prompt.rfind(';') + 1);
    a.body["choices"][0]["text"] = last.substr(0, last.find(','));
    return a;
}

}  // namespace

TEST_CASE("batch: a PCFG run exported, run by a fake run-batch (llama.cpp: a line per sample), imported equals the live run") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server(gpm::testing::ServerShape::LlamaCpp);
    ServeAnswers(server, IdentityAnswers);
    const std::vector<std::string> grid{"--k", "2,4", "--w", "1", "--runs", "4", "--model", "openai:test-model",
                                        "--base-url", server.BaseUrl(), "--server", "llamacpp", "--quiet"};
    auto live = std::vector<std::string>{"eval", "pcfg"};
    live.insert(live.end(), grid.begin(), grid.end());
    live.push_back("--store");
    live.push_back(dir / "live.sqlite");
    const auto r_live = RunGpm(live, dir.Path(), kEnv);
    INFO(r_live.err);
    REQUIRE(r_live.code == 0);
    auto exp = std::vector<std::string>{"batch", "export", "pcfg"};
    exp.insert(exp.end(), grid.begin(), grid.end());
    for (const std::string& a : std::vector<std::string>{"--store", dir / "batch.sqlite", "--out", dir / "p.jsonl"}) exp.push_back(a);
    const auto r_exp = RunGpm(exp, dir.Path(), kEnv);
    INFO(r_exp.err);
    REQUIRE(r_exp.code == 0);
    const std::string id = RunIdOf(r_exp.out);
    CHECK(gpm::testing::RunFakeBatch(dir / "p.jsonl", dir / "r.jsonl", IdentityAnswers) == 8);
    const auto r_imp = RunGpm({"batch", "import", "--run", id, "--store", dir / "batch.sqlite", dir / "r.jsonl"},
                              dir.Path(), kEnv);
    INFO(r_imp.err);
    REQUIRE(r_imp.code == 0);
    ExperimentStore a(dir / "live.sqlite"), b(dir / "batch.sqlite");
    const auto live_results = a.Results(a.FindRun("last")->id);
    const auto batch_results = b.Results(id);
    REQUIRE(live_results.size() == 8);
    REQUIRE(batch_results.size() == 8);
    int solved = 0;
    for (size_t i = 0; i < live_results.size(); ++i) {
        CHECK(Comparable(batch_results[i]) == Comparable(live_results[i]));
        solved += live_results[i].correct.value_or(false);
    }
    CHECK(solved > 0);  // some answers right, so scoring is compared too
}

TEST_CASE("batch import: an answer to another request than the item makes now stays pending; a file gone is said") {
    // As after an upgrade that writes prompts differently: the request file says what
    // was asked. Before: the answer was stored under the prompt the program makes now.
    TempDir dir;
    const std::vector<std::string> exp{"batch", "export", "pcfg", "--k", "2", "--w", "1", "--runs", "3", "--model",
                                       "openai:m", "--base-url", "http://127.0.0.1:9/v1", "--server", "vllm",
                                       "--store", dir / "s.sqlite", "--out", "p.jsonl", "--quiet"};
    // Exported with a path relative to the folder it ran in (the child's is ours).
    const std::filesystem::path here = std::filesystem::current_path();
    std::filesystem::current_path(dir.Path());
    const auto r_exp = RunGpm(exp, dir.Path(), kEnv);
    std::filesystem::current_path(here);
    REQUIRE_MESSAGE(r_exp.code == 0, r_exp.err);
    const std::string id = RunIdOf(r_exp.out);
    REQUIRE(gpm::testing::RunFakeBatch(dir / "p.jsonl", dir / "r.jsonl", IdentityAnswers) == 3);
    // The first request's prompt as an older program wrote it.
    std::vector<std::string> lines = Lines(ReadText(dir / "p.jsonl"));
    json first = json::parse(lines[0]);
    first["body"]["prompt"] = first["body"]["prompt"].get<std::string>() + " ";
    lines[0] = first.dump();
    std::string text;
    for (const std::string& l : lines) text += l + "\n";
    WriteText(dir / "p.jsonl", text);
    // Imported from another folder: the store names the request file by its whole path.
    const auto r_imp = RunGpm({"batch", "import", "--run", id, "--store", dir / "s.sqlite", dir / "r.jsonl"},
                              dir.Path(), kEnv);
    CAPTURE(r_imp.out);
    CAPTURE(r_imp.err);
    REQUIRE(r_imp.code == 0);
    CHECK(r_imp.out.find("imported 2 items (2 answers, 0 model errors)   already present 0   pending 1") != std::string::npos);
    CHECK(r_imp.out.find("asked with other prompts 1 (") != std::string::npos);
    ExperimentStore store(dir / "s.sqlite");
    CHECK(store.Results(id).size() == 2);

    // The request file gone: the answers cannot be checked, and the import says so.
    std::filesystem::remove(dir / "p.jsonl");
    const auto r_gone = RunGpm({"batch", "import", "--run", id, "--store", dir / "s.sqlite", dir / "r.jsonl"},
                               dir.Path(), kEnv);
    CAPTURE(r_gone.err);
    CHECK(r_gone.code == 0);
    CHECK(r_gone.err.find("warning: cannot check the answers against their requests: ") != std::string::npos);
    CHECK(r_gone.err.find("p.jsonl") != std::string::npos);
}

TEST_CASE("batch export --resume: a file never submitted is replaced, and submit leaves it out") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    const std::string store_path = dir / "store.sqlite";
    const auto first = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model",
                               "openai:test-model", "--base-url", server.BaseUrl(), "--server", "openai", "--store",
                               store_path, "--out", dir / "a.jsonl"},
                              dir.Path(), kEnv);
    REQUIRE(first.code == 0);
    const std::string id = RunIdOf(first.out);
    const auto again = RunGpm({"batch", "export", "arc", "--resume", id, "--store", store_path, "--out", dir / "b.jsonl"},
                              dir.Path(), kEnv);
    INFO(again.err);
    REQUIRE(again.code == 0);
    CHECK(again.out.find("part 1 (" + dir / "a.jsonl" + ") is replaced") != std::string::npos);
    const auto sub = RunGpm({"batch", "submit", "--run", id, "--base-url", server.BaseUrl(), "--store", store_path},
                            dir.Path(), kEnv);
    CHECK(sub.code == 0);
    int created = 0;
    for (const auto& request : server.Received()) created += request.method == "POST" && request.path == "/v1/batches";
    CHECK(created == 1);
    ExperimentStore store(store_path);
    const auto batches = store.Batches(id);
    REQUIRE(batches.size() == 2);
    CHECK(batches[0].status == "superseded");
    CHECK(batches[0].batch_id.empty());
    CHECK(batches[1].file == dir / "b.jsonl");
    CHECK_FALSE(batches[1].batch_id.empty());
}

TEST_CASE("batch export: more than 50,000 lines go into files of at most 50,000, each recorded with the run") {
    TempDir dir;
    const std::string store_path = dir / "store.sqlite";
    const auto r = RunGpm({"batch", "export", "pcfg", "--k", "8", "--w", "3", "--runs", "50001", "--model",
                           "openai:test-model", "--base-url", "http://127.0.0.1:9/v1", "--server", "vllm", "--store",
                           store_path, "--out", dir / "big.jsonl"},
                          dir.Path(), kEnv);
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.out.find("lines: 50000 in " + dir / "big-1.jsonl") != std::string::npos);
    CHECK(r.out.find("lines: 1 in " + dir / "big-2.jsonl") != std::string::npos);
    CHECK(r.out.find("in 2 files (at most 50000 lines and 200 MB a file)") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "big.jsonl"));
    CHECK(Lines(ReadText(dir / "big-2.jsonl")).size() == 1);
    ExperimentStore store(store_path);
    const auto batches = store.Batches(RunIdOf(r.out));
    REQUIRE(batches.size() == 2);
    CHECK(batches[0].lines == 50000);
    CHECK(batches[1].part == 1);
}

namespace {

// Series answers that depend on the prompt and the trial's seed: 40 steps of numbers,
// now and then a malformed one or a short answer, so decoding and DTW are compared too.
FakeAnswer SeriesAnswers(const json& body, bool chat) {
    std::uint64_t h = StableHash64(PromptOf(body) + "/" + std::to_string(body.value("seed", 0)));
    const int steps = h % 5 == 0 ? 25 : 40;
    std::string text;
    for (int i = 0; i < steps; ++i) {
        h = h * 6364136223846793005ull + 1442695040888963407ull;
        text += (h >> 60) == 3 ? "x9," : std::to_string((h >> 33) % 101) + ",";
    }
    json choice = {{"index", 0}, {"finish_reason", "stop"}};
    if (chat) choice["message"] = {{"role", "assistant"}, {"content", text}};
    else choice["text"] = text;
    return {200,
            {{"id", "cmpl-s"},
             {"object", chat ? "chat.completion" : "text_completion"},
             {"choices", json::array({choice})},
             {"usage", {{"prompt_tokens", 120}, {"completion_tokens", steps * 2}, {"total_tokens", 120 + steps * 2}}}}};
}

}  // namespace

TEST_CASE("batch: a sinusoid run exported, run by a fake run-batch, imported equals the live run and its table") {
    TempDir dir;
    gpm::testing::FakeOpenAiServer server;
    ServeAnswers(server, SeriesAnswers);
    const std::vector<std::string> options{"--family", "sin,decay", "--periods", "3,5", "--trials", "3", "--seed", "7",
                                           "--temperature", "0.5", "--model", "openai:test-model", "--base-url",
                                           server.BaseUrl(), "--server", "vllm", "--quiet"};
    auto live = std::vector<std::string>{"eval", "sinusoid"};
    live.insert(live.end(), options.begin(), options.end());
    for (const std::string& a : std::vector<std::string>{"--store", dir / "live.sqlite"}) live.push_back(a);
    const auto r_live = RunGpm(live, dir.Path(), kEnv);
    INFO(r_live.err);
    REQUIRE(r_live.code == 0);
    auto exp = std::vector<std::string>{"batch", "export", "sinusoid"};
    exp.insert(exp.end(), options.begin(), options.end());
    for (const std::string& a : std::vector<std::string>{"--store", dir / "batch.sqlite", "--out", dir / "s.jsonl"})
        exp.push_back(a);
    const auto r_exp = RunGpm(exp, dir.Path(), kEnv);
    INFO(r_exp.err);
    REQUIRE(r_exp.code == 0);
    const std::string id = RunIdOf(r_exp.out);
    // 2 families x 2 periods x 3 trials; each line is the request the live client sent.
    CHECK(gpm::testing::RunFakeBatch(dir / "s.jsonl", dir / "r.jsonl", SeriesAnswers) == 12);
    for (const std::string& line : Lines(ReadText(dir / "s.jsonl"))) {
        const json request = json::parse(line);
        CHECK(request.at("url") == "/v1/completions");
        CHECK(request.at("body").at("temperature") == 0.5);
    }
    const auto r_imp = RunGpm({"batch", "import", "--run", id, "--store", dir / "batch.sqlite", dir / "r.jsonl"},
                              dir.Path(), kEnv);
    INFO(r_imp.err);
    REQUIRE(r_imp.code == 0);
    {
        ExperimentStore a(dir / "live.sqlite"), b(dir / "batch.sqlite");
        const auto live_results = a.Results(a.FindRun("last")->id);
        const auto batch_results = b.Results(id);
        REQUIRE(live_results.size() == 12);
        REQUIRE(batch_results.size() == 12);
        int undecoded = 0;
        for (size_t i = 0; i < live_results.size(); ++i) {
            CHECK(Comparable(batch_results[i]) == Comparable(live_results[i]));
            CHECK(batch_results[i].score.has_value());
            undecoded += !live_results[i].decode_error.empty();
        }
        CHECK(undecoded > 0);  // some answers short or malformed, so the decoder is compared too
        CHECK(b.FindRun(id)->status == kRunFinished);
    }
    // The imported run's table, printed by a resume that has nothing left to ask.
    server.SetBehaviour([](int, const httplib::Request&, httplib::Response& response) { response.status = 500; });
    const auto r_table = RunGpm({"eval", "sinusoid", "--quiet", "--store", dir / "batch.sqlite", "--resume", id},
                                dir.Path(), kEnv);
    INFO(r_table.err);
    REQUIRE(r_table.code == 0);
    const auto rows = [](const std::string& out) {
        std::vector<std::string> kept;
        for (const std::string& line : Lines(out))
            if (line.rfind("openai:test-model", 0) == 0) kept.push_back(line);
        return kept;
    };
    CHECK(rows(r_table.out).size() == 4);
    CHECK(rows(r_table.out) == rows(r_live.out));

    // A trial stored with another prompt (as an older program wrote it): batch export
    // --resume drops it and writes its line again, as the live resume asks it again.
    {
        ExperimentStore b(dir / "batch.sqlite");
        ResultRecord r = b.Results(id).front();
        REQUIRE(b.DeleteResults(id, {r.item_key}) == 1);
        r.prompt_hash = "0000";
        REQUIRE(b.InsertResult(r));
    }
    const auto r_again = RunGpm({"batch", "export", "sinusoid", "--resume", id, "--no-cache", "--quiet", "--store",
                                 dir / "batch.sqlite", "--out", dir / "again.jsonl"},
                                dir.Path(), kEnv);
    CAPTURE(r_again.err);
    REQUIRE(r_again.code == 0);
    CHECK(r_again.err.find("1 stored trials were asked with other prompts than this program writes") != std::string::npos);
    CHECK(Lines(ReadText(dir / "again.jsonl")).size() == 1);
}
