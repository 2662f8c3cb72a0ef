// `gpm eval sinusoid` stores its run: one result per (family, periods, trial) with
// the decoded series and its DTW; the printed table is the one the trials give
// without a store (computed here in process) and the one the stored results give;
// --resume finishes a cancelled run and refuses another family's run or other
// options; the completion cache answers a repeated run.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include <sqlite3.h>

#include <nlohmann/json.hpp>

#include "app/sources/tokenizer_source.h"
#include "app/store/experiment_store.h"
#include "app/store/stable_hash.h"
#include "app/sweep/sinusoid_run.h"
#include "tasks/complete/series_tasks.h"
#include "tasks/model/builtin_models.h"
#include "store_test_support.h"
#include "tests/skip.h"

using gpm::test::RunGpm;
using gpm::test::RunResult;
using gpm::test::TempDir;

namespace {

std::vector<std::string> Words(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> words;
    for (std::string word; in >> word;) words.push_back(word);
    return words;
}

// The table's rows of `model`: "family periods" -> the words after them.
std::map<std::string, std::vector<std::string>> RowsOf(const std::string& out, const std::string& model) {
    std::map<std::string, std::vector<std::string>> rows;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
        const std::vector<std::string> w = Words(line);
        if (w.size() < 10 || w[0] != model) continue;
        rows[w[1] + " " + w[2]] = std::vector<std::string>(w.begin() + 3, w.end());
    }
    return rows;
}

std::string Num(double v) {
    char b[32];
    if (std::isfinite(v)) std::snprintf(b, sizeof b, "%.2f", v);
    else std::snprintf(b, sizeof b, "-");
    return b;
}

const std::vector<std::string> kArgs = {"--family", "sin,xsin", "--periods", "3,5", "--trials", "3", "--seed", "4",
                                        "--model", "builtin:sinefit,builtin:ngram"};

RunResult Sinusoid(std::vector<std::string> extra, const TempDir& dir, bool with_args = true) {
    std::vector<std::string> all = {"eval", "sinusoid", "--quiet", "--store", dir / "s.sqlite"};
    if (with_args) all.insert(all.end(), kArgs.begin(), kArgs.end());
    all.insert(all.end(), extra.begin(), extra.end());
    return RunGpm(all, dir.Path());
}

}  // namespace

