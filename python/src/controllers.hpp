// The controllers as Python sees them: one class per controller kind, built for either rotor
// frame (frame="plus" | "x"). In C++ the frame is the controllers' mixer template parameter
// (PlusRotorMixer, LayoutRotorMixer with x_layout; vehicle/rotor_mixer.hpp), so each Python class
// holds one of the two C++ types; visit() hands the concrete one to generic code (step, simulate,
// monte_carlo), which is then compiled for both.
#pragma once

#include "common.hpp"

#include <utility>
#include <variant>

namespace quadctl_py {

/// A controller kind for both frames: Plus (the "+" closed-form mixer) or X (the layout mixer
/// built with x_layout of the controller's parameters).
template <class Plus, class X>
class FramedController {
 public:
  using PlusType = Plus;
  using XType = X;
  using Config = typename Plus::Config;

  explicit FramedController(Plus c) : c_(std::move(c)) {}
  explicit FramedController(X c) : c_(std::move(c)) {}

  quadctl::QuadrotorFrame frame() const noexcept {
    return std::holds_alternative<X>(c_) ? quadctl::QuadrotorFrame::kX
                                         : quadctl::QuadrotorFrame::kPlus;
  }

  /// f(the concrete controller); f must return the same type for both.
  template <class F>
  decltype(auto) visit(F&& f) {
    if (X* x = std::get_if<X>(&c_)) return f(*x);
    return f(*std::get_if<Plus>(&c_));
  }
  template <class F>
  decltype(auto) visit(F&& f) const {
    if (const X* x = std::get_if<X>(&c_)) return f(*x);
    return f(*std::get_if<Plus>(&c_));
  }

 private:
  std::variant<Plus, X> c_;
};

using LayoutMixer = quadctl::LayoutRotorMixer<double>;

using StateTransformationPy =
    FramedController<quadctl::StateTransformationControllerd,
                     quadctl::StateTransformationController<double, LayoutMixer>>;
using SmallAnglePdPy = FramedController<quadctl::SmallAnglePdControllerd,
                                        quadctl::SmallAnglePdController<double, LayoutMixer>>;
using StateTransformationSo3Py =
    FramedController<quadctl::StateTransformationSo3Controllerd,
                     quadctl::StateTransformationSo3Controller<double, LayoutMixer>>;
using GeometricPy = FramedController<quadctl::GeometricControllerd,
                                     quadctl::GeometricController<double, LayoutMixer>>;

/// The frame's name as the CLI spells it ("plus", "x").
inline const char* frame_name(quadctl::QuadrotorFrame f) { return quadctl::to_string(f); }

/// A QuadrotorFrame from a QuadrotorFrame, its name ("plus", "x", any case) or its value;
/// ValueError naming `what` for anything else.
inline quadctl::QuadrotorFrame frame_from(py::handle v, const std::string& what) {
  const quadctl::QuadrotorFrame f = enum_from_python<quadctl::QuadrotorFrame>(v, what);
  if (f != quadctl::QuadrotorFrame::kPlus && f != quadctl::QuadrotorFrame::kX) {
    throw py::value_error(what + ": " + py::repr(v).cast<std::string>() +
                          " is not a QuadrotorFrame (PLUS or X)");
  }
  return f;
}

}  // namespace quadctl_py
