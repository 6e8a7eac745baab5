// firmware/app/board_images.hpp — what an image transfer over CAN (firmware/transfer) reads and
// writes on this board: the records of the board's RecordStore (firmware/persist/record_store),
// one per image kind, staged in RAM while they arrive and checked by the kind's owner before they
// are stored. docs/board.md, "Images over CAN", gives the kinds this build takes.
//
//   BoardImages images(store, owner, kRules, kRuleCount);
//   transfer::ImageTransfer transfer(images, images, busy);   // BoardImages is both sink and source
//
// WRITE (the sink): image_capacity(kind) is the smaller of the staging buffer and what the store
// can take beside the other kinds' records (0 for a kind no rule writes). begin_image() refuses
// another layout version than the rule's (detail: the rule's), and a length the store cannot take
// now (store full, detail: what it takes). Bytes go into the staging buffer. commit_image(): the
// owner's check_image() over the staged bytes (its refusal goes to the robot as it is), then one
// RecordStore::save() of them (kFull: store full, detail what it takes; another error: store full,
// detail 0xFFFFFFFF: the flash failed), then the owner's image_stored(): the kind takes effect.
// Nothing is stored before the owner's check, nothing is applied before the save committed, and
// the store keeps the previous record of the kind until then (its old-or-new guarantee at every
// power cut).
//
// READ (the source): open_image() copies the kind's record into the staging buffer (one load, its
// CRC checked again) and read_image() serves from there, so a read costs the record's CRC once,
// not once a segment. list_image() lists the records of the kinds the rules name, in kind order,
// with the CRC-32 the store keeps for each.
//
// Only one transfer at a time uses the staging buffer (the engine's rule), so write and read share
// it. Cost: begin, write, read and list O(1) (a write or read copies at most 7 bytes); open one
// record load (O(record)); commit the owner's check plus one save (at most one slot erase: up to
// 2 s on the STM32F405, which is why the application runs the transfer only while nothing moves).
// Memory: kStagingCapacity + 40 bytes. No heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "nnc/nnc_strategy.hpp"
#include "config/board_config.hpp"
#include "persist/record_store.hpp"
#include "som/som_monitor.hpp"
#include "transfer/transfer.hpp"

namespace ftskill {

// A kind the board takes: its layout version, and whether it is written and read back.
struct ImageRule {
  std::uint8_t kind;
  std::uint16_t layout;
  bool write;
  bool read;  // a key is written and never read back
};

// The owner of the kinds: what the kind's own check says of a complete image, and what happens
// once it is stored.
class ImageOwner {
 public:
  // bytes[0 .. n) arrived whole with the CRC the robot named: accepted, or refused with the reason
  // and detail the robot is told. Must not change state.
  virtual transfer::Verdict check_image(std::uint8_t kind, std::uint16_t layout, const std::uint8_t* bytes,
                                        std::size_t n) const = 0;
  // The image is the kind's record now: apply it (or note that it applies at the next reset).
  virtual void image_stored(std::uint8_t kind) = 0;

 protected:
  ~ImageOwner() = default;
};

class BoardImages final : public transfer::ImageSink, public transfer::ImageSource {
 public:
  // The largest image this build stages: the largest kind it takes (a map of the monitor's
  // capacity with every label name, or a knowledge record).
  static constexpr std::size_t kMaxMapImageSize =
      som::image_size(FTSKILL_SOM_MAX_WIDTH, FTSKILL_SOM_MAX_HEIGHT, FTSKILL_SOM_MAX_INPUTS, som::kMaxLabelNames);
  static constexpr std::size_t kLargerRecord =
      nnc::kMaxKnowledgeRecordSize > config::kImageSize ? nnc::kMaxKnowledgeRecordSize : config::kImageSize;
  static constexpr std::size_t kStagingCapacity = kMaxMapImageSize > kLargerRecord ? kMaxMapImageSize : kLargerRecord;
  // The detail of a store-full refusal when the flash failed rather than filled.
  static constexpr std::uint32_t kFlashFailed = 0xFFFFFFFFu;

  // rules[0 .. count) must outlive this object; a kind appears once.
  BoardImages(persist::RecordStore& store, ImageOwner& owner, const ImageRule* rules, std::size_t count)
      : store_(store), owner_(owner), rules_(rules), rule_count_(count) {}
  BoardImages(const BoardImages&) = delete;
  BoardImages& operator=(const BoardImages&) = delete;

  // transfer::ImageSink
  std::uint32_t image_capacity(std::uint8_t kind) const override;
  transfer::Verdict begin_image(std::uint8_t kind, std::uint16_t layout, std::uint32_t length) override;
  transfer::Verdict write_image(std::uint32_t offset, const std::uint8_t* bytes, std::size_t n) override;
  transfer::Verdict commit_image(std::uint32_t crc) override;
  void abort_image() override { writing_ = false; }

  // transfer::ImageSource
  transfer::Verdict open_image(std::uint8_t kind, transfer::ImageEntry& entry) override;
  transfer::Verdict read_image(std::uint32_t offset, std::uint8_t* out, std::size_t n) override;
  bool list_image(std::size_t index, transfer::ImageEntry& out) const override;

  // Bit k set for every kind k < 32 a rule reads back (the detail of an unknown-kind read).
  std::uint32_t kinds_read() const;
  // The record of `kind` copied into the staging buffer (its CRC checked again): the bytes and
  // `length`, or nullptr when there is none, it is larger than the buffer or no longer checks.
  // For the application at boot (an image its owner loads from the store); not while a transfer
  // is open. O(record).
  const std::uint8_t* stage_record(std::uint8_t kind, std::uint32_t& length);
  // During ImageOwner::image_stored(): the image just stored (the staging buffer).
  const std::uint8_t* staged() const { return staging_; }
  std::uint32_t staged_length() const { return length_; }
  // Images committed since construction, and commits the owner or the store refused.
  std::uint32_t stored() const { return stored_; }
  std::uint32_t refused() const { return refused_; }
  // The last commit was refused (FT_STATUS kFaultBitImageRefused until one is accepted).
  bool last_refused() const { return last_refused_; }

 private:
  const ImageRule* rule(std::uint8_t kind) const;

  persist::RecordStore& store_;
  ImageOwner& owner_;
  const ImageRule* rules_;
  std::size_t rule_count_;
  bool writing_ = false;
  bool last_refused_ = false;
  std::uint8_t kind_ = 0;
  std::uint16_t layout_ = 0;
  std::uint32_t length_ = 0;       // write: announced; read: the staged record's
  std::uint32_t stored_ = 0;
  std::uint32_t refused_ = 0;
  std::uint8_t staging_[kStagingCapacity];
};

}  // namespace ftskill
