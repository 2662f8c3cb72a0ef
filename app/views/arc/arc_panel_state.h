#pragma once
// What the ARC view's panels keep between frames, owned by the view (never in
// function statics: they would outlive a window and leak from one UI test into the
// next).
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/models/llm/openai_model.h"
#include "app/store/experiment_store.h"
#include "app/views/arc/human_answer.h"
#include "app/views/arc/task_editor.h"
#include "tasks/prompt/merge_check.h"
#include "tasks/prompt/tokenizer.h"
#include "widgets/context_list.h"
#include "widgets/token_strip.h"

namespace gpm {

// Cells whose token joins them with other cells or splits them, per grid of the
// prompt (2k, 2k+1: the k-th example's input and output in prompt order; 2n: the
// test input), as TokenCellFlags. The prompt pane sets them when it tokenises.
struct ArcMergeMarks {
    std::string prompt;  // the prompt they were computed for
    std::string encoding;
    std::vector<std::vector<std::uint8_t>> grids;
    std::string explanation;  // one line, "" when every cell is one token
    // Per symbol, over its cells in this prompt: how many there are, how many are
    // joined with others or split, and the most tokens one of them takes.
    struct SymbolCost {
        int cells = 0;
        int flagged = 0;
        int max_tokens = 0;
    };
    std::vector<SymbolCost> symbols;
};

// The token view's results, computed once per (prompt, encoding) and kept between
// frames: a frame only draws.
struct TokenView {
    std::string prompt, encoding;  // what the results are for
    bool valid = false;
    std::shared_ptr<const Tokenizer> tokenizer;
    std::string loaded_from;  // the setting it was loaded for (a name or a file)
    std::string error;
    TokenizedText tokens;
    MergeCheck check;
    std::string explanation, suggestion;
    std::uint64_t generation = 0;
    widgets::TokenStripState strip;
    // The server's own tokenisation of the same prompt (llama.cpp, vLLM /tokenize).
    std::future<TokenizeResult> server_pending;
    std::string server_prompt;  // what was sent
    std::string server_answer;
    bool server_agrees = false;
};

// "Answer yourself": the grids a person paints for the selected task, one per test
// input, and the tools chosen.
struct HumanAnswerState {
    bool on = false;
    std::string task;                 // the task the editors are for
    std::map<int, GridEditor> grids;  // by test index
    PaintTool tool;
};

// Edit > Edit task as a new task: the dialog's editor, tools, path and last error.
struct TaskEditorState {
    bool open = false;  // open the dialog on the next frame
    std::optional<TaskEditor> editor;
    PaintTool tool;
    std::string path;
    std::string error;
};

struct ArcPanelState {
    TokenView tokens;                    // the prompt pane's token view
    std::vector<std::string> encodings;  // installed encodings, looked up when the menu opens
    bool encodings_looked = false;
    std::string tokenizer_file;          // typed into the encoding menu
    int random_alphabet_seed = 0;        // the alphabet editor's Random
    std::string alphabet_file;           // the alphabet editor's Load / Save
    // Edit buffers of the alphabet editor: what the user typed, which may not be
    // valid yet (then alphabet_error says why and the alphabet keeps its tokens).
    std::vector<std::string> alphabet_edit;
    std::string alphabet_error;
    // Set when the selection changed by other means than a click in the list (keys,
    // scenes): the navigator scrolls the selected task into view once.
    bool scroll_to_selected = true;
    widgets::ContextListState examples;  // the train-pair list's selected row
    int shuffles = 0;                    // seeds the list's Shuffle: 1, 2, ...
    std::string example_tokens_key;      // task, format and alphabet of example_tokens
    std::vector<int> example_tokens;     // per train pair: its estimated tokens
    std::vector<RunListing> runs;        // the navigator's run menu, listed when it opens
    HumanAnswerState human;
    TaskEditorState task_editor;
};

}  // namespace gpm
