// firmware/skill/pretrain: every pair once per epoch, skips counted, a full network stops it.
#include "skill/pretrain.hpp"

#include <vector>

#include "fake_cell.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::skill;
using ftskill::test::TableNetwork;

namespace {

// Three pairs, the middle one without a motion.
struct ThreePairs final : KnowledgeSource {
  MotionPrimitive m[3] = {MotionPrimitive::kXPlus, MotionPrimitive::kNone, MotionPrimitive::kYMinus};
  bool pair(std::size_t i, NormalisedWrench& p, MotionPrimitive& motion) override {
    if (i >= 3) return false;
    p = NormalisedWrench{};
    p.v[0] = static_cast<Unorm>(1000 * i);
    motion = m[i];
    return true;
  }
};

}  // namespace

TEST_GROUP(Pretrain){TableNetwork net; ThreePairs base; PretrainReport r;};

TEST(Pretrain, LearnsEveryPairOncePerEpochInOrder) {
  CHECK_TRUE(ok(pretrain(net, base, 2, r)));
  CHECK_EQUAL(4u, r.learned);
  CHECK_EQUAL(2u, r.skipped);
  CHECK_EQUAL(4u, net.pairs.size());
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kXPlus), static_cast<int>(net.pairs[0].m));
  CHECK_EQUAL(static_cast<int>(MotionPrimitive::kYMinus), static_cast<int>(net.pairs[1].m));
  CHECK_EQUAL(2000, net.pairs[1].p.v[0]);
}

TEST(Pretrain, SkipsPairsWithoutMotionAndStopsWhenTheNetworkIsFull) {
  net.capacity = 3;
  CHECK_EQUAL(static_cast<int>(Status::kFull), static_cast<int>(pretrain(net, base, 2, r)));
  CHECK_EQUAL(3u, r.learned);
  CHECK_EQUAL(2u, r.skipped);
}

TEST(Pretrain, ZeroEpochsLearnNothing) {
  CHECK_TRUE(ok(pretrain(net, base, 0, r)));
  CHECK_EQUAL(0u, r.learned);
  CHECK_EQUAL(0, net.learn_calls);
}
