// The map's board image (som_image.hpp): a round trip keeps every weight, label, name, k, mu and
// scaling field; each refusal (too short, magic, version, size, CRC, capacity, an invalid field)
// is reported as itself and leaves the target map and description exactly as they were; the
// encoder refuses a short buffer or an invalid description without writing past the buffer.
#include "som/som_image.hpp"

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "som_test_data.hpp"

using namespace ftskill;
using namespace ftskill::som;

namespace {

using Map8 = SelfOrganizingMap<32, 32, 8>;
using Map6 = SelfOrganizingMap<22, 15, 6>;
using Small = SelfOrganizingMap<16, 16, 6>;

int refusal(ImageRefusal r) { return static_cast<int>(r); }

ImageDescription description(int labels) {
  ImageDescription d;
  d.scaling = Scaling::kZScore;
  d.force_full_scale_mn = 25000;
  d.torque_full_scale_mnm = 1500;
  d.sample_rate_hz = 500;
  d.window_ms = 200;
  for (int k = 0; k < 8; ++k) {
    d.input[k].centre_milli = -1000 * k - 7;
    d.input[k].full_scale_milli = 4000u + 13u * k;
  }
  d.label_count = static_cast<std::uint8_t>(labels);
  for (int l = 0; l < labels; ++l) {
    char name[32];
    std::snprintf(name, sizeof name, "offset_%+d_mm", l - 4);
    for (std::size_t c = 0; c + 1 < kLabelNameBytes && name[c] != '\0'; ++c) d.label_names[l][c] = name[c];
    // Every other region a window, every third of those required.
    if (l % 2 == 0) {
      d.window[l] = RegionWindow{static_cast<std::uint16_t>(10 * l), static_cast<std::uint16_t>(400 + 10 * l),
                                 static_cast<std::uint8_t>(kWindowHolds | (l % 3 == 0 ? kWindowRequired : 0))};
    }
  }
  return d;
}

// A trained-looking map: random weights over the whole range, a label on most units, mu, k.
template <typename M>
void make_map(M& map, int w, int h, int n, Topology t, int labels, std::uint32_t seed) {
  CHECK_EQUAL(0, static_cast<int>(map.reshape(Shape{static_cast<std::uint8_t>(w), static_cast<std::uint8_t>(h),
                                                    static_cast<std::uint8_t>(n), t})));
  test::SomRng rng(seed);
  CHECK_TRUE(test::random_weights(map, rng));
  for (int i = 0; i < map.units(); ++i) {
    const int l = rng.between(-1, labels - 1);
    CHECK_EQUAL(
        0, static_cast<int>(map.set_label(static_cast<UnitIndex>(i), l < 0 ? kUnlabelled : static_cast<Label>(l))));
  }
  map.set_unknown_threshold(3210);
  map.set_activation_steepness(1234);
}

template <typename M>
std::vector<std::uint8_t> encode(const M& map, const ImageDescription& d) {
  std::vector<std::uint8_t> out(image_size(map.shape().width, map.shape().height, map.inputs(), d.label_count));
  std::size_t written = 0;
  CHECK_EQUAL(0, static_cast<int>(encode_image(map, d, out.data(), out.size(), written)));
  CHECK_EQUAL(out.size(), written);
  return out;
}

void reseal(std::vector<std::uint8_t>& image) {
  put_le32(image.data() + image.size() - 4, crc32(image.data(), image.size() - 4));
}

template <typename A, typename B>
void check_same_map(const A& a, const B& b) {
  CHECK_EQUAL(a.shape().width, b.shape().width);
  CHECK_EQUAL(a.shape().height, b.shape().height);
  CHECK_EQUAL(a.shape().inputs, b.shape().inputs);
  CHECK_EQUAL(static_cast<int>(a.shape().topology), static_cast<int>(b.shape().topology));
  CHECK_EQUAL(a.unknown_threshold(), b.unknown_threshold());
  CHECK_EQUAL(a.activation_steepness(), b.activation_steepness());
  for (int i = 0; i < a.units(); ++i) {
    const auto u = static_cast<UnitIndex>(i);
    CHECK_EQUAL(a.label(u), b.label(u));
    for (int k = 0; k < a.inputs(); ++k) CHECK_EQUAL(a.weights(u)[k], b.weights(u)[k]);
  }
}

void check_same_description(const ImageDescription& a, const ImageDescription& b, int inputs) {
  CHECK_EQUAL(static_cast<int>(a.scaling), static_cast<int>(b.scaling));
  CHECK_EQUAL(a.force_full_scale_mn, b.force_full_scale_mn);
  CHECK_EQUAL(a.torque_full_scale_mnm, b.torque_full_scale_mnm);
  CHECK_EQUAL(a.sample_rate_hz, b.sample_rate_hz);
  CHECK_EQUAL(a.window_ms, b.window_ms);
  CHECK_EQUAL(a.label_count, b.label_count);
  for (int k = 0; k < inputs; ++k) {
    CHECK_EQUAL(a.input[k].centre_milli, b.input[k].centre_milli);
    CHECK_EQUAL(a.input[k].full_scale_milli, b.input[k].full_scale_milli);
  }
  for (int l = 0; l < a.label_count; ++l) {
    STRCMP_EQUAL(a.label_names[l], b.label_names[l]);
    CHECK_EQUAL(a.window[l].earliest_ms, b.window[l].earliest_ms);
    CHECK_EQUAL(a.window[l].latest_ms, b.window[l].latest_ms);
    CHECK_EQUAL(a.window[l].flags, b.window[l].flags);
  }
}

// The same image in layout version 1: the label entries without their windows.
std::vector<std::uint8_t> as_version_1(const std::vector<std::uint8_t>& v2, int inputs, int labels) {
  std::vector<std::uint8_t> v1(v2.begin(), v2.begin() + kImageHeaderBytes + 8 * inputs);
  for (int l = 0; l < labels; ++l) {
    const auto entry = v2.begin() + kImageHeaderBytes + 8 * inputs + l * label_entry_bytes(2);
    v1.insert(v1.end(), entry, entry + kLabelNameBytes);
  }
  v1.insert(v1.end(), v2.begin() + kImageHeaderBytes + 8 * inputs + labels * label_entry_bytes(2), v2.end());
  put_le16(v1.data() + 4, 1);
  put_le32(v1.data() + 8, static_cast<std::uint32_t>(v1.size()));
  put_le32(v1.data() + v1.size() - 4, crc32(v1.data(), v1.size() - 4));
  return v1;
}

// Decodes `image` into a map that already holds another map and a description that already holds
// other values; checks the refusal and that neither changed.
void check_refused(const std::vector<std::uint8_t>& image, ImageRefusal want) {
  auto target = std::make_unique<Map8>();
  auto before = std::make_unique<Map8>();
  make_map(*target, 5, 4, 3, Topology::kRect, 2, 99);
  make_map(*before, 5, 4, 3, Topology::kRect, 2, 99);
  ImageDescription d = description(2), d_before = description(2);
  CHECK_EQUAL(refusal(want), refusal(decode_image(image.data(), image.size(), *target, d)));
  check_same_map(*before, *target);
  check_same_description(d_before, d, 3);
}

}  // namespace

