// builtin:induction.
//
//   Symmetries         the eight maps and their shapes
//   Shape rules        (a): how the output size follows from the input size
//   Colour fitting     one pass over the examples for a position map
//   Families           one Fit* per family of maps
//   Applying a rule    ApplyGridRule, Describe
//   InduceGridRule     the order of the hypotheses
//   InductionModel     answer, or fall back to builtin:ngram
#include "tasks/model/builtin_induction.h"

#include <algorithm>
#include <chrono>
#include <string_view>
#include <unordered_map>

#include "tasks/model/builtin_ngram.h"

namespace gpm {

namespace {

GridShape ShapeOf(const Grid& grid) { return {grid.rows, grid.cols}; }

GridShape Transposed(GridShape shape) { return {shape.cols, shape.rows}; }

}  // namespace

// ---- Symmetries ---------------------------------------------------------------------

const char* SymmetryName(Symmetry symmetry) {
    switch (symmetry) {
        case Symmetry::Identity: return "identity";
        case Symmetry::FlipHorizontal: return "flip horizontal";
        case Symmetry::FlipVertical: return "flip vertical";
        case Symmetry::Rotate180: return "rotate 180";
        case Symmetry::Transpose: return "transpose";
        case Symmetry::Rotate90: return "rotate 90";
        case Symmetry::Rotate270: return "rotate 270";
        case Symmetry::AntiTranspose: return "anti-transpose";
    }
    return "?";
}

bool SwapsAxes(Symmetry symmetry) {
    return symmetry == Symmetry::Transpose || symmetry == Symmetry::Rotate90 || symmetry == Symmetry::Rotate270 ||
           symmetry == Symmetry::AntiTranspose;
}

std::pair<int, int> SymmetrySource(Symmetry symmetry, int row, int col, GridShape input) {
    const int h = input.rows;
    const int w = input.cols;
    switch (symmetry) {
        case Symmetry::Identity: return {row, col};
        case Symmetry::FlipHorizontal: return {row, w - 1 - col};
        case Symmetry::FlipVertical: return {h - 1 - row, col};
        case Symmetry::Rotate180: return {h - 1 - row, w - 1 - col};
        // The output is w x h: row < w, col < h.
        case Symmetry::Transpose: return {col, row};
        case Symmetry::Rotate90: return {h - 1 - col, row};
        case Symmetry::Rotate270: return {col, w - 1 - row};
        case Symmetry::AntiTranspose: return {h - 1 - col, w - 1 - row};
    }
    return {row, col};
}

Grid ApplySymmetry(Symmetry symmetry, const Grid& grid) {
    const GridShape in = ShapeOf(grid);
    const GridShape out = SwapsAxes(symmetry) ? Transposed(in) : in;
    Grid result(out.rows, out.cols);
    for (int r = 0; r < out.rows; ++r) {
        for (int c = 0; c < out.cols; ++c) {
            const auto [sr, sc] = SymmetrySource(symmetry, r, c, in);
            result.At(r, c) = grid.At(sr, sc);
        }
    }
    return result;
}

// ---- Shape rules --------------------------------------------------------------------

namespace {

template <typename Predicate>
bool AllExamples(const GridExamples& examples, Predicate predicate) {
    return !examples.empty() && std::all_of(examples.begin(), examples.end(), predicate);
}

// The integer factors (fr, fc) with output = input * factors in every example.
std::optional<GridShape> CommonScale(const GridExamples& examples) {
    if (examples.empty()) return std::nullopt;
    const auto& first = examples.front();
    if (first.input.Empty() || first.output.rows % first.input.rows != 0 || first.output.cols % first.input.cols != 0) {
        return std::nullopt;
    }
    const GridShape factors{first.output.rows / first.input.rows, first.output.cols / first.input.cols};
    if (factors.rows < 1 || factors.cols < 1 || (factors.rows == 1 && factors.cols == 1)) return std::nullopt;
    const bool all = AllExamples(examples, [&](const StructuredPrompt::Example& e) {
        return e.output.rows == e.input.rows * factors.rows && e.output.cols == e.input.cols * factors.cols;
    });
    return all ? std::optional(factors) : std::nullopt;
}

// The integer factors with output = input / factors (exactly) in every example.
std::optional<GridShape> CommonDivisor(const GridExamples& examples) {
    if (examples.empty()) return std::nullopt;
    const auto& first = examples.front();
    if (first.output.Empty() || first.input.rows % first.output.rows != 0 || first.input.cols % first.output.cols != 0) {
        return std::nullopt;
    }
    const GridShape factors{first.input.rows / first.output.rows, first.input.cols / first.output.cols};
    if (factors.rows == 1 && factors.cols == 1) return std::nullopt;
    const bool all = AllExamples(examples, [&](const StructuredPrompt::Example& e) {
        return e.output.rows * factors.rows == e.input.rows && e.output.cols * factors.cols == e.input.cols;
    });
    return all ? std::optional(factors) : std::nullopt;
}

bool ConstantOutputShape(const GridExamples& examples) {
    return AllExamples(examples, [&](const StructuredPrompt::Example& e) {
        return e.output.SameShape(examples.front().output);
    });
}

}  // namespace

std::optional<GridShape> ShapeRule::Apply(GridShape input) const {
    switch (kind) {
        case Kind::SameAsInput: return input;
        case Kind::Transposed: return Transposed(input);
        case Kind::Scaled: return GridShape{input.rows * value.rows, input.cols * value.cols};
        case Kind::Divided:
            if (input.rows % value.rows != 0 || input.cols % value.cols != 0) return std::nullopt;
            return GridShape{input.rows / value.rows, input.cols / value.cols};
        case Kind::Constant: return value;
    }
    return std::nullopt;
}

std::vector<ShapeRule> FitShapeRules(const GridExamples& examples) {
    std::vector<ShapeRule> rules;
    if (examples.empty()) return rules;
    using Kind = ShapeRule::Kind;
    if (AllExamples(examples, [](const auto& e) { return e.output.SameShape(e.input); })) {
        rules.push_back({Kind::SameAsInput, {}});
    }
    if (AllExamples(examples, [](const auto& e) { return ShapeOf(e.output) == Transposed(ShapeOf(e.input)); })) {
        rules.push_back({Kind::Transposed, {}});
    }
    if (const auto factors = CommonScale(examples)) rules.push_back({Kind::Scaled, *factors});
    if (const auto factors = CommonDivisor(examples)) rules.push_back({Kind::Divided, *factors});
    if (ConstantOutputShape(examples)) rules.push_back({Kind::Constant, ShapeOf(examples.front().output)});
    return rules;
}

// ---- Colour fitting -----------------------------------------------------------------

namespace {

using ColourTable = std::array<std::int16_t, 256>;

// Checks that output cell = colour(input value at source(input, r, c)) in every
// example for one colour function; nullopt when none exists (or, without
// allow_recolour, when it is not the identity). The result is unset when the
// identity fits: the plain map needs no recolouring. Shapes are checked by the caller.
template <typename Source>
std::optional<std::optional<ColourTable>> FitColours(const GridExamples& examples, Source source,
                                                     bool allow_recolour) {
    ColourTable table;
    table.fill(-1);
    bool plain = true;
    for (const auto& example : examples) {
        const Grid& out = example.output;
        for (int r = 0; r < out.rows; ++r) {
            for (int c = 0; c < out.cols; ++c) {
                const std::uint8_t from = source(example.input, r, c);
                const std::uint8_t to = out.At(r, c);
                if (from != to) {
                    if (!allow_recolour) return std::nullopt;
                    plain = false;
                }
                auto& entry = table[from];
                if (entry < 0) {
                    entry = to;
                } else if (entry != to) {
                    return std::nullopt;
                }
            }
        }
    }
    if (plain) return std::optional<ColourTable>();
    return std::optional<ColourTable>(table);
}

// Shared by the families that map positions: fit the colours, build the rule.
template <typename Source>
std::optional<GridRule> FitPositionMap(const GridExamples& examples, GridRule rule, Source source,
                                       bool allow_recolour) {
    const auto colours = FitColours(examples, source, allow_recolour);
    if (!colours) return std::nullopt;
    rule.recolour = *colours;
    return rule;
}

}  // namespace

// ---- Families -----------------------------------------------------------------------

std::optional<GridRule> FitSymmetry(const GridExamples& examples, Symmetry symmetry, bool allow_recolour) {
    const bool shapes = AllExamples(examples, [&](const StructuredPrompt::Example& e) {
        const GridShape in = ShapeOf(e.input);
        return ShapeOf(e.output) == (SwapsAxes(symmetry) ? Transposed(in) : in);
    });
    if (!shapes) return std::nullopt;
    GridRule rule;
    rule.kind = GridRule::Kind::Symmetry;
    rule.symmetry = symmetry;
    return FitPositionMap(
        examples, rule,
        [symmetry](const Grid& in, int r, int c) {
            const auto [sr, sc] = SymmetrySource(symmetry, r, c, ShapeOf(in));
            return in.At(sr, sc);
        },
        allow_recolour);
}

std::optional<GridRule> FitUpscale(const GridExamples& examples, bool allow_recolour) {
    const auto factors = CommonScale(examples);
    if (!factors) return std::nullopt;
    GridRule rule;
    rule.kind = GridRule::Kind::Upscale;
    rule.factors = *factors;
    const GridShape f = *factors;
    return FitPositionMap(
        examples, rule, [f](const Grid& in, int r, int c) { return in.At(r / f.rows, c / f.cols); }, allow_recolour);
}

namespace {

// True if block (bi, bj) of every output is `symmetry` of its input.
bool BlockFits(const GridExamples& examples, int bi, int bj, Symmetry symmetry) {
    for (const auto& example : examples) {
        const GridShape in = ShapeOf(example.input);
        if (SwapsAxes(symmetry) && in.rows != in.cols) return false;
        for (int r = 0; r < in.rows; ++r) {
            for (int c = 0; c < in.cols; ++c) {
                const auto [sr, sc] = SymmetrySource(symmetry, r, c, in);
                if (example.output.At(bi * in.rows + r, bj * in.cols + c) != example.input.At(sr, sc)) return false;
            }
        }
    }
    return true;
}

}  // namespace

std::optional<GridRule> FitTiling(const GridExamples& examples) {
    const auto factors = CommonScale(examples);
    if (!factors) return std::nullopt;
    GridRule rule;
    rule.kind = GridRule::Kind::Tile;
    rule.factors = *factors;
    for (int bi = 0; bi < factors->rows; ++bi) {
        for (int bj = 0; bj < factors->cols; ++bj) {
            const auto it = std::find_if(kSymmetries.begin(), kSymmetries.end(),
                                         [&](Symmetry s) { return BlockFits(examples, bi, bj, s); });
            if (it == kSymmetries.end()) return std::nullopt;
            rule.blocks.push_back(*it);
        }
    }
    return rule;
}

std::optional<GridRule> FitDownsample(const GridExamples& examples, bool allow_recolour) {
    const auto factors = CommonDivisor(examples);
    if (!factors) return std::nullopt;
    const GridShape f = *factors;
    for (int dr = 0; dr < f.rows; ++dr) {
        for (int dc = 0; dc < f.cols; ++dc) {
            GridRule rule;
            rule.kind = GridRule::Kind::Downsample;
            rule.factors = f;
            rule.offset = {dr, dc};
            auto fitted = FitPositionMap(
                examples, rule,
                [f, dr, dc](const Grid& in, int r, int c) { return in.At(r * f.rows + dr, c * f.cols + dc); },
                allow_recolour);
            if (fitted) return fitted;
        }
    }
    return std::nullopt;
}

std::optional<GridRule> FitConstantOutput(const GridExamples& examples) {
    const bool constant = AllExamples(examples, [&](const StructuredPrompt::Example& e) {
        return e.output == examples.front().output;
    });
    if (!constant) return std::nullopt;
    GridRule rule;
    rule.kind = GridRule::Kind::Constant;
    rule.output = examples.front().output;
    return rule;
}

std::optional<GridRule> FitCellSources(const GridExamples& examples, const Grid* query) {
    if (!ConstantOutputShape(examples)) return std::nullopt;
    const GridShape shape = ShapeOf(examples.front().output);
    GridShape inside{query ? query->rows : 1 << 30, query ? query->cols : 1 << 30};
    for (const auto& e : examples) inside = {std::min(inside.rows, e.input.rows), std::min(inside.cols, e.input.cols)};

    // An input cell's values across the examples, as a key: the first cell in
    // row-major order with that key is the one chosen.
    const size_t k = examples.size();
    std::unordered_map<std::string, int> first_cell;
    first_cell.reserve(static_cast<size_t>(inside.rows) * static_cast<size_t>(inside.cols));
    std::string key(k, '\0');
    for (int r = 0; r < inside.rows; ++r) {
        for (int c = 0; c < inside.cols; ++c) {
            for (size_t e = 0; e < k; ++e) key[e] = static_cast<char>(examples[e].input.At(r, c));
            first_cell.try_emplace(key, r * inside.cols + c);
        }
    }

    GridRule rule;
    rule.kind = GridRule::Kind::Cells;
    rule.shape = shape;
    rule.cells.reserve(static_cast<size_t>(shape.rows) * static_cast<size_t>(shape.cols));
    for (int r = 0; r < shape.rows; ++r) {
        for (int c = 0; c < shape.cols; ++c) {
            for (size_t e = 0; e < k; ++e) key[e] = static_cast<char>(examples[e].output.At(r, c));
            // Equal in every example: a constant explains it, and any input cell that
            // happens to agree would be a guess.
            if (std::all_of(key.begin(), key.end(), [&](char v) { return v == key.front(); })) {
                rule.cells.push_back({-1, -1, static_cast<std::uint8_t>(key.front())});
                continue;
            }
            const auto it = first_cell.find(key);
            if (it == first_cell.end()) return std::nullopt;
            rule.cells.push_back({it->second / inside.cols, it->second % inside.cols, -1});
        }
    }
    return rule;
}

// ---- Applying a rule ----------------------------------------------------------------

std::optional<Grid> ApplyGridRule(const GridRule& rule, const Grid& input) {
    if (input.Empty()) return std::nullopt;
    const GridShape in = ShapeOf(input);
    std::optional<Grid> out;
    switch (rule.kind) {
        case GridRule::Kind::Symmetry:
            out = ApplySymmetry(rule.symmetry, input);
            break;
        case GridRule::Kind::Upscale: {
            const GridShape f = rule.factors;
            out.emplace(in.rows * f.rows, in.cols * f.cols);
            for (int r = 0; r < out->rows; ++r) {
                for (int c = 0; c < out->cols; ++c) out->At(r, c) = input.At(r / f.rows, c / f.cols);
            }
            break;
        }
        case GridRule::Kind::Tile: {
            const GridShape f = rule.factors;
            if (rule.blocks.size() != static_cast<size_t>(f.rows) * static_cast<size_t>(f.cols)) return std::nullopt;
            out.emplace(in.rows * f.rows, in.cols * f.cols);
            for (int bi = 0; bi < f.rows; ++bi) {
                for (int bj = 0; bj < f.cols; ++bj) {
                    const Symmetry s = rule.blocks[static_cast<size_t>(bi * f.cols + bj)];
                    if (SwapsAxes(s) && in.rows != in.cols) return std::nullopt;
                    for (int r = 0; r < in.rows; ++r) {
                        for (int c = 0; c < in.cols; ++c) {
                            const auto [sr, sc] = SymmetrySource(s, r, c, in);
                            out->At(bi * in.rows + r, bj * in.cols + c) = input.At(sr, sc);
                        }
                    }
                }
            }
            break;
        }
        case GridRule::Kind::Downsample: {
            const GridShape f = rule.factors;
            if (in.rows % f.rows != 0 || in.cols % f.cols != 0) return std::nullopt;
            out.emplace(in.rows / f.rows, in.cols / f.cols);
            for (int r = 0; r < out->rows; ++r) {
                for (int c = 0; c < out->cols; ++c) {
                    out->At(r, c) = input.At(r * f.rows + rule.offset.rows, c * f.cols + rule.offset.cols);
                }
            }
            break;
        }
        case GridRule::Kind::Constant:
            out = rule.output;
            break;
        case GridRule::Kind::Cells: {
            if (rule.cells.size() != static_cast<size_t>(rule.shape.rows) * static_cast<size_t>(rule.shape.cols)) {
                return std::nullopt;
            }
            out.emplace(rule.shape.rows, rule.shape.cols);
            for (size_t i = 0; i < rule.cells.size(); ++i) {
                const CellSource& source = rule.cells[i];
                if (source.constant >= 0) {
                    out->cells[i] = static_cast<std::uint8_t>(source.constant);
                } else if (source.row < in.rows && source.col < in.cols) {
                    out->cells[i] = input.At(source.row, source.col);
                } else {
                    return std::nullopt;
                }
            }
            break;
        }
    }
    if (out && rule.recolour) {
        for (auto& cell : out->cells) {
            const std::int16_t to = (*rule.recolour)[cell];
            if (to >= 0) cell = static_cast<std::uint8_t>(to);
        }
    }
    return out;
}

std::string GridRule::Describe() const {
    const auto by = [](GridShape s) { return std::to_string(s.rows) + "x" + std::to_string(s.cols); };
    std::string text;
    switch (kind) {
        case Kind::Symmetry: text = SymmetryName(symmetry); break;
        case Kind::Upscale: text = "upscale " + by(factors); break;
        case Kind::Tile: {
            text = "tile " + by(factors);
            const bool plain = std::all_of(blocks.begin(), blocks.end(), [](Symmetry s) { return s == Symmetry::Identity; });
            if (!plain) {
                text += " (";
                for (size_t i = 0; i < blocks.size(); ++i) text += (i ? ", " : "") + std::string(SymmetryName(blocks[i]));
                text += ")";
            }
            break;
        }
        case Kind::Downsample: text = "downsample " + by(factors) + " at " + by(offset); break;
        case Kind::Constant: text = "constant output " + by({output.rows, output.cols}); break;
        case Kind::Cells: {
            const auto from_input = std::count_if(cells.begin(), cells.end(), [](const CellSource& s) { return s.constant < 0; });
            text = "cells " + by(shape) + " (" + std::to_string(from_input) + " from input)";
            break;
        }
    }
    if (recolour) {
        text += ", recolour";
        for (int s = 0; s < 256; ++s) {
            const int to = (*recolour)[static_cast<size_t>(s)];
            if (to >= 0 && to != s) text += " " + std::to_string(s) + "->" + std::to_string(to);
        }
    }
    return text;
}

// ---- InduceGridRule -----------------------------------------------------------------

std::optional<GridRule> InduceGridRule(const GridExamples& examples, const Grid& query) {
    if (examples.empty() || query.Empty()) return std::nullopt;
    const auto applies = [&](const std::optional<GridRule>& rule) {
        return rule && ApplyGridRule(*rule, query).has_value();
    };
    // Plain maps, then with a recolouring: the same families, a weaker claim.
    const auto maps = [&](bool recolour) -> std::optional<GridRule> {
        for (const Symmetry s : kSymmetries) {
            if (auto rule = FitSymmetry(examples, s, recolour); applies(rule)) return rule;
        }
        if (auto rule = FitUpscale(examples, recolour); applies(rule)) return rule;
        if (!recolour) {
            if (auto rule = FitTiling(examples); applies(rule)) return rule;
        }
        if (auto rule = FitDownsample(examples, recolour); applies(rule)) return rule;
        return std::nullopt;
    };
    if (auto rule = maps(false)) return rule;
    if (examples.size() >= 2) {
        if (auto rule = FitConstantOutput(examples); applies(rule)) return rule;
    }
    if (auto rule = maps(true)) return rule;
    if (auto rule = FitCellSources(examples, &query); applies(rule)) return rule;
    return std::nullopt;
}

// ---- InductionModel -----------------------------------------------------------------

namespace {

// The answer when no rule fits a grid prompt: the text model's, when it reads as one
// grid of a size a shape rule predicts (cut to that grid); else a grid of that size
// (the query itself when the size is the query's, else filled with the examples'
// commonest output symbol); else nothing. Never the text model's runaway listing.
Completion NoRuleAnswer(const CompletionRequest& request, Completion fallback) {
    const StructuredPrompt& s = *request.structured;
    std::optional<GridShape> size;
    for (const ShapeRule& rule : FitShapeRules(s.examples))
        if ((size = rule.Apply(ShapeOf(s.query)))) break;
    Completion out = fallback;
    if (fallback.error.empty()) {
        if (const auto grid = s.decode_answer(fallback.text); grid && size && ShapeOf(*grid) == *size) {
            out.text = s.encode_answer(*grid);
            out.finish_reason = kFinishFallback;
            return out;
        }
    }
    out.error.clear();
    out.error_kind = ErrorKind::None;
    out.tokens.clear();
    if (!size || size->rows < 1 || size->cols < 1) {
        out.text.clear();
        out.finish_reason = kFinishAbstain;
        return out;
    }
    Grid guess(size->rows, size->cols);
    if (*size == ShapeOf(s.query)) {
        guess = s.query;
    } else {
        std::array<int, 256> counts{};
        for (const auto& e : s.examples)
            for (const std::uint8_t cell : e.output.cells) ++counts[cell];
        const auto commonest = std::max_element(counts.begin(), counts.end()) - counts.begin();
        std::fill(guess.cells.begin(), guess.cells.end(), static_cast<std::uint8_t>(commonest));
    }
    out.text = s.encode_answer(guess);
    out.finish_reason = kFinishGuess;
    return out;
}

}  // namespace

std::vector<Completion> InductionModel::Complete(const CompletionRequest& request) {
    const auto start = std::chrono::steady_clock::now();
    std::optional<Grid> answer;
    const bool grid_prompt = request.structured && request.structured->encode_answer;
    if (grid_prompt) {
        if (const auto rule = InduceGridRule(request.structured->examples, request.structured->query)) {
            answer = ApplyGridRule(*rule, request.structured->query);
        }
    }
    const double induce_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!answer) {
        // No rule explains the examples (or there are none to read): the text model's
        // answer, marked so that nobody takes it for an induced one.
        auto completions = NgramModel().Complete(request);
        for (auto& completion : completions) {
            if (grid_prompt && request.structured->decode_answer && !request.structured->examples.empty())
                completion = NoRuleAnswer(request, std::move(completion));
            else if (completion.error.empty())
                completion.finish_reason = kFinishFallback;
            completion.latency_ms += induce_ms;
        }
        return completions;
    }
    auto completions = CompleteEachSample(request, [&](int, Completion& completion) {
        completion.text = request.structured->encode_answer(*answer);
        FinishBuiltinAnswer(completion, request);
    });
    for (auto& completion : completions) completion.latency_ms += induce_ms;
    return completions;
}

}  // namespace gpm
