// Behaviour of the bounded self-organizing map: components, lattice distances (rect and SOM_PAK's
// offset-row hexa), the exp table and activation, best match and its ties, the unknown threshold,
// labels, on-line training (schedule, neighbourhoods, updates split across calls) and the range
// edges (inputs and weights at full scale of both signs).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "som/som.hpp"
#include "som_reference.hpp"
#include "som_test_data.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::som;

namespace {

using Map8 = SelfOrganizingMap<32, 32, 8>;   // the board's capacity
using Map6 = SelfOrganizingMap<22, 15, 6>;   // the seed's 22 x 15 map of six F/T signals

int status(Status s) { return static_cast<int>(s); }

template <typename M>
void fill_random(M& map, test::SomRng& rng) {
  CHECK_TRUE(test::random_weights(map, rng));
}

// Gives the map a shape, failing the test when it refuses.
template <typename M>
void reshape(M& map, int w, int h, int n, Topology t = Topology::kRect) {
  const Shape s{static_cast<std::uint8_t>(w), static_cast<std::uint8_t>(h), static_cast<std::uint8_t>(n), t};
  CHECK_EQUAL(status(Status::kOk), status(map.reshape(s)));
}

template <typename M>
void set_all(M& map, UnitIndex i, Component v) {
  typename M::Input w = {};
  for (int k = 0; k < map.inputs(); ++k) w[k] = v;
  CHECK_EQUAL(status(Status::kOk), status(map.set_weights(i, w)));
}

template <typename M>
std::vector<Component> all_weights(const M& map) {
  std::vector<Component> out;
  for (int i = 0; i < map.units(); ++i) {
    const Component* w = map.weights(static_cast<UnitIndex>(i));
    out.insert(out.end(), w, w + map.inputs());
  }
  return out;
}

TrainingConfig training(Neighbourhood n, std::uint32_t steps, double alpha, double radius, std::uint16_t per_call = 64) {
  TrainingConfig c;
  c.enabled = true;
  c.neighbourhood = n;
  c.steps = steps;
  c.alpha = unorm_from_float(static_cast<float>(alpha));
  c.radius_q16 = static_cast<std::uint32_t>(radius * 65536.0 + 0.5);
  c.units_per_call = per_call;
  return c;
}

}  // namespace

// ----- components -----

TEST_GROUP(SomComponents){};

TEST(SomComponents, CentredUnormKeepsTheUnormGrid) {
  CHECK_EQUAL(kComponentMin, centred(0));
  CHECK_EQUAL(0, centred(kUnormHalf));
  CHECK_EQUAL(kComponentMax, centred(kUnormOne));   // +1.0 is one LSB short
  CHECK_EQUAL(kComponentMax, centred(65535));       // clipped, never out of range
  for (std::uint32_t u = 0; u < kUnormOne; ++u) CHECK_EQUAL(u, uncentred(centred(static_cast<Unorm>(u))));
}

// ----- lattice -----

TEST_GROUP(SomLattice){};

// lattice_distance4 against 4 d² of the reference's geometry, for every pair of a w x h lattice;
// symmetric. The reference's hexa places odd rows half a unit to the right, rows sqrt(3)/2 apart
// (SOM_PAK's hexa_dist), where 4 d² is an integer that must come out exactly.
void check_lattice_against_reference(Topology topology, int w, int h) {
  const test::SomReference ref(w, h, 1, topology == Topology::kHexa, false);
  for (int b = 0; b < w * h; ++b) {
    for (int t = 0; t < w * h; ++t) {
      const double d = ref.map_distance(b % w, b / w, t % w, t / w);
      const std::uint32_t q = lattice_distance4(topology, b % w, b / w, t % w, t / w);
      DOUBLES_EQUAL(4.0 * d * d, static_cast<double>(q), 1e-9);
      CHECK_EQUAL(q, lattice_distance4(topology, t % w, t / w, b % w, b / w));
    }
  }
}

TEST(SomLattice, RectDistanceIsTheEuclideanGridDistance) { check_lattice_against_reference(Topology::kRect, 7, 5); }

TEST(SomLattice, HexaDistanceIsSomPaksOffsetRowDistance) { check_lattice_against_reference(Topology::kHexa, 7, 6); }

