// spinstrike_fuzzy_io: the controllers as fuzzylite 6 FLL and MATLAB FIS text.
#include <cstdio>

#include "spinstrike/fuzzy.hpp"

namespace spinstrike {
namespace {

// %.17g: every double round-trips exactly through text.
std::string G(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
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

std::string ToFll(const FuzzyParams& params, SpinClass spin, int resolution) {
  const SpinController& ctl = params.For(spin);
  const auto& out_labels = OutputLabels(spin);
  const std::string name = spin == SpinClass::kTop ? "topspin" : "backspin";
  std::string t;
  t += "Engine: " + name + "\n";
  t += "description: spinstrike racket tilt controller (Sun et al. 2024 Table " +
       std::string(spin == SpinClass::kTop ? "1" : "2") + "), exported by spinstrike export-fuzzy\n";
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
  const SpinController& ctl = params.For(spin);
  const auto& out_labels = OutputLabels(spin);
  const std::string name = spin == SpinClass::kTop ? "topspin" : "backspin";
  std::string t;
  t += "% spinstrike racket tilt controller, exported by spinstrike export-fuzzy.\n";
  t += "% Inputs outside their range must be clamped by the caller (FIS has no lock-range).\n";
  t += "% Centroid resolution used by MATLAB's evalfis: " + std::to_string(resolution) + " points.\n";
  t += "[System]\nName='" + name + "'\nType='mamdani'\nVersion=2.0\nNumInputs=2\nNumOutputs=1\n";
  t += "NumRules=" + std::to_string(kFuzzySets * kFuzzySets) + "\n";
  t += "AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n";
  const VariableText vars[3] = {{"z_hp", "", &params.z_hp_cm, &kZLabels},
                                {"spin", "", &ctl.spin_per_s, &kSpinLabels},
                                {"tilt", "", &ctl.tilt_deg, &out_labels}};
  for (int v = 0; v < 3; ++v) {
    t += v < 2 ? "\n[Input" + std::to_string(v + 1) + "]\n" : std::string("\n[Output1]\n");
    t += std::string("Name='") + vars[v].name + "'\n";
    t += "Range=[" + G(vars[v].var->min) + " " + G(vars[v].var->max) + "]\n";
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
