#include "tetherplan/mission/reel_site.hpp"

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <sstream>

#include "tetherplan/model/error.hpp"

namespace tetherplan::mission {

std::string ReelSite::Validate() const {
  std::ostringstream os;
  os.precision(10);
  if (!(std::isfinite(latitude_deg) && latitude_deg >= -90.0 && latitude_deg <= 90.0))
    os << "--reel-lat " << latitude_deg << " must be within [-90, 90] degrees";
  else if (!(std::isfinite(longitude_deg) && longitude_deg >= -180.0 && longitude_deg <= 180.0))
    os << "--reel-lon " << longitude_deg << " must be within [-180, 180] degrees";
  else if (!(std::isfinite(altitude_m) && altitude_m >= -500.0 && altitude_m <= 9000.0))
    os << "--reel-alt " << altitude_m << " m must be within [-500, 9000] m AMSL";
  else if (!(std::isfinite(heading_deg) && std::abs(heading_deg) <= 3600.0))
    os << "--reel-heading-deg " << heading_deg << " must be a finite angle within [-3600, 3600] degrees";
  return os.str();
}

struct SiteFrame::Impl {
  GeographicLib::LocalCartesian enu;
  double sin_h = 0.0, cos_h = 1.0;
};

SiteFrame::SiteFrame(const ReelSite& site) : site_(site) {
  const std::string why = site.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, why);
  impl_ = std::make_unique<Impl>();
  impl_->enu.Reset(site.latitude_deg, site.longitude_deg, site.altitude_m);
  const double h = site.heading_deg * M_PI / 180.0;
  impl_->sin_h = std::sin(h);
  impl_->cos_h = std::cos(h);
}

SiteFrame::~SiteFrame() = default;
SiteFrame::SiteFrame(const SiteFrame& other) : impl_(std::make_unique<Impl>(*other.impl_)), site_(other.site_) {}
SiteFrame& SiteFrame::operator=(const SiteFrame& other) {
  if (this != &other) {
    impl_ = std::make_unique<Impl>(*other.impl_);
    site_ = other.site_;
  }
  return *this;
}

Geodetic SiteFrame::ToGeodetic(const Vec3& p) const {
  // +z at bearing h, +x at bearing h + 90 deg: east = x cos h + z sin h, north = z cos h - x sin h.
  const double east = p.x() * impl_->cos_h + p.z() * impl_->sin_h;
  const double north = p.z() * impl_->cos_h - p.x() * impl_->sin_h;
  Geodetic g;
  impl_->enu.Reverse(east, north, p.y(), g.latitude_deg, g.longitude_deg, g.altitude_m);
  return g;
}

Vec3 SiteFrame::ToReel(const Geodetic& g) const {
  double east = 0.0, north = 0.0, up = 0.0;
  impl_->enu.Forward(g.latitude_deg, g.longitude_deg, g.altitude_m, east, north, up);
  return {east * impl_->cos_h - north * impl_->sin_h, up, east * impl_->sin_h + north * impl_->cos_h};
}

}  // namespace tetherplan::mission
