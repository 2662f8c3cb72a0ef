// Export and import of batch files (see batch_run.h). Sections: plans · the two
// models · export · import
#include "app/batch/batch_run.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "app/models/llm/openai_model.h"
#include "app/models/model_chain.h"
#include "app/models/truncation_check.h"
#include "app/sources/tokenizer_source.h"
#include "app/sweep/arc_sweep.h"
#include "app/sweep/pcfg_sweep.h"
#include "app/store/stable_hash.h"
#include "app/sweep/sinusoid_run.h"
#include "tasks/core/error.h"

namespace gpm {

// ---- plans --------------------------------------------------------------------------

BatchPlan OpenBatchPlan(ExperimentStore& store, const std::string& run_id_or_last) {
    const std::optional<RunRecord> run = store.FindRun(run_id_or_last);
    if (!run)
        throw InputError(run_id_or_last == "last" ? "no run in " + store.Path()
                                                  : "no run \"" + run_id_or_last + "\" in " + store.Path());
    BatchPlan plan;
    if (run->family == "arc") {
        auto sweep = std::make_shared<ArcSweep>(ReopenArcSweep(store, run->id));
        plan.run = sweep->run;
        plan.model = sweep->spec.model;
        plan.warning = sweep->warning;
        for (const ArcSweepItem& item : sweep->items) plan.keys.push_back(item.key);
        const ArcSweep* s = sweep.get();
        const ArcPromptSettings settings = ArcSweepSettings(s->spec);
        plan.run_item = [s, settings](size_t i, Model& model) {
            const ArcSweepItem& item = s->items[i];
            return RunArcItem(s->source.set.tasks[static_cast<size_t>(item.task)], item.test, settings, s->spec.params,
                              model);
        };
        plan.holds = sweep;
        plan.truncation_check = true;
        plan.counter = sweep->spec.counter;
    } else if (run->family == "pcfg") {
        auto pcfg = std::make_shared<PcfgRun>(ReopenPcfgRun(*run));
        plan.run = pcfg->run;
        plan.model = pcfg->spec.model;
        for (size_t a = 0; a < pcfg->alphabets.size(); ++a)
            for (size_t t = 0; t < pcfg->tasks.size(); ++t) plan.keys.push_back(PcfgRunItemKey(*pcfg, a, t));
        const PcfgRun* p = pcfg.get();
        plan.run_item = [p](size_t n, Model& model) {
            return RunPcfgItem(*p, n / p->tasks.size(), n % p->tasks.size(), model);
        };
        plan.holds = pcfg;
    } else if (run->family == kSinusoidRunFamily) {
        auto sinusoid = std::make_shared<SinusoidRun>(ReopenSinusoidRun(*run));
        plan.run = sinusoid->run;
        plan.model = sinusoid->spec.model;
        for (size_t n = 0; n < static_cast<size_t>(sinusoid->Total()); ++n) plan.keys.push_back(sinusoid->ItemKey(n));
        const SinusoidRun* s = sinusoid.get();
        plan.run_item = [s](size_t n, Model& model) { return RunSinusoidItem(*s, n, model); };
        plan.holds = sinusoid;
    } else {
        throw InputError("run " + run->id + " is a " + run->family +
                         " run: batch files are made for ARC, PCFG and sinusoid runs");
    }
    if (IsBuiltinModel(plan.model))
        throw InputError("run " + run->id + " uses " + plan.model.name +
                         ", a built-in model: batch files are for server models (openai:MODEL)");
    if (plan.model.server.empty() || plan.model.server == "auto")
        throw InputError("run " + run->id + " does not say what kind of server it was made for: export it again with --server");
    return plan;
}

std::string BatchUrl(const ModelSpec& model) {
    return model.endpoint == "chat" ? "/v1/chat/completions" : "/v1/completions";
}

// ---- the two models -----------------------------------------------------------------

namespace {

Completion Failure(const std::string& error, ErrorKind kind) {
    Completion c;
    c.error = error;
    c.error_kind = kind;
    c.finish_reason = "error";
    return c;
}

// The client a live sweep would use: its request builder and answer reader. It is
// never asked to send anything.
std::unique_ptr<OpenAiModel> MakeClient(const ModelSpec& spec) {
    std::string error;
    std::unique_ptr<Model> made = CreateModel(spec, &error);
    if (!made) throw InputError("--model: " + error);
    auto* client = dynamic_cast<OpenAiModel*>(made.get());
    if (!client) throw InputError(spec.name + " is not a server model");
    made.release();
    return std::unique_ptr<OpenAiModel>(client);
}

// Takes the lines of the requests the client would send for the current item.
class BatchRecorder : public Model {
public:
    BatchRecorder(const OpenAiModel& client, std::string run_id, std::string url, std::vector<std::string>& lines)
        : m_client(client), m_run(std::move(run_id)), m_url(std::move(url)), m_lines(lines) {}
    std::string Name() const override { return m_client.Name(); }
    bool IsBaseline() const override { return false; }
    void SetItem(const std::string& key) {
        m_item = key;
        called = false;
    }
    std::vector<Completion> Complete(const CompletionRequest& request) override {
        called = true;
        const std::vector<CompletionRequest> planned = m_client.PlannedRequests(request);
        for (size_t k = 0; k < planned.size(); ++k)
            m_lines.push_back(BatchRequestLine(BatchCustomId(m_run, m_item, k, planned.size()), m_url,
                                               m_client.RequestBody(planned[k])));
        return std::vector<Completion>(static_cast<size_t>(std::max(1, request.samples)),
                                       Failure("in a batch file", ErrorKind::Other));
    }
    bool called = false;

private:
    const OpenAiModel& m_client;
    std::string m_run, m_url, m_item;
    std::vector<std::string>& m_lines;
};

// Codes of lines whose request never ran: the item stays pending.
bool NeverRan(const std::string& error) {
    return error.starts_with("batch_expired") || error.starts_with("batch_cancelled") ||
           error.starts_with("expired") || error.starts_with("cancelled");
}

// What the run's request files asked, by custom id: hashes of the bodies (compact
// JSON), several where a later export of the same item replaced an earlier one.
struct ExportedRequests {
    std::unordered_map<std::string, std::vector<std::uint64_t>> by_id;
    std::vector<std::string> unreadable;  // "FILE: why"
};

std::uint64_t BodyHash(const std::string& compact_json) { return StableHash64(compact_json); }

ExportedRequests ReadExportedRequests(ExperimentStore& store, const std::string& run_id) {
    ExportedRequests out;
    for (const BatchRecord& b : store.Batches(run_id)) {
        try {
            for (const BatchRequest& r : ReadBatchRequestFile(b.file)) out.by_id[r.custom_id].push_back(BodyHash(r.body));
        } catch (const InputError& e) {
            out.unreadable.push_back(e.what());
        }
    }
    return out;
}

// Answers the current item's requests from its result lines.
class BatchAnswerer : public Model {
public:
    BatchAnswerer(const OpenAiModel& client, std::string run_id,
                  const std::unordered_map<std::string, const BatchOutputLine*>& lines, const ExportedRequests& exported)
        : m_client(client), m_run(std::move(run_id)), m_lines(lines), m_exported(exported) {}
    std::string Name() const override { return m_client.Name(); }
    bool IsBaseline() const override { return false; }
    void SetItem(const std::string& key) {
        m_item = key;
        called = false;
        missing.clear();
    }
    std::vector<Completion> Complete(const CompletionRequest& request) override {
        called = true;
        const size_t samples = static_cast<size_t>(std::max(1, request.samples));
        const std::vector<CompletionRequest> planned = m_client.PlannedRequests(request);
        std::vector<Completion> out;
        for (size_t k = 0; k < planned.size() && out.size() < samples; ++k) {
            const std::string id = BatchCustomId(m_run, m_item, k, planned.size());
            const auto found = m_lines.find(id);
            if (found == m_lines.end() || NeverRan(found->second->error)) {
                missing = found == m_lines.end() ? "no line for " + id : found->second->error;
                return std::vector<Completion>(samples, Failure("not in the batch results", ErrorKind::Connection));
            }
            if (!AskedAsNow(id, planned[k])) {
                missing = std::string(kStale) + id;
                return std::vector<Completion>(samples, Failure("asked with another prompt", ErrorKind::Connection));
            }
            const BatchOutputLine& line = *found->second;
            std::string error;
            ErrorKind kind = ErrorKind::None;
            llm::ParsedAnswer answer;
            if (!line.error.empty()) {
                error = "the batch could not run the request" +
                        (line.status_code > 0 ? " (HTTP " + std::to_string(line.status_code) + ")" : std::string()) +
                        ": " + line.error;
                kind = line.status_code >= 400 ? llm::KindOfHttpError(line.status_code, line.error) : ErrorKind::Request;
            } else if (line.status_code < 200 || line.status_code >= 300) {
                error = "the server answered HTTP " + std::to_string(line.status_code) + " in the batch: " +
                        llm::ServerMessage(line.body);
                kind = llm::KindOfHttpError(line.status_code, line.body);
            } else {
                answer = m_client.ReadAnswer(line.body, planned[k]);
                error = answer.error;
                kind = ErrorKind::Answer;
            }
            if (!error.empty()) {
                while (out.size() < samples) out.push_back(Failure(error, kind));
                break;
            }
            // The choices the line's body asked for: all the samples where the server takes
            // n, else one (the request's own `samples` still counts all of them).
            const size_t asked =
                AcceptsSamplesPerRequest(m_client.Kind()) ? static_cast<size_t>(std::max(1, planned[k].samples)) : 1;
            size_t taken = 0;
            for (Completion& c : answer.choices) {
                if (out.size() == samples || taken == asked) break;
                out.push_back(std::move(c));
                ++taken;
            }
            // The live client would ask again for the missing choices; a batch cannot.
            for (; taken < asked && out.size() < samples; ++taken)
                out.push_back(Failure("the batch answer holds fewer choices than asked", ErrorKind::Answer));
        }
        return out;
    }
    bool called = false;
    std::string missing;  // why the item has no answer here ("" when it has)
    static constexpr const char* kStale = "stale: ";

private:
    // The request file says what was asked under `id`; a file gone cannot say (no check).
    bool AskedAsNow(const std::string& id, const CompletionRequest& request) const {
        const auto found = m_exported.by_id.find(id);
        if (found == m_exported.by_id.end()) return true;
        const std::uint64_t now = BodyHash(nlohmann::json::parse(m_client.RequestBody(request)).dump());
        return std::find(found->second.begin(), found->second.end(), now) != found->second.end();
    }

