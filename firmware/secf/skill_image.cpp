// firmware/secf/skill_image.cpp — the skill graph's checks and its image; layout and guarantees in
// skill_image.hpp.
#include "secf/skill_image.hpp"

#include "core/bytes.hpp"
#include "core/crc.hpp"

namespace ftskill::secf {

namespace {

constexpr std::uint32_t kSkillMagic = 0x53434553u;  // "SECS"
constexpr std::uint16_t kSkillImageVersion = 1;
constexpr std::size_t kNodeBytes = 16;
constexpr std::uint32_t kMaxSpeed = 100000;

// A direction is 0 or of length 1 +- 6 % (length^2 within 0.88..1.12 of 2^28).
bool direction_valid(const std::int16_t d[3]) {
  std::int64_t n = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] > kQ14One || d[i] < -kQ14One) return false;
    n += static_cast<std::int64_t>(d[i]) * d[i];
  }
  constexpr std::int64_t one = static_cast<std::int64_t>(kQ14One) * kQ14One;
  return n == 0 || (n >= one * 88 / 100 && n <= one * 112 / 100);
}
bool is_zero(const std::int16_t d[3]) { return d[0] == 0 && d[1] == 0 && d[2] == 0; }

bool grasp_name_valid(const char* name) {
  if (name[0] == '\0') return false;
  for (std::size_t i = 0; i < kGraspNameBytes; ++i) {
    if (name[i] == '\0') {
      for (std::size_t k = i; k < kGraspNameBytes; ++k) {
        if (name[k] != '\0') return false;
      }
      return true;
    }
    if (name[i] < 0x21 || name[i] > 0x7E) return false;
  }
  return false;
}

void put_settings(std::uint8_t* p, const SkillSettings& s) {
  put_le16(p, s.persist_ms);
  p[2] = static_cast<std::uint8_t>(s.reaction);
  p[3] = s.back_off_percent;
  put_le32(p + 4, s.linear_speed_um_s);
  put_le32(p + 8, s.angular_speed_mdeg_s);
  put_le32(p + 12, s.force_limit_mN);
  put_le32(p + 16, s.force_set_mN);
  put_le32(p + 20, s.limit_gain_um_s_per_N);
  put_le32(p + 24, s.guard_force_mN);
  put_le32(p + 28, s.guard_moment_mNm);
  put_le16(p + 32, s.guard_hold_ms);
  put_le16(p + 34, s.back_off_ms);
  put_le16(p + 36, s.hold_ms);
  put_le16(p + 38, s.node_timeout_ms);
  for (int i = 40; i < 48; ++i) p[i] = 0;
}

bool get_settings(const std::uint8_t* p, SkillSettings& s) {
  if (p[2] > static_cast<std::uint8_t>(OutsideGraphReaction::kStop)) return false;
  for (int i = 40; i < 48; ++i) {
    if (p[i] != 0) return false;
  }
  s.persist_ms = get_le16(p);
  s.reaction = static_cast<OutsideGraphReaction>(p[2]);
  s.back_off_percent = p[3];
  s.linear_speed_um_s = get_le32(p + 4);
  s.angular_speed_mdeg_s = get_le32(p + 8);
  s.force_limit_mN = get_le32(p + 12);
  s.force_set_mN = get_le32(p + 16);
  s.limit_gain_um_s_per_N = get_le32(p + 20);
  s.guard_force_mN = get_le32(p + 24);
  s.guard_moment_mNm = get_le32(p + 28);
  s.guard_hold_ms = get_le16(p + 32);
  s.back_off_ms = get_le16(p + 34);
  s.hold_ms = get_le16(p + 36);
  s.node_timeout_ms = get_le16(p + 38);
  return settings_valid(s);
}

