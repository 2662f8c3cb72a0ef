#include "tasks/improve/improve_format.h"

#include <charconv>

#include "tasks/improve/marker_in_cup.h"

namespace gpm {

namespace {

void AppendInt(std::string& out, int value) {
    char buffer[16];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, result.ptr);
}

void AppendState(std::string& out, const Trajectory& t, int i) {
    const auto state = t.State(i);
    for (size_t d = 0; d < state.size(); ++d) {
        if (d > 0) out += ' ';
        AppendInt(out, state[d]);
    }
}

void AppendLabel(std::string& out, const int* label) {
    if (!label) return;
    AppendInt(out, *label);
    out += ": ";
}

// The body of a line: states (and actions) joined by ", ".
void AppendBody(std::string& out, const Trajectory& t) {
    const int states = t.StateCount();
    const int actions = static_cast<int>(t.actions.size());
    for (int i = 0; i < states; ++i) {
        if (i > 0) out += ", ";
        AppendState(out, t, i);
        if (i < actions) {
            out += ", ";
            AppendInt(out, t.actions[static_cast<size_t>(i)]);
        }
    }
}

bool IsSpaceOrTab(char c) { return c == ' ' || c == '\t'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

std::string Quoted(std::string_view text) {
    constexpr size_t kShown = 24;
    std::string q = "\"";
    q += text.substr(0, kShown);
    if (text.size() > kShown) q += "...";
    q += '"';
    return q;
}

}  // namespace

const char* ImproveTaskName(ImproveTask task) {
    switch (task) {
        case ImproveTask::CartPole: return "cartpole";
        case ImproveTask::Grid: return "grid";
        case ImproveTask::MarkerInCup: return "marker";
    }
    return "?";
}

std::optional<ImproveTask> ParseImproveTask(std::string_view name) {
    for (const auto task : {ImproveTask::CartPole, ImproveTask::Grid, ImproveTask::MarkerInCup}) {
        if (name == ImproveTaskName(task)) return task;
    }
    return std::nullopt;
}

int StateDims(ImproveTask task) { return task == ImproveTask::MarkerInCup ? 3 : 2; }

int ActionCount(ImproveTask task) {
    switch (task) {
        case ImproveTask::CartPole: return 2;
        case ImproveTask::Grid: return 5;
        case ImproveTask::MarkerInCup: return 0;
    }
    return 0;
}

void AppendTrajectoryLine(std::string& out, const Trajectory& trajectory, const int* label) {
    AppendLabel(out, label);
    AppendBody(out, trajectory);
}

std::string TrajectoryLine(const Trajectory& trajectory, std::optional<int> label) {
    std::string out;
    AppendTrajectoryLine(out, trajectory, label ? &*label : nullptr);
    return out;
}

void AppendQueryLine(std::string& out, const Trajectory& partial, const int* target, bool asks_action) {
    AppendLabel(out, target);
    AppendBody(out, partial);
    if (asks_action) out += ", ";
}

std::string QueryLine(const Trajectory& partial, std::optional<int> target, bool asks_action) {
    std::string out;
    AppendQueryLine(out, partial, target ? &*target : nullptr, asks_action);
    return out;
}

ActionAnswer DecodeAction(std::string_view completion, int action_count) {
    ActionAnswer answer;
    size_t i = 0;
    while (i < completion.size() && IsSpaceOrTab(completion[i])) ++i;
    if (i == completion.size()) {
        answer.reason = completion.empty() ? "empty answer" : "blank answer";
        return answer;
    }
    const size_t begin = i;
    while (i < completion.size() && IsDigit(completion[i])) ++i;
    const std::string_view number = completion.substr(begin, i - begin);
    const std::string expected = "expected an action 1.." + std::to_string(action_count);
    if (number.empty()) {
        answer.reason = Quoted(completion.substr(begin)) + " is not an action number (" + expected + ")";
        return answer;
    }
    if (i < completion.size()) {
        const char next = completion[i];
        if (next != ',' && next != ' ' && next != '\t' && next != '\n' && next != '\r') {
            answer.reason = Quoted(completion.substr(begin)) + ": the number is followed by '" +
                            std::string(1, next) + "' (" + expected + ")";
            return answer;
        }
    }
    const bool canonical = number.size() <= 2 && number[0] != '0';
    const int value = canonical ? std::stoi(std::string(number)) : -1;
    if (value < 1 || value > action_count) {
        answer.reason = Quoted(number) + " is not an action (" + expected + ")";
        return answer;
    }
    answer.action = value;
    return answer;
}

MarkerAnswer DecodeMarkerContinuation(std::string_view completion, int max_states) {
    MarkerAnswer answer;
    const size_t newline = completion.find('\n');
    std::string_view text = completion.substr(0, newline);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    size_t i = 0;
    while (i < text.size() && IsSpaceOrTab(text[i])) ++i;
    if (i < text.size() && text[i] == ',') ++i;
    int index = 0;
    while (i < text.size()) {
        const size_t comma = text.find(',', i);
        const size_t end = comma == std::string_view::npos ? text.size() : comma;
        const std::string_view item = text.substr(i, end - i);
        i = comma == std::string_view::npos ? text.size() : comma + 1;
        // A trailing "," leaves an empty last item: the model stopped mid-listing.
        if (item.find_first_not_of(" \t") == std::string_view::npos && i >= text.size()) break;
        int values[3];
        int count = 0;
        size_t k = 0;
        std::string problem;
        while (problem.empty()) {
            while (k < item.size() && IsSpaceOrTab(item[k])) ++k;
            if (k == item.size()) break;
            const size_t start = k;
            while (k < item.size() && IsDigit(item[k])) ++k;
            if (k == start || (k < item.size() && !IsSpaceOrTab(item[k]))) {
                problem = "is not three numbers";
            } else if (count == 3) {
                problem = "has more than three numbers";
            } else if (k - start > 3 || std::stoi(std::string(item.substr(start, k - start))) > kMarkerMax) {
                problem = "has a number outside 0..200";
            } else {
                values[count++] = std::stoi(std::string(item.substr(start, k - start)));
            }
        }
        if (problem.empty() && count != 3) problem = "is not three numbers";
        if (!problem.empty()) {
            answer.reason = "state " + std::to_string(index + 1) + " " + Quoted(item) + " " + problem;
            break;
        }
        if (answer.StateCount() < max_states) {
            answer.states.insert(answer.states.end(), values, values + 3);
        } else {
            ++answer.extra_states;
        }
        ++index;
    }
    return answer;
}

}  // namespace gpm
