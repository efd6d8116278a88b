// Shared helpers of the quadctl Python module: argument conversion with errors that name the
// argument, the ConfigurationError raised for a failed validate(), the StatusFlag IntFlag, and
// `Struct`, which binds a plain C++ struct field by field (one line per field) with keyword
// construction, in-place nested access, to_dict(), repr, ==, copy and pickling.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <quadctl/quadctl.hpp>

#include <array>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace quadctl_py {

namespace py = pybind11;

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;
using Quaternion = Eigen::Quaternion<double>;

// ---------------------------------------------------------------------------------------------
// Module-wide objects (created in bind_core.cpp).
// ---------------------------------------------------------------------------------------------

/// quadctl.ConfigurationError (a ValueError subclass with .owner, .field, .problem).
py::handle configuration_error_type();
/// quadctl.StatusFlag (an enum.IntFlag).
py::handle status_flag_type();

/// The StatusFlag of a status.
inline py::object status_flags(quadctl::Status s) { return status_flag_type()(s.bits()); }
/// A Status from its bits (bits that name no flag are dropped).
inline quadctl::Status status_from_bits(std::uint32_t bits) {
  quadctl::Status s;
  for (const quadctl::StatusFlag f : quadctl::kAllStatusFlags) {
    if ((bits & static_cast<std::uint32_t>(f)) != 0u) s.set(f);
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Errors.
// ---------------------------------------------------------------------------------------------

/// The Python type name of an object ("int", "numpy.ndarray", ...).
std::string type_name(py::handle obj);

/// Raises ConfigurationError "<owner>.<field>: <problem> (got <value>)"; the value is looked up
/// along the field's path on `self` when it can be (self may be empty).
[[noreturn]] void raise_configuration_error(const std::string& owner, const quadctl::Validation& v,
                                            py::handle self);

/// Raises ConfigurationError when `v` failed.
inline void check_valid(const quadctl::Validation& v, const std::string& owner,
                        py::handle self = py::handle()) {
  if (!v.ok) raise_configuration_error(owner, v, self);
}

// ---------------------------------------------------------------------------------------------
// Arrays.
// ---------------------------------------------------------------------------------------------

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// `obj` as a C-contiguous float64 array; TypeError naming `what` when it is not numeric.
DoubleArray as_double_array(py::handle obj, const std::string& what, const std::string& expected);
/// "(2, 3)".
std::string shape_string(const py::array& a);

/// A fixed-size vector from any sequence of N numbers; ValueError/TypeError naming `what`.
template <int N>
Vec<N> to_vec(py::handle obj, const std::string& what) {
  const std::string expected = std::to_string(N) + " numbers";
  const DoubleArray a = as_double_array(obj, what, expected);
  if (a.ndim() != 1 || a.shape(0) != N) {
    throw py::value_error(what + ": expected shape (" + std::to_string(N) + ",) (" + expected +
                          "), got shape " + shape_string(a));
  }
  Vec<N> v;
  for (int i = 0; i < N; ++i) v(i) = a.at(i);
  return v;
}

/// A quaternion from (w, x, y, z).
inline Quaternion to_quaternion(py::handle obj, const std::string& what) {
  const Vec<4> q = to_vec<4>(obj, what + " (w, x, y, z)");
  return Quaternion(q(0), q(1), q(2), q(3));
}
inline py::array_t<double> quaternion_array(const Quaternion& q) {
  py::array_t<double> a(4);
  double* p = a.mutable_data();
  p[0] = q.w();
  p[1] = q.x();
  p[2] = q.y();
  p[3] = q.z();
  return a;
}

// ---------------------------------------------------------------------------------------------
// Struct binding.
// ---------------------------------------------------------------------------------------------

/// What Struct<T> knows about the fields of T (one registry per type).
template <class T>
struct Fields {
  struct Field {
    std::string name;
    std::function<void(T&, py::handle)> set;        ///< converts, then assigns
    std::function<py::object(const T&)> to_python;  ///< a copy (a nested struct: a dict)
    std::function<std::string(const T&)> repr;      ///< for __repr__
    std::function<bool(const T&, const T&)> equal;  ///< for __eq__
    std::function<void(T&, py::handle, const std::string&)> set_in;  ///< with a path for errors
  };
  std::string name;
  std::vector<Field> fields;

  static Fields& get() {
    static Fields* f = new Fields();  // never destroyed: outlives the interpreter's teardown
    return *f;
  }
};

template <class M>
struct is_eigen_vector : std::false_type {};
template <int N>
struct is_eigen_vector<Vec<N>> : std::true_type {};

template <class M>
struct is_std_array : std::false_type {};
template <class E, std::size_t N>
struct is_std_array<std::array<E, N>> : std::true_type {};

template <class T>
void apply_kwargs(T& t, py::handle mapping, const std::string& path);
template <class T>
py::dict to_dict(const T& t);
template <class T>
std::string struct_repr(const T& t);
template <class T>
bool struct_equal(const T& a, const T& b);

/// The members of a py::enum_ type, for string lookup.
template <class E>
E enum_from_python(py::handle v, const std::string& what) {
  if (py::isinstance<E>(v)) return v.cast<E>();
  if (py::isinstance<py::str>(v)) {
    std::string key = v.cast<std::string>();
    for (char& c : key) {
      c = (c == '-' || c == ' ') ? '_'
                                 : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    const py::dict members = py::type::of<E>().attr("__members__");
    if (members.contains(key)) return members[py::str(key)].cast<E>();
    std::string names;
    for (const auto& item : members) {
      if (!names.empty()) names += ", ";
      names += py::str(item.first).cast<std::string>();
    }
    throw py::value_error(what + ": '" + v.cast<std::string>() + "' is not one of " + names);
  }
  if (PyLong_Check(v.ptr()) && !PyBool_Check(v.ptr())) {
    // An integer is taken as the enumerator's value; validate() rejects an unknown one.
    return static_cast<E>(v.cast<long long>());
  }
  throw py::type_error(what + ": expected " +
                       py::type::of<E>().attr("__name__").template cast<std::string>() +
                       " or its name as a string, got " + type_name(v));
}

/// Converts a Python value to a field of type M; errors name `what`.
template <class M>
M from_python(py::handle v, const std::string& what) {
  if constexpr (std::is_same_v<M, bool>) {
    if (!PyBool_Check(v.ptr()) && type_name(v) != "numpy.bool_")
      throw py::type_error(what + ": expected a bool, got " + type_name(v));
    return v.cast<bool>();
  } else if constexpr (std::is_enum_v<M>) {
    return enum_from_python<M>(v, what);
  } else if constexpr (std::is_integral_v<M>) {
    if (PyBool_Check(v.ptr()) || PyFloat_Check(v.ptr()) || !PyNumber_Check(v.ptr()))
      throw py::type_error(what + ": expected an integer, got " + type_name(v));
    try {
      return v.cast<M>();
    } catch (const py::cast_error&) {
      throw py::value_error(what + ": " + py::repr(v).cast<std::string>() +
                            " is out of range for this integer field");
    }
  } else if constexpr (std::is_floating_point_v<M>) {
    if (PyBool_Check(v.ptr()) || !PyNumber_Check(v.ptr()) || PyComplex_Check(v.ptr()))
      throw py::type_error(what + ": expected a number, got " + type_name(v));
    try {
      return v.cast<M>();
    } catch (const py::cast_error&) {
      throw py::type_error(what + ": expected a real number, got " + type_name(v));
    }
  } else if constexpr (is_eigen_vector<M>::value) {
    return to_vec<M::RowsAtCompileTime>(v, what);
  } else if constexpr (std::is_same_v<M, Quaternion>) {
    return to_quaternion(v, what);
  } else if constexpr (std::is_same_v<M, quadctl::Status>) {
    return status_from_bits(from_python<std::uint32_t>(v, what));
  } else if constexpr (is_std_array<M>::value) {
    using E = typename M::value_type;
    if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v))
      throw py::type_error(what + ": expected a sequence of " +
                           std::to_string(std::tuple_size_v<M>) + " items, got " + type_name(v));
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
    if (seq.size() != std::tuple_size_v<M>)
      throw py::value_error(what + ": expected " + std::to_string(std::tuple_size_v<M>) +
                            " items, got " + std::to_string(seq.size()));
    M out{};
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = from_python<E>(seq[i], what + "[" + std::to_string(i) + "]");
    }
    return out;
  } else {
    // A struct bound with Struct<M>: an instance, or a dict of its fields (the rest default).
    if (py::isinstance<M>(v)) return v.cast<M>();
    if (py::isinstance<py::dict>(v)) {
      M m{};
      apply_kwargs(m, v, what);
      return m;
    }
    throw py::type_error(what + ": expected " + Fields<M>::get().name +
                         " or a dict of its fields, got " + type_name(v));
  }
}

