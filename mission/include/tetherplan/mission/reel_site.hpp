// Where the reel stands on Earth, and the reel frame's relation to WGS84.
//
// The reel frame (docs/architecture.md): x east, y up, z north at heading 0.  A heading turns it
// about the vertical: `heading_deg` is the compass direction (clockwise from north) of its +z
// axis, so at 90 +z points east and +x south.  Positions go to latitude, longitude and height
// through GeographicLib's LocalCartesian (an exact ellipsoidal east-north-up frame at the reel),
// not a flat-earth formula.
//
// Heights: the reel's altitude is its height above mean sea level; LocalCartesian takes it as the
// origin's height, and every other height is the reel's plus the local "up" offset.  Over a 45 m
// tether, treating the AMSL height as the ellipsoidal one moves a converted point by well under a
// millimetre (the radius of curvature changes by the geoid's 40 m or so in 6.4e6 m), and the
// relative altitudes that MAVLink missions carry do not depend on it at all.
#pragma once

#include <memory>
#include <string>

#include "tetherplan/model/kinematics.hpp"

namespace tetherplan::mission {

using model::Vec3;

struct ReelSite {
  double latitude_deg = 0.0;   // [-90, 90]
  double longitude_deg = 0.0;  // [-180, 180]
  double altitude_m = 0.0;     // AMSL, [-500, 9000]
  double heading_deg = 0.0;    // direction of the reel frame's +z, clockwise from north; any finite value

  // Empty when valid, else the field, its value and its limit.
  std::string Validate() const;
};

struct Geodetic {
  double latitude_deg = 0.0, longitude_deg = 0.0;  // longitude in [-180, 180)
  double altitude_m = 0.0;                         // AMSL, as the reel's
};

// The reel frame of one site and WGS84, both ways.  Cheap to copy; thread-safe (const).
class SiteFrame {
 public:
  // Throws Error(kUsage) if the site is not valid.
  explicit SiteFrame(const ReelSite& site);
  ~SiteFrame();
  SiteFrame(const SiteFrame&);
  SiteFrame& operator=(const SiteFrame&);

  Geodetic ToGeodetic(const Vec3& reel) const;
  Vec3 ToReel(const Geodetic& point) const;
  const ReelSite& site() const { return site_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ReelSite site_;
};

}  // namespace tetherplan::mission