TEST_CASE("eval sinusoid stores one run per model; the table is the trials' and the stored results'") {
    TempDir dir;
    const RunResult r = Sinusoid({}, dir);
    REQUIRE_MESSAGE(r.code == 0, r.err);
    CAPTURE(r.out);

    gpm::ExperimentStore store(dir / "s.sqlite");
    const std::vector<gpm::RunListing> runs = store.ListRuns();
    REQUIRE(runs.size() == 2);
    for (const gpm::RunListing& listing : runs) {
        const gpm::RunRecord& record = listing.run;
        CHECK(record.family == "sinusoid");
        CHECK(record.status == gpm::kRunFinished);
        CHECK(record.item_count == 12);
        CHECK(listing.stats.done == 12);
        CHECK(r.out.find("stored: run " + record.id + " (" + record.model + ", finished, 12 of 12 trials)") !=
              std::string::npos);
        const gpm::SinusoidRun run = gpm::ReopenSinusoidRun(record);
        CHECK(run.spec.settings.trials == 3);
        CHECK(run.spec.settings.seed == 4);
        CHECK(run.spec.periods == std::vector<double>{3, 5});
        const std::vector<gpm::ResultRecord> results = store.Results(record.id);
        REQUIRE(results.size() == 12);

        // The same trials without the store, as the command asked them before it stored runs.
        auto model = gpm::CreateBuiltinModel(record.model);
        auto fit = gpm::CreateBuiltinModel("builtin:sinefit");
        const auto rows = RowsOf(r.out, record.model);
        REQUIRE(rows.size() == 4);
        for (size_t i = 0; i < run.settings.size(); ++i) {
            const gpm::SinusoidSetting& s = run.settings[i];
            const std::vector<gpm::TrialResult> live = gpm::RunTrials(s.task, *model, run.spec.settings);
            const gpm::TrialSummary sum = gpm::Summarise(live);
            const double fit_median = gpm::Summarise(gpm::RunTrials(s.task, *fit, run.spec.settings)).dtw.median;
            char key[32];
            std::snprintf(key, sizeof key, "%s %g", gpm::SinusoidFamilyName(s.family), s.periods);
            CAPTURE(key);
            REQUIRE(rows.count(key));
            const std::vector<std::string>& row = rows.at(key);
            CHECK(row[0] == "3/3");
            CHECK(row[1] == Num(sum.dtw.mean));
            CHECK(row[2] == Num(sum.dtw.sd));
            CHECK(row[3] == Num(sum.dtw.median));
            CHECK(row[4] == Num(sum.dtw.min));
            CHECK(row[5] == Num(sum.dtw.max));
            char versus[32];
            std::snprintf(versus, sizeof versus, "%+.2f", sum.dtw.median - fit_median);
            CHECK(row.back() == versus);

            // Each stored trial: its key, prompt hash, seed, completion, series and DTW.
            std::vector<double> stored_dtw;
            for (int t = 0; t < 3; ++t) {
                const std::string item = gpm::SinusoidItemKey(s.family, s.periods, t);
                const auto it = std::find_if(results.begin(), results.end(),
                                             [&](const gpm::ResultRecord& x) { return x.item_key == item; });
                REQUIRE(it != results.end());
                CHECK(it->prompt_hash == gpm::HashHex(gpm::StableHash64(s.prompt)));
                CHECK(it->seed == 4u + static_cast<unsigned>(t));
                CHECK(it->test_index == t);
                CHECK(it->completion == live[static_cast<size_t>(t)].completion.text);
                const nlohmann::json answer = nlohmann::json::parse(it->answer);
                REQUIRE(answer.is_array());
                REQUIRE(answer.size() == live[static_cast<size_t>(t)].decoded.values.values.size());
                for (size_t v = 0; v < answer.size(); ++v)
                    CHECK(answer[v].get<double>() == live[static_cast<size_t>(t)].decoded.values.values[v]);
                REQUIRE(it->score.has_value());
                CHECK(*it->score == live[static_cast<size_t>(t)].dtw);
                CHECK(it->completion_tokens == live[static_cast<size_t>(t)].completion.completion_tokens);
                stored_dtw.push_back(*it->score);
                // Read back as the trial it was.
                const auto back = gpm::SinusoidTrialFromRecord(run, *it);
                REQUIRE(back);
                CHECK(back->dtw == live[static_cast<size_t>(t)].dtw);
                CHECK(back->decoded.values == live[static_cast<size_t>(t)].decoded.values);
            }
            // The table's median is the stored scores' median.
            std::sort(stored_dtw.begin(), stored_dtw.end());
            CHECK(row[3] == Num(stored_dtw[1]));
        }
    }
    // runs list and runs export show it.
    const RunResult listed = RunGpm({"runs", "list", "--store", dir / "s.sqlite"}, dir.Path());
    CHECK(listed.code == 0);
    CHECK(listed.out.find("sinusoid") != std::string::npos);
    CHECK(listed.out.find(runs[0].run.id) != std::string::npos);
    const RunResult exported = RunGpm({"runs", "export", runs[0].run.id, "--store", dir / "s.sqlite"}, dir.Path());
    CHECK(exported.code == 0);
    CHECK(gpm::test::LineCount(exported.out) == 12);
    CHECK(exported.out.find("\"item\":\"sin/p3/t0\"") != std::string::npos);
}

