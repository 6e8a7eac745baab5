// Host benchmark (docs/performance.md, "Quality evaluator"): nanoseconds per evaluation of the
// board's quality evaluator against the fuzzylite 6 chain (the same table, three engines chained
// through their crisp outputs) on the same inputs. Goal: the board code at least 20 times faster.
//
//   quality_bench [--inputs N] [--rounds R] [--min-speedup X]
// Prints one line per contender, the ratio and the largest disagreement; exits 1 if any score
// differs by 1e-3 or more, or if the speed-up is below --min-speedup (default 0: no check).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "fuzzylite_chain.hpp"
#include "quality/quality.hpp"

namespace ftskill {
// ftskill's host contract handler is not linked here; the evaluator has no contract to break.
[[noreturn]] void contract_violation(const char* file, int line) {
  std::fprintf(stderr, "contract violation at %s:%d\n", file, line);
  std::abort();
}
}  // namespace ftskill

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  using namespace ftskill::quality;
  int inputs = 20000, rounds = 5;
  double min_speedup = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--inputs")) inputs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--rounds")) rounds = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--min-speedup")) min_speedup = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "quality_bench: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (inputs <= 0 || rounds <= 0) {
    std::fprintf(stderr, "quality_bench: --inputs and --rounds must be positive\n");
    return 2;
  }
  // Steps of an insertion: forces within the 10 N stop, depths over the 30 mm hole, steps up to
  // the seed's 5/3 mm (seeded).
  std::mt19937 rng(18);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<StepInputs> steps(static_cast<std::size_t>(inputs));
  for (auto& s : steps) s = {-10.0f + 20.0f * u(rng), -10.0f + 20.0f * u(rng), 30.0f * u(rng), -0.2f + 1.9f * u(rng)};

  QualityEvaluator board;
  ftskill::quality::oracle::FuzzyliteChain chain(board.table());

  double worst = 0;
  for (const StepInputs& s : steps) {
    const double ours = board.evaluate(s).score.value;
    const double theirs = chain.evaluate(s.fy, s.fz, s.z, s.dz).quality;
    worst = std::max(worst, std::fabs(ours - theirs));
  }

  // Interleaved rounds so that machine load hits both alike; the best round of each is reported.
  double best_board = 1e30, best_fl = 1e30;
  volatile float sink = 0;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = Clock::now();
    float acc = 0;
    for (const StepInputs& s : steps) acc += board.evaluate(s).score.value;
    auto t1 = Clock::now();
    double acc_fl = 0;
    for (const StepInputs& s : steps) acc_fl += chain.evaluate(s.fy, s.fz, s.z, s.dz).quality;
    auto t2 = Clock::now();
    sink = sink + acc + static_cast<float>(acc_fl);
    best_board = std::min(best_board, std::chrono::duration<double, std::nano>(t1 - t0).count() / inputs);
    best_fl = std::min(best_fl, std::chrono::duration<double, std::nano>(t2 - t1).count() / inputs);
  }
  const double speedup = best_fl / best_board;
  std::printf("quality.host board_float ns_per_evaluation=%.1f inputs=%d rounds=%d\n", best_board, inputs, rounds);
  std::printf("quality.host fuzzylite6_chain ns_per_evaluation=%.1f inputs=%d rounds=%d\n", best_fl, inputs, rounds);
  std::printf("quality.host speedup=%.1f (goal >= 20) max_difference=%.3g (goal < 1e-3)\n", speedup, worst);
  if (!(worst < 1e-3)) return 1;
  if (speedup < min_speedup) {
    std::printf("quality.host speed-up below --min-speedup %.1f\n", min_speedup);
    return 1;
  }
  return 0;
}
