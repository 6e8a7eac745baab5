// firmware/som/som_image.cpp — the map image's header: reading (with every check that needs no
// map) and writing. The layout and the guarantees are in som_image.hpp.
#include "som/som_image.hpp"

namespace ftskill::som {

bool label_name_valid(const char* name) {
  for (std::size_t c = 0; c < kLabelNameBytes; ++c) {
    if (name[c] == '\0') return true;
    if (name[c] < 0x20 || name[c] > 0x7E) return false;
  }
  return false;  // no NUL
}

namespace {

bool description_valid(const ImageDescription& d, int inputs) {
  if (d.scaling != Scaling::kNone && d.scaling != Scaling::kFullScales && d.scaling != Scaling::kZScore) return false;
  if (d.force_full_scale_mn == 0 || d.torque_full_scale_mnm == 0 || d.sample_rate_hz == 0) return false;
  if (d.label_count > kMaxLabelNames) return false;
  for (int k = 0; k < inputs; ++k) {
    if (d.input[k].full_scale_milli == 0) return false;
  }
  for (int l = 0; l < d.label_count; ++l) {
    if (!label_name_valid(d.label_names[l]) || !window_valid(d.window[l])) return false;
  }
  return true;
}

}  // namespace

ImageRefusal read_image_header(const std::uint8_t* data, std::size_t len, ImageHeader& out) {
  if (data == nullptr || len < kImageHeaderBytes) return ImageRefusal::kTooShort;
  if (get_le32(data) != kImageMagic) return ImageRefusal::kBadMagic;
  const std::uint16_t version = get_le16(data + 4);
  if (version < kOldestImageVersion || version > kImageVersion || get_le16(data + 6) != kImageHeaderBytes) {
    return ImageRefusal::kVersion;
  }
  const std::uint32_t size = get_le32(data + 8);
  const int width = data[12], height = data[13], inputs = data[14], labels = data[17];
  if (size != len || size != image_size(width, height, inputs, labels, version)) return ImageRefusal::kSize;
  if (get_le32(data + size - 4) != crc32(data, size - 4)) return ImageRefusal::kCrc;
  if (inputs > 8 || labels > kMaxLabelNames) return ImageRefusal::kCapacity;
  if (width == 0 || height == 0 || inputs == 0 || data[15] > 1 || get_le16(data + 18) != 0 ||
      get_le16(data + 34) != 0 || get_le32(data + 40) != 0 || get_le32(data + 44) != 0) {
    return ImageRefusal::kInvalidField;
  }
  ImageHeader h;
  h.version = version;
  h.shape = Shape{static_cast<std::uint8_t>(width), static_cast<std::uint8_t>(height),
                  static_cast<std::uint8_t>(inputs), static_cast<Topology>(data[15])};
  h.label_count = static_cast<std::uint8_t>(labels);
  h.size = size;
  h.k_q8 = get_le16(data + 32);
  h.mu = get_le32(data + 36);
  ImageDescription& d = h.description;
  d.scaling = static_cast<Scaling>(data[16]);
  d.force_full_scale_mn = get_le32(data + 20);
  d.torque_full_scale_mnm = get_le32(data + 24);
  d.sample_rate_hz = get_le16(data + 28);
  d.window_ms = get_le16(data + 30);
  d.label_count = h.label_count;
  const std::uint8_t* p = data + kImageHeaderBytes;
  for (int k = 0; k < inputs; ++k, p += 8) {
    d.input[k].centre_milli = static_cast<std::int32_t>(get_le32(p));
    d.input[k].full_scale_milli = get_le32(p + 4);
  }
  for (int l = 0; l < labels; ++l, p += label_entry_bytes(version)) {
    for (std::size_t c = 0; c < kLabelNameBytes; ++c) d.label_names[l][c] = static_cast<char>(p[c]);
    if (version >= 2) {
      const std::uint8_t* w = p + kLabelNameBytes;
      if (w[5] != 0) return ImageRefusal::kInvalidField;
      d.window[l] = RegionWindow{get_le16(w), get_le16(w + 2), w[4]};
    }
  }
  if (!description_valid(d, inputs)) return ImageRefusal::kInvalidField;
  out = h;
  return ImageRefusal::kNone;
}

bool write_image_header(const Shape& s, std::uint16_t k_q8, std::uint32_t mu, const ImageDescription& d,
                        std::uint8_t* out) {
  if (s.inputs == 0 || s.inputs > 8 || !description_valid(d, s.inputs)) return false;
  for (std::size_t i = 0; i < kImageHeaderBytes; ++i) out[i] = 0;
  const std::size_t size = image_size(s.width, s.height, s.inputs, d.label_count);
  put_le32(out, kImageMagic);
  put_le16(out + 4, kImageVersion);
  put_le16(out + 6, static_cast<std::uint16_t>(kImageHeaderBytes));
  put_le32(out + 8, static_cast<std::uint32_t>(size));
  out[12] = s.width;
  out[13] = s.height;
  out[14] = s.inputs;
  out[15] = static_cast<std::uint8_t>(s.topology);
  out[16] = static_cast<std::uint8_t>(d.scaling);
  out[17] = d.label_count;
  put_le32(out + 20, d.force_full_scale_mn);
  put_le32(out + 24, d.torque_full_scale_mnm);
  put_le16(out + 28, d.sample_rate_hz);
  put_le16(out + 30, d.window_ms);
  put_le16(out + 32, k_q8);
  put_le32(out + 36, mu);
  std::uint8_t* p = out + kImageHeaderBytes;
  for (int k = 0; k < s.inputs; ++k, p += 8) {
    put_le32(p, static_cast<std::uint32_t>(d.input[k].centre_milli));
    put_le32(p + 4, d.input[k].full_scale_milli);
  }
  for (int l = 0; l < d.label_count; ++l, p += label_entry_bytes(kImageVersion)) {
    for (std::size_t c = 0; c < kLabelNameBytes; ++c) p[c] = static_cast<std::uint8_t>(d.label_names[l][c]);
    std::uint8_t* w = p + kLabelNameBytes;
    put_le16(w, d.window[l].earliest_ms);
    put_le16(w + 2, d.window[l].latest_ms);
    w[4] = d.window[l].flags;
    w[5] = 0;
  }
  return true;
}

}  // namespace ftskill::som
