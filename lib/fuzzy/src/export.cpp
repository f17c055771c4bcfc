// spinstrike_fuzzy_io: the controllers as fuzzylite 6 FLL and MATLAB FIS text, and the
// bound on what sampling their centroid costs (derivation: docs/fuzzy.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "spinstrike/fuzzy.hpp"

namespace spinstrike {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPeerTolerance = 1e-6;  // fl::fuzzylite::macheps, fuzzylite 6's default

// One-sided limits of a set's membership at p (they differ from Membership only at a
// vertical edge).
double LeftLimit(const MembershipSet& s, double p) {
  if (p <= s.a) return 0.0;
  if (p <= s.b) return (p - s.a) / (s.b - s.a);
  if (p <= s.c) return 1.0;
  if (p <= s.d) return (s.d - p) / (s.d - s.c);
  return 0.0;
}
double RightLimit(const MembershipSet& s, double p) {
  if (p < s.a) return 0.0;
  if (p < s.b) return (p - s.a) / (s.b - s.a);
  if (p < s.c) return 1.0;
  if (p < s.d) return (s.d - p) / (s.d - s.c);
  return 0.0;
}

// inf over the universe of max_i set_i(x). Between break points and crossings of two
// sloped edges the maximum is linear, so the infimum is a one-sided limit at one of them.
double LeastTopMembership(const FuzzyVariable& v) {
  struct Line {
    double at0, slope;
  };
  std::vector<double> x = {v.min, v.max};
  std::vector<Line> lines;
  for (const MembershipSet& s : v.sets) {
    x.insert(x.end(), {s.a, s.b, s.c, s.d});
    if (s.b > s.a) lines.push_back({-s.a / (s.b - s.a), 1.0 / (s.b - s.a)});
    if (s.d > s.c) lines.push_back({s.d / (s.d - s.c), -1.0 / (s.d - s.c)});
  }
  for (size_t i = 0; i < lines.size(); ++i)
    for (size_t j = i + 1; j < lines.size(); ++j)
      if (lines[i].slope != lines[j].slope)
        x.push_back((lines[j].at0 - lines[i].at0) / (lines[i].slope - lines[j].slope));
  double least = 1.0;
  for (double p : x) {
    if (!(p >= v.min && p <= v.max)) continue;
    double at = 0.0, left = 0.0, right = 0.0;
    for (const MembershipSet& s : v.sets) {
      at = std::max(at, s.Membership(p));
      left = std::max(left, LeftLimit(s, p));
      right = std::max(right, RightLimit(s, p));
    }
    least = std::min(least, at);
    if (p > v.min) least = std::min(least, left);
    if (p < v.max) least = std::min(least, right);
  }
  return least;
}

// An output set's edge inside the range: width r (0 = vertical); D, the largest |y - c|
// for y on it and c anywhere in the range; and the slope changes of the aggregate along
// it, at most 2 / r per interval on which the aggregate follows it. Every other clipped
// set is concave on its support, so it takes one interval out of the edge, and it splits
// the rest in two only if its support starts inside a rising edge (ends inside a falling
// one): 1 + that many intervals. A vertical edge on a range end is no edge of the
// integrand and is left out.
struct Edge {
  double r, far, turns;  // turns: the slope changes along the edge times r
};
std::vector<Edge> Edges(const FuzzyVariable& out) {
  std::vector<Edge> e;
  const auto far = [&](double lo, double hi) { return std::max(hi - out.min, out.max - lo); };
  for (size_t k = 0; k < out.sets.size(); ++k) {
    const MembershipSet& s = out.sets[k];
    double starts = 0.0, ends = 0.0;
    for (size_t j = 0; j < out.sets.size(); ++j) {
      if (j == k) continue;
      if (out.sets[j].a >= s.a && out.sets[j].a < s.b) starts += 1.0;
      if (out.sets[j].d > s.c && out.sets[j].d <= s.d) ends += 1.0;
    }
    if (!(s.a == s.b && s.a <= out.min)) e.push_back({s.b - s.a, far(s.a, s.b), 2.0 * (1.0 + starts)});
    if (!(s.c == s.d && s.d >= out.max)) e.push_back({s.d - s.c, far(s.c, s.d), 2.0 * (1.0 + ends)});
  }
  return e;
}

// The least area of the aggregate when the strongest rule fires at s: a set clipped at
// s has area s w - s^2 q / 2 (w its support, q its two edge widths).
double LeastArea(const FuzzyVariable& out, double s) {
  double least = kInf;
  for (const MembershipSet& t : out.sets) {
    const double w = t.d - t.a, q = (t.b - t.a) + (t.d - t.c);
    least = std::min(least, s * w - 0.5 * s * s * q);
  }
  return least;
}

// The bound's parts at top strength s (every set fires at s_k <= s). A "short" edge
// spans at most 2 cells and is charged to first order (h/2 per unit of variation: its
// rise, at most s, times the distance to the centroid; its cells' other content at the
// steepest long slope); a "long" one to second order (h^2/8 per unit of slope change,
// Edge::turns / r of it). Two valid ways to split: by width (short iff r <= h, whatever
// s) or by strength (short iff s_k r <= h; `s_class` is a strength inside the piece of s
// being bounded, which no h / r crosses).
struct BoundParts {
  double moment, area, lost;  // error of sum h (y - c) mu, of sum h mu, mass tolerances may change
};
BoundParts Parts(const std::vector<Edge>& edges, double range, double h, double s, double s_class, bool by_strength,
                 double eps) {
  auto is_long = [&](const Edge& e) { return by_strength ? s_class * e.r > h : e.r > h; };
  double slope = 0.0;  // steepest long edge
  for (const Edge& e : edges)
    if (is_long(e)) slope = std::max(slope, 1.0 / e.r);
  BoundParts p{0.25 * h * h * static_cast<double>(edges.size()) * s, 0.0, eps * range};
  for (const Edge& e : edges) {
    p.lost += 2.0 * (eps + h) * std::min(s, e.r > eps ? eps / e.r : 1.0);
    if (is_long(e)) {
      p.moment += 0.125 * h * h * e.turns * e.far / e.r;
      p.area += 0.125 * h * h * e.turns / e.r;
      continue;
    }
    const double near = std::min(range, e.far + h);
    const double rise = by_strength && e.r > 0.0 ? std::min(s, h / e.r) : s;
    p.moment += h * h * (s + near * slope) + 0.5 * h * near * rise;
    p.area += h * h * slope + 0.5 * h * rise;
  }
  return p;
}

// %.17g: every double round-trips exactly through text.
std::string G(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A bound for people to read.
std::string Deg(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.3g deg", v);
  return buf;
}

struct TermText {
  std::string fll_type, fis_type, values;
};

// A triangle when the core is one point, otherwise a trapezoid (shoulders included).
TermText Term(const MembershipSet& s) {
  if (s.b == s.c && s.a < s.b && s.c < s.d) return {"Triangle", "trimf", G(s.a) + " " + G(s.b) + " " + G(s.d)};
  return {"Trapezoid", "trapmf", G(s.a) + " " + G(s.b) + " " + G(s.c) + " " + G(s.d)};
}

struct VariableText {
  const char* name;
  const char* description;
  const FuzzyVariable* var;
  const std::array<const char*, kFuzzySets>* labels;
};

}  // namespace

CentroidSampling CentroidSamplingBound(const FuzzyParams& params, SpinClass spin, int resolution) {
  CentroidSampling out;
  out.resolution = std::max(1, resolution);
  const FuzzyVariable& tilt = params.For(spin).tilt_deg;
  const double sigma =
      std::min(LeastTopMembership(params.z_hp_cm), LeastTopMembership(params.For(spin).spin_per_s));
  if (!(sigma > 0.0)) {
    out.sampling_deg = out.tolerance_deg = kInf;
    return out;
  }
  const double range = tilt.max - tilt.min, h = range / out.resolution;
  const std::vector<Edge> edges = Edges(tilt);
  // Top strengths s in [sigma, 1], cut where an edge may turn long (s = h / r) and on a
  // 2% geometric grid. On each piece the error bounds are convex in s and the area
  // concave, so max(error at the ends) / min(area at the ends) bounds the piece.
  std::vector<double> cuts = {sigma, 1.0};
  for (const Edge& e : edges)
    if (e.r > 0.0 && h / e.r > sigma && h / e.r < 1.0) cuts.push_back(h / e.r);
  for (double x = sigma * 1.02; x < 1.0; x *= 1.02) cuts.push_back(x);
  std::sort(cuts.begin(), cuts.end());
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double s0 = cuts[i], s1 = cuts[i + 1], mid = 0.5 * (s0 + s1);  // s0 == s1 when sigma == 1
    double sampling = kInf, tolerance = kInf;
    for (bool by_strength : {false, true}) {
      const BoundParts p0 = Parts(edges, range, h, s0, mid, by_strength, kPeerTolerance);
      const BoundParts p1 = Parts(edges, range, h, s1, mid, by_strength, kPeerTolerance);
      const double area = std::min(LeastArea(tilt, s0) - p0.area, LeastArea(tilt, s1) - p1.area);
      const double moment = std::max(p0.moment, p1.moment), lost = std::max(p0.lost, p1.lost);
      if (area > 0.0) sampling = std::min(sampling, moment / area);
      if (area > lost) tolerance = std::min(tolerance, range * lost / (area - lost));
    }
    out.sampling_deg = std::max(out.sampling_deg, sampling);
    out.tolerance_deg = std::max(out.tolerance_deg, tolerance);
  }
  return out;
}

