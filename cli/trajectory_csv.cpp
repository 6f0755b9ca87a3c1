#include "trajectory_csv.hpp"

#include "output.hpp"

namespace tetherplan::cli {

std::string TrajectoryCsv(const std::vector<control::FlightRecord>& records) {
  std::string out =
      "trial,t,x,y,z,x_sensed,y_sensed,z_sensed,length,elevation,azimuth,mode,waypoint,"
      "length_rate_cmd,elevation_rate_cmd,azimuth_rate_cmd\n";
  std::size_t rows = 0;
  for (const auto& r : records) rows += r.samples.size();
  out.reserve(out.size() + rows * 140);
  for (std::size_t t = 0; t < records.size(); ++t) {
    const std::string trial = std::to_string(t);
    for (const auto& s : records[t].samples) {
      out += trial;
      const double values[] = {s.t_s,
                               s.position.x(),
                               s.position.y(),
                               s.position.z(),
                               s.sensed_position.x(),
                               s.sensed_position.y(),
                               s.sensed_position.z(),
                               s.tether.length,
                               s.tether.elevation,
                               s.tether.azimuth};
      for (double v : values) {
        out += ',';
        out += Fixed(v, 6);
      }
      out += ',';
      out += control::ToString(s.mode);
      out += ',';
      out += std::to_string(s.waypoint);
      for (double v : {s.command.length, s.command.elevation, s.command.azimuth}) {
        out += ',';
        out += Fixed(v, 6);
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace tetherplan::cli