TEST_GROUP(SomImage) {
  std::unique_ptr<Map6> map = std::make_unique<Map6>();
  std::vector<std::uint8_t> image;
  void setup() override {
    make_map(*map, 22, 15, 6, Topology::kHexa, 9, 7);
    image = encode(*map, description(9));
  }
};

TEST(SomImage, SizeIsTheLayoutsSum) {
  // 48 header + 6 x 8 scales + 9 x (16 name + 6 window) + 330 labels + 330 x 6 x 2 weights + 4 CRC.
  CHECK_EQUAL(48u + 48u + 9u * 22u + 330u + 3960u + 4u, image.size());
  CHECK_EQUAL(48u + 48u + 144u + 330u + 3960u + 4u, image_size(22, 15, 6, 9, 1));
  CHECK_EQUAL(kImageMagic, get_le32(image.data()));
  CHECK_EQUAL(kImageVersion, get_le16(image.data() + 4));
}

TEST(SomImage, RoundTripKeepsEverything) {
  auto out = std::make_unique<Map8>();  // a larger capacity than the map it came from
  ImageDescription d;
  CHECK_EQUAL(refusal(ImageRefusal::kNone), refusal(decode_image(image.data(), image.size(), *out, d)));
  check_same_map(*map, *out);
  check_same_description(description(9), d, 6);
  // And the decoded map classifies as the original.
  test::SomRng rng(3);
  for (int t = 0; t < 200; ++t) {
    Map6::Input x{};
    Map8::Input y{};
    for (int k = 0; k < 6; ++k) y[k] = x[k] = rng.component();
    const Match a = map->best_match(x), b = out->best_match(y);
    CHECK_EQUAL(a.unit, b.unit);
    CHECK_EQUAL(a.squared_distance, b.squared_distance);
    CHECK_EQUAL(a.label, b.label);
    CHECK_EQUAL(a.unknown, b.unknown);
  }
}

