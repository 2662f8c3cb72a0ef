// `gpm eval cartpole|grid|marker` as a user runs it: "run: ID" first, the summary,
// a bad --order refused naming it, Ctrl+C then --resume last giving the
// uninterrupted summary, and --plot writing a PNG.
#include <doctest/doctest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <sstream>
#include <thread>

#include "app/sweep/improve_run.h"
#include "store_test_support.h"

using gpm::test::LineCount;
using gpm::test::RunGpm;
using gpm::test::RunResult;
using gpm::test::TempDir;

namespace {

// The output without what differs between two runs: run ids and store lines.
std::string Summary(const std::string& out) {
    std::istringstream in(out);
    std::string kept;
    for (std::string line; std::getline(in, line);)
        if (line.rfind("run: ", 0) != 0 && line.rfind("stored: run ", 0) != 0 && line.rfind("cancelled", 0) != 0)
            kept += line + "\n";
    return kept;
}

}  // namespace

TEST_CASE("eval cartpole: run: ID first, then the summary; the run is stored") {
    TempDir dir;
    const std::string store = dir / "s.sqlite";
    const RunResult r = RunGpm({"eval", "cartpole", "--quiet", "--model", "builtin:nearest", "--episodes", "4",
                                "--random-episodes", "4", "--trials", "2", "--store", store},
                               dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    REQUIRE(r.out.rfind("run: ", 0) == 0);
    CHECK(r.out.find("cartpole  builtin:nearest  2 trials x (4 random + 4 model episodes)") != std::string::npos);
    CHECK(r.out.find("16/16") != std::string::npos);
    gpm::ExperimentStore s(store);
    const auto runs = gpm::ListImproveRuns(s);
    REQUIRE(runs.size() == 1);
    CHECK(runs[0].run.status == gpm::kRunFinished);
    CHECK(runs[0].stats.done == 16);
}

TEST_CASE("eval grid|marker: bad values exit 2 with one line naming the option") {
    TempDir dir;
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"eval", "grid", "--order", "sideways"}, {"eval", "marker", "--trials", "0"},
          {"eval", "cartpole", "--budget", "0"}, {"eval", "grid", "--compare", "--order", "random"},
          {"eval", "grid", "--plot", "out.txt"}, {"eval", "cartpole", "--resume", "last"}}) {
        const RunResult r = RunGpm(args, dir.Path());
        CAPTURE(r.err);
        CHECK(r.code == 2);
        CHECK(LineCount(r.err) == 1);
        CHECK(r.err.find(args[2]) != std::string::npos);
    }
}

TEST_CASE("eval marker --compare: three conditions, then the comparison across them") {
    TempDir dir;
    const RunResult r = RunGpm({"eval", "marker", "--quiet", "--compare", "--episodes", "2", "--trials", "2", "--store",
                                dir / "s.sqlite"},
                               dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    CHECK(r.out.rfind("run: ", 0) == 0);
    for (const char* condition : {"\nsorted ", "\nrandom order ", "\nno rewards "})
        CHECK(r.out.find(condition) != std::string::npos);
}

TEST_CASE("eval cartpole: Ctrl+C exits 130 with a resumable run; --resume last gives the uninterrupted summary") {
    TempDir dir;
    const std::vector<std::string> args = {"--model", "builtin:nearest", "--episodes", "6", "--random-episodes", "6",
                                           "--trials", "2", "--seed", "3"};
    std::vector<std::string> plain = {"eval", "cartpole", "--quiet", "--store", dir / "reference.sqlite"};
    plain.insert(plain.end(), args.begin(), args.end());
    const RunResult reference = RunGpm(plain, dir.Path());
    REQUIRE_MESSAGE(reference.code == 0, reference.err);

    const std::string store_path = dir / "s.sqlite";
    std::vector<std::string> all = {"eval", "cartpole", "--quiet", "--store", store_path};
    all.insert(all.end(), args.begin(), args.end());
    gpm::test::Child child(all, {{"GPM_TEST_MODEL_DELAY_MS", "3"}}, dir.Path(), "interrupted");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    for (bool sent = false; !sent;) {
        REQUIRE_MESSAGE(child.Running(), "the run ended before the chosen point");
        REQUIRE(std::chrono::steady_clock::now() < deadline);
        {
            gpm::ExperimentStore store(store_path);
            const auto runs = gpm::ListImproveRuns(store);
            if (!runs.empty() && runs[0].stats.done >= 8) {
                child.Signal(SIGINT);
                sent = true;
            }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    CHECK(child.Wait() == 130);
    CHECK(child.Stdout().rfind("run: ", 0) == 0);
    CHECK(child.Stdout().find("gpm eval cartpole --resume ") != std::string::npos);

    const RunResult resumed = RunGpm({"eval", "cartpole", "--quiet", "--store", store_path, "--resume", "last"}, dir.Path());
    REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
    CHECK(Summary(resumed.out) == Summary(reference.out));
    gpm::ExperimentStore store(store_path);
    const auto runs = gpm::ListImproveRuns(store);
    REQUIRE(runs.size() == 1);
    CHECK(runs[0].run.status == gpm::kRunFinished);
    CHECK(runs[0].stats.done == 24);
}

TEST_CASE("eval grid --plot writes a PNG of the view and never the store") {
    TempDir dir;
    const std::string png = dir / "grid.png";
    const RunResult r = RunGpm({"eval", "grid", "--quiet", "--episodes", "3", "--random-episodes", "3", "--store",
                                dir / "s.sqlite", "--plot", png},
                               dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    REQUIRE(std::filesystem::exists(png));
    CHECK(std::filesystem::file_size(png) > 1000);
    const RunResult refused = RunGpm({"eval", "grid", "--quiet", "--store", dir / "s.sqlite", "--plot", dir / "s.sqlite"},
                                     dir.Path());
    CHECK(refused.code == 2);
}
