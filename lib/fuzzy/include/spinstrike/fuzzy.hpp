// spinstrike/fuzzy.hpp — the racket-tilt fuzzy controller of Sun et al. 2024 (§4.2):
// Mamdani inference with two inputs, the predicted contact height z_hp (cm) and the spin
// strength s = |a_z / v_y| (1/s), five sets each, and one output, the racket tilt (deg),
// with one rule table per spin class (the paper's Table 1 topspin, Table 2 backspin).
//
// Spin sets per class: the paper's Fig. 6(b) axis is the signed a_z/v_y (Eq. 5), which is
// positive for topspin and negative for backspin, so its W_S..W_B run from the weakest to
// the strongest topspin but from the strongest to the weakest backspin. On s = |a_z/v_y|
// the topspin W sets therefore ascend and the backspin W sets descend (W_S = strongest
// backspin); only then do the verbatim tables say what the text says (stronger spin,
// more tilt). docs/fuzzy.md has the argument.
//
// Inference: AND = min, implication = min (clipping), aggregation = max, defuzzification
// = centre of gravity, computed exactly by integrating the piecewise-linear aggregate
// (no sampling). Out-of-range inputs are clamped to their universe (the result says so).
//
// Sign of tilt_deg (docs/fuzzy.md, docs/kinematics.md): the pitch of the racket normal
// above the horizontal, about the racket's handle axis. Positive opens the face (normal
// tilts up: "backward and upward", backspin); negative closes it (normal tilts down:
// "forward and downward", topspin). 0 = face vertical, normal along the swing direction.
//
// Targets: spinstrike_fuzzy (this header's runtime part; depends on nothing but the C++
// standard library and spinstrike_base) and spinstrike_fuzzy_io (the FLL/FIS exporters).
// fuzzy.yml is read and written by spinstrike/params.hpp.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"

