// Stored PCFG runs: the same table as the in-memory sweep `gpm eval pcfg` prints,
// every task stored once, reopened after a restart with the same tasks, resumed
// after a cancel, and damaged records or bad specs refused with a clear message.
#include <doctest/doctest.h>

#include <atomic>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/sweep/arc_sweep.h"
#include "app/sweep/pcfg_sweep.h"
#include "store_test_support.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_models.h"

using namespace gpm;
using gpm::test::TempDir;

namespace {

PcfgRunSpec SmallSpec(const std::string& model = "builtin:induction") {
    PcfgRunSpec spec;
    spec.model.name = model;
    spec.grid.ks = {1, 2, 4, 8};
    spec.grid.ws = {0, 1, 3};
    spec.grid.tasks_per_cell = 6;
    spec.grid.first_seed = 11;
    return spec;
}

std::unique_ptr<Model> Builtin(const std::string& name) {
    ModelSpec spec;
    spec.name = name;
    std::string error;
    auto model = CreateModel(spec, &error);
    REQUIRE_MESSAGE(model, error);
    return model;
}

}  // namespace

TEST_CASE("pcfg run: stored task by task, with the table the in-memory sweep gives") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    PcfgRun run = CreatePcfgRun(store, SmallSpec());
    CHECK(run.run.family == "pcfg");
    CHECK(run.Total() == 9 * 6);  // 9 cells with w < k
    auto model = Builtin("builtin:induction");
    CHECK(RunPcfgRun(run, *model, &store, SweepControl{}) == kRunFinished);
    CHECK(store.FindRun(run.run.id)->status == kRunFinished);

    const std::vector<ResultRecord> results = store.Results(run.run.id);
    REQUIRE(results.size() == 54);
    std::set<std::string> keys;
    for (const ResultRecord& r : results) keys.insert(r.item_key);
    CHECK(keys.size() == 54);
    CHECK(keys.count("a0/k8/w3/5"));

    const std::vector<PcfgSummary> stored = SummarizePcfgRun(run, results);
    REQUIRE(stored.size() == 1);
    auto fresh = Builtin("builtin:induction");
    const PcfgSummary direct = RunPcfgSweep(run.spec.grid, PcfgPromptSettings{"paper", Alphabet::Digits()}, *fresh);
    CHECK(FormatPcfgTable(stored[0], run.spec.grid.ks, run.spec.grid.ws) ==
          FormatPcfgTable(direct, run.spec.grid.ks, run.spec.grid.ws));
    CHECK(stored[0].MeanAccuracy() == doctest::Approx(direct.MeanAccuracy()));
}

TEST_CASE("pcfg run: reopened from its record, the same tasks and alphabets come back") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    PcfgRunSpec spec = SmallSpec();
    spec.alphabets = {"random:3", "random:4"};
    const PcfgRun run = CreatePcfgRun(store, spec);
    const std::vector<RunListing> listed = ListPcfgRuns(store);
    REQUIRE(listed.size() == 1);
    const PcfgRun again = ReopenPcfgRun(listed[0].run);
    CHECK(again.spec.alphabets == spec.alphabets);
    CHECK(again.alphabets.size() == 2);
    CHECK(again.alphabets[1].Tokens() == run.alphabets[1].Tokens());
    REQUIRE(again.tasks.size() == run.tasks.size());
    for (size_t i = 0; i < run.tasks.size(); ++i) CHECK(again.tasks[i].query == run.tasks[i].query);
    CHECK(again.spec.grid.first_seed == 11);
    CHECK(PcfgAlphabetsLabel(again.spec.alphabets) == "random:3..4");
}

TEST_CASE("pcfg run: cancelled part way, a resume runs only what is missing") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    PcfgRun run = CreatePcfgRun(store, SmallSpec("builtin:identity"));
    auto model = Builtin("builtin:identity");
    std::atomic<bool> cancel{false};
    SweepControl control;
    control.cancel = &cancel;
    int seen = 0;
    control.on_result = [&](const ResultRecord&) {
        if (++seen == 20) cancel = true;
    };
    CHECK(RunPcfgRun(run, *model, &store, control) == kRunCancelled);
    const std::vector<ResultRecord> part = store.Results(run.run.id);
    CHECK(part.size() == 20);
    CHECK(store.FindRun(run.run.id)->status == kRunCancelled);

    PcfgRun reopened = ReopenPcfgRun(*store.FindRun(run.run.id));
    int asked = 0;
    SweepControl again;
    again.on_result = [&](const ResultRecord&) { ++asked; };
    CHECK(RunPcfgRun(reopened, *model, &store, again, part) == kRunFinished);
    CHECK(asked == 54 - 20);
    CHECK(store.Results(run.run.id).size() == 54);
}

TEST_CASE("pcfg run: not stored when there is no store (a scene's run)") {
    PcfgRun run = PlanPcfgRun(SmallSpec());
    CHECK(run.run.id.empty());
    auto model = Builtin("builtin:induction");
    std::vector<ResultRecord> results;
    SweepControl control;
    control.on_result = [&](const ResultRecord& r) { results.push_back(r); };
    CHECK(RunPcfgRun(run, *model, nullptr, control) == kRunFinished);
    CHECK(results.size() == 54);
    // Back as task results with their prompts made again.
    const std::optional<PcfgTaskResult> r = PcfgTaskResultFromRecord(run, results[0]);
    REQUIRE(r.has_value());
    CHECK(r->prompt.find(',') != std::string::npos);
    CHECK(r->expected.size() > 0);
}

