#include "python/src/interruptible_run.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "models/output/case_run.h"
#include "models/shot/shot_model.h"
#include "python/src/errors.h"
#include "python/src/model_binding.h"
#include "solvers/case_refusal.h"
#include "solvers/solver_factory.h"

namespace py = pybind11;

namespace shotdyn::python {

std::string RunInterruptibly(const CaseData& c, const std::string& output_dir) {
  const auto wall_start = std::chrono::steady_clock::now();
  CaseSpec spec = c.input.spec;
  std::atomic<bool> stop{false};
  spec.solver.interrupt = &stop;
  const std::unique_ptr<ShotModel> model = BuildModel(spec);
  if (const std::string refusal = CaseSolverRefusal(spec, *model); !refusal.empty())
    throw BadInput{refusal, spec.source, "run.solver", 0, refusal.substr(refusal.find("cannot take"))};
  const auto solver = CreateSolver(spec.run.solver, spec.solver);

  CaseRunOptions options;
  options.output_dir = output_dir;
  options.case_text = c.input.text;
  options.wall_start = wall_start;

  CaseRun run;
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool finished = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        run = RunCase(spec, *model, *solver, options);
      } catch (...) {
        failure = std::current_exception();
      }
      const std::lock_guard lock(mutex);
      finished = true;
      finished_cv.notify_one();
    });
    std::unique_lock lock(mutex);
    while (!finished_cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; })) {
      lock.unlock();
      {
        const py::gil_scoped_acquire acquire;
        // Runs the Python signal handlers (main thread only); SIGINT's raises KeyboardInterrupt.
        if (PyErr_CheckSignals() != 0) {
          PyErr_Clear();  // the run reports the stop instead: status "interrupted", outputs kept
          stop = true;
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (failure) std::rethrow_exception(failure);
  return run.summary_json;
}

}  // namespace shotdyn::python
