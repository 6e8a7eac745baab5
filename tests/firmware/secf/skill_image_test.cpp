// The skill graph's checks (§III's convergence condition) and the skill image (skill_image.hpp):
// a round trip, and each refusal named as itself: a loop, a node that cannot reach the goal, too
// many nodes, another grasp, CRC, version, size, duplicate nodes, a broken path, a node without
// motion, the classifier; a refused image changes nothing.
#include "secf/skill_image.hpp"

#include <memory>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "secf_test_skill.hpp"

using namespace ftskill;
using namespace ftskill::secf;

namespace {
int as_int(SkillRefusal r) { return static_cast<int>(r); }
void fix_crc(std::vector<std::uint8_t>& b) { put_le32(b.data() + b.size() - 4, crc32(b.data(), b.size() - 4)); }
}  // namespace

TEST_GROUP(SkillImage) {
  std::unique_ptr<SecfClassifier> c = std::make_unique<SecfClassifier>();
  SkillGraph g = test::seed_graph();
  SkillSettings s;
  Grasp grasp;
  void setup() override { test::train_three(*c); }
  int decode(const std::vector<std::uint8_t>& b) {
    auto into = std::make_unique<SecfClassifier>();
    SkillGraph out;
    SkillSettings so;
    Grasp go;
    return as_int(decode_skill(b.data(), b.size(), grasp, out, so, go, *into));
  }
};

TEST(SkillImage, TheSeedsTwoMergedSequencesPassTheConvergenceCheck) {
  LONGS_EQUAL(as_int(SkillRefusal::kNone), as_int(check_graph(g)));
}

TEST(SkillImage, RoundTripKeepsGraphSettingsGraspAndClassifier) {
  s.reaction = OutsideGraphReaction::kHold;
  s.linear_speed_um_s = 7000;
  grasp.offset_um[2] = -20000;
  const std::vector<std::uint8_t> b = test::encode(g, s, grasp, *c);
  CHECK(!b.empty());
  CHECK(b.size() <= kMaxSkillImageBytes);
  SkillGraph out;
  SkillSettings so;
  Grasp go;
  auto into = std::make_unique<SecfClassifier>();
  LONGS_EQUAL(as_int(SkillRefusal::kNone), as_int(decode_skill(b.data(), b.size(), grasp, out, so, go, *into)));
  LONGS_EQUAL(6, out.node_count);
  LONGS_EQUAL(2, out.path_count);
  LONGS_EQUAL(g.goal, out.goal);
  for (int i = 0; i < 6; ++i) {
    LONGS_EQUAL(g.nodes[i].secf, out.nodes[i].secf);
    LONGS_EQUAL(g.nodes[i].next, out.nodes[i].next);
    LONGS_EQUAL(g.nodes[i].direction[0], out.nodes[i].direction[0]);
    LONGS_EQUAL(g.nodes[i].rotation[2], out.nodes[i].rotation[2]);
  }
  CHECK(so.reaction == OutsideGraphReaction::kHold);
  LONGS_EQUAL(7000, so.linear_speed_um_s);
  CHECK(same_grasp(grasp, go));
  LONGS_EQUAL(c->categories(), into->categories());
}

TEST(SkillImage, ALoopIsRefused) {
  g.nodes[2].next = 1;  // right side -> right front edge -> right side ...
  LONGS_EQUAL(as_int(SkillRefusal::kLoop), as_int(check_graph(g)));
  CHECK(test::encode(g, s, grasp, *c).empty());
}

TEST(SkillImage, ANodeThatCannotReachTheGoalIsRefused) {
  g.nodes[5].next = kNoNode;
  LONGS_EQUAL(as_int(SkillRefusal::kGoalUnreachable), as_int(check_graph(g)));
}

