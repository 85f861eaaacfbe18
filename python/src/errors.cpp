#include "python/src/errors.h"

#include "lib/io/input_error.h"

namespace py = pybind11;

namespace shotdyn::python {
namespace {

PyObject* input_error_type = nullptr;  // shotdyn.InputError; the module keeps it alive

void SetInputError(const BadInput& e) {
  py::object type = py::reinterpret_borrow<py::object>(input_error_type);
  py::object instance = type(e.message);
  instance.attr("file") = e.file;
  instance.attr("key") = e.key;
  instance.attr("line") = e.line;
  instance.attr("expectation") = e.expectation;
  PyErr_SetObject(input_error_type, instance.ptr());
}

}  // namespace

void RegisterErrors(py::module_& m) {
  input_error_type = PyErr_NewExceptionWithDoc(
      "shotdyn._shotdyn.InputError",
      "Bad case input. str(e) is the message `shotdyn run` prints; e.file, e.key (dotted case key), "
      "e.line (0 when unknown) and e.expectation are its parts.",
      PyExc_ValueError, nullptr);
  if (input_error_type == nullptr) throw py::error_already_set();
  m.add_object("InputError", py::handle(input_error_type));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      SetInputError({e.what(), e.file(), e.key(), e.line(), e.expectation()});
    } catch (const BadInput& e) {
      SetInputError(e);
    }
  });
}

}  // namespace shotdyn::python
