// The experiment store on SQLite.
//
// Sections: paths and time · statements · schema and opening · runs · results · cache
#include "app/store/experiment_store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include "app/store/stable_hash.h"

namespace gpm {

// ---- paths and time ----------------------------------------------------------------

std::string ResolveStorePath(const std::string& cli_path) {
    if (!cli_path.empty()) return cli_path;
    if (const char* env = std::getenv("GPM_STORE"); env && *env) return env;
    // XDG: a relative XDG_DATA_HOME is invalid and must be ignored.
    if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && xdg[0] == '/')
        return std::string(xdg) + "/gpm/experiments.sqlite";
    if (const char* home = std::getenv("HOME"); home && *home)
        return std::string(home) + "/.local/share/gpm/experiments.sqlite";
    throw StoreError("no place for the experiment store: set GPM_STORE, XDG_DATA_HOME or HOME, or pass --store FILE");
}

namespace {

std::tm UtcNow() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    return tm;
}

std::string FormatTime(const std::tm& tm, const char* pattern) {
    char buffer[64];
    const size_t n = std::strftime(buffer, sizeof buffer, pattern, &tm);
    return std::string(buffer, n);
}

// Not a random choice of the experiment, only a name: time, pid and a counter are
// enough to make it unique, and CreateRun retries if it is not.
std::string NewRunId(const std::tm& tm, int attempt) {
    static std::atomic<std::uint64_t> counter{0};
    StableHasher hasher;
    hasher.AddU64(static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()));
    hasher.AddU64(static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count()));
    hasher.AddU64(static_cast<std::uint64_t>(getpid()));
    hasher.AddU64(counter++);
    hasher.AddU64(static_cast<std::uint64_t>(attempt));
    return FormatTime(tm, "%Y%m%d-%H%M%S-") + HashHex(hasher.Finish()).substr(0, 4);
}

}  // namespace

std::string UtcTimestamp() { return FormatTime(UtcNow(), "%Y-%m-%dT%H:%M:%SZ"); }

// ---- statements ----------------------------------------------------------------------

class ExperimentStore::Statement {
public:
    Statement(sqlite3* db, const char* sql) : m_db(db) {
        if (sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &m_stmt, nullptr) != SQLITE_OK)
            throw StoreError(std::string("cannot prepare statement: ") + sqlite3_errmsg(db));
    }
    ~Statement() { sqlite3_finalize(m_stmt); }
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    sqlite3_stmt* Get() const { return m_stmt; }
    sqlite3* Db() const { return m_db; }

private:
    sqlite3* m_db;
    sqlite3_stmt* m_stmt = nullptr;
};

namespace {

// Resets and unbinds a prepared statement when the use of it ends, however it ends.
class Use {
public:
    explicit Use(sqlite3_stmt* stmt) : m_stmt(stmt) {}
    ~Use() {
        sqlite3_reset(m_stmt);
        sqlite3_clear_bindings(m_stmt);
    }
    Use(const Use&) = delete;
    Use& operator=(const Use&) = delete;

    Use& Text(int i, const std::string& value) {
        sqlite3_bind_text(m_stmt, i, value.data(), static_cast<int>(value.size()), SQLITE_STATIC);
        return *this;
    }
    Use& Int(int i, long long value) {
        sqlite3_bind_int64(m_stmt, i, value);
        return *this;
    }
    Use& Real(int i, double value) {
        sqlite3_bind_double(m_stmt, i, value);
        return *this;
    }
    Use& Null(int i) {
        sqlite3_bind_null(m_stmt, i);
        return *this;
    }
    // SQLITE_ROW, SQLITE_DONE or an error code.
    int Step() { return sqlite3_step(m_stmt); }

    std::string ColumnText(int i) const {
        const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(m_stmt, i));
        return text ? std::string(text, static_cast<size_t>(sqlite3_column_bytes(m_stmt, i))) : std::string();
    }
    long long ColumnInt(int i) const { return sqlite3_column_int64(m_stmt, i); }
    double ColumnReal(int i) const { return sqlite3_column_double(m_stmt, i); }
    bool ColumnNull(int i) const { return sqlite3_column_type(m_stmt, i) == SQLITE_NULL; }

private:
    sqlite3_stmt* m_stmt;
};

