// The integer map against the double-precision SOM of the SOM_PAK manual (som_reference.hpp).
//
// 1. On the same weights the two find the same winner and the same squared distance for every
//    sample, ties included, at the board's 32 x 32 x 8, the seed's 22 x 15 x 6 and an odd input
//    count: the integer distance is exact (som.hpp, NUMBER FORMAT 3.) and so is the double one
//    on these values, so nothing but an error in the integer map can make them differ.
// 2. Training, from the same initial weights on the same samples with SOM_PAK's example schedule
//    (ordering 1,000 steps, alpha 0.05, radius from 6; tuning 10,000 steps, alpha 0.02, radius
//    from 2) on a 12 x 9 map of 6 inputs, 8 clusters, for rect and hexa, bubble and gaussian,
//    3 seeds each. The two cannot agree to the last bit: the integer map stores weights on the
//    1 LSB grid (an update below half an LSB is lost, one between 1/2 and 3/2 LSB becomes 1),
//    rounds alpha(t) and radius(t) down to 2^-15 and 2^-16 and reads the gaussian from the table.
//    When a sample falls within that rounding of a tie, the maps pick different winners, move
//    different units and from then on are two different (equally good) maps. So two checks:
//    a. Lockstep: at a step where the reference's own winner differs from the map's, the
//       reference must rate the map's winner within 2 E of its own (E the largest weight
//       difference then: the triangle inequality allows no more, so anything else is a wrong
//       best match), and it then uses the map's winner, so that the comparison goes on with the
//       same decisions and measures the arithmetic alone. Required (measured in docs/som.md,
//       "Agreement with the reference"): the reference's own winner in >= 95 % of the steps;
//       E at most 32 LSB (bubble) or 256 LSB (gaussian, whose tail of sub-LSB updates the grid
//       loses) over the whole run; on 1,000 held-out samples the same winner for >= 97 %
//       (bubble) or >= 93 % (gaussian) and the same label (each map labelled by majority of the
//       training samples its units win) for >= 99 %.
//    b. Alone: each takes its own winners all along. Winners then agree by chance only (measured
//       15-97 %), but the maps must be as good: held-out accuracy against the clusters within 1
//       point, mean quantization error within 2 %.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

#include "som/som.hpp"
#include "som_reference.hpp"
#include "som_test_data.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::som;

