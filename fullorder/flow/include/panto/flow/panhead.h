// The panhead's 2D section in the streamwise-vertical plane: two contact strips with their
// supports, one behind the other, and the bracket below them, above the car roof.
//
// Coordinates: x along the train from nose to tail (the relative air flows towards +x), x = 0
// midway between the strips; y up, y = 0 on the roof. Each body is a rectangle whose top
// corners may be cut by a chamfer (the strip's rounded crown), so every section is convex.
// The forces per unit span of the 2D flow times the spanwise widths here give newtons.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "panto/core/keys.h"
#include "panto/flow/flow_solver.h"
#include "panto/flow/mesh.h"
#include "panto/flow/mesh_motion.h"

namespace panto::flow {

// One body's section: a rectangle of width (streamwise) and height, its top corners chamfered.
struct BodySection {
  double width_m = 0.06;
  double height_m = 0.05;
  double chamfer_m = 0.0;  // < min(width/2, height)
};

struct PanheadGeometry {
  BodySection strip{0.06, 0.05, 0.012};  // contact strip on its support
  double strip_spacing_m = 0.40;         // centre to centre, streamwise
  double strip_base_m = 1.45;            // bottom of the supports above the roof
  BodySection bracket{0.10, 0.06, 0.0};  // the bracket (panhead frame) below the strips
  double bracket_gap_m = 0.08;           // from the supports' bottom down to the bracket's top
  double bracket_offset_m = 0.0;         // bracket centre from the midpoint, along x
  double strip_span_m = 1.2;             // spanwise width of each strip with its support
  double bracket_span_m = 0.8;           // spanwise width of the bracket

  bool IsValid(std::string* error) const;
  // Corners, counter-clockwise, of the front strip (upstream), the rear strip and the bracket.
  std::vector<Vec2> FrontStrip() const;
  std::vector<Vec2> RearStrip() const;
  std::vector<Vec2> Bracket() const;
};

// The keys panhead.* (a parameter set in data/geometry/, `panhead: {include: panhead_default}`).
void BindKeys(KeySchema& schema, PanheadGeometry* geometry);

// The mesh's boundary groups of the panhead, and which aerodynamic body each belongs to.
inline constexpr const char* kFrontStripGroup = "strip_front";
inline constexpr const char* kRearStripGroup = "strip_rear";
inline constexpr const char* kBracketGroup = "bracket";
inline constexpr const char* kRoofGroup = "roof";

// Whether `mesh` has the panhead's boundary groups (a generated panhead, or a user's .msh with
// the same names).
bool HasPanheadGroups(const Mesh& mesh);

// The bodies of the panhead's mesh motion, in this order: strip_support (both strips, which
// move together on the head), bracket, roof (the car body's vertical motion).
enum PanheadBody { kStripSupportBody = 0, kBracketBody = 1, kRoofBody = 2 };
inline constexpr int kNumPanheadBodies = 3;
const EnumNames<int>& PanheadBodyNames();  // "strip_support", "bracket", "roof"
// The body's index by name, -1 if none.
int FindPanheadBody(const std::string& name);
std::vector<MovingBody> PanheadMovingBodies(double rigid_radius_m);
// The wall groups of each body.
std::vector<std::string> PanheadBodyGroups(int body);

// Drag (along +x, with the relative air) and lift (up) in newtons.
struct PanheadForces {
  Vec2 strip_support{0, 0};  // both strips with their supports: (drag, lift)
  Vec2 bracket{0, 0};
  Vec2 panhead() const { return strip_support + bracket; }
};
// The forces of the solver's last evaluation: per unit span times the spanwise widths.
PanheadForces PanheadForcesOf(const FlowSolver& solver, const PanheadGeometry& geometry);

}  // namespace panto::flow