TEST_CASE("pcfg item keys: round trip, and malformed keys are not read as tasks") {
    const PcfgItemId id{2, 16, 7, 99};
    CHECK(PcfgItemKey(id) == "a2/k16/w7/99");
    const auto back = ParsePcfgItemKey("a2/k16/w7/99");
    REQUIRE(back.has_value());
    CHECK(back->alphabet == 2);
    CHECK(back->k == 16);
    CHECK(back->w == 7);
    CHECK(back->index == 99);
    for (const char* bad : {"", "a2/k16/w7", "a2/k16/w7/99x", "a02/k16/w7/1", "a-1/k1/w0/0", "training/abc:0"})
        CHECK_MESSAGE(!ParsePcfgItemKey(bad).has_value(), bad);
}

TEST_CASE("pcfg run: bad specs and damaged records are refused, naming what is wrong") {
    struct Bad {
        std::function<void(PcfgRunSpec&)> change;
        std::string message;
    };
    for (const Bad& bad : {Bad{[](PcfgRunSpec& s) { s.grid.ks = {}; }, "k values: give at least one k"},
                           Bad{[](PcfgRunSpec& s) { s.grid.ks = {0}; }, "k values: expected 1..1024, got 0"},
                           Bad{[](PcfgRunSpec& s) { s.grid.ws = {8}; }, "w values: expected at least one w below a k"},
                           Bad{[](PcfgRunSpec& s) { s.grid.tasks_per_cell = 0; }, "tasks per cell: expected 1.."},
                           Bad{[](PcfgRunSpec& s) { s.grid.task.examples = -1; }, "examples: expected 0.."},
                           Bad{[](PcfgRunSpec& s) { s.alphabets = {}; }, "alphabets: expected 1..1000"},
                           Bad{[](PcfgRunSpec& s) { s.alphabets = {"nope"}; }, "alphabet nope:"},
                           Bad{[](PcfgRunSpec& s) {
                                   s.grid.tasks_per_cell = 100000;
                                   s.alphabets = std::vector<std::string>(20, "digits");
                               },
                               "the run would have 18000000 tasks (cells x tasks per cell x alphabets); at most 10000000"}}) {
        PcfgRunSpec spec = SmallSpec();
        bad.change(spec);
        CHECK_THROWS_WITH_AS(PlanPcfgRun(spec), doctest::Contains(bad.message.c_str()), InputError);
    }

    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    RunRecord record = CreatePcfgRun(store, SmallSpec()).run;
    RunRecord damaged = record;
    damaged.parameters = "{\"ks\": [1]}";
    CHECK_THROWS_WITH_AS(ReopenPcfgRun(damaged), doctest::Contains(("run " + record.id + ": its stored settings are damaged").c_str()),
                         InputError);
    RunRecord arc = record;
    arc.family = "arc";
    CHECK_THROWS_WITH_AS(ReopenPcfgRun(arc), doctest::Contains("is a arc run, not a PCFG run"), InputError);
}

TEST_CASE("pcfg int lists: spaces are fine, repeats and words are not") {
    CHECK(ParsePcfgIntList("1, 2,4", "k values", 1, 32) == std::vector<int>{1, 2, 4});
    CHECK_THROWS_WITH_AS(ParsePcfgIntList("1,1", "k values", 1, 32), "k values: 1 is given twice", InputError);
    CHECK_THROWS_WITH_AS(ParsePcfgIntList("1,x", "k values", 1, 32),
                         "k values: expected whole numbers 1..32 separated by commas, got \"1,x\"", InputError);
    CHECK_THROWS_AS(ParsePcfgIntList("", "k values", 1, 32), InputError);
    CHECK_THROWS_AS(ParsePcfgIntList("40", "k values", 1, 32), InputError);
    CHECK(PcfgIntListText({1, 2, 4}) == "1,2,4");
}

TEST_CASE("pcfg run: two writers resuming one run store every task once, and each counts the other's as done") {
    TempDir dir;
    PcfgRun run = [&] {
        ExperimentStore store(dir / "s.sqlite");
        return CreatePcfgRun(store, SmallSpec());
    }();
    // Two connections to one file, as two `gpm eval pcfg --resume` processes have,
    // both starting from the same (empty) view of what is stored.
    ExperimentStore first(dir / "s.sqlite"), second(dir / "s.sqlite");
    auto model_a = Builtin("builtin:induction");
    auto model_b = Builtin("builtin:induction");
    int done_a = 0, done_b = 0;
    SweepControl control_a, control_b;
    control_a.on_progress = [&](const SweepProgress& p) { done_a = p.done; };
    control_b.on_progress = [&](const SweepProgress& p) { done_b = p.done; };
    PcfgRun run_b = run;
    std::string status_b;
    std::thread other([&] { status_b = RunPcfgRun(run_b, *model_b, &second, control_b); });
    const std::string status_a = RunPcfgRun(run, *model_a, &first, control_a);
    other.join();
    CHECK(status_a == kRunFinished);
    CHECK(status_b == kRunFinished);
    CHECK(done_a == run.Total());
    CHECK(done_b == run.Total());
    const std::vector<ResultRecord> results = first.Results(run.run.id);
    CHECK(results.size() == static_cast<size_t>(run.Total()));
    std::set<std::string> keys;
    for (const ResultRecord& r : results) keys.insert(r.item_key);
    CHECK(keys.size() == results.size());
}