// SQLite keeps signed 64-bit integers; hashes and seeds keep their bit pattern.
long long AsSigned(std::uint64_t v) { return static_cast<long long>(v); }
std::uint64_t AsUnsigned(long long v) { return static_cast<std::uint64_t>(v); }

enum StatementId {
    kInsertRun,
    kFindRunById,
    kFindLastRun,
    kFindLastRunOfFamily,
    kSetStatus,
    kSetItemCount,
    kListRuns,
    kStats,
    kInsertResult,
    kResults,
    kResultKeys,
    kFindCached,
    kPutCached,
    kCacheSize,
    kDeleteRun,
    kDeleteResult,
    kPutBatch,
    kBatches,
    kStatementCount
};

constexpr const char* kRunColumns =
    "id, created_at, family, split, model, server, parameters, alphabet, format, seeds, source, "
    "program_version, status, item_count";

std::string RunSelect(const char* rest) { return std::string("SELECT ") + kRunColumns + " FROM runs " + rest; }

constexpr const char* kResultColumns =
    "run_id, item_key, split, task_id, test_index, prompt_hash, seed, completion, finish_reason, answer, correct, "
    "score, latency_ms, prompt_tokens, completion_tokens, error, decode_error, cached, finished_at, error_kind, "
    "truncated, tokens, input_hash";

// "split = excluded.split, ...": a redone item replaces its stored model error.
std::string UpdateAll() {
    std::string set;
    std::string columns = kResultColumns;
    for (std::size_t at = 0; at < columns.size();) {
        std::size_t end = columns.find(',', at);
        if (end == std::string::npos) end = columns.size();
        std::string name = columns.substr(at, end - at);
        name.erase(0, name.find_first_not_of(' '));
        if (name != "run_id" && name != "item_key") set += (set.empty() ? "" : ", ") + name + " = excluded." + name;
        at = end + 1;
    }
    return set;
}

RunRecord ReadRun(const Use& row, int first = 0) {
    RunRecord run;
    int c = first;
    run.id = row.ColumnText(c++);
    run.created_at = row.ColumnText(c++);
    run.family = row.ColumnText(c++);
    run.split = row.ColumnText(c++);
    run.model = row.ColumnText(c++);
    run.server = row.ColumnText(c++);
    run.parameters = row.ColumnText(c++);
    run.alphabet = row.ColumnText(c++);
    run.format = row.ColumnText(c++);
    run.seeds = row.ColumnText(c++);
    run.source = row.ColumnText(c++);
    run.program_version = row.ColumnText(c++);
    run.status = row.ColumnText(c++);
    run.item_count = static_cast<int>(row.ColumnInt(c++));
    return run;
}

// The runs table under `name` (the upgrade to 4 builds it anew: SQLite cannot change
// a CHECK in place).
std::string RunsTable(const char* name) {
    return std::string("CREATE TABLE IF NOT EXISTS ") + name + R"sql( (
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
    status          TEXT NOT NULL CHECK (status IN ('running', 'finished', 'cancelled', 'exported', 'submitted')),
    item_count      INTEGER NOT NULL,
    updated_at      TEXT NOT NULL
);
)sql";
}

constexpr const char* kSchema = R"sql(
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
    error_kind        TEXT NOT NULL DEFAULT '',
    truncated         INTEGER NOT NULL DEFAULT 0,
    tokens            TEXT NOT NULL DEFAULT '',
    input_hash        TEXT NOT NULL DEFAULT '',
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
CREATE TABLE IF NOT EXISTS batches (
    run_id         TEXT NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    part           INTEGER NOT NULL,
    file           TEXT NOT NULL,
    lines          INTEGER NOT NULL,
    base_url       TEXT NOT NULL,
    input_file_id  TEXT NOT NULL,
    batch_id       TEXT NOT NULL,
    status         TEXT NOT NULL,
    output_file_id TEXT NOT NULL,
    error_file_id  TEXT NOT NULL,
    updated_at     TEXT NOT NULL,
    PRIMARY KEY (run_id, part)
);
)sql";