namespace {

int status(Status s) { return static_cast<int>(s); }

// The tolerances (see the top of this file and docs/som.md, "Agreement with the reference").
constexpr double kLockstepOwnWinner = 0.95;
constexpr double kLockstepMaxWeightLsb[2] = {32.0, 256.0};     // bubble, gaussian
constexpr double kLockstepHeldOutWinners[2] = {0.97, 0.93};
constexpr double kLockstepHeldOutLabels = 0.99;
constexpr double kIndependentAccuracy = 0.01;
constexpr double kIndependentQuantization = 0.02;

template <typename M>
test::SomReference reference_of(const M& map, bool gaussian) {
  const Shape& s = map.shape();
  test::SomReference ref(s.width, s.height, s.inputs, s.topology == Topology::kHexa, gaussian);
  for (int i = 0; i < map.units(); ++i) {
    const Component* w = map.weights(static_cast<UnitIndex>(i));
    ref.code(static_cast<std::size_t>(i)) = test::to_full_scales(std::vector<Component>(w, w + s.inputs));
  }
  return ref;
}

// Random weights, then copies of some units into later ones so that exact ties occur.
template <typename M>
void random_weights_with_ties(M& map, test::SomRng& rng) {
  CHECK_TRUE(test::random_weights(map, rng));
  for (int n = 0; n < map.units() / 8; ++n) {
    const int from = rng.between(0, map.units() - 2);
    const int to = rng.between(from + 1, map.units() - 1);
    typename M::Input w = {};
    std::copy(map.weights(static_cast<UnitIndex>(from)), map.weights(static_cast<UnitIndex>(from)) + map.inputs(), w);
    CHECK_EQUAL(status(Status::kOk), status(map.set_weights(static_cast<UnitIndex>(to), w)));
  }
}

template <int W, int H, int N>
void check_same_winners(Topology topology, int inputs, std::uint32_t seed) {
  using Map = SelfOrganizingMap<W, H, N>;
  auto map = std::make_unique<Map>();
  CHECK_EQUAL(status(Status::kOk), status(map->reshape(Shape{W, H, static_cast<std::uint8_t>(inputs), topology})));
  test::SomRng rng(seed);
  random_weights_with_ties(*map, rng);
  for (int i = 0; i < map->units(); ++i) {
    CHECK_EQUAL(status(Status::kOk), status(map->set_label(static_cast<UnitIndex>(i), static_cast<Label>(rng.between(0, 12)))));
  }
  const test::SomReference ref = reference_of(*map, false);
  int ties = 0;
  for (int s = 0; s < 3000; ++s) {
    std::vector<Component> x(static_cast<std::size_t>(inputs));
    const int kind = s % 3;
    if (kind == 0) {  // exactly on a unit (often one with a copy: a tie)
      const Component* w = map->weights(static_cast<UnitIndex>(rng.between(0, map->units() - 1)));
      std::copy(w, w + inputs, x.begin());
    } else {  // anywhere, with a share of components at full scale of either sign
      for (auto& c : x) {
        const int pick = rng.between(0, 9);
        c = pick == 0 ? kComponentMin : (pick == 1 ? kComponentMax : rng.component());
      }
    }
    typename Map::Input in;
    test::to_input(x, in);
    const Match m = map->best_match(in);
    double best = 0.0;
    const std::size_t want = ref.winner(test::to_full_scales(x), &best);
    CHECK_EQUAL(want, m.unit);
    DOUBLES_EQUAL(best * 268435456.0, static_cast<double>(m.squared_distance), 0.0);  // 2^28 LSB² a full scale²
    CHECK_EQUAL(map->label(static_cast<UnitIndex>(want)), m.label);
    for (std::size_t i = want + 1; i < ref.units(); ++i) {
      if (ref.squared_distance(test::to_full_scales(x), i) == best) {
        ++ties;
        break;
      }
    }
  }
  CHECK(ties > 100);  // the ties were really there
}

// Majority label of the training samples each unit wins; kUnlabelled for a unit that wins none.
// Ties between classes go to the smaller class. winners[s] is the unit sample s won.
std::vector<int> majority_labels(const std::vector<std::size_t>& winners, const std::vector<test::SomSample>& data,
                                 std::size_t units) {
  std::vector<std::map<int, int>> votes(units);
  for (std::size_t s = 0; s < data.size(); ++s) ++votes[winners[s]][data[s].label];
  std::vector<int> label(units, kUnlabelled);
  for (std::size_t i = 0; i < units; ++i) {
    int best = 0;
    for (const auto& [cls, n] : votes[i]) {
      if (n > best) {
        best = n;
        label[i] = cls;
      }
    }
  }
  return label;
}

constexpr int kW = 12, kH = 9, kN = 6;
using TrainedMap = SelfOrganizingMap<kW, kH, kN>;

// The two maps of one comparison, from the same initial weights, and the data.
struct Pair {
  std::unique_ptr<TrainedMap> map{new TrainedMap()};
  test::SomReference ref{kW, kH, kN, false, false};
  std::vector<test::SomSample> train, held_out;
};

Pair make_pair(Topology topology, Neighbourhood neighbourhood, std::uint32_t seed) {
  Pair p;
  CHECK_EQUAL(status(Status::kOk), status(p.map->reshape(Shape{kW, kH, kN, topology})));
  test::SomRng rng(seed);
  for (int i = 0; i < p.map->units(); ++i) {
    TrainedMap::Input w = {};
    for (auto& c : w) c = static_cast<Component>(rng.between(-8192, 8192));
    CHECK_EQUAL(status(Status::kOk), status(p.map->set_weights(static_cast<UnitIndex>(i), w)));
  }
  p.ref = reference_of(*p.map, neighbourhood == Neighbourhood::kGaussian);
  p.train = test::clustered(3000, 8, kN, 1500, seed, seed + 100);
  p.held_out = test::clustered(1000, 8, kN, 1500, seed, seed + 200);  // same centres, other samples
  return p;
}

// The largest ||w_i - v_i|| over the units, in LSB.
double max_weight_difference(const Pair& p) {
  double worst = 0.0;
  for (int i = 0; i < p.map->units(); ++i) {
    double s = 0.0;
    for (int k = 0; k < kN; ++k) {
      const double d = p.map->weights(static_cast<UnitIndex>(i))[k] -
                       p.ref.code(static_cast<std::size_t>(i))[static_cast<std::size_t>(k)] * kFullScale;
      s += d * d;
    }
    worst = std::max(worst, std::sqrt(s));
  }
  return worst;
}

// SOM_PAK's example schedule: ordering, then tuning.
struct Phase {
  std::uint32_t steps;
  double alpha, radius;
};
constexpr Phase kPhases[] = {{1000, 0.05, 6.0}, {10000, 0.02, 2.0}};

struct Agreement {
  double own_winner = 0;       // share of training steps where the reference chose as the map
  double max_weight_lsb = 0;   // E over the whole run: the largest ||w_i - v_i||, LSB
  int not_near_tie = 0;        // steps with different winners that were not near ties
  double test_winners = 0;     // share of held-out samples with the same winner
  double test_labels = 0;      // share with the same label
  double map_accuracy = 0;     // held-out samples whose label is their cluster, integer map
  double ref_accuracy = 0;     // the same, reference
  double map_qe = 0;           // mean best-match distance on the held-out samples, LSB
  double ref_qe = 0;
};

// Trains both maps. follow: at a step where the reference's own winner differs from the map's,
// check that it is a near tie and let the reference use the map's winner, so that the two keep
// comparing the arithmetic; otherwise each takes its own winners all along.
void train_pair(Pair& p, Neighbourhood neighbourhood, bool follow, Agreement& a) {
  long own = 0, steps = 0;
  std::size_t next = 0;
  for (const Phase& ph : kPhases) {
    TrainingConfig c;
    c.enabled = true;
    c.neighbourhood = neighbourhood;
    c.steps = ph.steps;
    c.alpha = unorm_from_float(static_cast<float>(ph.alpha));
    c.radius_q16 = static_cast<std::uint32_t>(ph.radius * 65536.0);
    CHECK_EQUAL(status(Status::kOk), status(p.map->configure_training(c)));
    const double alpha0 = c.alpha / 32768.0, radius0 = c.radius_q16 / 65536.0;  // the same start values
    for (std::uint32_t t = 0; t < ph.steps; ++t, next = (next + 1) % p.train.size()) {
      const double e = follow ? max_weight_difference(p) : 0.0;
      a.max_weight_lsb = std::max(a.max_weight_lsb, e);
      TrainedMap::Input x;
      test::to_input(p.train[next].x, x);
      CHECK_EQUAL(status(Status::kOk), status(p.map->train(x)));
      const std::size_t mine = p.map->training_state().winner;
      const std::vector<double> xd = test::to_full_scales(p.train[next].x);
      const std::size_t theirs = p.ref.winner(xd);
      own += mine == theirs ? 1 : 0;
      ++steps;
      if (follow && mine != theirs) {
        // Triangle inequality: the map's winner is within 2E of the reference's own, else the
        // map's best match is wrong.
        const double dm = std::sqrt(p.ref.squared_distance(xd, mine)) * kFullScale;
        const double dt = std::sqrt(p.ref.squared_distance(xd, theirs)) * kFullScale;
        if (dm - dt > 2.0 * e + 1e-6) ++a.not_near_tie;
      }
      p.ref.train(xd, t, ph.steps, alpha0, radius0, follow ? mine : test::SomReference::kOwnWinner);
    }
  }
  a.own_winner = static_cast<double>(own) / static_cast<double>(steps);
  a.max_weight_lsb = std::max(a.max_weight_lsb, max_weight_difference(p));
}

// Labels both maps by majority of the training samples, then compares them on the held-out ones.
void compare_on_held_out(const Pair& p, Agreement& a) {
  std::vector<std::size_t> win_map, win_ref;
  for (const auto& s : p.train) {
    TrainedMap::Input x;
    test::to_input(s.x, x);
    win_map.push_back(p.map->best_match(x).unit);
    win_ref.push_back(p.ref.winner(test::to_full_scales(s.x)));
  }
  const std::vector<int> label_map = majority_labels(win_map, p.train, p.ref.units());
  const std::vector<int> label_ref = majority_labels(win_ref, p.train, p.ref.units());
  int same_winner = 0, same_label = 0, map_right = 0, ref_right = 0;
  double map_qe = 0.0, ref_qe = 0.0;
  for (const auto& s : p.held_out) {
    TrainedMap::Input x;
    test::to_input(s.x, x);
    const Match m = p.map->best_match(x);
    double best = 0.0;
    const std::size_t v = p.ref.winner(test::to_full_scales(s.x), &best);
    same_winner += m.unit == v ? 1 : 0;
    same_label += label_map[m.unit] == label_ref[v] ? 1 : 0;
    map_right += label_map[m.unit] == s.label ? 1 : 0;
    ref_right += label_ref[v] == s.label ? 1 : 0;
    map_qe += std::sqrt(static_cast<double>(m.squared_distance));
    ref_qe += std::sqrt(best) * kFullScale;
  }
  const double n = static_cast<double>(p.held_out.size());
  a.test_winners = same_winner / n;
  a.test_labels = same_label / n;
  a.map_accuracy = map_right / n;
  a.ref_accuracy = ref_right / n;
  a.map_qe = map_qe / n;
  a.ref_qe = ref_qe / n;
}

const char* name_of(Topology t, Neighbourhood n) {
  if (t == Topology::kHexa) return n == Neighbourhood::kGaussian ? "hexa gaussian" : "hexa bubble";
  return n == Neighbourhood::kGaussian ? "rect gaussian" : "rect bubble";
}

// One comparison of the two maps for one seed: make, train (lockstep or alone), compare.
Agreement run_pair(Topology topology, Neighbourhood neighbourhood, std::uint32_t seed, bool follow) {
  Pair p = make_pair(topology, neighbourhood, seed);
  Agreement a;
  train_pair(p, neighbourhood, follow, a);
  compare_on_held_out(p, a);
  return a;
}

void check_lockstep(Topology topology, Neighbourhood neighbourhood) {
  const int g = neighbourhood == Neighbourhood::kGaussian ? 1 : 0;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Agreement a = run_pair(topology, neighbourhood, seed, true);
    std::printf("\n  lockstep %s seed %u: own winner %.4f, max weight difference %.1f LSB, held-out winners %.4f, labels %.4f",
                name_of(topology, neighbourhood), seed, a.own_winner, a.max_weight_lsb, a.test_winners, a.test_labels);
    CHECK_EQUAL(0, a.not_near_tie);
    CHECK(a.own_winner >= kLockstepOwnWinner);
    CHECK(a.max_weight_lsb <= kLockstepMaxWeightLsb[g]);
    CHECK(a.test_winners >= kLockstepHeldOutWinners[g]);
    CHECK(a.test_labels >= kLockstepHeldOutLabels);
  }
}