/// A field as a plain Python value (a copy; a nested struct as a dict, a Status as StatusFlag).
template <class M>
py::object to_python(const M& m) {
  if constexpr (std::is_same_v<M, Quaternion>) {
    return quaternion_array(m);
  } else if constexpr (std::is_same_v<M, quadctl::Status>) {
    return status_flags(m);
  } else if constexpr (is_eigen_vector<M>::value) {
    return py::cast(M(m));
  } else if constexpr (is_std_array<M>::value) {
    py::list l;
    for (const auto& e : m) l.append(to_python(e));
    return std::move(l);
  } else if constexpr (std::is_arithmetic_v<M> || std::is_enum_v<M>) {
    return py::cast(m);
  } else {
    return to_dict(m);
  }
}

template <class M>
std::string repr_of(const M& m) {
  if constexpr (std::is_same_v<M, Quaternion> || is_eigen_vector<M>::value) {
    return py::repr(to_python(m).attr("tolist")()).template cast<std::string>();
  } else if constexpr (std::is_enum_v<M> || std::is_same_v<M, quadctl::Status>) {
    return py::str(to_python(m)).template cast<std::string>();
  } else if constexpr (is_std_array<M>::value) {
    std::string s = "[";
    for (std::size_t i = 0; i < m.size(); ++i) s += (i > 0 ? ", " : "") + repr_of(m[i]);
    return s + "]";
  } else if constexpr (std::is_arithmetic_v<M>) {
    return py::repr(py::cast(m)).template cast<std::string>();
  } else {
    return struct_repr(m);
  }
}

