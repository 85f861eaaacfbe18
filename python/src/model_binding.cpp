#include "python/src/model_binding.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/output/case_run.h"
#include "models/output/recorder.h"
#include "models/output/run_summary.h"
#include "python/src/errors.h"
#include "solvers/common/solver_support.h"

namespace py = pybind11;

namespace shotdyn::python {
namespace {

using Vector = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Matrix = Vector;  // two-dimensional
using solver_support::OdeForm;

class Model {
 public:
  explicit Model(std::shared_ptr<CaseData> c) : case_(std::move(c)), model_(BuildModel(case_->input.spec)) {
    ode_refusal_ = solver_support::OdeFormRefusal(*model_, "an ODE integrator");
    if (ode_refusal_.empty()) ode_ = std::make_unique<OdeForm>(*model_, "an ODE integrator");
  }

  [[nodiscard]] int Size() const { return model_->Size(); }
  [[nodiscard]] const ShotModel& Get() const { return *model_; }
  [[nodiscard]] const std::string& OdeRefusal() const { return ode_refusal_; }

  [[nodiscard]] py::tuple InitialState(double t0) const {
    Vector y0(Size()), yp0(Size());
    model_->InitialState(t0, Span(y0), Span(yp0));
    return py::make_tuple(y0, yp0);
  }

  [[nodiscard]] Vector Residual(double t, const Vector& y, const Vector& yp) const {
    Vector r(Size());
    Check(model_->Residual(t, In(y, "y"), In(yp, "yp"), Span(r)), "residual", t);
    return r;
  }

  [[nodiscard]] Vector JacobianValues(double t, const Vector& y, const Vector& yp, double cj) const {
    Vector values(model_->JacobianPattern().NonZeros());
    Check(model_->Jacobian(t, In(y, "y"), In(yp, "yp"), cj, Span(values)), "Jacobian", t);
    return values;
  }

  [[nodiscard]] Vector OdeRhs(double t, const Vector& y) const {
    Vector ydot(Size());
    Check(Ode().Rhs(t, In(y, "y"), Span(ydot)), "ODE right-hand side", t);
    return ydot;
  }

  [[nodiscard]] Vector OdeJacobianValues(double t, const Vector& y) const {
    Vector values(model_->JacobianPattern().NonZeros());
    Check(Ode().Jacobian(t, In(y, "y"), Span(values)), "ODE Jacobian", t);
    return values;
  }

  /// summary.json's `launch` block for a trajectory y(t) (columns of `ys`, scipy's layout
  /// (size, len(times))), from the same Recorder a run uses: outputs at `times`, the shot exit
  /// interpolated between the two outputs around it. y' from `yps`, else the ODE form.
  [[nodiscard]] std::string Launch(const std::vector<double>& times, const Matrix& ys, const py::object& yps) const {
    CheckTrajectory(ys, times.size(), "ys");
    std::optional<Matrix> yp_matrix;
    if (!yps.is_none()) {
      yp_matrix = yps.cast<Matrix>();
      CheckTrajectory(*yp_matrix, times.size(), "yps");
    }
    const CaseSpec& spec = case_->input.spec;
    RecorderOptions ro;  // no paths: everything in memory
    ro.history_nodes = CaseHistoryNodes(spec, *model_);
    ro.stop_at_shot_exit = spec.run.stop_at_shot_exit;
    ro.after_exit_s = spec.run.after_exit_s;
    Recorder recorder(*model_, ro);
    const auto n = static_cast<size_t>(Size());
    std::vector<double> y(n), yp(n);
    for (size_t k = 0; k < times.size() && !recorder.Done(); ++k) {
      for (size_t i = 0; i < n; ++i) y[i] = ys.at(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k));
      if (yp_matrix)
        for (size_t i = 0; i < n; ++i) yp[i] = yp_matrix->at(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k));
      else if (ode_)
        Check(ode_->Rhs(times[k], y, yp), "ODE right-hand side", times[k]);
      else
        std::fill(yp.begin(), yp.end(), 0.0);
      recorder.Observe(times[k], y, yp);
    }
    recorder.Close();
    return LaunchSummaryJson(*model_, recorder.Results());
  }

  [[nodiscard]] py::object RateDiagonal() const {
    Vector d(Size());
    if (!model_->RateDiagonal(Span(d))) return py::none();
    return d;
  }