void check_alone(Topology topology, Neighbourhood neighbourhood) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Agreement a = run_pair(topology, neighbourhood, seed, false);
    std::printf("\n  independent %s seed %u: same winner in training %.4f, held-out winners %.4f, labels %.4f, "
                "accuracy %.4f / %.4f, quantization error %.1f / %.1f LSB",
                name_of(topology, neighbourhood), seed, a.own_winner, a.test_winners, a.test_labels, a.map_accuracy,
                a.ref_accuracy, a.map_qe, a.ref_qe);
    CHECK(std::fabs(a.map_accuracy - a.ref_accuracy) <= kIndependentAccuracy);
    CHECK(std::fabs(a.map_qe - a.ref_qe) <= kIndependentQuantization * a.ref_qe);
  }
}

}  // namespace

TEST_GROUP(SomAgainstReference){};

TEST(SomAgainstReference, SameWinnersAndDistancesOnTheBoardCapacity) {
  check_same_winners<32, 32, 8>(Topology::kHexa, 8, 41);
}

TEST(SomAgainstReference, SameWinnersAndDistancesOnTheSeedsMap) {
  check_same_winners<22, 15, 6>(Topology::kRect, 6, 42);
}

TEST(SomAgainstReference, SameWinnersAndDistancesWithAnOddInputCount) {
  check_same_winners<10, 7, 8>(Topology::kRect, 5, 43);
}

