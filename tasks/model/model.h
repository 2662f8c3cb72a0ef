#pragma once
// The Model interface every answerer implements: the built-in baselines in
// tasks/model/ and the HTTP client in app/llm/. A request carries the prompt text
// and, for the built-ins, the structured prompt it was made from.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tasks/core/grid.h"

namespace gpm {

// What the prompt was made from, for models that read structure instead of text.
// Sequences are one-row grids.
struct StructuredPrompt {
    struct Example {
        Grid input;
        Grid output;
    };
    std::vector<Example> examples;
    Grid query;
    int alphabet_size = 10;
    // Writes a predicted answer exactly as the prompt's format would, so a built-in
    // answer goes through the same decoder as a server's text.
    std::function<std::string(const Grid&)> encode_answer;
    // Reads an answer text back as the prompt's format does (nullopt when it is not
    // one grid); set where a model may check a text answer's shape (ARC).
    std::function<std::optional<Grid>(const std::string&)> decode_answer;
};

// Restricts what the model may answer; mapped to whatever a server supports.
struct OutputConstraint {
    std::vector<std::string> choices;  // answer must be one of these
    std::string regex;                 // or match this (ECMAScript syntax)
    std::string grammar;               // the same as `regex`, as a GBNF grammar (llama.cpp), where known
};

struct CompletionRequest {
    std::string prompt;
    std::optional<StructuredPrompt> structured;
    int max_tokens = 1024;
    double temperature = 0.0;
    double top_p = 1.0;
    std::vector<std::string> stop;
    std::uint64_t seed = 0;
    int samples = 1;
    int logprobs = 0;  // top-k logprobs per token, 0 = none
    std::optional<OutputConstraint> constraint;
};

struct TokenLogprob {
    std::string token;
    double logprob = 0.0;
    // The server's most likely tokens at this position, best first, where asked for.
    std::vector<std::pair<std::string, double>> top;
};

// What kind of failure a Completion's error is: what a sweep does next depends on it
// (a server that cannot be reached stops the sweep; a refused request is the user's
// to fix) and the CLI prints the first error of each kind.
enum class ErrorKind {
    None,
    Connection,  // the server could not be reached, or the connection broke
    Timeout,     // no answer in time
    RateLimited, // HTTP 429 to the end
    Server,      // the server failed (HTTP 5xx that is not a request error)
    Request,     // the server refused the request for what it asked: retrying cannot help
    Answer,      // the answer arrived but cannot be read
    Cancelled,
    Other,       // a model that threw, or an item that could not be asked
};
const char* ErrorKindName(ErrorKind kind);  // "connection", "timeout", ...; "" for None
ErrorKind ParseErrorKind(const std::string& name);  // Other for an unknown name, None for ""

struct Completion {
    std::string text;
    std::vector<TokenLogprob> tokens;  // where the model reports them
    std::string finish_reason;         // "stop", "length", "error"; baselines also kFinish*
    double latency_ms = 0.0;
    int prompt_tokens = -1;            // -1 when unknown
    int completion_tokens = -1;
    std::string error;                 // non-empty when the request failed
    ErrorKind error_kind = ErrorKind::None;  // set with error (Other when the model did not say)
    // The server said it cut the prompt to fit its context (llama.cpp's "truncated").
    bool server_truncated = false;
    bool cached = false;               // answered from the experiment store, not the model
};

// Finish reasons of the built-in baselines that say how they answered: another
// model's answer, a guess, or none at all (the text is empty).
inline constexpr const char* kFinishFallback = "fallback";
inline constexpr const char* kFinishGuess = "guess";
inline constexpr const char* kFinishAbstain = "abstain";

class Model {
public:
    virtual ~Model() = default;
    virtual std::string Name() const = 0;
    // True for in-process baselines: the UI labels them as baselines, never as LLMs.
    virtual bool IsBaseline() const = 0;
    // One Completion per requested sample, in order. Thread-safe for models that
    // serve several requests at once (the HTTP client).
    virtual std::vector<Completion> Complete(const CompletionRequest& request) = 0;
    // Stops requests in flight and makes new ones fail fast with "cancelled";
    // baselines answer quickly anyway and ignore it.
    virtual void Cancel() {}
};

// Cuts text at the earliest occurrence of any stop string (the stop string itself is
// dropped; empty stop strings are ignored); returns true if one was found, so the
// caller can set finish_reason "stop".
bool ApplyStopStrings(std::string& text, const std::vector<std::string>& stop);

// Copies the caller's sampling parameters onto a request a task built: temperature,
// top_p, seed, samples, logprobs, constraint, and max_tokens when it is > 0 (else the
// task's own answer budget stays).
void ApplySamplingParams(CompletionRequest& request, const CompletionRequest& params);

// The model's first completion. An exception or an empty answer becomes a Completion
// carrying the error with finish_reason "error": one failing request must not end a
// sweep of many tasks.
Completion FirstCompletion(Model& model, const CompletionRequest& request);

}  // namespace gpm
