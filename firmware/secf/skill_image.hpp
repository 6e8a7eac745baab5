// firmware/secf/skill_image.hpp — a contact-formation skill: its graph (seed 002 §III, §IV-C), its
// settings, the grasp it was demonstrated with, and its board image.
//
// THE GRAPH
//   Nodes are (SECF, path) pairs; each node carries the reference velocity that drives the part from
//   its SECF towards the next one of its path (seed 002 §IV-B: a normalised translation direction
//   and a normalised rotation direction, Q14 = 16384 for 1.0, in the robot's base frame, driven at
//   the settings' constant speeds), and its next node (same path) or the goal. Path 0 is the
//   primary path; every path ends at the one goal SECF, which is no node (it has no command).
//   check_graph() is §III's convergence condition: every node reaches the goal, and there is no
//   loop. With one successor a node, "no loop" and "reaches the goal" are both seen by following
//   successors at most node_count steps.
//
// SKILL IMAGE (version 1, little-endian, no padding; `ftskill skill export --board FILE`)
//   offset size  field
//   0      4     magic "SECS"
//   4      2     layout version (kSkillImageVersion)      6  2  SECF set version (kSecfSetVersion)
//   8      4     total size, the CRC included
//   12     1     nodes N (1..kMaxNodes)   13  1  paths P (1..kMaxPaths)   14  1  goal SECF   15  1  reserved 0
//   16     4     classifier image size C
//   20     40    grasp: name (16, NUL-padded, printable), offset x, y, z (int32 um), rotation
//                rx, ry, rz (int32 mdeg) of the block in the tool frame
//   60     4     reserved 0
//   64     48    settings: persist ms (u16), reaction (u8), back-off percent (u8), linear speed um/s,
//                angular speed mdeg/s, force limit mN, force set value mN, limit gain um/s per N,
//                guard force mN, guard moment mN·m (u32 each), guard hold ms, back-off ms, hold ms,
//                node timeout ms (u16 each), 8 reserved 0
//   112    16 N  nodes: SECF, path, next (a node index, kToGoal 0xFE), reserved 0, translation
//                direction x, y, z and rotation direction x, y, z (int16 Q14 each)
//   ..     C     the classifier image (secf_classifier.hpp), with its own CRC
//   ..     4     CRC-32 (core/crc.hpp) of every byte before it
//   Bounded: at most 112 + 16 x 32 + the classifier's 24 + 10 + 128 x 26 + 16 x 24 + 4 + 4
//   = 4,378 bytes (kMaxSkillImageBytes).
//
// GUARANTEES
//   decode_skill() checks everything before it changes anything (all or nothing), in this order,
//   each refusal its own SkillRefusal: too short, magic, version, SECF set, size, CRC, capacity,
//   a field out of range (settings, grasp name, node fields, a direction neither 0 nor of length
//   1 +- 6 %, a node with no motion at all), the grasp (not the board's: kWrongGrasp), duplicate
//   nodes, a successor in another path or past the nodes, a loop, a node that cannot reach the
//   goal, the classifier image's own refusal.
// COST
//   decode: O(size) for the CRCs plus O(N^2) (32 x 32 steps) for the graph; meant for an image
//   transfer, never a control period. find_node: O(N). No heap, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "secf/contact_formation.hpp"
#include "secf/secf_classifier.hpp"