TEST_CASE("eval sinusoid --resume finishes a cancelled run with the uninterrupted table; the cache answers again") {
    TempDir dir;
    const RunResult reference = Sinusoid({}, dir);
    REQUIRE_MESSAGE(reference.code == 0, reference.err);
    std::string run_id;
    {
        gpm::ExperimentStore store(dir / "s.sqlite");
        const std::optional<gpm::RunRecord> last = store.FindRun("last", "sinusoid");
        REQUIRE(last);
        run_id = last->id;
        // As a Ctrl+C leaves it: some trials stored, the run cancelled.
        CHECK(store.DeleteResults(run_id, {"sin/p3/t1", "xsin/p5/t0", "xsin/p5/t2"}) == 3);
        store.SetRunStatus(run_id, gpm::kRunCancelled);
    }
    {
        // A trial asked with another prompt (as a program that wrote the series otherwise would have).
        sqlite3* db = nullptr;
        REQUIRE(sqlite3_open((dir / "s.sqlite").c_str(), &db) == SQLITE_OK);
        REQUIRE(sqlite3_exec(db, "UPDATE results SET prompt_hash = '0000', completion = 'x' WHERE item_key = 'sin/p5/t2'",
                             nullptr, nullptr, nullptr) == SQLITE_OK);
        CHECK(sqlite3_changes(db) == 2);  // one per model's run
        sqlite3_close(db);
    }
    const RunResult resumed = Sinusoid({"--resume", run_id}, dir, false);
    REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
    CHECK(resumed.err.find("1 stored trials were asked with other prompts than this program writes (first sin/p5/t2)") !=
          std::string::npos);
    const std::string model = gpm::ExperimentStore(dir / "s.sqlite").FindRun(run_id)->model;
    CHECK(RowsOf(resumed.out, model) == RowsOf(reference.out, model));
    CHECK(resumed.out.find("from earlier attempts 8") != std::string::npos);
    CHECK(resumed.out.find("(" + model + ", finished, 12 of 12 trials)") != std::string::npos);

    // The same command again: new runs, every trial from the completion cache.
    const RunResult again = Sinusoid({}, dir);
    REQUIRE(again.code == 0);
    CHECK(again.out.find("from the cache 12") != std::string::npos);
    CHECK(RowsOf(again.out, "builtin:ngram") == RowsOf(reference.out, "builtin:ngram"));
    const RunResult uncached = Sinusoid({"--no-cache"}, dir);
    REQUIRE(uncached.code == 0);
    CHECK(uncached.out.find("from the cache") == std::string::npos);
}

TEST_CASE("eval sinusoid --resume refuses another family's run and other options, saying which") {
    TempDir dir;
    REQUIRE(Sinusoid({}, dir).code == 0);
    gpm::ExperimentStore store(dir / "s.sqlite");
    const std::string id = store.FindRun("last", "sinusoid")->id;
    gpm::RunRecord pcfg;
    pcfg.family = "pcfg";
    const std::string pcfg_id = store.CreateRun(pcfg).id;

    RunResult r = Sinusoid({"--resume", pcfg_id}, dir, false);
    CHECK(r.code == 2);
    CHECK(r.err.find("run " + pcfg_id + " is a pcfg run, not a sinusoid run") != std::string::npos);
    r = Sinusoid({"--resume", id, "--seed", "5"}, dir, false);
    CHECK(r.code == 2);
    CHECK(r.err.find("--seed \"5\", but the run used \"4\"") != std::string::npos);
    r = Sinusoid({"--resume", id, "--periods", "3"}, dir, false);
    CHECK(r.code == 2);
    CHECK(r.err.find("--periods \"3\", but the run used \"3,5\"") != std::string::npos);
    r = Sinusoid({"--resume", id, "--family", "sin,xsin", "--trials", "3"}, dir, false);  // the same: fine
    CHECK_MESSAGE(r.code == 0, r.err);
    r = Sinusoid({"--resume", "20990101-000000-0000"}, dir, false);
    CHECK(r.code == 2);
    CHECK(r.err.find("no run \"20990101-000000-0000\"") != std::string::npos);
    r = Sinusoid({"--periods", "3,3"}, dir, false);
    CHECK(r.code == 2);
    CHECK(r.err.find("--periods: 3 is given twice") != std::string::npos);
}

