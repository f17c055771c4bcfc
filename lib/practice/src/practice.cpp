// Practice rounds in the simulator: strike, learn from the outcomes, strike again
// (spinstrike_practice).
#include "spinstrike/practice.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/report.hpp"

namespace spinstrike {
namespace {

double Rate(const StrikeTable& t, const std::string& spin) {
  auto it = t.by_spin.find(spin);
  if (it == t.by_spin.end() || it->second.success + it->second.failed == 0) return std::nan("");
  return 100.0 * it->second.success / (it->second.success + it->second.failed);
}

std::string Cell(const StrikeTable& t, const std::string& spin) {
  auto it = t.by_spin.find(spin);
  if (it == t.by_spin.end()) return "—";
  const int n = it->second.success + it->second.failed;
  return report::Fixed(Rate(t, spin), 1) + " % (" + std::to_string(it->second.success) + "/" + std::to_string(n) + ")";
}

// One closed-loop run: `throws` serves from `seed` struck with `params` (and `plan`),
// strikes.csv and strikes.md into dir.
Result<StrikeTable> StrikeRun(const Scenario& scenario, const RuntimeParams& params, const StrikeModel& model,
                              const PracticeOptions& po, const PracticePlan& plan, int throws, std::uint64_t seed,
                              const std::string& dir, const std::string& title) {
  const std::string& command = po.command_line;
  auto striker = po.truth_error ? ClosedLoopStriker::CreateTruthPlusError(params, model, po.errors, seed)
                                : ClosedLoopStriker::Create(params, model);
  if (!striker) return striker.error();
  striker->SetPractice(plan);
  SimulationOptions opt;
  opt.out_dir = dir;
  opt.throws = throws;
  opt.seed = static_cast<long long>(seed);
  opt.command_line = command;
  opt.on_throw = [&striker](const SimulatedThrow& th, const std::vector<WorldPoint>& observed) {
    striker->Strike(th, observed);
    return Status::Ok();
  };
  auto sim = RunSimulation(scenario, opt);
  if (!sim) return sim.error();
  if (Status st = striker->WriteCsv(JoinPath(dir, "strikes.csv")); !st) return st.error();
  report::Markdown doc;
  doc.Heading(1, title);
  doc.Paragraph("Command: `" + command + "`; serves: seed " + std::to_string(seed) + ", " + std::to_string(throws) +
                " kept throws.");
  doc.Paragraph(striker->table().BriefReport());
  if (Status st = WriteFileAtomically(JoinPath(dir, "strikes.md"), doc.text() + striker->table().Markdown()); !st)
    return st.error();
  return striker->table();
}

}  // namespace

Violations PracticeOptions::Validate() const {
  Violations out = learning.Validate();
  if (rounds < 1 || rounds > 100) out.push_back("--practice-rounds: expected 1..100");
  if (round_throws < 10) out.push_back("--throws (per practice round): expected >= 10");
  if (eval_throws < 1) out.push_back("--eval-throws: expected >= 1");
  if (eval_seed > seed && eval_seed <= seed + static_cast<std::uint64_t>(rounds))
    out.push_back("--eval-seed: equals a practice round's seed (seed + 1 .. seed + rounds); the judgement needs fresh serves");
  if (out_dir.empty()) out.push_back("out_dir: expected a folder");
  return out;
}

Result<PracticeSummary> RunPracticeRounds(const Scenario& scenario, const RuntimeParams& params,
                                          const StrikeModel& model, const PracticeOptions& opt) {
  if (Violations v = opt.Validate(); !v.empty()) return ViolationError("practice options", v);
  auto say = [&opt](const std::string& line) {
    if (opt.progress) opt.progress(line);
  };
  PracticeSummary sum;
  RuntimeParams current = params;
  PracticePlan plan;  // the first round is played with the start sets as they are
  {
    say("start sets: judged on " + std::to_string(opt.eval_throws) + " serves");
    auto eval = StrikeRun(scenario, current, model, opt, {}, opt.eval_throws, opt.eval_seed,
                          JoinPath(opt.out_dir, "start"), "Start sets on the judgement's serves");
    if (!eval) return eval.error();
    PracticeRound r0;
    r0.evaluation = *eval;
    sum.rounds.push_back(r0);
  }
  std::vector<StrikeOutcome> logged;
  for (int r = 1; r <= opt.rounds; ++r) {
    const std::string dir = JoinPath(opt.out_dir, "round-" + std::to_string(r));
    PracticeRound round;
    round.round = r;
    auto share = [](const std::vector<double>& o) {
      int n = 0;
      for (double v : o) n += v != 0.0;
      return o.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(o.size());
    };
    round.explore_top = share(plan.top_offsets_deg);
    round.explore_back = share(plan.back_offsets_deg);
    say("round " + std::to_string(r) + ": practice on " + std::to_string(opt.round_throws) + " serves");
    auto practice = StrikeRun(scenario, current, model, opt, plan, opt.round_throws,
                              opt.seed + static_cast<std::uint64_t>(r), JoinPath(dir, "practice"),
                              "Practice round " + std::to_string(r));
    if (!practice) return practice.error();
    round.practice = *practice;
    // What a robot has: its strikes log, read back as tune-fuzzy --strikes reads it.
    if (Status st = ReadStrikeOutcomes(JoinPath(JoinPath(dir, "practice"), "strikes.csv"), &logged, nullptr); !st)
      return st.error();
    auto learned = TuneFromStrikes(current.fuzzy, logged, current.robot, opt.learning);
    if (!learned) return Error{"round " + std::to_string(r) + ": " + learned.error().message};
    round.learned = *learned;
    if (Status st = SaveFuzzyParams(JoinPath(dir, "fuzzy.yml"), learned->tuned, opt.command_line, {}); !st)
      return st.error();
    if (Status st = SavePracticePlan(JoinPath(dir, "practice.yml"), learned->practice,
                                     "tilt offsets of practice round " + std::to_string(r + 1), opt.command_line, {});
        !st)
      return st.error();
    if (Status st = WriteStrikeLearningReport(JoinPath(dir, "report"), *learned, logged, opt.command_line); !st)
      return st.error();
    current.fuzzy = learned->tuned;
    plan = learned->practice;
    say("round " + std::to_string(r) + ": learned sets judged on " + std::to_string(opt.eval_throws) + " serves");
    auto eval = StrikeRun(scenario, current, model, opt, {}, opt.eval_throws, opt.eval_seed, JoinPath(dir, "eval"),
                          "Sets learned after practice round " + std::to_string(r));
    if (!eval) return eval.error();
    round.evaluation = *eval;
    say("round " + std::to_string(r) + ": " + eval->BriefReport());
    sum.rounds.push_back(round);
  }
  return sum;
}

std::string PracticeSummary::BriefReport() const {
  std::ostringstream ss;
  ss << "practice: judged success (top / back) by round:";
  for (const PracticeRound& r : rounds)
    ss << " " << r.round << ": " << report::Fixed(Rate(r.evaluation, "top"), 1) << " / "
       << report::Fixed(Rate(r.evaluation, "back"), 1) << (r.round + 1 < static_cast<int>(rounds.size()) ? ";" : "");
  return ss.str();
}

std::string PracticeSummary::Markdown() const {
  std::ostringstream ss;
  ss << "| round | strikes logged (top / back) | practice: explored share top / back | practice success top | back | "
        "judged after the round: top | back | window half width learned top / back (deg) |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const PracticeRound& r : rounds) {
    if (r.round == 0) {
      ss << "| start sets | — | — | — | — | " << Cell(r.evaluation, "top") << " | " << Cell(r.evaluation, "back")
         << " | — |\n";
      continue;
    }
    ss << "| " << r.round << " | " << r.learned.top.logged << " / " << r.learned.back.logged << " | "
       << report::Fixed(100.0 * r.explore_top, 0) << " % / " << report::Fixed(100.0 * r.explore_back, 0) << " % | "
       << Cell(r.practice, "top") << " | " << Cell(r.practice, "back") << " | " << Cell(r.evaluation, "top") << " | "
       << Cell(r.evaluation, "back") << " | "
       << (r.learned.top.learned ? report::Fixed(r.learned.top.model.half_width_deg, 1) : "—") << " / "
       << (r.learned.back.learned ? report::Fixed(r.learned.back.model.half_width_deg, 1) : "—") << " |\n";
  }
  return ss.str();
}

