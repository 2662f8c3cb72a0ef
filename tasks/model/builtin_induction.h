#pragma once
// builtin:induction learns a grid transformation from the prompt's example pairs by
// alignment: it looks for one rule that maps every example input onto its output
// exactly, and answers the query with it. A rule is
//   (a) an output size rule (same as input, transposed, input scaled or divided by
//       integer factors, or a constant shape), and
//   (b) for every output cell a source that holds in ALL examples: the input cell
//       given by one map of a small family (the eight symmetries, upscaling, tiling,
//       sampling one cell per block), a fixed input cell or a constant symbol when
//       the output shape is constant, then optionally a recolouring learnt from the
//       examples.
// Simpler hypotheses are tried first (InduceGridRule lists the order). When no rule
// fits a grid prompt it never answers a runaway listing: builtin:ngram's text when
// that reads as one grid of a size a shape rule predicts (finish_reason "fallback"),
// else a grid of that size, the query itself or the commonest output symbol
// ("guess"), else nothing ("abstain"). A prompt without structure gets ngram's
// answer on the text ("fallback"). The UI says which, so that nobody takes such an
// answer for an induced one.
//
// Each family is one Fit* function, testable on its own: it returns the rule when
// the rule explains every example, nullopt otherwise.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tasks/core/grid.h"
#include "tasks/model/builtin_common.h"
#include "tasks/model/model.h"

namespace gpm {

using GridExamples = std::vector<StructuredPrompt::Example>;

// The eight symmetries of the square, applied to rectangles where they fit. The
// ones that swap the axes turn an r x c input into a c x r output. Horizontal flips
// mirror left-right, vertical flips upside-down; rotations are clockwise.
enum class Symmetry : std::uint8_t {
    Identity,
    FlipHorizontal,
    FlipVertical,
    Rotate180,
    Transpose,
    Rotate90,
    Rotate270,
    AntiTranspose,
};
inline constexpr std::array<Symmetry, 8> kSymmetries = {
    Symmetry::Identity,  Symmetry::FlipHorizontal, Symmetry::FlipVertical, Symmetry::Rotate180,
    Symmetry::Transpose, Symmetry::Rotate90,       Symmetry::Rotate270,    Symmetry::AntiTranspose,
};
const char* SymmetryName(Symmetry symmetry);
bool SwapsAxes(Symmetry symmetry);
// The input cell that output cell (row, col) copies, for an input of `input` shape.
std::pair<int, int> SymmetrySource(Symmetry symmetry, int row, int col, GridShape input);
Grid ApplySymmetry(Symmetry symmetry, const Grid& grid);

// ---- (a) output size ----------------------------------------------------------------

struct ShapeRule {
    enum class Kind { SameAsInput, Transposed, Scaled, Divided, Constant };
    Kind kind = Kind::SameAsInput;
    GridShape value;  // the factors (Scaled, Divided) or the shape (Constant)

    // nullopt when the rule does not apply (an input not divisible by the factors).
    std::optional<GridShape> Apply(GridShape input) const;
    bool operator==(const ShapeRule&) const = default;
};
// Every size rule that holds for all examples, simplest first: same as input,
// transposed, scaled, divided (factors never both 1), constant. Empty for no examples.
std::vector<ShapeRule> FitShapeRules(const GridExamples& examples);

// ---- (b) rules ----------------------------------------------------------------------

// Where a Cells rule takes an output cell from: the symbol `constant` when it is
// >= 0, else input cell (row, col).
struct CellSource {
    int row = -1;
    int col = -1;
    int constant = -1;
    bool operator==(const CellSource&) const = default;
};

struct GridRule {
    enum class Kind {
        Symmetry,    // output = symmetry(input)
        Upscale,     // cell (r, c) <- input (r / fr, c / fc)
        Tile,        // the output is fr x fc blocks, each a symmetry of the input
        Downsample,  // cell (r, c) <- input (r * fr + dr, c * fc + dc)
        Constant,    // the same output grid whatever the input
        Cells,       // a constant shape, each cell from its own CellSource
    };
    Kind kind = Kind::Symmetry;
    Symmetry symmetry = Symmetry::Identity;
    GridShape factors{1, 1};       // Upscale, Tile, Downsample
    GridShape offset{0, 0};        // Downsample: the cell taken within each block
    std::vector<Symmetry> blocks;  // Tile: one per block, row-major
    Grid output;                   // Constant
    GridShape shape;               // Cells
    std::vector<CellSource> cells;  // Cells, row-major
    // Applied after the position map: recolour[s] >= 0 replaces symbol s; symbols the
    // examples never showed (-1) keep their colour. Unset = no recolouring.
    std::optional<std::array<std::int16_t, 256>> recolour;

    // "flip horizontal", "upscale 2x2, recolour 1->2", "cells 3x3 (4 from input)".
    std::string Describe() const;
};

// nullopt when the rule cannot answer this input (a shape it does not fit).
std::optional<Grid> ApplyGridRule(const GridRule& rule, const Grid& input);

// With allow_recolour a consistent recolouring is learnt when the plain map does not
// fit; without, the map must copy symbols unchanged.
std::optional<GridRule> FitSymmetry(const GridExamples& examples, Symmetry symmetry, bool allow_recolour);
std::optional<GridRule> FitUpscale(const GridExamples& examples, bool allow_recolour);
// Plain tiling is the all-identity case; mirrored tilings choose per block the first
// symmetry (in kSymmetries order) that fits every example.
std::optional<GridRule> FitTiling(const GridExamples& examples);
// Offsets tried in row-major order within the block.
std::optional<GridRule> FitDownsample(const GridExamples& examples, bool allow_recolour);
std::optional<GridRule> FitConstantOutput(const GridExamples& examples);
// For a constant output shape: a cell whose value is the same in every example is
// that constant; otherwise the first input cell (row-major) holding the output's
// value in every example. Input cells are those inside every example input and, when
// given, the query. nullopt when some output cell has no source.
std::optional<GridRule> FitCellSources(const GridExamples& examples, const Grid* query = nullptr);

// The first rule, in this order, that fits every example and applies to the query:
//   1. plain maps: the symmetries (kSymmetries order), upscale, tiling, downsample
//   2. constant output (with at least two examples: one example proves nothing)
//   3. the maps of 1 with a recolouring (tiling excepted)
//   4. per-cell sources
// nullopt for no examples or no fitting rule.
std::optional<GridRule> InduceGridRule(const GridExamples& examples, const Grid& query);

class InductionModel : public Model {
public:
    static constexpr const char* kName = "builtin:induction";

    std::string Name() const override { return kName; }
    bool IsBaseline() const override { return true; }
    std::vector<Completion> Complete(const CompletionRequest& request) override;
};

}  // namespace gpm