TEST(SomLattice, HexaOddRowsAreShiftedRight) {
  // Even row: (2,2) touches (1,1), (2,1) above and (1,3), (2,3) below.
  for (const auto& n : {std::pair<int, int>{1, 1}, {2, 1}, {1, 3}, {2, 3}, {1, 2}, {3, 2}}) {
    CHECK_EQUAL(4u, lattice_distance4(Topology::kHexa, 2, 2, n.first, n.second));
  }
  CHECK(lattice_distance4(Topology::kHexa, 2, 2, 3, 1) > 4u);
  // Odd row: (2,1) touches (2,0), (3,0) above and (2,2), (3,2) below.
  for (const auto& n : {std::pair<int, int>{2, 0}, {3, 0}, {2, 2}, {3, 2}, {1, 1}, {3, 1}}) {
    CHECK_EQUAL(4u, lattice_distance4(Topology::kHexa, 2, 1, n.first, n.second));
  }
  CHECK(lattice_distance4(Topology::kHexa, 2, 1, 1, 0) > 4u);
}

TEST(SomLattice, InnerUnitsHaveSixHexaOrFourRectNeighbours) {
  for (int by = 1; by < 5; ++by) {
    for (int bx = 1; bx < 6; ++bx) {
      int hexa = 0, rect = 0;
      for (int ty = 0; ty < 6; ++ty) {
        for (int tx = 0; tx < 7; ++tx) {
          hexa += lattice_distance4(Topology::kHexa, bx, by, tx, ty) == 4u ? 1 : 0;
          rect += lattice_distance4(Topology::kRect, bx, by, tx, ty) == 4u ? 1 : 0;
        }
      }
      CHECK_EQUAL(6, hexa);
      CHECK_EQUAL(4, rect);
    }
  }
}

// ----- tables -----

TEST_GROUP(SomTables){};

TEST(SomTables, ExpNegIsWithinTwoLsbOfExpEverywhere) {
  double worst = 0.0;
  Unorm previous = kUnormOne;
  for (std::uint32_t u = 0; u < 16u * 65536u; ++u) {
    const Unorm got = exp_neg(u);
    const double want = 32768.0 * std::exp(-(u / 65536.0));  // u is unsigned: no -u
    worst = std::max(worst, std::fabs(got - want));
    CHECK(got <= previous);  // monotone
    previous = got;
  }
  CHECK(worst <= 2.0);
  CHECK_EQUAL(kUnormOne, exp_neg(0));
  CHECK_EQUAL(0, exp_neg(16u * 65536u));
  CHECK_EQUAL(0, exp_neg(0xFFFFFFFFu));
}

TEST(SomTables, IntegerSquareRootsAreExact) {
  const std::uint64_t edges[] = {0, 1, 2, 3, 4, 8, 9, 15, 16, 8ull * 32767 * 32767, 1ull << 38, (1ull << 38) - 1,
                                 0xFFFFFFFFFFFFFFFFull};
  for (std::uint64_t v : edges) {
    const std::uint64_t r = isqrt_floor(v);
    CHECK(r * r <= v);
    CHECK((r + 1) * (r + 1) > v || r == 0xFFFFFFFFull);
  }
  test::SomRng rng(7);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t v = (static_cast<std::uint64_t>(rng.between(0, 0x3FFFFFFF)) << 8) | static_cast<std::uint64_t>(rng.between(0, 255));
    const std::uint64_t r = isqrt_floor(v);
    CHECK(r * r <= v && (r + 1) * (r + 1) > v);
    const double exact = std::sqrt(static_cast<double>(v));
    CHECK(std::fabs(static_cast<double>(isqrt_rounded(v)) - exact) <= 0.5);
  }
}

TEST(SomTables, ActivationIsExpOfMinusKTimesDistance) {
  auto map = std::make_unique<Map6>();
  test::SomRng rng(3);
  for (std::uint16_t k_q8 : {std::uint16_t{0}, std::uint16_t{256}, kDefaultSteepness, std::uint16_t{40 * 256}, std::uint16_t{65535}}) {
    map->set_activation_steepness(k_q8);
    const double k = k_q8 / 256.0;
    const double tolerance = 2.5 + k / 4.0;  // som.hpp, activation()
    for (int i = 0; i < 20000; ++i) {
      const SquaredDistance d2 = static_cast<SquaredDistance>(rng.between(0, 0x7FFFFFFF)) * static_cast<SquaredDistance>(rng.between(0, 4));
      const double d = std::sqrt(static_cast<double>(d2)) / kFullScale;
      const double want = 32768.0 * std::exp(-k * d);
      CHECK(std::fabs(map->activation(d2) - want) <= tolerance);
    }
    CHECK_EQUAL(kUnormOne, map->activation(0));
  }
}

