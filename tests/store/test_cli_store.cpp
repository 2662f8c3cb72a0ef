// `gpm eval arc` and `gpm runs` as a user runs them: the run id first, the store,
// resume after SIGKILL and Ctrl+C, exports, and exit code 2 for bad values.
#include <doctest/doctest.h>

#include <set>

#include <sqlite3.h>

#include "app/store/experiment_store.h"
#include "app/sources/tokenizer_source.h"
#include "store_test_support.h"
#include "tests/skip.h"

using namespace gpm;
using gpm::test::Child;
using gpm::test::RunGpm;
using gpm::test::RunIdOf;
using gpm::test::TempDir;

namespace {

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

// Results of a run with what must not depend on interruptions (no latency, no cached flag).
std::vector<std::string> Comparable(ExperimentStore& store, const std::string& run_id) {
    std::vector<std::string> out;
    for (const auto& r : store.Results(run_id)) {
        out.push_back(r.item_key + "|" + r.prompt_hash + "|" + std::to_string(r.seed) + "|" + r.completion + "|" +
                      r.answer + "|" + (r.correct ? (*r.correct ? "1" : "0") : "-") + "|" + r.error + "|" +
                      r.decode_error);
    }
    return out;
}

std::vector<std::string> JsonlWithoutLatency(const std::string& text) {
    std::vector<std::string> lines;
    size_t start = 0;
    while (start < text.size()) {
        const size_t end = text.find('\n', start);
        nlohmann::json line = nlohmann::json::parse(text.substr(start, end - start));
        for (auto& test : line["tests"]) test.erase("latency_ms");
        lines.push_back(line.dump());
        start = end == std::string::npos ? text.size() : end + 1;
    }
    return lines;
}

// Waits until the child has printed its run id and stored at least `target` items,
// then sends `signal`. Returns how many were stored when the signal went.
int SignalAfter(Child& child, const std::string& store_path, int target, int signal) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    std::string run_id;
    while (run_id.empty()) {
        REQUIRE(child.Running());
        REQUIRE(std::chrono::steady_clock::now() < deadline);
        const std::string out = child.Stdout();
        if (out.find('\n') != std::string::npos)
            run_id = RunIdOf(out);
        else
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ExperimentStore store(store_path);
    for (;;) {
        const int done = store.Stats(run_id).done;
        if (done >= target) {
            child.Signal(signal);
            return done;
        }
        REQUIRE_MESSAGE(child.Running(), "the sweep ended before the chosen point");
        REQUIRE(std::chrono::steady_clock::now() < deadline);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

}  // namespace

TEST_CASE("eval arc: the run id comes first, the run is stored, runs list and export show it") {
    TempDir dir;
    const std::string store = dir / "s.sqlite";
    const std::string jsonl = dir / "demo.jsonl";
    auto r = RunGpm({"eval", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--store", store, "--out", jsonl, "--quiet"},
                    dir.Path());
    REQUIRE(r.code == 0);
    const std::string id = RunIdOf(r.out);
    CHECK(r.out.find("tasks solved") != std::string::npos);
    // mirror_symmetric is solved; gravity_no_answer has no known output, so it is in
    // neither count (it is "unscored", not wrong): 6 scored tasks, 7 scored test inputs.
    CHECK(r.out.find("    1 / 6     ( 16.7%)       1 / 7") != std::string::npos);
    CHECK(r.out.find("unscored test inputs 1") != std::string::npos);
    CHECK(r.out.find("stored: run " + id + " (finished") != std::string::npos);
    CHECK(r.out.find(store) != std::string::npos);
    CHECK(gpm::test::LineCount(gpm::test::ReadText(jsonl)) == 7);

    // The same settings again: a new run, every item from the cache.
    r = RunGpm({"eval", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--store", store, "--out", jsonl, "--quiet"},
               dir.Path());
    REQUIRE(r.code == 0);
    const std::string second = RunIdOf(r.out);
    CHECK(second != id);
    CHECK(r.out.find("from the cache") != std::string::npos);
    // --no-cache: asked again.
    r = RunGpm({"eval", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--store", store, "--out", jsonl, "--quiet",
                "--no-cache"},
               dir.Path());
    REQUIRE(r.code == 0);
    CHECK(r.out.find("from the cache") == std::string::npos);

    r = RunGpm({"runs", "list", "--store", store}, dir.Path());
    REQUIRE(r.code == 0);
    CHECK(r.out.find("done/total") != std::string::npos);
    CHECK(r.out.find(id) != std::string::npos);
    CHECK(r.out.find("builtin:identity") != std::string::npos);
    CHECK(r.out.find("finished") != std::string::npos);
    CHECK(gpm::test::LineCount(r.out) == 4);
    CHECK(r.out.find(second) < r.out.find(id));  // newest first

    ExperimentStore opened(store);
    const int items = opened.FindRun(id)->item_count;
    r = RunGpm({"runs", "export", id, "--store", store}, dir.Path());
    REQUIRE(r.code == 0);
    CHECK(gpm::test::LineCount(r.out) == items);
    const auto first_line = nlohmann::json::parse(FirstLine(r.out));
    CHECK(first_line["run"] == id);
    CHECK(first_line["model"] == "builtin:identity");
    CHECK(first_line["prompt_hash"].get<std::string>().size() == 16);
    CHECK(first_line.contains("answer"));

    const std::string csv = dir / "export.csv";
    r = RunGpm({"runs", "export", "last", "--format", "csv", "--out", csv, "--store", store}, dir.Path());
    REQUIRE(r.code == 0);
    const std::string text = gpm::test::ReadText(csv);
    CHECK(text.rfind("run,item,split,task,test,", 0) == 0);
    CHECK(text.find("\r\n") != std::string::npos);
    // A completion holds newlines and commas: quoted.
    CHECK(text.find(",\"") != std::string::npos);

    // The default store comes from GPM_STORE.
    r = RunGpm({"runs", "list"}, dir.Path(), {{"GPM_STORE", store}});
    CHECK(r.out.find(id) != std::string::npos);
}

TEST_CASE("eval arc: SIGKILL at random points loses no result and stores none twice") {
    TempDir dir;
    const std::string tasks = dir / "tasks";
    gpm::test::WriteGeneratedArcTasks(tasks, 400, 2026);

    // The uninterrupted run.
    const std::string reference_store = dir / "reference.sqlite";
    const std::string reference_jsonl = dir / "reference.jsonl";
    auto r =
        RunGpm({"eval", "arc", "--arc-dir", tasks, "--store", reference_store, "--out", reference_jsonl, "--quiet"},
               dir.Path());
    REQUIRE(r.code == 0);
    const std::string reference_id = RunIdOf(r.out);
    ExperimentStore reference(reference_store);
    const int total = reference.FindRun(reference_id)->item_count;
    REQUIRE(total > 400);
    REQUIRE(reference.Stats(reference_id).done == total);

    // The same run killed twice, at seeded points, and resumed each time.
    const std::string store_path = dir / "killed.sqlite";
    const std::string jsonl = dir / "killed.jsonl";
    const std::map<std::string, std::string> slow{{"GPM_TEST_MODEL_DELAY_MS", "3"},
                                                  {"GPM_STORE", dir / "unused.sqlite"}};
    Rng rng(20261214);
    const int first_target = rng.Between(20, total / 2);
    const int second_target = rng.Between(total / 2 + 10, total - 20);
    CAPTURE(first_target);
    CAPTURE(second_target);
    std::string id;
    {
        Child child(
            {"eval", "arc", "--arc-dir", tasks, "--store", store_path, "--out", jsonl, "--quiet", "--concurrency", "2"},
            slow, dir.Path(), "killed1");
        SignalAfter(child, store_path, first_target, SIGKILL);
        CHECK(child.Wait() == 128 + SIGKILL);
        id = RunIdOf(child.Stdout());
    }
    {
        ExperimentStore store(store_path);
        CHECK(store.FindRun(id)->status == kRunRunning);  // nobody could mark it
        CHECK(store.Stats(id).done >= first_target);
        CHECK(store.Stats(id).done < total);
    }
    {
        Child child(
            {"eval", "arc", "--resume", "last", "--store", store_path, "--out", jsonl, "--quiet", "--concurrency", "2"},
            slow, dir.Path(), "killed2");
        SignalAfter(child, store_path, second_target, SIGKILL);
        CHECK(child.Wait() == 128 + SIGKILL);
        CHECK(RunIdOf(child.Stdout()) == id);
    }
    r = RunGpm({"eval", "arc", "--resume", id, "--store", store_path, "--out", jsonl, "--quiet"}, dir.Path());
    REQUIRE(r.code == 0);
    CHECK(RunIdOf(r.out) == id);
    CHECK(r.out.find("from earlier attempts") != std::string::npos);

    ExperimentStore store(store_path);
    CHECK(store.FindRun(id)->status == kRunFinished);
    const auto keys = store.ResultKeys(id);
    CHECK(static_cast<int>(keys.size()) == total);
    CHECK(std::set<std::string>(keys.begin(), keys.end()).size() == keys.size());
    CHECK(Comparable(store, id) == Comparable(reference, reference_id));
    CHECK(JsonlWithoutLatency(gpm::test::ReadText(jsonl)) == JsonlWithoutLatency(gpm::test::ReadText(reference_jsonl)));
    // The same table as the uninterrupted run.
    const auto table = [](const std::string& out) {
        const size_t from = out.find("split ");
        return out.substr(from, out.find("\n\n", from) - from);
    };
    auto reference_again = RunGpm(
        {"eval", "arc", "--resume", reference_id, "--store", reference_store, "--out", dir / "again.jsonl", "--quiet"},
        dir.Path());
    CHECK(table(r.out) == table(reference_again.out));
}

TEST_CASE("eval arc: Ctrl+C stores what finished, marks the run cancelled, exits 130; resume completes it") {
    TempDir dir;
    const std::string tasks = dir / "tasks";
    gpm::test::WriteGeneratedArcTasks(tasks, 60, 7);
    const std::string store_path = dir / "s.sqlite";
    Child child({"eval", "arc", "--arc-dir", tasks, "--store", store_path, "--out", dir / "x.jsonl"},
                {{"GPM_TEST_MODEL_DELAY_MS", "5"}}, dir.Path(), "interrupted");
    const int stored = SignalAfter(child, store_path, 10, SIGINT);
    CHECK(child.Wait() == 130);
    const std::string out = child.Stdout();
    const std::string id = RunIdOf(out);
    CHECK(out.find("cancelled after") != std::string::npos);
    CHECK(out.find("--resume " + id) != std::string::npos);
    CHECK(out.find("tasks solved") != std::string::npos);  // the partial summary
    {
        ExperimentStore store(store_path);
        CHECK(store.FindRun(id)->status == kRunCancelled);
        CHECK(store.Stats(id).done >= stored);
    }
    auto r = RunGpm({"eval", "arc", "--resume", "last", "--store", store_path, "--out", dir / "x.jsonl", "--quiet"},
                    dir.Path());
    CHECK(r.code == 0);
    ExperimentStore store(store_path);
    CHECK(store.FindRun(id)->status == kRunFinished);
    CHECK(store.Stats(id).done == store.FindRun(id)->item_count);
}

TEST_CASE("eval arc and runs: bad values give one line on stderr and exit code 2") {
    TempDir dir;
    const std::string store = dir / "s.sqlite";
    const std::string demo = gpm::test::DemoArcDir();
    auto r =
        RunGpm({"eval", "arc", "--arc-dir", demo, "--store", store, "--out", dir / "x.jsonl", "--quiet"}, dir.Path());
    REQUIRE(r.code == 0);
    const std::string id = RunIdOf(r.out);
    const std::string empty_store = dir / "empty.sqlite";
    { ExperimentStore create(empty_store); }

    const std::vector<std::vector<std::string>> cases = {
        {"eval", "arc", "--concurrency", "0"},
        {"eval", "arc", "--concurrency", "many"},
        {"eval", "arc", "--endpoint", "rest"},
        {"eval", "arc", "--model", "nosuch"},
        {"eval", "arc", "--model", "openai:"},
        {"eval", "arc", "--top-p", "1.5"},
        {"eval", "arc", "--samples", "0"},
        {"eval", "arc", "--resume", ""},
        {"eval", "arc", "--resume", "20000101-000000-0000", "--store", store},
        {"eval", "arc", "--resume", "last", "--store", empty_store},
        {"eval", "arc", "--resume", id, "--store", store, "--model", "openai:gpt-test"},
        {"eval", "arc", "--resume", id, "--store", store, "--format", "dense"},
        {"eval", "arc", "--resume", id, "--store", store, "--temperature", "0.5"},
        {"eval", "arc", "--arc-dir", demo, "--store", "/proc/no/such/store.sqlite"},
        {"eval", "arc", "--arc-dir", dir / "missing"},
        {"runs"},
        {"runs", "export"},
        {"runs", "export", "nosuch", "--store", store},
        {"runs", "export", "last", "--store", empty_store},
        {"runs", "export", "last", "--format", "xml", "--store", store},
        {"runs", "export", "last", "--store", dir / "absent.sqlite"},
        {"runs", "list", "--limit", "0"},
    };
    for (const auto& args : cases) {
        std::string line;
        for (const auto& a : args) line += a + " ";
        CAPTURE(line);
        r = RunGpm(args, dir.Path());
        CHECK(r.code == 2);
        CHECK(gpm::test::LineCount(r.err) == 1);
    }
    // Repeating the run's own settings with --resume is fine.
    r = RunGpm({"eval", "arc", "--resume", id, "--store", store, "--arc-dir", demo, "--model", "builtin:identity",
                "--format", "listing", "--out", dir / "x.jsonl", "--quiet"},
               dir.Path());
    CHECK(r.code == 0);
    // No run was stored for any refused command.
    ExperimentStore opened(store);
    CHECK(opened.ListRuns().size() == 1);
}

TEST_CASE("outputs never clobber inputs: --out naming the store, its -wal, a task file or the task folder exits 2") {
    TempDir dir;
    const std::string store = dir / "s.sqlite";
    const std::string demo = gpm::test::DemoArcDir();
    auto r = RunGpm({"eval", "arc", "--arc-dir", demo, "--store", store, "--out", dir / "x.jsonl", "--quiet"}, dir.Path());
    REQUIRE(r.code == 0);
    const std::string task = dir / "t.json";
    std::filesystem::copy_file(std::filesystem::path(demo) / "corners.json", task);
    const std::string task_text = gpm::test::ReadText(task);
    std::filesystem::create_symlink(store, dir / "link.sqlite");
    const std::string folder = dir / "tasks";
    std::filesystem::create_directories(folder);
    std::filesystem::copy_file(task, std::filesystem::path(folder) / "a.json");

    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"runs", "export", "last", "--store", store, "--out", store},
         "gpm runs export: --out: " + store + " is the experiment store; choose another file"},
        {{"runs", "export", "last", "--store", store, "--out", dir / "link.sqlite"},
         "gpm runs export: --out: " + (dir / "link.sqlite") + " is the experiment store; choose another file"},
        {{"eval", "arc", "--arc-dir", demo, "--store", store, "--out", store},
         "gpm eval arc: --out: " + store + " is the experiment store; choose another file"},
        {{"eval", "arc", "--arc-dir", demo, "--store", store, "--out", store + "-wal"},
         "gpm eval arc: --out: " + store + "-wal is the experiment store's wal file (writing it would corrupt the "
                                           "store); choose another file"},
        {{"eval", "arc", "--arc-dir", task, "--store", store, "--out", task},
         "gpm eval arc: --out: " + task + " is an input of this command; choose another file"},
        {{"eval", "arc", "--arc-dir", folder, "--store", store, "--out", folder},
         "gpm eval arc: --out: " + folder + " is the folder being read; choose another place"},
        {{"eval", "arc", "--arc-dir", folder, "--store", store, "--out", folder + "/b.json"},
         "gpm eval arc: --out: " + folder + "/b.json is inside the folder being read (" + folder +
             ") and would be read as an input; choose another place"},
        {{"tour", "--arc-dir", folder, "--out", folder},
         "gpm tour: --out: " + folder + " is the folder being read; choose another place"},
    };
    for (const auto& [args, message] : cases) {
        CAPTURE(message);
        r = RunGpm(args, dir.Path());
        CHECK(r.code == 2);
        CHECK(r.err == message + "\n");
    }
    // Nothing was overwritten, and no run was stored for a refused command.
    CHECK(gpm::test::ReadText(task) == task_text);
    ExperimentStore opened(store);
    REQUIRE(opened.ListRuns().size() == 1);
    CHECK(opened.Results(opened.ListRuns()[0].run.id).size() > 0);
}

TEST_CASE("eval arc --context: prompts that leave too little room are reported as over context, not sent") {
    if (!gpm::AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", gpm::TokenizerInstallHint());
    TempDir dir;
    const std::string store_path = dir / "store.sqlite";
    // The demo prompts take 174..254 p50k tokens (gpm stats arc): some fit 300 - 100, some do not.
    auto r = RunGpm({"eval", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--store", store_path, "--out", dir / "o.jsonl",
                     "--quiet", "--context", "300", "--reserve", "100", "--encoding", "p50k_base"},
                    dir.Path());
    INFO(r.err);
    REQUIRE(r.code == 0);
    const size_t at = r.out.find("over context ");
    REQUIRE(at != std::string::npos);
    const int reported = std::stoi(r.out.substr(at + 13));
    ExperimentStore store(store_path);
    int refused = 0;
    for (const auto& result : store.Results(RunIdOf(r.out))) {
        if (result.finish_reason != "over_context") continue;
        ++refused;
        CHECK(result.error.find("prompt tokens + 100 for the answer > 300") != std::string::npos);
        CHECK(result.completion.empty());
    }
    CHECK(reported == refused);
    CHECK(refused > 0);
    CHECK(refused < 8);
    CHECK(r.out.find("model errors 0") != std::string::npos);  // refusals are not model errors

    r = RunGpm({"eval", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--store", store_path, "--context", "300",
                "--encoding", "no_such_encoding"},
               dir.Path());
    CHECK(r.code == 2);
    CHECK(gpm::test::LineCount(r.err) == 1);
    CHECK(r.err.find("no_such_encoding") != std::string::npos);
}

TEST_CASE("runs delete: the run and its results go; last and unknown ids exit 2") {
    TempDir dir;
    const std::string store_path = dir / "s.sqlite";
    const auto first = RunGpm({"eval", "arc", "--store", store_path, "--quiet", "--out", dir / "a.jsonl"}, dir.Path());
    const auto second = RunGpm({"eval", "arc", "--store", store_path, "--quiet", "--out", dir / "b.jsonl"}, dir.Path());
    REQUIRE(first.code == 0);
    REQUIRE(second.code == 0);
    const std::string id = RunIdOf(first.out);
    const auto r = RunGpm({"runs", "delete", id, "--store", store_path}, dir.Path());
    CHECK(r.code == 0);
    CHECK(r.out.find("deleted run " + id) != std::string::npos);
    {
        ExperimentStore store(store_path);
        CHECK_FALSE(store.FindRun(id).has_value());
        CHECK(store.Results(id).empty());
        CHECK(store.FindRun(RunIdOf(second.out)).has_value());
    }
    for (const std::string& bad : {std::string("last"), id, std::string("20990101-000000-0000")}) {
        const auto b = RunGpm({"runs", "delete", bad, "--store", store_path}, dir.Path());
        CAPTURE(b.err);
        CHECK(b.code == 2);
        CHECK(gpm::test::LineCount(b.err) == 1);
    }
}

TEST_CASE("runs list and export only read: they work while another process holds the store's write lock") {
    TempDir dir;
    const std::string store_path = dir / "s.sqlite";
    REQUIRE(RunGpm({"eval", "arc", "--store", store_path, "--quiet", "--out", dir / "a.jsonl"}, dir.Path()).code == 0);
    // A writer mid-transaction (as a sweep, or a store that cannot take writes): a
    // read-write open would wait for it and then fail with "database is locked".
    sqlite3* writer = nullptr;
    REQUIRE(sqlite3_open(store_path.c_str(), &writer) == SQLITE_OK);
    REQUIRE(sqlite3_exec(writer, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr) == SQLITE_OK);
    const auto list = RunGpm({"runs", "list", "--store", store_path}, dir.Path());
    CHECK(list.code == 0);
    CHECK(list.out.find("arc") != std::string::npos);
    const auto exported = RunGpm({"runs", "export", "last", "--store", store_path}, dir.Path());
    CHECK(exported.code == 0);
    CHECK(exported.out.find("\"run\":") != std::string::npos);
    sqlite3_exec(writer, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_close(writer);
}

TEST_CASE("a store that cannot be opened exits 2 when the user named it, in every command") {
    TempDir dir;
    const std::string not_a_store = dir / "notes.sqlite";
    {
        std::ofstream out(not_a_store);
        out << "this is not a database, just text that is long enough to have a header page";
    }
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"runs", "list", "--store", not_a_store},
          {"runs", "export", "last", "--store", not_a_store},
          {"runs", "delete", "last", "--store", not_a_store},
          {"eval", "arc", "--quiet", "--store", not_a_store, "--out", dir / "x.jsonl"}}) {
        std::string joined;
        for (const auto& a : args) joined += a + " ";
        CAPTURE(joined);
        const auto r = RunGpm(args, dir.Path());
        CHECK(r.code == 2);
        CHECK(gpm::test::LineCount(r.err) == 1);
    }
}

