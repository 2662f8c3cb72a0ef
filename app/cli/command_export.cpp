// `gpm export arc | pcfg | sinusoid`: batch export as PNG files (command_export.h).
//
// The parent loads the tasks and the run's results once, closes the store and forks
// --jobs workers (one renderer each: render/ allows one GL backend per process, and a
// context is made only in the workers, never before the fork). Worker w renders the
// items w, w + jobs, w + 2 jobs, ... and reports each on a pipe ("INDEX ok" or
// "INDEX ERROR"); the parent shows the progress, stops the workers on Ctrl+C (each
// finishes the image it is drawing: files are written under a temporary name and
// renamed, so only complete ones appear) and writes the sheet and the index at the end.
#include "app/cli/command_export.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "app/cli/command_snapshot.h"
#include "app/cli/exit_codes.h"
#include "app/cli/interrupt.h"
#include "app/cli/options.h"
#include "app/cli/output_guard.h"
#include "app/cli/open_store.h"
#include "app/cli/progress_line.h"
#include "app/sources/arc_source.h"
#include "app/sweep/pcfg_sweep.h"
#include "app/store/atomic_file.h"
#include "render/contact_sheet.h"
#include "render/png.h"
#include "tasks/core/error.h"

namespace gpm {
namespace {

namespace fs = std::filesystem;

struct ExportItem {
    std::string file;   // name inside --out-dir
    std::string label;  // on the sheet and in the index
    render::SheetVerdict verdict = render::SheetVerdict::None;
    int task = 0, test = 0;   // ARC: index into the source's tasks, test input
    nlohmann::json section;   // PCFG: the view's scene section for this cell
};

// One export, whatever the family: how each item's scene is made, what every image
// shares, and the words of its messages.
struct ExportPlan {
    std::string command;  // "gpm export arc"
    std::function<AppState(const ExportItem&)> scene_of;
    std::shared_ptr<const ArcSource> arc;  // the views' tasks, loaded once
    ShownResults shown;
    std::optional<RunRecord> run;
    std::vector<ExportItem> items;
    std::string out_dir;
    std::string title;  // the sheet's, "\n" between lines
    std::vector<std::string> skipped;  // task files that could not be read
    bool timings = false;              // each worker prints where its time went
    // With --sheet: each worker also writes the image's thumbnail here (the parent
    // composes the sheet from these small files; the folder is removed afterwards).
    std::string thumb_dir;
    render::Size thumb;
};

// What a worker says about one item: "" when its file is written, else why not.
using Report = std::function<void(int item, const std::string& error)>;

// Where a worker's time went, summed over its images (--timings).
struct WorkerTimings {
    SnapshotTimings sum;
    double scene_ms = 0, png_ms = 0;
    int images = 0;
    void Add(const SnapshotTimings& t) {
        sum.load_ms += t.load_ms;
        sum.context_ms += t.context_ms;
        sum.first_frame_ms += t.first_frame_ms;
        sum.frames_ms += t.frames_ms;
        sum.capture_ms += t.capture_ms;
        ++images;
    }
    void Print(const std::string& command, int worker) const {
        const double n = std::max(images, 1);
        std::fprintf(stderr,
                     "%s: worker %d, %d images, per image: scene %.1f ms, views %.1f ms, context (first) or reset %.1f ms, "
                     "first frame %.1f ms, more frames %.1f ms, capture %.1f ms, PNG %.1f ms\n",
                     command.c_str(), worker + 1, images, scene_ms / n, sum.load_ms / n, sum.context_ms / n,
                     sum.first_frame_ms / n, sum.frames_ms / n, sum.capture_ms / n, png_ms / n);
    }
};

double MsSince(std::chrono::steady_clock::time_point& t) {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
    return ms;
}

// The worker body, in a child process or (one job) in the command's own.
void RenderItems(const ExportPlan& plan, int worker, int workers, const std::function<bool()>& stop,
                 const Report& report) {
    OffscreenRenderer renderer;  // one backend, made on the first image and reused
    WorkerTimings timings;
    for (size_t i = static_cast<size_t>(worker); i < plan.items.size(); i += static_cast<size_t>(workers)) {
        if (stop()) break;
        const ExportItem& item = plan.items[i];
        std::string error;
        try {
            auto clock = std::chrono::steady_clock::now();
            const AppState scene = plan.scene_of(item);
            timings.scene_ms += MsSince(clock);
            SnapshotTimings t;
            const render::Image image = renderer.Render(scene, plan.arc, plan.shown, 3, &t);
            timings.Add(t);
            clock = std::chrono::steady_clock::now();
            // No fsync per image (it cost 30 ms each here): the folder is synced once at the end.
            render::WritePng((fs::path(plan.out_dir) / item.file).string(), image, &error, render::PngSpeed::Fast, false);
            timings.png_ms += MsSince(clock);
            std::string thumb_error;  // without it the sheet shows an empty box
            if (error.empty() && !plan.thumb_dir.empty())
                render::WritePng((fs::path(plan.thumb_dir) / item.file).string(),
                                 render::Thumbnail(image, plan.thumb.width, plan.thumb.height), &thumb_error,
                                 render::PngSpeed::Fast, false);
        } catch (const std::exception& e) {
            error = e.what();
            if (error.empty()) error = "failed";
        }
        report(static_cast<int>(i), error);
    }
    if (plan.timings) timings.Print(plan.command, worker);
}

// Flushes the images written to disk, once for the whole folder.
void SyncFolder(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::syncfs(fd);
    ::close(fd);
}

// ---- worker processes ----

std::atomic<bool> g_worker_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

void OnWorkerSignal(int) { g_worker_stop = true; }

bool WriteAll(int fd, const std::string& text) {
    size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<size_t>(n);
    }
    return true;
}

// One line of the pipe: under PIPE_BUF, so that workers' lines never interleave.
std::string ReportLine(int item, const std::string& error) {
    std::string text = error.empty() ? "ok" : error.substr(0, 1000);
    std::replace(text.begin(), text.end(), '\n', ' ');
    return std::to_string(item) + " " + text + "\n";
}

[[noreturn]] void RunWorkerProcess(const ExportPlan& plan, int worker, int workers, int fd, pid_t parent) {
    // Ctrl+C reaches the whole process group; the parent also sends SIGTERM. Either
    // way the image being drawn is finished and the worker ends.
    struct sigaction action {};
    action.sa_handler = OnWorkerSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    bool pipe_ok = true;
    RenderItems(
        plan, worker, workers, [&] { return g_worker_stop.load() || !pipe_ok; },
        [&](int item, const std::string& error) { pipe_ok = WriteAll(fd, ReportLine(item, error)) && pipe_ok; });
    std::fflush(stderr);
    _exit(0);  // no static destructors: Mesa's threads do not survive them
}

// A worker killed while writing leaves its temporary file (render::WritePng names it
// FILE.tmpPID-N): removed, so that only complete images stay.
void RemoveTemporaryFiles(const ExportPlan& plan, pid_t worker) {
    const std::string mark = ".tmp" + std::to_string(worker) + "-";
    for (const std::string& dir : {plan.out_dir, plan.thumb_dir}) {
        std::error_code ec;
        if (dir.empty()) continue;
        for (const auto& entry : fs::directory_iterator(dir, ec))
            if (entry.path().filename().string().find(mark) != std::string::npos) fs::remove(entry.path(), ec);
    }
}

struct Outcome {
    std::vector<std::optional<std::string>> reported;  // per item: "" written, else the error; unset = not done
    bool interrupted = false;
};

class Progress {
public:
    Progress(std::string what, int total, bool quiet)
        : m_line(quiet, ProgressLine::Piped::EveryFiveSeconds), m_what(std::move(what)), m_total(total) {}
    void Count(bool failed) {
        ++m_done;
        m_failed += failed;
        Show(m_done == m_total);
    }
    void Show(bool last = false) {
        const double seconds = m_line.Seconds();
        const double rate = seconds > 0 ? m_done / seconds : 0;
        char text[160];
        std::snprintf(text, sizeof text, "%s: %d/%d images, %d failed, %.1f/s, ETA %s", m_what.c_str(), m_done, m_total, m_failed,
                      rate, rate > 0 ? (std::to_string(static_cast<int>((m_total - m_done) / rate + 0.5)) + " s").c_str() : "-");
        m_line.Show(text, last);
    }
    void Clear() { m_line.Clear(); }
    double Seconds() const { return m_line.Seconds(); }

private:
    ProgressLine m_line;
    std::string m_what;
    int m_total, m_done = 0, m_failed = 0;
};

void PrintFailure(const ExportPlan& plan, int item, const std::string& error, int* printed) {
    if (++*printed <= 20)
        std::fprintf(stderr, "%s: %s: %s\n", plan.command.c_str(), plan.items[static_cast<size_t>(item)].file.c_str(),
                     error.c_str());
    else if (*printed == 21)
        std::fprintf(stderr, "%s: more failures follow; the summary counts them\n", plan.command.c_str());
}

Outcome RunInProcess(const ExportPlan& plan, Progress& progress, int* printed) {
    Outcome out;
    out.reported.resize(plan.items.size());
    InterruptScope interrupt(plan.command);
    RenderItems(
        plan, 0, 1, [] { return InterruptScope::Flag().load(); },
        [&](int item, const std::string& error) {
            out.reported[static_cast<size_t>(item)] = error;
            if (!error.empty()) PrintFailure(plan, item, error, printed);
            progress.Count(!error.empty());
        });
    out.interrupted = InterruptScope::Flag().load();
    return out;
}

// True when FILE was put in place after SINCE: a worker killed between renaming its
// image into place and reporting it has still written it whole.
bool WrittenSince(const fs::path& file, fs::file_time_type since) {
    std::error_code ec;
    const auto written = fs::last_write_time(file, ec);
    return !ec && written >= since;
}

Outcome RunWorkers(const ExportPlan& plan, int workers, Progress& progress, int* printed) {
    Outcome out;
    out.reported.resize(plan.items.size());
    const auto started = fs::file_time_type::clock::now();
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
    InterruptScope interrupt(plan.command);  // no watcher thread: nothing runs beside the fork
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t parent = getpid();
    std::vector<pid_t> children;
    for (int w = 0; w < workers; ++w) {
        const pid_t pid = fork();
        if (pid == 0) {
            ::close(fds[0]);
            RunWorkerProcess(plan, w, workers, fds[1], parent);
        }
        if (pid < 0) {
            std::fprintf(stderr, "%s: cannot start worker %d: %s\n", plan.command.c_str(), w + 1, std::strerror(errno));
            break;
        }
        children.push_back(pid);
    }
    ::close(fds[1]);
    std::string buffer;
    bool stopping = false;
    char chunk[4096];
    for (;;) {
        if (InterruptScope::Flag().load() && !stopping) {
            stopping = true;
            for (pid_t pid : children) kill(pid, SIGTERM);
        }
        pollfd p{fds[0], POLLIN, 0};
        const int ready = ::poll(&p, 1, 100);
        if (ready < 0 && errno == EINTR) continue;
        if (ready == 0) {
            progress.Show();
            continue;
        }
        const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;  // every worker has closed its end
        buffer.append(chunk, static_cast<size_t>(n));
        for (size_t end; (end = buffer.find('\n')) != std::string::npos; buffer.erase(0, end + 1)) {
            const std::string line = buffer.substr(0, end);
            const size_t space = line.find(' ');
            const int item = std::atoi(line.substr(0, space).c_str());
            if (item < 0 || static_cast<size_t>(item) >= plan.items.size()) continue;
            const std::string rest = space == std::string::npos ? "" : line.substr(space + 1);
            const std::string error = rest == "ok" ? "" : rest;
            out.reported[static_cast<size_t>(item)] = error;
            if (!error.empty()) PrintFailure(plan, item, error, printed);
            progress.Count(!error.empty());
        }
    }
    ::close(fds[0]);
    for (size_t w = 0; w < static_cast<size_t>(workers); ++w) {
        std::string why = "its worker could not be started";
        if (w < children.size()) {
            int status = 0;
            while (waitpid(children[w], &status, 0) < 0 && errno == EINTR) {
            }
            const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
            if (clean || InterruptScope::Flag().load()) continue;
            why = WIFSIGNALED(status) ? "its worker ended with signal " + std::to_string(WTERMSIG(status)) : "its worker failed";
            RemoveTemporaryFiles(plan, children[w]);
        }
        // A worker that crashed or never started: its items that were not reported failed with it.
        for (size_t i = w; i < plan.items.size(); i += static_cast<size_t>(workers)) {
            if (out.reported[i]) continue;
            if (WrittenSince(fs::path(plan.out_dir) / plan.items[i].file, started)) {
                out.reported[i] = "";
                progress.Count(false);
                continue;
            }
            out.reported[i] = why;
            PrintFailure(plan, static_cast<int>(i), why, printed);
            progress.Count(true);
        }
    }
    out.interrupted = InterruptScope::Flag().load();
    return out;
}

// ---- sheet and index ----

std::string HtmlEscape(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

const char* VerdictWord(render::SheetVerdict v) {
    switch (v) {
        case render::SheetVerdict::Solved: return " \u2713 solved";
        case render::SheetVerdict::Wrong: return " \u2717 not solved";
        case render::SheetVerdict::NoAnswer: return " \u2013 no answer stored";
        case render::SheetVerdict::Unscored: return " \u2013 not scored (no expected output)";
        case render::SheetVerdict::None: break;
    }
    return "";
}

// Page p (0-based) of the sheet: FILE.png, FILE-2.png, ...
std::string SheetPage(const std::string& sheet_path, int page) {
    if (page == 0) return sheet_path;
    fs::path path(sheet_path);
    return (path.parent_path() / (path.stem().string() + "-" + std::to_string(page + 1) + path.extension().string())).string();
}

// Cells on one page of the sheet: 20 rows of 6 (a 2004 x 4,940 image at 1280x800),
// so that a page stays viewable and the sheet's memory does not grow with the run.
constexpr int kSheetPageCells = 120;

// The sheet's pages and, beside the first, NAME.html, from the workers' thumbnails.
std::string WriteSheet(const ExportPlan& plan, const Outcome& outcome, const std::string& sheet_path) {
    std::vector<size_t> written;
    for (size_t i = 0; i < plan.items.size(); ++i)
        if (outcome.reported[i] && outcome.reported[i]->empty()) written.push_back(i);
    const render::SheetLayout layout;
    const int pages = (static_cast<int>(written.size()) + kSheetPageCells - 1) / kSheetPageCells;
    std::string error;
    std::error_code ec;
    if (const fs::path parent = fs::path(sheet_path).parent_path(); !parent.empty()) fs::create_directories(parent, ec);
    for (int page = 0; page < pages; ++page) {
        std::vector<render::SheetCell> cells;
        for (size_t c = static_cast<size_t>(page) * kSheetPageCells;
             c < written.size() && c < static_cast<size_t>(page + 1) * kSheetPageCells; ++c) {
            const ExportItem& item = plan.items[written[c]];
            render::SheetCell cell;
            cell.label = item.label;
            cell.verdict = item.verdict;
            render::Image thumb;
            if (render::ReadPng((fs::path(plan.thumb_dir) / item.file).string(), &thumb, &error)) cell.image = std::move(thumb);
            cells.push_back(std::move(cell));
        }
        const std::string title =
            plan.title + (pages > 1 ? " (page " + std::to_string(page + 1) + " of " + std::to_string(pages) + ")" : "");
        if (!render::WritePng(SheetPage(sheet_path, page), render::ComposeSheet(cells, title, layout), &error)) return error;
    }

    // The index: the same images, full size behind each thumbnail, with the verdicts.
    const fs::path sheet_dir = fs::absolute(sheet_path).parent_path();
    std::string images = fs::relative(fs::absolute(plan.out_dir), sheet_dir, ec).generic_string();
    if (ec || images.empty()) images = fs::absolute(plan.out_dir).generic_string();
    std::string one_line = plan.title;
    std::replace(one_line.begin(), one_line.end(), '\n', ' ');
    std::string html =
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + HtmlEscape(one_line) +
        "</title>\n<style>body{background:#1c1e22;color:#e6e6e6;font-family:sans-serif}"
        "figure{display:inline-block;margin:8px;vertical-align:top}img{width:320px;border:3px solid #3a3d44}"
        ".solved img{border-color:#4cc35a}.wrong img{border-color:#e5484d}.none img{border-color:#8a8f98}"
        ".solved figcaption{color:#4cc35a}.wrong figcaption{color:#e5484d}a{color:inherit}</style></head><body>\n<h1>" +
        HtmlEscape(one_line) + "</h1>\n<p>contact sheet:";
    for (int page = 0; page < pages; ++page)
        html += " <a href=\"" + HtmlEscape(fs::path(SheetPage(sheet_path, page)).filename().string()) + "\">" +
                (pages > 1 ? "page " + std::to_string(page + 1) : "the sheet") + "</a>";
    html += "</p>\n";
    for (size_t i = 0; i < plan.items.size(); ++i) {
        const ExportItem& item = plan.items[i];
        if (!outcome.reported[i]) continue;  // interrupted before it
        const std::string label = HtmlEscape(item.label);
        if (!outcome.reported[i]->empty()) {
            html += "<figure><figcaption>" + label + ": not exported: " + HtmlEscape(*outcome.reported[i]) +
                    "</figcaption></figure>\n";
            continue;
        }
        const char* css = item.verdict == render::SheetVerdict::Solved  ? "solved"
                          : item.verdict == render::SheetVerdict::Wrong ? "wrong"
                          : item.verdict == render::SheetVerdict::None  ? ""
                                                                        : "none";
        const std::string src = HtmlEscape(images + "/" + item.file);
        html += std::string("<figure class=\"") + css + "\"><a href=\"" + src + "\"><img src=\"" + src +
                "\" loading=\"lazy\" alt=\"" + label + "\"></a><figcaption>" + label + VerdictWord(item.verdict) +
                "</figcaption></figure>\n";
    }
    for (const std::string& e : plan.skipped) html += "<p>skipped " + HtmlEscape(e) + "</p>\n";
    html += "</body></html>\n";
    try {
        WriteFileAtomically(fs::path(sheet_path).replace_extension(".html").string(), html);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

// Refuses an --out-dir or --sheet that would overwrite what the export reads.
void CheckOutputs(const ExportOutput& o, const ReadPaths& read) {
    std::string conflict = OutputConflict("--out-dir", o.out_dir, read);
    std::error_code ec;
    if (conflict.empty() && fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec))
        conflict = "--out-dir: " + o.out_dir + " is a file, expected a folder for the PNG files";
    if (conflict.empty() && !o.sheet.empty()) conflict = OutputConflict("--sheet", o.sheet, read);
    if (conflict.empty() && !o.sheet.empty() && fs::path(o.sheet).extension() != ".png")
        conflict = "--sheet: expected a .png file name, got \"" + o.sheet + "\"";
    if (!conflict.empty()) throw InputError(conflict);
}

// Renders the plan's items into --out-dir with the workers, then the sheet; prints the
// summary and returns the exit code.
int RunPlan(ExportPlan plan, const ExportOutput& o, render::Size size) {
    const char* command = plan.command.c_str();
    if (plan.items.empty()) throw InputError("nothing to export");
    std::error_code ec;
    fs::create_directories(o.out_dir, ec);
    if (ec) {
        std::fprintf(stderr, "%s: cannot make %s: %s\n", command, o.out_dir.c_str(), ec.message().c_str());
        return kExitFailure;
    }
    if (!o.sheet.empty()) {
        plan.thumb_dir = (fs::path(o.out_dir) / ".sheet-thumbnails").string();
        fs::create_directories(plan.thumb_dir, ec);
        const render::SheetGeometry g = render::LayoutSheet(1, size.width, size.height, render::SheetLayout{});
        plan.thumb = {g.thumb_width, g.thumb_height};
    }
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs = std::max(1, std::min(o.jobs > 0 ? o.jobs : cores, static_cast<int>(plan.items.size())));
    Progress progress(plan.command.substr(4), static_cast<int>(plan.items.size()), o.quiet);
    int printed = 0;
    const Outcome outcome = jobs == 1 ? RunInProcess(plan, progress, &printed) : RunWorkers(plan, jobs, progress, &printed);
    SyncFolder(o.out_dir);
    progress.Clear();

    int written = 0, failed = 0, solved = 0, wrong = 0;
    for (size_t i = 0; i < plan.items.size(); ++i) {
        if (!outcome.reported[i]) continue;
        if (!outcome.reported[i]->empty()) {
            ++failed;
            continue;
        }
        ++written;
        solved += plan.items[i].verdict == render::SheetVerdict::Solved;
        wrong += plan.items[i].verdict == render::SheetVerdict::Wrong;
    }
    const double seconds = progress.Seconds();
    std::printf("%d of %zu images in %s (%.1f s, %.1f images/s, %d worker%s)", written, plan.items.size(),
                o.out_dir.c_str(), seconds, seconds > 0 ? written / seconds : 0.0, jobs, jobs == 1 ? "" : "s");
    if (plan.run) {
        std::printf("; run %s", plan.run->id.c_str());
        if (solved + wrong > 0) std::printf(": %d solved, %d not", solved, wrong);
    }
    if (failed) std::printf("; %d failed", failed);
    if (const size_t skipped = plan.skipped.size(); skipped)
        std::printf("; %zu task file%s skipped", skipped, skipped == 1 ? "" : "s");
    std::printf("\n");
    std::fflush(stdout);
    if (!o.sheet.empty() && written > 0) {
        const std::string error = WriteSheet(plan, outcome, o.sheet);
        fs::remove_all(plan.thumb_dir, ec);
        if (!error.empty()) {
            std::fprintf(stderr, "%s: %s\n", command, error.c_str());
            return kExitFailure;
        }
        const int pages = (written + kSheetPageCells - 1) / kSheetPageCells;
        std::printf("sheet: %s%s, index: %s\n", o.sheet.c_str(),
                    pages > 1 ? (" and " + std::to_string(pages - 1) + " more pages").c_str() : "",
                    fs::path(o.sheet).replace_extension(".html").c_str());
    }
    if (!plan.thumb_dir.empty()) fs::remove_all(plan.thumb_dir, ec);
    if (outcome.interrupted) {
        std::fprintf(stderr, "%s: interrupted; the %d images written are complete\n", command, written);
        return kExitCancelled;
    }
    return failed || !plan.skipped.empty() ? kExitFailure : kExitOk;
}

// ---- ARC ----

render::SheetVerdict VerdictOf(const SnapshotData& data, const ArcTask& task, int test) {
    if (!data.run) return render::SheetVerdict::None;
    for (const ArcTaskResult& r : data.shown.arc) {
        if (r.task_id != task.id || r.split != task.split) continue;
        for (const ArcTestResult& t : r.tests)
            if (t.test_index == test) {
                if (t.correct) return *t.correct ? render::SheetVerdict::Solved : render::SheetVerdict::Wrong;
                return t.prediction ? render::SheetVerdict::Unscored : render::SheetVerdict::NoAnswer;
            }
    }
    return render::SheetVerdict::NoAnswer;
}

std::vector<std::string> SplitList(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ',');) {
        part.erase(0, part.find_first_not_of(" \t"));
        part.erase(part.find_last_not_of(" \t") + 1);
        if (!part.empty()) out.push_back(part);
    }
    return out;
}

std::vector<ExportItem> PlanArcItems(const SnapshotData& data, const std::string& tasks) {
    const auto& all = data.arc->set.tasks;
    std::vector<int> chosen;
    if (tasks == "all") {
        for (size_t t = 0; t < all.size(); ++t) chosen.push_back(static_cast<int>(t));
    } else {
        const std::vector<std::string> ids = SplitList(tasks);
        if (ids.empty()) throw InputError("--tasks: expected task ids separated by commas, or all");
        std::set<int> seen;
        for (const std::string& id : ids) {
            const auto it = std::find_if(all.begin(), all.end(), [&](const ArcTask& t) { return t.id == id; });
            if (it == all.end()) throw InputError("--tasks: no task \"" + id + "\" in " + data.arc->label);
            if (seen.insert(static_cast<int>(it - all.begin())).second) chosen.push_back(static_cast<int>(it - all.begin()));
        }
    }
    std::vector<ExportItem> items;
    for (int t : chosen) {
        const ArcTask& task = all[static_cast<size_t>(t)];
        for (int i = 0; i < static_cast<int>(task.test.size()); ++i) {
            ExportItem item;
            item.file = ExportImageName(task.id, i);
            item.label = task.id + (task.test.size() > 1 ? " \u00b7 test " + std::to_string(i) : "");
            item.verdict = VerdictOf(data, task, i);
            item.task = t;
            item.test = i;
            items.push_back(std::move(item));
        }
    }
    return items;
}

// ---- PCFG ----

// The run's cells as items, labelled with their solve rates.
std::vector<ExportItem> PlanPcfgItems(const PcfgRun& run, const std::vector<ResultRecord>& results) {
    const std::vector<PcfgSummary> summaries = SummarizePcfgRun(run, results);
    std::vector<ExportItem> items;
    for (size_t a = 0; a < run.alphabets.size(); ++a) {
        for (const PcfgCell& cell : PcfgSweepCells(run.spec.grid)) {
            ExportItem item;
            item.file = ExportPcfgImageName(static_cast<int>(a), cell.k, cell.w);
            item.label = "k=" + std::to_string(cell.k) + " w=" + std::to_string(cell.w);
            if (run.alphabets.size() > 1) item.label += " \u00b7 " + run.alphabets[a].Name();
            if (a < summaries.size())
                if (const PcfgCellSummary* s = summaries[a].Find(cell.k, cell.w); s && s->tasks > 0) {
                    char rate[64];
                    std::snprintf(rate, sizeof rate, ": %d/%d solved", s->correct, s->tasks);
                    item.label += rate;
                }
            item.section = PcfgCellSection(run.run.id, static_cast<int>(a), cell.k, cell.w);
            items.push_back(std::move(item));
        }
    }
    return items;
}

// ---- sinusoid ----

// The run's stored trials as items, labelled with their DTW.
std::vector<ExportItem> PlanSinusoidItems(const SinusoidRun& run, const std::vector<ResultRecord>& results) {
    std::vector<const ResultRecord*> by_item(static_cast<size_t>(run.Total()), nullptr);
    for (const ResultRecord& r : results)
        if (const long n = run.ItemIndex(r.item_key); n >= 0) by_item[static_cast<size_t>(n)] = &r;
    const size_t trials = static_cast<size_t>(run.spec.settings.trials);
    std::vector<ExportItem> items;
    for (size_t n = 0; n < by_item.size(); ++n) {
        if (!by_item[n]) continue;
        const ResultRecord& r = *by_item[n];
        const SinusoidSetting& s = run.settings[n / trials];
        const int trial = static_cast<int>(n % trials);
        ExportItem item;
        item.file = ExportSinusoidImageName(SinusoidFamilyName(s.family), PeriodsText(s.periods), trial);
        // "#2" as the view's trial table numbers it (the file says trial 1: seed + 1).
        item.label = std::string(SinusoidFamilyName(s.family)) + " " + PeriodsText(s.periods) + " \u00b7 #" +
                     std::to_string(trial + 1);
        char dtw[64];
        if (!r.error.empty()) std::snprintf(dtw, sizeof dtw, ": model error");
        else if (r.score) std::snprintf(dtw, sizeof dtw, ": DTW %.2f", *r.score);
        else std::snprintf(dtw, sizeof dtw, ": no DTW");
        item.label += dtw;
        item.section = SinusoidTrialSection(run, n / trials, trial);
        items.push_back(std::move(item));
    }
    return items;
}

}  // namespace