// ----- the map -----

TEST_GROUP(SomMap) {
  std::unique_ptr<Map8> map{new Map8()};
  void shape(int w, int h, int n, Topology t = Topology::kRect) { reshape(*map, w, h, n, t); }
};

TEST(SomMap, EmptyMapFindsNothing) {
  Map8::Input x = {};
  const Match m = map->best_match(x);
  CHECK_FALSE(m.found());
  CHECK_TRUE(m.unknown);
  CHECK_EQUAL(0, map->units());
}

TEST(SomMap, ReshapeRefusesDimensionsBeyondItsCapacity) {
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->reshape(Shape{33, 32, 8, Topology::kRect})));
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->reshape(Shape{32, 33, 8, Topology::kRect})));
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->reshape(Shape{32, 32, 9, Topology::kRect})));
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->reshape(Shape{0, 32, 8, Topology::kRect})));
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->reshape(Shape{4, 4, 0, Topology::kRect})));
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->reshape(Shape{4, 4, 2, static_cast<Topology>(2)})));
  CHECK_EQUAL(0, map->units());
  shape(32, 32, 8, Topology::kHexa);
  CHECK_EQUAL(1024, map->units());
  CHECK_EQUAL(8, map->inputs());
}

TEST(SomMap, BestMatchIsTheNearestUnitBySquaredDistance) {
  shape(22, 15, 6);
  test::SomRng rng(11);
  fill_random(*map, rng);
  for (int s = 0; s < 500; ++s) {
    Map8::Input x = {};
    for (int k = 0; k < 6; ++k) x[k] = rng.component();
    UnitIndex want = 0;
    SquaredDistance best = ~SquaredDistance{0};
    for (int i = 0; i < map->units(); ++i) {
      SquaredDistance d = 0;
      CHECK_EQUAL(status(Status::kOk), status(map->squared_distance(x, static_cast<UnitIndex>(i), d)));
      if (d < best) {
        best = d;
        want = static_cast<UnitIndex>(i);
      }
    }
    const Match m = map->best_match(x);
    CHECK_EQUAL(want, m.unit);
    CHECK_EQUAL(best, m.squared_distance);
    CHECK_EQUAL(want % 22, m.x);
    CHECK_EQUAL(want / 22, m.y);
    CHECK_EQUAL(map->unit_at(m.x, m.y), m.unit);
  }
}

TEST(SomMap, FirstUnitWinsATie) {
  shape(4, 3, 2);
  for (int i = 0; i < 12; ++i) set_all(*map, static_cast<UnitIndex>(i), 10000);
  // Two units with equal weights: the lower index wins, whichever was written first.
  set_all(*map, 7, -5000);
  set_all(*map, 3, -5000);
  Map8::Input x = {-5000, -5000};
  CHECK_EQUAL(3, map->best_match(x).unit);
  // Different weights at equal distance (-6000 and -4000 around -5000): the lower index wins.
  set_all(*map, 3, -4000);
  set_all(*map, 7, -6000);
  set_all(*map, 9, -6000);
  CHECK_EQUAL(3, map->best_match(x).unit);
  set_all(*map, 3, 10000);
  CHECK_EQUAL(7, map->best_match(x).unit);
}

TEST(SomMap, UnknownMeansDistanceAboveMu) {
  shape(2, 1, 1);
  set_all(*map, 0, 0);
  set_all(*map, 1, 10000);
  Map8::Input x = {300};
  CHECK_FALSE(map->best_match(x).unknown);  // no threshold by default
  CHECK_EQUAL(kNoThreshold, map->unknown_threshold());
  map->set_unknown_threshold(300);
  CHECK_FALSE(map->best_match(x).unknown);  // distance == mu: known (the seed's test is '>')
  x[0] = 301;
  CHECK_TRUE(map->best_match(x).unknown);
  CHECK_EQUAL(301u * 301u, map->best_match(x).squared_distance);
  map->set_unknown_threshold(0);
  x[0] = 10000;
  CHECK_FALSE(map->best_match(x).unknown);  // on a unit exactly
  map->set_unknown_threshold(kNoThreshold);
  x[0] = kComponentMin;
  CHECK_FALSE(map->best_match(x).unknown);
}

