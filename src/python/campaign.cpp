// hydroarc.campaign's engine (hydroarc._core._campaign): the CLI's loader,
// checks and engine; Ctrl-C acted on within a run (the engine's stop token).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bindings.hpp"
#include "hydroarc/campaign/aggregate.hpp"
#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/campaign/engine.hpp"
#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/version.hpp"

namespace hydroarc::python {

namespace {

// Ctrl-C while the GIL is released: Python only records the signal, and runs
// its handler only on the main thread. So the work runs on a thread of its
// own while the main thread checks for signals every kPollMs (taking the GIL
// for microseconds): a signal sets the stop flag of the campaign's StopToken,
// no more items are taken, the runs in flight stop within kStopCheckSamples
// samples (unfinished, left out), and the KeyboardInterrupt is raised again
// after the campaign's ending.
class SignalCheck {
 public:
  static constexpr int kPollMs = 50;
  SignalCheck() = default;
  SignalCheck(const SignalCheck&) = delete;
  SignalCheck& operator=(const SignalCheck&) = delete;
  /// With the GIL held (it is a local of a bound function): a recorded
  /// exception that was not raised is released.
  ~SignalCheck() {
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(trace_);
  }
  StopToken token() const { return StopToken(&flag_); }
  bool stopped() const { return flag_.load() != 0; }
  /// Runs `work` on a thread while this (main) thread, without the GIL, checks
  /// for signals; rethrows what `work` threw.
  void runChecking(const std::function<void()>& work) {
    std::exception_ptr error;
    std::mutex mu;
    std::condition_variable cv;
    bool done = false;
    std::thread t([&] {
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mu);
      done = true;
      cv.notify_all();
    });
    {
      std::unique_lock<std::mutex> lock(mu);
      while (!cv.wait_for(lock, std::chrono::milliseconds(kPollMs), [&] { return done; })) {
        lock.unlock();
        check();
        lock.lock();
      }
    }
    t.join();
    if (error) std::rethrow_exception(error);
  }
  /// With the GIL held: raises the recorded exception (if any).
  void rethrow() {
    if (!stopped() || type_ == nullptr) return;
    PyErr_Restore(type_, value_, trace_);
    type_ = value_ = trace_ = nullptr;
    throw py::error_already_set();
  }

 private:
  void check() {
    if (stopped()) return;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Fetch(&type_, &value_, &trace_);
      flag_.store(SIGINT);
    }
  }
  std::atomic<int> flag_{0};
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* trace_ = nullptr;
};

// hydroarc.campaign's engine: the spec loaded and checked as by `hydroarc
// campaign` (loadCampaignSpec with the --set overrides, planCampaign), then
// either the CLI's directory run (lock, journal, resume, one published
// directory) or, without `out`, the items in memory on `threads` threads.
// Returns {"header", "rows" (the row lines of runs.csv, in item order, or
// None when out is given: read DIR/runs.csv), "spec_toml", "published"}.
py::dict campaignRun(const std::string& spec_path, const std::optional<std::string>& out,
                     unsigned threads, const std::vector<std::string>& sets, bool resume,
                     bool quiet) {
  std::optional<CampaignPlan> plan_store;
  {
    py::gil_scoped_release release;  // the bases load and validate in C++ only
    plan_store.emplace(planCampaign(loadCampaignSpec(spec_path, sets)));
  }
  const CampaignPlan& plan = *plan_store;
  py::dict result;
  result["header"] = runsCsvHeader(plan);
  result["spec_toml"] = plan.spec_toml;
  SignalCheck signal;
  const py::object sys = py::module_::import("sys");
  if (out) {
    CampaignOptions opt;
    opt.out_dir = *out;
    opt.threads = threads;
    opt.resume = resume;
    opt.quiet = quiet;
    opt.program = programLine();
    opt.stop = signal.token();
    opt.resume_hint = "the same call with resume=True finishes it";
    // The engine's run and ending (as `hydroarc campaign`), its lines printed
    // to sys.stdout and sys.stderr (a notebook shows those, not file
    // descriptors 1 and 2).
    std::optional<CampaignRun> run;
    CampaignEnd end;
    {
      py::gil_scoped_release release;
      const auto t0 = std::chrono::steady_clock::now();
      run.emplace(plan, opt);
      if (const std::string notice = run->startNotice(); !notice.empty()) {
        py::gil_scoped_acquire gil;  // said before the runs, as the CLI says it
        py::print(notice, py::arg("end") = "", py::arg("file") = sys.attr("stderr"));
      }
      unsigned ran = 0;
      if (!run->alreadyPublished()) {
        signal.runChecking(
            [&] { ran = runStudy(plan, *run, opt.stop, threads, run->pendingCount()); });
      }
      end = endCampaign(*run, plan, opt, t0, describeThreads(threads, run->pendingCount(), ran));
    }
    if (!quiet && !end.out.empty()) py::print(end.out, py::arg("end") = "");
    if (!end.err.empty())
      py::print(end.err, py::arg("end") = "", py::arg("file") = sys.attr("stderr"));
    if (!end.published) {
      signal.rethrow();  // KeyboardInterrupt, after the lines saying how to resume
      // Items left without a stop (never expected): the engine's words, one line.
      throw std::runtime_error(end.err.substr(0, end.err.find_last_not_of('\n') + 1));
    }
    if (signal.stopped()) {  // Ctrl-C after the last run: published, then raised
      py::print("hydroarc.campaign: interrupted after the last run; the campaign is published in",
                *out, py::arg("file") = sys.attr("stderr"));
      signal.rethrow();
    }
    result["rows"] = py::none();
    result["published"] = true;
    return result;
  }
  checkCampaignFits(plan, {});
  std::vector<std::string> rows;  // the DataFrame's rows, as runs.csv's lines
  {
    py::gil_scoped_release release;
    try {
      signal.runChecking([&] { rows = campaignRows(plan, threads, signal.token()); });
    } catch (const Interrupted&) {
      // Ctrl-C: raised below as the KeyboardInterrupt it was; nothing kept.
    }
  }
  signal.rethrow();
  py::list lines;
  for (const std::string& r : rows) lines.append(py::str(r));
  result["rows"] = lines;
  result["published"] = false;
  return result;
}

}  // namespace

void bindCampaign(py::module_& mod) {
  mod.def("_campaign", &campaignRun, py::arg("spec"), py::arg("out"), py::arg("threads"),
          py::arg("set"), py::arg("resume"), py::arg("quiet"),
          "Engine of hydroarc.campaign (use that): runs a campaign spec; returns the runs.csv "
          "header, the row lines (in memory) or None (published in out), and the resolved spec");
}

}  // namespace hydroarc::python
