// builtin:induction: each family of rules, the order of hypotheses, the demo tasks,
// the fallback, and the ARC corpus.
//
//   symmetries and shape rules
//   one test per family
//   InduceGridRule and the model
//   demo tasks
//   the corpus (skipped when absent)
#include <doctest/doctest.h>

#include <chrono>
#include <map>

#include "tasks/core/rng.h"
#include "tasks/model/builtin_induction.h"
#include "tasks/model/builtin_models.h"
#include "tasks/model/builtin_ngram.h"
#include "tasks/prompt/grid_format.h"
#include "tasks/transform/arc_eval.h"
#include "test_support.h"

using namespace gpm;

namespace {

Grid RandomGrid(Rng& rng, int rows, int cols, int symbols = 10) {
    Grid grid(rows, cols);
    for (auto& cell : grid.cells) cell = static_cast<std::uint8_t>(rng.Below(static_cast<std::uint64_t>(symbols)));
    return grid;
}

// Examples of `transform` on random inputs of the given shapes.
template <typename Transform>
GridExamples Examples(const std::vector<GridShape>& shapes, Transform transform, std::uint64_t seed = 1) {
    Rng rng(seed);
    GridExamples examples;
    for (const auto& shape : shapes) {
        Grid input = RandomGrid(rng, shape.rows, shape.cols);
        Grid output = transform(input);
        examples.push_back({std::move(input), std::move(output)});
    }
    return examples;
}

const std::vector<GridShape> kSquareShapes = {{3, 3}, {4, 4}, {5, 5}};
const std::vector<GridShape> kMixedShapes = {{3, 4}, {5, 2}, {4, 6}};

// The answer InduceGridRule gives for a fresh query of the given shape, next to
// what `transform` says it should be.
template <typename Transform>
void CheckInduced(const GridExamples& examples, GridShape query_shape, Transform transform, GridRule::Kind kind) {
    Rng rng(99);
    const Grid query = RandomGrid(rng, query_shape.rows, query_shape.cols);
    const auto rule = InduceGridRule(examples, query);
    REQUIRE(rule);
    CHECK(rule->kind == kind);
    const auto answer = ApplyGridRule(*rule, query);
    REQUIRE(answer);
    CHECK(*answer == transform(query));
}

Grid Upscale(const Grid& g, int fr, int fc) {
    Grid out(g.rows * fr, g.cols * fc);
    for (int r = 0; r < out.rows; ++r) {
        for (int c = 0; c < out.cols; ++c) out.At(r, c) = g.At(r / fr, c / fc);
    }
    return out;
}

Grid Tile(const Grid& g, int fr, int fc) {
    Grid out(g.rows * fr, g.cols * fc);
    for (int r = 0; r < out.rows; ++r) {
        for (int c = 0; c < out.cols; ++c) out.At(r, c) = g.At(r % g.rows, c % g.cols);
    }
    return out;
}

Grid Recolour(Grid g, const std::map<int, int>& map) {
    for (auto& cell : g.cells) {
        if (const auto it = map.find(cell); it != map.end()) cell = static_cast<std::uint8_t>(it->second);
    }
    return g;
}

CompletionRequest Request(const GridExamples& examples, const Grid& query) {
    CompletionRequest request;
    request.prompt = "input:\n1 2\noutput:\n2 1\n---\ninput:\n3 4\noutput:\n";
    StructuredPrompt structured;
    structured.examples = examples;
    structured.query = query;
    structured.encode_answer = [](const Grid& grid) {
        return EncodeGrid(grid, *FindGridFormat("listing"), Alphabet()) + "\n";
    };
    request.structured = std::move(structured);
    return request;
}

ArcTask Demo(const std::string& name) { return LoadArcTaskFile(gpm::test::DemoArcDir() / (name + ".json")); }

}  // namespace

// ---- symmetries and shape rules -----------------------------------------------------