TEST(SomMap, LabelsAreStoredPerUnitAndUnlabelledByDefault) {
  shape(5, 4, 3);
  for (int i = 0; i < 20; ++i) CHECK_EQUAL(kUnlabelled, map->label(static_cast<UnitIndex>(i)));
  for (int i = 0; i < 20; ++i) CHECK_EQUAL(status(Status::kOk), status(map->set_label(static_cast<UnitIndex>(i), static_cast<Label>(i * 7))));
  for (int i = 0; i < 20; ++i) CHECK_EQUAL(i * 7, map->label(static_cast<UnitIndex>(i)));
  CHECK_EQUAL(status(Status::kOutOfRange), status(map->set_label(20, 1)));
  CHECK_EQUAL(kUnlabelled, map->label(20));
  // The winner's label comes with the match.
  set_all(*map, 13, 1234);
  Map8::Input x = {1234, 1234, 1234};
  for (int i = 0; i < 20; ++i) {
    if (i != 13) set_all(*map, static_cast<UnitIndex>(i), -9000);
  }
  CHECK_EQUAL(13 * 7, map->best_match(x).label);
  CHECK_EQUAL(status(Status::kOk), status(map->set_label(13, kUnlabelled)));
  CHECK_EQUAL(kUnlabelled, map->best_match(x).label);
  map->clear_labels();
  CHECK_EQUAL(kUnlabelled, map->label(0));
  // A new shape forgets labels, weights and the threshold.
  map->set_unknown_threshold(5);
  CHECK_EQUAL(status(Status::kOk), status(map->set_label(2, 2)));
  shape(5, 4, 3);
  CHECK_EQUAL(kUnlabelled, map->label(2));
  CHECK_EQUAL(kNoThreshold, map->unknown_threshold());
  CHECK_EQUAL(0, map->weights(13)[0]);
}

TEST(SomMap, ComponentsBeyondTheInputCountAreIgnored) {
  shape(6, 5, 5);  // odd: the last pair has a pad lane
  test::SomRng rng(5);
  fill_random(*map, rng);
  for (int s = 0; s < 200; ++s) {
    Map8::Input x = {}, y = {};
    for (int k = 0; k < 5; ++k) x[k] = y[k] = rng.component();
    for (int k = 5; k < 8; ++k) y[k] = static_cast<Component>(rng.between(-32768, 32767));  // garbage, even invalid
    const Match a = map->best_match(x), b = map->best_match(y);
    CHECK_EQUAL(a.unit, b.unit);
    CHECK_EQUAL(a.squared_distance, b.squared_distance);
  }
  CHECK_EQUAL(0u, map->diagnostics().invalid_inputs);
}

TEST(SomMap, ActivationsOfASliceAreThoseOfEachDistance) {
  shape(8, 8, 6, Topology::kHexa);
  test::SomRng rng(9);
  fill_random(*map, rng);
  Map8::Input x = {100, -200, 300, -400, 500, -600};
  Unorm out[64] = {};
  CHECK_EQUAL(status(Status::kOk), status(map->activations(x, 0, 64, out)));
  for (int i = 0; i < 64; ++i) {
    SquaredDistance d = 0;
    CHECK_EQUAL(status(Status::kOk), status(map->squared_distance(x, static_cast<UnitIndex>(i), d)));
    CHECK_EQUAL(map->activation(d), out[i]);
  }
  CHECK_EQUAL(status(Status::kOutOfRange), status(map->activations(x, 60, 5, out)));
  // The winner is the most active unit.
  const Match m = map->best_match(x);
  CHECK_EQUAL(*std::max_element(out, out + 64), out[m.unit]);
}

// ----- on-line training -----

TEST_GROUP(SomTraining) {
  std::unique_ptr<Map8> map{new Map8()};
  void shape(int w, int h, int n, Topology t = Topology::kRect) { reshape(*map, w, h, n, t); }
};

