// `gpm eval clicker` as a user runs it: "run: ID" first, the same distances for a
// seed with builtin:clicker-nearest, every tuple stored, --resume continuing the run
// exactly, and exit code 2 naming the valid rewarders.
#include <doctest/doctest.h>

#include <sstream>

#include "app/store/experiment_store.h"
#include "app/sweep/clicker_store.h"
#include "store_test_support.h"

using namespace gpm;
using gpm::test::RunGpm;
using gpm::test::RunResult;
using gpm::test::TempDir;

namespace {

std::vector<std::string> Lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<std::string> Words(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> words;
    for (std::string word; in >> word;) words.push_back(word);
    return words;
}

// The episode rows: {episode, actions, distance, rewards}.
std::vector<std::vector<std::string>> Episodes(const std::string& out) {
    std::vector<std::vector<std::string>> rows;
    bool in_table = false;
    for (const std::string& line : Lines(out)) {
        if (line.rfind("episode  actions", 0) == 0) {
            in_table = true;
            continue;
        }
        const std::vector<std::string> words = Words(line);
        if (in_table && words.size() == 4 && std::isdigit(static_cast<unsigned char>(words[0][0]))) rows.push_back(words);
        else if (in_table) in_table = false;
    }
    return rows;
}

RunResult Clicker(const std::vector<std::string>& extra, const TempDir& dir) {
    std::vector<std::string> args = {"eval", "clicker", "--quiet", "--store", (dir.Path() / "s.sqlite").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunGpm(args, dir.Path());
}

}  // namespace

TEST_CASE("eval clicker: run: ID first, distances pinned for seed 3, every tuple stored") {
    TempDir dir;
    const RunResult r = Clicker({"--model", "builtin:clicker-nearest", "--episodes", "10", "--rewarder", "block-to-target",
                                 "--seed", "3"},
                                dir);
    REQUIRE_MESSAGE(r.code == 0, r.err);
    const std::vector<std::string> lines = Lines(r.out);
    REQUIRE(!lines.empty());
    REQUIRE(lines[0].rfind("run: ", 0) == 0);
    const std::string id = lines[0].substr(5);
    const auto rows = Episodes(r.out);
    REQUIRE(rows.size() == 10);
    // The figures of tests/unit/test_clicker_run.cpp's seed-3 run.
    CHECK(rows[0] == std::vector<std::string>{"1", "explore", "97.48", rows[0][3]});
    CHECK(rows[1][1] == "explore");
    CHECK(rows[1][2] == "108.76");
    CHECK(rows[2][1] == "model");
    CHECK(rows[2][2] == "102.35");
    CHECK(rows[8][2] == "76.00");
    CHECK(rows[9][2] == "96.80");
    int rewards = 0;
    for (const auto& row : rows) rewards += std::stoi(row[3].substr(0, row[3].find('/')));
    CHECK(rewards == 29);
    CHECK(r.out.find("stored: run " + id + " (finished, 150 tuples)") != std::string::npos);

    ExperimentStore store((dir.Path() / "s.sqlite").string());
    const auto record = store.FindRun(id);
    REQUIRE(record);
    CHECK(record->family == "clicker");
    CHECK(record->status == "finished");
    const auto tuples = StoredClickerTuples(store.Results(id));
    CHECK(tuples.size() == 150);

    // The same seed gives the same table.
    const RunResult again = Clicker({"--episodes", "10", "--rewarder", "block-to-target", "--seed", "3"}, dir);
    REQUIRE(again.code == 0);
    CHECK(Episodes(again.out) == rows);
    CHECK(Lines(again.out)[0] != lines[0]);  // a new run
}

TEST_CASE("eval clicker: --resume continues a run exactly as one long run") {
    TempDir dir;
    const RunResult whole = Clicker({"--episodes", "5", "--rewarder", "closer-to-block", "--seed", "8"}, dir);
    REQUIRE_MESSAGE(whole.code == 0, whole.err);
    const RunResult part = Clicker({"--episodes", "3", "--rewarder", "closer-to-block", "--seed", "8"}, dir);
    REQUIRE(part.code == 0);
    const RunResult resumed = Clicker({"--resume", "last", "--episodes", "5"}, dir);
    REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
    CHECK(Lines(resumed.out)[0] == Lines(part.out)[0]);  // the same run
    CHECK(Episodes(resumed.out) == Episodes(whole.out));
    const RunResult mixed = Clicker({"--resume", "last", "--seed", "2"}, dir);
    CHECK(mixed.code == 2);
    CHECK(mixed.err.find("leave out --seed") != std::string::npos);
}

TEST_CASE("eval clicker: a bad rewarder exits 2 naming the valid ones, storing nothing") {
    TempDir dir;
    const RunResult r = Clicker({"--rewarder", "closest"}, dir);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find("--rewarder: unknown 'closest'; expected one of closer-to-block, block-to-target") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    const RunResult step = Clicker({"--step-seconds", "0.1"}, dir);
    CHECK(step.code == 2);
    CHECK(step.err.find("--step-seconds") != std::string::npos);
    const RunResult episodes = Clicker({"--episodes", "0"}, dir);
    CHECK(episodes.code == 2);
}