TEST_CASE("eval sinusoid: Ctrl+C stores what finished and exits 130; --resume last gives the uninterrupted table") {
    TempDir dir;
    const std::vector<std::string> args = {"--family", "sin,xsin,decay", "--periods", "3,5", "--trials", "6",
                                           "--model", "builtin:ngram"};
    std::vector<std::string> reference_args = {"eval", "sinusoid", "--quiet", "--store", dir / "ref.sqlite"};
    reference_args.insert(reference_args.end(), args.begin(), args.end());
    const RunResult reference = RunGpm(reference_args, dir.Path());
    REQUIRE(reference.code == 0);

    const std::string store_path = dir / "s.sqlite";
    std::vector<std::string> all = {"eval", "sinusoid", "--quiet", "--store", store_path, "--no-cache"};
    all.insert(all.end(), args.begin(), args.end());
    gpm::test::Child child(all, {{"GPM_TEST_MODEL_DELAY_MS", "20"}}, dir.Path(), "interrupted");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    for (bool sent = false; !sent;) {
        REQUIRE_MESSAGE(child.Running(), "the sweep ended before the chosen point");
        REQUIRE(std::chrono::steady_clock::now() < deadline);
        {
            gpm::ExperimentStore store(store_path);
            const std::vector<gpm::RunListing> runs = store.ListRuns();
            if (!runs.empty() && runs[0].stats.done >= 8) {
                child.Signal(SIGINT);
                sent = true;
            }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    CHECK(child.Wait() == 130);
    CHECK(child.Stdout().find("cancelled after") != std::string::npos);
    CHECK(child.Stdout().find("gpm eval sinusoid --resume ") != std::string::npos);
    {
        gpm::ExperimentStore store(store_path);
        const std::vector<gpm::RunListing> runs = store.ListRuns();
        REQUIRE(runs.size() == 1);
        CHECK(runs[0].run.status == gpm::kRunCancelled);
        CHECK(runs[0].stats.done < 36);
    }
    const RunResult resumed = RunGpm({"eval", "sinusoid", "--quiet", "--store", store_path, "--resume", "last"}, dir.Path());
    REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
    CHECK(RowsOf(resumed.out, "builtin:ngram") == RowsOf(reference.out, "builtin:ngram"));
    CHECK(RowsOf(resumed.out, "builtin:ngram").size() == 6);
    CHECK(resumed.out.find("from earlier attempts") != std::string::npos);
    gpm::ExperimentStore store(store_path);
    CHECK(store.ListRuns()[0].run.status == gpm::kRunFinished);
    CHECK(store.ListRuns()[0].stats.done == 36);
}

TEST_CASE("eval sinusoid --context: prompts that leave too little room are stored as over context, not sent") {
    if (!gpm::AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", gpm::TokenizerInstallHint());
    TempDir dir;
    // 3 periods of context (60 values) fit 150 p50k tokens, 5 periods (100 values) do not.
    const RunResult r = Sinusoid({"--periods", "3,5", "--trials", "2", "--model", "builtin:ngram", "--context", "1150",
                                  "--reserve", "1000", "--encoding", "p50k_base"},
                                 dir, false);
    INFO(r.err);
    REQUIRE(r.code == 0);  // refusals are not model errors
    CHECK(r.out.find("over context 2 trials") != std::string::npos);
    const auto rows = RowsOf(r.out, "builtin:ngram");
    REQUIRE(rows.count("sin 3"));
    REQUIRE(rows.count("sin 5"));
    CHECK(rows.at("sin 3")[0] == "2/2");
    CHECK(rows.at("sin 5")[0] == "0/2");
    gpm::ExperimentStore store(dir / "s.sqlite");
    int refused = 0;
    for (const gpm::ResultRecord& result : store.Results(store.FindRun("last")->id)) {
        if (result.finish_reason != "over_context") continue;
        ++refused;
        CHECK(result.item_key.rfind("sin/p5/", 0) == 0);
        CHECK(result.error.find("prompt tokens + 1000 for the answer > 1150") != std::string::npos);
        CHECK(result.completion.empty());
    }
    CHECK(refused == 2);
    const RunResult bad = Sinusoid({"--context", "1200", "--encoding", "no_such_encoding"}, dir, false);
    CHECK(bad.code == 2);
    CHECK(gpm::test::LineCount(bad.err) == 1);
    CHECK(bad.err.find("no_such_encoding") != std::string::npos);
}
