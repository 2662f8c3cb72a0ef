// The progress line of every sweep command when its stderr is a pipe (a log of a long
// run): a plain line every 5 s and always the final count; --quiet prints none.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "store_test_support.h"

using gpm::test::RunGpm;
using gpm::test::RunResult;
using gpm::test::TempDir;

namespace {

struct Case {
    std::vector<std::string> args;
    std::string final_count;  // on stderr, piped
};

}  // namespace

TEST_CASE("eval pcfg, sinusoid, cartpole and clicker piped: the progress line ends with the final count") {
    // Before: silent when piped (only eval arc, loops, sweeping and stats arc spoke).
    const std::vector<Case> cases = {
        {{"eval", "pcfg", "--k", "8", "--w", "3", "--runs", "5", "--model", "builtin:induction"},
         "builtin:induction: task 5 of 5"},
        {{"eval", "sinusoid", "--family", "sin", "--periods", "3", "--trials", "2"}, "builtin:sinefit: trial 2 of 2"},
        {{"eval", "cartpole", "--model", "builtin:nearest", "--episodes", "2", "--random-episodes", "2", "--trials", "1"},
         "episode 4 of 4"},
        {{"eval", "clicker", "--model", "builtin:clicker-nearest", "--episodes", "3"}, "3 of 3 episodes, "},
    };
    for (const Case& c : cases) {
        CAPTURE(c.args[1]);
        TempDir dir;
        std::vector<std::string> args = c.args;
        args.insert(args.end(), {"--store", dir / "s.sqlite"});
        const RunResult r = RunGpm(args, dir.Path());
        REQUIRE_MESSAGE(r.code == 0, r.err);
        CAPTURE(r.err);
        CHECK(r.err.find(c.final_count) != std::string::npos);
        CHECK(r.out.find(c.final_count) == std::string::npos);  // the table on stdout stays clean

        args.push_back("--quiet");
        const RunResult quiet = RunGpm(args, dir.Path());
        CHECK(quiet.code == 0);
        CHECK(quiet.err.empty());
    }
}