std::string ExportImageName(const std::string& task_id, int test_index) {
    return task_id + "_" + std::to_string(test_index) + ".png";
}

std::string ExportPcfgImageName(int alphabet, int k, int w) {
    char name[64];
    std::snprintf(name, sizeof name, "pcfg_a%d_k%02d_w%02d.png", alphabet, k, w);
    return name;
}

nlohmann::json PcfgCellSection(const std::string& run_id, int alphabet, int k, int w) {
    return {{"selected", run_id}, {"cell", {{"k", k}, {"w", w}, {"alphabet", alphabet}}}};
}

std::string ExportSinusoidImageName(const std::string& family, const std::string& periods, int trial) {
    char name[128];
    std::snprintf(name, sizeof name, "sinusoid_%s_p%s_t%02d.png", family.c_str(), periods.c_str(), trial);
    return name;
}

nlohmann::json SinusoidTrialSection(const SinusoidRun& run, size_t setting, int trial) {
    const SinusoidSetting& s = run.settings[setting];
    const SinusoidParams p = SinusoidSettingParams(run.spec, s.family, s.periods);
    // The series as well as the run: the section reads as itself before the run is read.
    return {{"family", SinusoidFamilyName(s.family)},
            {"a", p.a},
            {"b", p.b},
            {"step", p.step},
            {"context_periods", p.context_periods},
            {"horizon_periods", p.horizon_periods},
            {"scale", p.scale},
            {"range_max", p.range.hi},
            {"stored", {{"run", run.run.id}, {"trial", trial}}}};
}