void put_grasp(std::uint8_t* p, const Grasp& g) {
  for (std::size_t i = 0; i < kGraspNameBytes; ++i) p[i] = static_cast<std::uint8_t>(g.name[i]);
  for (int i = 0; i < 3; ++i) {
    put_le32(p + 16 + 4 * i, static_cast<std::uint32_t>(g.offset_um[i]));
    put_le32(p + 28 + 4 * i, static_cast<std::uint32_t>(g.rotation_mdeg[i]));
  }
}
void get_grasp(const std::uint8_t* p, Grasp& g) {
  for (std::size_t i = 0; i < kGraspNameBytes; ++i) g.name[i] = static_cast<char>(p[i]);
  for (int i = 0; i < 3; ++i) {
    g.offset_um[i] = static_cast<std::int32_t>(get_le32(p + 16 + 4 * i));
    g.rotation_mdeg[i] = static_cast<std::int32_t>(get_le32(p + 28 + 4 * i));
  }
}

void put_node(std::uint8_t* p, const SkillNode& n) {
  p[0] = n.secf;
  p[1] = n.path;
  p[2] = n.next;
  p[3] = 0;
  for (int i = 0; i < 3; ++i) {
    put_le16(p + 4 + 2 * i, static_cast<std::uint16_t>(n.direction[i]));
    put_le16(p + 10 + 2 * i, static_cast<std::uint16_t>(n.rotation[i]));
  }
}
bool get_node(const std::uint8_t* p, SkillNode& n) {
  n.secf = p[0];
  n.path = p[1];
  n.next = p[2];
  for (int i = 0; i < 3; ++i) {
    n.direction[i] = static_cast<std::int16_t>(get_le16(p + 4 + 2 * i));
    n.rotation[i] = static_cast<std::int16_t>(get_le16(p + 10 + 2 * i));
  }
  return p[3] == 0;
}

}  // namespace

const char* to_string(OutsideGraphReaction r) {
  switch (r) {
    case OutsideGraphReaction::kHold: return "hold";
    case OutsideGraphReaction::kBackOff: return "back-off";
    case OutsideGraphReaction::kStop: return "stop";
  }
  return "invalid";
}

bool parse_reaction(const char* s, OutsideGraphReaction& out) {
  for (std::uint8_t i = 0; i <= static_cast<std::uint8_t>(OutsideGraphReaction::kStop); ++i) {
    const char* name = to_string(static_cast<OutsideGraphReaction>(i));
    int k = 0;
    while (name[k] != '\0' && s[k] == name[k]) ++k;
    if (name[k] == '\0' && s[k] == '\0') {
      out = static_cast<OutsideGraphReaction>(i);
      return true;
    }
  }
  return false;
}

bool settings_valid(const SkillSettings& s) {
  return s.persist_ms <= 2000 && s.reaction <= OutsideGraphReaction::kStop && s.back_off_percent >= 1 &&
         s.back_off_percent <= 100 && s.linear_speed_um_s >= 1 && s.linear_speed_um_s <= kMaxSpeed &&
         s.angular_speed_mdeg_s >= 1 && s.angular_speed_mdeg_s <= kMaxSpeed && s.force_set_mN > 0 &&
         s.force_set_mN < s.force_limit_mN && s.force_limit_mN < s.guard_force_mN && s.guard_force_mN <= 1000000 &&
         s.limit_gain_um_s_per_N <= 100000 && s.guard_moment_mNm > 0 && s.guard_moment_mNm <= 1000000 &&
         s.guard_hold_ms > 0 && s.back_off_ms > 0 && s.hold_ms > 0 && s.node_timeout_ms > 0;
}

bool same_grasp(const Grasp& a, const Grasp& b) {
  for (std::size_t i = 0; i < kGraspNameBytes; ++i) {
    if (a.name[i] != b.name[i]) return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (a.offset_um[i] != b.offset_um[i] || a.rotation_mdeg[i] != b.rotation_mdeg[i]) return false;
  }
  return true;
}

std::uint8_t SkillGraph::find_node(std::uint8_t secf, std::uint8_t path) const {
  std::uint8_t other = kNoNode;
  for (std::uint8_t i = 0; i < node_count; ++i) {
    if (nodes[i].secf != secf) continue;
    if (nodes[i].path == path) return i;
    if (other == kNoNode || nodes[i].path < nodes[other].path) other = i;
  }
  return other;
}

