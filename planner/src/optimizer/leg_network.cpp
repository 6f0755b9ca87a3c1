#include "tetherplan/planner/leg_network.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/random.hpp"

// The arithmetic here is written as plain loops in a fixed order, not Eigen's matrix products:
// Eigen picks its blocking from the cache sizes of the machine it runs on, and the shipped models
// must come out byte for byte the same on any x86-64 machine that regenerates them.

namespace tetherplan::planner {

void LegNetwork::Evaluate(const double* x, double* y) const {
  const int n = inputs(), m = hidden(), k = outputs();
  double z[128];
  for (int i = 0; i < n; ++i) z[i] = (x[i] - in_mean[i]) * in_scale[i];
  for (int o = 0; o < k; ++o) y[o] = b2[o];
  for (int j = 0; j < m; ++j) {
    double a = b1[j];
    for (int i = 0; i < n; ++i) a += w1(j, i) * z[i];
    const double h = std::tanh(a);
    for (int o = 0; o < k; ++o) y[o] += w2(o, j) * h;
  }
  for (int o = 0; o < k; ++o) y[o] = out_mean[o] + out_scale[o] * y[o];
}

NetworkOutput LegNetwork::EvaluateWithDerivatives(const std::vector<NetworkInput>& x) const {
  // Every input from the biases on: the same arithmetic, in the same order, as a prepared leg's.
  return EvaluateFrom(b1.data(), x.data(), inputs(), true);
}

std::vector<double> LegNetwork::PartialPreactivation(const double* x, int first) const {
  const int n = inputs(), m = hidden();
  std::vector<double> a(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) {
    double s = b1[j];
    for (int i = first; i < n; ++i) s += w1(j, i) * ((x[i] - in_mean[i]) * in_scale[i]);
    a[static_cast<std::size_t>(j)] = s;
  }
  return a;
}

namespace {

// tanh from one exp.  glibc's tanh goes through expm1, several times slower than exp, and the
// optimiser takes 48 of them per leg, primitive, plant and evaluation (it was 40 % of a solve).
// The absolute error is below 1e-15; training keeps std::tanh, so a model's bytes do not depend on it.
inline double FastTanh(double a) {
  if (a > 19.0) return 1.0;  // tanh(19) rounds to 1
  if (a < -19.0) return -1.0;
  const double e = std::exp(2.0 * a);
  return (e - 1.0) / (e + 1.0);
}

// The lower triangle of a symmetric 3 x 3 matrix, row by row: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2).
constexpr int kPairs = kNetworkVariables * (kNetworkVariables + 1) / 2;
constexpr int kPairRow[kPairs] = {0, 1, 1, 2, 2, 2}, kPairCol[kPairs] = {0, 0, 1, 0, 1, 2};

}  // namespace

void LegNetwork::AccumulateInputs(const NetworkInput* x, const int* which, int count, bool derivatives,
                                  HiddenState& state) const {
  constexpr int V = kNetworkVariables;
  const int m = hidden();
  for (int c = 0; c < count; ++c) {
    const int i = which ? which[c] : c;
    const double z = x[i].value - in_mean[i];
    const int var = derivatives ? x[i].var : -1;
    for (int j = 0; j < m; ++j) {
      const double s = in_scale[i] * w1(j, i);
      state.a[j] += s * z;
      if (var >= 0) {
        state.da[V * j + var] += s * x[i].d1;
        state.d2a[V * j + var] += s * x[i].d2;
      }
    }
  }
}

void LegNetwork::HiddenState::Reset(int hidden) {
  a.assign(static_cast<std::size_t>(hidden), 0.0);
  da.assign(static_cast<std::size_t>(kNetworkVariables * hidden), 0.0);
  d2a.assign(static_cast<std::size_t>(kNetworkVariables * hidden), 0.0);
}

NetworkOutput LegNetwork::EvaluateFrom(const double* preactivation, const NetworkInput* x, int count,
                                       bool derivatives) const {
  thread_local HiddenState none;
  none.Reset(hidden());
  return OutputWith(preactivation, none, x, nullptr, count, derivatives);
}

NetworkOutput LegNetwork::OutputWith(const double* preactivation, const HiddenState& shared, const NetworkInput* x,
                                     const int* which, int count, bool derivatives) const {
  constexpr int V = kNetworkVariables;
  static_assert(V == 3, "kPairRow/kPairCol are for three variables");
  const int m = hidden(), k = outputs();
  // In three passes over the hidden units, each unit's arithmetic in the same order as one pass
  // would do it (the same bits): the pre-activations and their derivatives, their tanh, then the
  // outputs' sums.  Apart, the first vectorises and the tanh's exp and division of successive
  // units overlap: the optimiser's solve spends most of its time here.
  thread_local std::vector<double> buffer;
  buffer.resize(static_cast<std::size_t>((2 + 2 * V) * m));
  double* a = buffer.data();
  double* h = a + m;
  double* da = h + m;
  double* d2a = da + V * m;
  for (int j = 0; j < m; ++j) a[j] = preactivation[j] + shared.a[j];
  if (derivatives) {
    std::copy(shared.da.begin(), shared.da.begin() + V * m, da);
    std::copy(shared.d2a.begin(), shared.d2a.begin() + V * m, d2a);
  }
  for (int c = 0; c < count; ++c) {
    const int i = which ? which[c] : c;
    const double scale = in_scale[i], z = x[i].value - in_mean[i];
    const double* column = w1.data() + static_cast<std::ptrdiff_t>(i) * m;  // w1 is column-major
    for (int j = 0; j < m; ++j) a[j] += (scale * column[j]) * z;
    const int var = x[i].var;
    if (!derivatives || var < 0) continue;
    const double d1 = x[i].d1, d2 = x[i].d2;
    for (int j = 0; j < m; ++j) {
      const double s = scale * column[j];
      da[V * j + var] += s * d1;
      d2a[V * j + var] += s * d2;
    }
  }
  for (int j = 0; j < m; ++j) h[j] = FastTanh(a[j]);

  NetworkOutput out;
  std::array<std::array<double, kPairs>, kMaxNetworkOutputs> hessian{};
  for (int o = 0; o < k; ++o) out.value[o] = b2[o];
  for (int j = 0; j < m; ++j) {
    for (int o = 0; o < k; ++o) out.value[o] += w2(o, j) * h[j];
    if (!derivatives) continue;
    // The hidden unit's own first and second derivatives, shared by every output.
    const double* dj = da + V * j;
    const double* d2j = d2a + V * j;
    const double g1 = 1.0 - h[j] * h[j], g2 = -2.0 * h[j] * g1;
    std::array<double, V> first;
    std::array<double, kPairs> second;
    for (int p = 0; p < V; ++p) first[p] = g1 * dj[p];
    for (int e = 0; e < kPairs; ++e) {
      const int p = kPairRow[e], q = kPairCol[e];
      second[e] = g2 * dj[p] * dj[q] + (p == q ? g1 * d2j[p] : 0.0);
    }
    for (int o = 0; o < k; ++o) {
      const double w = w2(o, j);
      for (int p = 0; p < V; ++p) out.gradient[o][p] += w * first[p];
      for (int e = 0; e < kPairs; ++e) hessian[o][e] += w * second[e];
    }
  }
  for (int o = 0; o < k; ++o) {
    out.value[o] = out_mean[o] + out_scale[o] * out.value[o];
    if (!derivatives) continue;
    for (int p = 0; p < V; ++p) out.gradient[o][p] *= out_scale[o];
    for (int e = 0; e < kPairs; ++e) {
      const double v = out_scale[o] * hessian[o][e];
      out.hessian[o][kPairRow[e]][kPairCol[e]] = v;
      out.hessian[o][kPairCol[e]][kPairRow[e]] = v;
    }
  }
  return out;
}

std::string TrainingOptions::Validate() const {
  std::ostringstream os;
  if (hidden < 1 || hidden > 1024)
    os << "hidden units " << hidden << " must be within [1, 1024]";
  else if (epochs < 1 || epochs > 1000)
    os << "epochs " << epochs << " must be within [1, 1000]";
  else if (batch < 1 || batch > 65536)
    os << "batch " << batch << " must be within [1, 65536]";
  else if (!(std::isfinite(learning_rate) && learning_rate > 0.0 && learning_rate <= 1.0))
    os << "learning rate " << learning_rate << " must be within (0, 1]";
  else if (!(std::isfinite(weight_decay) && weight_decay >= 0.0 && weight_decay <= 1.0))
    os << "weight decay " << weight_decay << " must be within [0, 1]";
  return os.str();
}

namespace {

// Adam's state for one block of parameters.
struct Adam {
  std::vector<double> m, v;
  explicit Adam(std::size_t n) : m(n, 0.0), v(n, 0.0) {}
  void Step(double* p, const double* g, std::size_t n, double lr, double c1, double c2, double decay) {
    constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
    for (std::size_t i = 0; i < n; ++i) {
      const double gi = g[i] + decay * p[i];
      m[i] = kBeta1 * m[i] + (1.0 - kBeta1) * gi;
      v[i] = kBeta2 * v[i] + (1.0 - kBeta2) * gi * gi;
      p[i] -= lr * (m[i] / c1) / (std::sqrt(v[i] / c2) + kEps);
    }
  }
};

}  // namespace

namespace {

void CheckTrainingSet(const TrainingSet& set) {
  const int n = set.inputs, k = set.outputs;
  const std::size_t rows = set.rows();
  if (n < 1 || n > 128 || k < 1 || k > kMaxNetworkOutputs || rows == 0 || set.x.size() != rows * n || set.y.size() != rows * k ||
      set.mask.size() != rows * k || set.held_out.size() != rows)
    throw Error(ErrorKind::kMalformedInput, "training: an empty or inconsistent training set");
  for (double v : set.x)
    if (!std::isfinite(v)) throw Error(ErrorKind::kMalformedInput, "training: a non-finite input");
  for (std::size_t r = 0; r < rows; ++r)
    for (int o = 0; o < k; ++o)
      if (set.mask[r * k + o] && !std::isfinite(set.y[r * k + o]))
        throw Error(ErrorKind::kMalformedInput, "training: a non-finite target");
}

// The inputs' and the outputs' weighted means and scales over the training rows.
void Normalise(const TrainingSet& set, const std::vector<std::size_t>& train, LegNetwork& net) {
  const int n = set.inputs, k = set.outputs;
  net.in_mean = Eigen::VectorXd::Zero(n);
  net.in_scale = Eigen::VectorXd::Zero(n);
  net.out_mean = Eigen::VectorXd::Zero(k);
  net.out_scale = Eigen::VectorXd::Ones(k);
  std::vector<double> s1(n, 0.0), s2(n, 0.0);
  double sw = 0.0;
  for (std::size_t r : train) {
    const double w = set.weight[r];
    sw += w;
    for (int i = 0; i < n; ++i) s1[i] += w * set.x[r * n + i];
  }
  for (int i = 0; i < n; ++i) net.in_mean[i] = s1[i] / sw;
  for (std::size_t r : train) {
    const double w = set.weight[r];
    for (int i = 0; i < n; ++i) {
      const double d = set.x[r * n + i] - net.in_mean[i];
      s2[i] += w * d * d;
    }
  }
  for (int i = 0; i < n; ++i) {
    const double sd = std::sqrt(s2[i] / sw);
    net.in_scale[i] = sd > 1e-9 * (1.0 + std::abs(net.in_mean[i])) ? 1.0 / sd : 0.0;
  }
  for (int o = 0; o < k; ++o) {
    double w1 = 0.0, y1 = 0.0, y2 = 0.0;
    for (std::size_t r : train)
      if (set.mask[r * k + o]) {
        w1 += set.weight[r];
        y1 += set.weight[r] * set.y[r * k + o];
      }
    if (w1 <= 0.0) continue;
    net.out_mean[o] = y1 / w1;
    for (std::size_t r : train)
      if (set.mask[r * k + o]) {
        const double d = set.y[r * k + o] - net.out_mean[o];
        y2 += set.weight[r] * d * d;
      }
    const double sd = std::sqrt(y2 / w1);
    net.out_scale[o] = sd > 1e-12 ? sd : 1.0;
  }
}

// Seeded weights: Glorot-like over the inputs that vary, small outputs; inputs that never varied
// keep exactly zero weight (their raw value says nothing).
void Initialise(LegNetwork& net, int m, model::Rng& rng) {
  const int n = static_cast<int>(net.in_scale.size()), k = static_cast<int>(net.out_scale.size());
  net.w1 = Eigen::MatrixXd::Zero(m, n);
  net.b1 = Eigen::VectorXd::Zero(m);
  net.w2 = Eigen::MatrixXd::Zero(k, m);
  net.b2 = Eigen::VectorXd::Zero(k);
  int active_inputs = 0;
  for (int i = 0; i < n; ++i) active_inputs += net.in_scale[i] > 0.0 ? 1 : 0;
  const double s1 = 1.0 / std::sqrt(std::max(active_inputs, 1));
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) net.w1(j, i) = net.in_scale[i] > 0.0 ? s1 * rng.StandardNormal() : 0.0;
  const double s2 = 1.0 / std::sqrt(m);
  for (int o = 0; o < k; ++o)
    for (int j = 0; j < m; ++j) net.w2(o, j) = 0.5 * s2 * rng.StandardNormal();
}

// One network's training: the normalised rows, the forward and backward passes, Adam's steps.
class Trainer {
 public:
  Trainer(const TrainingSet& set, LegNetwork& net, const std::vector<std::size_t>& train)
      : set_(set), net_(net), n_(set.inputs), k_(set.outputs), m_(net.hidden()),
        z_(set.rows() * n_), t_(set.rows() * k_), a_(m_), h_(m_), y_(k_), dy_(k_), dh_(m_),
        gw1_(static_cast<std::size_t>(m_) * n_), gb1_(m_), gw2_(static_cast<std::size_t>(k_) * m_), gb2_(k_),
        adam_w1_(gw1_.size()), adam_b1_(gb1_.size()), adam_w2_(gw2_.size()), adam_b2_(gb2_.size()) {
    for (std::size_t r = 0; r < set.rows(); ++r) {
      for (int i = 0; i < n_; ++i) z_[r * n_ + i] = (set.x[r * n_ + i] - net.in_mean[i]) * net.in_scale[i];
      for (int o = 0; o < k_; ++o)
        t_[r * k_ + o] = set.mask[r * k_ + o] ? (set.y[r * k_ + o] - net.out_mean[o]) / net.out_scale[o] : 0.0;
    }
    for (std::size_t r : train) mean_weight_ += set.weight[r];
    mean_weight_ /= static_cast<double>(train.size());
  }

