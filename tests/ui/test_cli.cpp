// The gpm executable: exit codes and one-line messages for bad input.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/sources/tokenizer_source.h"
#include "tests/skip.h"

namespace {

struct Result {
    int code = -1;
    std::string output;  // stdout and stderr together
};

// Every command gets a store of its own in the build folder: a test run outside CTest
// must never write to the user's default store.
Result Run(const std::string& args) {
    Result r;
    std::filesystem::create_directories(std::string(GPM_BINARY_DIR) + "/test-scratch");
    const std::string store = std::string(GPM_BINARY_DIR) + "/test-scratch/cli-store.sqlite";
    const std::string command = "GPM_STORE='" + store + "' " + std::string(GPM_EXE) + " " + args + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    REQUIRE(pipe);
    std::array<char, 4096> buffer{};
    while (fgets(buffer.data(), buffer.size(), pipe)) r.output += buffer.data();
    const int status = pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

int Lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

const std::string kDemo = std::string(GPM_SOURCE_DIR) + "/assets/demo/arc";

}  // namespace

TEST_CASE("--version and --help answer with exit code 0") {
    CHECK(Run("--version").output.find("gpm ") == 0);
    CHECK(Run("--version").code == 0);
    CHECK(Run("snapshot --help").code == 0);
    CHECK(Run("eval arc --help").output.find("--model") != std::string::npos);
}

TEST_CASE("bad command-line values give one line and exit code 2") {
    for (const char* args : {"frobnicate", "snapshot --view arc --out x.png --size 12x", "snapshot --view pie --out x.png",
                             "snapshot --out x.png", "eval arc --split test", "eval arc --model builtin:oracle",
                             "eval arc --format csv", "snapshot --scene missing.json --out x.png"}) {
        CAPTURE(args);
        const Result r = Run(args);
        CHECK(r.code == 2);
        CHECK(Lines(r.output) == 1);
    }
}

TEST_CASE("snapshot of a missing task or a malformed scene exits 2 naming it") {
    const auto dir = std::filesystem::path(GPM_BINARY_DIR) / "test-scratch" / "cli";
    std::filesystem::create_directories(dir);
    const std::string out = (dir / "x.png").string();
    Result r = Run("snapshot --view arc --arc-dir " + kDemo + " --task nope --out " + out);
    CHECK(r.code == 2);
    CHECK(r.output.find("\"nope\"") != std::string::npos);
    const std::string bad = (dir / "bad.json").string();
    FILE* f = fopen(bad.c_str(), "w");
    fputs("{\"gpm_scene\": 1, \"arc\": {\"task\": 3}}", f);
    fclose(f);
    r = Run("snapshot --scene " + bad + " --out " + out);
    CHECK(r.code == 2);
    CHECK(r.output.find("arc.task: expected a string") != std::string::npos);
}

TEST_CASE("snapshot writes a PNG and eval arc prints the table and JSONL") {
    const auto dir = std::filesystem::path(GPM_BINARY_DIR) / "test-scratch" / "cli";
    std::filesystem::create_directories(dir);
    const std::string png = (dir / "corners.png").string();
    std::filesystem::remove(png);
    Result r = Run("snapshot --view arc --arc-dir " + kDemo + " --task corners --predict --out " + png + " --size 640x400");
    CHECK(r.code == 0);
    CHECK(std::filesystem::file_size(png) > 1000);

    const std::string jsonl = (dir / "demo.jsonl").string();
    r = Run("eval arc --arc-dir " + kDemo + " --model builtin:identity --quiet --out " + jsonl);
    CHECK(r.code == 0);
    CHECK(r.output.find("tasks solved") != std::string::npos);
    // mirror_symmetric is the one identity solves, of the 6 tasks with known answers.
    CHECK(r.output.find("1 / 6") != std::string::npos);
    CHECK(std::filesystem::file_size(jsonl) > 100);
}

TEST_CASE("tokenize and stats arc: tokens, counts, the budget, and bad values") {
    if (!gpm::AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", gpm::TokenizerInstallHint());
    // The paper's example: BIG-bench's "8686" is two p50k tokens, " 8 6 8 6" one per cell.
    Result r = Run("tokenize --encoding p50k_base 8686");
    CHECK(r.code == 0);
    CHECK(r.output == "23\t\"8\"\n33808\t\"686\"\n");
    r = Run("tokenize --encoding p50k_base --count ' 8 6 8 6'");
    CHECK(r.code == 0);
    CHECK(r.output == "4\n");

    r = Run("stats arc --arc-dir " + kDemo + " --format listing --encoding p50k_base --context 300 --reserve 100");
    CHECK(r.code == 0);
    CHECK(r.output.find("min 174, median 194, p90 254, max 254") != std::string::npos);
    CHECK(r.output.find("4 of 7") != std::string::npos);
    // Piped (as here): the final progress line, on stderr; none with --quiet.
    CHECK(r.output.find("stats arc: task 7 of 7, ") != std::string::npos);
    r = Run("stats arc --quiet --arc-dir " + kDemo + " --encoding p50k_base");
    CHECK(r.code == 0);
    CHECK(r.output.find("stats arc: task") == std::string::npos);

    for (const char* bad : {"tokenize --encoding no_such_encoding x", "tokenize --tokenizer /nonexistent/file x",
                            "stats arc --arc-dir /nonexistent --encoding p50k_base",
                            "stats arc --format nope --encoding p50k_base"}) {
        CAPTURE(bad);
        r = Run(bad);
        CHECK(r.code == 2);
        CHECK(Lines(r.output) == 1);
    }
}

TEST_CASE("--alphabet: a preset changes the prompt of eval arc and snapshot; a bad one exits 2") {
    const std::string out = std::string(GPM_BINARY_DIR) + "/cli-alphabet.jsonl";
    Result r = Run("eval arc --arc-dir " + kDemo + " --alphabet paper --quiet --out " + out + " --store " +
                   std::string(GPM_BINARY_DIR) + "/cli-alphabet.sqlite");
    CHECK(r.code == 0);
    CHECK(r.output.find("alphabet paper") != std::string::npos);
    for (const char* bad : {"eval arc --alphabet random:x", "eval arc --alphabet /no/such/alphabet.txt",
                            "snapshot --view arc --alphabet nope --out x.png"}) {
        CAPTURE(bad);
        r = Run(bad);
        CHECK(r.code == 2);
        CHECK(Lines(r.output) == 1);
    }
}

TEST_CASE("snapshot --view pcfg-sweep renders; a scene's bad sweep field exits 2 naming it") {
    const auto dir = std::filesystem::path(GPM_BINARY_DIR) / "test-scratch" / "cli";
    std::filesystem::create_directories(dir);
    const std::string png = (dir / "pcfg-sweep.png").string();
    std::filesystem::remove(png);
    // Without a scene the view lists the store's runs: an empty store of its own.
    const std::string store = (dir / "pcfg-sweep-store.sqlite").string();
    std::filesystem::remove(store);
    setenv("GPM_STORE", store.c_str(), 1);
    Result r = Run("snapshot --view pcfg-sweep --out " + png + " --size 640x400");
    CHECK(r.code == 0);
    CHECK(std::filesystem::file_size(png) > 1000);

    const std::string scene = (dir / "sweep.json").string();
    FILE* f = fopen(scene.c_str(), "w");
    fputs("{\"gpm_scene\": 1, \"view\": \"pcfg-sweep\", \"pcfg-sweep\": {\"runs\": [{\"model\": \"builtin:nope\"}]}}", f);
    fclose(f);
    r = Run("snapshot --scene " + scene + " --out " + png);
    CHECK(r.code == 2);
    CHECK(Lines(r.output) == 1);
    CHECK(r.output.find("builtin:nope") != std::string::npos);
}

TEST_CASE("eval sinusoid: every limit is checked where the value enters, named, with the value given") {
    const std::pair<const char*, const char*> cases[] = {
        // Before: DBL_MAX printed in 309 digits, nan blamed --context_periods, 1e6 blamed --step.
        {"--periods 0", "--periods: expected a number above 0 and at most 1000, got 0"},
        {"--periods nan", "--periods: expected a number above 0 and at most 1000, got nan"},
        {"--periods 1e6", "--periods: expected a number above 0 and at most 1000, got 1e6"},
        {"--horizon 5000", "--horizon: expected a number above 0 and at most 1000, got 5000"},
        {"--step 1e-9", "--step: 1e+09 samples a period (2π/(b·step)), more than the limit of 100000"},
        // Before: the series overflowed to infinity and builtin:ngram scored DTW 0.00.
        {"--family xsin --a 1e307 --model builtin:ngram",
         "--a: |a·x·sin(bx)| reaches 5e+307 within the series, more than the limit of 1e+100"},
    };
    for (const auto& [args, message] : cases) {
        CAPTURE(args);
        const Result r = Run(std::string("eval sinusoid ") + args);
        CHECK(r.code == 2);
        CHECK(Lines(r.output) == 1);
        CHECK(r.output.find(message) != std::string::npos);
    }
}