namespace ftskill::secf {

constexpr int kMaxNodes = 32;
constexpr int kMaxPaths = 8;
constexpr std::uint8_t kToGoal = 0xFE;
constexpr std::uint8_t kNoNode = 0xFF;
constexpr std::int16_t kQ14One = 16384;

// What the supervisor does when an event names an SECF that is no node of the skill.
enum class OutsideGraphReaction : std::uint8_t {
  kHold = 0,     // zero velocity (force limit still active) until an SECF of the graph returns; stop after hold ms
  kBackOff = 1,  // reverse the last command at back-off percent of it, until an SECF of the graph; stop after back-off ms
  kStop = 2,     // stop at once, StopReason::kOutsideGraph
};
const char* to_string(OutsideGraphReaction r);
bool parse_reaction(const char* s, OutsideGraphReaction& out);

// Settings of the supervisor (supervisor.hpp) that travel with the skill. Defaults: docs/secf.md,
// "Decisions".
struct SkillSettings {
  std::uint16_t persist_ms = 100;            // event persistence (§IV-A's 10 Hz)
  OutsideGraphReaction reaction = OutsideGraphReaction::kBackOff;
  std::uint8_t back_off_percent = 50;        // of the last command, 1..100
  std::uint32_t linear_speed_um_s = 5000;    // 5 mm/s along a node's direction
  std::uint32_t angular_speed_mdeg_s = 2000; // 2 deg/s about a node's rotation direction
  std::uint32_t force_limit_mN = 8000;       // above |f| = 8 N the command is corrected ...
  std::uint32_t force_set_mN = 5000;         // ... towards |f| = 5 N
  std::uint32_t limit_gain_um_s_per_N = 2000;  // 2 mm/s of correction per N above the set value
  std::uint32_t guard_force_mN = 15000;      // |f| above 15 N: the force guard
  std::uint32_t guard_moment_mNm = 600;      // |m| above 0.6 N·m: the force guard
  std::uint16_t guard_hold_ms = 500;         // a guard that lasts longer stops the skill
  std::uint16_t back_off_ms = 1000;
  std::uint16_t hold_ms = 2000;
  std::uint16_t node_timeout_ms = 20000;     // longest time in one node
};
// True when every setting is in its range (0 < set < limit < guard; speeds 1..100,000; percent
// 1..100; persistence <= 2,000 ms; timeouts > 0). O(1).
bool settings_valid(const SkillSettings& s);

constexpr std::size_t kGraspNameBytes = 16;
struct Grasp {
  char name[kGraspNameBytes] = {'c', 'e', 'n', 't', 'r', 'e', '-', 't', 'o', 'p', '\0'};
  std::int32_t offset_um[3] = {0, 0, 0};
  std::int32_t rotation_mdeg[3] = {0, 0, 0};
};
bool same_grasp(const Grasp& a, const Grasp& b);  // every byte of the name and every number equal

struct SkillNode {
  std::uint8_t secf = 0;
  std::uint8_t path = 0;
  std::uint8_t next = kToGoal;  // a node index of the same path, or kToGoal
  std::int16_t direction[3] = {0, 0, 0};  // unit translation direction, Q14, base frame
  std::int16_t rotation[3] = {0, 0, 0};   // unit rotation direction, Q14 (about base x, y, z)
};

struct SkillGraph {
  std::uint8_t goal = static_cast<std::uint8_t>(Secf::kRightBottom);
  std::uint8_t node_count = 0;
  std::uint8_t path_count = 0;
  SkillNode nodes[kMaxNodes] = {};

  // The node of `secf` in `path`, else the node of `secf` in the lowest path that has one, else
  // kNoNode. O(N).
  std::uint8_t find_node(std::uint8_t secf, std::uint8_t path) const;
};

enum class SkillRefusal : std::uint8_t {
  kNone = 0,
  kTooShort,
  kBadMagic,
  kVersion,
  kSecfSet,
  kSize,
  kCrc,
  kCapacity,
  kInvalidField,
  kWrongGrasp,
  kDuplicateNode,
  kBrokenPath,
  kLoop,
  kGoalUnreachable,
  kClassifier,
};
const char* to_string(SkillRefusal r);

// §III's convergence condition and the fields of the graph (GUARANTEES: from "capacity" on, the
// grasp aside). O(N^2).
SkillRefusal check_graph(const SkillGraph& g);

constexpr std::size_t kSkillHeaderBytes = 112;
constexpr std::size_t kMaxSkillImageBytes =
    kSkillHeaderBytes + 16u * kMaxNodes + kClassifierHeaderBytes + 10u + kCategories * 26u + kClasses * 24u + 4u + 4u;

// The image size for a graph and a classifier. O(1).
std::size_t skill_image_size(const SkillGraph& g, const SecfClassifier& c);

// Writes the image: kOk and written; kFull when capacity is short; kInvalidArgument when the
// settings, the grasp name or the graph do not check (nothing written past the buffer).
[[nodiscard]] Status encode_skill(const SkillGraph& g, const SkillSettings& s, const Grasp& grasp,
                                  const SecfClassifier& c, std::uint8_t* out, std::size_t capacity,
                                  std::size_t& written);

// Every check (GUARANTEES) against the board's grasp and the capacity of `capacity` (any
// classifier: only its compile-time capacity is read), changing nothing. 520 bytes of stack.
SkillRefusal check_skill(const std::uint8_t* data, std::size_t len, const Grasp& board_grasp,
                         const SecfClassifier& capacity);
// check_skill(), then the graph, settings, grasp and classifier into the outputs; all or nothing.
SkillRefusal decode_skill(const std::uint8_t* data, std::size_t len, const Grasp& board_grasp, SkillGraph& g,
                          SkillSettings& s, Grasp& grasp, SecfClassifier& c);

}  // namespace ftskill::secf