namespace {

// The body's exit code; bad input exits 2, the rest (store, GL context) 1, in one line.
int ExitCodeOf(const char* command, const std::function<int()>& body) {
    try {
        return body();
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitBadInput;
    } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "%s: %s\n", command, e.what());
        return kExitFailure;
    }
}

// A stored run of `family` read for an export: its record and results, the outputs
// checked against the store, and $GPM_STORE set to that store, from which the view
// reads the run in the workers (they are forked without it: it is closed here).
struct StoredExport {
    RunRecord record;
    std::vector<ResultRecord> results;
    int exit_code = -1;  // >= 0: the store could not be opened, return this
};

StoredExport ReadStoredRun(const char* command, const std::string& store, const std::string& id,
                           const std::string& family, const std::string& title, const ExportOutput& output) {
    StoredExport out;
    OpenedStore opened = OpenStore(store, StoreUse::ExistingToRead, command);
    if (!opened.store) {
        out.exit_code = opened.exit_code;
        return out;
    }
    const std::optional<RunRecord> record = opened.store->FindRun(id, family);
    if (!record)
        throw InputError(id == "last" ? "no " + title + " run in " + opened.path : "no run \"" + id + "\" in " + opened.path);
    if (record->family != family)
        throw InputError("run " + record->id + " is a " + record->family + " run, not a " + title + " run");
    out.record = *record;
    out.results = opened.store->Results(record->id);
    ReadPaths read;
    read.store = opened.path;
    CheckOutputs(output, read);
    opened.store.reset();
    ::setenv("GPM_STORE", opened.path.c_str(), 1);
    return out;
}