TEST_CASE("the eight symmetries on a 2x3 grid") {
    const Grid g = GridFromRows({{1, 2, 3}, {4, 5, 6}});
    CHECK(ApplySymmetry(Symmetry::Identity, g) == g);
    CHECK(ApplySymmetry(Symmetry::FlipHorizontal, g) == GridFromRows({{3, 2, 1}, {6, 5, 4}}));
    CHECK(ApplySymmetry(Symmetry::FlipVertical, g) == GridFromRows({{4, 5, 6}, {1, 2, 3}}));
    CHECK(ApplySymmetry(Symmetry::Rotate180, g) == GridFromRows({{6, 5, 4}, {3, 2, 1}}));
    CHECK(ApplySymmetry(Symmetry::Transpose, g) == GridFromRows({{1, 4}, {2, 5}, {3, 6}}));
    CHECK(ApplySymmetry(Symmetry::Rotate90, g) == GridFromRows({{4, 1}, {5, 2}, {6, 3}}));
    CHECK(ApplySymmetry(Symmetry::Rotate270, g) == GridFromRows({{3, 6}, {2, 5}, {1, 4}}));
    CHECK(ApplySymmetry(Symmetry::AntiTranspose, g) == GridFromRows({{6, 3}, {5, 2}, {4, 1}}));
    for (const Symmetry s : kSymmetries) CHECK(SwapsAxes(s) == (ApplySymmetry(s, g).rows == 3));
    // Four quarter turns are the identity.
    Grid turned = g;
    for (int i = 0; i < 4; ++i) turned = ApplySymmetry(Symmetry::Rotate90, turned);
    CHECK(turned == g);
}

TEST_CASE("shape rules: every rule that holds, simplest first") {
    using Kind = ShapeRule::Kind;
    CHECK(FitShapeRules({}).empty());
    // Squares of one size: same, transposed, and constant all hold.
    GridExamples examples = {{Grid(3, 3), Grid(3, 3)}, {Grid(3, 3), Grid(3, 3)}};
    CHECK(FitShapeRules(examples) == std::vector<ShapeRule>{{Kind::SameAsInput, {}}, {Kind::Transposed, {}},
                                                             {Kind::Constant, {3, 3}}});
    examples = {{Grid(2, 3), Grid(3, 2)}, {Grid(4, 1), Grid(1, 4)}};
    CHECK(FitShapeRules(examples) == std::vector<ShapeRule>{{Kind::Transposed, {}}});
    examples = {{Grid(2, 3), Grid(4, 9)}, {Grid(1, 1), Grid(2, 3)}};
    CHECK(FitShapeRules(examples) == std::vector<ShapeRule>{{Kind::Scaled, {2, 3}}});
    examples = {{Grid(4, 6), Grid(2, 2)}, {Grid(6, 3), Grid(3, 1)}};
    CHECK(FitShapeRules(examples) == std::vector<ShapeRule>{{Kind::Divided, {2, 3}}});
    examples = {{Grid(4, 6), Grid(2, 2)}, {Grid(5, 5), Grid(2, 2)}};
    CHECK(FitShapeRules(examples) == std::vector<ShapeRule>{{Kind::Constant, {2, 2}}});
    examples = {{Grid(4, 6), Grid(2, 2)}, {Grid(5, 5), Grid(3, 3)}};
    CHECK(FitShapeRules(examples).empty());

    CHECK(ShapeRule{Kind::Scaled, {2, 3}}.Apply({2, 2}) == GridShape{4, 6});
    CHECK(ShapeRule{Kind::Divided, {2, 3}}.Apply({4, 6}) == GridShape{2, 2});
    CHECK_FALSE(ShapeRule{Kind::Divided, {2, 3}}.Apply({5, 6}));
    CHECK(ShapeRule{Kind::Transposed, {}}.Apply({2, 5}) == GridShape{5, 2});
    CHECK(ShapeRule{Kind::Constant, {7, 1}}.Apply({2, 5}) == GridShape{7, 1});
}

// ---- one test per family ------------------------------------------------------------

TEST_CASE("each symmetry is induced from examples of it") {
    for (const Symmetry s : kSymmetries) {
        CAPTURE(SymmetryName(s));
        const auto transform = [s](const Grid& g) { return ApplySymmetry(s, g); };
        // Rectangles tell all eight apart; squares too, unless a random input is symmetric.
        const auto examples = Examples(kMixedShapes, transform);
        const auto rule = FitSymmetry(examples, s, false);
        REQUIRE(rule);
        CHECK_FALSE(rule->recolour);
        CHECK(rule->Describe() == SymmetryName(s));
        CheckInduced(examples, {6, 3}, transform, GridRule::Kind::Symmetry);
        CheckInduced(Examples(kSquareShapes, transform), {4, 4}, transform, GridRule::Kind::Symmetry);
        for (const Symmetry other : kSymmetries) {
            if (other != s) CHECK_FALSE(FitSymmetry(examples, other, true));
        }
    }
}

