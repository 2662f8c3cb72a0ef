// builtin:pcfg-search and the program search behind it.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "tasks/model/builtin_models.h"
#include "tasks/model/builtin_pcfg_search.h"
#include "tasks/transform/pcfg_eval.h"
#include "tasks/transform/pcfg_search.h"

using namespace gpm;

namespace {

using Seq = std::vector<int>;

std::vector<PcfgExample> ExamplesOf(const std::string& program_text, const std::vector<Seq>& inputs) {
    const PcfgProgram program = ParsePcfgProgram(program_text);
    std::vector<PcfgExample> examples;
    for (const auto& input : inputs) examples.push_back({input, Evaluate(program, input)});
    return examples;
}

bool Consistent(const PcfgProgram& program, const std::vector<PcfgExample>& examples) {
    for (const auto& e : examples) {
        if (Evaluate(program, e.input) != e.output) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("search finds a smallest consistent program") {
    const std::vector<Seq> inputs = {{1, 2, 3, 4}, {5, 6, 7, 8}, {9, 0, 1, 3}};
    const PcfgSearchResult reverse = SearchPcfgProgram(ExamplesOf("reverse(x[0:4])", inputs), 4);
    REQUIRE(reverse.found);
    CHECK(PcfgToPrefix(reverse.program) == "reverse(x[0:4])");
    CHECK(reverse.exhausted_size == 0);
    CHECK_FALSE(reverse.budget_exceeded);

    // copy is never needed: the identity has no operation.
    const PcfgSearchResult copy = SearchPcfgProgram(ExamplesOf("copy(copy(x[0:4]))", inputs), 4);
    REQUIRE(copy.found);
    CHECK(PcfgToPrefix(copy.program) == "x[0:4]");

    const auto examples = ExamplesOf("append(reverse(x[0:3]), echo(x[3:4]))", inputs);
    const PcfgSearchResult two = SearchPcfgProgram(examples, 4);
    REQUIRE(two.found);
    CHECK(two.program.Operations() == 3);
    CHECK(Consistent(two.program, examples));

    // One element doubled (swap_first_last, repeat and echo all do it on [a]).
    const auto single = ExamplesOf("append(swap_first_last(x[0:1]), x[1:3])", {{1, 2, 3}, {4, 5, 6}, {7, 7, 8}});
    const PcfgSearchResult swap = SearchPcfgProgram(single, 3);
    REQUIRE(swap.found);
    CHECK(swap.program.Operations() == 2);
    CHECK(Consistent(swap.program, single));
}

TEST_CASE("search on the paper's listing") {
    const std::vector<PcfgExample> examples = {
        {{6, 7, 7, 8, 1, 5, 9, 8, 9}, {1, 5, 9, 8, 9, 7, 7, 6, 6}},
        {{4, 3, 0, 3, 5, 0, 2, 3, 8}, {5, 0, 2, 3, 8, 3, 3, 4, 4}},
    };
    const PcfgSearchResult result = SearchPcfgProgram(examples, 9);
    REQUIRE(result.found);
    CHECK(result.program.Operations() == 4);
    CHECK(result.exhausted_size == 3);
    CHECK(Consistent(result.program, examples));
    CHECK(PcfgToPrefix(result.program) == "prepend(swap_first_last(repeat(x[0:2])), remove_first(x[2:4], x[4:9]))");
    CHECK(Evaluate(result.program, {1, 3, 3, 3, 7, 0, 1, 9, 9}) == Seq{7, 0, 1, 9, 9, 3, 3, 1, 1});
}

TEST_CASE("search says why when no program can exist") {
    const PcfgSearchResult lengths = SearchPcfgProgram({{{1, 2}, {1}}, {{3, 4}, {3, 4}}}, 2);
    CHECK_FALSE(lengths.found);
    CHECK(lengths.why_not ==
          "the outputs of examples 1 and 2 have different lengths (1 and 2): the length of a program's output "
          "depends only on the program");
    const PcfgSearchResult inputs = SearchPcfgProgram({{{1, 2}, {1}}, {{3, 4, 5}, {3}}}, 2);
    CHECK_FALSE(inputs.found);
    CHECK(inputs.why_not == "example 2 has an input of 3 symbols, expected 2: programs read fixed chunks of the input");
    CHECK_FALSE(SearchPcfgProgram({}, 0).found);

    // Every size up to the limit ruled out: 3 is not in the input.
    PcfgSearchLimits limits;
    limits.max_operations = 5;
    const PcfgSearchResult none = SearchPcfgProgram({{{1, 2}, {3}}}, 2, limits);
    CHECK_FALSE(none.found);
    CHECK_FALSE(none.budget_exceeded);
    CHECK(none.exhausted_size == 5);
    CHECK(none.why_not.empty());

    const PcfgSearchResult empty = SearchPcfgProgram({}, 3);
    REQUIRE(empty.found);
    CHECK(PcfgToPrefix(empty.program) == "x[0:3]");
}

TEST_CASE("search stops at its budget") {
    const PcfgTask task = GeneratePcfgTask(32, 31, 0);
    PcfgSearchLimits steps;
    steps.time_budget_ms = 0;
    steps.max_expansions = 10;
    const PcfgSearchResult stopped = SearchPcfgProgram(task.examples, task.k, steps);
    CHECK_FALSE(stopped.found);
    CHECK(stopped.budget_exceeded);
    CHECK(stopped.expansions == 10);

    // A time budget ends a search that cannot finish in it (k 32, w 31 takes far
    // longer than 5 ms); how long past the budget it runs is BM_PcfgSearchOverrun's.
    PcfgSearchLimits time;
    time.time_budget_ms = 5;
    const PcfgSearchResult timed = SearchPcfgProgram(GeneratePcfgTask(32, 31, 1).examples, 32, time);
    CHECK_FALSE(timed.found);
    CHECK(timed.budget_exceeded);
}

TEST_CASE("builtin:pcfg-search answers through encode_answer, or says no_program") {
    const auto model = CreateBuiltinModel("builtin:pcfg-search");
    REQUIRE(model);
    CHECK(model->Name() == "builtin:pcfg-search");
    CHECK(model->IsBaseline());

    const PcfgTask task = GeneratePcfgTask(8, 3, 42);
    CompletionRequest request = BuildPcfgRequest(task, PcfgPromptSettings{});
    request.samples = 2;
    const std::vector<Completion> completions = model->Complete(request);
    REQUIRE(completions.size() == 2);
    CHECK(completions[0].text == " 7 7 5 5 6 5 6 0 8 8");  // ";" cut as a stop string
    CHECK(completions[0].finish_reason == "stop");
    CHECK(completions[1].text == completions[0].text);
    CHECK(completions[0].error.empty());
    CHECK(completions[0].completion_tokens == 10);
    CHECK(RunPcfgTask(task, PcfgPromptSettings{}, *model).correct);

    CompletionRequest short_request = request;
    short_request.max_tokens = 3;
    CHECK(model->Complete(short_request).front().finish_reason == "length");
    CHECK(model->Complete(short_request).front().text == " 7 7 5");

    // No program within the budget: empty text, no identity fallback.
    PcfgSearchLimits tiny;
    tiny.time_budget_ms = 0;
    tiny.max_expansions = 1;
    PcfgSearchModel limited(tiny);
    const PcfgTask hard = GeneratePcfgTask(32, 31, 0);
    const Completion none = limited.Complete(BuildPcfgRequest(hard, PcfgPromptSettings{})).front();
    CHECK(none.text.empty());
    CHECK(none.finish_reason == "no_program");
    CHECK(none.error.empty());
    const PcfgTaskResult unsolved = RunPcfgTask(hard, PcfgPromptSettings{}, limited);
    CHECK_FALSE(unsolved.correct);
    PcfgSummary summary;
    summary.Add(unsolved);
    CHECK(summary.cells.front().no_answer == 1);

    CompletionRequest text_only;
    text_only.prompt = " 1 2, 2 1; 3 4,";
    const Completion error = model->Complete(text_only).front();
    CHECK(error.finish_reason == "error");
    CHECK(error.error == "builtin:pcfg-search needs a structured prompt");
    CHECK(PcfgSearchModel().Limits().time_budget_ms == PcfgSearchModel::kDefaultBudgetMs);
}

TEST_CASE("pcfg-search solves every task with w <= 3 and k <= 8 within the sweep's step budget") {
    // Steps, not milliseconds: the same verdict on a busy machine and under the
    // sanitizers. How long the slowest task takes is BM_PcfgSearchEasyCells's.
    const int tasks_per_cell = 100;
    PcfgSearchLimits limits;
    limits.time_budget_ms = 0;
    limits.max_expansions = PcfgSearchModel::kSweepSteps;
    PcfgSweepOptions sweep;
    sweep.ks = {1, 2, 4, 8};
    sweep.ws = {0, 1, 3};
    int tasks = 0;
    int found = 0;
    int correct = 0;
    std::int64_t most_steps = 0;
    std::string wrong;
    for (const auto& cell : PcfgSweepCells(sweep)) {
        for (int seed = 0; seed < tasks_per_cell; ++seed) {
            const PcfgTask task = GeneratePcfgTask(cell.k, cell.w, static_cast<std::uint64_t>(seed));
            const PcfgSearchResult result = SearchPcfgProgram(task.examples, task.k, limits);
            ++tasks;
            most_steps = std::max(most_steps, result.expansions);
            if (!result.found) {
                FAIL_CHECK("no program for " << task.Id() << ": " << PcfgToPrefix(task.program));
                continue;
            }
            ++found;
            CHECK(result.program.Operations() <= task.w);
            CHECK(Consistent(result.program, task.examples));
            if (Evaluate(result.program, task.query.input) == task.query.output) {
                ++correct;
            } else {
                // Two consistent programs, the generator's and the one found, that
                // differ on the query: the examples did not pin the program down.
                wrong += "\n  " + task.Id() + ": " + PcfgToPrefix(task.program) + " vs " + PcfgToPrefix(result.program);
            }
        }
    }
    CHECK(tasks == 9 * tasks_per_cell);
    CHECK(found == tasks);
    CHECK(correct * 100 >= 99 * tasks);
    MESSAGE("pcfg-search, w <= 3 and k <= 8: " << found << "/" << tasks << " consistent, " << correct << "/" << tasks
                                               << " correct on the query, at most " << most_steps << " steps"
                                               << std::string(wrong.empty() ? "" : "; wrong:") << wrong);
}