TEST(SomImage, AVersionOneImageIsReadWithoutWindows) {
  const auto v1 = as_version_1(image, 6, 9);
  auto out = std::make_unique<Map8>();
  ImageDescription d;
  d.window[0] = RegionWindow{1, 2, kWindowHolds};  // the decoder must clear what it held
  CHECK_EQUAL(refusal(ImageRefusal::kNone), refusal(decode_image(v1.data(), v1.size(), *out, d)));
  check_same_map(*map, *out);
  for (int l = 0; l < kMaxLabelNames; ++l) CHECK_EQUAL(0, d.window[l].flags);
  STRCMP_EQUAL("offset_-4_mm", d.label_names[0]);
}

TEST(SomImage, RefusesAnInvalidWindow) {
  const std::size_t window0 = kImageHeaderBytes + 6 * 8 + kLabelNameBytes;  // label 0: holds, required
  struct Tamper {
    std::size_t at;
    std::uint8_t value;
  };
  for (const Tamper t : {Tamper{window0 + 4, 0x04},                // an unknown flag
                         Tamper{window0 + 4, kWindowRequired},     // required without a window
                         Tamper{window0 + 5, 1},                   // the reserved byte
                         Tamper{window0 + 1, 0xFF}}) {             // earliest after latest
    auto bad = image;
    bad[t.at] = t.value;
    reseal(bad);
    check_refused(bad, ImageRefusal::kInvalidField);
  }
}

TEST(SomImage, RoundTripAtTheBoardsCapacityWithEightInputsAndNoNames) {
  auto full = std::make_unique<Map8>();
  make_map(*full, 32, 32, 8, Topology::kRect, 0, 11);
  const auto bytes = encode(*full, description(0));
  auto out = std::make_unique<Map8>();
  ImageDescription d;
  CHECK_EQUAL(refusal(ImageRefusal::kNone), refusal(decode_image(bytes.data(), bytes.size(), *out, d)));
  check_same_map(*full, *out);
}

TEST(SomImage, RefusesTooShort) {
  check_refused(std::vector<std::uint8_t>(image.begin(), image.begin() + kImageHeaderBytes - 1),
                ImageRefusal::kTooShort);
  check_refused({}, ImageRefusal::kTooShort);
}

TEST(SomImage, RefusesAnotherMagic) {
  image[0] ^= 0x20;
  reseal(image);
  check_refused(image, ImageRefusal::kBadMagic);
}

TEST(SomImage, RefusesAnotherLayoutVersion) {
  auto older = image;
  put_le16(image.data() + 4, kImageVersion + 1);
  reseal(image);
  check_refused(image, ImageRefusal::kVersion);
  put_le16(older.data() + 4, kOldestImageVersion - 1);
  reseal(older);
  check_refused(older, ImageRefusal::kVersion);
}

TEST(SomImage, RefusesASizeThatDoesNotMatch) {
  auto shorter = image;
  shorter.pop_back();
  check_refused(shorter, ImageRefusal::kSize);
  auto longer = image;
  longer.push_back(0);
  check_refused(longer, ImageRefusal::kSize);
  // Declared size right for the bytes, wrong for the shape.
  auto other_shape = image;
  other_shape[13] = 14;
  reseal(other_shape);
  check_refused(other_shape, ImageRefusal::kSize);
}

TEST(SomImage, RefusesABadCrcWhereverTheFlippedBitIs) {
  for (std::size_t at : {std::size_t{20}, std::size_t{100}, image.size() / 2, image.size() - 5, image.size() - 1}) {
    auto bad = image;
    bad[at] ^= 0x01;
    check_refused(bad, ImageRefusal::kCrc);
  }
}

TEST(SomImage, RefusesAShapeBeyondTheCapacity) {
  // 22 columns into a 16 x 16 map.
  auto small = std::make_unique<Small>();
  ImageDescription d;
  CHECK_EQUAL(refusal(ImageRefusal::kCapacity), refusal(decode_image(image.data(), image.size(), *small, d)));
  CHECK_EQUAL(0, small->units());
  // 8 inputs into a 6-input map.
  auto eight = std::make_unique<Map8>();
  make_map(*eight, 4, 4, 8, Topology::kRect, 1, 5);
  const auto bytes = encode(*eight, description(1));
  auto six = std::make_unique<Map6>();
  CHECK_EQUAL(refusal(ImageRefusal::kCapacity), refusal(decode_image(bytes.data(), bytes.size(), *six, d)));
  CHECK_EQUAL(0, six->units());
}