TEST_CASE("a recolouring is learnt after the map, and unseen symbols keep theirs") {
    const std::map<int, int> swap = {{1, 2}, {2, 1}, {3, 7}};
    const auto transform = [&](const Grid& g) { return Recolour(ApplySymmetry(Symmetry::FlipVertical, g), swap); };
    const auto examples = Examples(kMixedShapes, transform);
    CHECK_FALSE(FitSymmetry(examples, Symmetry::FlipVertical, false));
    const auto rule = FitSymmetry(examples, Symmetry::FlipVertical, true);
    REQUIRE(rule);
    REQUIRE(rule->recolour);
    CHECK((*rule->recolour)[1] == 2);
    CHECK((*rule->recolour)[3] == 7);
    CHECK((*rule->recolour)[0] == 0);
    CHECK(rule->Describe() == "flip vertical, recolour 1->2 2->1 3->7");
    CheckInduced(examples, {2, 7}, transform, GridRule::Kind::Symmetry);

    // A symbol the examples never showed is left alone.
    const GridExamples plain = {{GridFromRows({{1, 0}}), GridFromRows({{2, 0}})}};
    const auto recolour = InduceGridRule(plain, GridFromRows({{1, 5, 0}}));
    REQUIRE(recolour);
    CHECK(ApplyGridRule(*recolour, GridFromRows({{1, 5, 0}})) == GridFromRows({{2, 5, 0}}));

    // Two outputs for one input symbol: no recolouring explains it.
    const GridExamples clash = {{GridFromRows({{1, 1}}), GridFromRows({{2, 3}})}};
    CHECK_FALSE(FitSymmetry(clash, Symmetry::Identity, true));
}

TEST_CASE("upscaling by integer factors, with or without a recolouring") {
    const auto transform = [](const Grid& g) { return Upscale(g, 2, 3); };
    const auto examples = Examples(kMixedShapes, transform);
    const auto rule = FitUpscale(examples, false);
    REQUIRE(rule);
    CHECK(rule->factors == GridShape{2, 3});
    CHECK(rule->Describe() == "upscale 2x3");
    CheckInduced(examples, {3, 3}, transform, GridRule::Kind::Upscale);
    // Same-size examples are no upscale.
    CHECK_FALSE(FitUpscale(Examples(kMixedShapes, [](const Grid& g) { return g; }), true));

    const auto recoloured = [](const Grid& g) { return Recolour(Upscale(g, 3, 3), {{5, 0}}); };
    CheckInduced(Examples(kMixedShapes, recoloured), {2, 2}, recoloured, GridRule::Kind::Upscale);
}

TEST_CASE("tiling modulo the input size, plain and mirrored") {
    const auto tile = [](const Grid& g) { return Tile(g, 2, 3); };
    const auto examples = Examples(kMixedShapes, tile);
    const auto rule = FitTiling(examples);
    REQUIRE(rule);
    CHECK(rule->Describe() == "tile 2x3");
    CheckInduced(examples, {4, 5}, tile, GridRule::Kind::Tile);

    // [g | flip(g)] over [flipv(g) | rot180(g)], as in ARC's mirrored tilings.
    const auto mirrored = [](const Grid& g) {
        Grid out(g.rows * 2, g.cols * 2);
        const Grid parts[4] = {g, ApplySymmetry(Symmetry::FlipHorizontal, g), ApplySymmetry(Symmetry::FlipVertical, g),
                               ApplySymmetry(Symmetry::Rotate180, g)};
        for (int b = 0; b < 4; ++b) {
            for (int r = 0; r < g.rows; ++r) {
                for (int c = 0; c < g.cols; ++c) out.At((b / 2) * g.rows + r, (b % 2) * g.cols + c) = parts[b].At(r, c);
            }
        }
        return out;
    };
    const auto mirrored_examples = Examples(kMixedShapes, mirrored);
    const auto mirrored_rule = FitTiling(mirrored_examples);
    REQUIRE(mirrored_rule);
    CHECK(mirrored_rule->Describe() == "tile 2x2 (identity, flip horizontal, flip vertical, rotate 180)");
    CheckInduced(mirrored_examples, {3, 5}, mirrored, GridRule::Kind::Tile);
}

