// The experiment store: round trips, uniqueness, the cache key, CachingModel, the
// store path rules and thread safety.
#include <doctest/doctest.h>

#include <sqlite3.h>

#include <set>
#include <thread>

#include "app/models/caching_model.h"
#include "app/store/experiment_store.h"
#include "app/store/stable_hash.h"
#include "store_test_support.h"

using namespace gpm;
using gpm::test::CountingModel;
using gpm::test::TempDir;

namespace {

RunRecord SampleRun() {
    RunRecord run;
    run.split = "all";
    run.model = "builtin:identity";
    run.server = "builtin";
    run.parameters = R"({"temperature":0.0,"seed":7})";
    run.alphabet = R"({"name":"digits"})";
    run.format = "listing";
    run.seeds = R"({"sampling":7})";
    run.source = "/somewhere/arc";
    run.program_version = "0.1.0";
    run.item_count = 3;
    return run;
}

ResultRecord SampleResult(const std::string& run_id, const std::string& key) {
    ResultRecord r;
    r.run_id = run_id;
    r.item_key = key;
    r.split = "training";
    r.task_id = "007bbfb7";
    r.test_index = 1;
    r.prompt_hash = HashHex(StableHash64("prompt " + key));
    r.seed = 0xFFFFFFFFFFFFFFF0ull;  // above INT64_MAX: must keep its bits
    r.completion = "1, 2\n3, 4\n";
    r.finish_reason = "stop";
    r.answer = "[[1,2],[3,4]]";
    r.correct = true;
    r.score = 1.0;
    r.latency_ms = 12.25;
    r.prompt_tokens = 120;
    r.completion_tokens = -1;
    r.error = "";
    r.decode_error = "";
    r.cached = true;
    return r;
}

CompletionRequest SampleRequest() {
    CompletionRequest request;
    request.prompt = "input:\n1, 2\noutput:\n";
    request.max_tokens = 100;
    request.stop = {"\n---"};
    return request;
}

}  // namespace

TEST_CASE("stable hash: fixed values, field boundaries, tails") {
    // Pinned: stored prompt hashes and cache keys depend on these never changing.
    CHECK(HashHex(StableHash64("")) == "8b2e2585eb236e3f");
    CHECK(HashHex(StableHash64("a")) == "08badfa5034f6d74");
    CHECK(HashHex(StableHash64("input:\n1, 2\noutput:\n")) == "517b8eeb822965cc");
    CHECK(HashHex(StableHash64("The quick brown fox jumps over the lazy dog, again and again.")) == "9dfaa4b640ffd2fe");
    CHECK(StableHash64("a") != StableHash64("a", 1));
    CHECK(StableHash64("a") != StableHash64(std::string("a\0", 2)));
    CHECK(StableHash64("abcdefgh") != StableHash64("abcdefgi"));
    CHECK(StableHash64("abcdefgh12345678") != StableHash64("12345678abcdefgh"));
    // Whole 32-byte blocks swapped: each lane sees its words in another order.
    const std::string block_a(32, 'a'), block_b(32, 'b');
    CHECK(StableHash64(block_a + block_b) != StableHash64(block_b + block_a));
    StableHasher ab_c, a_bc;
    ab_c.AddField("ab");
    ab_c.AddField("c");
    a_bc.AddField("a");
    a_bc.AddField("bc");
    CHECK(ab_c.Finish() != a_bc.Finish());
    // Top-bit differences in two neighbouring words must not cancel.
    std::string x(16, 'a'), y(16, 'a');
    y[7] = static_cast<char>(y[7] ^ 0x80);
    y[15] = static_cast<char>(y[15] ^ 0x80);
    CHECK(StableHash64(x) != StableHash64(y));
    // No collisions among many similar prompts.
    std::set<std::uint64_t> seen;
    for (int i = 0; i < 20000; ++i) seen.insert(StableHash64("input:\n" + std::to_string(i) + "\noutput:\n"));
    CHECK(seen.size() == 20000);
}

