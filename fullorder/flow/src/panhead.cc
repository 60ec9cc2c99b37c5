#include "panto/flow/panhead.h"

#include <algorithm>

namespace panto::flow {
namespace {

std::vector<Vec2> Section(const BodySection& s, double centre_x, double base_y) {
  const double x0 = centre_x - 0.5 * s.width_m, x1 = centre_x + 0.5 * s.width_m;
  const double y0 = base_y, y1 = base_y + s.height_m, c = s.chamfer_m;
  if (c <= 0) return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return {{x0, y0}, {x1, y0}, {x1, y1 - c}, {x1 - c, y1}, {x0 + c, y1}, {x0, y1 - c}};
}

bool SectionValid(const BodySection& s, const std::string& name, std::string* error) {
  if (!(s.width_m > 0 && s.height_m > 0)) {
    *error = "panhead." + name + ": width and height must be > 0";
    return false;
  }
  if (!(s.chamfer_m >= 0 && s.chamfer_m < std::min(0.5 * s.width_m, s.height_m))) {
    *error = "panhead." + name + ".chamfer_m = " + FormatReal(s.chamfer_m) +
             ": must be >= 0 and below half the width and the height";
    return false;
  }
  return true;
}

void BindSection(KeySchema& schema, BodySection* s, const std::string& name,
                 const std::string& what) {
  const std::string p = "panhead." + name + ".";
  schema.Real(p + "width_m", &s->width_m, "m", Range::Positive(), what + ": streamwise width");
  schema.Real(p + "height_m", &s->height_m, "m", Range::Positive(), what + ": height");
  schema.Real(p + "chamfer_m", &s->chamfer_m, "m", Range::NonNegative(),
              what + ": chamfer cut from each top corner (0 = square)");
}

}  // namespace

bool PanheadGeometry::IsValid(std::string* error) const {
  if (!SectionValid(strip, "strip", error) || !SectionValid(bracket, "bracket", error))
    return false;
  if (strip_spacing_m <= strip.width_m) {
    *error = "panhead.strip_spacing_m = " + FormatReal(strip_spacing_m) +
             ": the strips overlap (spacing must exceed the strip width " +
             FormatReal(strip.width_m) + " m)";
    return false;
  }
  if (bracket_gap_m <= 0 || strip_base_m - bracket_gap_m - bracket.height_m <= 0) {
    *error = "panhead: the bracket (gap " + FormatReal(bracket_gap_m) + " m, height " +
             FormatReal(bracket.height_m) + " m) must lie between the strips (base " +
             FormatReal(strip_base_m) + " m) and the roof";
    return false;
  }
  if (!(strip_span_m > 0 && bracket_span_m > 0)) {
    *error = "panhead: strip_span_m and bracket_span_m must be > 0";
    return false;
  }
  return true;
}

std::vector<Vec2> PanheadGeometry::FrontStrip() const {
  return Section(strip, -0.5 * strip_spacing_m, strip_base_m);
}
std::vector<Vec2> PanheadGeometry::RearStrip() const {
  return Section(strip, 0.5 * strip_spacing_m, strip_base_m);
}
std::vector<Vec2> PanheadGeometry::Bracket() const {
  return Section(bracket, bracket_offset_m, strip_base_m - bracket_gap_m - bracket.height_m);
}

void BindKeys(KeySchema& schema, PanheadGeometry* g) {
  schema.Section("panhead",
                 "The panhead's 2D section for the flow solver: strips with supports and the "
                 "bracket, their spanwise widths (parameter sets in data/geometry/)",
                 "geometry");
  BindSection(schema, &g->strip, "strip", "each contact strip with its support");
  schema.Real("panhead.strip_spacing_m", &g->strip_spacing_m, "m", Range::Positive(),
              "streamwise distance between the strips' centres");
  schema.Real("panhead.strip_base_m", &g->strip_base_m, "m", Range::Positive(),
              "height of the supports' bottom above the car roof");
  BindSection(schema, &g->bracket, "bracket", "the bracket");
  schema.Real("panhead.bracket_gap_m", &g->bracket_gap_m, "m", Range::Positive(),
              "vertical gap from the supports' bottom down to the bracket's top");
  schema.Real("panhead.bracket_offset_m", &g->bracket_offset_m, "m", Range::Any(),
              "streamwise offset of the bracket's centre from the midpoint between the strips");
  schema.Real("panhead.strip_span_m", &g->strip_span_m, "m", Range::Positive(),
              "spanwise width of each strip with its support (force per span times this)");
  schema.Real("panhead.bracket_span_m", &g->bracket_span_m, "m", Range::Positive(),
              "spanwise width of the bracket");
}

bool HasPanheadGroups(const Mesh& mesh) {
  for (const char* g : {kFrontStripGroup, kRearStripGroup, kBracketGroup, kRoofGroup})
    if (mesh.FindGroup(g) < 0) return false;
  return true;
}

const EnumNames<int>& PanheadBodyNames() {
  static const EnumNames<int> names = {
      {kStripSupportBody, "strip_support"}, {kBracketBody, "bracket"}, {kRoofBody, "roof"}};
  return names;
}

int FindPanheadBody(const std::string& name) {
  for (const auto& [index, text] : PanheadBodyNames())
    if (text == name) return index;
  return -1;
}

std::vector<std::string> PanheadBodyGroups(int body) {
  switch (body) {
    case kStripSupportBody:
      return {kFrontStripGroup, kRearStripGroup};
    case kBracketBody:
      return {kBracketGroup};
    default:
      return {kRoofGroup};
  }
}

std::vector<MovingBody> PanheadMovingBodies(double rigid_radius_m) {
  std::vector<MovingBody> bodies;
  for (int b = 0; b < kNumPanheadBodies; ++b)
    bodies.push_back({NameOf(PanheadBodyNames(), b), PanheadBodyGroups(b), rigid_radius_m});
  return bodies;
}

PanheadForces PanheadForcesOf(const FlowSolver& solver, const PanheadGeometry& g) {
  PanheadForces f;
  f.strip_support =
      (solver.Force(kFrontStripGroup).total() + solver.Force(kRearStripGroup).total()) *
      g.strip_span_m;
  f.bracket = solver.Force(kBracketGroup).total() * g.bracket_span_m;
  return f;
}

}  // namespace panto::flow