CentroidSampling ChooseCentroidResolution(const FuzzyParams& params, SpinClass spin, double max_sampling_deg) {
  // A 1% geometric grid: the bound is not monotone in N (an edge turning from steep to
  // resolved raises it), so the first grid point under the target is taken.
  for (double n = 16.0; n < kMaxCentroidResolution; n = std::ceil(n * 1.01)) {
    const CentroidSampling c = CentroidSamplingBound(params, spin, static_cast<int>(n));
    if (c.sampling_deg <= max_sampling_deg) return c;
  }
  return CentroidSamplingBound(params, spin, kMaxCentroidResolution);
}

std::string ToFll(const FuzzyParams& params, SpinClass spin, int resolution) {
  const CentroidSampling sampling = resolution > 0 ? CentroidSamplingBound(params, spin, resolution)
                                                   : ChooseCentroidResolution(params, spin);
  resolution = sampling.resolution;
  const SpinController& ctl = params.For(spin);
  const auto& out_labels = OutputLabels(spin);
  const std::string name = spin == SpinClass::kTop ? "topspin" : "backspin";
  std::string t;
  t += "Engine: " + name + "\n";
  t += "description: spinstrike racket tilt controller (Sun et al. 2024 Table " +
       std::string(spin == SpinClass::kTop ? "1" : "2") + "), exported by spinstrike export-fuzzy; Centroid " +
       std::to_string(resolution) + " keeps |fuzzylite - spinstrike| <= " + Deg(sampling.sampling_deg) +
       " (sampling) + " + Deg(sampling.tolerance_deg) + " (fuzzylite's 1e-6 tolerances)\n";
  const VariableText inputs[2] = {
      {"z_hp", "contact height on the hitting plane (cm)", &params.z_hp_cm, &kZLabels},
      {"spin", "spin strength |a_z/v_y| (1/s)", &ctl.spin_per_s, &kSpinLabels}};
  for (const auto& in : inputs) {
    t += std::string("InputVariable: ") + in.name + "\n";
    t += std::string("  description: ") + in.description + "\n";
    t += "  enabled: true\n";
    t += "  range: " + G(in.var->min) + " " + G(in.var->max) + "\n";
    t += "  lock-range: true\n";  // inputs are clamped to the universe, as ours are
    for (size_t i = 0; i < kFuzzySets; ++i) {
      const TermText term = Term(in.var->sets[i]);
      t += std::string("  term: ") + (*in.labels)[i] + " " + term.fll_type + " " + term.values + "\n";
    }
  }
  t += "OutputVariable: tilt\n";
  t += "  description: racket tilt (deg), + opens the face (normal up), - closes it\n";
  t += "  enabled: true\n";
  t += "  range: " + G(ctl.tilt_deg.min) + " " + G(ctl.tilt_deg.max) + "\n";
  t += "  lock-range: false\n";
  t += "  aggregation: Maximum\n";
  t += "  defuzzifier: Centroid " + std::to_string(resolution) + "\n";
  t += "  default: nan\n";
  t += "  lock-previous: false\n";
  for (size_t i = 0; i < kFuzzySets; ++i) {
    const TermText term = Term(ctl.tilt_deg.sets[i]);
    t += std::string("  term: ") + out_labels[i] + " " + term.fll_type + " " + term.values + "\n";
  }
  t += "RuleBlock: mamdani\n";
  t += "  enabled: true\n";
  t += "  conjunction: Minimum\n";
  t += "  disjunction: Maximum\n";
  t += "  implication: Minimum\n";
  t += "  activation: General\n";
  for (size_t i = 0; i < kFuzzySets; ++i)
    for (size_t j = 0; j < kFuzzySets; ++j)
      t += std::string("  rule: if z_hp is ") + kZLabels[i] + " and spin is " + kSpinLabels[j] + " then tilt is " +
           out_labels[static_cast<size_t>(ctl.rules[i][j])] + "\n";
  return t;
}