    const OpenAiModel& m_client;
    std::string m_run, m_item;
    const std::unordered_map<std::string, const BatchOutputLine*>& m_lines;
    const ExportedRequests& m_exported;
};

// The live chain's layers above the server: the cache, then the truncation check
// where the family's live sweep has one.
struct Chain {
    std::unique_ptr<CachingModel> cache;
    std::unique_ptr<TruncationCheckModel> check;
    Chain(Model& inner, ExperimentStore& store, const BatchPlan& plan, CachePolicy policy) {
        cache = std::make_unique<CachingModel>(inner, store, ServerLabel(plan.model), plan.model.endpoint, policy);
        std::string error;
        // With the run's own counter, as `gpm eval arc` does without --context: left out
        // quietly when it is not installed here.
        if (plan.truncation_check)
            if (auto counter = LoadTokenizerSetting(plan.counter, &error))
                check = std::make_unique<TruncationCheckModel>(*cache, counter);
    }
    Model& Top() { return check ? static_cast<Model&>(*check) : *cache; }
};

std::unordered_map<std::string, const ResultRecord*> ByKey(const std::vector<ResultRecord>& results) {
    std::unordered_map<std::string, const ResultRecord*> by_key;
    for (const ResultRecord& r : results) by_key.emplace(r.item_key, &r);
    return by_key;
}

}  // namespace

// ---- export -------------------------------------------------------------------------

BatchExport ExportBatch(const BatchPlan& plan, ExperimentStore& store, CachePolicy policy) {
    const std::unique_ptr<OpenAiModel> client = MakeClient(plan.model);
    BatchExport out;
    BatchRecorder recorder(*client, plan.run.id, BatchUrl(plan.model), out.lines);
    Chain chain(recorder, store, plan, policy);
    const std::vector<ResultRecord> results = store.Results(plan.run.id);
    const auto stored = ByKey(results);
    for (size_t i = 0; i < plan.keys.size(); ++i) {
        const auto found = stored.find(plan.keys[i]);
        if (found != stored.end() && found->second->error.empty()) {
            ++out.present;
            continue;
        }
        recorder.SetItem(plan.keys[i]);
        ResultRecord record = plan.run_item(i, chain.Top());
        if (recorder.called) {
            ++out.items;
            continue;
        }
        // Answered without a request (the cache, or refused before sending): stored as live.
        record.run_id = plan.run.id;
        store.InsertResult(record);
        ++out.stored;
    }
    return out;
}

// ---- import -------------------------------------------------------------------------

namespace {

// A line that answers replaces one that failed under the same id; else the first stays.
bool Better(const BatchOutputLine& candidate, const BatchOutputLine& kept) {
    const auto ok = [](const BatchOutputLine& l) { return l.error.empty() && l.status_code >= 200 && l.status_code < 300; };
    return ok(candidate) && !ok(kept);
}

}  // namespace

BatchImportReport ImportBatch(const BatchPlan& plan, ExperimentStore& store, const std::vector<BatchOutputFile>& files,
                              CachePolicy policy, const std::atomic<bool>* cancel) {
    BatchImportReport report;
    std::unordered_set<std::string> keys(plan.keys.begin(), plan.keys.end());
    std::unordered_map<std::string, const BatchOutputLine*> lines;
    const std::string prefix = plan.run.id + ":";
    for (const BatchOutputFile& file : files)
        for (const BatchOutputLine& line : file.lines) {
            if (!line.custom_id.starts_with(prefix)) {
                ++report.other_runs[BatchRunOf(line.custom_id).empty() ? "(none)" : BatchRunOf(line.custom_id)];
                continue;
            }
            std::string item = line.custom_id.substr(prefix.size());
            if (!keys.count(item)) {
                const size_t hash = item.rfind('#');
                const bool numbered = hash != std::string::npos && hash + 1 < item.size() &&
                                      item.find_first_not_of("0123456789", hash + 1) == std::string::npos;
                if (!numbered || !keys.count(item.substr(0, hash))) {
                    ++report.unknown;
                    continue;
                }
            }
            const auto [at, inserted] = lines.emplace(line.custom_id, &line);
            if (!inserted) {
                ++report.duplicates;
                if (Better(line, *at->second)) at->second = &line;
            }
        }

    const std::unique_ptr<OpenAiModel> client = MakeClient(plan.model);
    const ExportedRequests exported = ReadExportedRequests(store, plan.run.id);
    report.unchecked = exported.unreadable;
    BatchAnswerer answerer(*client, plan.run.id, lines, exported);
    Chain chain(answerer, store, plan, policy);
    const std::vector<ResultRecord> results = store.Results(plan.run.id);
    const auto stored = ByKey(results);
    for (size_t i = 0; i < plan.keys.size(); ++i) {
        if (cancel && cancel->load()) break;
        const std::string& key = plan.keys[i];
        const auto found = stored.find(key);
        const bool answered = found != stored.end() && found->second->error.empty();
        const bool has_lines = lines.count(BatchCustomId(plan.run.id, key, 0, 1)) ||
                               lines.count(BatchCustomId(plan.run.id, key, 0, 2));
        if (answered) {
            if (has_lines) ++report.present;
            continue;
        }
        if (!has_lines) {
            ++report.pending;
            continue;
        }
        answerer.SetItem(key);
        ResultRecord record = plan.run_item(i, chain.Top());
        if (!answerer.missing.empty()) {
            ++report.pending;
            if (answerer.missing.starts_with(BatchAnswerer::kStale)) ++report.stale;
            else if (!answerer.missing.starts_with("no line")) ++report.errors[answerer.missing.substr(0, answerer.missing.find(':'))];
            continue;
        }
        if (found != stored.end() && !record.error.empty() && record.error == found->second->error) {
            ++report.present;  // the same error again: nothing changes
            continue;
        }
        record.run_id = plan.run.id;
        store.InsertResult(record);
        ++report.imported;
        if (record.error.empty()) {
            ++report.answers;
        } else if (report.errors[record.error_kind]++ == 0) {
            report.first_errors.push_back(record.error_kind + ": " + record.item_key + ": " + record.error);
        }
    }
    const RunStats stats = store.Stats(plan.run.id);
    report.status = plan.run.status;
    if (stats.done >= plan.run.item_count && plan.run.status != kRunFinished) {
        store.SetRunStatus(plan.run.id, kRunFinished);
        report.status = kRunFinished;
    }
    return report;
}

void RequireLinesOfRun(const std::vector<BatchOutputFile>& files, const std::vector<std::string>& paths,
                       const std::string& run_id) {
    for (size_t f = 0; f < files.size(); ++f) {
        bool ours = files[f].lines.empty();
        std::string other;
        for (const BatchOutputLine& line : files[f].lines) {
            if (BatchRunOf(line.custom_id) == run_id) ours = true;
            else if (other.empty()) other = BatchRunOf(line.custom_id);
        }
        if (!ours)
            throw InputError(paths[f] + ": its lines are results of " +
                             (other.empty() ? std::string("no gpm run") : "run " + other) + ", not of run " + run_id);
    }
}

std::string DescribeImport(const BatchImportReport& r, const std::string& run_id) {
    std::string text = "imported " + std::to_string(r.imported) + " items (" + std::to_string(r.answers) + " answers, " +
                       std::to_string(r.imported - r.answers) + " model errors), already present " +
                       std::to_string(r.present) + ", pending " + std::to_string(r.pending);
    if (r.unknown > 0) text += ", unknown ids " + std::to_string(r.unknown);
    if (r.duplicates > 0) text += ", duplicate ids " + std::to_string(r.duplicates);
    if (r.stale > 0) text += ", asked with other prompts " + std::to_string(r.stale) + " (export them again)";
    return text + "; run " + run_id + ": " + r.status;
}

}  // namespace gpm
