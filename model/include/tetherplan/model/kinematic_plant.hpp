// The kinematic plant: a Fotokite-style airframe stabilised on a taut tether (Lupashin &
// D'Andrea 2013, the paper's platform) whose tether coordinates each follow their commanded rate
// through a first-order lag under rate and acceleration limits, with hard stops at the length
// limits, the ground and short of the vertical (docs/model.md).
//
// With contact edges (issue 22) the tether may wrap round them: the state is then the last
// segment's tether coordinates about its virtual reel (the last contact), the UAV the reel's
// point plus Eq. 1 of that state, and the chain is followed every physics step (WrappedTether:
// wraps, unwraps, frictionless contacts sliding along their edges).  On each change of the
// virtual reel the state is re-expressed about the new one with the UAV's position and velocity
// unchanged.  The encoder reads the whole chain's length, the angle sensor the last segment.
#pragma once

#include <cstdint>

#include "tetherplan/model/ou_process.hpp"
#include "tetherplan/model/plant.hpp"
#include "tetherplan/model/tether_chain.hpp"

namespace tetherplan::model {

class KinematicPlant final : public Plant {
 public:
  // Throws tetherplan::Error(kMalformedInput) if `params` is invalid.
  explicit KinematicPlant(const PlantParams& params);

  void Reset(const TetherState& start, std::uint64_t seed) override;
  void Command(const TetherState& rates) override;
  void Step() override;
  SensorReading Sense() override;

  // Contacts: the edges the tether may wrap round.  Without them (the default) the plant is the
  // straight-tether plant, bit for bit.  Takes effect at the next Reset.
  void SetContactEdges(std::vector<ContactEdge> edges);
  // Reset with the tether already wrapped round `wrapped` (indices into the contact edges, reel
  // side first) to the UAV at `uav`.
  void ResetWrapped(const Vec3& uav, const std::vector<int>& wrapped, std::uint64_t seed);
  bool has_contacts() const { return contacts_; }
  const WrappedTether& tether_chain() const { return tether_; }
  // The last segment's reel: the origin, or the last contact.
  const Vec3& virtual_reel() const { return reel_; }
  double wrapped_length_m() const { return wrapped_length_; }

  Vec3 Position() const override {
    const Vec3 p = ToCartesian(state_.length, StateTrig());
    return contacts_ ? Vec3(reel_ + p) : p;
  }
  TetherState Tether() const override { return state_; }
  double time_s() const override { return time_s_; }
  double dt_s() const override { return dt_; }
  const PlantParams& params() const override { return params_; }

  const TetherState& state() const { return state_; }
  const TetherState& rates() const { return rates_; }
  const Vec3& gust_mps() const { return gust_.value(); }
  const Vec3& localisation_drift_m() const { return sensor_.drift_m(); }

 private:
  void UpdateSlowProcesses();
  // The state's trigonometry, taken once per state: the log's position, the slow processes'
  // projection of the gust and the sensor's basis read the same state at the instants they share
  // (a quarter of the plant's sines and cosines; the same bits as computing each anew).
  const TetherTrig& StateTrig() const;
  void StartTrial(std::uint64_t seed);
  void FollowContacts();

  PlantParams params_;
  double dt_ = 1e-3;
  double inverse_reel_time_constant_ = 1.0, inverse_airframe_time_constant_ = 1.0;
  // Wind and drift evolve at this slower fixed rate; both have time constants of seconds.
  static constexpr int kSlowDivider = 10;
  double min_elev_ = 0.0, max_elev_ = 0.0;

  TetherState state_;
  TetherState rates_;
  TetherState command_;
  TetherState gust_rates_;  // the gust projected onto the tether axes, held between slow updates
  OuProcess3 gust_;
  double time_s_ = 0.0;
  std::int64_t step_count_ = 0;
  Rng wind_rng_;
  TetherSensor sensor_;
  struct TrigCache {
    bool valid = false;
    std::uint64_t elevation_bits = 0, azimuth_bits = 0;  // the state it is of, bit for bit
    TetherTrig trig;
  };
  mutable TrigCache trig_;
  // Contacts (SetContactEdges): the chain, its virtual reel and the length wrapped up to it.
  bool contacts_ = false;
  WrappedTether tether_;
  Vec3 reel_ = Vec3::Zero();
  double wrapped_length_ = 0.0;
};

}  // namespace tetherplan::model
