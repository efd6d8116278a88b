/// @file
/// Umbrella header: everything quadctl offers.
///
/// quadctl implements "Position Control of a Quadrotor Using State Transformation
/// Technique": backstepping altitude, position and attitude control where the reference
/// roll and pitch come from an exact state transformation, and the small-angle PD baseline;
/// beside them a geometric SE(3) controller, the vehicle state as estimators give it (ENU/FLU
/// and NED/FRD), rotor layouts, the rigid-body plant, RK4, trajectories and a closed-loop
/// simulator. The folders are the architecture (arrows point down the list):
/// core → geometry → vehicle → model → integration, trajectory → control → simulation; paper/
/// holds what only the reproduction needs (eq. (3)'s plant, the SAA baseline, the paper's
/// scenarios).
#pragma once

#include "quadctl/core/fast_trig.hpp"
#include "quadctl/core/math.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/core/type_traits.hpp"
#include "quadctl/core/validation.hpp"

#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/frames.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/geometry/vehicle_state.hpp"

#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/rotor_allocation.hpp"
#include "quadctl/vehicle/rotor_layout.hpp"
#include "quadctl/vehicle/rotor_map.hpp"
#include "quadctl/vehicle/rotor_mixer.hpp"
#include "quadctl/vehicle/thrust_curve.hpp"

#include "quadctl/model/euler_drift.hpp"
#include "quadctl/model/plant_concept.hpp"
#include "quadctl/model/rigid_body_model.hpp"
#include "quadctl/vehicle/plant_input.hpp"

#include "quadctl/integration/rk4.hpp"

#include "quadctl/trajectory/ascending_circle.hpp"
#include "quadctl/trajectory/hover.hpp"
#include "quadctl/trajectory/lissajous.hpp"
#include "quadctl/trajectory/trajectory_concept.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"

#include "quadctl/control/attitude/attitude_command.hpp"
#include "quadctl/control/attitude/euler_backstepping.hpp"
#include "quadctl/control/attitude/geometric_so3.hpp"
#include "quadctl/control/backstepping_step.hpp"
#include "quadctl/control/cascade_controller.hpp"
#include "quadctl/control/command_filter.hpp"
#include "quadctl/control/control_output.hpp"
#include "quadctl/control/controller_concepts.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/estimation/angular_disturbance_observer.hpp"
#include "quadctl/control/estimation/force_estimator.hpp"
#include "quadctl/control/flatness.hpp"
#include "quadctl/control/geometric_controller.hpp"
#include "quadctl/control/output/setpoints.hpp"
#include "quadctl/control/position/position_command.hpp"
#include "quadctl/control/position/state_transformation_law.hpp"
#include "quadctl/control/reference_attitude.hpp"
#include "quadctl/control/vehicle_state_input.hpp"

#include "quadctl/simulation/closed_loop.hpp"
#include "quadctl/simulation/faults.hpp"
#include "quadctl/simulation/firmware_output.hpp"
#include "quadctl/simulation/tracking_metrics.hpp"

#include "quadctl/paper/paper_model.hpp"
#include "quadctl/paper/scenarios.hpp"
#include "quadctl/paper/small_angle_law.hpp"