TEST_CASE("downsampling takes one cell per block, at the first offset that fits") {
    const auto transform = [](const Grid& g) {
        Grid out(g.rows / 2, g.cols / 3);
        for (int r = 0; r < out.rows; ++r) {
            for (int c = 0; c < out.cols; ++c) out.At(r, c) = g.At(r * 2 + 1, c * 3 + 2);
        }
        return out;
    };
    const auto examples = Examples({{4, 6}, {6, 3}, {2, 9}}, transform);
    const auto rule = FitDownsample(examples, false);
    REQUIRE(rule);
    CHECK(rule->offset == GridShape{1, 2});
    CHECK(rule->Describe() == "downsample 2x3 at 1x2");
    CheckInduced(examples, {8, 6}, transform, GridRule::Kind::Downsample);
    // A query the factors do not divide cannot be answered by this rule.
    CHECK_FALSE(ApplyGridRule(*rule, Grid(5, 6)));
}

TEST_CASE("a constant output is answered whatever the query") {
    const Grid answer = GridFromRows({{1, 2}, {3, 4}});
    const auto constant = [&](const Grid&) { return answer; };
    const auto examples = Examples(kMixedShapes, constant);
    const auto rule = FitConstantOutput(examples);
    REQUIRE(rule);
    CHECK(rule->Describe() == "constant output 2x2");
    CheckInduced(examples, {9, 9}, constant, GridRule::Kind::Constant);
    CHECK_FALSE(FitConstantOutput(Examples(kMixedShapes, [](const Grid& g) { return g; })));
}

TEST_CASE("per-cell sources: a fixed input cell or a constant, for a constant output shape") {
    // Output cell 0 copies input (2, 1), cell 1 is always 6, cell 2 copies input (0, 0).
    const auto transform = [](const Grid& g) { return GridFromRows({{g.At(2, 1), 6, g.At(0, 0)}}); };
    const auto examples = Examples({{3, 3}, {4, 4}, {3, 5}, {5, 3}}, transform);
    const auto rule = FitCellSources(examples);
    REQUIRE(rule);
    CHECK(rule->shape == GridShape{1, 3});
    CHECK(rule->cells == std::vector<CellSource>{{2, 1, -1}, {-1, -1, 6}, {0, 0, -1}});
    CHECK(rule->Describe() == "cells 1x3 (2 from input)");
    CheckInduced(examples, {3, 3}, transform, GridRule::Kind::Cells);

    // When several input cells agree in every example, the first in row-major order.
    const GridExamples twins = {{GridFromRows({{1, 1}, {0, 2}}), GridFromRows({{1}})},
                                {GridFromRows({{3, 3}, {3, 0}}), GridFromRows({{3}})}};
    const auto twin_rule = FitCellSources(twins);
    REQUIRE(twin_rule);
    CHECK(twin_rule->cells == std::vector<CellSource>{{0, 0, -1}});

    // Only cells inside the query count.
    const GridExamples far = {{GridFromRows({{0, 0, 1}}), GridFromRows({{1}})},
                              {GridFromRows({{0, 0, 2}}), GridFromRows({{2}})}};
    const Grid narrow(1, 2);
    CHECK(FitCellSources(far));
    CHECK_FALSE(FitCellSources(far, &narrow));

    // An output value that no input cell carries in every example.
    const GridExamples none = {{GridFromRows({{1, 2}}), GridFromRows({{3}})},
                               {GridFromRows({{1, 2}}), GridFromRows({{4}})}};
    CHECK_FALSE(FitCellSources(none));
}

// ---- InduceGridRule and the model ---------------------------------------------------

TEST_CASE("InduceGridRule prefers the simpler hypothesis") {
    // Identity and "every cell from its own position" both fit: identity comes first.
    const auto identity = Examples(kSquareShapes, [](const Grid& g) { return g; });
    const auto rule = InduceGridRule(identity, Grid(3, 3));
    REQUIRE(rule);
    CHECK(rule->kind == GridRule::Kind::Symmetry);
    CHECK(rule->symmetry == Symmetry::Identity);

    // All outputs equal: the constant, not a recolouring that sends everything to 0.
    const GridExamples zeros = {{GridFromRows({{1, 2}}), GridFromRows({{0, 0}})},
                                {GridFromRows({{3, 4}}), GridFromRows({{0, 0}})}};
    const auto constant = InduceGridRule(zeros, GridFromRows({{5, 6}}));
    REQUIRE(constant);
    CHECK(constant->kind == GridRule::Kind::Constant);

    // A rule that fits but cannot answer the query gives way to the next one.
    const GridExamples transposes = {{GridFromRows({{1, 2}, {3, 4}}), GridFromRows({{1, 3}, {2, 4}})}};
    const auto next = InduceGridRule(transposes, GridFromRows({{1, 2, 3}}));
    REQUIRE(next);
    CHECK(next->kind == GridRule::Kind::Symmetry);
    CHECK(next->symmetry == Symmetry::Transpose);

    CHECK_FALSE(InduceGridRule({}, Grid(2, 2)));
    CHECK_FALSE(InduceGridRule(identity, Grid()));
}