Status WritePracticeReport(const std::string& dir, const PracticeSummary& sum, const std::string& command) {
  if (Status st = EnsureDirectory(dir); !st) return st;
  report::Markdown doc;
  doc.Heading(1, "Practice rounds: the tilt sets learned from strike outcomes");
  doc.Paragraph("Command: `" + command + "`");
  doc.Paragraph(sum.BriefReport() + ".");
  doc.Paragraph(
      "Each round strikes fresh serves with the current sets (plus the practice plan's exploration offsets), "
      "learns new sets and the next plan from every strike logged so far (tune-fuzzy --strikes: outcomes only, "
      "no truth), and the new sets are judged on the same other serves every round, without exploration "
      "(docs/strike-learning.md).");
  doc.Paragraph(sum.Markdown());
  report::Plot plot;
  plot.title = "Judged success after each practice round";
  plot.x_label = "practice round (0: start sets)";
  plot.y_label = "success (%)";
  plot.y_min = 0;
  plot.y_max = 125;  // headroom for the legend above the curves
  for (const auto& [spin, color] : {std::pair{"top", 0}, {"back", 1}}) {
    report::Series s;
    s.label = std::string(spin) + "spin";
    s.color = color;
    s.style = report::Series::Style::kLinePoints;
    for (const PracticeRound& r : sum.rounds) {
      s.x.push_back(r.round);
      s.y.push_back(Rate(r.evaluation, spin));
    }
    plot.series.push_back(s);
  }
  if (Status st = report::WritePng(plot, JoinPath(dir, "practice.png")); !st) return st;
  doc.Image("practice.png", "success per practice round");
  return doc.Write(JoinPath(dir, "practice.md"));
}

}  // namespace spinstrike