TEST(SkillImage, TooManyNodesOrPathsAreRefused) {
  g.node_count = kMaxNodes + 1;
  LONGS_EQUAL(as_int(SkillRefusal::kCapacity), as_int(check_graph(g)));
  g = test::seed_graph();
  std::vector<std::uint8_t> b = test::encode(g, s, grasp, *c);
  b[13] = kMaxPaths + 1;
  fix_crc(b);
  LONGS_EQUAL(as_int(SkillRefusal::kCapacity), decode(b));
}

TEST(SkillImage, ASkillForAnotherGraspIsRefused) {
  const std::vector<std::uint8_t> b = test::encode(g, s, grasp, *c);
  grasp.offset_um[0] = 1000;  // the board holds the block 1 mm off
  LONGS_EQUAL(as_int(SkillRefusal::kWrongGrasp), decode(b));
  grasp = Grasp{};
  grasp.name[0] = 'C';
  LONGS_EQUAL(as_int(SkillRefusal::kWrongGrasp), decode(b));
}

TEST(SkillImage, CrcVersionSizeMagicAndSecfSetAreRefused) {
  const std::vector<std::uint8_t> good = test::encode(g, s, grasp, *c);
  std::vector<std::uint8_t> b = good;
  b[120] ^= 1;
  LONGS_EQUAL(as_int(SkillRefusal::kCrc), decode(b));
  b = good;
  b[4] = 2;
  fix_crc(b);
  LONGS_EQUAL(as_int(SkillRefusal::kVersion), decode(b));
  b = good;
  b[6] = 7;
  fix_crc(b);
  LONGS_EQUAL(as_int(SkillRefusal::kSecfSet), decode(b));
  b = good;
  b.pop_back();
  LONGS_EQUAL(as_int(SkillRefusal::kSize), decode(b));
  b = good;
  b[0] = 'X';
  LONGS_EQUAL(as_int(SkillRefusal::kBadMagic), decode(b));
  LONGS_EQUAL(as_int(SkillRefusal::kTooShort), decode(std::vector<std::uint8_t>(good.begin(), good.begin() + 50)));
}

TEST(SkillImage, DuplicateNodesBrokenPathsAndMotionlessNodesAreRefused) {
  g.nodes[1].secf = static_cast<std::uint8_t>(Secf::kNoContact);
  LONGS_EQUAL(as_int(SkillRefusal::kDuplicateNode), as_int(check_graph(g)));
  g = test::seed_graph();
  g.nodes[0].next = 4;  // path 0 into path 1's node
  LONGS_EQUAL(as_int(SkillRefusal::kBrokenPath), as_int(check_graph(g)));
  g = test::seed_graph();
  g.nodes[2].direction[2] = 0;
  LONGS_EQUAL(as_int(SkillRefusal::kInvalidField), as_int(check_graph(g)));
  g = test::seed_graph();
  g.nodes[2].direction[2] = -8000;  // not of unit length
  LONGS_EQUAL(as_int(SkillRefusal::kInvalidField), as_int(check_graph(g)));
}

TEST(SkillImage, ARefusedClassifierRefusesTheSkillAndNothingChanges) {
  std::vector<std::uint8_t> b = test::encode(g, s, grasp, *c);
  const std::size_t classifier_at = kSkillHeaderBytes + 16u * g.node_count;
  b[classifier_at + 30] ^= 1;  // inside the classifier: its own CRC fails
  fix_crc(b);
  SkillGraph out;
  out.node_count = 3;
  SkillSettings so;
  so.linear_speed_um_s = 1234;
  Grasp go;
  auto into = std::make_unique<SecfClassifier>();
  LONGS_EQUAL(as_int(SkillRefusal::kClassifier), as_int(decode_skill(b.data(), b.size(), grasp, out, so, go, *into)));
  LONGS_EQUAL(3, out.node_count);
  LONGS_EQUAL(1234, so.linear_speed_um_s);
  LONGS_EQUAL(0, into->categories());
}

TEST(SkillImage, InvalidSettingsAreNotEncoded) {
  s.force_set_mN = s.force_limit_mN;  // set value must be below the limit
  CHECK(test::encode(g, s, grasp, *c).empty());
  CHECK_FALSE(settings_valid(s));
}
