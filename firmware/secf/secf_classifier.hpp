// firmware/secf/secf_classifier.hpp — the state classifier of seed 002 (§III, w = h(y); §IV-A): one
// F/T sample to one SECF, or "unclassified", with the bounded Fuzzy ARTMAP of firmware/artmap used as
// a supervised classifier (one ARTb class per SECF, learn_class()).
//
// INPUT
//   The sample's force (mN) and moment (mN·m) in the tool frame (core/percept.hpp), normalised by the
//   classifier's own full scales (docs/conventions.md, "Normalised wrench": u = 0.5 + 0.5 v / s,
//   clipped), not the pipeline's: the contact wrenches of a 40 mm block are a fraction of the
//   pipeline's 40 N / 2 N·m, and the weights only mean something with the scales they were trained
//   with, so the scales travel with the weights (the classifier image below).
//   Then, by default, its direction: h = u - 0.5 is scaled to length 0.5 (u = 0.5 + 0.5 h / |h|),
//   so a contact pressed with 2 N and with 12 N gives one pattern (the SECF is in the ratios of the
//   components: which way the part is pushed and about which arm); a wrench with |h| below the
//   direction floor (default 0.06, 1.2 N at 20 N full scale) has no direction and becomes the zero
//   wrench (all 0.5): no contact. direction_floor 0 keeps the raw normalised wrench.
//
// ANSWER
//   The SECF of the category with the highest ARTMAP choice, when the pattern lies inside that
//   category's box or close to it: the box would grow by |w_J| - |I ^ w_J| to take it in (0 inside;
//   the L1 distance from the box), and that must not exceed 6 x the recall distance (default 0.05
//   a component). Otherwise kUnclassified: nothing near what was trained. (The ARTMAP's own match
//   |I ^ w_J| / |I| is no test of novelty here: inside a wide box it is low.) Also kUnclassified:
//   an empty network, a sample the pipeline flagged.
//
// CAPACITY, AND WHAT "FULL" DOES
//   kCategories (128) ARTa categories, kClasses (16 >= kSecfCount) ARTb classes. A training sample
//   that needs a new category when all 128 are committed is refused (Status::kFull), nothing is
//   changed or overwritten, and diagnostics().refused counts it: the classifier keeps answering with
//   what it has, and the host trainer reports the refusals (`ftskill skill train-classifier`).
//
// COST
//   normalise: 6 clips and 6 multiplies (a reciprocal per axis, computed when the scales are set),
//   then for the direction a 16-step integer square root and 6 divisions. classify: normalise + ARTMAP predict, O(N_a x 12) (about 67 QEMU instructions a
//   committed category, docs/performance.md); learn: ARTMAP learn_class. Memory: the ARTMAP of
//   128 x 6 (about 4.5 KiB) plus 32 bytes. No heap; one task only.
//
// CLASSIFIER IMAGE (version 1, little-endian; what `ftskill skill train-classifier` writes, and the
// last block of a skill image)
//   offset size  field
//   0      4     magic "SECC"
//   4      2     layout version (kClassifierImageVersion)
//   6      2     SECF set version (contact_formation.hpp, kSecfSetVersion)
//   8      4     total size in bytes, the CRC included
//   12     4     force full scale, mN (> 0)        16  4  moment full scale, mN·m (> 0)
//   20     2     recall distance, Unorm (<= 1)    22  2  direction floor (<= 16384; 0: raw wrench)
//   24     ..    the ARTMAP's export (artmap.hpp, export_weights: format, 6, 16, used_a, used_b, ...)
//   ..     4     CRC-32 (core/crc.hpp) of every byte before it
//   Refusals, each its own ClassifierRefusal, in this order: too short, magic, version, SECF set,
//   size, CRC, a field out of range, the weights (the ARTMAP's own checks, capacity included).
//   decode is all or nothing: on a refusal the classifier is unchanged.
#pragma once

#include <cstddef>
#include <cstdint>

#include "artmap/artmap.hpp"
#include "core/normalised_wrench.hpp"
#include "core/percept.hpp"
#include "secf/contact_formation.hpp"

