// firmware/som/som_image.hpp — the map's board image: one self-contained, versioned, CRC-32-checked
// byte layout of a trained map (shape, topology, weights, labels and their names, k, mu) and of
// how its inputs were scaled when it was trained (the force and torque full scales, each input's
// centre and full scale, the sample rate and the window from first contact). The host writes it
// (`ftskill som export --board FILE`); the board decodes it into a SelfOrganizingMap.
//
// LAYOUT (version 2, little-endian, no padding; docs/som.md, "The board image"; version 1, the
// same without the regions' timing windows, is still read: its regions have no window)
//   offset size  field
//   0      4     magic "SOMI" (0x53 0x4F 0x4D 0x49)
//   4      2     layout version (kImageVersion)
//   6      2     header size in bytes (kImageHeaderBytes, 48)
//   8      4     total image size in bytes, the CRC included
//   12     1     width        13  1  height        14  1  inputs n       15  1  topology (0 rect, 1 hexa)
//   16     1     scaling (0 none, 1 fullscale, 2 zscore)      17  1  label names L (0..kMaxLabelNames)
//   18     2     reserved, 0
//   20     4     force full scale, mN           24  4  torque full scale, mN·m
//   28     2     sample rate, Hz                30  2  window from first contact, ms (0: whole run)
//   32     2     activation steepness k x 256   34  2  reserved, 0
//   36     4     mu, LSB (0xFFFFFFFF: no threshold)
//   40     8     reserved, 0
//   48     8 n   per input: centre (int32) and full scale (uint32 > 0), in thousandths of the
//                input's unit (mN, mN·m, or the unit of an extra input); component =
//                16384 (v - centre) / full scale
//   ..     22 L  per label: its name, 16 bytes NUL-padded, at least one NUL, printable ASCII
//                before it; then its region's timing window (seed 003 §5.2): earliest and latest
//                time after first contact at which the region may be active, ms (uint16 each),
//                flags (bit 0 the window holds, bit 1 the region is required: a contact that
//                passes its latest time without having visited it skipped it), one reserved byte 0
//                (version 1: 16 L, the names only)
//   ..     U     one label a unit (0..L-1, or 255 unlabelled), U = width x height, row-major
//   ..     2 U n weights, int16 components, unit after unit
//   ..     4     CRC-32 (core/crc.hpp, ISO-HDLC) of every byte before it
//
// GUARANTEES
//   decode_image() checks everything before it changes anything: the map and the description are
//   left exactly as they were on any refusal (never half-applied). The checks, in order, each
//   with its own ImageRefusal: too short to hold a header, magic, layout version, declared size
//   against the bytes given and against the size the shape implies, CRC, capacity (shape or label
//   names beyond the map's compile-time capacity), invalid fields (a dimension 0, an unknown
//   topology or scaling, a reserved field not 0, a full scale 0, a label past the names, a name
//   without its NUL or not printable, a window with earliest after latest, unknown flags or a
//   required region without a window, a weight outside the component range).
//   encode_image() writes exactly image_size() bytes or refuses (buffer too small, description
//   invalid) without writing past the buffer.
// COST
//   decode: O(size): one pass for the CRC (core crc32, table-driven), one to validate, one to
//   apply; for 32 x 32 x 8 (18,228 bytes with 32 names) on the order of 10^5 instructions, meant for the image
//   transfer, not for a control period. encode: O(size). No heap, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/bytes.hpp"
#include "core/crc.hpp"
#include "platform/status.hpp"
#include "som/som.hpp"

