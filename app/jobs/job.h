#pragma once
// The one kind of background work a view runs (docs/ARCHITECTURE.md, "Jobs"): a
// single model call, a stored sweep of many items, or an online loop that steps,
// pauses and resumes. A Job owns
//   - the worker thread, and the rule of where work runs: a quick job (one call)
//     with an in-process baseline runs in place, before Start returns; everything
//     else runs on the worker, so the window stays live;
//   - the model it calls (kept alive for the worker, cancelled with the job so that
//     requests in flight end);
//   - progress, cancel, pause / single step, the failure message, and "finished":
//     Poll() hands over results in order and says once when the job has ended.
// One job at a time per Job object: a second Start while one runs is refused.
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tasks/model/model.h"

namespace gpm {

template <typename Result>
class Job {
public:
    // What the body sees. Thread-safe; the body runs on the worker (or in place).
    class Context {
    public:
        void Emit(Result result) {
            std::lock_guard lock(m_job.m_mutex);
            if (!m_job.m_discard) m_job.m_pending.push_back(std::move(result));
        }
        void SetProgress(int done, int total = -1) {
            std::lock_guard lock(m_job.m_mutex);
            m_job.m_done = done;
            if (total >= 0) m_job.m_total = total;
        }
        void AddProgress(int n = 1) {
            std::lock_guard lock(m_job.m_mutex);
            m_job.m_done += n;
        }
        bool Cancelled() const { return m_job.m_cancel.load(); }
        // For code that polls a flag of its own kind (SweepControl::cancel).
        const std::atomic<bool>& CancelFlag() const { return m_job.m_cancel; }
        // For loops that step: blocks while the job is paused; after Step() lets one
        // call through. False once the job is cancelled: the body should return.
        bool WaitToStep() {
            std::unique_lock lock(m_job.m_mutex);
            m_job.m_wake.wait(lock, [&] { return m_job.m_cancel || !m_job.m_paused || m_job.m_steps > 0; });
            if (m_job.m_cancel) return false;
            if (m_job.m_paused && m_job.m_steps > 0) --m_job.m_steps;
            return true;
        }
        // Why the job stopped, shown when it ends (a thrown exception does the same).
        void Fail(std::string message) {
            std::lock_guard lock(m_job.m_mutex);
            m_job.m_failure = std::move(message);
        }

    private:
        friend class Job;
        explicit Context(Job& job) : m_job(job) {}
        Job& m_job;
    };
    using Body = std::function<void(Context&)>;

    struct Options {
        std::string name{};               // "PCFG run 12": the progress label
        int total = 0;                    // items, for the progress bar
        std::shared_ptr<Model> model{};   // kept alive for the body; cancelled with the job
        bool quick = false;               // one call: in place when the model is a baseline
        bool start_paused = false;        // an online loop that waits for Resume() or Step()
        bool in_place = false;            // always in place: a scene's run, which a snapshot must show
    };

    // What happened since the last Poll().
    struct Update {
        std::vector<Result> results;  // in the order they were emitted
        bool finished = false;        // the job ended since the last Poll (once per job)
        bool cancelled = false;       // ... because it was cancelled
        std::string failure;          // ... with this failure, or ""
    };

    Job() = default;
    Job(const Job&) = delete;
    Job& operator=(const Job&) = delete;
    ~Job() { Stop(); }

    // "" when started (or already run, in place), else why not.
    std::string Start(Options options, Body body) {
        if (Running()) return "a job is running: wait for it or cancel it (Esc)";
        if (m_thread.joinable()) m_thread.join();
        {
            std::lock_guard lock(m_mutex);
            m_name = std::move(options.name);
            m_total = options.total;
            m_done = 0;
            m_cancel = false;
            m_paused = options.start_paused;
            m_steps = 0;
            m_failure.clear();
            m_model = std::move(options.model);
            m_running = true;
            m_reported = false;
            m_discard = false;
        }
        if (options.in_place || (options.quick && m_model && m_model->IsBaseline())) {
            RunBody(body);  // microseconds: no thread, and the result is there this frame
            return "";
        }
        m_thread = std::thread([this, body = std::move(body)] { RunBody(body); });
        return "";
    }

    // Stops between items and ends the model's requests in flight.
    void Cancel() {
        std::shared_ptr<Model> model;
        {
            std::lock_guard lock(m_mutex);
            if (!m_running) return;
            m_cancel = true;
            model = m_model;
        }
        m_wake.notify_all();
        if (model) model->Cancel();
    }
    void Stop() {
        Cancel();
        if (m_thread.joinable()) m_thread.join();
    }
    void Pause() {
        std::lock_guard lock(m_mutex);
        m_paused = true;
    }
    void Resume() {
        {
            std::lock_guard lock(m_mutex);
            m_paused = false;
        }
        m_wake.notify_all();
    }
    // While paused: lets one WaitToStep() through.
    void Step() {
        {
            std::lock_guard lock(m_mutex);
            ++m_steps;
        }
        m_wake.notify_all();
    }

    bool Running() const {
        std::lock_guard lock(m_mutex);
        return m_running;
    }
    bool Paused() const {
        std::lock_guard lock(m_mutex);
        return m_paused;
    }
    int Done() const {
        std::lock_guard lock(m_mutex);
        return m_done;
    }
    int Total() const {
        std::lock_guard lock(m_mutex);
        return m_total;
    }
    float Fraction() const {
        std::lock_guard lock(m_mutex);
        return m_total > 0 ? static_cast<float>(m_done) / static_cast<float>(m_total) : 0.0f;
    }
    std::string Name() const {
        std::lock_guard lock(m_mutex);
        return m_name;
    }
    // "PCFG run 12: 340 / 2100"
    std::string Label() const {
        std::lock_guard lock(m_mutex);
        return m_name + ": " + std::to_string(m_done) + " / " + std::to_string(m_total);
    }

    // Once a frame, on the UI thread.
    Update Poll() {
        Update update;
        std::lock_guard lock(m_mutex);
        update.results.swap(m_pending);
        // Under one lock with the results: once it says finished, nothing is left.
        if (!m_running && !m_reported) {
            m_reported = true;
            update.finished = true;
            update.cancelled = m_cancel.load();
            update.failure = m_failure;
            m_model.reset();
        }
        return update;
    }
    // Results the worker still delivers are dropped (the view moved on).
    void Discard() {
        Cancel();
        std::lock_guard lock(m_mutex);
        m_pending.clear();
        m_discard = m_running;  // a job that has ended delivers nothing more anyway
        if (!m_running) m_reported = true;
    }

private:
    void RunBody(const Body& body) {
        Context context(*this);
        try {
            body(context);
        } catch (const std::exception& e) {
            context.Fail(e.what());
        }
        std::lock_guard lock(m_mutex);
        if (m_discard) {
            m_pending.clear();
            m_discard = false;
            m_reported = true;
        }
        m_running = false;
    }

    mutable std::mutex m_mutex;
    std::condition_variable m_wake;
    std::thread m_thread;
    std::string m_name;
    int m_total = 0, m_done = 0, m_steps = 0;
    std::atomic<bool> m_cancel{false};  // written under m_mutex, read without it
    bool m_paused = false, m_running = false, m_reported = true, m_discard = false;
    std::string m_failure;
    std::shared_ptr<Model> m_model;
    std::vector<Result> m_pending;
};

}  // namespace gpm