namespace spinstrike {

inline constexpr int kFuzzySets = 5;

// SpinClass comes from spinstrike/base.hpp. A `none` ball is steered by the topspin
// controller: a ball without spin leaves the table bounce with topspin (Nakashima).

// Set labels in universe order, as the paper names them.
inline constexpr std::array<const char*, kFuzzySets> kZLabels = {"Z_L", "Z_ML", "Z_M", "Z_MH", "Z_H"};
inline constexpr std::array<const char*, kFuzzySets> kSpinLabels = {"W_S", "W_MS", "W_M", "W_MB", "W_B"};
inline constexpr std::array<const char*, kFuzzySets> kTopLabels = {"T_S", "T_MS", "T_M", "T_MB", "T_B"};
inline constexpr std::array<const char*, kFuzzySets> kBackLabels = {"B_S", "B_MS", "B_M", "B_MB", "B_B"};
const std::array<const char*, kFuzzySets>& OutputLabels(SpinClass spin) noexcept;

// A trapezoid membership function: 0 outside [a, d], rising linearly on [a, b], 1 on
// [b, c], falling on [c, d]. A triangle has b == c; a left shoulder a == b at the
// universe minimum, a right shoulder c == d at the maximum.
// Invariant (checked by FuzzyParams::Validate): a <= b <= c <= d and a < d.
struct MembershipSet {
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0;
  double Membership(double x) const noexcept;
  double Centre() const noexcept { return 0.5 * (b + c); }  // middle of the core
};

// A linguistic variable: universe [min, max] and its five sets in label order.
struct FuzzyVariable {
  double min = 0.0, max = 0.0;
  std::array<MembershipSet, kFuzzySets> sets{};
  double Clamp(double x) const noexcept { return x < min ? min : (x > max ? max : x); }
};

// The rule base of one spin class: rules[i][j] is the index (0..4, label order) of the
// output set for "z_hp is Z_i and s is W_j" (rows Z_L..Z_H, columns W_S..W_B).
using RuleTable = std::array<std::array<int, kFuzzySets>, kFuzzySets>;

struct SpinController {
  FuzzyVariable spin_per_s;  // input 2, s = |a_z/v_y|, sets W_S..W_B (see the note above)
  FuzzyVariable tilt_deg;    // output universe and sets (label order S..B)
  RuleTable rules{};
};

// Everything fuzzy.yml holds (format spinstrike-fuzzy, version 1; docs/fuzzy.md).
struct FuzzyParams {
  FuzzyVariable z_hp_cm;  // input 1, sets Z_L..Z_H, ascending (shared by both classes)
  SpinController top;     // Table 1: W sets ascending in s, output sets T_S..T_B
  SpinController back;    // Table 2: W sets descending in s, output sets B_S..B_B
  const SpinController& For(SpinClass spin) const noexcept { return spin == SpinClass::kBack ? back : top; }
  SpinController& For(SpinClass spin) noexcept { return spin == SpinClass::kBack ? back : top; }
  // Every violated constraint, each naming its key (e.g. "z_hp_cm.sets.Z_ML: b > c"):
  // finite values; min < max; each set a <= b <= c <= d, a < d, inside its universe; sets
  // ordered monotonically by label (every break point non-decreasing, or for the spin and
  // tilt variables alternatively all non-increasing; z_hp ascending only); neighbours
  // overlapping so every value in the universe has a positive membership; input variables
  // with a shoulder at each end of the universe (full membership up to the edge); rule
  // entries in 0..4. Empty when valid.
  Violations Validate() const;
};

// The paper's Table 1 / Table 2 as printed (row z_hp Z_L..Z_H, column W_S..W_B).
RuleTable PaperRuleTable(SpinClass spin) noexcept;

// Status of one inference. kOk also when inputs were clamped (see TiltResult flags).
enum class TiltStatus { kOk = 0, kNonFiniteInput, kNoRuleFired };
const char* ToString(TiltStatus status) noexcept;

struct TiltResult {
  double tilt_deg = 0.0;      // 0 unless status == kOk
  TiltStatus status = TiltStatus::kOk;
  bool z_clamped = false;     // z_hp was outside its universe and was clamped
  bool spin_clamped = false;  // s was outside its universe and was clamped
  // Firing strength of each output set after max-aggregation over the rules (label order).
  std::array<double, kFuzzySets> strength{};
};

// The controller. Invariant: its parameters passed FuzzyParams::Validate (Create checks).
// Evaluate is real-time safe: noexcept, no allocation, no locks, bounded work.
class TiltController {
 public:
  static Result<TiltController> Create(const FuzzyParams& params);
  const FuzzyParams& params() const noexcept { return params_; }

  // Tilt for a ball of the given class. s is |a_z/v_y| (the sign is dropped, so either
  // a_z/v_y itself or its magnitude may be passed). NaN/inf inputs -> kNonFiniteInput.
  TiltResult Evaluate(SpinClass spin, double z_hp_cm, double spin_per_s) const noexcept;