TEST(SomTraining, IsOffByDefault) {
  shape(5, 5, 2);
  CHECK_FALSE(map->training_config().enabled);
  Map8::Input x = {1000, 1000};
  CHECK_EQUAL(status(Status::kRefused), status(map->start_update(x)));
  CHECK_EQUAL(status(Status::kRefused), status(map->train(x)));
  CHECK_TRUE(map->continue_update().done);
  for (Component c : all_weights(*map)) CHECK_EQUAL(0, c);
}

TEST(SomTraining, RefusesSettingsOutOfRange) {
  shape(5, 5, 2);
  TrainingConfig c = training(Neighbourhood::kBubble, 10, 0.5, 2.0);
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(c)));
  TrainingConfig bad = c;
  bad.radius_q16 = kRadiusOne - 1;
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->configure_training(bad)));
  bad = c;
  bad.radius_q16 = kRadiusMax + 1;
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->configure_training(bad)));
  bad = c;
  bad.units_per_call = 0;
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->configure_training(bad)));
  bad = c;
  bad.steps = 0;
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->configure_training(bad)));
  bad = c;
  bad.alpha = 0;
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->configure_training(bad)));
  bad = c;
  bad.alpha = kUnormOne + 1;
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->configure_training(bad)));
  bad = c;
  bad.neighbourhood = static_cast<Neighbourhood>(2);
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->configure_training(bad)));
  CHECK_EQUAL(2u * kRadiusOne, map->training_config().radius_q16);  // the good one stayed
  TrainingConfig off;  // off needs no schedule
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(off)));
}

TEST(SomTraining, BubbleMovesTheUnitsWithinTheRadiusOnly) {
  for (Topology t : {Topology::kRect, Topology::kHexa}) {
    shape(7, 7, 2, t);
    CHECK_EQUAL(status(Status::kOk), status(map->configure_training(training(Neighbourhood::kBubble, 1, 0.5, 1.0))));
    const Map8::Input from = {4000, -4000};  // the winner's weights; every other unit at 0
    CHECK_EQUAL(status(Status::kOk), status(map->set_weights(map->unit_at(3, 3), from)));
    Map8::Input x = {8100, -7900};
    CHECK_EQUAL(status(Status::kOk), status(map->train(x)));
    CHECK_EQUAL(map->unit_at(3, 3), map->training_state().winner);
    int moved = 0;
    for (int i = 0; i < 49; ++i) {
      const int ux = i % 7, uy = i / 7;
      const bool inside = lattice_distance4(t, 3, 3, ux, uy) <= 4u;
      const Component* w = map->weights(static_cast<UnitIndex>(i));
      const bool winner = ux == 3 && uy == 3;
      const int from0 = winner ? from[0] : 0, from1 = winner ? from[1] : 0;
      if (inside) {
        ++moved;  // alpha 1/2: half way (every difference here is even)
        CHECK_EQUAL(from0 + (8100 - from0) / 2, w[0]);
        CHECK_EQUAL(from1 + (-7900 - from1) / 2, w[1]);
      } else {
        CHECK_EQUAL(0, w[0]);
        CHECK_EQUAL(0, w[1]);
      }
    }
    CHECK_EQUAL(t == Topology::kRect ? 5 : 7, moved);
  }
}

TEST(SomTraining, GaussianScalesEachUnitByItsNeighbourhoodFactor) {
  shape(9, 9, 1, Topology::kHexa);
  const double radius = 2.5, alpha = 0.8;
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(training(Neighbourhood::kGaussian, 1, alpha, radius))));
  set_all(*map, map->unit_at(4, 4), 10);
  Map8::Input x = {16000};
  CHECK_EQUAL(status(Status::kOk), status(map->train(x)));
  const double a = unorm_from_float(static_cast<float>(alpha)) / 32768.0;
  const double r = map->training_state().radius_q16 / 65536.0;
  for (int i = 0; i < 81; ++i) {
    const double d2 = lattice_distance4(Topology::kHexa, 4, 4, i % 9, i / 9) / 4.0;
    const double from = i == map->unit_at(4, 4) ? 10.0 : 0.0;
    const double want = from + a * std::exp(-d2 / (2.0 * r * r)) * (16000.0 - from);
    // The factor from the table (2 LSB of 2^15) times a difference of 16,000 LSB, then rounding.
    CHECK(std::fabs(map->weights(static_cast<UnitIndex>(i))[0] - want) <= 2.0 * 16000.0 / 32768.0 + 1.0);
  }
}

