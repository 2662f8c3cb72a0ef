// `gpm batch export | import | submit | status | fetch | cancel` (see command_batch.h).
//
// Index: export · import · the Batches API (submit, status, fetch, cancel) · AddBatchCommands
#include "app/cli/command_batch.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "app/batch/batch_api.h"
#include "app/batch/batch_file.h"
#include "app/batch/batch_run.h"
#include "app/cli/exit_codes.h"
#include "app/cli/interrupt.h"
#include "app/cli/open_store.h"
#include "app/cli/options.h"
#include "app/cli/output_guard.h"
#include "app/store/atomic_file.h"
#include "tasks/core/error.h"

namespace gpm {

// The status of a batch file a later export replaced (never submitted).
constexpr const char* kBatchSuperseded = "superseded";

// ---- export -------------------------------------------------------------------------

int RunBatchExport(ExperimentStore& store, const std::string& run_id, const BatchExportOptions& o) {
    std::printf("run: %s\n", run_id.c_str());
    std::fflush(stdout);
    const auto fail = [&](int code, const std::string& message) {
        std::fprintf(stderr, "%s: %s\n", o.command, message.c_str());
        if (o.new_run) {
            try {
                store.SetRunStatus(run_id, kRunCancelled);
            } catch (const StoreError&) {
            }
        }
        return code;
    };
    BatchExport exported;
    BatchFileSplit split;
    std::vector<BatchRecord> earlier;
    try {
        const BatchPlan plan = OpenBatchPlan(store, run_id);
        if (!plan.warning.empty()) std::fprintf(stderr, "%s: warning: %s\n", o.command, plan.warning.c_str());
        // A batch still running holds some of the pending items: their lines would go twice.
        earlier = store.Batches(run_id);
        for (const BatchRecord& b : earlier) {
            BatchState state;
            state.status = b.status;
            if (!b.batch_id.empty() && !state.Terminal())
                return fail(kExitBadInput, "part " + std::to_string(b.part + 1) + " of run " + run_id + " is batch " +
                                               b.batch_id + ", " + b.status + ": gpm batch fetch " + run_id +
                                               " first (or gpm batch cancel " + run_id + ")");
        }
        exported = ExportBatch(plan, store, o.cache);
        split = SplitBatchLines(o.out, exported.lines);
        // Every file is checked before the first is written.
        for (const std::string& path : split.paths)
            if (const std::string conflict = OutputConflict("--out", path, {.store = store.Path()}); !conflict.empty())
                return fail(kExitBadInput, conflict);
        for (size_t f = 0; f < split.paths.size() && !exported.lines.empty(); ++f) {
            const size_t first = split.first_line[f];
            const size_t end = f + 1 < split.first_line.size() ? split.first_line[f + 1] : exported.lines.size();
            std::string text;
            for (size_t i = first; i < end; ++i) {
                text += exported.lines[i];
                text += '\n';
            }
            WriteFileAtomically(split.paths[f], text);
            BatchRecord batch;
            batch.run_id = run_id;
            batch.part = static_cast<int>(earlier.size() + f);
            // Absolute: submit and import read it back from wherever they run.
            batch.file = std::filesystem::absolute(split.paths[f]).lexically_normal().string();
            batch.lines = static_cast<int>(end - first);
            store.PutBatch(batch);
            std::printf("lines: %d in %s\n", batch.lines, split.paths[f].c_str());
        }
        // Files written before and never submitted: these lines replace theirs.
        for (BatchRecord& b : earlier)
            if (b.batch_id.empty() && b.status != kBatchSuperseded) {
                b.status = kBatchSuperseded;
                store.PutBatch(b);
                std::printf("part %d (%s) is replaced by this export: do not submit it\n", b.part + 1, b.file.c_str());
            }
        const RunStats stats = store.Stats(run_id);
        const std::optional<RunRecord> run = store.FindRun(run_id);
        const bool done = run && stats.done >= run->item_count;
        store.SetRunStatus(run_id, done ? kRunFinished : kRunExported);
    } catch (const InputError& e) {
        return fail(kExitBadInput, e.what());
    } catch (const std::exception& e) {
        return fail(kExitFailure, e.what());
    }
    std::printf("requests: %zu lines for %d items", exported.lines.size(), exported.items);
    if (split.paths.size() > 1 && !exported.lines.empty())
        std::printf(" in %zu files (at most %zu lines and %zu MB a file)", split.paths.size(), kBatchMaxLines,
                    kBatchMaxBytes / 1000000);
    std::printf("\n");
    if (exported.stored > 0)
        std::printf("stored without a request: %d items (answered by the cache, or refused before sending)\n",
                    exported.stored);
    if (exported.present > 0) std::printf("already stored: %d items\n", exported.present);
    if (exported.lines.empty()) std::printf("nothing to send: every item of run %s is stored\n", run_id.c_str());
    return kExitOk;
}

namespace {

// ---- import -------------------------------------------------------------------------

struct ImportOptions {
    std::string run;
    std::vector<std::string> files;
    std::string store;
    bool no_cache = false;
};

// Prints the report; the exit code as a sweep's (3 when model errors were stored).
int PrintImport(const BatchImportReport& r, const std::string& run_id, const std::vector<std::string>& truncated,
                const char* command) {
    for (const std::string& t : truncated) std::fprintf(stderr, "%s: warning: %s\n", command, t.c_str());
    std::printf("imported %d items (%d answers, %d model errors)   already present %d   pending %d\n", r.imported,
                r.answers, r.imported - r.answers, r.present, r.pending);
    if (!r.errors.empty()) {
        std::printf("errors:");
        for (const auto& [kind, count] : r.errors) std::printf(" %s %d", kind.c_str(), count);
        std::printf("\n");
    }
    for (const std::string& e : r.first_errors) std::fprintf(stderr, "%s: first error: %s\n", command, e.c_str());
    if (r.duplicates > 0) std::printf("duplicate custom ids %d (an answer is kept over an error, else the first)\n", r.duplicates);
    if (r.unknown > 0) std::printf("unknown custom ids %d (no such item in run %s)\n", r.unknown, run_id.c_str());
    if (r.stale > 0)
        std::printf("asked with other prompts %d (this program writes those items' requests differently since the "
                    "export: left pending, export them again)\n", r.stale);
    for (const std::string& u : r.unchecked)
        std::fprintf(stderr, "%s: warning: cannot check the answers against their requests: %s\n", command, u.c_str());
    for (const auto& [other, count] : r.other_runs)
        std::printf("lines of another run %s: %d (not imported)\n", other.c_str(), count);
    std::printf("run %s: %s\n", run_id.c_str(), r.status.c_str());
    if (r.pending > 0)
        std::printf("pending items are asked by another batch (gpm batch export ... --resume %s) or live "
                    "(gpm eval ... --resume %s)\n", run_id.c_str(), run_id.c_str());
    return r.imported > r.answers ? kExitModelErrors : kExitOk;
}

int RunBatchImport(const ImportOptions& o) {
    const char* command = "gpm batch import";
    OpenedStore opened = OpenStore(o.store, StoreUse::Existing, command);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    std::vector<BatchOutputFile> files;
    std::vector<std::string> truncated;
    BatchPlan plan;
    try {
        for (const std::string& path : o.files) {
            if (path == store.Path()) throw InputError(path + " is the experiment store, not a results file");
            files.push_back(ReadBatchOutputFile(path));
            if (!files.back().truncated.empty()) truncated.push_back(files.back().truncated);
        }
        plan = OpenBatchPlan(store, o.run);
        RequireLinesOfRun(files, o.files, plan.run.id);
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitBadInput;
    } catch (const StoreError& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitFailure;
    }
    std::printf("run: %s\n", plan.run.id.c_str());
    std::fflush(stdout);
    BatchImportReport report;
    try {
        InterruptScope interrupt(command);
        report = ImportBatch(plan, store, files, o.no_cache ? CachePolicy::Off : CachePolicy::Auto,
                             &InterruptScope::Flag());
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitFailure;
    }
    const int code = PrintImport(report, plan.run.id, truncated, command);
    if (InterruptScope::Flag().load()) {
        std::printf("interrupted: what was imported is stored; import the same files again to go on\n");
        return kExitCancelled;
    }
    return code;
}

// ---- the Batches API ------------------------------------------------------------------

struct ApiOptions {
    std::string run;
    std::string base_url;
    std::string api_key_env = "OPENAI_API_KEY";
    std::string store;
    double wait_s = 0;  // status, fetch: poll until every batch is done, at most this long
    double timeout_s = 120;
    bool no_cache = false;
};

std::string ReadWhole(const std::string& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw InputError(path + ": cannot read: " + ec.message());
    if (size > kBatchMaxBytes) throw InputError(path + ": larger than the " + std::to_string(kBatchMaxBytes / 1000000) + " MB a batch file may be");
    std::ifstream in(path, std::ios::binary);
    std::string text(static_cast<size_t>(size), '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (!in) throw InputError(path + ": cannot read it whole");
    return text;
}

std::string ShowState(const BatchRecord& b, const BatchState& s) {
    std::string text = "part " + std::to_string(b.part + 1) + " " + s.id + ": " + s.status;
    if (s.total > 0)
        text += ", " + std::to_string(s.completed) + " of " + std::to_string(s.total) + " requests done, " +
                std::to_string(s.failed) + " failed";
    if (!s.errors.empty()) text += " (" + s.errors + ")";
    return text;
}

void Remember(ExperimentStore& store, BatchRecord& b, const BatchState& s) {
    b.batch_id = s.id;
    b.status = s.status;
    if (!s.input_file_id.empty()) b.input_file_id = s.input_file_id;
    b.output_file_id = s.output_file_id;
    b.error_file_id = s.error_file_id;
    store.PutBatch(b);
}

int ApiFailure(const char* command, const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    if (const auto* api = dynamic_cast<const BatchApiError*>(&e); api && api->cancelled) return kExitCancelled;
    return kExitFailure;
}

BatchApiConfig ApiConfig(const ApiOptions& o, const std::string& base_url) {
    BatchApiConfig config;
    config.base_url = base_url;
    config.api_key_env = o.api_key_env;
    config.request_timeout_s = o.timeout_s;
    return config;
}

int RunBatchSubmit(const ApiOptions& o) {
    const char* command = "gpm batch submit";
    OpenedStore opened = OpenStore(o.store, StoreUse::Existing, command);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    if (!o.base_url.starts_with("http://") && !o.base_url.starts_with("https://")) {
        std::fprintf(stderr, "%s: --base-url must start with http:// or https://, got \"%s\"\n", command, o.base_url.c_str());
        return kExitBadInput;
    }
    std::string run_id;
    std::vector<BatchRecord> batches;
    std::string endpoint, model;
    try {
        const BatchPlan plan = OpenBatchPlan(store, o.run);
        run_id = plan.run.id;
        endpoint = BatchUrl(plan.model);
        model = plan.model.name.substr(plan.model.name.find(':') + 1);
        batches = store.Batches(run_id);
        if (batches.empty()) throw InputError("run " + run_id + " has no batch files: write them with gpm batch export first");
        for (const BatchRecord& b : batches)  // every file is there before the first is sent
            if (b.status != kBatchSuperseded && b.batch_id.empty()) ReadWhole(b.file);
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitBadInput;
    } catch (const StoreError& e) {
        return ApiFailure(command, e);
    }
    std::printf("run: %s\n", run_id.c_str());
    std::fflush(stdout);
    BatchApi api(ApiConfig(o, o.base_url));
    InterruptScope interrupt(command, [&api] { api.Cancel(); });
    int sent = 0;
    try {
        for (BatchRecord& b : batches) {
            if (b.status == kBatchSuperseded) continue;
            if (!b.batch_id.empty()) {
                std::printf("part %d: already submitted as %s\n", b.part + 1, b.batch_id.c_str());
                continue;
            }
            b.base_url = o.base_url;
            if (b.input_file_id.empty()) {
                b.input_file_id =
                    api.UploadFile(std::filesystem::path(b.file).filename().string(), ReadWhole(b.file), model);
                store.PutBatch(b);  // an upload that is not repeated if creating the batch fails
            }
            const BatchState state = api.CreateBatch(b.input_file_id, endpoint);
            Remember(store, b, state);
            ++sent;
            std::printf("%s (%d lines of %s)\n", ShowState(b, state).c_str(), b.lines, b.file.c_str());
        }
        if (sent > 0) store.SetRunStatus(run_id, kRunSubmitted);
    } catch (const std::exception& e) {
        return ApiFailure(command, e);
    }
    std::printf("see how it goes: gpm batch status %s; take the results: gpm batch fetch %s\n", run_id.c_str(),
                run_id.c_str());
    return kExitOk;
}

// Looks at every submitted batch of the run (polling with backoff up to o.wait_s until
// all are done), remembering what the API says and printing each state once; with
// cancel_them, asks the API to cancel each one not done. kExitOk when all are done,
// kExitFailure when not (or the API failed), kExitCancelled after Ctrl+C.
int LookAtBatches(const ApiOptions& o, ExperimentStore& store, std::vector<BatchRecord>& batches, const char* command,
                  bool cancel_them) {
    std::vector<std::unique_ptr<BatchApi>> apis;
    InterruptScope interrupt(command, [&apis] {
        for (auto& api : apis) api->Cancel();
    });
    for (const BatchRecord& b : batches) apis.push_back(std::make_unique<BatchApi>(ApiConfig(o, b.base_url)));
    const auto start = std::chrono::steady_clock::now();
    double pause = 2;
    std::vector<std::string> shown(batches.size());
    try {
        for (;;) {
            bool all_done = true;
            for (size_t i = 0; i < batches.size(); ++i) {
                BatchRecord& b = batches[i];
                if (b.batch_id.empty()) continue;
                BatchState state;
                state.status = b.status;
                if (!state.Terminal()) {
                    state = cancel_them ? apis[i]->CancelBatch(b.batch_id) : apis[i]->GetBatch(b.batch_id);
                    Remember(store, b, state);
                }
                all_done = all_done && (state.Terminal() || (cancel_them && state.status == "cancelling"));
                if (const std::string text = ShowState(b, state); text != shown[i]) {
                    std::printf("%s\n", text.c_str());
                    shown[i] = text;
                }
            }
            std::fflush(stdout);
            const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (all_done || cancel_them || waited >= o.wait_s) return all_done ? kExitOk : kExitFailure;
            const double nap = std::min(pause, o.wait_s - waited);
            pause = std::min(60.0, pause * 2);
            if (apis.empty() || !apis.front()->Sleep(nap)) throw BatchApiError("waiting for the batches: cancelled", true);
        }
    } catch (const std::exception& e) {
        return ApiFailure(command, e);
    }
}

// The run's submitted batch files; exit code 2 when there are none.
int SubmittedBatches(ExperimentStore& store, const std::string& run, const char* command, BatchPlan* plan,
                     std::vector<BatchRecord>* batches) {
    try {
        *plan = OpenBatchPlan(store, run);
        *batches = store.Batches(plan->run.id);
        if (std::none_of(batches->begin(), batches->end(), [](const BatchRecord& b) { return !b.batch_id.empty(); }))
            throw InputError("run " + plan->run.id + " has no submitted batch: gpm batch submit --run " + plan->run.id +
                             " --base-url URL");
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitBadInput;
    } catch (const StoreError& e) {
        return ApiFailure(command, e);
    }
    return kExitOk;
}

int RunBatchStatus(const ApiOptions& o, bool cancel) {
    const char* command = cancel ? "gpm batch cancel" : "gpm batch status";
    OpenedStore opened = OpenStore(o.store, StoreUse::Existing, command);
    if (!opened.store) return opened.exit_code;
    BatchPlan plan;
    std::vector<BatchRecord> batches;
    if (const int code = SubmittedBatches(*opened.store, o.run, command, &plan, &batches); code != kExitOk) return code;
    std::printf("run: %s\n", plan.run.id.c_str());
    const int code = LookAtBatches(o, *opened.store, batches, command, cancel);
    // Not all done is an answer for status, not a failure.
    return code == kExitFailure && !cancel ? kExitOk : code;
}

int RunBatchFetch(const ApiOptions& o) {
    const char* command = "gpm batch fetch";
    OpenedStore opened = OpenStore(o.store, StoreUse::Existing, command);
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    BatchPlan plan;
    std::vector<BatchRecord> batches;
    if (const int code = SubmittedBatches(store, o.run, command, &plan, &batches); code != kExitOk) return code;
    std::printf("run: %s\n", plan.run.id.c_str());
    std::fflush(stdout);
    const int looked = LookAtBatches(o, store, batches, command, false);
    if (looked == kExitCancelled) return looked;
    std::vector<BatchOutputFile> files;
    std::vector<std::string> truncated;
    int waiting = 0;
    {
        std::unique_ptr<BatchApi> api;
        InterruptScope interrupt(command, [&api] {
            if (api) api->Cancel();
        });
        try {
            for (const BatchRecord& b : batches) {
                if (b.batch_id.empty()) continue;
                BatchState state;
                state.status = b.status;
                if (!state.Terminal()) {
                    ++waiting;
                    continue;
                }
                api = std::make_unique<BatchApi>(ApiConfig(o, b.base_url));
                for (const auto& [file_id, suffix] : {std::pair{b.output_file_id, ".results.jsonl"},
                                                      std::pair{b.error_file_id, ".errors.jsonl"}}) {
                    if (file_id.empty()) continue;
                    const std::string content = api->FileContent(file_id);
                    const std::filesystem::path requests(b.file);
                    const std::string path = (requests.parent_path() / requests.stem()).string() + suffix;
                    if (const std::string conflict =
                            OutputConflict("the results file", path, {.store = store.Path(), .files = {b.file}});
                        !conflict.empty())
                        throw InputError(conflict);
                    WriteFileAtomically(path, content);
                    std::printf("downloaded %s: %s\n", file_id.c_str(), path.c_str());
                    files.push_back(ParseBatchOutput(content, path));
                    if (!files.back().truncated.empty()) truncated.push_back(files.back().truncated);
                }
            }
        } catch (const InputError& e) {
            std::fprintf(stderr, "%s: %s\n", command, e.what());
            return kExitBadInput;
        } catch (const std::exception& e) {
            return ApiFailure(command, e);
        }
    }
    if (waiting > 0)
        std::printf("%d batches are not done yet: gpm batch fetch %s again later (or --wait SECONDS)\n", waiting,
                    plan.run.id.c_str());
    if (files.empty()) return waiting > 0 ? kExitOk : kExitFailure;
    BatchImportReport report;
    try {
        InterruptScope interrupt(command);
        report = ImportBatch(plan, store, files, o.no_cache ? CachePolicy::Off : CachePolicy::Auto, &InterruptScope::Flag());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitFailure;
    }
    return PrintImport(report, plan.run.id, truncated, command);
}

}  // namespace

// ---- AddBatchCommands -----------------------------------------------------------------

void AddBatchCommands(CliRegistry& cli) {
    {
        auto o = std::make_shared<ImportOptions>();
        CLI::App* cmd = cli.batch->add_subcommand(
            "import", "Take batch results (OpenAI batch output or vLLM run-batch output) back into a run");
        AddVersionFlag(cmd);
        cmd->add_option("--run", o->run, "The run the results belong to (its id, or last)")->required();
        cmd->add_option("files", o->files, "Result files (JSONL)")->required()->check(CLI::ExistingFile);
        AddStoreOption(cmd, o->store);
        AddNoCacheFlag(cmd, o->no_cache);
        cli.OnRun(cmd, [o] { return RunBatchImport(*o); });
    }
    const auto api_options = [](CLI::App* cmd, ApiOptions& a) {
        AddVersionFlag(cmd);
        AddApiKeyEnvOption(cmd, a.api_key_env);
        cmd->add_option("--timeout", a.timeout_s, "Seconds one HTTP attempt may take (uploads and downloads too)")
            ->capture_default_str()
            ->check(CLI::Range(1.0, 3600.0));
        AddStoreOption(cmd, a.store);
    };
    {
        auto a = std::make_shared<ApiOptions>();
        CLI::App* cmd = cli.batch->add_subcommand("submit", "Upload a run's batch files and start them (OpenAI Files + Batches API)");
        cmd->add_option("--run", a->run, "The exported run (its id, or last)")->required();
        AddBaseUrlOption(cmd, a->base_url)->required();
        api_options(cmd, *a);
        cli.OnRun(cmd, [a] { return RunBatchSubmit(*a); });
    }
    for (const char* name : {"status", "cancel", "fetch"}) {
        auto a = std::make_shared<ApiOptions>();
        const std::string verb = name;
        CLI::App* cmd = cli.batch->add_subcommand(
            name, verb == "status"   ? "How a run's submitted batches are doing"
                  : verb == "cancel" ? "Cancel a run's submitted batches (what finished can still be fetched)"
                                     : "Download the results of a run's finished batches and import them");
        cmd->add_option("run", a->run, "The run (its id, or last)")->required();
        if (verb != "cancel")
            cmd->add_option("--wait", a->wait_s, "Poll (2 s, doubling to 60 s) until every batch is done, at most this many seconds")
                ->capture_default_str()
                ->check(CLI::Range(0.0, 172800.0));
        if (verb == "fetch") AddNoCacheFlag(cmd, a->no_cache);
        api_options(cmd, *a);
        cli.OnRun(cmd, [a, verb] {
            if (verb == "fetch") return RunBatchFetch(*a);
            return RunBatchStatus(*a, verb == "cancel");
        });
    }
}

}  // namespace gpm