std::string ToFis(const FuzzyParams& params, SpinClass spin, int resolution) {
  const CentroidSampling sampling = resolution > 0 ? CentroidSamplingBound(params, spin, resolution)
                                                   : ChooseCentroidResolution(params, spin);
  resolution = sampling.resolution;
  const SpinController& ctl = params.For(spin);
  const auto& out_labels = OutputLabels(spin);
  const std::string name = spin == SpinClass::kTop ? "topspin" : "backspin";
  std::string t;
  t += "% spinstrike racket tilt controller, exported by spinstrike export-fuzzy.\n";
  t += "% Inputs outside their range must be clamped by the caller (FIS has no lock-range).\n";
  const FuzzyVariable& tilt = ctl.tilt_deg;
  const double half_cell = 0.5 * (tilt.max - tilt.min) / resolution;
  t += "% Evaluate with evalfisOptions('NumSamplePoints', " + std::to_string(resolution + 2) +
       "): the tilt Range is the universe [" + G(tilt.min) + ", " + G(tilt.max) + "] widened by half a cell (" +
       G(half_cell) + ") on each side, so those points are the midpoints of " + std::to_string(resolution) +
       " cells over the universe plus two outside every set, and |evalfis - spinstrike| <= " +
       Deg(sampling.sampling_deg) + ".\n";
  t += "[System]\nName='" + name + "'\nType='mamdani'\nVersion=2.0\nNumInputs=2\nNumOutputs=1\n";
  t += "NumRules=" + std::to_string(kFuzzySets * kFuzzySets) + "\n";
  t += "AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n";
  const VariableText vars[3] = {{"z_hp", "", &params.z_hp_cm, &kZLabels},
                                {"spin", "", &ctl.spin_per_s, &kSpinLabels},
                                {"tilt", "", &ctl.tilt_deg, &out_labels}};
  for (int v = 0; v < 3; ++v) {
    t += v < 2 ? "\n[Input" + std::to_string(v + 1) + "]\n" : std::string("\n[Output1]\n");
    t += std::string("Name='") + vars[v].name + "'\n";
    const double widen = v < 2 ? 0.0 : half_cell;
    t += "Range=[" + G(vars[v].var->min - widen) + " " + G(vars[v].var->max + widen) + "]\n";
    t += "NumMFs=" + std::to_string(kFuzzySets) + "\n";
    for (size_t i = 0; i < kFuzzySets; ++i) {
      const TermText term = Term(vars[v].var->sets[i]);
      t += "MF" + std::to_string(i + 1) + "='" + (*vars[v].labels)[i] + "':'" + term.fis_type + "',[" + term.values +
           "]\n";
    }
  }
  t += "\n[Rules]\n";
  for (size_t i = 0; i < kFuzzySets; ++i)
    for (size_t j = 0; j < kFuzzySets; ++j)
      t += std::to_string(i + 1) + " " + std::to_string(j + 1) + ", " + std::to_string(ctl.rules[i][j] + 1) +
           " (1) : 1\n";
  return t;
}

}  // namespace spinstrike
