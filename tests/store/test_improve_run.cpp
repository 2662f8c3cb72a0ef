// Stored online sequence-improvement runs: one result per finished episode, the
// spec read back after a restart, cancel + resume equal to an uninterrupted run with
// the built-in baselines, damaged episodes refused naming their item, and the
// summary table the CLI prints.
#include <doctest/doctest.h>

#include <atomic>
#include <set>

#include <nlohmann/json.hpp>

#include "app/sweep/improve_run.h"
#include "store_test_support.h"
#include "tasks/core/error.h"

using namespace gpm;
using gpm::test::TempDir;

namespace {

// The unit tests' CartPole run (seed 11, 20 random + 5 model episodes), twice.
ImproveRunSpec CartPoleSpec(const std::string& model = "builtin:nearest") {
    ImproveRunSpec spec;
    spec.environment = ImproveTask::CartPole;
    spec.model.name = model;
    spec.seed = 11;
    spec.random_episodes = 20;
    spec.episodes = 5;
    spec.trials = 2;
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

std::vector<int> TrialReturns(const ImproveRunSummary& s, int trial) { return s.trials[static_cast<size_t>(trial)].returns; }

// Everything of a result that the run decides (not the time it took or was stored).
std::vector<std::string> Contents(const std::vector<ResultRecord>& results) {
    std::vector<std::string> out;
    for (const ResultRecord& r : results)
        out.push_back(r.item_key + " " + r.completion + " " + r.answer + " " + r.decode_error + " " +
                      std::to_string(r.score.value_or(-1)) + " " + std::to_string(r.prompt_tokens));
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

TEST_CASE("improve run: every finished episode is one stored result") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    ImproveRun run = CreateImproveRun(store, CartPoleSpec());
    CHECK(run.run.family == "improve");
    CHECK(run.run.split == "cartpole");
    CHECK(run.Total() == 50);
    CHECK(store.FindRun(run.run.id)->item_count == 50);
    auto model = Builtin("builtin:nearest");
    int events = 0;
    ImproveControl control;
    control.on_episode = [&](const ImproveEpisodeEvent& e) {
        ++events;
        CHECK(e.progress->done == events);
    };
    CHECK(RunImproveTrials(run, *model, &store, control) == kRunFinished);
    CHECK(events == 50);
    CHECK(store.FindRun(run.run.id)->status == kRunFinished);

    const std::vector<ResultRecord> results = store.Results(run.run.id);
    REQUIRE(results.size() == 50);
    std::set<std::string> keys;
    for (const ResultRecord& r : results) keys.insert(r.item_key);
    CHECK(keys.size() == 50);
    CHECK(keys.count("t0/e000"));
    CHECK(keys.count("t1/e024"));

    // Trial 0 is the unit tests' loop: the same returns.
    const ImproveRunSummary summary = SummarizeImproveRun(run, results);
    REQUIRE(summary.trials.size() == 2);
    const std::vector<int> t0 = TrialReturns(summary, 0);
    REQUIRE(t0.size() == 25);
    CHECK(t0[0] == 37);
    CHECK(t0[19] == 16);
    CHECK(std::vector<int>(t0.begin() + 20, t0.end()) == std::vector<int>{51, 43, 111, 60, 200});
    CHECK(summary.trials[0].best == 200);
    CHECK(summary.trials[0].best_so_far.back() == 200);
    CHECK(*summary.trials[0].model_mean == doctest::Approx(93.0));
    CHECK(summary.trials[0].invalid_answers == 0);
    CHECK(summary.mean_curve.size() == 25);
    CHECK(summary.mean_curve[0] == doctest::Approx((37 + TrialReturns(summary, 1)[0]) / 2.0));
    CHECK(summary.model_mean.n == 2);
    CHECK(summary.damaged.empty());

    // The stored episode: trajectory, return, target, random flag, each step's prompt hash.
    const auto e20 = std::find_if(results.begin(), results.end(), [](const ResultRecord& r) { return r.item_key == "t0/e020"; });
    REQUIRE(e20 != results.end());
    const nlohmann::json j = nlohmann::json::parse(e20->completion);
    CHECK(j.at("return") == 51);
    CHECK(j.at("random") == false);
    CHECK(j.at("target") == 47);  // the best random return (37) + 10
    CHECK(j.at("actions").size() == 51);
    CHECK(j.at("states").size() == 2 * 52);
    CHECK(j.at("steps").size() == 51);
    CHECK(j.at("steps")[0].at("prompt_hash").get<std::string>().size() == 16);
    CHECK(e20->score == 51.0);
    const EpisodeRecord back = ImproveEpisodeFromRecord(run, *e20);
    CHECK(back.ret == 51);
    CHECK(back.steps[0].prompt_hash != 0);

    // Running it again stores nothing more.
    CHECK(RunImproveTrials(run, *model, &store, ImproveControl{}, results) == kRunFinished);
    CHECK(store.Results(run.run.id).size() == 50);
}

TEST_CASE("improve run: reopened from its record, the same spec comes back") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    ImproveRunSpec spec = CartPoleSpec("builtin:improve-random");
    spec.environment = ImproveTask::Grid;
    spec.ordering = BufferOrder::Random;
    spec.reward_labels = false;
    spec.token_budget = 700;
    spec.cartpole_target.fixed = 200;
    spec.params.temperature = 0.5;
    const ImproveRun run = CreateImproveRun(store, spec);
    const std::vector<RunListing> listed = ListImproveRuns(store);
    REQUIRE(listed.size() == 1);
    const ImproveRun again = ReopenImproveRun(listed[0].run);
    CHECK(again.spec.environment == ImproveTask::Grid);
    CHECK(again.spec.model.name == "builtin:improve-random");
    CHECK(again.spec.ordering == BufferOrder::Random);
    CHECK_FALSE(again.spec.reward_labels);
    CHECK(again.spec.token_budget == 700);
    CHECK(again.spec.cartpole_target.fixed == 200);
    CHECK(again.spec.params.temperature == 0.5);
    CHECK(again.spec.seed == 11);
    CHECK(ImproveTrialSettings(again.spec, 1) == ImproveTrialSettings(spec, 1));
    CHECK(ImproveConditionLabel(again.spec) == "no rewards, random order");
    CHECK(ImproveRunListNote(listed[0].run) == "grid, 2 trials x 25 episodes, random, no labels");

    RunRecord pcfg = listed[0].run;
    pcfg.family = "pcfg";
    CHECK_THROWS_WITH_AS(ReopenImproveRun(pcfg), ("run " + pcfg.id + " is a pcfg run, not an improve run").c_str(),
                         InputError);
    RunRecord broken = listed[0].run;
    broken.parameters = R"({"environment": "moon"})";
    CHECK_THROWS_AS(ReopenImproveRun(broken), InputError);

    ImproveRunSpec bad = spec;
    bad.trials = 0;
    CHECK_THROWS_WITH_AS(PlanImproveRun(bad), "trials: expected 1..1000, got 0", InputError);
    bad = spec;
    bad.ordering = BufferOrder::Manual;
    CHECK_THROWS_AS(PlanImproveRun(bad), InputError);
}

TEST_CASE("improve run: cancelled, then resumed, gives exactly the results of an uninterrupted run") {
    for (const char* name : {"builtin:nearest", "builtin:improve-random"}) {
        for (const ImproveTask task : {ImproveTask::CartPole, ImproveTask::Grid, ImproveTask::MarkerInCup}) {
            CAPTURE(name);
            CAPTURE(ImproveTaskName(task));
            ImproveRunSpec spec = CartPoleSpec(name);
            spec.environment = task;
            spec.random_episodes = task == ImproveTask::MarkerInCup ? 0 : 6;
            spec.episodes = task == ImproveTask::MarkerInCup ? 1 : 4;
            spec.trials = 3;
            TempDir dir;
            ExperimentStore store(dir / "s.sqlite");

            ImproveRun whole = CreateImproveRun(store, spec);
            auto model = Builtin(name);
            REQUIRE(RunImproveTrials(whole, *model, &store, ImproveControl{}) == kRunFinished);
            const std::vector<ResultRecord> reference = store.Results(whole.run.id);
            REQUIRE(static_cast<int>(reference.size()) == whole.Total());

            // Stop in the middle of trial 1 (Marker: after trial 0), from the callback.
            ImproveRun cut = CreateImproveRun(store, spec);
            auto model2 = Builtin(name);
            std::atomic<bool> cancel{false};
            const int stop_after = task == ImproveTask::MarkerInCup ? 1 : 13;
            ImproveControl control;
            control.cancel = &cancel;
            control.on_episode = [&](const ImproveEpisodeEvent& e) {
                if (e.progress->done == stop_after) cancel = true;
            };
            // Steps after the cancel: none (checked before every step).
            int steps_after_cancel = 0;
            control.on_step = [&](int, const OnlineLoop&) { steps_after_cancel += cancel.load(); };
            CHECK(RunImproveTrials(cut, *model2, &store, control) == kRunCancelled);
            CHECK(steps_after_cancel == 0);
            CHECK(store.FindRun(cut.run.id)->status == kRunCancelled);
            const std::vector<ResultRecord> partial = store.Results(cut.run.id);
            CHECK(static_cast<int>(partial.size()) == stop_after);

            // A restart: reopened from the store, resumed with a fresh model.
            ImproveRun reopened = ReopenImproveRun(*store.FindRun(cut.run.id));
            auto model3 = Builtin(name);
            ImproveControl resume;
            int resumed_from = -1;
            resume.on_episode = [&](const ImproveEpisodeEvent& e) {
                if (resumed_from < 0) resumed_from = e.progress->resumed;
            };
            CHECK(RunImproveTrials(reopened, *model3, &store, resume, partial) == kRunFinished);
            CHECK(resumed_from == stop_after);
            const std::vector<ResultRecord> finished = store.Results(cut.run.id);
            CHECK(finished.size() == reference.size());
            CHECK(Contents(finished) == Contents(reference));
            CHECK(store.FindRun(cut.run.id)->status == kRunFinished);
        }
    }
}

TEST_CASE("improve run: a damaged stored episode is refused with a message naming the item") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    ImproveRunSpec spec = CartPoleSpec();
    spec.environment = ImproveTask::Grid;
    spec.random_episodes = 3;
    spec.episodes = 1;
    spec.trials = 1;
    ImproveRun run = CreateImproveRun(store, spec);
    auto model = Builtin("builtin:nearest");
    REQUIRE(RunImproveTrials(run, *model, &store, ImproveControl{}) == kRunFinished);
    std::vector<ResultRecord> results = store.Results(run.run.id);
    REQUIRE(results.size() == 4);
    CHECK(results[3].item_key == "t0/e003");
    // The Grid returns of this seed and goal, pinned.
    const ImproveRunSummary summary = SummarizeImproveRun(run, results);
    CHECK(TrialReturns(summary, 0) == std::vector<int>{37, 70, 49, 55});