TEST_CASE("store: run and result round trip, persisted across reopening") {
    TempDir dir;
    const std::string path = dir / "sub/folder/experiments.sqlite";
    std::string id;
    {
        ExperimentStore store(path);
        const RunRecord run = store.CreateRun(SampleRun());
        id = run.id;
        CHECK(run.id.size() == std::string("20261214-104512-3f9a").size());
        CHECK(run.status == kRunRunning);
        CHECK(run.created_at.size() == std::string("2026-12-14T10:45:12Z").size());
        CHECK(store.InsertResult(SampleResult(id, "training/007bbfb7:1")));
        ResultRecord unscored = SampleResult(id, "training/007bbfb7:0");
        unscored.test_index = 0;
        unscored.correct.reset();
        unscored.score.reset();
        unscored.answer = "null";
        unscored.error = "timeout";
        unscored.cached = false;
        unscored.prompt_tokens = -1;
        CHECK(store.InsertResult(unscored));
        store.SetRunStatus(id, kRunFinished);
    }
    ExperimentStore store(path);
    const auto run = store.FindRun(id);
    REQUIRE(run);
    const RunRecord expected = SampleRun();
    CHECK(run->model == expected.model);
    CHECK(run->server == expected.server);
    CHECK(run->parameters == expected.parameters);
    CHECK(run->alphabet == expected.alphabet);
    CHECK(run->seeds == expected.seeds);
    CHECK(run->source == expected.source);
    CHECK(run->status == kRunFinished);
    CHECK(run->item_count == 3);
    CHECK(store.FindRun("last")->id == id);
    CHECK(store.FindRun("last", "arc")->id == id);
    CHECK_FALSE(store.FindRun("last", "pcfg"));
    CHECK_FALSE(store.FindRun("nope"));

    const auto results = store.Results(id);
    REQUIRE(results.size() == 2);
    // Ordered by test index within the task.
    CHECK(results[0].test_index == 0);
    CHECK_FALSE(results[0].correct);
    CHECK_FALSE(results[0].score);
    CHECK(results[0].error == "timeout");
    CHECK(results[0].prompt_tokens == -1);
    const ResultRecord want = SampleResult(id, "training/007bbfb7:1");
    const ResultRecord& got = results[1];
    CHECK(got.item_key == want.item_key);
    CHECK(got.prompt_hash == want.prompt_hash);
    CHECK(got.seed == want.seed);
    CHECK(got.completion == want.completion);
    CHECK(got.answer == want.answer);
    CHECK(got.correct == std::optional<bool>(true));
    CHECK(got.score == std::optional<double>(1.0));
    CHECK(got.latency_ms == want.latency_ms);
    CHECK(got.prompt_tokens == 120);
    CHECK(got.completion_tokens == -1);
    CHECK(got.cached);
    CHECK_FALSE(got.finished_at.empty());

    const RunStats stats = store.Stats(id);
    CHECK(stats.done == 2);
    CHECK(stats.solved == 1);
    CHECK(stats.cached == 1);
    CHECK(stats.errors == 1);
    const auto listing = store.ListRuns();
    REQUIRE(listing.size() == 1);
    CHECK(listing[0].stats.done == 2);
    CHECK(listing[0].stats.solved == 1);
}

TEST_CASE("store: an item is stored once per run, whatever is retried") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    const std::string a = store.CreateRun(SampleRun()).id;
    const std::string b = store.CreateRun(SampleRun()).id;
    CHECK(a != b);
    CHECK(store.FindRun("last")->id == b);  // newest, even within the same second
    CHECK(store.InsertResult(SampleResult(a, "k:0")));
    ResultRecord again = SampleResult(a, "k:0");
    again.completion = "different";
    CHECK_FALSE(store.InsertResult(again));
    CHECK(store.Results(a).size() == 1);
    CHECK(store.Results(a)[0].completion == "1, 2\n3, 4\n");  // the first one stays
    CHECK(store.InsertResult(SampleResult(b, "k:0")));        // another run may have it
    CHECK(store.ResultKeys(a) == std::vector<std::string>{"k:0"});
    // A result for a run that does not exist is refused.
    CHECK_THROWS_AS(store.InsertResult(SampleResult("no-such-run", "k:0")), StoreError);
}

