// A small trained classifier and seed 002's two merged sequences (§IV-C) for the secf tests.
#pragma once

#include <cstdint>
#include <vector>

#include "secf/secf_classifier.hpp"
#include "secf/skill_image.hpp"

namespace ftskill::secf::test {

// A wrench in N and N·m for a classifier's normalise().
inline NormalisedWrench wrench(const SecfClassifier& c, double fx, double fy, double fz, double mx, double my,
                               double mz) {
  const std::int32_t f[3] = {static_cast<std::int32_t>(fx * 1000), static_cast<std::int32_t>(fy * 1000),
                             static_cast<std::int32_t>(fz * 1000)};
  const std::int32_t m[3] = {static_cast<std::int32_t>(mx * 1000), static_cast<std::int32_t>(my * 1000),
                             static_cast<std::int32_t>(mz * 1000)};
  return c.normalise(f, m);
}

// Three SECFs far apart: no contact (zero), bottom (fz 6 N), right side (fx -6 N, my 0.12 N·m),
// each learned at a few force levels.
inline void train_three(SecfClassifier& c) {
  for (double k = 0.8; k <= 1.21; k += 0.1) {
    (void)c.learn(wrench(c, 0, 0, 0, 0, 0, 0), static_cast<std::uint8_t>(Secf::kNoContact));
    (void)c.learn(wrench(c, 0, 0, 6 * k, 0, 0, 0), static_cast<std::uint8_t>(Secf::kBottom));
    (void)c.learn(wrench(c, -6 * k, 0, 0, 0, 0.12 * k, 0), static_cast<std::uint8_t>(Secf::kRightSide));
  }
}

inline SkillNode node(Secf s, std::uint8_t path, std::uint8_t next, std::int16_t dx, std::int16_t dy, std::int16_t dz,
                      std::int16_t rz) {
  SkillNode n;
  n.secf = static_cast<std::uint8_t>(s);
  n.path = path;
  n.next = next;
  n.direction[0] = dx;
  n.direction[1] = dy;
  n.direction[2] = dz;
  n.rotation[2] = rz;
  return n;
}

// Path 0 (A): no contact -> right front edge -> right side -> right bottom (goal).
// Path 1 (B): no contact -> bottom -> right front bottom -> right bottom.
inline SkillGraph seed_graph() {
  SkillGraph g;
  g.goal = static_cast<std::uint8_t>(Secf::kRightBottom);
  g.path_count = 2;
  g.node_count = 6;
  g.nodes[0] = node(Secf::kNoContact, 0, 1, 15700, 0, -4700, 0);  // (0.958, 0, -0.287)
  g.nodes[1] = node(Secf::kRightFrontEdge, 0, 2, 0, 0, 0, -kQ14One);
  g.nodes[2] = node(Secf::kRightSide, 0, kToGoal, 0, 0, -kQ14One, 0);
  g.nodes[3] = node(Secf::kNoContact, 1, 4, 3200, 0, -16070, 0);
  g.nodes[4] = node(Secf::kBottom, 1, 5, kQ14One, 0, 0, 0);
  g.nodes[5] = node(Secf::kRightFrontBottom, 1, kToGoal, 0, 0, 0, -kQ14One);
  return g;
}

inline std::vector<std::uint8_t> encode(const SkillGraph& g, const SkillSettings& s, const Grasp& grasp,
                                        const SecfClassifier& c) {
  std::vector<std::uint8_t> b(kMaxSkillImageBytes);
  std::size_t n = 0;
  if (!ok(encode_skill(g, s, grasp, c, b.data(), b.size(), n))) return {};
  b.resize(n);
  return b;
}

}  // namespace ftskill::secf::test