  // The sum over the outputs of the weighted mean squared (normalised) error over `which`, and
  // each output's RMS error in its own units.
  double Errors(const std::vector<std::size_t>& which, std::vector<double>& rms) {
    std::vector<double> se(k_, 0.0), sw(k_, 0.0);
    for (std::size_t r : which) {
      Forward(r);
      for (int o = 0; o < k_; ++o)
        if (set_.mask[r * k_ + o]) {
          const double d = y_[o] - t_[r * k_ + o];
          se[o] += set_.weight[r] * d * d;
          sw[o] += set_.weight[r];
        }
    }
    rms.assign(k_, 0.0);
    double total = 0.0;
    for (int o = 0; o < k_; ++o) {
      const double mse = sw[o] > 0.0 ? se[o] / sw[o] : 0.0;
      total += mse;
      rms[o] = std::sqrt(mse) * net_.out_scale[o];
    }
    return total;
  }

  // One Adam step on the rows order[start, end).
  void Step(const std::vector<std::size_t>& order, std::size_t start, std::size_t end, double lr, double decay) {
    std::fill(gw1_.begin(), gw1_.end(), 0.0);
    std::fill(gb1_.begin(), gb1_.end(), 0.0);
    std::fill(gw2_.begin(), gw2_.end(), 0.0);
    std::fill(gb2_.begin(), gb2_.end(), 0.0);
    const double scale = 2.0 / (mean_weight_ * static_cast<double>(end - start));
    for (std::size_t b = start; b < end; ++b) Backward(order[b], scale);
    ++step_;
    const double c1 = 1.0 - std::pow(0.9, static_cast<double>(step_));
    const double c2 = 1.0 - std::pow(0.999, static_cast<double>(step_));
    adam_w1_.Step(net_.w1.data(), gw1_.data(), gw1_.size(), lr, c1, c2, decay);
    adam_b1_.Step(net_.b1.data(), gb1_.data(), gb1_.size(), lr, c1, c2, 0.0);
    adam_w2_.Step(net_.w2.data(), gw2_.data(), gw2_.size(), lr, c1, c2, decay);
    adam_b2_.Step(net_.b2.data(), gb2_.data(), gb2_.size(), lr, c1, c2, 0.0);
    for (int i = 0; i < n_; ++i)
      if (net_.in_scale[i] == 0.0)
        for (int j = 0; j < m_; ++j) net_.w1(j, i) = 0.0;
  }

