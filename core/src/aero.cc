#include "panto/core/aero.h"

namespace panto {

const EnumNames<AeroBody>& AeroBodyNames() {
  static const EnumNames<AeroBody> names = {{AeroBody::kStripSupport, "strip_support"},
                                            {AeroBody::kBracket, "bracket"},
                                            {AeroBody::kArms, "arms"}};
  return names;
}

}  // namespace panto