// The plan of an export of a stored run drawn by `view`, each item's scene section
// being the view's; `base` is the scene every item starts from (its size).
ExportPlan StoredRunPlan(const char* command, const std::string& view, const RunRecord& record,
                         const ExportOutput& output, AppState* base) {
    base->view = view;
    if (!output.size.empty())
        if (const auto size = ParseSize(output.size)) {
            base->window_width = size->width;
            base->window_height = size->height;
        }
    ExportPlan plan;
    plan.command = command;
    plan.out_dir = output.out_dir;
    plan.timings = output.timings;
    plan.arc = std::make_shared<const ArcSource>(LoadArcSource("", "", "all"));
    plan.run = record;
    plan.scene_of = [scene = *base, view](const ExportItem& item) {
        AppState state = scene;
        state.views[view] = item.section;
        return state;
    };
    return plan;
}

}  // namespace

int RunExportArc(const ExportArcOptions& o) {
    const char* command = "gpm export arc";
    return ExitCodeOf(command, [&] {
        SnapshotOptions base;  // what every image shares; SnapshotScene sets task and test per item
        base.view = "arc";
        base.arc_dir = o.arc_dir;
        base.split = o.split;
        base.run = o.run;
        base.store = o.store;
        base.show_truth = o.show_truth;
        base.command = "export arc";
        if (!o.output.size.empty()) base.size = ParseSize(o.output.size);
        std::unique_ptr<ExperimentStore> store;
        std::optional<StoredArcRun> run;
        if (const int code = OpenSnapshotRun(base, &store, &run); code != kExitOk) return code;
        const AppState scene = SnapshotScene(base, run);
        CheckOutputs(o.output, SnapshotReadPaths(base, scene));

        auto data = std::make_shared<SnapshotData>(LoadSnapshotData(base, scene, store.get(), run));
        store.reset();  // the workers are forked without it
        for (const auto& e : data->arc->set.errors) std::fprintf(stderr, "%s: skipped %s\n", command, e.c_str());
        if (!data->warning.empty()) std::fprintf(stderr, "%s: %s\n", command, data->warning.c_str());
        ExportPlan plan;
        plan.command = command;
        plan.out_dir = o.output.out_dir;
        plan.timings = o.output.timings;
        plan.arc = data->arc;
        plan.shown = data->shown;
        if (data->run) plan.run = data->run->run;
        plan.skipped = data->arc->set.errors;
        plan.items = PlanArcItems(*data, o.tasks);
        plan.scene_of = [base, data](const ExportItem& item) {
            SnapshotOptions one = base;
            one.task = data->arc->set.tasks[static_cast<size_t>(item.task)].id;
            one.test_index = item.test;
            return SnapshotScene(one, data->run);
        };
        int solved = 0, wrong = 0;
        for (const ExportItem& item : plan.items) {
            solved += item.verdict == render::SheetVerdict::Solved;
            wrong += item.verdict == render::SheetVerdict::Wrong;
        }
        plan.title = data->arc->label + ": " + std::to_string(plan.items.size()) + " test inputs";
        if (data->run)
            plan.title += "\nrun " + data->run->run.id + " (" + data->run->run.model + "): " + std::to_string(solved) +
                          " \u2713 solved, " + std::to_string(wrong) + " \u2717 not";
        return RunPlan(plan, o.output, {scene.window_width, scene.window_height});
    });
}

