#pragma once
// Gaussian radial-basis-function network on a tensor grid of centres (paper
// eqs. 1-2) with on-line weights bounded by projection (eq. 40).
//
// Fixed capacity, no heap: storage is sized at compile time for at most
// kMaxCentresPerAxis centres on each of D axes; the grid actually used is set at
// construction. Because the centres form a grid and the widths are per axis,
// phi_j(x) = prod_d exp(-(x_d - c_{d,i_d})^2 / (2 sigma_d^2)) is separable: one
// evaluation costs sum_d n_d exponentials instead of prod_d n_d.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hydroarc/params/param.hpp"

namespace hydroarc {

inline constexpr int kMaxCentresPerAxis = 16;

struct RbfAxis {
  double min = -1.0;  ///< first centre
  double max = 1.0;   ///< last centre
  int centres = 5;    ///< number of centres, 2..kMaxCentresPerAxis
};

template <int D>
struct RbfNetworkParams {
  std::array<RbfAxis, D> axes{};
  /// sigma_d = width_factor * (grid spacing on axis d).
  double width_factor = 1.0;
  /// Network output = output_scale * W^T phi, so weights are O(1) (design notes s. 2).
  double output_scale = 1.0;
  double w_min = -10.0;  ///< projection bounds on every weight (eq. 40)
  double w_max = 10.0;
  double gamma = 1.0;           ///< adaptation gain Gamma (units depend on the law)
  double initial_output = 0.0;  ///< the network starts as this constant (fitted at centres)
};

/// A network's parameters with their keys: <prefix><input>_min, _max and
/// _centres for each input, then width_factor, output_scale, w_min, w_max,
/// gamma and initial_output. Tag names the inputs (kInputs), the unit of the
/// output (kUnit) and what the network estimates (kDoc); the defaults are the
/// RbfNetworkParams the owner starts it from.
template <int D, class Tag>
struct NamedRbfNetworkParams : RbfNetworkParams<D> {
  template <class V>
  static void visitParams(V& v) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(D); ++k) {
      const std::string in(Tag::kInputs[k]);
      v.field(
          ParamInfo{in + "_min", anyValue(), "", "notes", "first RBF centre on input " + in},
          [k](auto& s) -> auto& { return s.axes[k].min; });
      v.field(
          ParamInfo{in + "_max", anyValue(), "", "notes", "last RBF centre on input " + in},
          [k](auto& s) -> auto& { return s.axes[k].max; });
      v.field(
          ParamInfo{in + "_centres", within(2, kMaxCentresPerAxis), "", "ours",
                    "number of RBF centres on input " + in},
          [k](auto& s) -> auto& { return s.axes[k].centres; });
    }
    const std::string unit(Tag::kUnit), doc(Tag::kDoc);
    v.field(
        ParamInfo{"width_factor", above(0.0, 100.0), "", "notes",
                  "Gaussian width sigma = width_factor * grid spacing"},
        [](auto& s) -> auto& { return s.width_factor; });
    v.field(
        ParamInfo{"output_scale", above(0.0), unit, "notes",
                  doc + ": output = output_scale * W^T phi"},
        [](auto& s) -> auto& { return s.output_scale; });
    v.field(
        ParamInfo{"w_min", anyValue(), "", "ours",
                  "projection lower bound of every weight (eq. 40)"},
        [](auto& s) -> auto& { return s.w_min; });
    v.field(
        ParamInfo{"w_max", anyValue(), "", "ours",
                  "projection upper bound of every weight (eq. 40)"},
        [](auto& s) -> auto& { return s.w_max; });
    v.field(
        ParamInfo{"gamma", atLeast(0.0), "", "ours", "adaptation gain Gamma (eqs. 36-39)"},
        [](auto& s) -> auto& { return s.gamma; });
    v.field(
        ParamInfo{"initial_output", anyValue(), unit, "ours",
                  "constant the network starts from (weights fitted at the centres)"},
        [](auto& s) -> auto& { return s.initial_output; });
  }
  static void checkRelations(const NamedRbfNetworkParams& p, const KeyPath& path) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(D); ++k) {
      const std::string in(Tag::kInputs[k]);
      if (!(p.axes[k].max > p.axes[k].min)) {
        relationError(path.key(in + "_max"), p.axes[k].max,
                      "> " + path.key(in + "_min") + " = " + formatDouble(p.axes[k].min));
      }
    }
    if (!(p.w_max > p.w_min)) {
      relationError(path.key("w_max"), p.w_max,
                    "> " + path.key("w_min") + " = " + formatDouble(p.w_min));
    }
  }
};

