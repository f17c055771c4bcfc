// Links the installed spinstrike runtime and integrates one bounce-free flight.
#include <spinstrike/physics.hpp>

#include <cstdio>

int main() {
  spinstrike::BallModel ball;
  spinstrike::BallState s;
  s.p_m = {0.0, 2.0, 0.3};
  s.v_mps = {0.0, -6.0, 1.0};
  for (int i = 0; i < 100; ++i) s = spinstrike::Rk4Step(ball, s, 1e-3);
  std::printf("y after 0.1 s: %.4f m\n", s.p_m.y());
  return s.p_m.y() < 2.0 ? 0 : 1;
}
