// Tests over the whole ARC corpus (not part of the repository): found through
// $GPM_ARC_DIR or ../shared/data/arc beside the checkout, skipped when absent.
#include <doctest/doctest.h>

#include <map>

#include "tasks/model/builtin_models.h"
#include "tasks/prompt/grid_format.h"
#include "tasks/transform/arc_eval.h"
#include "test_support.h"

using namespace gpm;

namespace {

const ArcTaskSet* CorpusOrSkip() { return gpm::test::ArcCorpusOrSkip(); }

}  // namespace

TEST_CASE("the ARC corpus loads completely: 400 training and 400 evaluation tasks") {
    const ArcTaskSet* corpus = CorpusOrSkip();
    if (!corpus) return;
    CHECK(corpus->errors.empty());
    std::map<std::string, int> per_split;
    for (const auto& task : corpus->tasks) ++per_split[task.split];
    CHECK(per_split["training"] == 400);
    CHECK(per_split["evaluation"] == 400);
    CHECK(per_split.size() == 2);
    CHECK(std::is_sorted(corpus->tasks.begin(), corpus->tasks.end(), [](const ArcTask& a, const ArcTask& b) {
        return a.split != b.split ? a.split < b.split : a.id < b.id;
    }));
}

TEST_CASE("decode(encode(grid)) == grid for every grid of the corpus, every format, two alphabets") {
    const ArcTaskSet* corpus = CorpusOrSkip();
    if (!corpus) return;
    const std::vector<Alphabet> alphabets = {
        Alphabet(),
        Alphabet({"offence", "Subject", "Lub", "Fail", "Chev", "symb", "swung", "Ul", "escalate", "Chromebook"}, "paper"),
    };
    int grids = 0;
    int failures = 0;
    for (const auto& alphabet : alphabets) {
        for (const auto& format : GridFormats()) {
            for (const auto& task : corpus->tasks) {
                for (const auto* pairs : {&task.train, &task.test}) {
                    for (const auto& pair : *pairs) {
                        for (const Grid* grid : {&pair.input, pair.output ? &*pair.output : nullptr}) {
                            if (!grid) continue;
                            ++grids;
                            const DecodeResult result = DecodeGrid(EncodeGrid(*grid, format, alphabet), format, alphabet);
                            if (!result.grid || *result.grid != *grid) {
                                // One message per failure would drown the report.
                                if (failures++ < 5) FAIL_CHECK(task.id << " " << format.name << " " << alphabet.Name() << ": " << result.error);
                            }
                        }
                    }
                }
            }
        }
    }
    CHECK(failures == 0);
    MESSAGE("round trip checked on " << grids << " grids");
    CHECK(grids > 6 * 800 * 6);
}

TEST_CASE("builtin:identity on the corpus solves exactly the tasks whose test outputs equal their inputs") {
    const ArcTaskSet* corpus = CorpusOrSkip();
    if (!corpus) return;
    const auto identity = CreateBuiltinModel("builtin:identity");
    std::map<std::string, ArcSummary> summaries;
    std::map<std::string, int> expected_solved;
    for (const auto& task : corpus->tasks) summaries[task.split].Add(RunArcTask(task, ArcPromptSettings(), *identity));

    for (const auto& task : corpus->tasks) {
        bool all_same = true;
        for (const auto& test : task.test) all_same = all_same && test.output && *test.output == test.input;
        expected_solved[task.split] += all_same ? 1 : 0;
    }
    for (const auto& [split, summary] : summaries) {
        MESSAGE("builtin:identity on " << split << ": " << summary.tasks_solved << " of " << summary.tasks
                                       << " tasks solved, " << summary.tests_solved << " of " << summary.tests
                                       << " test inputs");
        CHECK(summary.tasks == 400);
        CHECK(summary.tests_scored == summary.tests);
        CHECK(summary.decode_errors == 0);
        CHECK(summary.model_errors == 0);
        CHECK(summary.tasks_solved == expected_solved[split]);
    }
}