TEST(SomAgainstReference, RectBubbleTrainingFollowsTheReference) { check_lockstep(Topology::kRect, Neighbourhood::kBubble); }
TEST(SomAgainstReference, RectGaussianTrainingFollowsTheReference) { check_lockstep(Topology::kRect, Neighbourhood::kGaussian); }
TEST(SomAgainstReference, HexaBubbleTrainingFollowsTheReference) { check_lockstep(Topology::kHexa, Neighbourhood::kBubble); }
TEST(SomAgainstReference, HexaGaussianTrainingFollowsTheReference) { check_lockstep(Topology::kHexa, Neighbourhood::kGaussian); }

TEST(SomAgainstReference, RectBubbleTrainedAloneLabelsAsWell) { check_alone(Topology::kRect, Neighbourhood::kBubble); }
TEST(SomAgainstReference, RectGaussianTrainedAloneLabelsAsWell) { check_alone(Topology::kRect, Neighbourhood::kGaussian); }
TEST(SomAgainstReference, HexaBubbleTrainedAloneLabelsAsWell) { check_alone(Topology::kHexa, Neighbourhood::kBubble); }
TEST(SomAgainstReference, HexaGaussianTrainedAloneLabelsAsWell) { check_alone(Topology::kHexa, Neighbourhood::kGaussian); }