const char* to_string(SkillRefusal r) {
  switch (r) {
    case SkillRefusal::kNone: return "ok";
    case SkillRefusal::kTooShort: return "too short for a skill image";
    case SkillRefusal::kBadMagic: return "not a skill image (magic)";
    case SkillRefusal::kVersion: return "unsupported skill layout version";
    case SkillRefusal::kSecfSet: return "made for another SECF set";
    case SkillRefusal::kSize: return "size does not match";
    case SkillRefusal::kCrc: return "CRC-32 does not check";
    case SkillRefusal::kCapacity: return "more nodes or paths than the board holds";
    case SkillRefusal::kInvalidField: return "a field is out of range";
    case SkillRefusal::kWrongGrasp: return "demonstrated with another grasp";
    case SkillRefusal::kDuplicateNode: return "an SECF twice in one path";
    case SkillRefusal::kBrokenPath: return "a successor outside its path";
    case SkillRefusal::kLoop: return "the graph has a loop";
    case SkillRefusal::kGoalUnreachable: return "a node does not reach the goal";
    case SkillRefusal::kClassifier: return "the classifier is refused";
  }
  return "?";
}

SkillRefusal check_graph(const SkillGraph& g) {
  if (g.node_count == 0 || g.node_count > kMaxNodes || g.path_count == 0 || g.path_count > kMaxPaths) {
    return SkillRefusal::kCapacity;
  }
  if (!is_valid_secf(g.goal)) return SkillRefusal::kInvalidField;
  bool path_seen[kMaxPaths] = {};
  for (std::uint8_t i = 0; i < g.node_count; ++i) {
    const SkillNode& n = g.nodes[i];
    if (!is_valid_secf(n.secf) || n.secf == g.goal || n.path >= g.path_count || !direction_valid(n.direction) ||
        !direction_valid(n.rotation) || (is_zero(n.direction) && is_zero(n.rotation)) ||
        (n.next != kToGoal && n.next >= g.node_count && n.next != kNoNode)) {
      return SkillRefusal::kInvalidField;
    }
    path_seen[n.path] = true;
  }
  for (std::uint8_t p = 0; p < g.path_count; ++p) {
    if (!path_seen[p]) return SkillRefusal::kInvalidField;
  }
  for (std::uint8_t i = 0; i < g.node_count; ++i) {
    for (std::uint8_t k = static_cast<std::uint8_t>(i + 1); k < g.node_count; ++k) {
      if (g.nodes[i].secf == g.nodes[k].secf && g.nodes[i].path == g.nodes[k].path) return SkillRefusal::kDuplicateNode;
    }
    const std::uint8_t next = g.nodes[i].next;
    if (next < g.node_count && g.nodes[next].path != g.nodes[i].path) return SkillRefusal::kBrokenPath;
  }
  // One successor a node: following them from each node either reaches the goal, ends in a node
  // without successor, or, after node_count steps, is going round a loop.
  for (std::uint8_t i = 0; i < g.node_count; ++i) {
    std::uint8_t at = i;
    int steps = 0;
    while (at != kToGoal) {
      if (at == kNoNode) return SkillRefusal::kGoalUnreachable;
      if (++steps > g.node_count) return SkillRefusal::kLoop;
      at = g.nodes[at].next;
    }
  }
  return SkillRefusal::kNone;
}

std::size_t skill_image_size(const SkillGraph& g, const SecfClassifier& c) {
  return kSkillHeaderBytes + kNodeBytes * g.node_count + c.image_size() + 4u;
}

Status encode_skill(const SkillGraph& g, const SkillSettings& s, const Grasp& grasp, const SecfClassifier& c,
                    std::uint8_t* out, std::size_t capacity, std::size_t& written) {
  if (!settings_valid(s) || !grasp_name_valid(grasp.name) || check_graph(g) != SkillRefusal::kNone) {
    return Status::kInvalidArgument;
  }
  const std::size_t size = skill_image_size(g, c);
  if (out == nullptr || capacity < size) return Status::kFull;
  put_le32(out, kSkillMagic);
  put_le16(out + 4, kSkillImageVersion);
  put_le16(out + 6, kSecfSetVersion);
  put_le32(out + 8, static_cast<std::uint32_t>(size));
  out[12] = g.node_count;
  out[13] = g.path_count;
  out[14] = g.goal;
  out[15] = 0;
  put_le32(out + 16, static_cast<std::uint32_t>(c.image_size()));
  put_grasp(out + 20, grasp);
  put_le32(out + 60, 0);
  put_settings(out + 64, s);
  for (std::uint8_t i = 0; i < g.node_count; ++i) put_node(out + kSkillHeaderBytes + kNodeBytes * i, g.nodes[i]);
  std::size_t classifier_written = 0;
  const std::size_t at = kSkillHeaderBytes + kNodeBytes * g.node_count;
  if (!ok(c.encode(out + at, size - at - 4u, classifier_written))) return Status::kFull;
  put_le32(out + size - 4, crc32(out, size - 4));
  written = size;
  return Status::kOk;
}

