// control_loop_example PARAMS_DIR POSITIONS_CSV — what the robot's control program does
// with spinstrike: load and validate the parameter folder once (offline code, may
// allocate), create the controller, then per camera frame call Update (noexcept, no
// allocation) and act on its events: arm the joints when a command is planned, update the
// targets while it is refined, start the swing at swing_start_ms once committed. Here the
// "camera" is a positions log (frame,t_ms,x_cm,y_cm,z_cm) and "acting" is printing; the
// worst Update time is reported. Links spinstrike::runtime and spinstrike::params only.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/runtime.hpp"

int main(int argc, char** argv) {
  using namespace spinstrike;
  if (argc != 3) {
    std::fprintf(stderr, "usage: control_loop_example PARAMS_DIR POSITIONS_CSV\n");
    return 2;
  }
  // Start-up (not real time).
  auto params = LoadParamFolder(argv[1], {ParamFileKind::kRegressors, ParamFileKind::kFuzzy, ParamFileKind::kRobot});
  if (!params) return std::fprintf(stderr, "%s\n", params.error().message.c_str()), 1;
  auto created = Controller::Create(params->runtime);
  if (!created) return std::fprintf(stderr, "%s\n", created.error().message.c_str()), 1;
  Controller& controller = **created;
  auto log = CsvReader::Open(argv[2], {"t_ms", "x_cm", "y_cm", "z_cm"});
  if (!log) return std::fprintf(stderr, "%s\n", log.error().message.c_str()), 1;
  const int col[4] = {log->Column("t_ms"), log->Column("x_cm"), log->Column("y_cm"), log->Column("z_cm")};

  // The loop (real time): one Update per frame.
  double worst_us = 0;
  for (auto more = log->Next(); more && *more; more = log->Next()) {
    double v[4];
    for (int i = 0; i < 4; ++i) {
      auto n = log->Number(col[i]);
      if (!n) return std::fprintf(stderr, "%s\n", n.error().message.c_str()), 1;
      v[i] = *n;
    }
    const Frame frame{v[0], std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]), v[1], v[2], v[3]};
    const auto t0 = std::chrono::steady_clock::now();
    const FrameStatus status = controller.Update(frame);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    worst_us = us > worst_us ? us : worst_us;
    const unsigned ev = controller.events();
    const StrikeCommand& c = controller.command();
    if (status == FrameStatus::kImpossibleJump) std::printf("%9.1f ms  frame rejected: %s\n", frame.t_ms, ToString(status));
    if (ev & kEventPlanned)
      std::printf("%9.1f ms  plan: %s spin, contact (%.1f, %.1f) cm at %.1f ms, tilt %.1f deg, rail %.1f cm, "
                  "swing at %.1f ms%s\n",
                  frame.t_ms, ToString(c.spin), c.primary.x_hp_cm, c.primary.z_hp_cm, c.t_contact_ms, c.tilt_deg,
                  c.plan.rail_x_cm, c.plan.swing_start_ms, c.ok ? "" : " (not reachable)");
    if (ev & kEventCommitted)
      std::printf("%9.1f ms  commit: contact (%.1f, %.1f) cm at %.1f ms, swing at %.1f ms\n", frame.t_ms,
                  c.refined.x_hp_cm, c.refined.z_hp_cm, c.t_contact_ms, c.plan.swing_start_ms);
  }
  controller.Finish();
  std::printf("worst Update: %.1f us\n", worst_us);
  return 0;
}
