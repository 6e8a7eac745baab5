// Validation of the Fuzzy ARTMAP on data nobody here tuned, against published figures, with the
// float reference run alongside (same predictions, same category counts on every run).
//
// Circle-in-the-square (Carpenter et al. 1992): 1 epoch, fast learning, rho_a = 0; test on a
// 100 x 100 grid of the unit square. Published: 88.6% with 12 ARTa categories at 100 training
// points (one run); an independent implementation: 88.7% / 92.9% / 96.1% at 100 / 1,000 /
// 10,000 points, each the mean of three random training sets, with 4-13 / 13-22 / 39-50
// categories. The accuracy of one run varies with the training set and the order of the points:
// we measured a standard deviation of 3.2 / 1.8 / 1.0 points a run (90 / 90 / 30 runs). So the
// published mean of three has a standard error of 1.9 / 1.0 / 0.6 points and ours (R runs) of
// sd / sqrt(R). Band: published +- 2.5 combined standard errors
//   100 points,    R = 30:  [83.8%, 93.6%]
//   1,000 points,  R = 15:  [90.0%, 95.8%]
//   10,000 points, R = 6:   [94.3%, 97.9%]
// and the mean category count must lie inside the published range of single runs.
// Breast cancer (Wisconsin diagnostic, 569 x 30, the copy python3-sklearn installs, min-max
// normalised): 5-fold cross-validation x 3 orderings, fast learning, 1 epoch; rho_a is chosen in
// each training fold by an inner 3-fold cross-validation over {0, 0.3, 0.5, 0.7, 0.8, 0.9} (never
// on the test fold). About 97% is published for Fuzzy ARTMAP on the Wisconsin data; with 569 test
// cases a run's standard error is ~0.7 points, and this copy has 30 real-valued features instead
// of the original 9 ordinal ones, so we require a mean of at least 94% (and far above the
// majority rate, 62.7%).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numeric>
#include <vector>

#include "artmap/artmap.hpp"
#include "artmap_reference.hpp"
#include "test_data.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::artmap;

namespace {

struct RunResult {
  double accuracy = 0;
  double categories = 0;
};

template <int M>
void fill(const test::Sample& s, Unorm (&out)[M]) {
  for (int i = 0; i < M; ++i) out[i] = s.x[i];
}

std::vector<double> doubles(const test::Sample& s) {
  std::vector<double> v;
  for (Unorm u : s.x) v.push_back(u / 32768.0);
  return v;
}

// Train on `train` in the given order (1 epoch, learn_class), test on `test`; the reference
// runs on the same data and must agree on every prediction and on the category count.
template <int M, int N>
RunResult run_once(const std::vector<test::Sample>& train, const std::vector<std::size_t>& order,
                   const std::vector<test::Sample>& test_set, float rho_a, bool with_reference) {
  std::unique_ptr<FuzzyArtmap<M, N, 4>> net(new FuzzyArtmap<M, N, 4>());
  Config c;
  c.rho_a = unorm_from_float(rho_a);
  c.epochs = 1;
  CHECK_TRUE(ok(net->configure(c)));
  test::ReferenceSettings rs;
  rs.rho_a = c.rho_a / 32768.0;
  rs.alpha = c.alpha / 32768.0;
  test::FuzzyArtmapReference ref(M, 1, rs);
  for (std::size_t i : order) {
    Unorm p[M];
    fill(train[i], p);
    CHECK_TRUE(ok(net->learn_class(p, static_cast<std::uint16_t>(train[i].label))));
    if (with_reference) CHECK_TRUE(ref.learn_class(doubles(train[i]), static_cast<std::size_t>(train[i].label)) >= 0);
  }
  if (with_reference) CHECK_EQUAL(ref.categories_a(), net->categories_a());
  std::size_t correct = 0;
  for (const auto& s : test_set) {
    Unorm p[M];
    fill(s, p);
    const Prediction got = net->predict(p);
    if (got.found() && got.category_b == s.label) ++correct;
    if (with_reference) CHECK_EQUAL(ref.predict(doubles(s)), got.found() ? static_cast<int>(got.category_b) : -1);
  }
  return {static_cast<double>(correct) / static_cast<double>(test_set.size()), static_cast<double>(net->categories_a())};
}

std::vector<std::size_t> shuffled(std::size_t n, std::uint32_t seed) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  test::Lcg rng(seed);
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(static_cast<std::uint32_t>(i))]);
  return order;
}

