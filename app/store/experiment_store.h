#pragma once
// The experiment store: one SQLite database holding every sweep the workbench ran
// (runs), every finished item of each run (results) and the completion cache (cache).
// A result is committed in its own transaction the moment it finishes, in WAL mode
// with synchronous=NORMAL: a process killed with SIGKILL loses no finished result,
// and UNIQUE(run_id, item_key) means a resumed run never stores an item twice (a
// redone model error replaces the stored one). (NORMAL may lose the last commits on power loss, not on a
// crash of the process; that trade buys ~100x faster commits.)
//
// Where the file is: --store FILE, else $GPM_STORE, else
// $XDG_DATA_HOME/gpm/experiments.sqlite, else ~/.local/share/gpm/experiments.sqlite.
//
// Thread-safe: one connection behind a mutex; every statement is prepared once.
// Several processes may share the file (busy timeout 5 s).
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace gpm {

class StoreError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The rules above; throws StoreError when neither $HOME nor $XDG_DATA_HOME is set.
std::string ResolveStorePath(const std::string& cli_path);

inline constexpr const char* kRunRunning = "running";
inline constexpr const char* kRunFinished = "finished";
inline constexpr const char* kRunCancelled = "cancelled";
// A run planned as batch files (app/batch/): written out, handed to a batch API.
inline constexpr const char* kRunExported = "exported";
inline constexpr const char* kRunSubmitted = "submitted";

// One sweep, with everything needed to replay it.
struct RunRecord {
    std::string id;          // "20261214-104512-3f9a" (UTC), filled by CreateRun
    std::string created_at;  // "2026-12-14T10:45:12Z", filled by CreateRun
    std::string family = "arc";
    std::string split;
    std::string model;               // "builtin:identity", "openai:gpt-4o-mini"
    std::string server = "builtin";  // base URL, or "builtin"
    std::string parameters = "{}";   // JSON: temperature, top_p, max_tokens, seed, samples, ...
    std::string alphabet = "{}";     // JSON: name and tokens
    std::string format;
    std::string seeds = "{}";  // JSON: every seed the run used
    std::string source;        // where the items came from (the ARC folder)
    std::string program_version;
    std::string status = kRunRunning;
    int item_count = 0;
};

// Counted from the results table.
struct RunStats {
    int done = 0;
    int solved = 0;  // results with correct = 1
    int cached = 0;
    int errors = 0;  // model errors
};

struct RunListing {
    RunRecord run;
    RunStats stats;
};

// One finished item (for ARC: one test input of one task).
struct ResultRecord {
    std::string run_id;
    std::string item_key;  // "training/007bbfb7:0"
    std::string split;
    std::string task_id;
    int test_index = 0;
    std::string prompt_hash;  // HashHex(StableHash64(prompt))
    std::uint64_t seed = 0;
    std::string completion;  // the model's text
    std::string finish_reason;
    std::string answer = "null";  // decoded answer as JSON (ARC: rows), "null" if none
    std::optional<bool> correct;  // unset when the item has no known answer
    std::optional<double> score;
    double latency_ms = 0.0;
    int prompt_tokens = -1;  // -1 = unknown (NULL in the table)
    int completion_tokens = -1;
    std::string error;  // the model's error
    std::string error_kind;  // ErrorKindName of the model's error: "connection", "request", ...
    std::string decode_error;
    bool cached = false;
    std::string finished_at;  // filled by InsertResult when empty
    // The server read fewer prompt tokens than the prompt has (or said it cut it):
    // counted apart from wrong answers and model errors.
    bool truncated = false;
    // The answer's tokens as JSON, [[token, logprob, [[alternative, logprob], ...]], ...];
    // "" when the model gave none.
    std::string tokens;
    // What the item ran on (ARC: ArcTaskHash of its task), so that a resume can tell a
    // changed task; "" when not recorded (runs stored before schema 3).
    std::string input_hash;
};

// One batch file of a run (`gpm batch export` writes them, `gpm batch submit` hands
// them to a Files + Batches API): the ids that API gave, as it last said them.
struct BatchRecord {
    std::string run_id;
    int part = 0;           // the file's index, 0-based
    std::string file;       // the requests file as written
    int lines = 0;
    std::string base_url;   // where it was submitted ("" until then)
    std::string input_file_id;
    std::string batch_id;
    std::string status;     // the API's: validating, in_progress, completed, ...
    std::string output_file_id;
    std::string error_file_id;
};

class ExperimentStore {
public:
    // Opens or creates the database (and its folder). Throws StoreError naming the
    // path, e.g. when the file is not a database or was made by a newer gpm.
    explicit ExperimentStore(const std::string& path);
    // Read only, for commands that only read (runs list, runs export): works on a
    // read-only file or a full disk; writing through it throws StoreError.
    struct ReadOnly {};
    ExperimentStore(const std::string& path, ReadOnly);
    ~ExperimentStore();
    ExperimentStore(const ExperimentStore&) = delete;
    ExperimentStore& operator=(const ExperimentStore&) = delete;

    const std::string& Path() const { return m_path; }

    // ---- runs
    // Stores a new run (status running) with a fresh id and created_at; returns it.
    RunRecord CreateRun(RunRecord run);
    // By id, or "last": the most recent run (of `family` when not empty).
    std::optional<RunRecord> FindRun(const std::string& id_or_last, const std::string& family = "");
    void SetRunStatus(const std::string& id, const std::string& status);
    void SetItemCount(const std::string& id, int item_count);
    // Removes a run and every result of it (the completion cache keeps its answers);
    // false when there is no such run.
    bool DeleteRun(const std::string& id);
    // Newest first; limit 0 = all.
    std::vector<RunListing> ListRuns(int limit = 0);
    RunStats Stats(const std::string& run_id);

    // ---- results
    // Commits one result; false (and nothing changed) when the run already has it,
    // unless what it has is a model error (error not empty): a redone item replaces it.
    bool InsertResult(const ResultRecord& result);
    // Ordered by split, task id, test index.
    std::vector<ResultRecord> Results(const std::string& run_id);
    std::vector<std::string> ResultKeys(const std::string& run_id);
    // Removes these items' results from the run, in one transaction (a resume whose
    // tasks changed or went). Returns how many were removed.
    int DeleteResults(const std::string& run_id, const std::vector<std::string>& item_keys);

    // ---- batch files of a run, by part
    void PutBatch(const BatchRecord& batch);  // inserts or replaces (run_id, part)
    std::vector<BatchRecord> Batches(const std::string& run_id);  // by part; none in a store older than schema 4

    // ---- completion cache: key → JSON array of completions
    std::optional<std::string> FindCached(std::uint64_t key);
    void PutCached(std::uint64_t key, const std::string& model, const std::string& server,
                   const std::string& prompt_hash, const std::string& completions_json);
    int CacheSize();

private:
    ExperimentStore(const std::string& path, bool read_only);
    // The results columns a SELECT reads: an older store opened read-only (not
    // upgraded) reads the columns it lacks as their defaults, as the upgrade would give.
    std::string m_result_select;
    class Statement;
    void Exec(const char* sql);
    [[noreturn]] void Fail(const std::string& what) const;
    Statement& Prepared(int which);

    std::string m_path;
    sqlite3* m_db = nullptr;
    std::vector<std::unique_ptr<Statement>> m_statements;
    std::mutex m_mutex;
};

// "2026-12-14T10:45:12Z" for now (UTC).
std::string UtcTimestamp();

}  // namespace gpm