TEST_CASE("builtin:induction is registered after builtin:ngram and answers through encode_answer") {
    const auto names = BuiltinModelNames();
    REQUIRE(names.size() >= 4);
    CHECK(names[3] == "builtin:induction");
    const auto model = CreateBuiltinModel("builtin:induction");
    REQUIRE(model);
    CHECK(model->IsBaseline());

    const auto examples = Examples(kMixedShapes, [](const Grid& g) { return ApplySymmetry(Symmetry::Rotate90, g); });
    CompletionRequest request = Request(examples, GridFromRows({{1, 2, 3}, {4, 5, 6}}));
    request.samples = 2;
    auto completions = model->Complete(request);
    REQUIRE(completions.size() == 2);
    for (const auto& completion : completions) {
        CHECK(completion.text == "4, 1\n5, 2\n6, 3\n");
        CHECK(completion.finish_reason == "stop");
        CHECK(completion.error.empty());
        CHECK(completion.completion_tokens == 6);
    }

    request.samples = 1;
    request.max_tokens = 3;
    CHECK(model->Complete(request)[0].text == "4, 1\n5");
    CHECK(model->Complete(request)[0].finish_reason == "length");
    request.max_tokens = 0;
    request.stop = {"\n5"};
    CHECK(model->Complete(request)[0].text == "4, 1");
    CHECK(model->Complete(request)[0].finish_reason == "stop");
}

TEST_CASE("builtin:induction without a rule guesses a grid of the predicted size, never a runaway listing") {
    InductionModel model;
    // Gravity: no map of the families explains where the cells fall; the output is
    // the input's size, and ngram's text is no grid of that size.
    const ArcTask task = Demo("gravity_no_answer");
    CompletionRequest request = BuildArcRequest(task, 0, ArcPromptSettings());
    CHECK_FALSE(InduceGridRule(request.structured->examples, request.structured->query));
    const Completion completion = model.Complete(request).front();
    CHECK(completion.finish_reason == "guess");
    CHECK(completion.error.empty());
    // The guess is the query itself, written as the format writes a grid.
    CHECK(completion.text == request.structured->encode_answer(request.structured->query));

    // No structure at all: ngram's answer on the text.
    CompletionRequest text;
    text.prompt = "1 2 3 1 2 3 1 2";
    text.max_tokens = 4;
    const Completion fallback = model.Complete(text).front();
    CHECK(fallback.text == " 3 1 2 3");
    CHECK(fallback.finish_reason == "fallback");
}

TEST_CASE("builtin:induction guesses a grid of the commonest output symbol when the size is not the query's") {
    StructuredPrompt s;
    // Each output: the input, then its first row as often as the input has rows. No
    // map fits, the shape rule "scaled 2x1" does.
    s.examples.push_back({GridFromRows({{1, 2}, {3, 4}}), GridFromRows({{1, 2}, {3, 4}, {1, 2}, {1, 2}})});
    s.examples.push_back({GridFromRows({{5, 6, 7}}), GridFromRows({{5, 6, 7}, {5, 6, 7}})});
    s.query = GridFromRows({{1, 1}, {2, 2}});
    const GridFormat& format = *FindGridFormat("listing");
    const Alphabet digits = Alphabet::Digits();
    s.encode_answer = [&](const Grid& g) { return EncodeGrid(g, format, digits) + "\n"; };
    s.decode_answer = [&](const std::string& t) { return DecodeGrid(t, format, digits).grid; };
    CHECK_FALSE(InduceGridRule(s.examples, s.query));
    CompletionRequest request;
    request.structured = s;
    // No prompt text for ngram to continue: a 4x2 grid of the commonest output
    // symbol (1 and 2 are tied; the lower one wins).
    request.prompt = "";
    const Completion guess = InductionModel().Complete(request).front();
    CHECK(guess.finish_reason == "guess");
    CHECK(DecodeGrid(guess.text, format, digits).grid == GridFromRows({{1, 1}, {1, 1}, {1, 1}, {1, 1}}));
}