TEST_CASE("eval arc --resume after the task files changed: a changed task is scored again, a deleted one dropped") {
    TempDir dir;
    const std::string tasks = dir / "tasks";
    gpm::test::WriteGeneratedArcTasks(tasks, 4, 11);
    const std::string store_path = dir / "s.sqlite";
    auto first = RunGpm({"eval", "arc", "--arc-dir", tasks, "--store", store_path, "--out", dir / "a.jsonl", "--quiet"},
                        dir.Path());
    REQUIRE(first.code == 0);
    const std::string id = RunIdOf(first.out);
    // builtin:identity answers with the test input: make that the expected output of
    // gen0000, so its stale score (wrong) and the new one (right) differ.
    const std::string changed = tasks + "/gen0000.json";
    nlohmann::json task = nlohmann::json::parse(gpm::test::ReadText(changed));
    for (auto& test : task["test"]) test["output"] = test["input"];
    auto& cell = task["train"][0]["output"][0][0];
    cell = (cell.get<int>() + 1) % 10;  // changed for sure, whatever the outputs were
    gpm::test::WriteText(changed, task.dump());
    std::filesystem::remove(tasks + "/gen0001.json");

    auto resumed = RunGpm({"eval", "arc", "--resume", id, "--store", store_path, "--out", dir / "b.jsonl", "--quiet"},
                          dir.Path());
    CAPTURE(resumed.err);
    CHECK(resumed.code == 0);
    CHECK(resumed.err.find("1 task changed since the run started (gen0000): their stored results are dropped and they "
                           "are run and scored again") != std::string::npos);
    CHECK(resumed.err.find("1 task is no longer in") != std::string::npos);
    CHECK(resumed.err.find("(gen0001): their results are dropped from the run") != std::string::npos);
    ExperimentStore store(store_path);
    CHECK(store.Stats(id).done == store.FindRun(id)->item_count);  // never "5/4 finished"
    for (const auto& r : store.Results(id)) {
        CHECK(r.task_id != "gen0001");
        CHECK(r.input_hash.size() == 16);
        if (r.task_id == "gen0000") CHECK(r.correct == true);
    }
    const auto exported = RunGpm({"runs", "export", id, "--store", store_path}, dir.Path());
    CHECK(exported.code == 0);
    CHECK(exported.out.find("gen0001") == std::string::npos);
    CHECK(exported.out.find("gen0000") != std::string::npos);
}
