// Every implementation of the Controller, Plant and Trajectory contracts through the conformance
// suites of tests/conformance/, one line each.
//
// Steady-RMS bounds of the controllers (circle720 on the rigid body, t ≥ 10 s), measured with
// the default configurations:
//   state transformation + Euler backstepping   0.72 µm (double), 1.53 µm (float)
//   state transformation + geometric SO(3)      0.62 µm (double), 1.43 µm (float)
//   geometric SE(3)                             0.62 µm (double), 1.40 µm (float)
//   SAA PD + Euler backstepping                 1.589 mm (double), 1.588 mm (float)
// The first three track exactly up to the zero-order hold, and float adds its rounding (the
// position resolution is 2.4e-7 m at |P| ≈ 2 m): bound 10 µm, 6.5x the worst figure. The SAA's
// error is structural (cos φ cos θ taken as 1, angles linear in the acceleration) and the same
// in float and double to 0.1 %: bound 2.5 mm, 1.6x. The bounds reject broken laws, measured by
// patching a copy of the headers: position feedback zeroed (feed-forward only) 9.6–9.7 m; sign
// of the position error flipped 0.6–1.1 km (the vehicle flies off); horizontal acceleration
// feed-forward dropped 76–119 mm; position gains 1e-6 (k3 = k4, k_p = k_d; they must stay
// positive to validate) 0.45 m (state transformation, the backstepping's −e3 term remains)
// to 9.7 m; and, by configuration, the naive zero reference-angle derivatives (kNone) 7.9 mm.
// On the X frame (LayoutRotorMixer with x_layout, flown on an X plant) the figures are those of
// the "+" to rounding: the wrench is the same, only the rotors that give it differ.

#include "conformance/controller_conformance.hpp"
#include "conformance/plant_conformance.hpp"
#include "conformance/trajectory_conformance.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/control/geometric_controller.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/paper/paper_model.hpp>
#include <quadctl/paper/small_angle_law.hpp>
#include <quadctl/trajectory/ascending_circle.hpp>
#include <quadctl/trajectory/hover.hpp>
#include <quadctl/trajectory/lissajous.hpp>
#include <quadctl/vehicle/rotor_layout.hpp>
#include <quadctl/vehicle/rotor_mixer.hpp>

namespace {

/// A circle with every field non-zero: off-centre, climbing, turning its yaw from 2.5 rad
/// (through ±π).
template <class S>
quadctl::AscendingCircle<S> circle() {
  auto c = quadctl::AscendingCircle<S>::from_degrees(S(720), S(20), S(1.5), S(0.1), S(0.3));
  c.initial_yaw = S(2.5);
  c.center = quadctl::Vector3<S>(S(1), S(-2), S(0.5));
  return c;
}

template <class S>
quadctl::Hover<S> hover() {
  quadctl::Hover<S> h;
  h.position = quadctl::Vector3<S>(S(1), S(2), S(3));
  h.yaw = S(0.4);
  return h;
}

/// A 3-D Lissajous curve with a sinusoidal yaw.
template <class S>
quadctl::Lissajous<S> lissajous() {
  quadctl::Lissajous<S> l;
  l.center = quadctl::Vector3<S>(S(0.5), S(-1), S(2));
  l.amplitude = quadctl::Vector3<S>(S(2), S(1.5), S(0.5));
  l.frequency = quadctl::Vector3<S>(S(0.8), S(1.3), S(0.5));
  l.phase = quadctl::Vector3<S>(S(0), S(0.7), S(1.1));
  l.yaw_offset = S(0.3);
  l.yaw_amplitude = S(0.8);
  l.yaw_frequency = S(0.6);
  return l;
}

using StControllerd = quadctl::StateTransformationController<double>;
using StControllerf = quadctl::StateTransformationController<float>;
using SaaControllerd = quadctl::SmallAnglePdController<double>;
using SaaControllerf = quadctl::SmallAnglePdController<float>;
using StSo3Controllerd = quadctl::StateTransformationSo3Controller<double>;
using StSo3Controllerf = quadctl::StateTransformationSo3Controller<float>;
using GeometricControllerd = quadctl::GeometricController<double>;
using GeometricControllerf = quadctl::GeometricController<float>;

/// A controller of the X frame: its mixer built from x_layout, its closed loop flown on an X
/// plant (SimulationConfig::rotor_frame).
template <class C, class S>
struct XFrameCase {
  using Controller = C;
  using Scalar = S;
  static C make(const quadctl::QuadrotorParameters<S>& p) {
    return C(p, typename C::Config{}, quadctl::x_layout(p));
  }
  static double steady_rms_bound() { return 1e-5; }
  static quadctl::QuadrotorFrame rotor_frame() { return quadctl::QuadrotorFrame::kX; }
};
using StXCased =
    XFrameCase<quadctl::StateTransformationController<double, quadctl::LayoutRotorMixer<double>>,
               double>;
using StXCasef =
    XFrameCase<quadctl::StateTransformationController<float, quadctl::LayoutRotorMixer<float>>,
               float>;
using GeometricXCased =
    XFrameCase<quadctl::GeometricController<double, quadctl::LayoutRotorMixer<double>>, double>;

}  // namespace

