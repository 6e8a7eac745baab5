// firmware/secf/contact_formation.hpp — the single-ended contact formations (SECFs) of seed 002's
// task: a square block held by the robot (grasped at the centre of its top face) is seated into a
// corner of an open box, right side against the right wall, bottom on the floor (the goal).
//
// An SECF names what of the held block touches something, whatever it touches (seed 002, §III:
// "edge 1 of the grasped object touches any side"). Tool frame of the block: x to the right (towards
// the right wall), y to the back (away from the operator, towards the back wall), z up; the block
// fills z in [-h, 0] below the grasp. "front" is -y. docs/secf.md draws each one and gives the wrench
// it produces.
//
// The numbering is what the classifier's classes, the skill image's nodes and the events files'
// names stand for: kSecfSetVersion changes whenever it does, and an image made for another set is
// refused. O(1) everything, no state.
#pragma once

#include <cstdint>

namespace ftskill::secf {

enum class Secf : std::uint8_t {
  kNoContact = 0,
  kBottom = 1,             // the bottom face flat on the floor
  kRightFrontEdge = 2,     // the right front vertical edge against the right wall (block yawed)
  kRightSide = 3,          // the right face flat against the right wall
  kRightBottom = 4,        // right face on the wall and bottom face on the floor: the goal
  kRightFrontBottom = 5,   // bottom on the floor and the right front edge against the wall
  kRightBackEdge = 6,      // the right back vertical edge against the right wall (yawed the other way)
  kRightBackBottom = 7,    // bottom on the floor and the right back edge against the wall
  kBottomRightEdge = 8,    // the bottom's right edge on the floor (block rolled)
  kBottomLeftEdge = 9,     // the bottom's left edge on the floor
  kBottomFrontEdge = 10,   // the bottom's front edge on the floor (block pitched)
  kBottomBackEdge = 11,    // the bottom's back edge on the floor
  kBackSide = 12,          // the back face flat against the back wall
  kBackBottom = 13,        // back face on the back wall and bottom face on the floor
};

constexpr std::uint8_t kSecfCount = 14;
// The classifier's "no SECF": no category close enough (secf_classifier.hpp).
constexpr std::uint8_t kUnclassified = 0xFF;
// Version of the set above (names and numbering), carried by every image that names SECFs.
constexpr std::uint16_t kSecfSetVersion = 1;

constexpr bool is_valid_secf(std::uint8_t code) { return code < kSecfCount; }

// The operator's names: what `ftskill skill` writes and reads ("right-front-edge"); "unclassified"
// for kUnclassified, "invalid" for any other code.
constexpr const char* secf_name(std::uint8_t code) {
  switch (code) {
    case 0: return "no-contact";
    case 1: return "bottom";
    case 2: return "right-front-edge";
    case 3: return "right-side";
    case 4: return "right-bottom";
    case 5: return "right-front-bottom";
    case 6: return "right-back-edge";
    case 7: return "right-back-bottom";
    case 8: return "bottom-right-edge";
    case 9: return "bottom-left-edge";
    case 10: return "bottom-front-edge";
    case 11: return "bottom-back-edge";
    case 12: return "back-side";
    case 13: return "back-bottom";
    case kUnclassified: return "unclassified";
    default: return "invalid";
  }
}
constexpr const char* secf_name(Secf s) { return secf_name(static_cast<std::uint8_t>(s)); }

// Parses a name of secf_name() (SECFs only, not "unclassified"); false, out unchanged, otherwise.
// O(kSecfCount x name length).
constexpr bool parse_secf(const char* s, std::uint8_t& out) {
  for (std::uint8_t i = 0; i < kSecfCount; ++i) {
    const char* name = secf_name(i);
    int k = 0;
    while (name[k] != '\0' && s[k] == name[k]) ++k;
    if (name[k] == '\0' && s[k] == '\0') {
      out = i;
      return true;
    }
  }
  return false;
}

}  // namespace ftskill::secf