TEST(SomTraining, ScheduleDecaysLinearlyAndEnds) {
  shape(6, 6, 2);
  const std::uint32_t steps = 7;
  TrainingConfig c = training(Neighbourhood::kBubble, steps, 0.6, 5.0);
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(c)));
  Map8::Input x = {50, 60};
  for (std::uint32_t t = 0; t < steps; ++t) {
    CHECK_FALSE(map->training_state().finished);
    CHECK_EQUAL(status(Status::kOk), status(map->train(x)));
    const TrainingState s = map->training_state();
    CHECK_EQUAL(t + 1, s.step);
    // SOM_PAK: alpha(t) = alpha0 (L - t) / L, radius(t) = 1 + (r0 - 1)(L - t) / L (rounded down).
    CHECK_EQUAL(c.alpha * (steps - t) / steps, s.alpha);
    CHECK_EQUAL(kRadiusOne + (c.radius_q16 - kRadiusOne) * (steps - t) / steps, s.radius_q16);
  }
  CHECK_TRUE(map->training_state().finished);
  CHECK_EQUAL(status(Status::kRefused), status(map->start_update(x)));
  CHECK_EQUAL(steps, map->diagnostics().updates_completed);
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(c)));  // a new schedule starts over
  CHECK_EQUAL(0u, map->training_state().step);
  CHECK_EQUAL(status(Status::kOk), status(map->train(x)));
}

TEST(SomTraining, StartWhileAnUpdateIsPendingIsBusy) {
  shape(8, 8, 2);
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(training(Neighbourhood::kBubble, 10, 0.5, 3.0, 4))));
  Map8::Input x = {50, 60};
  CHECK_EQUAL(status(Status::kOk), status(map->start_update(x)));
  CHECK_TRUE(map->training_state().pending);
  CHECK_EQUAL(status(Status::kBusy), status(map->start_update(x)));
  CHECK_EQUAL(1u, map->training_state().step);
  while (!map->continue_update().done) {
  }
  CHECK_EQUAL(status(Status::kOk), status(map->start_update(x)));
}

// The bounded step: an update split over calls of at most N units leaves exactly the weights of
// the same update done in one call, for every lattice, neighbourhood and N; no call visits more
// than N units.
TEST(SomTraining, UpdateSplitAcrossCallsEqualsTheUpdateInOneCall) {
  for (Topology t : {Topology::kRect, Topology::kHexa}) {
    for (Neighbourhood n : {Neighbourhood::kBubble, Neighbourhood::kGaussian}) {
      for (std::uint16_t per_call : {std::uint16_t{1}, std::uint16_t{3}, std::uint16_t{17}, std::uint16_t{64}}) {
        auto whole = std::make_unique<Map6>();
        auto split = std::make_unique<Map6>();
        for (Map6* m : {whole.get(), split.get()}) {
          CHECK_EQUAL(status(Status::kOk), status(m->reshape(Shape{22, 15, 6, t})));
          test::SomRng rng(21);
          fill_random(*m, rng);
          CHECK_EQUAL(status(Status::kOk), status(m->configure_training(training(n, 40, 0.3, 8.0, per_call))));
        }
        test::SomRng samples(99);
        for (int s = 0; s < 40; ++s) {
          Map6::Input x;
          for (Component& c : x) c = samples.component();
          CHECK_EQUAL(status(Status::kOk), status(whole->train(x)));
          CHECK_EQUAL(status(Status::kOk), status(split->start_update(x)));
          int calls = 0;
          for (UpdateProgress p = split->continue_update();; p = split->continue_update()) {
            CHECK(p.visited <= per_call);
            ++calls;
            if (p.done) break;
          }
          CHECK(calls >= 1);
          CHECK(all_weights(*whole) == all_weights(*split));
          CHECK_EQUAL(whole->training_state().winner, split->training_state().winner);
        }
      }
    }
  }
}

