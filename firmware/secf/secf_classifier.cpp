// firmware/secf/secf_classifier.cpp — the SECF classifier and its image; contracts in the header.
#include "secf/secf_classifier.hpp"

#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "secf/integer_sqrt.hpp"

#include <cstring>

namespace ftskill::secf {

namespace {

constexpr std::uint32_t kMaxFullScale = 1000000;

// The ARTMAP export's sink over the image buffer (artmap::SpanSink's contract, with memcpy: gcc 12
// sees SpanSink's byte loop over put_words' partly written scratch as maybe-uninitialised).
class ImageSink {
 public:
  ImageSink(std::uint8_t* data, std::size_t capacity) : data_(data), capacity_(capacity) {}
  Status write(const std::uint8_t* p, std::size_t n) {
    if (n > capacity_ - used_) return Status::kFull;
    std::memcpy(data_ + used_, p, n);
    used_ += n;
    return Status::kOk;
  }

 private:
  std::uint8_t* data_;
  std::size_t capacity_;
  std::size_t used_ = 0;
};

// 0.5 + 0.5 v / s with k = 2^30 / s: |v| k / 2^16 is |v| / s in units of 16384 (half of 1.0).
Unorm normalise_component(std::int32_t v, std::uint32_t s, std::int32_t k) {
  const std::int32_t limit = static_cast<std::int32_t>(s);
  const std::uint32_t mag = static_cast<std::uint32_t>(v < 0 ? (v < -limit ? limit : -v) : (v > limit ? limit : v));
  std::uint32_t half = (mag * static_cast<std::uint32_t>(k) + 32768u) >> 16;
  if (half > kUnormHalf) half = kUnormHalf;
  return static_cast<Unorm>(v < 0 ? kUnormHalf - half : kUnormHalf + half);
}

}  // namespace

const char* to_string(ClassifierRefusal r) {
  switch (r) {
    case ClassifierRefusal::kNone: return "ok";
    case ClassifierRefusal::kTooShort: return "too short for a classifier image";
    case ClassifierRefusal::kBadMagic: return "not a classifier image (magic)";
    case ClassifierRefusal::kVersion: return "unsupported classifier layout version";
    case ClassifierRefusal::kSecfSet: return "made for another SECF set";
    case ClassifierRefusal::kSize: return "classifier size does not match";
    case ClassifierRefusal::kCrc: return "classifier CRC-32 does not check";
    case ClassifierRefusal::kInvalidField: return "a classifier field is out of range";
    case ClassifierRefusal::kWeights: return "the classifier weights are refused (format, capacity or range)";
  }
  return "?";
}

SecfClassifier::SecfClassifier() {
  artmap::Config c;
  c.rho_a = settings_.training_vigilance;
  (void)net_.configure(c);
  set_reciprocals();
}

Status SecfClassifier::configure(const ClassifierSettings& s) {
  if (s.force_full_scale_mN == 0 || s.force_full_scale_mN > kMaxFullScale || s.moment_full_scale_mNm == 0 ||
      s.moment_full_scale_mNm > kMaxFullScale || s.recall_distance > kUnormOne || s.training_vigilance > kUnormOne ||
      s.direction_floor > kUnormHalf) {
    return Status::kInvalidArgument;
  }
  artmap::Config c = net_.config();
  c.rho_a = s.training_vigilance;
  if (!ok(net_.configure(c))) return Status::kInvalidArgument;
  settings_ = s;
  set_reciprocals();
  return Status::kOk;
}

void SecfClassifier::set_reciprocals() {
  force_k_ = static_cast<std::int32_t>(((1u << 30) + settings_.force_full_scale_mN / 2) / settings_.force_full_scale_mN);
  moment_k_ =
      static_cast<std::int32_t>(((1u << 30) + settings_.moment_full_scale_mNm / 2) / settings_.moment_full_scale_mNm);
}

NormalisedWrench SecfClassifier::normalise(const std::int32_t force_mN[3], const std::int32_t moment_mNm[3]) const {
  NormalisedWrench w;
  for (int i = 0; i < 3; ++i) {
    w.v[i] = normalise_component(force_mN[i], settings_.force_full_scale_mN, force_k_);
    w.v[3 + i] = normalise_component(moment_mNm[i], settings_.moment_full_scale_mNm, moment_k_);
  }
  if (settings_.direction_floor == 0) return w;
  // The direction: h = u - 0.5 scaled to length 0.5 (|h| <= 16384 sqrt 6 < 2^16: h_i^2 sums fit 32 bits).
  std::int32_t h[6];
  std::uint32_t sum = 0;
  for (int i = 0; i < 6; ++i) {
    h[i] = static_cast<std::int32_t>(w.v[i]) - kUnormHalf;
    sum += static_cast<std::uint32_t>(h[i] * h[i]);
  }
  const std::uint32_t r = integer_sqrt(sum);
  if (r < settings_.direction_floor) return NormalisedWrench{};  // too small to have a direction: no contact
  for (int i = 0; i < 6; ++i) {
    w.v[i] = static_cast<Unorm>(kUnormHalf + h[i] * static_cast<std::int32_t>(kUnormHalf) / static_cast<std::int32_t>(r));
  }
  return w;
}

Classification SecfClassifier::classify(const NormalisedWrench& w) const {
  Classification c;
  const artmap::Prediction p = net_.predict(w.v);
  if (!p.found()) return c;
  c.category = p.category_a;
  const Unorm* w_j = net_.weights_a(p.category_a);
  std::uint32_t size = 0;
  for (int i = 0; i < 12; ++i) size += w_j[i];
  c.distance = size - p.match;  // |I ^ w| <= |w|
  if (c.distance <= static_cast<std::uint32_t>(settings_.recall_distance) * 6u &&
      is_valid_secf(static_cast<std::uint8_t>(p.category_b))) {
    c.secf = static_cast<std::uint8_t>(p.category_b);
  }
  return c;
}

Classification SecfClassifier::classify(const Percept& p) const {
  if (!p.sensor_ok) return Classification{};
  return classify(normalise(p.force_mN, p.moment_mNm));
}

Status SecfClassifier::learn(const NormalisedWrench& w, std::uint8_t secf) {
  if (!is_valid_secf(secf)) return Status::kInvalidArgument;
  return net_.learn_class(w.v, secf);
}

Status SecfClassifier::encode(std::uint8_t* out, std::size_t capacity, std::size_t& written) const {
  const std::size_t size = image_size();
  if (out == nullptr || capacity < size) return Status::kFull;
  put_le32(out, kClassifierMagic);
  put_le16(out + 4, kClassifierImageVersion);
  put_le16(out + 6, kSecfSetVersion);
  put_le32(out + 8, static_cast<std::uint32_t>(size));
  put_le32(out + 12, settings_.force_full_scale_mN);
  put_le32(out + 16, settings_.moment_full_scale_mNm);
  put_le16(out + 20, settings_.recall_distance);
  put_le16(out + 22, settings_.direction_floor);
  ImageSink sink(out + kClassifierHeaderBytes, size - kClassifierHeaderBytes - 4u);
  if (!ok(net_.export_weights(sink))) return Status::kFull;
  put_le32(out + size - 4, crc32(out, size - 4));
  written = size;
  return Status::kOk;
}

ClassifierRefusal SecfClassifier::check(const std::uint8_t* data, std::size_t len) const {
  if (data == nullptr || len < kClassifierHeaderBytes + 4u) return ClassifierRefusal::kTooShort;
  if (get_le32(data) != kClassifierMagic) return ClassifierRefusal::kBadMagic;
  if (get_le16(data + 4) != kClassifierImageVersion) return ClassifierRefusal::kVersion;
  if (get_le16(data + 6) != kSecfSetVersion) return ClassifierRefusal::kSecfSet;
  if (get_le32(data + 8) != len) return ClassifierRefusal::kSize;
  if (get_le32(data + len - 4) != crc32(data, len - 4)) return ClassifierRefusal::kCrc;
  const std::uint32_t fs = get_le32(data + 12), ms = get_le32(data + 16);
  if (fs == 0 || fs > kMaxFullScale || ms == 0 || ms > kMaxFullScale || get_le16(data + 20) > kUnormOne ||
      get_le16(data + 22) > kUnormHalf) {
    return ClassifierRefusal::kInvalidField;
  }
  artmap::SpanSource source(data + kClassifierHeaderBytes, len - kClassifierHeaderBytes - 4u);
  if (!ok(net_.check_weights(source)) || source.remaining() != 0) return ClassifierRefusal::kWeights;
  return ClassifierRefusal::kNone;
}

ClassifierRefusal SecfClassifier::decode(const std::uint8_t* data, std::size_t len) {
  const ClassifierRefusal r = check(data, len);
  if (r != ClassifierRefusal::kNone) return r;
  artmap::SpanSource source(data + kClassifierHeaderBytes, len - kClassifierHeaderBytes - 4u);
  (void)net_.import_weights(source);  // checked above: cannot refuse now
  settings_.force_full_scale_mN = get_le32(data + 12);
  settings_.moment_full_scale_mNm = get_le32(data + 16);
  settings_.recall_distance = get_le16(data + 20);
  settings_.direction_floor = get_le16(data + 22);
  set_reciprocals();
  return ClassifierRefusal::kNone;
}

}  // namespace ftskill::secf
