#pragma once
// `gpm batch`: sweeps beyond one machine through OpenAI batch files (app/batch/).
//
//   gpm batch export arc|pcfg|sinusoid [the options of gpm eval arc|pcfg|sinusoid] --out requests.jsonl
//       plans the run in the store (status exported) and writes one request line per
//       item the completion cache does not answer, split into files under the OpenAI
//       Batch API's limits (50,000 lines, 200 MB); prints "run: ID" and the counts.
//   gpm batch import --run ID results.jsonl [more]
//       takes OpenAI batch output lines and vLLM run-batch output lines back: decoded,
//       scored, cached and stored as a live sweep would; idempotent; what is missing
//       stays pending (gpm batch export ... --resume ID, or gpm eval ... --resume ID).
//   gpm batch submit --run ID --base-url URL | status ID | fetch ID | cancel ID
//       the OpenAI Files and Batches API (OpenAI, a LiteLLM proxy).
#include <string>

#include "app/cli/registry.h"
#include "app/models/caching_model.h"
#include "app/store/experiment_store.h"

namespace gpm {

struct BatchExportOptions {
    const char* command = "gpm batch export";
    std::string out;
    CachePolicy cache = CachePolicy::Auto;
    bool new_run = true;  // a run made by this command: marked cancelled when the export fails
};

// Writes the request lines of run `run_id` (just planned, or reopened) and records the
// files with the run. Prints "run: ID" first. Returns the exit code.
int RunBatchExport(ExperimentStore& store, const std::string& run_id, const BatchExportOptions& options);

// import, submit, status, fetch, cancel (export's family subcommands are added by the
// family files under CliRegistry::batch_export).
void AddBatchCommands(CliRegistry& cli);

}  // namespace gpm
