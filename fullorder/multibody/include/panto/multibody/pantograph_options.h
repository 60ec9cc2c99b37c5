// The options of the pantograph models, and their case-file keys (section `pantograph`).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "panto/core/aero.h"
#include "panto/core/keys.h"

namespace panto {

struct ArticulatedOptions {
  // Working point: the strip's height above the roof at which the static uplift is
  // pantograph.static_uplift_n (the wire's unloaded height); the lifting torque's preload is
  // found from it.
  double working_height_m = 2.9;
  double base_pivot_height_m = 0.45;                      // O above the roof
  double lower_arm_length_m = 1.6;                        // O-K
  double upper_arm_length_m = 1.9;                        // K-H
  double upper_arm_lever_m = 0.3;                         // K-P, behind the knuckle
  std::vector<double> lower_rod_anchor_m = {0.35, 0.35};  // G (x, y) from the roof under O
  std::vector<double> upper_rod_pivot_m = {-0.25,
                                           0.10};  // Q on the lower arm (along, across) from K
  std::vector<double> bracket_rod_point_m = {-0.15, -0.10};  // B on the bracket, from H
  std::vector<double> bracket_centre_m = {0.0, 0.10};        // bracket's centre of mass, from H
  double strip_offset_m = 0.20;    // strips above H with the head springs unloaded
  double design_angle_deg = 35.0;  // lower-arm angle at which the rods are sized: the
                                   // head stands above O and the bracket is level
  std::vector<double> masses_kg = {16.0, 9.0, 2.0, 1.0, 4.0, 3.5};  // lower arm, upper arm,
                                                                    // lower rod, upper rod,
                                                                    // bracket, strips
  double bracket_inertia_kgm2 = 0.15;
  std::vector<double> diameters_m = {0.08, 0.06, 0.03, 0.025};  // the four bars, for drag
  // Cross-flow drag coefficient of a bar's section: round tubes at Re = 3-5e5 (60-80 mm at
  // 100 m/s) are near the drag crisis, where C_d falls from 1.2 to about 0.3.
  double drag_coefficient = 0.5;
  // Strip theory on the bars; off when run.aero_model = none (no wind loads at all).
  bool bar_drag = true;
  double head_spring_n_per_m = 10000.0;  // both head springs together
  double head_damping_ns_per_m = 10.0;
  double lifting_stiffness_nm_per_rad = 200.0;  // rate of the lifting torque about its preload
  double pivot_damping_nms_per_rad = 150.0;
  double gravity_mps2 = 9.81;

  bool IsValid(std::string* error) const;
};

void BindKeys(KeySchema& schema, const std::string& prefix, ArticulatedOptions* options);

enum class PantographModelKind { kLumped, kArticulated };
const EnumNames<PantographModelKind>& PantographModelNames();

struct PantographOptions {
  PantographModelKind model = PantographModelKind::kLumped;
  // lumped: the chain, top (strip) first.
  std::vector<double> masses_kg = {7.12, 6.0, 5.8};                  // top (strip) first, each > 0
  std::vector<double> stiffnesses_n_per_m = {9430.0, 14100.0, 0.1};  // to the body below, >= 0
  std::vector<double> dampings_ns_per_m = {0.0, 0.0, 70.0};          // to the body below, >= 0
  double static_uplift_n = 70.0;                                     // F0, N
  int uplift_body = 2;  // body F0 acts on, 0-based from the top
  // The chain body that carries each aerodynamic body (AeroBody order), or -1 for none.
  std::array<int, kNumAeroBodies> aero_body = {0, 0, 1};
  // articulated: the linkage (static_uplift_n above is its uplift at the working height).
  ArticulatedOptions articulated;

  bool IsValid(std::string* error) const;
};

void BindKeys(KeySchema& schema, PantographOptions* options);

}  // namespace panto