QUADCTL_CONTROLLER_CONFORMANCE(StateTransformationDouble, StControllerd, 1e-5);
QUADCTL_CONTROLLER_CONFORMANCE(StateTransformationFloat, StControllerf, 1e-5);
QUADCTL_CONTROLLER_CONFORMANCE(SmallAnglePdDouble, SaaControllerd, 2.5e-3);
QUADCTL_CONTROLLER_CONFORMANCE(SmallAnglePdFloat, SaaControllerf, 2.5e-3);
QUADCTL_CONTROLLER_CONFORMANCE(StateTransformationSo3Double, StSo3Controllerd, 1e-5);
QUADCTL_CONTROLLER_CONFORMANCE(StateTransformationSo3Float, StSo3Controllerf, 1e-5);
QUADCTL_CONTROLLER_CONFORMANCE(GeometricDouble, GeometricControllerd, 1e-5);
QUADCTL_CONTROLLER_CONFORMANCE(GeometricFloat, GeometricControllerf, 1e-5);
QUADCTL_CONTROLLER_CONFORMANCE_CASE(StateTransformationXFrameDouble, StXCased);
QUADCTL_CONTROLLER_CONFORMANCE_CASE(StateTransformationXFrameFloat, StXCasef);
QUADCTL_CONTROLLER_CONFORMANCE_CASE(GeometricXFrameDouble, GeometricXCased);

QUADCTL_PLANT_CONFORMANCE(RigidBodyDouble, quadctl::RigidBodyModel<double>);
QUADCTL_PLANT_CONFORMANCE(RigidBodyFloat, quadctl::RigidBodyModel<float>);
QUADCTL_PLANT_CONFORMANCE(PaperModelDouble, quadctl::PaperModel<double>);
QUADCTL_PLANT_CONFORMANCE(PaperModelFloat, quadctl::PaperModel<float>);

QUADCTL_TRAJECTORY_CONFORMANCE(AscendingCircleDouble, quadctl::AscendingCircle<double>,
                               circle<double>);
QUADCTL_TRAJECTORY_CONFORMANCE(AscendingCircleFloat, quadctl::AscendingCircle<float>,
                               circle<float>);
QUADCTL_TRAJECTORY_CONFORMANCE(HoverDouble, quadctl::Hover<double>, hover<double>);
QUADCTL_TRAJECTORY_CONFORMANCE(HoverFloat, quadctl::Hover<float>, hover<float>);
QUADCTL_TRAJECTORY_CONFORMANCE(LissajousDouble, quadctl::Lissajous<double>, lissajous<double>);
QUADCTL_TRAJECTORY_CONFORMANCE(LissajousFloat, quadctl::Lissajous<float>, lissajous<float>);
