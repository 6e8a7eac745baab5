// tests/ports/linux_board/ram_board.hpp — a board's image store in RAM, behind the transfer engine's
// sink and source (firmware/transfer/transfer.hpp): a capacity and a layout per kind, refusals the
// test sets, the committed images by kind. The client's tests and the CLI's responder use it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <iterator>
#include <map>
#include <vector>

#include "transfer/transfer.hpp"

namespace ftskill::test {

class RamBoard final : public transfer::ImageSink, public transfer::ImageSource {
 public:
  using Bytes = std::vector<std::uint8_t>;
  using Verdict = transfer::Verdict;
  using Refusal = proto::TransferRefusal;
  static constexpr std::uint8_t kKey = 8;  // written, never read back

  struct Stored {
    std::uint16_t layout;
    Bytes bytes;
    std::uint32_t crc;
  };
  std::map<std::uint8_t, std::uint32_t> capacities;  // kinds taken, largest image of each
  std::map<std::uint8_t, std::uint16_t> layouts;     // kinds whose layout is checked at begin
  Verdict begin_answer = transfer::accept();
  Verdict commit_answer = transfer::accept();
  // The kind's own check at commit, on the whole image (the configuration's parse, say).
  std::function<Verdict(std::uint8_t kind, const Bytes& image)> check;
  std::map<std::uint8_t, Stored> images;
  int commits = 0;
  int out_of_order_writes = 0;  // the engine must write every byte in order, once

  void preload(std::uint8_t kind, std::uint16_t layout, const Bytes& b, std::uint32_t crc) {
    images[kind] = {layout, b, crc};
  }

  std::uint32_t image_capacity(std::uint8_t k) const override {
    const auto it = capacities.find(k);
    return it == capacities.end() ? 0 : it->second;
  }
  Verdict begin_image(std::uint8_t k, std::uint16_t l, std::uint32_t) override {
    if (!begin_answer.accepted) return begin_answer;
    const auto it = layouts.find(k);
    if (it != layouts.end() && it->second != l) return transfer::refuse(Refusal::kLayoutVersion, it->second);
    kind_ = k;
    layout_ = l;
    staging_.clear();
    return transfer::accept();
  }
  Verdict write_image(std::uint32_t offset, const std::uint8_t* b, std::size_t n) override {
    if (offset != staging_.size()) ++out_of_order_writes;
    staging_.insert(staging_.end(), b, b + n);
    return transfer::accept();
  }
  Verdict commit_image(std::uint32_t crc) override {
    if (!commit_answer.accepted) return commit_answer;
    if (check) {
      const Verdict v = check(kind_, staging_);
      if (!v.accepted) return v;
    }
    ++commits;
    images[kind_] = {layout_, staging_, crc};
    return transfer::accept();
  }
  void abort_image() override { staging_.clear(); }

  Verdict open_image(std::uint8_t k, transfer::ImageEntry& e) override {
    if (k == kKey || image_capacity(k) == 0) return transfer::refuse(Refusal::kUnknownKind, readable());
    const auto it = images.find(k);
    if (it == images.end()) return transfer::refuse(Refusal::kSize, 0);
    opened_ = k;
    e = entry_of(k, it->second);
    return transfer::accept();
  }
  Verdict read_image(std::uint32_t offset, std::uint8_t* out, std::size_t n) override {
    const Bytes& b = images.at(opened_).bytes;
    std::copy(b.begin() + offset, b.begin() + offset + static_cast<long>(n), out);
    return transfer::accept();
  }
  bool list_image(std::size_t index, transfer::ImageEntry& out) const override {
    if (index >= images.size()) return false;
    auto it = images.begin();
    std::advance(it, static_cast<long>(index));
    out = entry_of(it->first, it->second);
    return true;
  }
  // Bit k for every kind read back (the detail of an unknown-kind refusal of a read).
  std::uint32_t readable() const {
    std::uint32_t mask = 0;
    for (const auto& c : capacities) {
      if (c.first != kKey && c.first < 32) mask |= 1u << c.first;
    }
    return mask;
  }

 private:
  static transfer::ImageEntry entry_of(std::uint8_t k, const Stored& s) {
    return transfer::ImageEntry{k, s.layout, static_cast<std::uint32_t>(s.bytes.size()), s.crc};
  }

  std::uint8_t kind_ = 0;
  std::uint16_t layout_ = 0;
  std::uint8_t opened_ = 0;
  Bytes staging_;
};

}  // namespace ftskill::test
