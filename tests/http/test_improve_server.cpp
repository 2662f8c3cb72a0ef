// A CartPole run against a loopback server shaped like vLLM and like llama.cpp:
// each model step sends the paper's listing (past trajectories "NN: a b, 1, ...",
// then the target return and the partial trajectory ending in ", "), asks for the
// action with the constraint the server understands (vLLM's structured choice,
// llama.cpp's GBNF grammar), and decodes one action per step from the answer.
#include <doctest/doctest.h>

#include <regex>

#include "app/models/llm/openai_model.h"
#include "tasks/improve/online_loop.h"
#include "tests/http/fake_server.h"
#include "tests/http/test_support.h"

using namespace gpm;
using namespace gpm::testing;

namespace {

// Answers "2" when the last observed angle (the first number of the last state) is
// above 50, else "1": a server that balances the pole.
void Balance(FakeOpenAiServer& server) {
    server.SetBehaviour([](int, const httplib::Request& request, httplib::Response& response) {
        const std::string prompt = nlohmann::json::parse(request.body).at("prompt").get<std::string>();
        const std::string last_line = prompt.substr(prompt.rfind('\n') + 1);
        std::smatch m;
        const std::string tail = last_line.substr(0, last_line.size() - 2);  // without the ", " that asks
        const std::regex last_state(R"((\d+) (\d+)$)");
        std::string action = "1";
        if (std::regex_search(tail, m, last_state) && std::stoi(m[1]) > 50) action = "2";
        const nlohmann::json body = {{"id", "cmpl-cp"},
                                     {"object", "text_completion"},
                                     {"choices", {{{"index", 0}, {"text", action}, {"finish_reason", "stop"}}}}};
        response.status = 200;
        response.set_content(body.dump(), "application/json");
    });
}

OnlineSettings SmallRun() {
    OnlineSettings settings;
    settings.task = ImproveTask::CartPole;
    settings.seed = 5;
    settings.random_episodes = 3;
    settings.model_episodes = 1;
    return settings;
}

}  // namespace

TEST_CASE("improve with a server: CartPole prompts as the paper lists them, the action constraint, an action per step") {
    for (const ServerKind kind : {ServerKind::Vllm, ServerKind::LlamaCpp}) {
        CAPTURE(static_cast<int>(kind));
        FakeOpenAiServer server;
        Balance(server);
        OpenAiModel model(FastConfig(server.BaseUrl(), kind));
        OnlineLoop loop(SmallRun(), &model);
        loop.Run();
        REQUIRE(loop.Finished().size() == 4);
        const EpisodeRecord& asked = loop.Finished().back();
        CHECK_FALSE(asked.random);
        // One request per model step, every answer used as it was.
        CHECK(server.CompletionCalls() == static_cast<int>(asked.steps.size()));
        CHECK(asked.invalid_answers == 0);
        for (const StepRecord& step : asked.steps) {
            CHECK((step.answer == "1" || step.answer == "2"));
            CHECK(std::to_string(step.action) == step.answer);
        }

        const nlohmann::json body = server.LastCompletion().body;
        const std::string prompt = body.at("prompt");
        // The three random episodes as "RETURN: a b, ACTION, a b, ..." lines, then the
        // target and the partial trajectory that asks for the next action.
        CHECK(std::regex_search(prompt, std::regex(R"(^\d+: \d+ \d+, [12], \d+ \d+, [12], )")));
        CHECK(std::count(prompt.begin(), prompt.end(), '\n') == 3);
        CHECK(prompt.substr(prompt.size() - 2) == ", ");
        CHECK(std::regex_search(prompt.substr(prompt.rfind('\n') + 1), std::regex(R"(^\d+: \d+ \d+, )")));
        if (kind == ServerKind::Vllm) {
            const nlohmann::json choices = body.contains("structured_outputs") ? body["structured_outputs"]["choice"]
                                                                              : body["guided_choice"];
            CHECK(choices == nlohmann::json::array({"1", "2"}));
        } else {
            CHECK(body.at("grammar") == R"(root ::= "1" | "2")");
        }
    }
}
