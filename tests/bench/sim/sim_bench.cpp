// sim_bench [ROUNDS]: the naive rule controller (ports/linux/sim/rule_controller.hpp) on the four
// Table I offsets, ROUNDS times, for each peg; prints one line a peg:
//   bench sim.PEG steps_per_s=N insertions_per_s=X success=K/N motions_mean=M steps_per_motion=S
//             alignment_mean=A peak_force_n=F peak_torque_nm=T
// Wall-clock time of physics plus the rule controller (the controller's share is negligible):
// the upper bound of `ftskill sim` throughput before the firmware core and the CAN bus are added.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "sim/cell.hpp"
#include "sim/rule_controller.hpp"

using namespace ftskill::sim;

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  if (rounds < 1) {
    std::fprintf(stderr, "sim_bench: ROUNDS must be a positive integer, not '%s'\n", argv[1]);
    return 2;
  }
  const Offset offsets[4] = {{0.7, 0.8, 0.8}, {-0.8, 1.1, -0.8}, {-0.7, -0.5, 0.8}, {0.8, -0.9, -0.8}};
  for (PegShape shape : {PegShape::kSquare, PegShape::kCircle, PegShape::kRadiusedSquare}) {
    SceneParams p;
    p.peg = shape;
    Cell cell(p);
    long long steps = 0, motions = 0, alignment = 0;
    double peak_f = 0, peak_m = 0;
    int ok = 0, n = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < rounds; ++r) {
      for (Offset o : offsets) {
        if (shape == PegShape::kCircle) o.drz_deg = 0;
        const EpisodeResult e = run_rule_episode(cell, o);
        steps += e.physics_steps;
        motions += e.total_motions;
        alignment += e.alignment_motions;
        peak_f = e.peak_force_n > peak_f ? e.peak_force_n : peak_f;
        peak_m = e.peak_torque_nm > peak_m ? e.peak_torque_nm : peak_m;
        ok += e.inserted ? 1 : 0;
        ++n;
      }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("bench sim.%s steps_per_s=%.0f insertions_per_s=%.2f success=%d/%d motions_mean=%.1f "
                "steps_per_motion=%.1f alignment_mean=%.1f peak_force_n=%.2f peak_torque_nm=%.3f\n",
                to_string(shape), steps / s, n / s, ok, n, double(motions) / n, double(steps) / motions,
                double(alignment) / n, peak_f, peak_m);
  }
  return 0;
}