TEST_CASE("builtin:induction abstains when no output size fits the examples") {
    StructuredPrompt s;
    s.examples.push_back({GridFromRows({{1, 2}}), GridFromRows({{1}})});
    s.examples.push_back({GridFromRows({{1, 2, 3}}), GridFromRows({{1, 2}, {3, 4}})});
    s.query = GridFromRows({{4, 4}});
    const GridFormat& format = *FindGridFormat("listing");
    const Alphabet digits = Alphabet::Digits();
    s.encode_answer = [&](const Grid& g) { return EncodeGrid(g, format, digits) + "\n"; };
    s.decode_answer = [&](const std::string& t) { return DecodeGrid(t, format, digits).grid; };
    CompletionRequest request;
    request.prompt = "1, 2\n---\n1\n";
    request.structured = s;
    const Completion none = InductionModel().Complete(request).front();
    CHECK(none.finish_reason == "abstain");
    CHECK(none.text.empty());
    CHECK(none.error.empty());
}

// ---- demo tasks ---------------------------------------------------------------------

TEST_CASE("builtin:induction on the demo tasks") {
    InductionModel model;
    // Rules inside the families: per-cell sources, flips, recolouring, upscaling.
    for (const std::string name : {"corners", "mirror", "mirror_symmetric", "recolor", "grow"}) {
        CAPTURE(name);
        const ArcTaskResult result = RunArcTask(Demo(name), ArcPromptSettings(), model);
        CHECK(result.Solved());
        for (const auto& test : result.tests) CHECK(test.completion.finish_reason == "stop");
    }
    // Filling rows from their first cell is no map of the families.
    const ArcTaskResult fill = RunArcTask(Demo("fill_rows"), ArcPromptSettings(), model);
    for (const auto& test : fill.tests) CHECK(test.completion.finish_reason != "stop");

    const ArcTask corners = Demo("corners");
    const CompletionRequest request = BuildArcRequest(corners, 0, ArcPromptSettings());
    const auto rule = InduceGridRule(request.structured->examples, request.structured->query);
    REQUIRE(rule);
    CHECK(rule->Describe() == "cells 4x4 (4 from input)");
}

// ---- the corpus ---------------------------------------------------------------------

TEST_CASE("builtin:induction on the ARC corpus") {
    const ArcTaskSet* corpus = gpm::test::ArcCorpusOrSkip();
    if (!corpus) return;
    InductionModel model;
    std::map<std::string, ArcSummary> summaries;
    std::map<std::string, int> by_fallback;
    std::map<std::string, int> how;  // test inputs by finish reason
    const auto start = std::chrono::steady_clock::now();
    for (const auto& task : corpus->tasks) {
        const ArcTaskResult result = RunArcTask(task, ArcPromptSettings(), model);
        summaries[task.split].Add(result);
        const bool fallback = std::any_of(result.tests.begin(), result.tests.end(), [](const ArcTestResult& t) {
            return t.completion.finish_reason == "fallback";
        });
        if (result.Solved() && fallback) ++by_fallback[task.split];
        for (const auto& t : result.tests) {
            ++how[t.completion.finish_reason];
            // Every answer is one grid or none: never a listing that does not decode.
            if (t.completion.finish_reason != "abstain") CHECK_MESSAGE(t.decode_error.empty(), task.id << ": " << t.decode_error);
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    int solved = 0;
    for (const auto& [split, summary] : summaries) {
        MESSAGE("builtin:induction on " << split << ": " << summary.tasks_solved << " of " << summary.tasks
                                        << " tasks solved (" << by_fallback[split] << " of them by the ngram fallback), "
                                        << summary.tests_solved << " of " << summary.tests << " test inputs");
        CHECK(summary.model_errors == 0);
        solved += summary.tasks_solved;
    }
    CHECK(solved > 0);
    MESSAGE("answers by finish reason: stop " << how["stop"] << ", fallback " << how["fallback"] << ", guess "
                                              << how["guess"] << ", abstain " << how["abstain"]);
    MESSAGE("builtin:induction on " << corpus->tasks.size() << " tasks: " << seconds * 1000.0 << " ms");
}