namespace ftskill::som {

constexpr std::uint32_t kImageMagic = 0x494D4F53u;  // "SOMI" little-endian
constexpr std::uint16_t kImageVersion = 2;        // what encode_image() writes
constexpr std::uint16_t kOldestImageVersion = 1;  // still read: no timing windows
constexpr std::size_t kImageHeaderBytes = 48;
constexpr int kMaxLabelNames = 32;
constexpr std::size_t kLabelNameBytes = 16;  // 15 characters and a NUL at least

enum class Scaling : std::uint8_t { kNone = 0, kFullScales = 1, kZScore = 2 };

// How input k was scaled: component = 16384 (v - centre) / full_scale, v in thousandths.
struct InputScale {
  std::int32_t centre_milli = 0;
  std::uint32_t full_scale_milli = 1000;
};

// A region's timing window (seed 003 §5.2): the times after first contact at which the label's
// region may win. Version 1 images give every region kNoWindow.
constexpr std::uint8_t kWindowHolds = 0x01;
constexpr std::uint8_t kWindowRequired = 0x02;
struct RegionWindow {
  std::uint16_t earliest_ms = 0;
  std::uint16_t latest_ms = 0;
  std::uint8_t flags = 0;  // kWindowHolds, kWindowRequired
  bool holds() const { return (flags & kWindowHolds) != 0; }
  bool required() const { return (flags & kWindowRequired) != 0; }
};
// Unknown flags, earliest after latest, or required without a window.
constexpr bool window_valid(const RegionWindow& w) {
  return (w.flags & ~(kWindowHolds | kWindowRequired)) == 0 &&
         ((w.flags & kWindowHolds) == 0 ? (w.flags & kWindowRequired) == 0 : w.earliest_ms <= w.latest_ms);
}

// Everything of the image but the map itself.
struct ImageDescription {
  Scaling scaling = Scaling::kFullScales;
  std::uint32_t force_full_scale_mn = 40000;   // the pipeline's default 40 N
  std::uint32_t torque_full_scale_mnm = 2000;  // and 2 N·m
  std::uint16_t sample_rate_hz = 1000;
  std::uint16_t window_ms = 0;
  InputScale input[8] = {};
  std::uint8_t label_count = 0;
  char label_names[kMaxLabelNames][kLabelNameBytes] = {};
  RegionWindow window[kMaxLabelNames] = {};
};

enum class ImageRefusal : std::uint8_t {
  kNone = 0,
  kTooShort,      // fewer bytes than a header
  kBadMagic,      // not a map image
  kVersion,       // a layout version this build does not read
  kSize,          // the declared size is not the bytes given, or not what the shape implies
  kCrc,           // the CRC-32 does not check
  kCapacity,      // the shape or the label names exceed this map's capacity
  kInvalidField,  // a field outside its range (see GUARANTEES)
};

inline const char* to_string(ImageRefusal r) {
  switch (r) {
    case ImageRefusal::kNone: return "ok";
    case ImageRefusal::kTooShort: return "too short for a map image header";
    case ImageRefusal::kBadMagic: return "not a map image (magic)";
    case ImageRefusal::kVersion: return "unsupported layout version";
    case ImageRefusal::kSize: return "size does not match";
    case ImageRefusal::kCrc: return "CRC-32 does not check";
    case ImageRefusal::kCapacity: return "exceeds the map's capacity";
    case ImageRefusal::kInvalidField: return "a field is out of range";
  }
  return "?";
}

// The bytes of one label's entry in a layout version (its name, and from version 2 its window).
constexpr std::size_t label_entry_bytes(std::uint16_t version) { return kLabelNameBytes + (version >= 2 ? 6u : 0u); }

// The image's size for a shape and L label names, in a layout version. O(1).
constexpr std::size_t image_size(int width, int height, int inputs, int label_count,
                                 std::uint16_t version = kImageVersion) {
  const std::size_t units = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return kImageHeaderBytes + 8u * static_cast<std::size_t>(inputs) +
         label_entry_bytes(version) * static_cast<std::size_t>(label_count) + units +
         2u * units * static_cast<std::size_t>(inputs) + 4u;
}

// The header's fields, read by read_image_header() (som_image.cpp).
struct ImageHeader {
  std::uint16_t version = kImageVersion;
  Shape shape{};
  std::uint8_t label_count = 0;
  std::uint32_t size = 0;
  std::uint16_t k_q8 = 0;
  std::uint32_t mu = 0;
  ImageDescription description{};  // all but the label names (read with the body)
};

// The checks that need no map: too short, magic, version, size, CRC, then every header field
// (kInvalidField), the input scales and the label names. Capacity is the caller's (it knows the
// map). O(size) (the CRC).
ImageRefusal read_image_header(const std::uint8_t* data, std::size_t len, ImageHeader& out);
// Writes the header, the input scales and the label entries (names, windows) for `shape`, in the
// current layout; false when the description is invalid. `out` holds at least image_size() bytes.
// O(n + L).
bool write_image_header(const Shape& shape, std::uint16_t k_q8, std::uint32_t mu, const ImageDescription& d,
                        std::uint8_t* out);
// True when a name field of kLabelNameBytes holds a NUL and only printable ASCII before it.
bool label_name_valid(const char* name);
// Where the per-unit labels begin, after the header, the input scales and the label entries.
constexpr std::size_t labels_offset(const ImageHeader& h) {
  return kImageHeaderBytes + 8u * h.shape.inputs + label_entry_bytes(h.version) * h.label_count;
}

// Every check decode_image() makes for a map of capacity W x H x N, changing nothing: what an
// image transfer asks before it stores an image. `out` holds the header when kNone. O(size).
template <int W, int H, int N>
ImageRefusal check_image(const std::uint8_t* data, std::size_t len, ImageHeader& out) {
  const ImageRefusal r = read_image_header(data, len, out);
  if (r != ImageRefusal::kNone) return r;
  if (out.shape.width > W || out.shape.height > H || out.shape.inputs > N) return ImageRefusal::kCapacity;
  const int units = out.shape.width * out.shape.height;
  const int n = out.shape.inputs;
  const std::uint8_t* labels = data + labels_offset(out);
  const std::uint8_t* weights = labels + units;
  for (int i = 0; i < units; ++i) {
    if (labels[i] != kUnlabelled && labels[i] >= out.label_count) return ImageRefusal::kInvalidField;
  }
  for (int i = 0; i < units * n; ++i) {
    if (!component_valid(static_cast<std::int16_t>(get_le16(weights + 2 * i)))) return ImageRefusal::kInvalidField;
  }
  return ImageRefusal::kNone;
}

// Decodes an image into `map` and `description`: all or nothing (GUARANTEES).
template <int W, int H, int N>
ImageRefusal decode_image(const std::uint8_t* data, std::size_t len, SelfOrganizingMap<W, H, N>& map,
                          ImageDescription& description) {
  ImageHeader h;
  const ImageRefusal r = check_image<W, H, N>(data, len, h);
  if (r != ImageRefusal::kNone) return r;
  const int units = h.shape.width * h.shape.height;
  const int n = h.shape.inputs;
  const std::uint8_t* labels = data + labels_offset(h);
  const std::uint8_t* weights = labels + units;
  // Everything checks: apply (none of these can refuse now).
  (void)map.reshape(h.shape);
  for (int i = 0; i < units; ++i) {
    typename SelfOrganizingMap<W, H, N>::Input x{};
    for (int k = 0; k < n; ++k) x[k] = static_cast<Component>(get_le16(weights + 2 * (i * n + k)));
    (void)map.set_weights(static_cast<UnitIndex>(i), x);
    (void)map.set_label(static_cast<UnitIndex>(i), labels[i]);
  }
  map.set_unknown_threshold(h.mu);
  map.set_activation_steepness(h.k_q8);
  description = h.description;  // the names and windows included (read_image_header)
  return ImageRefusal::kNone;
}

// Encodes `map` (its shape must be set) with `description` into out[0..capacity): kOk and
// `written` = image_size(); kFull when capacity is short, kInvalidArgument when the map has no
// shape, a label is past the names, or the description is invalid; nothing written then.
template <int W, int H, int N>
Status encode_image(const SelfOrganizingMap<W, H, N>& map, const ImageDescription& d, std::uint8_t* out,
                    std::size_t capacity, std::size_t& written) {
  const Shape& s = map.shape();
  if (map.units() == 0) return Status::kInvalidArgument;
  const std::size_t size = image_size(s.width, s.height, s.inputs, d.label_count);
  if (capacity < size) return Status::kFull;
  for (int i = 0; i < map.units(); ++i) {
    const Label l = map.label(static_cast<UnitIndex>(i));
    if (l != kUnlabelled && l >= d.label_count) return Status::kInvalidArgument;
  }
  if (!write_image_header(s, map.activation_steepness(), map.unknown_threshold(), d, out)) {
    return Status::kInvalidArgument;
  }
  const int units = map.units();
  const int n = s.inputs;
  std::uint8_t* labels = out + kImageHeaderBytes + 8u * n + label_entry_bytes(kImageVersion) * d.label_count;
  std::uint8_t* weights = labels + units;
  for (int i = 0; i < units; ++i) {
    labels[i] = map.label(static_cast<UnitIndex>(i));
    const Component* w = map.weights(static_cast<UnitIndex>(i));
    for (int k = 0; k < n; ++k) put_le16(weights + 2 * (i * n + k), static_cast<std::uint16_t>(w[k]));
  }
  put_le32(out + size - 4, crc32(out, size - 4));
  written = size;
  return Status::kOk;
}

}  // namespace ftskill::som