RunResult circle_mean(std::size_t points, std::uint32_t sets, int orders, bool with_reference) {
  const std::vector<test::Sample> grid = test::circle_test_grid(100);
  RunResult mean;
  int runs = 0;
  for (std::uint32_t set = 1; set <= sets; ++set) {
    const auto train = test::circle_training_set(points, 1000 * set + static_cast<std::uint32_t>(points));
    for (int o = 0; o < orders; ++o) {
      const RunResult r = run_once<2, 512>(train, shuffled(points, 77 + 13 * static_cast<std::uint32_t>(o) + set), grid, 0.0f,
                                           with_reference);
      mean.accuracy += r.accuracy;
      mean.categories += r.categories;
      ++runs;
    }
  }
  mean.accuracy /= runs;
  mean.categories /= runs;
  std::printf("\ncircle-in-the-square %zu points: mean accuracy %.2f%%, mean ARTa categories %.1f (%d runs)\n", points,
              100.0 * mean.accuracy, mean.categories, runs);
  return mean;
}

}  // namespace

TEST_GROUP(ArtmapValidation){};

TEST(ArtmapValidation, CircleInTheSquareWith100PointsMatchesThePublishedAccuracy) {
  const RunResult r = circle_mean(100, 10, 3, true);
  CHECK_TRUE(r.accuracy >= 0.838 && r.accuracy <= 0.936);
  CHECK_TRUE(r.categories >= 4 && r.categories <= 13);
}

TEST(ArtmapValidation, CircleInTheSquareWith1000PointsMatchesThePublishedAccuracy) {
  const RunResult r = circle_mean(1000, 5, 3, true);
  CHECK_TRUE(r.accuracy >= 0.900 && r.accuracy <= 0.958);
  CHECK_TRUE(r.categories >= 13 && r.categories <= 22);
}

TEST(ArtmapValidation, CircleInTheSquareWith10000PointsMatchesThePublishedAccuracy) {
  const RunResult r = circle_mean(10000, 3, 2, true);
  CHECK_TRUE(r.accuracy >= 0.943 && r.accuracy <= 0.979);
  CHECK_TRUE(r.categories >= 39 && r.categories <= 50);
}

namespace {

std::vector<test::Sample> pick(const std::vector<test::Sample>& data, const std::vector<std::size_t>& order, std::size_t folds,
                               std::size_t fold, bool in_fold) {
  std::vector<test::Sample> out;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if ((i % folds == fold) == in_fold) out.push_back(data[order[i]]);
  }
  return out;
}

std::vector<std::size_t> identity(std::size_t n) {
  std::vector<std::size_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

}  // namespace

TEST(ArtmapValidation, BreastCancerCrossValidationReachesThePublishedRange) {
  const std::vector<test::Sample> data = test::read_breast_cancer(FTSKILL_BREAST_CANCER_CSV);
  CHECK_EQUAL(569u, data.size());
  CHECK_EQUAL(30u, data[0].x.size());
  const float grid[] = {0.0f, 0.3f, 0.5f, 0.7f, 0.8f, 0.9f};
  double acc = 0, cats = 0;
  int runs = 0;
  for (std::uint32_t o = 0; o < 3; ++o) {
    const std::vector<std::size_t> order = shuffled(data.size(), 500 + o);
    for (std::size_t fold = 0; fold < 5; ++fold) {
      const std::vector<test::Sample> train = pick(data, order, 5, fold, false);
      const std::vector<test::Sample> test_set = pick(data, order, 5, fold, true);
      // Inner cross-validation on the training fold only.
      float best_rho = 0.0f;
      double best_acc = -1.0;
      const std::vector<std::size_t> inner_order = identity(train.size());
      for (float rho : grid) {
        double inner = 0;
        for (std::size_t k = 0; k < 3; ++k) {
          const auto tr = pick(train, inner_order, 3, k, false);
          const auto va = pick(train, inner_order, 3, k, true);
          inner += run_once<30, 512>(tr, identity(tr.size()), va, rho, false).accuracy;
        }
        if (inner > best_acc) {
          best_acc = inner;
          best_rho = rho;
        }
      }
      const RunResult r = run_once<30, 512>(train, identity(train.size()), test_set, best_rho, true);
      acc += r.accuracy;
      cats += r.categories;
      ++runs;
    }
  }
  acc /= runs;
  cats /= runs;
  std::printf("\nbreast cancer (569 x 30), 5-fold x 3 orders: mean accuracy %.2f%%, mean ARTa categories %.1f\n",
              100.0 * acc, cats);
  CHECK_TRUE(acc >= 0.94);
}