// 2 (never released; two branches each made one) and 3 added the results columns
// below: error_kind, truncated and tokens (per-token logprobs), and input_hash (the
// task hash a resume compares). Schema 1 and 2 stores gain the ones they lack when
// opened for writing; opened read-only they read them as the defaults.
// 4 added the run statuses exported and submitted (batch files, app/batch/) and the
// batches table; older stores get both when opened for writing (the runs table is
// built anew with its rows), and read the same as before when opened read-only.
constexpr int kSchemaVersion = 4;

struct AddedColumn {
    const char* name;
    const char* definition;
    const char* absent;  // what a store without the column reads
};
constexpr AddedColumn kAddedResultColumns[] = {
    {"error_kind", "TEXT NOT NULL DEFAULT ''", "''"},
    {"truncated", "INTEGER NOT NULL DEFAULT 0", "0"},
    {"tokens", "TEXT NOT NULL DEFAULT ''", "''"},
    {"input_hash", "TEXT NOT NULL DEFAULT ''", "''"},
};

std::vector<std::string> ResultsTableColumns(sqlite3* db) {
    std::vector<std::string> names;
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA table_info(results)", -1, &stmt, nullptr) != SQLITE_OK) return names;
    while (sqlite3_step(stmt) == SQLITE_ROW)
        if (const unsigned char* name = sqlite3_column_text(stmt, 1)) names.emplace_back(reinterpret_cast<const char*>(name));
    sqlite3_finalize(stmt);
    return names;
}

bool TableExists(sqlite3* db, const char* name) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?1", -1, &stmt, nullptr) !=
        SQLITE_OK)
        return false;
    sqlite3_bind_text(stmt, 1, name, -1, SQLITE_STATIC);
    const bool found = sqlite3_step(stmt) == SQLITE_ROW;
    sqlite3_finalize(stmt);
    return found;
}