TEST(SomTraining, VisitsOnlyTheBoxAroundTheWinner) {
  shape(32, 32, 2);
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(training(Neighbourhood::kBubble, 1, 0.5, 1.0, 1000))));
  Map8::Input x = {0, 0};
  CHECK_EQUAL(status(Status::kOk), status(map->start_update(x)));  // winner: unit 0, a corner
  const UpdateProgress p = map->continue_update();
  CHECK_TRUE(p.done);
  CHECK(p.visited <= 4);  // radius 1 from a corner: a 2 x 2 box at most
}

// ----- range edges -----

TEST_GROUP(SomRangeEdges) {
  std::unique_ptr<Map8> map{new Map8()};
};

TEST(SomRangeEdges, DistanceBetweenOppositeFullScalesIsExact) {
  Component lo[8], hi[8];
  for (int k = 0; k < 8; ++k) {
    lo[k] = kComponentMin;
    hi[k] = kComponentMax;
  }
  const SquaredDistance want = 8ull * 32767ull * 32767ull;  // > 2^32: needs the 64-bit sum
  CHECK_EQUAL(want, detail::squared_distance_packed<4>(lo, hi));
  CHECK_EQUAL(want, detail::squared_distance_packed<4>(hi, lo));
  CHECK_EQUAL(want, detail::squared_distance_scalar<4>(lo, hi));
  CHECK_EQUAL(want, detail::squared_distance<4>(hi, lo));
  CHECK_EQUAL(status(Status::kOk), status(map->reshape(Shape{32, 32, 8, Topology::kRect})));
  CHECK_EQUAL(status(Status::kOk), status(map->set_weights(0, hi)));
  for (int i = 1; i < 1024; ++i) CHECK_EQUAL(status(Status::kOk), status(map->set_weights(static_cast<UnitIndex>(i), hi)));
  const Match m = map->best_match(lo);
  CHECK_EQUAL(0, m.unit);
  CHECK_EQUAL(want, m.squared_distance);
  CHECK_EQUAL(0, map->activation(m.squared_distance));
}

TEST(SomRangeEdges, PackedAndScalarKernelsAgree) {
  test::SomRng rng(17);
  for (int i = 0; i < 20000; ++i) {
    Component x[8], w[8];
    for (int k = 0; k < 8; ++k) {
      const int pick = rng.between(0, 3);  // a quarter at each edge
      x[k] = pick == 0 ? kComponentMin : (pick == 1 ? kComponentMax : rng.component());
      w[k] = pick == 1 ? kComponentMin : (pick == 0 ? kComponentMax : rng.component());
    }
    CHECK_EQUAL(detail::squared_distance_scalar<1>(x, w), detail::squared_distance_packed<1>(x, w));
    CHECK_EQUAL(detail::squared_distance_scalar<3>(x, w), detail::squared_distance_packed<3>(x, w));
    CHECK_EQUAL(detail::squared_distance_scalar<4>(x, w), detail::squared_distance_packed<4>(x, w));
  }
}

TEST(SomRangeEdges, ComponentsOutsideTheRangeAreRefusedAndCounted) {
  CHECK_EQUAL(status(Status::kOk), status(map->reshape(Shape{4, 4, 3, Topology::kRect})));
  Map8::Input x = {0, kComponentMax + 1, 0};
  CHECK_FALSE(map->best_match(x).found());
  x[1] = kComponentMin - 1;
  CHECK_FALSE(map->best_match(x).found());
  SquaredDistance d = 0;
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->squared_distance(x, 0, d)));
  CHECK_EQUAL(3u, map->diagnostics().invalid_inputs);
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->set_weights(0, x)));
  CHECK_EQUAL(1u, map->diagnostics().invalid_weights);
  CHECK_EQUAL(0, map->weights(0)[1]);
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(training(Neighbourhood::kBubble, 5, 0.5, 1.0))));
  CHECK_EQUAL(status(Status::kInvalidArgument), status(map->start_update(x)));
  CHECK_EQUAL(0u, map->training_state().step);
  x[1] = kComponentMin;
  CHECK_TRUE(map->best_match(x).found());
}