template <class M>
bool equal_of(const M& a, const M& b) {
  if constexpr (std::is_same_v<M, Quaternion>) {
    return a.coeffs() == b.coeffs();
  } else if constexpr (is_eigen_vector<M>::value) {
    return a == b;
  } else if constexpr (is_std_array<M>::value) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!equal_of(a[i], b[i])) return false;
    }
    return true;
  } else if constexpr (std::is_arithmetic_v<M> || std::is_enum_v<M> ||
                       std::is_same_v<M, quadctl::Status>) {
    return a == b;
  } else {
    return struct_equal(a, b);
  }
}

template <class T>
void apply_kwargs(T& t, py::handle mapping, const std::string& path) {
  const Fields<T>& info = Fields<T>::get();
  for (const auto& item : py::reinterpret_borrow<py::dict>(mapping)) {
    const std::string key = py::str(item.first).cast<std::string>();
    bool found = false;
    for (const auto& f : info.fields) {
      if (f.name == key) {
        f.set_in(t, item.second, path + "." + key);
        found = true;
        break;
      }
    }
    if (!found) {
      std::string names;
      for (const auto& f : info.fields) names += (names.empty() ? "" : ", ") + f.name;
      throw py::type_error(path + ": unexpected keyword argument '" + key + "' (" + info.name +
                           " has: " + names + ")");
    }
  }
}

template <class T>
py::dict to_dict(const T& t) {
  py::dict d;
  for (const auto& f : Fields<T>::get().fields) d[py::str(f.name)] = f.to_python(t);
  return d;
}

template <class T>
std::string struct_repr(const T& t) {
  const Fields<T>& info = Fields<T>::get();
  std::string s = info.name + "(";
  for (std::size_t i = 0; i < info.fields.size(); ++i) {
    if (i > 0) s += ", ";
    s += info.fields[i].name + "=" + info.fields[i].repr(t);
  }
  return s + ")";
}

template <class T>
bool struct_equal(const T& a, const T& b) {
  for (const auto& f : Fields<T>::get().fields) {
    if (!f.equal(a, b)) return false;
  }
  return true;
}

/// Binds a plain struct: `Struct<T>(m, "Name", "doc").field("x", &T::x, "doc")...finish()`.
/// Every field is a read-write property (an Eigen vector or a nested struct is returned as a
/// view into this object, so `config.gains.k1 = 3` and `circle.center[2] = 1` work in place);
/// a value of the wrong type or shape raises TypeError/ValueError naming `Name.field`.
/// finish() adds `Name(**fields)` (every field a keyword, the rest default; a nested struct may
/// be given as a dict), `_fields`, to_dict(), copy(), __copy__/__deepcopy__, ==, repr and pickle.
template <class T>
class Struct {
 public:
  Struct(py::handle scope, const char* name, const char* doc) : cls_(scope, name, doc) {
    Fields<T>::get().name = name;
  }

