// builtin:sinefit and the sinusoid fit behind it; the completion run end to end.
#include <doctest/doctest.h>

#include <cmath>

#include "tasks/complete/series_tasks.h"
#include "tasks/complete/sine_fit.h"
#include "tasks/model/builtin_models.h"
#include "tasks/model/builtin_sinefit.h"

using namespace gpm;

namespace {

void Samples(SinusoidFamily family, double a, double b, double step, int n, std::vector<double>& x,
             std::vector<double>& y) {
    x.clear();
    y.clear();
    for (int i = 0; i < n; ++i) {
        x.push_back(step * i);
        y.push_back(SinusoidValue(family, a, b, step * i));
    }
}

}  // namespace

TEST_CASE("the fit recovers a and b of clean sinusoids within 1%") {
    struct Case {
        SinusoidFamily family;
        double a, b, step;
    };
    for (const Case& c : {Case{SinusoidFamily::Sin, 1.0, 6.283185307179586, 0.05},
                          Case{SinusoidFamily::Sin, 1.7, 2.3, 0.1}, Case{SinusoidFamily::Sin, -0.6, 0.9, 0.25},
                          Case{SinusoidFamily::XSin, 0.8, 3.1, 0.05}, Case{SinusoidFamily::Decay, 2.0, 6.2832, 0.05}}) {
        CAPTURE(SinusoidFamilyName(c.family));
        CAPTURE(c.a);
        CAPTURE(c.b);
        std::vector<double> x, y;
        Samples(c.family, c.a, c.b, c.step, 60, x, y);
        const SineFit fit = FitSinusoid(x, y, c.family);
        REQUIRE(fit.ok);
        CHECK(std::abs(fit.a - c.a) <= 0.01 * std::abs(c.a));
        CHECK(std::abs(fit.b - c.b) <= 0.01 * c.b);
        CHECK(std::abs(fit.phase) < 1e-3);
        CHECK(fit.rss < 1e-6);
    }
}

TEST_CASE("the fit finds the decay rate, an offset and a trend when asked") {
    std::vector<double> x, y;
    for (int i = 0; i < 80; ++i) {
        x.push_back(i);
        y.push_back(40.0 + 0.3 * i + 25.0 * std::exp2(-0.03 * i) * std::sin(0.5 * i + 0.4));
    }
    SineFitOptions o;
    o.offset = o.trend = o.fit_decay = true;
    const SineFit fit = FitSinusoid(x, y, SinusoidFamily::Decay, o);
    REQUIRE(fit.ok);
    CHECK(fit.b == doctest::Approx(0.5).epsilon(1e-3));
    CHECK(fit.decay == doctest::Approx(0.03).epsilon(1e-2));
    CHECK(fit.a == doctest::Approx(25.0).epsilon(1e-2));
    CHECK(fit.offset == doctest::Approx(40.0).epsilon(1e-2));
    CHECK(fit.trend == doctest::Approx(0.3).epsilon(1e-2));
    CHECK(fit.phase == doctest::Approx(0.4).epsilon(1e-2));
}

TEST_CASE("builtin:sinefit continues a discretised sine in the prompt's own encoding") {
    auto model = CreateBuiltinModel("builtin:sinefit");
    REQUIRE(model);
    CHECK(model->IsBaseline());
    for (SinusoidFamily family : kSinusoidFamilies) {
        CAPTURE(SinusoidFamilyName(family));
        SinusoidParams p;
        p.family = family;
        const SeriesTask task = MakeSinusoidTask(p);
        CompletionSettings s;
        s.trials = 2;
        const auto trials = RunTrials(task, *model, s);
        REQUIRE(trials.size() == 2);
        CHECK(trials[0].completion.error.empty());
        CHECK(trials[0].decoded.InvalidFraction() == 0.0);
        CHECK(trials[0].completion.text.rfind(" ", 0) == 0);
        // Off by at most rounding at a few steps.
        CHECK(trials[0].mae < 1.0);
        CHECK(trials[0].completion.text == trials[1].completion.text);  // deterministic
    }
    // Spaced digits and another separator: the same values come back.
    SinusoidParams p;
    const SeriesTask task = MakeSinusoidTask(p);
    CompletionSettings spaced;
    spaced.trials = 1;
    spaced.format.spaced_digits = true;
    spaced.format.step_separator = ";";
    const TrialResult t = RunTrial(task, *model, spaced, 0);
    CHECK(t.completion.text.find("1 0 0;") != std::string::npos);
    CHECK(t.decoded.InvalidFraction() == 0.0);
    CHECK(t.mae < 1.0);
}