    const auto damaged = [&](int index, auto edit) {
        std::vector<ResultRecord> copy = results;
        nlohmann::json j = nlohmann::json::parse(copy[static_cast<size_t>(index)].completion);
        edit(j);
        copy[static_cast<size_t>(index)].completion = j.dump();
        return copy;
    };
    // Not JSON at all.
    std::vector<ResultRecord> bad = results;
    bad[1].completion = "{\"trial\": 0, \"epis";
    CHECK_THROWS_WITH_AS(StoredImproveEpisodes(run, bad),
                         doctest::Contains("item t0/e001: its stored episode is damaged"), InputError);
    // A return that its final position does not score.
    bad = damaged(2, [](nlohmann::json& j) { j["return"] = j["return"].get<int>() + 1; });
    CHECK_THROWS_WITH_AS(StoredImproveEpisodes(run, bad),
                         doctest::Contains("item t0/e002: its stored episode is damaged (return:"), InputError);
    // A state missing.
    bad = damaged(0, [](nlohmann::json& j) { j["states"].erase(j["states"].size() - 1); });
    CHECK_THROWS_WITH_AS(StoredImproveEpisodes(run, bad), doctest::Contains("item t0/e000"), InputError);
    // A step's prompt hash mangled.
    bad = damaged(3, [](nlohmann::json& j) { j["steps"][0]["prompt_hash"] = "xyz"; });
    CHECK_THROWS_WITH_AS(StoredImproveEpisodes(run, bad),
                         doctest::Contains("item t0/e003: its stored episode is damaged (prompt_hash"), InputError);
    // Resuming refuses before anything runs; the summary leaves it out and says so.
    ImproveRun again = run;
    CHECK_THROWS_WITH_AS(RunImproveTrials(again, *model, &store, ImproveControl{}, bad), doctest::Contains("item t0/e003"),
                         InputError);
    const ImproveRunSummary partial = SummarizeImproveRun(run, bad);
    CHECK(partial.damaged == std::vector<std::string>{"t0/e003"});
    CHECK(TrialReturns(partial, 0).size() == 3);
    CHECK(FormatImproveSummary(partial).find("unreadable, left out: t0/e003") != std::string::npos);
}

