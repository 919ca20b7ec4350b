#pragma once
// numpy arrays in and out through the buffer protocol (PEP 3118) and numpy's Python API, not
// pybind11's numpy.h: Debian 12's pybind11 (2.10) reads numpy's C descriptor structs with the
// numpy 1.x layout, which numpy 2 changed (its dtype.itemsize() reads 0 there), whereas the
// buffer protocol is the same for every numpy. Inputs: C-contiguous float64 (numpy converts
// anything else, copying only then). Outputs: arrays over memory a C++ object owns, without a
// copy; the array keeps its owner alive (array.base -> memoryview -> exporter -> owner).
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace nurbsub::python {

namespace py = pybind11;

// A read-only input: `array` keeps the (possibly converted) data alive.
template <class T>
struct InArray {
  py::object array;
  const T* data = nullptr;
  std::vector<py::ssize_t> shape;
  py::ssize_t size() const {
    py::ssize_t n = 1;
    for (auto s : shape) n *= s;
    return n;
  }
};

// `obj` as a C-contiguous float64 array of `ndim` dimensions (any if ndim < 0). Throws
// ValueError naming `what` when it cannot be converted or has another number of dimensions,
// TypeError for complex numbers (never cast to real).
InArray<double> in_float64(py::handle obj, const std::string& what, int ndim);
// The same for integer data (int64); floats and booleans are refused, not truncated.
InArray<std::int64_t> in_int64(py::handle obj, const std::string& what, int ndim);
// A float64 array's values as a vector (a 1-D input: knots, intervals, weights).
std::vector<double> to_vector(py::handle obj, const std::string& what);

// A numpy array over `count` doubles at `data` with this shape (C order), kept alive by `owner`
// (the Python object that owns the memory); writable or not.
py::object view_array(py::object owner, const double* data, std::vector<py::ssize_t> shape,
                      bool writable);
// A numpy array that takes over `storage` (moved into its owner: no copy).
py::object owned_array(std::vector<double>&& storage, std::vector<py::ssize_t> shape);
py::object owned_array(std::vector<std::int64_t>&& storage, std::vector<py::ssize_t> shape);
// A numpy array over memory that `keep` owns (e.g. a mesh's points), read-only or writable.
py::object shared_array(std::shared_ptr<void> keep, const double* data,
                        std::vector<py::ssize_t> shape, bool writable);

// Registers the exporter class the arrays above are made from.
void bind_arrays(py::module_& m);

}  // namespace nurbsub::python