namespace {

// The checks with the decoded parts in the outputs (which the caller throws away on a refusal).
SkillRefusal read_skill(const std::uint8_t* data, std::size_t len, const Grasp& board_grasp, SkillGraph& g,
                        SkillSettings& s, Grasp& grasp, const SecfClassifier& checker) {
  if (data == nullptr || len < kSkillHeaderBytes + 4u) return SkillRefusal::kTooShort;
  if (get_le32(data) != kSkillMagic) return SkillRefusal::kBadMagic;
  if (get_le16(data + 4) != kSkillImageVersion) return SkillRefusal::kVersion;
  if (get_le16(data + 6) != kSecfSetVersion) return SkillRefusal::kSecfSet;
  const std::uint32_t size = get_le32(data + 8);
  const std::uint32_t csize = get_le32(data + 16);
  if (size != len || static_cast<std::uint64_t>(csize) + kSkillHeaderBytes + kNodeBytes * data[12] + 4u != size) {
    return SkillRefusal::kSize;
  }
  if (get_le32(data + size - 4) != crc32(data, size - 4)) return SkillRefusal::kCrc;
  if (data[12] == 0 || data[12] > kMaxNodes || data[13] == 0 || data[13] > kMaxPaths ||
      size > kMaxSkillImageBytes) {
    return SkillRefusal::kCapacity;
  }
  get_grasp(data + 20, grasp);
  if (data[15] != 0 || get_le32(data + 60) != 0 || !grasp_name_valid(grasp.name) || !get_settings(data + 64, s)) {
    return SkillRefusal::kInvalidField;
  }
  g.node_count = data[12];
  g.path_count = data[13];
  g.goal = data[14];
  for (std::uint8_t i = 0; i < g.node_count; ++i) {
    if (!get_node(data + kSkillHeaderBytes + kNodeBytes * i, g.nodes[i])) return SkillRefusal::kInvalidField;
  }
  const SkillRefusal graph = check_graph(g);
  if (graph == SkillRefusal::kInvalidField || graph == SkillRefusal::kCapacity) return graph;
  if (!same_grasp(grasp, board_grasp)) return SkillRefusal::kWrongGrasp;
  if (graph != SkillRefusal::kNone) return graph;
  const std::uint8_t* classifier = data + kSkillHeaderBytes + kNodeBytes * g.node_count;
  if (checker.check(classifier, csize) != ClassifierRefusal::kNone) return SkillRefusal::kClassifier;
  return SkillRefusal::kNone;
}

}  // namespace

SkillRefusal check_skill(const std::uint8_t* data, std::size_t len, const Grasp& board_grasp,
                         const SecfClassifier& capacity) {
  SkillGraph g;  // 520 bytes of stack
  SkillSettings s;
  Grasp grasp;
  return read_skill(data, len, board_grasp, g, s, grasp, capacity);
}

SkillRefusal decode_skill(const std::uint8_t* data, std::size_t len, const Grasp& board_grasp, SkillGraph& g,
                          SkillSettings& s, Grasp& grasp, SecfClassifier& c) {
  SkillGraph g2;
  SkillSettings s2;
  Grasp grasp2;
  const SkillRefusal r = read_skill(data, len, board_grasp, g2, s2, grasp2, c);
  if (r != SkillRefusal::kNone) return r;
  const std::uint32_t csize = get_le32(data + 16);
  (void)c.decode(data + kSkillHeaderBytes + kNodeBytes * g2.node_count, csize);  // checked: cannot refuse
  g = g2;
  s = s2;
  grasp = grasp2;
  return SkillRefusal::kNone;
}

}  // namespace ftskill::secf