/// The keys f2.*, b2.*, f3.*, b3.* of a backstepping controller's four networks
/// (members f2, b2, f3, b3: nnarc's and nnarc_dc's gains).
template <class V>
void visitBacksteppingNetworks(V& v) {
  v.block(
      "f2.", [](auto& s) -> auto& { return s.f2; });
  v.block(
      "b2.", [](auto& s) -> auto& { return s.b2; });
  v.block(
      "f3.", [](auto& s) -> auto& { return s.f3; });
  v.block(
      "b3.", [](auto& s) -> auto& { return s.b3; });
}

/// Input names of a network that is not part of a scenario.
template <int D>
struct UnnamedInputs {
  static constexpr std::array<std::string_view, 2> kInputs = {"input1", "input2"};
  static constexpr std::string_view kUnit = "";
  static constexpr std::string_view kDoc = "network output";
};

/// Rate after the projection of eq. 40 (typo fixed: second case is the lower
/// bound): zero if it would push the weight past w_max or below w_min.
inline double projectRate(double w, double rate, double w_min, double w_max) {
  if (w >= w_max && rate > 0.0) return 0.0;
  if (w <= w_min && rate < 0.0) return 0.0;
  return rate;
}

/// The compiled versions of adapt()'s loop over the weights: the baseline
/// one (x86-64: SSE2, two weights per instruction) and, on x86-64, an AVX2 one
/// (four), run when the CPU has AVX2. Neither uses FMA, and both do the scalar
/// loop's operations, in its order, on every weight: the same bits (tested).
enum class RbfLoops { kBaseline, kAvx2 };
/// The version every network's adapt() runs.
RbfLoops rbfLoops() noexcept;
/// Selects it (for tests; no allocation, no lock). kAvx2 is refused (false)
/// where the CPU or the build has no AVX2 version.
bool setRbfLoops(RbfLoops loops) noexcept;

/// Value and input gradient of the network output at the last evaluated point.
template <int D>
struct RbfOutput {
  double value = 0.0;
  std::array<double, D> grad{};
};

/// The Gaussian factors of one grid axis at one input value x:
/// g_i = exp(-(x - c_i)^2 / (2 sigma^2)) and dg_i = d g_i / dx (the first
/// `centres` entries of each are set).
struct RbfAxisFactors {
  std::array<double, kMaxCentresPerAxis> g;
  std::array<double, kMaxCentresPerAxis> dg;
};

/// One axis of a network's grid as evaluate() uses it: the centres c_i and
/// 1/sigma^2, formed once at construction.
struct RbfAxisGrid {
  int centres = 0;
  std::array<double, kMaxCentresPerAxis> c{};  ///< c_i; the entries past `centres` are 0
  double inv_sigma2 = 0.0;

  /// The factors at x (`centres` exponentials).
  void factors(double x, RbfAxisFactors& f) const noexcept;
  /// Same number of centres, same centres and same width, bit for bit: then
  /// the factors at any x are the same bits.
  bool sameAs(const RbfAxisGrid& other) const noexcept;
};

template <int D>
class RbfNetwork {
  static_assert(D == 1 || D == 2, "RbfNetwork supports 1 or 2 inputs");

 public:
  static constexpr int kMaxNeurons =
      D == 1 ? kMaxCentresPerAxis : kMaxCentresPerAxis * kMaxCentresPerAxis;

  RbfNetwork() = default;
  /// Throws ConfigError (a std::invalid_argument) naming the bad value.
  explicit RbfNetwork(const RbfNetworkParams<D>& params);