bool Has(const std::vector<std::string>& names, const char* name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

// ---- schema and opening -------------------------------------------------------------

ExperimentStore::ExperimentStore(const std::string& path) : ExperimentStore(path, false) {}

ExperimentStore::ExperimentStore(const std::string& path, ReadOnly) : ExperimentStore(path, true) {}

ExperimentStore::ExperimentStore(const std::string& path, bool read_only) : m_path(path) {
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty() && !read_only) std::filesystem::create_directories(parent, ec);
    const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(path.c_str(), &m_db, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
        const std::string message = m_db ? sqlite3_errmsg(m_db) : "out of memory";
        sqlite3_close(m_db);
        m_db = nullptr;
        throw StoreError(path + ": cannot open the experiment store: " + message);
    }
    try {
        sqlite3_busy_timeout(m_db, 5000);
        sqlite3_extended_result_codes(m_db, 1);
        const auto schema_version = [&] {
            int version = 0;
            sqlite3_stmt* stmt = nullptr;
            if (sqlite3_prepare_v2(m_db, "PRAGMA user_version", -1, &stmt, nullptr) != SQLITE_OK) Fail("schema version");
            if (sqlite3_step(stmt) == SQLITE_ROW) version = sqlite3_column_int(stmt, 0);
            sqlite3_finalize(stmt);
            return version;
        };
        const auto newer = [&](int version) {
            return StoreError(path + ": made by a newer gpm (schema " + std::to_string(version) + ", this one knows " +
                              std::to_string(kSchemaVersion) + ")");
        };
        if (read_only) {
            // Nothing is set or created: the file, its folder or the disk may be read-only.
            const int version = schema_version();
            if (version > kSchemaVersion) throw newer(version);
            if (version < 1)
                throw StoreError(path + ": schema " + std::to_string(version) + " is older than this gpm's (" +
                                 std::to_string(kSchemaVersion) + "); a command that writes (gpm eval ...) upgrades it");
        } else {
            sqlite3_stmt* stmt = nullptr;
            if (sqlite3_prepare_v2(m_db, "PRAGMA journal_mode=WAL", -1, &stmt, nullptr) != SQLITE_OK)
                Fail("journal mode");
            const int rc = sqlite3_step(stmt);
            const std::string mode =
                rc == SQLITE_ROW ? reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)) : "";
            sqlite3_finalize(stmt);
            if (rc != SQLITE_ROW) Fail("journal mode");
            if (mode != "wal") throw StoreError(path + ": the store needs WAL mode, SQLite gave \"" + mode + "\"");
            Exec("PRAGMA synchronous=NORMAL");
            // Off while the schema is made or upgraded: rebuilding the runs table drops the
            // old one, which would otherwise delete every result with it (ON DELETE CASCADE).
            Exec("PRAGMA foreign_keys=OFF");
            // Two processes creating the store at once: the second waits, then sees it.
            Exec("BEGIN IMMEDIATE");
            const int version = schema_version();
            if (version > kSchemaVersion) {
                Exec("ROLLBACK");
                throw newer(version);
            }
            Exec(RunsTable("runs").c_str());
            Exec(kSchema);
            if (version >= 1 && version < 4) {
                Exec(RunsTable("runs_v4").c_str());
                Exec(("INSERT INTO runs_v4 (" + std::string(kRunColumns) + ", updated_at) SELECT " + kRunColumns +
                      ", updated_at FROM runs").c_str());
                Exec("DROP TABLE runs");
                Exec("ALTER TABLE runs_v4 RENAME TO runs");
            }
            if (version >= 1 && version < kSchemaVersion) {
                const std::vector<std::string> present = ResultsTableColumns(m_db);
                for (const AddedColumn& c : kAddedResultColumns)
                    if (!Has(present, c.name))
                        Exec(("ALTER TABLE results ADD COLUMN " + std::string(c.name) + " " + c.definition).c_str());
            }
            Exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
            Exec("COMMIT");
            Exec("PRAGMA foreign_keys=ON");
        }
        // The SELECT list of results: kResultColumns, with the columns this file lacks
        // (read-only, not upgraded) read as their defaults.
        {
            const std::vector<std::string> present = ResultsTableColumns(m_db);
            std::string select = kResultColumns;
            for (const AddedColumn& c : kAddedResultColumns) {
                if (Has(present, c.name)) continue;
                const std::string name = c.name;
                for (std::size_t at = select.find(name); at != std::string::npos; at = select.find(name, at + 1)) {
                    const bool starts = at == 0 || select[at - 1] == ' ' || select[at - 1] == ',';
                    const std::size_t end = at + name.size();
                    const bool ends = end == select.size() || select[end] == ',';
                    if (starts && ends) {
                        select.replace(at, name.size(), c.absent);
                        break;
                    }
                }
            }
            m_result_select = select;
        }

        std::string statements[kStatementCount];
        statements[kInsertRun] =
            std::string("INSERT INTO runs (") + kRunColumns +
            ", updated_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?2)";
        statements[kFindRunById] = RunSelect("WHERE id = ?1");
        statements[kFindLastRun] = RunSelect("ORDER BY created_at DESC, rowid DESC LIMIT 1");
        statements[kFindLastRunOfFamily] = RunSelect("WHERE family = ?1 ORDER BY created_at DESC, rowid DESC LIMIT 1");
        statements[kSetStatus] = "UPDATE runs SET status = ?2, updated_at = ?3 WHERE id = ?1";
        statements[kSetItemCount] = "UPDATE runs SET item_count = ?2, updated_at = ?3 WHERE id = ?1";
        statements[kListRuns] = std::string("SELECT ") + kRunColumns +
                                ", (SELECT COUNT(*) FROM results WHERE run_id = runs.id),"
                                " (SELECT COUNT(*) FROM results WHERE run_id = runs.id AND correct = 1),"
                                " (SELECT COUNT(*) FROM results WHERE run_id = runs.id AND cached = 1),"
                                " (SELECT COUNT(*) FROM results WHERE run_id = runs.id AND error <> '')"
                                " FROM runs ORDER BY created_at DESC, rowid DESC LIMIT ?1";
        statements[kStats] =
            "SELECT COUNT(*), COALESCE(SUM(correct = 1), 0), COALESCE(SUM(cached = 1), 0),"
            " COALESCE(SUM(error <> ''), 0) FROM results WHERE run_id = ?1";
        statements[kInsertResult] =
            std::string("INSERT INTO results (") + kResultColumns +
            ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, "
            "?18, ?19, ?20, ?21, ?22, ?23) ON CONFLICT (run_id, item_key) DO UPDATE SET " +
            UpdateAll() + " WHERE results.error <> ''";
        statements[kResults] = std::string("SELECT ") + m_result_select +
                               " FROM results WHERE run_id = ?1 ORDER BY split, task_id, test_index, item_key";
        statements[kResultKeys] = "SELECT item_key FROM results WHERE run_id = ?1 ORDER BY item_key";
        statements[kFindCached] = "SELECT completions FROM cache WHERE key = ?1";
        statements[kPutCached] =
            "INSERT OR REPLACE INTO cache (key, prompt_hash, model, server, completions, created_at)"
            " VALUES (?1, ?2, ?3, ?4, ?5, ?6)";
        statements[kCacheSize] = "SELECT COUNT(*) FROM cache";
        statements[kDeleteRun] = "DELETE FROM runs WHERE id = ?1";
        statements[kDeleteResult] = "DELETE FROM results WHERE run_id = ?1 AND item_key = ?2";  // its results go with it (ON DELETE CASCADE)
        statements[kPutBatch] =
            "INSERT OR REPLACE INTO batches (run_id, part, file, lines, base_url, input_file_id, batch_id, status,"
            " output_file_id, error_file_id, updated_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)";
        statements[kBatches] =
            "SELECT run_id, part, file, lines, base_url, input_file_id, batch_id, status, output_file_id, error_file_id"
            " FROM batches WHERE run_id = ?1 ORDER BY part";
        if (read_only && !TableExists(m_db, "batches")) statements[kPutBatch].clear(), statements[kBatches].clear();
        // An older store opened read-only lacks columns the insert names: never prepared,
        // as nothing is written through a read-only opening anyway.
        if (read_only && m_result_select != kResultColumns) statements[kInsertResult].clear();
        for (const auto& sql : statements)
            m_statements.push_back(sql.empty() ? nullptr : std::make_unique<Statement>(m_db, sql.c_str()));
    } catch (const std::exception& e) {
        m_statements.clear();
        sqlite3_close(m_db);
        m_db = nullptr;
        const std::string what = e.what();
        throw StoreError(what.rfind(path, 0) == 0 ? what : path + ": " + what);
    }
}