namespace ftskill::secf {

constexpr int kCategories = 128;
constexpr int kClasses = 16;
static_assert(kClasses >= kSecfCount, "one ARTb class per SECF");

using SecfNetwork = artmap::FuzzyArtmap<6, kCategories, kClasses>;

struct ClassifierSettings {
  std::uint32_t force_full_scale_mN = 20000;   // 20 N: a 15 N contact with friction stays inside
  std::uint32_t moment_full_scale_mNm = 800;   // 0.8 N·m: 15 N at the block's 20 mm half width, plus friction
  Unorm recall_distance = unorm_from_float(0.05f);  // mean distance a component from the chosen box
  // |h| below this (Unorm units of half a full scale, 0.06 x 16384) is no contact; 0: no direction.
  std::uint16_t direction_floor = 983;
  // Training only (not in the image): ARTa's base vigilance while learning. Higher: more, tighter
  // categories.
  Unorm training_vigilance = unorm_from_float(0.0f);
};

struct Classification {
  std::uint8_t secf = kUnclassified;
  std::uint16_t category = artmap::kNoCategory;  // the ARTa category chosen (kNoCategory: none)
  std::uint32_t distance = 0;                    // |w_J| - |I ^ w_J| in Unorm units (0: inside the box)
};

constexpr std::uint32_t kClassifierMagic = 0x43434553u;  // "SECC"
constexpr std::uint16_t kClassifierImageVersion = 1;
constexpr std::size_t kClassifierHeaderBytes = 24;

enum class ClassifierRefusal : std::uint8_t {
  kNone = 0,
  kTooShort,
  kBadMagic,
  kVersion,
  kSecfSet,
  kSize,
  kCrc,
  kInvalidField,
  kWeights,
};
const char* to_string(ClassifierRefusal r);

class SecfClassifier {
 public:
  SecfClassifier();

  // New scales, recall distance and vigilance; kInvalidArgument (nothing changed) for a full scale of
  // 0 or above 10^6, a distance or vigilance above 1, a direction floor above 0.5. The weights stay (retrain after changing a scale). O(1).
  [[nodiscard]] Status configure(const ClassifierSettings& s);
  const ClassifierSettings& settings() const { return settings_; }

  // The normalised wrench of a force (mN) and moment (mN·m), by the classifier's scales. O(1).
  NormalisedWrench normalise(const std::int32_t force_mN[3], const std::int32_t moment_mNm[3]) const;

  // The SECF of one sample (ANSWER above). O(N_a x 12).
  Classification classify(const NormalisedWrench& w) const;
  Classification classify(const Percept& p) const;

  // Learns one labelled sample (ARTMAP learn_class with the training vigilance). kOk, kFull (128
  // categories committed and a new one needed; nothing changed), kRefused (the identical pattern is
  // already another SECF), kInvalidArgument (secf not a valid SECF). O(N_a x 12 x match tracking).
  [[nodiscard]] Status learn(const NormalisedWrench& w, std::uint8_t secf);

  void clear() { net_.clear(); }
  std::uint16_t categories() const { return net_.categories_a(); }
  artmap::Diagnostics diagnostics() const { return net_.diagnostics(); }
  const SecfNetwork& network() const { return net_; }

  // ----- the classifier image (layout above) -----
  std::size_t image_size() const { return kClassifierHeaderBytes + net_.serialized_size() + 4u; }
  // Writes image_size() bytes: kOk and written, or kFull (capacity short; nothing written past it).
  [[nodiscard]] Status encode(std::uint8_t* out, std::size_t capacity, std::size_t& written) const;
  // Every check decode() makes, changing nothing. O(size).
  ClassifierRefusal check(const std::uint8_t* data, std::size_t len) const;
  // Replaces scales, recall vigilance and weights with the image's; all or nothing. O(size).
  ClassifierRefusal decode(const std::uint8_t* data, std::size_t len);

 private:
  void set_reciprocals();

  ClassifierSettings settings_{};
  std::int32_t force_k_ = 0;   // 2^30 / full scale (u - 0.5 = v k / 2^31 x 2 ...), see normalise()
  std::int32_t moment_k_ = 0;
  SecfNetwork net_;
};

}  // namespace ftskill::secf