 private:
  void Forward(std::size_t r) {
    const double* zr = &z_[r * n_];
    for (int j = 0; j < m_; ++j) {
      double s = net_.b1[j];
      for (int i = 0; i < n_; ++i) s += net_.w1(j, i) * zr[i];
      a_[j] = s;
      h_[j] = std::tanh(s);
    }
    for (int o = 0; o < k_; ++o) {
      double s = net_.b2[o];
      for (int j = 0; j < m_; ++j) s += net_.w2(o, j) * h_[j];
      y_[o] = s;
    }
  }

  // Adds the gradient of w_r sum_o mask (y - t)^2 (times scale / 2) into the accumulators, laid
  // out as Eigen's column-major matrices.
  void Backward(std::size_t r, double scale) {
    Forward(r);
    bool any = false;
    for (int o = 0; o < k_; ++o) {
      dy_[o] = set_.mask[r * k_ + o] ? scale * set_.weight[r] * (y_[o] - t_[r * k_ + o]) : 0.0;
      any = any || dy_[o] != 0.0;
    }
    if (!any) return;
    for (int j = 0; j < m_; ++j) {
      double s = 0.0;
      for (int o = 0; o < k_; ++o) {
        gw2_[static_cast<std::size_t>(j) * k_ + o] += dy_[o] * h_[j];
        s += dy_[o] * net_.w2(o, j);
      }
      dh_[j] = s * (1.0 - h_[j] * h_[j]);
      gb1_[j] += dh_[j];
    }
    for (int o = 0; o < k_; ++o) gb2_[o] += dy_[o];
    const double* zr = &z_[r * n_];
    for (int i = 0; i < n_; ++i) {
      const double zi = zr[i];
      if (zi == 0.0) continue;
      double* col = &gw1_[static_cast<std::size_t>(i) * m_];
      for (int j = 0; j < m_; ++j) col[j] += dh_[j] * zi;
    }
  }

