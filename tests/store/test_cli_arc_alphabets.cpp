// `gpm eval arc --alphabets random:N`: one stored run per random alphabet, each
// printed as a single-alphabet run prints, then the mean ± sample sd per split, as
// the paper reports token invariance; bad values exit 2 with one line.
#include <doctest/doctest.h>

#include <filesystem>
#include <chrono>
#include <csignal>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/store/experiment_store.h"
#include "store_test_support.h"
#include "tasks/prompt/alphabet_presets.h"

using namespace gpm;
using gpm::test::LineCount;
using gpm::test::RunGpm;
using gpm::test::TempDir;

namespace {

// The "tasks ..." row of a single run's table: "tasks   5 / 6   ( 83.3%)  5 / 7" (scored only).
std::string TasksRow(const std::string& out, size_t from = 0) {
    const size_t at = out.find("\ntasks ", from);
    REQUIRE_MESSAGE(at != std::string::npos, out);
    return out.substr(at + 1, out.find('\n', at + 1) - at - 1);
}

}  // namespace

TEST_CASE("eval arc --alphabets random:3: a run per alphabet, then mean ± sd per split") {
    TempDir dir;
    const std::string store_path = dir / "s.sqlite";
    const std::vector<std::string> base = {"eval", "arc", "--model", "builtin:induction", "--store", store_path, "--quiet",
                                           "--seed", "4"};
    std::vector<std::string> args = base;
    for (const char* a : {"--alphabets", "random:3", "--out", ""}) args.push_back(a);
    args.back() = dir / "arc.jsonl";
    const gpm::test::RunResult r = RunGpm(args, dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    for (const char* name : {"random:4", "random:5", "random:6"}) {
        CHECK(r.out.find(std::string("== alphabet ") + name) != std::string::npos);
        std::string tag = name;
        tag.erase(tag.find(':'), 1);
        CHECK(std::filesystem::exists(dir / ("arc-" + tag + ".jsonl")));
    }
    CHECK(r.out.find("over 3 random alphabets (random:4 .. random:6): mean ± sample sd, percent") != std::string::npos);

    // Three runs, each with its alphabet's tokens.
    ExperimentStore store(store_path);
    const std::vector<RunListing> runs = store.ListRuns();
    REQUIRE(runs.size() == 3);
    std::set<std::vector<std::string>> alphabets;
    for (const RunListing& run : runs) {
        CHECK(run.run.status == kRunFinished);
        alphabets.insert(nlohmann::json::parse(run.run.alphabet)["tokens"].get<std::vector<std::string>>());
    }
    CHECK(alphabets.count(ParseAlphabetSpec("random:5").Tokens()) == 1);
    CHECK(alphabets.size() == 3);

    // Each alphabet's table is the one --alphabet random:S prints on its own.
    std::vector<std::string> single = base;
    for (const char* a : {"--alphabet", "random:5", "--out", ""}) single.push_back(a);
    single.back() = dir / "one.jsonl";
    const gpm::test::RunResult one = RunGpm(single, dir.Path());
    REQUIRE(one.code == 0);
    CHECK(TasksRow(one.out) == TasksRow(r.out, r.out.find("== alphabet random:5")));
}

TEST_CASE("eval arc --alphabets: bad counts, --resume beside it, or --alphabet with it exit 2") {
    TempDir dir;
    for (const std::vector<std::string>& extra :
         {std::vector<std::string>{"--alphabets", "random:1"}, {"--alphabets", "random:x"}, {"--alphabets", "digits"},
          {"--alphabets", "random:3", "--resume", "last"}, {"--alphabets", "random:3", "--alphabet", "paper"}}) {
        std::vector<std::string> args = {"eval", "arc", "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        const gpm::test::RunResult r = RunGpm(args, dir.Path());
        CAPTURE(r.err);
        CHECK(r.code == 2);
        CHECK(LineCount(r.err) == 1);
    }
}

TEST_CASE("eval arc --alphabet FILE: 11 tokens are refused (one per colour), as scenes refuse them") {
    TempDir dir;
    const std::string file = dir / "eleven.txt";
    {
        std::ofstream out(file);
        for (const char* token : {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k"}) out << token << "\n";
    }
    const gpm::test::RunResult r =
        RunGpm({"eval", "arc", "--quiet", "--alphabet", file, "--store", dir / "s.sqlite"}, dir.Path());
    CHECK(r.code == 2);
    CHECK(r.err == "gpm eval arc: --alphabet " + file + ": an ARC alphabet needs 10 tokens, one per colour, got 11\n");
}

TEST_CASE("eval arc --alphabets random:3: Ctrl+C during the second alphabet exits 130, leaves that run resumable, runs no third") {
    TempDir dir;
    const std::string store_path = dir / "s.sqlite";
    const std::vector<std::string> args = {"eval",   "arc",       "--model", "builtin:identity", "--store", store_path,
                                           "--quiet", "--no-cache", "--seed", "4", "--alphabets", "random:3",
                                           "--out",  dir / "arc.jsonl"};
    gpm::test::Child child(args, {{"GPM_TEST_MODEL_DELAY_MS", "20"}}, dir.Path(), "interrupted");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);  // hang guard
    for (bool sent = false; !sent;) {
        REQUIRE_MESSAGE(child.Running(), "the runs ended before the second alphabet started");
        REQUIRE(std::chrono::steady_clock::now() < deadline);
        {
            ExperimentStore store(store_path);
            const std::vector<RunListing> runs = store.ListRuns();
            if (runs.size() == 2 && runs[0].stats.done >= 1) {
                child.Signal(SIGINT);
                sent = true;
            }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    CHECK(child.Wait() == 130);
    CHECK(child.Stdout().find("the alphabets after random:5 were not run") != std::string::npos);
    CHECK(child.Stdout().find("over 3 random alphabets") == std::string::npos);  // no spread of a partial set
    ExperimentStore store(store_path);
    const std::vector<RunListing> runs = store.ListRuns();  // newest first
    REQUIRE(runs.size() == 2);
    CHECK(runs[0].run.status == kRunCancelled);
    CHECK(runs[1].run.status == kRunFinished);
    CHECK(nlohmann::json::parse(runs[0].run.alphabet)["tokens"].get<std::vector<std::string>>() ==
          ParseAlphabetSpec("random:5").Tokens());
    const gpm::test::RunResult resumed =
        RunGpm({"eval", "arc", "--store", store_path, "--quiet", "--resume", runs[0].run.id, "--out", dir / "r.jsonl"},
               dir.Path());
    CHECK_MESSAGE(resumed.code == 0, resumed.err);
}

TEST_CASE("eval arc --alphabet FILE --resume: a file changed since the run started is refused, naming it and the change") {
    TempDir dir;
    const std::string file = dir / "colours.txt";
    const auto write = [&](const std::vector<std::string>& tokens) {
        std::ofstream out(file, std::ios::trunc);
        for (const std::string& token : tokens) out << token << "\n";
    };
    std::vector<std::string> tokens = {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j"};
    write(tokens);
    const std::string store = dir / "s.sqlite";
    const auto eval = [&](std::vector<std::string> more) {
        std::vector<std::string> args = {"eval", "arc", "--quiet", "--store", store, "--out", dir / "r.jsonl"};
        args.insert(args.end(), more.begin(), more.end());
        return RunGpm(args, dir.Path());
    };
    const gpm::test::RunResult first = eval({"--alphabet", file});
    REQUIRE_MESSAGE(first.code == 0, first.err);
    const std::string id = gpm::test::RunIdOf(first.out);
    // The same file again: the same run goes on.
    const gpm::test::RunResult same = eval({"--alphabet", file, "--resume", id});
    CHECK_MESSAGE(same.code == 0, same.err);

    tokens[3] = "D";
    write(tokens);
    const gpm::test::RunResult changed = eval({"--alphabet", file, "--resume", id});
    CHECK(changed.code == 2);
    CHECK(changed.out.empty());
    CHECK(changed.err == "gpm eval arc: --resume " + id + ": --alphabet " + file +
                             ": the file changed since the run started (token 3 (colour 3) is now \"D\", the run's is "
                             "\"d\"); leave it out or start a new run\n");
    tokens.push_back("k");
    write(tokens);
    const gpm::test::RunResult longer = eval({"--alphabet", file, "--resume", id});
    CHECK(longer.code == 2);
    CHECK(longer.err.find(file + ": the file changed since the run started (it now gives 11 tokens, the run's alphabet "
                                 "has 10)") != std::string::npos);
    // Left out, the run goes on with the tokens it stored.
    const gpm::test::RunResult stored = eval({"--resume", id});
    CHECK_MESSAGE(stored.code == 0, stored.err);
    CHECK(gpm::test::RunIdOf(stored.out) == id);
}