  template <class M>
  Struct& field(const char* name, M T::*member, const char* doc) {
    Fields<T>& info = Fields<T>::get();
    const std::string qualified = info.name + "." + name;
    typename Fields<T>::Field f;
    f.name = name;
    f.set_in = [member](T& t, py::handle v, const std::string& what) {
      t.*member = from_python<M>(v, what);
    };
    f.set = [member, qualified](T& t, py::handle v) { t.*member = from_python<M>(v, qualified); };
    f.to_python = [member](const T& t) { return to_python(t.*member); };
    f.repr = [member](const T& t) { return repr_of(t.*member); };
    f.equal = [member](const T& a, const T& b) { return equal_of(a.*member, b.*member); };
    info.fields.push_back(f);
    py::cpp_function setter([set = f.set](T& t, py::handle v) { set(t, v); });
    if constexpr (is_std_array<M>::value) {
      // A list of copies (assign the whole list to change it).
      cls_.def_property(name, py::cpp_function([member](const T& t) {
                          py::list l;
                          for (const auto& e : t.*member) l.append(py::cast(e));
                          return l;
                        }),
                        setter, doc);
    } else if constexpr (std::is_same_v<M, Quaternion> || std::is_same_v<M, quadctl::Status>) {
      // No view possible: a copy (assign the whole value to change it).
      cls_.def_property(name,
                        py::cpp_function([member](const T& t) { return to_python(t.*member); }),
                        setter, doc);
    } else if constexpr (std::is_arithmetic_v<M> || std::is_enum_v<M>) {
      cls_.def_property(name, py::cpp_function([member](const T& t) { return t.*member; }), setter,
                        doc);
    } else {
      cls_.def_property(name,
                        py::cpp_function([member](T& t) -> M& { return t.*member; },
                                         py::return_value_policy::reference_internal),
                        setter, doc);
    }
    return *this;
  }

  py::class_<T>& finish() {
    const std::string name = Fields<T>::get().name;
    py::list names;
    for (const auto& f : Fields<T>::get().fields) names.append(f.name);
    cls_.def(py::init([name](py::kwargs kw) {
      T t{};
      apply_kwargs(t, kw, name);
      return t;
    }));
    cls_.attr("_fields") = py::tuple(names);
    cls_.def("to_dict", &to_dict<T>, "Every field as a plain value (nested structs as dicts).");
    cls_.def(
        "copy", [](const T& t) { return T(t); }, "An independent copy.");
    cls_.def("__copy__", [](const T& t) { return T(t); });
    cls_.def(
        "__deepcopy__", [](const T& t, py::handle) { return T(t); }, py::arg("memo"));
    cls_.def("__repr__", &struct_repr<T>);
    cls_.def(
        "__eq__",
        [](const T& a, py::handle b) {
          return py::isinstance<T>(b) && struct_equal(a, b.cast<const T&>());
        },
        py::is_operator());
    cls_.def(py::pickle([](const T& t) { return to_dict(t); },
                        [name](const py::dict& d) {
                          T t{};
                          apply_kwargs(t, d, name);
                          return t;
                        }));
    return cls_;
  }

  py::class_<T>& cls() { return cls_; }

 private:
  py::class_<T> cls_;
};

// ---------------------------------------------------------------------------------------------
// States and references from Python values.
// ---------------------------------------------------------------------------------------------

/// States from the flat layouts of their to_array() (12, 13 and 12 values).
quadctl::EulerStated euler_state_from_flat(const double* p);
quadctl::VehicleStated vehicle_state_from_flat(const double* p);
quadctl::RigidBodyStated rigid_body_state_from_flat(const double* p);

/// The Euler state form from an EulerState or 12 numbers (position, velocity, euler, euler_rate).
quadctl::EulerStated euler_state_from(py::handle obj, const std::string& what);
/// An EulerState, VehicleState or RigidBodyState, or an array of 12 (Euler form) or 13 (vehicle
/// state: position, velocity, quaternion w x y z, body rate) numbers, in the Euler form; a vehicle
/// state that cannot be converted raises ValueError.
quadctl::EulerStated any_state_to_euler(py::handle obj, const std::string& what);
/// A TrajectorySample, or 3 (position), 4 (position, yaw) or 18 numbers (position, velocity,
/// acceleration, jerk, snap, yaw, yaw_rate, yaw_acceleration).
quadctl::TrajectorySampled reference_from(py::handle obj, const std::string& what);

// ---------------------------------------------------------------------------------------------
// Binding entry points (one per translation unit).
// ---------------------------------------------------------------------------------------------

void bind_core(py::module_& m);
void bind_types(py::module_& m);
void bind_control(py::module_& m);
void bind_simulate(py::module_& m);

}  // namespace quadctl_py