TEST(SomImage, RefusesMoreLabelNamesThanTheTableHolds) {
  // A header declaring 33 names, sized and sealed to match.
  std::vector<std::uint8_t> bytes(image_size(2, 2, 1, kMaxLabelNames + 1), 0);
  put_le32(bytes.data(), kImageMagic);
  put_le16(bytes.data() + 4, kImageVersion);
  put_le16(bytes.data() + 6, kImageHeaderBytes);
  put_le32(bytes.data() + 8, static_cast<std::uint32_t>(bytes.size()));
  bytes[12] = 2;
  bytes[13] = 2;
  bytes[14] = 1;
  bytes[17] = kMaxLabelNames + 1;
  reseal(bytes);
  check_refused(bytes, ImageRefusal::kCapacity);
}

TEST(SomImage, RefusesALabelPastTheNames) {
  const std::size_t labels_at = kImageHeaderBytes + 6 * 8 + 9 * kLabelNameBytes;
  image[labels_at + 17] = 9;
  reseal(image);
  check_refused(image, ImageRefusal::kInvalidField);
}

TEST(SomImage, RefusesAWeightOutOfRangeAtTheLastUnit) {
  // The last unit's last component: checked before anything is applied.
  put_le16(image.data() + image.size() - 6, static_cast<std::uint16_t>(std::int16_t{kComponentMax + 1}));
  reseal(image);
  check_refused(image, ImageRefusal::kInvalidField);
}

TEST(SomImage, RefusesInvalidHeaderFields) {
  struct Tamper {
    std::size_t at;
    std::uint8_t value;
  };
  const std::size_t name0 = kImageHeaderBytes + 6 * 8;
  for (const Tamper t : {Tamper{15, 2},                     // topology
                         Tamper{16, 3},                     // scaling
                         Tamper{18, 1},                     // reserved
                         Tamper{40, 1},                     // reserved
                         Tamper{kImageHeaderBytes + 4, 0},  // input 0's full scale (low byte) ...
                         Tamper{name0 + 15, 'x'},           // a name without its NUL ...
                         Tamper{name0, 0x07}}) {            // ... and one with a control character
    auto bad = image;
    bad[t.at] = t.value;
    if (t.at == kImageHeaderBytes + 4) {
      put_le32(bad.data() + t.at, 0);
    }
    if (t.at == name0 + 15) std::memset(bad.data() + name0, 'x', kLabelNameBytes);
    reseal(bad);
    check_refused(bad, ImageRefusal::kInvalidField);
  }
}

TEST(SomImage, EncoderRefusesAShortBufferWithoutWritingPastIt) {
  std::vector<std::uint8_t> out(image.size() + 8, 0xA5);
  std::size_t written = 0;
  CHECK_EQUAL(static_cast<int>(Status::kFull),
              static_cast<int>(encode_image(*map, description(9), out.data(), image.size() - 1, written)));
  for (std::uint8_t b : out) CHECK_EQUAL(0xA5, b);
}

TEST(SomImage, EncoderRefusesALabelPastTheNamesAndAnInvalidDescription) {
  std::vector<std::uint8_t> out(image.size());
  std::size_t written = 0;
  // Labels go up to 8: with 8 names one is past them.
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(encode_image(*map, description(8), out.data(), out.size(), written)));
  ImageDescription d = description(9);
  d.input[2].full_scale_milli = 0;
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(encode_image(*map, d, out.data(), out.size(), written)));
  auto empty = std::make_unique<Map6>();
  CHECK_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(encode_image(*empty, description(0), out.data(), out.size(), written)));
}

TEST(SomImage, EveryRefusalHasItsOwnReason) {
  for (int a = 0; a <= static_cast<int>(ImageRefusal::kInvalidField); ++a) {
    for (int b = a + 1; b <= static_cast<int>(ImageRefusal::kInvalidField); ++b) {
      CHECK_TRUE(std::strcmp(to_string(static_cast<ImageRefusal>(a)), to_string(static_cast<ImageRefusal>(b))) != 0);
    }
  }
}