TEST(SomRangeEdges, FullRateTrainingReachesTheOppositeEdgeAndNeverPassesIt) {
  CHECK_EQUAL(status(Status::kOk), status(map->reshape(Shape{3, 3, 8, Topology::kHexa})));
  for (int i = 0; i < 9; ++i) set_all(*map, static_cast<UnitIndex>(i), kComponentMax);
  CHECK_EQUAL(status(Status::kOk), status(map->configure_training(training(Neighbourhood::kBubble, 1, 1.0, 3.0))));
  Map8::Input lo;
  for (Component& c : lo) c = kComponentMin;
  CHECK_EQUAL(status(Status::kOk), status(map->train(lo)));  // alpha(0) = 1, every unit in reach
  for (Component c : all_weights(*map)) CHECK_EQUAL(kComponentMin, c);
  // Random edge samples at random rates, both neighbourhoods: every weight stays in range.
  test::SomRng rng(23);
  for (int round = 0; round < 200; ++round) {
    TrainingConfig c = training(round % 2 ? Neighbourhood::kGaussian : Neighbourhood::kBubble, 1, 1.0, 1.0 + rng.between(0, 3));
    c.alpha = static_cast<Unorm>(rng.between(1, kUnormOne));
    CHECK_EQUAL(status(Status::kOk), status(map->configure_training(c)));
    Map8::Input x;
    for (Component& v : x) v = rng.between(0, 1) ? kComponentMin : kComponentMax;
    CHECK_EQUAL(status(Status::kOk), status(map->train(x)));
  }
  for (Component c : all_weights(*map)) CHECK(component_valid(c));
}

TEST_GROUP(SomPacked){};

// The host's packed row update (SSE2 where it exists) moves every component exactly as the
// portable formula w + floor((f d + 2^14) / 2^15) does, at the range edges and for f = 0 .. 2^15.
TEST(SomPacked, HostRowUpdateEqualsThePortableFormula) {
  test::SomRng rng(77);
  for (int t = 0; t < 20000; ++t) {
    alignas(16) Component w[8] = {}, x[8] = {};
    for (int k = 0; k < 6; ++k) {
      const int r = rng.between(0, 7);
      w[k] = r == 0 ? kComponentMin : (r == 1 ? kComponentMax : rng.component());
      const int q = rng.between(0, 7);
      x[k] = q == 0 ? kComponentMin : (q == 1 ? kComponentMax : rng.component());
    }
    const int pick = rng.between(0, 5);
    const std::int32_t f = pick == 0 ? 0 : pick == 1 ? 1 : pick == 2 ? 32767 : pick == 3 ? 32768 : rng.between(0, 32768);
    Component want[8];
    for (int k = 0; k < 8; ++k) want[k] = static_cast<Component>(w[k] + ((f * (x[k] - w[k]) + (1 << 14)) >> 15));
    if (detail::kHostPackedUpdate) {
      detail::update_row_host(w, x, f);
      for (int k = 0; k < 8; ++k) CHECK_EQUAL(want[k], w[k]);
    }
  }
}

// The map's search (packed on the host and on the board) finds the first unit of least squared
// distance, the distance of the portable sum, on rows with copies (ties) and range edges.
TEST(SomPacked, SearchFindsTheFirstMinimumOfThePortableDistance) {
  auto map = std::make_unique<Map8>();
  reshape(*map, 32, 32, 8);
  test::SomRng rng(5);
  for (int i = 0; i < map->units(); ++i) {
    Map8::Input x{};
    for (int k = 0; k < 8; ++k) {
      const int r = rng.between(0, 5);
      x[k] = r == 0 ? kComponentMin : (r == 1 ? kComponentMax : rng.component());
    }
    if (i % 5 == 4) {
      for (int k = 0; k < 8; ++k) x[k] = map->weights(static_cast<UnitIndex>(i / 3))[k];
    }
    CHECK_EQUAL(status(Status::kOk), status(map->set_weights(static_cast<UnitIndex>(i), x)));
  }
  for (int t = 0; t < 500; ++t) {
    Map8::Input x{};
    for (int k = 0; k < 8; ++k) x[k] = t % 3 == 0 ? map->weights(static_cast<UnitIndex>(t))[k] : rng.component();
    SquaredDistance best = ~SquaredDistance{0};
    int winner = -1;
    for (int i = 0; i < map->units(); ++i) {
      const SquaredDistance d = detail::squared_distance_scalar<4>(x, map->weights(static_cast<UnitIndex>(i)));
      if (d < best) {
        best = d;
        winner = i;
      }
    }
    const Match m = map->best_match(x);
    CHECK_EQUAL(winner, m.unit);
    CHECK_EQUAL(best, m.squared_distance);
  }
}
