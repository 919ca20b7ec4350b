#include "arrays.hpp"

#include <stdexcept>
#include <utility>

namespace nurbsub::python {

namespace {

// What an output array is made from: one block of memory with its layout and whatever keeps it
// alive (owned storage, or a reference to the Python object that owns it).
struct Exporter {
  std::shared_ptr<void> storage;
  py::object owner;
  void* data = nullptr;
  std::string format;
  py::ssize_t itemsize = 0;
  std::vector<py::ssize_t> shape;
  bool writable = false;
};

std::vector<py::ssize_t> c_strides(const std::vector<py::ssize_t>& shape, py::ssize_t itemsize) {
  std::vector<py::ssize_t> s(shape.size());
  py::ssize_t step = itemsize;
  for (std::size_t k = shape.size(); k-- > 0;) {
    s[k] = step;
    step *= shape[k];
  }
  return s;
}

py::object as_numpy(Exporter e) {
  return py::module_::import("numpy").attr("asarray")(py::cast(std::move(e)));
}

template <class T>
InArray<T> request(py::object arr, const std::string& what, int ndim, const char* kind) {
  py::buffer_info info = py::buffer(arr).request();
  if (ndim >= 0 && info.ndim != ndim)
    throw py::value_error(what + ": expected a " + std::to_string(ndim) + "-dimensional array of " +
                          kind + ", got " + std::to_string(info.ndim) + " dimension(s)");
  if (info.itemsize != py::ssize_t(sizeof(T)))
    throw py::value_error(what + ": unexpected item size " + std::to_string(info.itemsize));
  InArray<T> r;
  r.data = static_cast<const T*>(info.ptr);
  r.shape = info.shape;
  r.array = std::move(arr);
  return r;
}

}  // namespace

InArray<double> in_float64(py::handle obj, const std::string& what, int ndim) {
  py::module_ np = py::module_::import("numpy");
  py::object arr;
  int given_ndim = -1;
  try {
    given_ndim = np.attr("ndim")(obj).cast<int>();
    py::object raw = np.attr("asarray")(obj);
    if (std::string(py::str(raw.attr("dtype").attr("kind"))) == "c")
      throw py::type_error(what + ": complex numbers are not accepted (got an array of dtype " +
                           std::string(py::str(raw.attr("dtype"))) + ")");
    arr = np.attr("ascontiguousarray")(raw, py::arg("dtype") = np.attr("float64"));
  } catch (py::error_already_set& e) {
    throw py::value_error(what + ": not convertible to an array of numbers (" + std::string(e.what()) + ")");
  }
  if (given_ndim == 0)
    arr = arr.attr("reshape")(py::make_tuple());  // ascontiguousarray makes 0-d arrays 1-d
  return request<double>(arr, what, ndim, "numbers");
}

InArray<std::int64_t> in_int64(py::handle obj, const std::string& what, int ndim) {
  py::module_ np = py::module_::import("numpy");
  py::object raw = np.attr("asarray")(obj);
  const std::string kind = py::str(raw.attr("dtype").attr("kind"));
  // An empty list has dtype float64: accept it as an empty index array.
  const bool empty = py::int_(raw.attr("size")).cast<py::ssize_t>() == 0;
  if (kind == "c")
    throw py::type_error(what + ": complex numbers are not accepted (got an array of dtype " +
                         std::string(py::str(raw.attr("dtype"))) + ")");
  if (kind != "i" && kind != "u" && !empty)
    throw py::value_error(what + ": expected integer indices, got an array of dtype " +
                          std::string(py::str(raw.attr("dtype"))));
  py::object arr = np.attr("ascontiguousarray")(raw, py::arg("dtype") = np.attr("int64"));
  return request<std::int64_t>(arr, what, ndim, "integers");
}

std::vector<double> to_vector(py::handle obj, const std::string& what) {
  InArray<double> a = in_float64(obj, what, 1);
  return {a.data, a.data + a.size()};
}

py::object view_array(py::object owner, const double* data, std::vector<py::ssize_t> shape,
                      bool writable) {
  Exporter e;
  e.owner = std::move(owner);
  e.data = const_cast<double*>(data);
  e.format = py::format_descriptor<double>::format();
  e.itemsize = sizeof(double);
  e.shape = std::move(shape);
  e.writable = writable;
  return as_numpy(std::move(e));
}

py::object shared_array(std::shared_ptr<void> keep, const double* data,
                        std::vector<py::ssize_t> shape, bool writable) {
  Exporter e;
  e.storage = std::move(keep);
  e.data = const_cast<double*>(data);
  e.format = py::format_descriptor<double>::format();
  e.itemsize = sizeof(double);
  e.shape = std::move(shape);
  e.writable = writable;
  return as_numpy(std::move(e));
}

namespace {
template <class T>
py::object owned(std::vector<T>&& storage, std::vector<py::ssize_t> shape) {
  auto keep = std::make_shared<std::vector<T>>(std::move(storage));
  Exporter e;
  e.data = keep->data();
  e.storage = keep;
  e.format = py::format_descriptor<T>::format();
  e.itemsize = sizeof(T);
  e.shape = std::move(shape);
  e.writable = true;
  return as_numpy(std::move(e));
}
}  // namespace

py::object owned_array(std::vector<double>&& storage, std::vector<py::ssize_t> shape) {
  return owned(std::move(storage), std::move(shape));
}
py::object owned_array(std::vector<std::int64_t>&& storage, std::vector<py::ssize_t> shape) {
  return owned(std::move(storage), std::move(shape));
}

void bind_arrays(py::module_& m) {
  py::class_<Exporter>(m, "_ArrayOwner", py::buffer_protocol(),
                       "Keeps the memory of an array returned by nurbsub alive (internal).")
      .def_buffer([](Exporter& e) {
        return py::buffer_info(e.data, e.itemsize, e.format, py::ssize_t(e.shape.size()), e.shape,
                               c_strides(e.shape, e.itemsize), !e.writable);
      });
}

}  // namespace nurbsub::python
