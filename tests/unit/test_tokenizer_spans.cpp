// Cell spans of a prompt and the merge check on hand-made token boundaries. The
// check against real encodings is in test_tokenizer_encodings.cpp.
#include <doctest/doctest.h>

#include "tasks/core/error.h"
#include "tasks/core/grid.h"
#include "tasks/prompt/grid_format.h"
#include "tasks/prompt/merge_check.h"
#include "tasks/prompt/merge_check_prompt.h"
#include "tasks/transform/arc_eval.h"
#include "test_support.h"

using namespace gpm;

namespace {

int CheckSpansOn(const ArcTaskSet& set) {
    const std::vector<Alphabet> alphabets = {
        Alphabet(),
        Alphabet({"offence", "Subject", "Lub", "Fail", "Chev", "symb", "swung", "Ul", "escalate", "Chromebook"}, "paper"),
    };
    int prompts = 0;
    for (const auto& alphabet : alphabets) {
        for (const auto& format : GridFormats()) {
            ArcPromptSettings settings;
            settings.format = format.name;
            settings.alphabet = alphabet;
            for (const auto& task : set.tasks) {
                for (int t = 0; t < static_cast<int>(task.test.size()); ++t) {
                    const PromptWithSpans p = BuildArcPromptWithSpans(task, t, settings);
                    ++prompts;
                    REQUIRE(p.text == BuildArcPrompt(task, t, settings));
                    size_t cells = task.test[static_cast<size_t>(t)].input.cells.size();
                    for (const auto& pair : task.train) cells += pair.input.cells.size() + pair.output->cells.size();
                    REQUIRE(p.cells.size() == cells);
                    for (size_t k = 0; k < p.cells.size(); ++k) {
                        const CellSpan& c = p.cells[k];
                        REQUIRE(p.text.substr(c.begin, c.end - c.begin) == alphabet.Token(c.symbol));
                        if (k > 0) REQUIRE(p.cells[k - 1].end <= c.begin);
                    }
                }
            }
        }
    }
    return prompts;
}

}  // namespace

TEST_CASE("prompt with spans: the same text as EncodeTransformPrompt, every cell's token where the span says (demo tasks)") {
    const ArcTaskSet demo = LoadArcTasks(gpm::test::DemoArcDir());
    REQUIRE(!demo.tasks.empty());
    CHECK(CheckSpansOn(demo) > 0);
}

TEST_CASE("prompt with spans on the whole ARC corpus") {
    const ArcTaskSet* corpus = gpm::test::ArcCorpusOrSkip();
    if (!corpus) return;
    MESSAGE("prompts compared: " << CheckSpansOn(*corpus));
}

TEST_CASE("prompt with spans: grid numbering, and the encoder's errors") {
    const Grid a = GridFromRows({{1, 2}, {3, 4}});
    const Grid b = GridFromRows({{5}});
    const PromptWithSpans p = EncodeTransformPromptWithSpans({{a, b}}, b, *FindGridFormat("listing"), Alphabet());
    CHECK(p.text == EncodeTransformPrompt({{a, b}}, b, *FindGridFormat("listing"), Alphabet()));
    REQUIRE(p.cells.size() == 6);
    CHECK(p.cells[3].grid == 0);
    CHECK(p.cells[3].row == 1);
    CHECK(p.cells[3].col == 1);
    CHECK(p.cells[4].grid == 1);
    CHECK(p.cells[5].grid == 2);
    const Alphabet small({"x", "y"}, "two");
    std::string a_error, b_error;
    try { EncodeTransformPrompt({{a, b}}, b, *FindGridFormat("dense"), small); } catch (const InputError& e) { a_error = e.what(); }
    try { EncodeTransformPromptWithSpans({{a, b}}, b, *FindGridFormat("dense"), small); } catch (const InputError& e) { b_error = e.what(); }
    CHECK(!a_error.empty());
    CHECK(a_error == b_error);
}

