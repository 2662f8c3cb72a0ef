// Benchmarks of batch files (scripts/bench; figures in BENCHMARKS.md):
//   - BM_BatchExport: a stored run of N items planned, reopened and written as request
//     lines (the whole of `gpm batch export` after the run is stored): the run's items
//     regenerated, each through the live sweep's item function, the completion cache
//     asked (every lookup a miss), the live client's body built, the file written;
//     budget 2 s for 10,000 items;
//   - BM_BatchImport: the results file of that run read and parsed, each item decoded,
//     scored, cached and stored, each result in its own transaction (the whole of `gpm
//     batch import`); budget 5 s for 10,000 items.
// N = 10,000 PCFG tasks (one cell, k 8, w 3; `gpm batch export pcfg --k 8 --w 3 --runs
// 10000`), and the ARC corpus ($GPM_ARC_DIR or ../shared/data/arc; the demo tasks
// without it).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/batch/batch_file.h"
#include "app/batch/batch_run.h"
#include "app/sources/arc_source.h"
#include "tasks/prompt/alphabet_presets.h"
#include "app/store/atomic_file.h"
#include "app/store/experiment_store.h"
#include "app/sweep/arc_sweep.h"
#include "app/sweep/pcfg_sweep.h"

namespace {

using nlohmann::json;

std::string CorpusDir() {
    std::string dir;
    if (const char* env = std::getenv("GPM_ARC_DIR"); env && *env)
        dir = env;
    else
        dir = std::string(GPM_SOURCE_DIR) + "/../shared/data/arc";
    return std::filesystem::exists(dir) ? dir : gpm::DemoArcDir();
}

class TempFolder {
public:
    TempFolder() {
        std::string pattern = (std::filesystem::temp_directory_path() / "gpm-bench-batch-XXXXXX").string();
        if (!mkdtemp(pattern.data())) std::abort();
        m_dir = pattern;
    }
    ~TempFolder() {
        std::error_code ec;
        std::filesystem::remove_all(m_dir, ec);
    }
    std::string operator/(const std::string& name) const { return (m_dir / name).string(); }

private:
    std::filesystem::path m_dir;
};

gpm::ModelSpec ServerModel() {
    gpm::ModelSpec model;
    model.name = "openai:bench-model";
    model.base_url = "http://127.0.0.1:9/v1";  // never asked
    model.server = "vllm";
    return model;
}

// A new stored run: 0 = 10,000 PCFG tasks, 1 = the ARC corpus.
std::string CreateRun(gpm::ExperimentStore& store, int which) {
    if (which == 0) {
        gpm::PcfgRunSpec spec;
        spec.model = ServerModel();
        spec.grid.ks = {8};
        spec.grid.ws = {3};
        spec.grid.tasks_per_cell = 10000;
        return gpm::CreatePcfgRun(store, spec).run.id;
    }
    gpm::ArcSweepSpec spec;
    spec.arc_dir = CorpusDir();
    spec.model = ServerModel();
    spec.alphabet = gpm::ParseAlphabetSpec("digits");
    return gpm::CreateArcSweep(store, spec).run.id;
}

// What a server would answer every request line (the fake run-batch): a short text.
std::string AnswerAll(const std::vector<std::string>& lines) {
    std::string out;
    int n = 0;
    for (const std::string& line : lines) {
        const json request = json::parse(line);
        const json body = {{"id", "cmpl"},
                           {"object", "text_completion"},
                           {"choices", {{{"index", 0}, {"text", n % 2 ? "1, 2\n3, 4\n" : "a b c d"}, {"finish_reason", "stop"}}}},
                           {"usage", {{"prompt_tokens", 100}, {"completion_tokens", 8}, {"total_tokens", 108}}}};
        out += json{{"id", "batch_req_" + std::to_string(n++)}, {"custom_id", request.at("custom_id")},
                    {"response", {{"status_code", 200}, {"request_id", "r"}, {"body", body}}}, {"error", nullptr}}
                   .dump();
        out += '\n';
    }
    return out;
}

void WriteLines(const std::string& path, const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& l : lines) text += l + "\n";
    gpm::WriteFileAtomically(path, text);
}

void BM_BatchExport(benchmark::State& state) {
    int items = 0;
    for (auto _ : state) {
        TempFolder dir;
        gpm::ExperimentStore store(dir / "store.sqlite");
        const std::string id = CreateRun(store, static_cast<int>(state.range(0)));
        const auto start = std::chrono::steady_clock::now();
        const gpm::BatchPlan plan = gpm::OpenBatchPlan(store, id);
        const gpm::BatchExport exported = gpm::ExportBatch(plan, store, gpm::CachePolicy::Auto);
        WriteLines(dir / "requests.jsonl", exported.lines);
        state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        items = exported.items;
    }
    state.counters["items"] = items;
    state.SetLabel(state.range(0) == 0 ? "10,000 PCFG tasks" : "ARC: " + CorpusDir());
}
BENCHMARK(BM_BatchExport)->Arg(0)->Arg(1)->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_BatchImport(benchmark::State& state) {
    int imported = 0;
    for (auto _ : state) {
        TempFolder dir;
        gpm::ExperimentStore store(dir / "store.sqlite");
        const std::string id = CreateRun(store, static_cast<int>(state.range(0)));
        {
            const gpm::BatchPlan plan = gpm::OpenBatchPlan(store, id);
            const gpm::BatchExport exported = gpm::ExportBatch(plan, store, gpm::CachePolicy::Auto);
            gpm::WriteFileAtomically(dir / "results.jsonl", AnswerAll(exported.lines));
        }
        const auto start = std::chrono::steady_clock::now();
        const gpm::BatchOutputFile file = gpm::ReadBatchOutputFile(dir / "results.jsonl");
        const gpm::BatchPlan plan = gpm::OpenBatchPlan(store, id);
        const gpm::BatchImportReport report = gpm::ImportBatch(plan, store, {file}, gpm::CachePolicy::Auto);
        state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        imported = report.imported;
    }
    state.counters["items"] = imported;
    state.SetLabel(state.range(0) == 0 ? "10,000 PCFG tasks" : "ARC: " + CorpusDir());
}
BENCHMARK(BM_BatchImport)->Arg(0)->Arg(1)->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