int RunExportPcfg(const ExportPcfgOptions& o) {
    const char* command = "gpm export pcfg";
    return ExitCodeOf(command, [&] {
        const StoredExport stored = ReadStoredRun(command, o.store, o.run, "pcfg", "PCFG", o.output);
        if (stored.exit_code >= 0) return stored.exit_code;
        const PcfgRun run = ReopenPcfgRun(stored.record);
        AppState base;
        ExportPlan plan = StoredRunPlan(command, "pcfg-sweep", stored.record, o.output, &base);
        plan.items = PlanPcfgItems(run, stored.results);
        plan.title = "PCFG run " + stored.record.id + " (" + stored.record.model + ", " +
                     PcfgAlphabetsLabel(run.spec.alphabets) + "): " + std::to_string(plan.items.size()) + " cells";
        return RunPlan(plan, o.output, {base.window_width, base.window_height});
    });
}

int RunExportSinusoid(const ExportSinusoidOptions& o) {
    const char* command = "gpm export sinusoid";
    return ExitCodeOf(command, [&] {
        const StoredExport stored = ReadStoredRun(command, o.store, o.run, kSinusoidRunFamily, "sinusoid", o.output);
        if (stored.exit_code >= 0) return stored.exit_code;
        const SinusoidRun run = ReopenSinusoidRun(stored.record);
        AppState base;
        ExportPlan plan = StoredRunPlan(command, "sinusoid", stored.record, o.output, &base);
        plan.items = PlanSinusoidItems(run, stored.results);
        plan.title = "sinusoid run " + stored.record.id + " (" + stored.record.model + ", " + stored.record.split +
                     "): " + std::to_string(plan.items.size()) + " trials";
        return RunPlan(plan, o.output, {base.window_width, base.window_height});
    });
}