ExperimentStore::~ExperimentStore() {
    m_statements.clear();
    if (m_db) sqlite3_close(m_db);
}

void ExperimentStore::Exec(const char* sql) {
    char* message = nullptr;
    if (sqlite3_exec(m_db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
        const std::string text = message ? message : sqlite3_errmsg(m_db);
        sqlite3_free(message);
        throw StoreError(m_path + ": " + text);
    }
}

void ExperimentStore::Fail(const std::string& what) const {
    throw StoreError(m_path + ": " + what + ": " + sqlite3_errmsg(m_db));
}

ExperimentStore::Statement& ExperimentStore::Prepared(int which) {
    const auto& statement = m_statements[static_cast<size_t>(which)];
    if (!statement) throw StoreError(m_path + ": opened read-only, and older than this gpm's schema: cannot write to it");
    return *statement;
}

// ---- runs ---------------------------------------------------------------------------

RunRecord ExperimentStore::CreateRun(RunRecord run) {
    std::lock_guard<std::mutex> lock(m_mutex);
    const std::tm now = UtcNow();
    run.created_at = FormatTime(now, "%Y-%m-%dT%H:%M:%SZ");
    run.status = kRunRunning;
    const bool fixed_id = !run.id.empty();
    for (int attempt = 0;; ++attempt) {
        if (!fixed_id) run.id = NewRunId(now, attempt);
        Use use(Prepared(kInsertRun).Get());
        use.Text(1, run.id).Text(2, run.created_at).Text(3, run.family).Text(4, run.split).Text(5, run.model);
        use.Text(6, run.server).Text(7, run.parameters).Text(8, run.alphabet).Text(9, run.format).Text(10, run.seeds);
        use.Text(11, run.source).Text(12, run.program_version).Text(13, run.status).Int(14, run.item_count);
        const int rc = use.Step();
        if (rc == SQLITE_DONE) return run;
        if (rc == SQLITE_CONSTRAINT_PRIMARYKEY && !fixed_id && attempt < 20) continue;
        Fail("cannot store run " + run.id);
    }
}

std::optional<RunRecord> ExperimentStore::FindRun(const std::string& id_or_last, const std::string& family) {
    std::lock_guard<std::mutex> lock(m_mutex);
    const bool last = id_or_last == "last";
    Use use(Prepared(last ? (family.empty() ? kFindLastRun : kFindLastRunOfFamily) : kFindRunById).Get());
    if (!last)
        use.Text(1, id_or_last);
    else if (!family.empty())
        use.Text(1, family);
    const int rc = use.Step();
    if (rc == SQLITE_ROW) return ReadRun(use);
    if (rc != SQLITE_DONE) Fail("cannot read runs");
    return std::nullopt;
}

void ExperimentStore::SetRunStatus(const std::string& id, const std::string& status) {
    std::lock_guard<std::mutex> lock(m_mutex);
    const std::string now = UtcTimestamp();
    Use use(Prepared(kSetStatus).Get());
    use.Text(1, id).Text(2, status).Text(3, now);
    if (use.Step() != SQLITE_DONE) Fail("cannot set the status of run " + id);
}

bool ExperimentStore::DeleteRun(const std::string& id) {
    std::lock_guard<std::mutex> lock(m_mutex);
    Use use(Prepared(kDeleteRun).Get());
    use.Text(1, id);
    if (use.Step() != SQLITE_DONE) Fail("cannot delete run " + id);
    return sqlite3_changes(m_db) > 0;
}

void ExperimentStore::SetItemCount(const std::string& id, int item_count) {
    std::lock_guard<std::mutex> lock(m_mutex);
    const std::string now = UtcTimestamp();
    Use use(Prepared(kSetItemCount).Get());
    use.Text(1, id).Int(2, item_count).Text(3, now);
    if (use.Step() != SQLITE_DONE) Fail("cannot update run " + id);
}

std::vector<RunListing> ExperimentStore::ListRuns(int limit) {
    std::lock_guard<std::mutex> lock(m_mutex);
    Use use(Prepared(kListRuns).Get());
    use.Int(1, limit > 0 ? limit : -1);
    std::vector<RunListing> runs;
    int rc;
    while ((rc = use.Step()) == SQLITE_ROW) {
        RunListing listing;
        listing.run = ReadRun(use);
        listing.stats.done = static_cast<int>(use.ColumnInt(14));
        listing.stats.solved = static_cast<int>(use.ColumnInt(15));
        listing.stats.cached = static_cast<int>(use.ColumnInt(16));
        listing.stats.errors = static_cast<int>(use.ColumnInt(17));
        runs.push_back(std::move(listing));
    }
    if (rc != SQLITE_DONE) Fail("cannot list runs");
    return runs;
}

RunStats ExperimentStore::Stats(const std::string& run_id) {
    std::lock_guard<std::mutex> lock(m_mutex);
    Use use(Prepared(kStats).Get());
    use.Text(1, run_id);
    if (use.Step() != SQLITE_ROW) Fail("cannot count the results of run " + run_id);
    RunStats stats;
    stats.done = static_cast<int>(use.ColumnInt(0));
    stats.solved = static_cast<int>(use.ColumnInt(1));
    stats.cached = static_cast<int>(use.ColumnInt(2));
    stats.errors = static_cast<int>(use.ColumnInt(3));
    return stats;
}

// ---- results ------------------------------------------------------------------------

bool ExperimentStore::InsertResult(const ResultRecord& r) {
    std::lock_guard<std::mutex> lock(m_mutex);
    const std::string finished_at = r.finished_at.empty() ? UtcTimestamp() : r.finished_at;
    Use use(Prepared(kInsertResult).Get());
    use.Text(1, r.run_id).Text(2, r.item_key).Text(3, r.split).Text(4, r.task_id).Int(5, r.test_index);
    use.Text(6, r.prompt_hash).Int(7, AsSigned(r.seed)).Text(8, r.completion).Text(9, r.finish_reason);
    use.Text(10, r.answer);
    if (r.correct)
        use.Int(11, *r.correct ? 1 : 0);
    else
        use.Null(11);
    if (r.score)
        use.Real(12, *r.score);
    else
        use.Null(12);
    use.Real(13, r.latency_ms);
    if (r.prompt_tokens >= 0)
        use.Int(14, r.prompt_tokens);
    else
        use.Null(14);
    if (r.completion_tokens >= 0)
        use.Int(15, r.completion_tokens);
    else
        use.Null(15);
    use.Text(16, r.error).Text(17, r.decode_error).Int(18, r.cached ? 1 : 0).Text(19, finished_at);
    use.Text(20, r.error_kind).Int(21, r.truncated ? 1 : 0).Text(22, r.tokens).Text(23, r.input_hash);
    if (use.Step() != SQLITE_DONE) Fail("cannot store result " + r.item_key + " of run " + r.run_id);
    return sqlite3_changes(m_db) > 0;
}

std::vector<ResultRecord> ExperimentStore::Results(const std::string& run_id) {
    std::lock_guard<std::mutex> lock(m_mutex);
    Use use(Prepared(kResults).Get());
    use.Text(1, run_id);
    std::vector<ResultRecord> results;
    int rc;
    while ((rc = use.Step()) == SQLITE_ROW) {
        ResultRecord r;
        r.run_id = use.ColumnText(0);
        r.item_key = use.ColumnText(1);
        r.split = use.ColumnText(2);
        r.task_id = use.ColumnText(3);
        r.test_index = static_cast<int>(use.ColumnInt(4));
        r.prompt_hash = use.ColumnText(5);
        r.seed = AsUnsigned(use.ColumnInt(6));
        r.completion = use.ColumnText(7);
        r.finish_reason = use.ColumnText(8);
        r.answer = use.ColumnText(9);
        if (!use.ColumnNull(10)) r.correct = use.ColumnInt(10) != 0;
        if (!use.ColumnNull(11)) r.score = use.ColumnReal(11);
        r.latency_ms = use.ColumnReal(12);
        r.prompt_tokens = use.ColumnNull(13) ? -1 : static_cast<int>(use.ColumnInt(13));
        r.completion_tokens = use.ColumnNull(14) ? -1 : static_cast<int>(use.ColumnInt(14));
        r.error = use.ColumnText(15);
        r.decode_error = use.ColumnText(16);
        r.cached = use.ColumnInt(17) != 0;
        r.finished_at = use.ColumnText(18);
        r.error_kind = use.ColumnText(19);
        r.truncated = use.ColumnInt(20) != 0;
        r.tokens = use.ColumnText(21);
        r.input_hash = use.ColumnText(22);
        results.push_back(std::move(r));
    }
    if (rc != SQLITE_DONE) Fail("cannot read the results of run " + run_id);
    return results;
}

std::vector<std::string> ExperimentStore::ResultKeys(const std::string& run_id) {
    std::lock_guard<std::mutex> lock(m_mutex);
    Use use(Prepared(kResultKeys).Get());
    use.Text(1, run_id);
    std::vector<std::string> keys;
    int rc;
    while ((rc = use.Step()) == SQLITE_ROW) keys.push_back(use.ColumnText(0));
    if (rc != SQLITE_DONE) Fail("cannot read the results of run " + run_id);
    return keys;
}

int ExperimentStore::DeleteResults(const std::string& run_id, const std::vector<std::string>& item_keys) {
    if (item_keys.empty()) return 0;
    std::lock_guard<std::mutex> lock(m_mutex);
    Exec("BEGIN IMMEDIATE");
    int removed = 0;
    try {
        for (const std::string& key : item_keys) {
            Use use(Prepared(kDeleteResult).Get());
            use.Text(1, run_id).Text(2, key);
            if (use.Step() != SQLITE_DONE) Fail("cannot remove result " + key + " of run " + run_id);
            removed += sqlite3_changes(m_db);
        }
        Exec("COMMIT");
    } catch (...) {
        sqlite3_exec(m_db, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
    }
    return removed;
}

// ---- cache --------------------------------------------------------------------------

void ExperimentStore::PutBatch(const BatchRecord& b) {
    std::lock_guard<std::mutex> lock(m_mutex);
    Use use(Prepared(kPutBatch).Get());
    use.Text(1, b.run_id).Int(2, b.part).Text(3, b.file).Int(4, b.lines).Text(5, b.base_url);
    use.Text(6, b.input_file_id).Text(7, b.batch_id).Text(8, b.status).Text(9, b.output_file_id);
    use.Text(10, b.error_file_id).Text(11, UtcTimestamp());
    if (use.Step() != SQLITE_DONE) Fail("cannot store batch " + std::to_string(b.part) + " of run " + b.run_id);
}

std::vector<BatchRecord> ExperimentStore::Batches(const std::string& run_id) {
    std::lock_guard<std::mutex> lock(m_mutex);
    std::vector<BatchRecord> batches;
    if (!m_statements[kBatches]) return batches;
    Use use(Prepared(kBatches).Get());
    use.Text(1, run_id);
    int rc;
    while ((rc = use.Step()) == SQLITE_ROW) {
        BatchRecord b;
        b.run_id = use.ColumnText(0);
        b.part = static_cast<int>(use.ColumnInt(1));
        b.file = use.ColumnText(2);
        b.lines = static_cast<int>(use.ColumnInt(3));
        b.base_url = use.ColumnText(4);
        b.input_file_id = use.ColumnText(5);
        b.batch_id = use.ColumnText(6);
        b.status = use.ColumnText(7);
        b.output_file_id = use.ColumnText(8);
        b.error_file_id = use.ColumnText(9);
        batches.push_back(std::move(b));
    }
    if (rc != SQLITE_DONE) Fail("cannot read the batches of run " + run_id);
    return batches;
}

std::optional<std::string> ExperimentStore::FindCached(std::uint64_t key) {
    std::lock_guard<std::mutex> lock(m_mutex);
    Use use(Prepared(kFindCached).Get());
    use.Int(1, AsSigned(key));
    const int rc = use.Step();
    if (rc == SQLITE_ROW) return use.ColumnText(0);
    if (rc != SQLITE_DONE) Fail("cannot read the cache");
    return std::nullopt;
}

void ExperimentStore::PutCached(std::uint64_t key, const std::string& model, const std::string& server,
                                const std::string& prompt_hash, const std::string& completions_json) {
    std::lock_guard<std::mutex> lock(m_mutex);
    const std::string now = UtcTimestamp();
    Use use(Prepared(kPutCached).Get());
    use.Int(1, AsSigned(key))
        .Text(2, prompt_hash)
        .Text(3, model)
        .Text(4, server)
        .Text(5, completions_json)
        .Text(6, now);
    if (use.Step() != SQLITE_DONE) Fail("cannot write the cache");
}

int ExperimentStore::CacheSize() {
    std::lock_guard<std::mutex> lock(m_mutex);
    Use use(Prepared(kCacheSize).Get());
    if (use.Step() != SQLITE_ROW) Fail("cannot read the cache");
    return static_cast<int>(use.ColumnInt(0));
}

}  // namespace gpm