 private:
  [[nodiscard]] const OdeForm& Ode() const {
    if (!ode_) throw std::invalid_argument("this model has no ODE form: " + ode_refusal_);
    return *ode_;
  }
  static std::span<double> Span(Vector& v) { return {v.mutable_data(), static_cast<size_t>(v.size())}; }
  [[nodiscard]] std::span<const double> In(const Vector& v, const char* name) const {
    if (v.ndim() != 1 || v.size() != Size())
      throw std::invalid_argument(std::string(name) + ": expected a vector of length " + std::to_string(Size()) +
                                  " (the model's size), got shape (" + ShapeText(v) + ")");
    return {v.data(), static_cast<size_t>(v.size())};
  }
  void CheckTrajectory(const Matrix& m, size_t count, const char* name) const {
    if (m.ndim() != 2 || m.shape(0) != Size() || m.shape(1) != static_cast<py::ssize_t>(count))
      throw std::invalid_argument(std::string(name) + ": expected an array of shape (size, len(times)) = (" +
                                  std::to_string(Size()) + ", " + std::to_string(count) + "), scipy's layout");
  }
  template <class A>
  static std::string ShapeText(const A& v) {
    std::string s;
    for (py::ssize_t i = 0; i < v.ndim(); ++i) s += (i ? ", " : "") + std::to_string(v.shape(i));
    return s;
  }
  static void Check(EvalStatus status, const char* what, double t) {
    if (status == EvalStatus::kOk) return;
    throw std::runtime_error(std::string("the model's ") + what + " could not be evaluated at t = " +
                             std::to_string(t) + " s (" +
                             (status == EvalStatus::kRecoverable ? "recoverable: a solver would cut the step"
                                                                 : "fatal") +
                             ")");
  }

  std::shared_ptr<CaseData> case_;  // the spec the model was built from
  std::unique_ptr<ShotModel> model_;
  std::string ode_refusal_;
  std::unique_ptr<OdeForm> ode_;
};

const char* KindName(ComponentKind k) {
  switch (k) {
    case ComponentKind::kPosition: return "position";
    case ComponentKind::kVelocity: return "velocity";
    case ComponentKind::kOrientation: return "orientation";
    case ComponentKind::kAngularVelocity: return "angular_velocity";
    case ComponentKind::kMultiplier: return "multiplier";
    case ComponentKind::kEnergy: return "energy";
  }
  return "?";
}

py::array_t<std::int64_t> IndexArray(std::span<const CscPattern::Index> values) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

}  // namespace

std::unique_ptr<ShotModel> BuildModel(const CaseSpec& spec) {
  try {
    return std::make_unique<ShotModel>(spec);
  } catch (const std::invalid_argument& e) {  // a check the reader cannot make: bad input too
    throw BadInput{spec.source + ": " + e.what(), spec.source, "", 0, e.what()};
  }
}

py::object MakeModel(std::shared_ptr<CaseData> c) { return py::cast(Model(std::move(c))); }

void RegisterModel(py::module_& m) {
  py::class_<Model>(m, "Model", "The assembled DAE F(t, y, y') = 0 of a case (see shotdyn.Model).")
      .def_property_readonly("size", &Model::Size)
      .def_property_readonly("nonzeros", [](const Model& s) { return s.Get().JacobianPattern().NonZeros(); })
      .def_property_readonly("node_count", [](const Model& s) { return s.Get().NodeCount(); })
      .def_property_readonly("kinds",
                             [](const Model& s) {
                               std::vector<std::string> kinds;
                               for (ComponentKind k : s.Get().Kinds()) kinds.emplace_back(KindName(k));
                               return kinds;
                             })
      .def_property_readonly("differential",
                             [](const Model& s) {
                               py::array_t<bool> d(s.Size());
                               for (int i = 0; i < s.Size(); ++i) d.mutable_at(i) = !s.Get().IsAlgebraic(i);
                               return d;
                             })
      .def("component_name", [](const Model& s, int i) {
        if (i < 0 || i >= s.Size()) throw py::index_error("component index " + std::to_string(i) + " out of range");
        return s.Get().ComponentName(i);
      })
      .def("initial_state", &Model::InitialState, py::arg("t0") = 0.0)
      .def("residual", &Model::Residual, py::arg("t"), py::arg("y"), py::arg("yp"))
      .def("jacobian_values", &Model::JacobianValues, py::arg("t"), py::arg("y"), py::arg("yp"), py::arg("cj"))
      .def_property_readonly("jacobian_indptr",
                             [](const Model& s) { return IndexArray(s.Get().JacobianPattern().ColumnPointers()); })
      .def_property_readonly("jacobian_indices",
                             [](const Model& s) { return IndexArray(s.Get().JacobianPattern().RowIndices()); })
      .def("rate_diagonal", &Model::RateDiagonal)
      .def("launch", &Model::Launch, py::arg("times"), py::arg("ys"), py::arg("yps") = py::none())
      .def_property_readonly("ode_refusal", &Model::OdeRefusal)
      .def("ode_rhs", &Model::OdeRhs, py::arg("t"), py::arg("y"))
      .def("ode_jacobian_values", &Model::OdeJacobianValues, py::arg("t"), py::arg("y"));
}

}  // namespace shotdyn::python
