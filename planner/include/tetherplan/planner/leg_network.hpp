// A small neural network, trained by the project, that the plant-aware prediction model
// (plant_aware_model.hpp) is made of: one hidden layer of tanh units, linear outputs,
//
//   y = out_mean + out_scale * (W2 tanh(W1 z + b1) + b2),   z = (raw - in_mean) * in_scale,
//
// smooth everywhere and bounded outside the data it was trained on (tanh saturates; a polynomial
// would not).  One hidden layer keeps the exact derivatives that Ipopt needs closed-form: with
// h = tanh(a), a = W1 z + b1,
//   dy/dq_j      = out_scale W2 [(1 - h^2) .* (W1 dz/dq_j)]
//   d2y/dq_j dq_k = out_scale W2 [-2 h (1 - h^2) .* (W1 dz/dq_j) .* (W1 dz/dq_k)
//                               + (1 - h^2) .* (W1 d2z/dq_j dq_k)]
// where q are the plan's variables (count, speed, radius) and every raw input depends on at most
// one of them (so d2z/dq_j dq_k is zero off the diagonal).
//
// Training is deterministic: a seeded initialisation and shuffle, one thread, Adam on the
// length-weighted squared error of each output scaled to unit variance; the weights kept are
// those of the epoch with the least error on the held-out rows.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tetherplan::planner {

// How many of the plan's variables a raw input may depend on (count, speed, radius).
inline constexpr int kNetworkVariables = 3;

// One raw input with its derivatives: var is the plan variable it depends on (-1: none).
struct NetworkInput {
  double value = 0.0, d1 = 0.0, d2 = 0.0;
  int var = -1;
};

// Fixed-size (no allocation in the optimiser's inner loop): up to kMaxNetworkOutputs outputs.
inline constexpr int kMaxNetworkOutputs = 4;
struct NetworkOutput {
  std::array<double, kMaxNetworkOutputs> value{};
  // gradient[o][j], hessian[o][j][k] over the plan variables.
  std::array<std::array<double, kNetworkVariables>, kMaxNetworkOutputs> gradient{};
  std::array<std::array<std::array<double, kNetworkVariables>, kNetworkVariables>, kMaxNetworkOutputs> hessian{};
};

struct LegNetwork {
  Eigen::VectorXd in_mean, in_scale;    // inputs; scale 0 for an input that never varied
  Eigen::VectorXd out_mean, out_scale;  // outputs
  Eigen::MatrixXd w1;                   // hidden x inputs
  Eigen::VectorXd b1;                   // hidden
  Eigen::MatrixXd w2;                   // outputs x hidden
  Eigen::VectorXd b2;                   // outputs

  int inputs() const { return static_cast<int>(w1.cols()); }
  int hidden() const { return static_cast<int>(w1.rows()); }
  int outputs() const { return static_cast<int>(w2.rows()); }
  bool empty() const { return w1.size() == 0; }

  // The outputs at raw inputs x (inputs() values).
  void Evaluate(const double* x, double* y) const;
  // The outputs with their exact gradient and Hessian over the plan variables.
  NetworkOutput EvaluateWithDerivatives(const std::vector<NetworkInput>& x) const;
  // The hidden units' pre-activations b1 + W1 z over inputs first..inputs()-1 only (the ones that
  // do not change during an optimisation), for EvaluateFrom.
  std::vector<double> PartialPreactivation(const double* x, int first) const;
  // The outputs (and with `derivatives`, their gradient and Hessian) from the pre-activations of
  // the inputs from `count` on and the first `count` inputs themselves.
  NetworkOutput EvaluateFrom(const double* preactivation, const NetworkInput* x, int count, bool derivatives) const;

  // The same in parts, for inputs shared by several evaluations (a leg's inputs that do not
  // depend on the plant, over a band of plants): the hidden units' pre-activations a and their
  // derivatives over the plan variables (hidden x kNetworkVariables, row-major).
  struct HiddenState {
    std::vector<double> a, da, d2a;
    void Reset(int hidden);  // zero
  };
  // Adds inputs x[which[0..count-1]] (which null: x[0..count-1]) to the state.
  void AccumulateInputs(const NetworkInput* x, const int* which, int count, bool derivatives, HiddenState& state) const;
  // The outputs at pre-activations preactivation + shared + inputs x[which[0..count-1]] (which
  // null: x[0..count-1]): one band plant's evaluation from the leg's prepared pre-activations and
  // the inputs it shares with the band's other plants.
  NetworkOutput OutputWith(const double* preactivation, const HiddenState& shared, const NetworkInput* x,
                           const int* which, int count, bool derivatives) const;
};

// Rows of raw inputs and targets; a target may be missing for a row (mask 0).
struct TrainingSet {
  int inputs = 0, outputs = 0;
  std::vector<double> x;       // rows x inputs
  std::vector<double> y;       // rows x outputs
  std::vector<unsigned char> mask;  // rows x outputs: 1 where the target was observed
  std::vector<double> weight;  // rows
  std::vector<unsigned char> held_out;  // rows: 1 for the validation rows
  std::size_t rows() const { return weight.size(); }
};

struct TrainingOptions {
  int hidden = 48;
  int epochs = 12;
  int batch = 256;
  double learning_rate = 3e-3;  // Adam's step, halved over the last third of the epochs
  double weight_decay = 1e-5;   // L2 on the weights (not the biases)
  // Polyak averaging: over the last third's steps (the cut step) the running mean of the weights,
  // not the weights of the last step, is the network each of those epochs offers for the
  // held-out choice.  It smooths the wander of Adam's last steps (docs/optimizer.md).
  bool average = false;
  std::uint64_t seed = 1;

  std::string Validate() const;
};

struct TrainingSummary {
  int epochs_run = 0, best_epoch = 0;
  // Per output, the RMS error (in the output's units) on the training and the held-out rows.
  std::vector<double> train_rms, held_out_rms;
  std::size_t train_rows = 0, held_out_rows = 0;
};

// Trains a network on the set.  Throws Error(kUsage) on invalid options, Error(kData) on an empty
// set or a non-finite value.
LegNetwork TrainLegNetwork(const TrainingSet& set, const TrainingOptions& options, TrainingSummary* summary = nullptr);

}  // namespace tetherplan::planner