TEST_CASE("store: many threads insert and look up at once") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    const std::string id = store.CreateRun(SampleRun()).id;
    std::vector<std::thread> threads;
    std::atomic<int> inserted{0};
    for (int t = 0; t < 8; ++t) {
        threads.emplace_back([&, t] {
            for (int i = 0; i < 100; ++i) {
                // Every thread tries every key of its neighbour too: duplicates race.
                for (int k : {t, (t + 1) % 8})
                    if (store.InsertResult(SampleResult(id, std::to_string(k) + ":" + std::to_string(i)))) ++inserted;
                store.PutCached(static_cast<std::uint64_t>(t * 1000 + i), "m", "s", "h", "[]");
                CHECK(store.FindCached(static_cast<std::uint64_t>(t * 1000 + i)));
            }
        });
    }
    for (auto& t : threads) t.join();
    CHECK(inserted == 800);
    CHECK(store.Stats(id).done == 800);
    CHECK(store.CacheSize() == 800);
}

TEST_CASE("store: a store made by a newer gpm, or a file that is not one, is refused") {
    TempDir dir;
    const std::string path = dir / "newer.sqlite";
    { ExperimentStore store(path); }
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
    REQUIRE(sqlite3_exec(db, "PRAGMA user_version=99", nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(db);
    CHECK_THROWS_WITH_AS(ExperimentStore{path}, doctest::Contains("newer gpm"), StoreError);

    const std::string junk = dir / "junk.sqlite";
    gpm::test::WriteText(junk, std::string(4096, 'x'));
    CHECK_THROWS_WITH_AS(ExperimentStore{junk}, doctest::Contains(junk.c_str()), StoreError);
}

namespace {

// A store as schema 1 made it (the released one), with one run and one result; `extra`
// adds columns an unreleased schema 2 had.
void WriteOldStore(const std::string& path, int version, const std::string& extra) {
    static const std::string kSchema1 = R"sql(
CREATE TABLE IF NOT EXISTS runs (
    id              TEXT PRIMARY KEY,
    created_at      TEXT NOT NULL,
    family          TEXT NOT NULL,
    split           TEXT NOT NULL,
    model           TEXT NOT NULL,
    server          TEXT NOT NULL,
    parameters      TEXT NOT NULL,
    alphabet        TEXT NOT NULL,
    format          TEXT NOT NULL,
    seeds           TEXT NOT NULL,
    source          TEXT NOT NULL,
    program_version TEXT NOT NULL,
    status          TEXT NOT NULL CHECK (status IN ('running', 'finished', 'cancelled')),
    item_count      INTEGER NOT NULL,
    updated_at      TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS results (
    run_id            TEXT NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    item_key          TEXT NOT NULL,
    split             TEXT NOT NULL,
    task_id           TEXT NOT NULL,
    test_index        INTEGER NOT NULL,
    prompt_hash       TEXT NOT NULL,
    seed              INTEGER NOT NULL,
    completion        TEXT NOT NULL,
    finish_reason     TEXT NOT NULL,
    answer            TEXT NOT NULL,
    correct           INTEGER,
    score             REAL,
    latency_ms        REAL NOT NULL,
    prompt_tokens     INTEGER,
    completion_tokens INTEGER,
    error             TEXT NOT NULL,
    decode_error      TEXT NOT NULL,
    cached            INTEGER NOT NULL,
    finished_at       TEXT NOT NULL,
    UNIQUE (run_id, item_key)
);
CREATE TABLE IF NOT EXISTS cache (
    key         INTEGER PRIMARY KEY,
    prompt_hash TEXT NOT NULL,
    model       TEXT NOT NULL,
    server      TEXT NOT NULL,
    completions TEXT NOT NULL,
    created_at  TEXT NOT NULL
);
)sql";
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
    REQUIRE(sqlite3_exec(db, kSchema1.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK);
    if (!extra.empty()) REQUIRE(sqlite3_exec(db, extra.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK);
    const std::string rows =
        "INSERT INTO runs VALUES ('old-run', '2026-01-01T00:00:00Z', 'arc', 'all', 'builtin:identity', 'builtin', '{}',"
        " '{}', 'listing', '{}', '/arc', '0.1.0', 'finished', 1, '2026-01-01T00:00:00Z');"
        "INSERT INTO results (run_id, item_key, split, task_id, test_index, prompt_hash, seed, completion, finish_reason,"
        " answer, correct, score, latency_ms, prompt_tokens, completion_tokens, error, decode_error, cached, finished_at)"
        " VALUES ('old-run', 'training/a:0', 'training', 'a', 0, 'h', 7, '1 2', 'stop', '[[1,2]]', 1, 1.0, 3.5, 10, 2,"
        " '', '', 0, '2026-01-01T00:00:01Z');"
        "PRAGMA user_version=" + std::to_string(version) + ";";
    REQUIRE(sqlite3_exec(db, rows.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(db);
}

int UserVersion(const std::string& path) {
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
    sqlite3_stmt* stmt = nullptr;
    REQUIRE(sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &stmt, nullptr) == SQLITE_OK);
    REQUIRE(sqlite3_step(stmt) == SQLITE_ROW);
    const int version = sqlite3_column_int(stmt, 0);
    sqlite3_finalize(stmt);
    sqlite3_close(db);
    return version;
}

}  // namespace

TEST_CASE("store: schema 1 and 2 stores are read read-only as they are, and upgraded to 4 when opened for writing") {
    TempDir dir;
    const struct {
        const char* name;
        int version;
        std::string extra;
    } cases[] = {
        {"schema 1", 1, ""},
        {"schema 2 with error_kind, truncated, tokens", 2,
         "ALTER TABLE results ADD COLUMN error_kind TEXT NOT NULL DEFAULT '';"
         "ALTER TABLE results ADD COLUMN truncated INTEGER NOT NULL DEFAULT 0;"
         "ALTER TABLE results ADD COLUMN tokens TEXT NOT NULL DEFAULT '';"},
        {"schema 2 with input_hash", 2, "ALTER TABLE results ADD COLUMN input_hash TEXT NOT NULL DEFAULT '';"},
        {"schema 3", 3,
         "ALTER TABLE results ADD COLUMN error_kind TEXT NOT NULL DEFAULT '';"
         "ALTER TABLE results ADD COLUMN truncated INTEGER NOT NULL DEFAULT 0;"
         "ALTER TABLE results ADD COLUMN tokens TEXT NOT NULL DEFAULT '';"
         "ALTER TABLE results ADD COLUMN input_hash TEXT NOT NULL DEFAULT '';"},
    };
    int n = 0;
    for (const auto& c : cases) {
        CAPTURE(c.name);
        const std::string path = dir / ("old" + std::to_string(n++) + ".sqlite");
        WriteOldStore(path, c.version, c.extra);
        {
            ExperimentStore store(path, ExperimentStore::ReadOnly{});
            const auto results = store.Results("old-run");
            REQUIRE(results.size() == 1);
            CHECK(results[0].completion == "1 2");
            CHECK(results[0].error_kind.empty());
            CHECK_FALSE(results[0].truncated);
            CHECK(results[0].tokens.empty());
            CHECK(results[0].input_hash.empty());
        }
        CHECK(UserVersion(path) == c.version);  // read-only changed nothing
        {
            ExperimentStore store(path);
            CHECK(store.Results("old-run").size() == 1);
            ResultRecord r = SampleResult("old-run", "training/b:0");
            r.error_kind = "timeout";
            r.truncated = true;
            r.tokens = R"([["1",-0.5,[]]])";
            r.input_hash = "abc";
            CHECK(store.InsertResult(r));
            // Schema 4: the runs table was built anew with its rows (and their results
            // stayed), it takes the batch statuses, and the batches table is there.
            CHECK(store.FindRun("old-run")->status == kRunFinished);
            store.SetRunStatus("old-run", kRunExported);
            CHECK(store.FindRun("old-run")->status == kRunExported);
            BatchRecord batch;
            batch.run_id = "old-run";
            batch.file = "requests.jsonl";
            batch.lines = 1;
            store.PutBatch(batch);
            REQUIRE(store.Batches("old-run").size() == 1);
            CHECK(store.Batches("old-run")[0].file == "requests.jsonl");
        }
        CHECK(UserVersion(path) == 4);
        ExperimentStore again(path, ExperimentStore::ReadOnly{});
        const auto results = again.Results("old-run");
        REQUIRE(results.size() == 2);
        const ResultRecord& added = results[0].item_key == "training/b:0" ? results[0] : results[1];
        CHECK(added.error_kind == "timeout");
        CHECK(added.truncated);
        CHECK(added.tokens == R"([["1",-0.5,[]]])");
        CHECK(added.input_hash == "abc");
    }
}

TEST_CASE("store path: --store, then GPM_STORE, then XDG_DATA_HOME, then HOME") {
    const auto save = [](const char* name) -> std::optional<std::string> {
        const char* v = std::getenv(name);
        return v ? std::optional<std::string>(v) : std::nullopt;
    };
    const auto restore = [](const char* name, const std::optional<std::string>& v) {
        if (v)
            setenv(name, v->c_str(), 1);
        else
            unsetenv(name);
    };
    const auto store = save("GPM_STORE"), xdg = save("XDG_DATA_HOME"), home = save("HOME");
    setenv("GPM_STORE", "/tmp/a.sqlite", 1);
    setenv("XDG_DATA_HOME", "/tmp/xdg", 1);
    setenv("HOME", "/tmp/home", 1);
    CHECK(ResolveStorePath("x.sqlite") == "x.sqlite");
    CHECK(ResolveStorePath("") == "/tmp/a.sqlite");
    unsetenv("GPM_STORE");
    CHECK(ResolveStorePath("") == "/tmp/xdg/gpm/experiments.sqlite");
    setenv("XDG_DATA_HOME", "relative/is/ignored", 1);
    CHECK(ResolveStorePath("") == "/tmp/home/.local/share/gpm/experiments.sqlite");
    unsetenv("XDG_DATA_HOME");
    unsetenv("HOME");
    CHECK_THROWS_AS(ResolveStorePath(""), StoreError);
    restore("GPM_STORE", store);
    restore("XDG_DATA_HOME", xdg);
    restore("HOME", home);
}

TEST_CASE("cache key: every parameter, the model, the server and the prompt count") {
    const CompletionRequest base = SampleRequest();
    const std::uint64_t key = CompletionCacheKey("m", "builtin", "", base);
    CHECK(key == CompletionCacheKey("m", "builtin", "", base));
    const auto differs = [&](const CompletionRequest& r) { return CompletionCacheKey("m", "builtin", "", r) != key; };
    CompletionRequest r = base;
    r.temperature = 0.5;
    CHECK(differs(r));
    r = base;
    r.temperature = -0.0;  // the same greedy decoding
    CHECK_FALSE(differs(r));
    r = base;
    r.seed = 1;
    CHECK(differs(r));
    r = base;
    r.prompt += " ";
    CHECK(differs(r));
    r = base;
    r.top_p = 0.9;
    CHECK(differs(r));
    r = base;
    r.max_tokens = 101;
    CHECK(differs(r));
    r = base;
    r.samples = 2;
    CHECK(differs(r));
    r = base;
    r.logprobs = 5;
    CHECK(differs(r));
    r = base;
    r.stop = {"\ninput:"};
    CHECK(differs(r));
    r = base;
    r.constraint = OutputConstraint{{"a", "b"}, "", ""};
    CHECK(differs(r));
    CHECK(CompletionCacheKey("other", "builtin", "", base) != key);
    CHECK(CompletionCacheKey("m", "http://127.0.0.1:8080/v1", "", base) != key);
    CHECK(CompletionCacheKey("m", "builtin", "chat", base) != key);
    // The structured prompt is what the text was made from, not part of the key.
    r = base;
    r.structured = StructuredPrompt{};
    CHECK_FALSE(differs(r));
}

TEST_CASE("completions survive the cache entry format") {
    std::vector<Completion> in(2);
    in[0].text = "1, 2\n";
    in[0].finish_reason = "stop";
    in[0].latency_ms = 33.5;
    in[0].prompt_tokens = 40;
    in[0].completion_tokens = 4;
    in[0].tokens = {{"1", -0.25, {{"1", -0.25}, {"2", -2.0}}}, {",", -1.5, {}}};
    in[1].text = "\xE6\x85\xB6";
    in[1].finish_reason = "length";
    const auto out = CompletionsFromJson(CompletionsToJson(in));
    REQUIRE(out.size() == 2);
    CHECK(out[0].text == in[0].text);
    CHECK(out[0].latency_ms == 33.5);
    CHECK(out[0].prompt_tokens == 40);
    CHECK(out[0].completion_tokens == 4);
    REQUIRE(out[0].tokens.size() == 2);
    CHECK(out[0].tokens[1].token == ",");
    CHECK(out[0].tokens[1].logprob == -1.5);
    REQUIRE(out[0].tokens[0].top.size() == 2);  // the alternatives survive the cache
    CHECK(out[0].tokens[0].top[1].first == "2");
    CHECK(out[0].tokens[0].top[1].second == -2.0);
    CHECK(out[0].tokens[1].top.empty());
    CHECK(out[1].text == in[1].text);
    CHECK(out[1].prompt_tokens == -1);
    CHECK_THROWS(CompletionsFromJson("{"));
    CHECK_THROWS(CompletionsFromJson("[]"));
}

TEST_CASE("CachingModel: a repeated request is answered from the store, marked cached") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    CountingModel inner;
    CachingModel model(inner, store, "builtin");
    const CompletionRequest request = SampleRequest();

    const auto first = model.Complete(request);
    REQUIRE(first.size() == 1);
    CHECK_FALSE(first[0].cached);
    CHECK(inner.calls == 1);
    const auto second = model.Complete(request);
    REQUIRE(second.size() == 1);
    CHECK(second[0].cached);
    CHECK(second[0].text == first[0].text);
    CHECK(second[0].finish_reason == first[0].finish_reason);
    CHECK(second[0].prompt_tokens == first[0].prompt_tokens);
    CHECK(inner.calls == 1);
    CHECK(model.Hits() == 1);
    CHECK(model.Misses() == 1);

    // Each of these misses: the inner model is asked again.
    CompletionRequest changed = request;
    changed.seed = 9;
    model.Complete(changed);
    CHECK(inner.calls == 2);
    changed = request;
    changed.prompt = "input:\n2, 1\noutput:\n";
    model.Complete(changed);
    CHECK(inner.calls == 3);
    CachingModel other_server(inner, store, "http://127.0.0.1:9/v1");
    other_server.Complete(request);
    CHECK(inner.calls == 4);
    CountingModel other_inner("test:other");
    CachingModel other_model(other_inner, store, "builtin");
    other_model.Complete(request);
    CHECK(other_inner.calls == 1);
    // A second CachingModel on the same store and model shares the entries.
    CachingModel again(inner, store, "builtin");
    CHECK(again.Complete(request)[0].cached);
    CHECK(inner.calls == 4);
}

TEST_CASE("CachingModel: temperature > 0 and --no-cache bypass it; failures are not cached") {
    TempDir dir;
    ExperimentStore store(dir / "s.sqlite");
    CountingModel inner;
    CompletionRequest warm = SampleRequest();
    warm.temperature = 0.7;

    CachingModel automatic(inner, store, "builtin");
    CHECK_FALSE(automatic.Allowed(warm));
    automatic.Complete(warm);
    CHECK_FALSE(automatic.Complete(warm)[0].cached);
    CHECK(inner.calls == 2);
    CHECK(store.CacheSize() == 0);

    CachingModel always(inner, store, "builtin", "", CachePolicy::Always);
    always.Complete(warm);
    CHECK(always.Complete(warm)[0].cached);
    CHECK(inner.calls == 3);

    CachingModel off(inner, store, "builtin", "", CachePolicy::Off);
    const CompletionRequest greedy = SampleRequest();
    off.Complete(greedy);
    off.Complete(greedy);
    CHECK(inner.calls == 5);
    CHECK(store.CacheSize() == 1);  // Off writes nothing either

    inner.fail = true;
    automatic.Complete(greedy);
    automatic.Complete(greedy);
    CHECK(inner.calls == 7);
    inner.fail = false;
    automatic.Complete(greedy);
    CHECK(automatic.Complete(greedy)[0].cached);
    CHECK(inner.calls == 8);
}

TEST_CASE("store: DeleteRun removes the run and its results, keeps the cache and other runs") {
    gpm::test::TempDir dir;
    gpm::ExperimentStore store(dir / "s.sqlite");
    gpm::RunRecord a = store.CreateRun(gpm::RunRecord{});
    gpm::RunRecord b = store.CreateRun(gpm::RunRecord{});
    for (const gpm::RunRecord* run : {&a, &b}) {
        gpm::ResultRecord r;
        r.run_id = run->id;
        r.item_key = "x:0";
        CHECK(store.InsertResult(r));
    }
    store.PutCached(7, "builtin:identity", "builtin", "h", "[]");
    CHECK(store.DeleteRun(a.id));
    CHECK_FALSE(store.FindRun(a.id).has_value());
    CHECK(store.Results(a.id).empty());
    CHECK(store.Results(b.id).size() == 1);
    CHECK(store.CacheSize() == 1);
    CHECK_FALSE(store.DeleteRun(a.id));  // gone already
    CHECK_FALSE(store.DeleteRun("no-such-run"));
}