TEST_CASE("merge check: tokens joining cells and cells split across tokens") {
    // "8686" as cells [0,1) [1,2) [2,3) [3,4); tokens "8" "686".
    std::vector<CellSpan> cells;
    for (std::uint32_t i = 0; i < 4; ++i) cells.push_back({i, i + 1, 0, 0, static_cast<std::uint8_t>(i), 0});
    MergeCheck check = CheckMerges(cells, {0, 1, 4});
    CHECK(check.tokens == 2);
    CHECK(check.tokens_joining_cells == 1);
    CHECK(check.cells_split == 0);
    CHECK(check.token_flags == std::vector<std::uint8_t>{0, kTokenJoinsCells});
    CHECK(ExplainMerges(check, "8686", cells, {0, 1, 4}) == "1 of 2 tokens join cells, e.g. \"686\" holds 3 cells");
    // " 8 6 8 6": cells at 1, 3, 5, 7; tokens " 8" " 6" " 8" " 6".
    cells.clear();
    for (std::uint32_t i = 0; i < 4; ++i) cells.push_back({2 * i + 1, 2 * i + 2, 0, 0, static_cast<std::uint8_t>(i), 0});
    check = CheckMerges(cells, {0, 2, 4, 6, 8});
    CHECK(check.Clean());
    CHECK(ExplainMerges(check, " 8 6 8 6", cells, {0, 2, 4, 6, 8}).starts_with("one token per cell"));
    // "Chromebook, Lub": "Chromebook" cut as "Chrom" "ebook".
    cells = {{0, 10, 0, 0, 0, 9}, {12, 15, 0, 0, 1, 2}};
    check = CheckMerges(cells, {0, 5, 10, 11, 15});
    CHECK(check.cells_split == 1);
    CHECK(check.tokens_joining_cells == 0);
    CHECK(check.token_flags == std::vector<std::uint8_t>{kTokenSplitsCell, kTokenSplitsCell, 0, 0});
    CHECK(ExplainMerges(check, "Chromebook, Lub", cells, {0, 5, 10, 11, 15}) ==
          "1 cell is split, e.g. \"Chromebook\" as \"Chrom|ebook\"");
    // Both at once: "ab" + "c|d" where cells are "a" "bc" "d": token "ab" joins a and
    // half of bc, so bc is split too.
    cells = {{0, 1, 0, 0, 0, 0}, {1, 3, 0, 0, 1, 1}, {3, 4, 0, 0, 2, 2}};
    check = CheckMerges(cells, {0, 2, 4});
    CHECK(check.tokens_joining_cells == 2);
    CHECK(check.cells_split == 1);
}

TEST_CASE("cell merge flags: which cells to mark on the grid") {
    // "8686" read as "8" "686": the first cell is clean, the other three share a token.
    std::vector<CellSpan> cells;
    for (std::uint32_t i = 0; i < 4; ++i) cells.push_back({i, i + 1, 0, 0, static_cast<std::uint8_t>(i), 0});
    const std::vector<std::uint32_t> dense{0, 1, 4};
    CHECK(CellMergeFlags(CheckMerges(cells, dense), cells, dense) ==
          std::vector<std::uint8_t>{0, kTokenJoinsCells, kTokenJoinsCells, kTokenJoinsCells});
    // "Chromebook, Lub": the first cell is split, the second is one token.
    cells = {{0, 10, 0, 0, 0, 9}, {12, 15, 0, 0, 1, 2}};
    const std::vector<std::uint32_t> split{0, 5, 10, 11, 15};
    CHECK(CellMergeFlags(CheckMerges(cells, split), cells, split) == std::vector<std::uint8_t>{kTokenSplitsCell, 0});
    // " 8 6": one token per cell, nothing to mark.
    cells = {{1, 2, 0, 0, 0, 8}, {3, 4, 0, 0, 1, 6}};
    const std::vector<std::uint32_t> spaced{0, 2, 4};
    CHECK(CellMergeFlags(CheckMerges(cells, spaced), cells, spaced) == std::vector<std::uint8_t>{0, 0});
    // "ab" + "cd" over cells "a" "bc" "d": a and bc share "ab", bc is also split.
    cells = {{0, 1, 0, 0, 0, 0}, {1, 3, 0, 0, 1, 1}, {3, 4, 0, 0, 2, 2}};
    const std::vector<std::uint32_t> both{0, 2, 4};
    CHECK(CellMergeFlags(CheckMerges(cells, both), cells, both) ==
          std::vector<std::uint8_t>{kTokenJoinsCells, kTokenJoinsCells | kTokenSplitsCell, kTokenJoinsCells});
}
