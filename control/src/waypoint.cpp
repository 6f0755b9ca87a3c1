#include "tetherplan/control/waypoint.hpp"

#include <cstring>

namespace tetherplan::control {

ChainReel ReelOf(const std::vector<TetherContact>& chain) {
  ChainReel r;
  for (const TetherContact& c : chain) {
    r.wrapped_m += (c.at - r.reel).norm();
    r.reel = c.at;
  }
  return r;
}

const char* ToString(Primitive p) { return p == Primitive::kPosition ? "position" : "velocity"; }

bool ParsePrimitive(const char* text, Primitive* out) {
  if (std::strcmp(text, "position") == 0)
    *out = Primitive::kPosition;
  else if (std::strcmp(text, "velocity") == 0)
    *out = Primitive::kVelocity;
  else
    return false;
  return true;
}

const char* ToString(ControllerKind k) {
  switch (k) {
    case ControllerKind::kComposite:
      return "composite";
    case ControllerKind::kPosition:
      return "position";
    case ControllerKind::kVelocity:
      return "velocity";
  }
  return "composite";
}

bool ParseControllerKind(const char* text, ControllerKind* out) {
  if (std::strcmp(text, "composite") == 0)
    *out = ControllerKind::kComposite;
  else if (std::strcmp(text, "position") == 0)
    *out = ControllerKind::kPosition;
  else if (std::strcmp(text, "velocity") == 0)
    *out = ControllerKind::kVelocity;
  else
    return false;
  return true;
}

}  // namespace tetherplan::control