TEST_CASE("builtin:sinefit draws the third loop from two") {
    auto model = CreateBuiltinModel("builtin:sinefit");
    for (LoopStyle style : kLoopStyles) {
        CAPTURE(LoopStyleName(style));
        const SeriesTask task = MakeLoopTask(LoopStyleParams(style), LoopStyleName(style));
        CompletionSettings s;
        s.trials = 1;
        const TrialResult t = RunTrial(task, *model, s, 0);
        CHECK(t.decoded.InvalidFraction() == 0.0);
        CHECK(t.mae < 1.0);
    }
}

TEST_CASE("builtin:sinefit says what it lacks instead of guessing") {
    SineFitModel model;
    CompletionRequest r;
    r.prompt = "50, 65, 79,";
    CHECK(model.Complete(r).front().error.find("needs the shape of the answer") != std::string::npos);
    r.structured = StructuredPrompt{};
    r.structured->query = Grid(1, 3);
    r.prompt = "no numbers here";
    const Completion c = model.Complete(r).front();
    CHECK(c.finish_reason == "error");
    CHECK(c.error.find("not a series") != std::string::npos);
    r.samples = 3;
    r.prompt = "50, 65, 79, 90, 97, 100, 97, 90, 79, 65, 50, 35, 21, 10, 3, 0, 3, 10, 21, 35,";
    CHECK(model.Complete(r).size() == 3);
}

TEST_CASE("builtin:sinefit beats builtin:ngram extrapolating a·x·sin(bx)") {
    auto ngram = CreateBuiltinModel("builtin:ngram");
    REQUIRE(ngram);
    auto sinefit = CreateBuiltinModel("builtin:sinefit");
    SinusoidParams p;
    p.family = SinusoidFamily::XSin;
    for (double periods : {3.0, 5.0}) {
        p.context_periods = periods;
        const SeriesTask task = MakeSinusoidTask(p);
        CompletionSettings s;
        s.trials = 3;
        s.temperature = 0.7;
        const TrialSummary fit = Summarise(RunTrials(task, *sinefit, s));
        const TrialSummary ng = Summarise(RunTrials(task, *ngram, s));
        CAPTURE(periods);
        CAPTURE(fit.dtw.median);
        CAPTURE(ng.dtw.median);
        CHECK(fit.dtw.count == 3);
        CHECK(fit.dtw.median < ng.dtw.median);
    }
}

TEST_CASE("trials: a request per trial with its own seed, median prediction and summary") {
    SinusoidParams p;
    const SeriesTask task = MakeSinusoidTask(p);
    CompletionSettings s;
    s.seed = 100;
    const CompletionRequest r0 = BuildSeriesRequest(task, s, 0);
    const CompletionRequest r4 = BuildSeriesRequest(task, s, 4);
    CHECK(r0.seed == 100);
    CHECK(r4.seed == 104);
    CHECK(r0.prompt == r4.prompt);
    CHECK(r0.prompt.rfind("50, 65, ", 0) == 0);
    CHECK(r0.stop == std::vector<std::string>{"\n"});
    REQUIRE(r0.structured.has_value());
    CHECK(r0.structured->query.rows == 1);
    CHECK(r0.structured->query.cols == 40);
    CHECK(r0.structured->alphabet_size == 101);
    CHECK(r0.max_tokens >= 40 * 2);

    // Scores of hand-made completions: a perfect one, a model error, and a cut one.
    std::vector<TrialResult> trials;
    Completion perfect;
    perfect.text = EncodeContinuation(task.truth, s.format);
    trials.push_back(ScoreTrial(task, s, 0, perfect));
    Completion failed;
    failed.error = "connection refused";
    trials.push_back(ScoreTrial(task, s, 1, failed));
    Completion half;
    half.text = EncodeContinuation(task.truth.Slice(0, 20), s.format);
    trials.push_back(ScoreTrial(task, s, 2, half));
    CHECK(trials[0].dtw == 0.0);
    CHECK(std::isnan(trials[1].dtw));
    CHECK(trials[1].decoded.InvalidFraction() == 1.0);
    CHECK(trials[2].decoded.missing_steps == 20);
    const TrialSummary sum = Summarise(trials);
    CHECK(sum.trials == 3);
    CHECK(sum.dtw.count == 2);
    CHECK(sum.model_errors == 1);
    CHECK(sum.invalid_fraction == doctest::Approx((0.0 + 1.0 + 0.5) / 3));
    const Series median = MedianPrediction(trials, 1, 40);
    CHECK(median.At(0, 0) == task.truth.At(0, 0));
}
