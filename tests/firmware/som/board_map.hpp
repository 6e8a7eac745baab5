// tests/firmware/som/board_map.hpp — a two-state map image for the monitor's tests: unit 0 sits
// where a sample of `state_a` wrench falls, unit 1 at `state_b`, labels "a" and "b", mu given,
// and optionally the two regions' timing windows;
// scaled as the board scales (fullscale, centre 0, the board's full scales). Shared by the
// monitor's and the application's tests.
#pragma once

#include <cstdint>
#include <vector>

#include "core/normalised_wrench.hpp"
#include "som/som.hpp"
#include "som/som_image.hpp"

namespace ftskill::test {

// The component a force (mN) or moment (mN·m) reads as at full scale fs (N or N·m): the board's
// normalisation (u = 0.5 + 0.5 v / fs) centred.
inline som::Component component_of(double milli, double full_scale) {
  double c = 16384.0 * (milli / 1000.0) / full_scale;
  if (c > som::kComponentMax) c = som::kComponentMax;
  if (c < som::kComponentMin) c = som::kComponentMin;
  return static_cast<som::Component>(c >= 0 ? c + 0.5 : c - 0.5);
}

// a and b: the six wrench values of the two states (mN, mN·m).
inline std::vector<std::uint8_t> two_state_map(const double a[6], const double b[6], const float full_scale[6],
                                               std::uint32_t mu_lsb, som::Scaling scaling = som::Scaling::kFullScales,
                                               int inputs = 6, const som::RegionWindow* windows = nullptr) {
  som::SelfOrganizingMap<2, 1, 8> map;
  (void)map.reshape(som::Shape{2, 1, static_cast<std::uint8_t>(inputs), som::Topology::kRect});
  som::SelfOrganizingMap<2, 1, 8>::Input wa{}, wb{};
  for (int k = 0; k < 6; ++k) {
    wa[k] = component_of(a[k], full_scale[k]);
    wb[k] = component_of(b[k], full_scale[k]);
  }
  (void)map.set_weights(0, wa);
  (void)map.set_weights(1, wb);
  (void)map.set_label(0, 0);
  (void)map.set_label(1, 1);
  map.set_unknown_threshold(mu_lsb);
  som::ImageDescription d;
  d.scaling = scaling;
  for (int k = 0; k < inputs; ++k) {
    d.input[k].centre_milli = 0;
    d.input[k].full_scale_milli = static_cast<std::uint32_t>(full_scale[k < 6 ? k : 0] * 1000.0f + 0.5f);
  }
  d.label_count = 2;
  d.label_names[0][0] = 'a';
  d.label_names[1][0] = 'b';
  if (windows != nullptr) {
    d.window[0] = windows[0];
    d.window[1] = windows[1];
  }
  std::vector<std::uint8_t> out(som::image_size(2, 1, inputs, 2));
  std::size_t written = 0;
  (void)som::encode_image(map, d, out.data(), out.size(), written);
  out.resize(written);
  return out;
}

}  // namespace ftskill::test