  const TrainingSet& set_;
  LegNetwork& net_;
  int n_, k_, m_;
  std::vector<double> z_, t_, a_, h_, y_, dy_, dh_;
  std::vector<double> gw1_, gb1_, gw2_, gb2_;
  Adam adam_w1_, adam_b1_, adam_w2_, adam_b2_;
  double mean_weight_ = 0.0;
  long step_ = 0;
};

}  // namespace

LegNetwork TrainLegNetwork(const TrainingSet& set, const TrainingOptions& options, TrainingSummary* summary) {
  const std::string why = options.Validate();
  if (!why.empty()) throw Error(ErrorKind::kUsage, "training: " + why);
  CheckTrainingSet(set);
  std::vector<std::size_t> train, held;
  for (std::size_t r = 0; r < set.rows(); ++r) (set.held_out[r] ? held : train).push_back(r);
  if (train.empty()) throw Error(ErrorKind::kMalformedInput, "training: every row is held out");

  LegNetwork net;
  Normalise(set, train, net);
  model::Rng rng(model::DeriveSeed(options.seed, 0x6e6574));  // "net"
  Initialise(net, options.hidden, rng);
  Trainer trainer(set, net, train);
  std::vector<std::size_t> order = train;
  LegNetwork best = net;
  LegNetwork mean;    // the running mean of the last third's steps (options.average)
  long averaged = 0;  // steps in it
  double best_loss = 1e300;
  int best_epoch = 0;
  std::vector<double> rms;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    for (std::size_t i = order.size(); i > 1; --i) {
      const std::size_t j = static_cast<std::size_t>(rng.NextU64() % i);
      std::swap(order[i - 1], order[j]);
    }
    // Adam's step, cut to 0.3 of itself over the last third of the epochs.
    const bool last_third = 3 * epoch > 2 * options.epochs;
    const double lr = options.learning_rate * (last_third ? 0.3 : 1.0);
    const bool averaging = options.average && last_third;
    for (std::size_t start = 0; start < order.size(); start += static_cast<std::size_t>(options.batch)) {
      trainer.Step(order, start, std::min(order.size(), start + static_cast<std::size_t>(options.batch)), lr,
                   options.weight_decay);
      if (averaging) {
        if (averaged == 0) mean = net;
        const double f = 1.0 / static_cast<double>(++averaged);
        mean.w1 += f * (net.w1 - mean.w1);
        mean.b1 += f * (net.b1 - mean.b1);
        mean.w2 += f * (net.w2 - mean.w2);
        mean.b2 += f * (net.b2 - mean.b2);
      }
    }
    // The epoch's network for the held-out choice: the running mean while averaging (the
    // trainer reads `net`, so the mean takes its place for the measurement and gives it back).
    if (averaging) std::swap(net, mean);
    const double loss = trainer.Errors(held.empty() ? train : held, rms);
    if (!std::isfinite(loss)) throw Error(ErrorKind::kInternal, "training: the loss became non-finite");
    if (loss < best_loss) {
      best_loss = loss;
      best = net;
      best_epoch = epoch;
    }
    if (averaging) std::swap(net, mean);
  }
  if (summary) {
    summary->epochs_run = options.epochs;
    summary->best_epoch = best_epoch;
    summary->train_rows = train.size();
    summary->held_out_rows = held.size();
    net = best;
    trainer.Errors(train, summary->train_rms);
    if (!held.empty()) trainer.Errors(held, summary->held_out_rms);
  }
  return best;
}

}  // namespace tetherplan::planner