 private:
  explicit TiltController(const FuzzyParams& params) : params_(params) {}
  FuzzyParams params_;
};

// The aggregated output membership mu(y) = max_k min(strength_k, set_k(y)) — the function
// whose centroid Evaluate returns; exposed for tests and plots. Real-time safe.
double AggregateMembership(const FuzzyVariable& output, const std::array<double, kFuzzySets>& strength,
                           double y) noexcept;

// Exact centroid of the aggregate over [output.min, output.max]; NaN when its area is 0.
// Real-time safe.
double ExactCentroid(const FuzzyVariable& output, const std::array<double, kFuzzySets>& strength) noexcept;

// ---------------------------------------------------------------------------------------
// Offline: exports (link spinstrike_fuzzy_io).

// Exports for peer tools: fuzzylite 6 FLL and MATLAB FIS text of one spin class's engine,
// inputs `z_hp` and `spin`, output `tilt`, numbers with %.17g (exact round trip). The sets
// are the same functions in the peers (Triangle/trimf for a one-point core between two
// sloped edges, else Trapezoid/trapmf, shoulders included).
//
// Centroid sampling, the cause of disagreement: the peers do not integrate the aggregate
// exactly as Evaluate does, they sample it. fuzzylite's Centroid takes the midpoints of
// `resolution` = N equal cells of the output range. A set narrower than a cell, or a
// steep edge, is then caught or missed a whole cell at a time: at fuzzylite's usual 100
// cells, random valid sets were off by up to 1.8 deg in our property test, or got NaN
// (no sample inside the aggregate).
// CentroidSamplingBound proves, for every input, |midpoint centroid - exact| <= B(N):
//   h = R / N (R = tilt range width); s = the strongest rule's strength, s >= sigma = the
//   least over each input universe of its largest membership (every set pair has a rule);
//   A(s) = min over output sets of s w - s^2 q / 2 (w = d - a, q = its two edge widths);
//   for each output-set edge inside the range (V of them; width r, D = the largest
//   distance from it to a point of the range, t = 2 (1 + other sets whose support
//   starts/ends on it)):
//   short (r <= h, or s_k r <= h: it lies in <= 2 cells; first order):
//     moment error h^2 (s + (D + h) L) + (h/2)(D + h) min(s, h/r), area error h^2 L + (h/2) min(s, h/r)
//   long (second order: h^2/8 per unit of slope change, t/r of them):
//     moment error h^2 t D / (8 r), area error h^2 t / (8 r)        (L = max 1/r of long edges)
//   plus h^2 V s / 4 of moment error; B(N) = max over s in [sigma, 1] of moment error /
//   (A(s) - area error), taking per s the better of the two ways to call edges short.
// T(N) bounds what fuzzylite's 1e-6 tolerance (fl::fuzzylite::macheps) adds: it drops
// rules firing <= 1e-6 and misreads output samples within 1e-6 of a break point. It is
// no matter of resolution and exceeds 0.01 deg only when input sets overlap narrowly
// (sigma small); then evaluate after fl::fuzzylite::setMachEps(1e-12). Not covered: an
// input within 1e-6 of an input break point, where fuzzylite's comparisons may change
// that membership by up to 1e-6 / the ramp's width.
// Both need valid params (FuzzyParams::Validate). Derivation and measurements: docs/fuzzy.md.
// The cap keeps one fuzzylite evaluation near a millisecond. Tuned sets whose inputs overlap
// weakly can need more for the worst-case bound; on real inputs the difference at the cap
// stays far below 0.01 deg (tests/fuzzy/fuzzy_cli_test.cpp measures it on a dataset).
inline constexpr int kMaxCentroidResolution = 100000;
struct CentroidSampling {
  int resolution = 0;           // N, cells over the tilt range (fuzzylite's Centroid resolution)
  double sampling_deg = 0.0;    // B(N), deg; inf when the bound says nothing
  double tolerance_deg = 0.0;   // T(N), deg: fuzzylite's tolerances, on top of B(N)
};
CentroidSampling CentroidSamplingBound(const FuzzyParams& params, SpinClass spin, int resolution);
// The first N on a 1% geometric grid from 16 with B(N) <= max_sampling_deg (1e-3 deg, a
// tenth of the 0.01 deg we promise; the default sets get N = 1478 topspin, 1706 backspin),
// capped at kMaxCentroidResolution (B may then exceed the target: callers should say so).
CentroidSampling ChooseCentroidResolution(const FuzzyParams& params, SpinClass spin, double max_sampling_deg = 1e-3);

// resolution 0: ChooseCentroidResolution's N; the FLL description states N, B and T.
std::string ToFll(const FuzzyParams& params, SpinClass spin, int resolution = 0);
// MATLAB's evalfis samples at NumSamplePoints evenly spaced points including both range
// ends. The FIS widens the tilt Range by half a cell each side, so NumSamplePoints = N + 2
// gives exactly the N midpoints above (plus two points outside every set): the same
// resolution logic and bound B(N). The header comment names N + 2 and B(N); evalfis's
// default (101 points) is NOT covered by it.
std::string ToFis(const FuzzyParams& params, SpinClass spin, int resolution = 0);

}  // namespace spinstrike