namespace {

void AddOutputOptions(CLI::App* cmd, ExportOutput& o) {
    cmd->add_option("--out-dir", o.out_dir, "Folder for the PNG files (made if missing)")->required();
    AddSizeOption(cmd, o.size, "Image size (default 1280x800)");
    cmd->add_option("--jobs", o.jobs, "Worker processes, one renderer each (default: the cores)")->check(CLI::Range(1, 256));
    cmd->add_option("--sheet", o.sheet, "Contact sheet PNG of every image; an HTML index is written beside it");
    cmd->add_flag("--timings", o.timings, "Print where each worker's time went, per image");
    AddQuietFlag(cmd, o.quiet);
}

}  // namespace

void AddExportCommands(CliRegistry& cli) {
    CLI::App* group = cli.root.add_subcommand("export", "Render many views offscreen to PNG files");
    AddVersionFlag(group);
    group->require_subcommand(1);

    auto arc = std::make_shared<ExportArcOptions>();
    CLI::App* cmd = group->add_subcommand("arc", "One PNG per test input of ARC tasks, with a stored run's answers");
    AddVersionFlag(cmd);
    AddArcDirOption(cmd, arc->arc_dir);
    AddSplitOption(cmd, arc->split);
    AddStoredRunOption(cmd, arc->run, "Show the answers of this stored ARC run (id or last); no model is asked");
    AddStoreOption(cmd, arc->store);
    cmd->add_option("--tasks", arc->tasks, "Task ids separated by commas, or all")->capture_default_str();
    cmd->add_flag("--show-truth", arc->show_truth, "Show the expected answers");
    AddOutputOptions(cmd, arc->output);
    cli.OnRun(cmd, [arc] { return RunExportArc(*arc); });

    auto pcfg = std::make_shared<ExportPcfgOptions>();
    CLI::App* pcmd = group->add_subcommand("pcfg", "One PNG per cell (k, w) and alphabet of a stored PCFG run");
    AddVersionFlag(pcmd);
    AddStoredRunOption(pcmd, pcfg->run, "The stored PCFG run (id or last)")->capture_default_str();
    AddStoreOption(pcmd, pcfg->store);
    AddOutputOptions(pcmd, pcfg->output);
    cli.OnRun(pcmd, [pcfg] { return RunExportPcfg(*pcfg); });

    auto sinusoid = std::make_shared<ExportSinusoidOptions>();
    CLI::App* scmd = group->add_subcommand("sinusoid", "One PNG per stored trial of a sinusoid run (the sinusoid view)");
    AddVersionFlag(scmd);
    AddStoredRunOption(scmd, sinusoid->run, "The stored sinusoid run (id or last)")->capture_default_str();
    AddStoreOption(scmd, sinusoid->store);
    AddOutputOptions(scmd, sinusoid->output);
    cli.OnRun(scmd, [sinusoid] { return RunExportSinusoid(*sinusoid); });
}

}  // namespace gpm