  /// Evaluates output and gradient at x; keeps phi(x) for adapt().
  RbfOutput<D> evaluate(const std::array<double, D>& x) noexcept;
  /// The same with the factors of each axis given: f[d] = grid(d)'s factors
  /// at x_d (computed here or shared with another network, RbfFactorCache).
  RbfOutput<D> evaluate(const std::array<const RbfAxisFactors*, D>& f) noexcept;

  /// One Euler step of dW/dt = Proj(gamma * phi * signal) with the phi of the
  /// last evaluate(). A weight is committed only if finite, then kept in
  /// [w_min, w_max] (the discrete step could overshoot the bound).
  void adapt(double signal, double dt) noexcept;

  /// Sets every weight to make the output the constant `value` at the centres.
  void fitConstant(double value);

  int neurons() const { return neurons_; }
  int centres(int axis) const { return n_[static_cast<std::size_t>(axis)]; }
  double centre(int axis, int i) const;
  double sigma(int axis) const { return sigma_[static_cast<std::size_t>(axis)]; }
  const RbfNetworkParams<D>& params() const { return p_; }
  double weight(int j) const { return w_[static_cast<std::size_t>(j)]; }
  void setWeight(int j, double w) { w_[static_cast<std::size_t>(j)] = w; }
  double phi(int j) const { return phi_[static_cast<std::size_t>(j)]; }
  const RbfAxisGrid& grid(int axis) const { return grid_[static_cast<std::size_t>(axis)]; }

 private:
  RbfNetworkParams<D> p_{};
  std::array<int, D> n_{};
  std::array<double, D> lo_{};
  std::array<double, D> step_{};
  std::array<double, D> sigma_{};
  /// Formed once from the above (centre(d, i) and 1/sigma_d^2): the same bits
  /// evaluate() used to form at every call.
  std::array<RbfAxisGrid, D> grid_{};
  int neurons_ = 0;
  std::array<double, kMaxNeurons> w_{};
  std::array<double, kMaxNeurons> phi_{};
};

extern template class RbfNetwork<1>;
extern template class RbfNetwork<2>;

/// Gaussian factors shared by the networks of one controller. Each distinct
/// axis grid (RbfAxisGrid::sameAs) has one slot, which keeps its factors at
/// the last input value they were computed for; a network axis whose slot
/// already holds its input (the same bits) reads them instead of computing
/// its exponentials again. The factors are a function of grid and input
/// alone, so every output has the bits of the network's own evaluate(x). In
/// the paper's configuration of nnarc, f2, b2 and b3 have the same grid on
/// x1 and f2 and f3 on x2_hat: 23 exponentials per sample instead of 50.
class RbfFactorCache {
 public:
  static constexpr int kMaxSlots = 8;

  /// The slots of net's axes, a new one for a grid not seen before (set-up,
  /// before the real-time steps). Throws std::length_error past kMaxSlots grids.
  template <int D>
  std::array<int, D> add(const RbfNetwork<D>& net) {
    std::array<int, D> slots{};
    for (int d = 0; d < D; ++d) slots[static_cast<std::size_t>(d)] = addGrid(net.grid(d));
    return slots;
  }

  /// net.evaluate(x), with the factors of axis d from slot slots[d]
  /// (add(net)'s slots).
  template <int D>
  RbfOutput<D> evaluate(RbfNetwork<D>& net, const std::array<int, std::size_t{D}>& slots,
                        const std::array<double, std::size_t{D}>& x) noexcept {
    std::array<const RbfAxisFactors*, D> f{};
    for (std::size_t d = 0; d < static_cast<std::size_t>(D); ++d) f[d] = &factors(slots[d], x[d]);
    return net.evaluate(f);
  }

  /// Forgets the stored factors (the next evaluations compute them).
  void clear() noexcept {
    for (Slot& s : slots_) s.valid = false;
  }

 private:
  struct Slot {
    RbfAxisGrid grid{};
    bool valid = false;
    std::uint64_t x_bits = 0;  ///< the input the factors are for
    RbfAxisFactors f{};
  };
  int addGrid(const RbfAxisGrid& grid);
  const RbfAxisFactors& factors(int slot, double x) noexcept;

  std::array<Slot, kMaxSlots> slots_{};
  int used_ = 0;
};

}  // namespace hydroarc