TEST_CASE("improve run: the summary table and the Marker comparison across orderings") {
    ImproveRunSpec spec = CartPoleSpec();
    ImproveRun run = PlanImproveRun(spec);
    auto model = Builtin("builtin:nearest");
    std::vector<ResultRecord> kept;
    ImproveControl control;
    // Not stored: the events give the records.
    std::vector<ResultRecord> results;
    control.on_episode = [&](const ImproveEpisodeEvent& e) {
        results.push_back(ImproveResultRecord(run, e.trial, *e.episode, 0.0));
    };
    CHECK(RunImproveTrials(run, *model, nullptr, control) == kRunFinished);
    REQUIRE(results.size() == 50);
    const std::string table = FormatImproveSummary(SummarizeImproveRun(run, results));
    MESSAGE(table);
    CHECK(table.rfind("cartpole  builtin:nearest  2 trials x (20 random + 5 model episodes)  ascending, labels, budget 1024 tokens (estimate)\n", 0) == 0);
    CHECK(table.find("\ntrial         random          model           best        invalid   episodes\n    0           20.4           93.0            200              0      25/25\n") != std::string::npos);
    CHECK(table.find("93.0") != std::string::npos);
    CHECK(table.find(" mean     21.6 ± 1.8     90.8 ± 3.1   167.5 ± 46.0") != std::string::npos);
    CHECK(table.find("50/50") != std::string::npos);

    // Marker in Cup: sorted, random order, no rewards, 4 trials each.
    std::vector<ImproveRunSummary> summaries;
    for (const auto& [order, labels] : std::vector<std::pair<BufferOrder, bool>>{
             {BufferOrder::Ascending, true}, {BufferOrder::Random, true}, {BufferOrder::Ascending, false}}) {
        ImproveRunSpec marker;
        marker.environment = ImproveTask::MarkerInCup;
        marker.model.name = "builtin:nearest";
        marker.trials = 4;
        marker.ordering = order;
        marker.reward_labels = labels;
        ImproveRun m = PlanImproveRun(marker);
        std::vector<ResultRecord> rs;
        ImproveControl c;
        c.on_episode = [&](const ImproveEpisodeEvent& e) { rs.push_back(ImproveResultRecord(m, e.trial, *e.episode, 0.0)); };
        auto nearest = Builtin("builtin:nearest");
        REQUIRE(RunImproveTrials(m, *nearest, nullptr, c) == kRunFinished);
        summaries.push_back(SummarizeImproveRun(m, rs));
    }
    const std::vector<ImproveConditionRow> rows = CompareImproveConditions(summaries);
    REQUIRE(rows.size() == 3);
    CHECK(rows[0].condition == "sorted");
    CHECK(rows[1].condition == "random order");
    CHECK(rows[2].condition == "no rewards");
    CHECK(rows[0].model_return.n == 4);
    const std::string comparison = FormatImproveComparison(rows);
    MESSAGE(comparison);
    CHECK(comparison.rfind("condition", 0) == 0);
    CHECK(comparison.find("sorted") != std::string::npos);
}
