// firmware/persist/record_store.hpp — a wear-levelled, power-loss-safe store that keeps the newest
// record of every image kind at once (knowledge base + ARTMAP weights, configuration, and as the
// next issues add them SOM map, skill graph, quality rules, policy, key), log-structured over a
// Storage partition (platform/storage.hpp: erase to 0xFF, program only clears bits).
// docs/flash-store.md gives the design, the wear arithmetic and the board's partition.
//
// HOW IT WORKS
//   The partition's N erase blocks (N even, N >= 2) form two slots of N/2 blocks. One slot is
//   active: a slot header, then records appended one after another. The other is the spare. A
//   save appends a record to the active slot. When the record does not fit in what is left, the
//   save compacts: it erases the spare, programs its slot header (generation + 1) without its
//   commit mark, copies into it the newest record of every other kind, appends the new record,
//   and only then programs the spare's commit mark; from that instant the spare is the active
//   slot and the old one is the spare (erased at the next compaction, not before). The slots
//   therefore take turns: their erase counts never differ by more than one (wear levelling by
//   construction), and each slot header carries both counts, so they survive resets.
//
//   Slot header (slot offset 0, 32 bytes)      Record header (8-aligned, 32 bytes), then payload
//     0  u32 magic 0x474C5346 ("FSLG")           0  u32 magic 0x43525346 ("FSRC")
//     4  u16 store format (kStoreFormat)         4  u8  kind (0 .. kMaxKinds - 1)
//     6  u16 erase blocks per slot               5  u8  record format (kRecordFormat)
//     8  u32 generation (serial-number order)    6  u16 layout (the caller's payload version)
//    12  u32 erase count of this slot            8  u32 sequence number (store-wide, +1 a save)
//    16  u32 erase count of the other slot      12  u32 payload length in bytes
//    20  u32 CRC-32 of bytes 0..19              16  u32 CRC-32 of the payload
//    24  u32 commit mark 0x4B4F4C53 ("SLOK")    20  u32 CRC-32 of bytes 0..19
//    28  u32 left erased                        24  u32 commit mark 0x4B4F4352 ("RCOK")
//                                               28  u32 left erased
//                                               32  payload, padded with 0xFF to 8 bytes
//   All little-endian; CRC-32 is firmware/core's (ISO-HDLC). Every word is programmed once:
//   bytes 0..23 of a header first, then the payload, then the commit word, last.
//
//   mount() takes, of the slot headers whose magic, format, geometry, CRC and commit mark are
//   right, the newest generation, and scans its records in order. A record counts when its header
//   checks (magic, format, kind, length, header CRC), its commit mark is there and its payload
//   CRC matches; of the records of one kind the newest sequence number wins. A record without its
//   commit mark (a save cut by a power cut) is skipped, a committed record whose payload no longer
//   matches is skipped (torn_records, corrupt_records). Bytes that are neither erased nor a valid
//   header are stepped over 8 bytes at a time until a valid header or erased flash follows
//   (unreadable_headers), so one damaged header does not hide the records behind it. Appends go
//   after the last non-erased byte.
//
// POWER CUTS (tests/firmware/persist/record_store_test.cpp cuts at every erase and program step)
//   - Append: until the record's commit word is programmed the record is skipped and every kind
//     reads its previous record; once it is, the kind reads the new one; other kinds are untouched.
//   - Compaction: until the spare's commit word is programmed the old slot's header is the newest
//     committed one, and the old slot was not touched, so every kind reads its old record; once it
//     is, every kind reads its newest record from the new slot (copied ones are verified before the
//     commit). The old slot is only erased at the next compaction, when it is no longer read.
//   - An interrupted erase is repeated by the next compaction; erase counts count completed
//     compactions, so a cut during an erase goes uncounted (the count can lag by the number of
//     erases cut by power loss).
//
// USE
//   RecordStore store(storage);
//   (void)store.mount();                            // at boot; kEmpty on blank flash
//   store.save(kKindKnowledge, layout, [&](RecordWriter& w) { return image.write_to(w); });
//   store.load(kKindKnowledge, [&](RecordReader& r, const RecordInfo& info) { ... r.read(p, n) ... });
//   save() calls the serialiser TWICE: once to measure (length and CRC, nothing is written), so a
//   record that cannot fit is refused before any flash is touched, and once to program. It must
//   write the same bytes both times (it serialises a state nobody changes during the save);
//   otherwise the record is not committed and save() returns kCorrupt.
//
// BOUNDS AND COST (S = slot bytes, L = payload length, V = bytes of the other kinds' records)
//   Record size 32 + L rounded up to 8. Largest payload: S - 64 (a record alone in a slot).
//   save, append:     serialiser twice; programs 32 + L bytes in ceil(L / 64) + 2 program calls;
//                     reads back and CRCs 32 + L bytes. No erase.
//   save, compaction: one slot erase (N/2 blocks; the blank check before it stops at the first
//                     programmed byte) + programs 32 + V + 32 + L <= S bytes + reads them back
//                     twice (source CRC, target CRC) + the append's cost. At most one compaction a
//                     save. STM32F405 128 KiB sector: 1 s typical, 2 s max erase (DS8626).
//   mount:            reads 2 slot headers, then at most S bytes once with the CRC of every
//                     committed record (<= S bytes); a damaged region is re-read at most 4 times
//                     (a 32-byte header read every 8 bytes). O(S), no erase, no program.
//   load:             CRC of the record (L bytes) again, then the deserialiser's reads.
//   Stack: about 0.6 KiB at the deepest (save -> compaction copy -> read-back -> CRC; the M4 at
//   -Os, -fstack-usage), plus the Storage's and the serialiser's own. Object: sizeof(RecordStore)
//   452 B on the M4 (16 kinds x 20 B + counters). Code: 3.7 KiB (-Os). No heap, no recursion, no
//   exceptions.
//   Program units of 1, 2, 4 or 8 bytes (kNotSupported otherwise). Not re-entrant: one caller
//   (the application's persist task).
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/status.hpp"
#include "platform/storage.hpp"

namespace ftskill::persist {

constexpr std::uint32_t kSlotMagic = 0x474C5346u;    // bytes "FSLG"
constexpr std::uint32_t kRecordMagic = 0x43525346u;  // bytes "FSRC"
constexpr std::uint16_t kStoreFormat = 1;
constexpr std::uint8_t kRecordFormat = 1;
constexpr std::uint32_t kSlotCommitMark = 0x4B4F4C53u;    // bytes "SLOK"
constexpr std::uint32_t kRecordCommitMark = 0x4B4F4352u;  // bytes "RCOK"
constexpr std::size_t kSlotHeaderSize = 32;
constexpr std::size_t kRecordHeaderSize = 32;
constexpr std::size_t kRecordCommitOffset = 24;  // same offset in the slot header
constexpr std::size_t kRecordAlign = 8;

// Kinds: the codes of docs/can-protocol.md, "Images over CAN (v2)", so a kind is one number on the
// wire and in flash. The store itself takes any kind below kMaxKinds (0 included).
constexpr std::uint8_t kKindKnowledgeBase = 1;      // the KB alone (the provisioning form, nnc::kPersistLayoutKbOnly)
constexpr std::uint8_t kKindKnowledge = 2;          // KB + ARTMAP weights (nnc::kPersistLayout)
constexpr std::uint8_t kKindConfiguration = 3;      // the board's configuration record
constexpr std::uint8_t kKindContactStateMap = 4;    // a SOM map
constexpr std::uint8_t kKindSkillGraph = 5;
constexpr std::uint8_t kKindQualityRules = 6;
constexpr std::uint8_t kKindStiffnessPolicy = 7;
constexpr std::uint8_t kKindKey = 8;                // write only over CAN; stored like any other

// Bytes a record of `length` payload bytes takes in a slot.
constexpr std::size_t record_size(std::size_t length) {
  return kRecordHeaderSize + (length + kRecordAlign - 1) / kRecordAlign * kRecordAlign;
}

struct RecordInfo {
  std::uint8_t kind = 0;
  std::uint16_t layout = 0;
  std::uint32_t sequence = 0;
  std::uint32_t length = 0;
  std::uint32_t crc = 0;  // CRC-32 of the payload alone (what a host computes over the image)
};

struct RecordStoreCounters {
  std::uint32_t saves = 0;               // completed saves
  std::uint32_t save_failures = 0;       // saves that returned an error (each kind kept its record)
  std::uint32_t full_refusals = 0;       // of those, kFull: did not fit even after compaction
  std::uint32_t compactions = 0;         // saves that started a new slot (the first save of a
                                         // blank partition is one), since construction
  std::uint32_t verify_failures = 0;     // read-back mismatches while saving or copying
  std::uint32_t dropped_records = 0;     // live records that no longer verified when copied
  // Found by the last mount():
  std::uint32_t torn_records = 0;        // records without commit mark (a cut save)
  std::uint32_t corrupt_records = 0;     // committed records whose payload CRC fails
  std::uint32_t unreadable_headers = 0;  // regions neither erased nor a valid header
};

class RecordStore;

// The sink a serialiser writes to during save(). The first error sticks and is what save()
// returns: kFull past the length measured by the first pass, or the Storage's error.
class RecordWriter {
 public:
  Status write(const std::uint8_t* data, std::size_t n);
  std::size_t length() const { return length_; }

 private:
  friend class RecordStore;
  RecordWriter() = default;  // measuring: counts length and CRC, writes nothing
  RecordWriter(Storage& storage, std::size_t offset, std::size_t capacity)
      : storage_(&storage), offset_(offset), capacity_(capacity) {}
  Status finish();  // pads the last bytes with 0xFF to kRecordAlign and programs them
  Status flush();
  std::uint32_t crc() const { return crc_ ^ 0xFFFFFFFFu; }

  Storage* storage_ = nullptr;
  std::size_t offset_ = 0;  // partition offset of the payload
  std::size_t capacity_ = static_cast<std::size_t>(-1);
  std::size_t length_ = 0;
  std::size_t written_ = 0;
  std::size_t fill_ = 0;
  std::uint32_t crc_ = 0xFFFFFFFFu;
  Status status_ = Status::kOk;
  std::uint8_t buffer_[64];
};

// The source a deserialiser reads from during load(): the payload, in order.
class RecordReader {
 public:
  // Read n bytes. kCorrupt past the end of the payload, or the Storage's error.
  Status read(std::uint8_t* out, std::size_t n);
  std::size_t remaining() const { return length_ - pos_; }

 private:
  friend class RecordStore;
  RecordReader(const Storage& storage, std::size_t offset, std::size_t length)
      : storage_(storage), offset_(offset), length_(length) {}
  const Storage& storage_;
  std::size_t offset_;
  std::size_t length_;
  std::size_t pos_ = 0;
};

class RecordStore {
 public:
  static constexpr std::size_t kMaxKinds = 16;
  static constexpr std::uint8_t kNoSlot = 0xFF;

  explicit RecordStore(Storage& storage) : storage_(storage) {}
  RecordStore(const RecordStore&) = delete;
  RecordStore& operator=(const RecordStore&) = delete;

  // Find the active slot and the newest valid record of every kind. kOk, kEmpty (no record of
  // any kind: blank or foreign flash, which the first save formats), kNotSupported (geometry: fewer than 2
  // blocks, an odd block count, a program unit other than 1, 2, 4, 8, a block not a multiple of
  // 8 bytes or a slot too small for one record), or a Storage read error (then not mounted).
  Status mount();

  // Write a new record of `kind` with the bytes serialise(RecordWriter&) produces (it returns a
  // Status; a non-ok one aborts the save). On kOk it is the kind's record; on any error every
  // kind keeps the record it had. kRefused before a successful mount(); kInvalidArgument for a
  // kind >= kMaxKinds; kFull when it does not fit even after compaction (checked before any
  // flash is touched: nothing changes); kCorrupt when the two passes differ or a read-back
  // mismatches; the serialiser's error; the Storage's (kIoError, kTimeout ...). After an error
  // past the first program the active slot takes no more appends: the next save compacts.
  template <typename Serialise>
  Status save(std::uint8_t kind, std::uint16_t layout, Serialise&& serialise) {
    const Status s = save_twice(kind, layout, serialise);
    count_save(s);
    return s;
  }

  // Call deserialise(RecordReader&, const RecordInfo&) on the kind's record after checking its
  // CRC again. kInvalidArgument for a kind >= kMaxKinds, kEmpty without a record, kCorrupt when
  // it no longer verifies, else what deserialise returns.
  template <typename Deserialise>
  Status load(std::uint8_t kind, Deserialise&& deserialise) const {
    if (kind >= kMaxKinds) return Status::kInvalidArgument;
    std::size_t offset = 0;
    const Status s = reverify(kind, offset);
    if (!ok(s)) return s;
    RecordReader reader(storage_, offset + kRecordHeaderSize, entries_[kind].info.length);
    return deserialise(reader, static_cast<const RecordInfo&>(entries_[kind].info));
  }

  // The kind's record: kInvalidArgument for a kind >= kMaxKinds, kEmpty when there is none.
  Result<RecordInfo> info(std::uint8_t kind) const;
  bool has(std::uint8_t kind) const { return kind < kMaxKinds && entries_[kind].present; }
  // Bit k set when kind k has a record.
  std::uint32_t kinds_present() const;

  bool mounted() const { return mounted_; }
  std::uint8_t active_slot() const { return active_; }  // kNoSlot before the first save
  std::uint32_t generation() const { return generation_; }
  std::size_t slot_size() const { return storage_.size() / 2; }
  // Largest payload a save can take (a record alone in a slot).
  std::size_t max_payload() const {
    return slot_size() < kSlotHeaderSize + kRecordHeaderSize ? 0 : slot_size() - kSlotHeaderSize - kRecordHeaderSize;
  }
  // Bytes the next append may use before a save compacts (0 before the first save).
  std::size_t free_bytes() const { return active_ == kNoSlot ? 0 : slot_size() - cursor_; }
  // Bytes the newest records of every kind take (what a compaction copies, plus the one saved).
  std::size_t live_bytes() const;
  // Largest payload a save of `kind` can take now, beside the other kinds' records (what an image
  // transfer announces before it starts); 0 for a kind >= kMaxKinds.
  std::size_t capacity_for(std::uint8_t kind) const;
  // Kinds with a record (the identity's image count).
  std::size_t kind_count() const;

  // Completed erases of each erase block (blocks of one slot are erased together), kept in the
  // slot headers; the largest is what a status frame carries.
  std::uint32_t sector_erases(std::size_t block) const;
  std::uint32_t max_sector_erases() const;
  const RecordStoreCounters& counters() const { return counters_; }

 private:
  struct Entry {
    bool present = false;
    std::uint32_t offset = 0;  // partition offset of the record header
    RecordInfo info{};
  };
  // Where begin_save() put the new record, and what a compaction copied.
  struct Plan {
    std::uint8_t slot = kNoSlot;
    bool compaction = false;
    std::size_t offset = 0;  // partition offset of the new record's header
    std::uint32_t copied_offset[kMaxKinds] = {};
    std::uint32_t copied = 0;  // bit k: kind k was copied
    std::uint32_t sequence = 0;  // the new record's
  };

  template <typename Serialise>
  Status save_twice(std::uint8_t kind, std::uint16_t layout, Serialise& serialise) {
    if (!mounted_) return Status::kRefused;
    if (kind >= kMaxKinds) return Status::kInvalidArgument;
    std::size_t length = 0;
    std::uint32_t crc = 0;
    {
      RecordWriter measure;
      const Status m = serialise(measure);
      if (!ok(m)) return m;
      length = measure.length();
      crc = measure.crc();
    }
    Plan plan;
    Status s = begin_save(kind, layout, length, crc, plan);
    if (!ok(s)) return s;
    RecordWriter writer(storage_, plan.offset + kRecordHeaderSize, length);
    s = serialise(writer);
    const Status w = writer.finish();
    return end_save(kind, layout, length, crc, plan, s, w, writer);
  }
  Status begin_save(std::uint8_t kind, std::uint16_t layout, std::size_t length, std::uint32_t crc, Plan& plan);
  Status end_save(std::uint8_t kind, std::uint16_t layout, std::size_t length, std::uint32_t crc, const Plan& plan,
                  Status serialised, Status finished, const RecordWriter& writer);
  void count_save(Status s);

  Status check_geometry() const;
  std::size_t blocks_per_slot() const { return storage_.size() / storage_.block_size() / 2; }
  std::size_t base(std::uint8_t slot) const { return slot * slot_size(); }
  std::size_t commit_length() const { return storage_.program_unit() > 4 ? storage_.program_unit() : 4; }

  Status read_slot_header(std::uint8_t slot, std::uint32_t& generation, std::uint32_t counts[2]) const;
  bool parse_record_header(const std::uint8_t* h, std::size_t slot_offset, RecordInfo& info) const;
  Status scan(std::uint8_t slot);
  void consider(std::uint32_t offset, const RecordInfo& info);
  Status payload_crc(std::size_t offset, std::size_t length, std::uint32_t& crc) const;
  Status first_programmed(std::size_t from, std::size_t to, std::size_t& at) const;
  Status reverify(std::uint8_t kind, std::size_t& offset) const;
  Status prepare_spare(std::uint8_t slot);
  Status program_slot_header(std::uint8_t slot);
  static void record_header_bytes(std::uint8_t* h, std::uint8_t kind, std::uint16_t layout, std::uint32_t sequence,
                                  std::size_t length, std::uint32_t crc);
  Status program_record_header(const Plan& plan, std::uint8_t kind, std::uint16_t layout, std::size_t length,
                               std::uint32_t crc);
  Status program_commit(std::size_t offset, std::uint32_t mark);
  Status verify_record(std::size_t offset, const std::uint8_t* expected);
  Status copy_record(const Entry& from, std::size_t to, std::size_t& used, bool& copied);

  Storage& storage_;
  Entry entries_[kMaxKinds]{};
  RecordStoreCounters counters_{};
  std::uint32_t slot_erases_[2] = {0, 0};
  std::uint32_t generation_ = 0;
  std::uint32_t last_sequence_ = 0;  // newest sequence number in any header of the active slot
  bool sequence_seen_ = false;
  std::size_t cursor_ = 0;  // slot offset where the next record goes
  std::uint8_t active_ = kNoSlot;
  bool mounted_ = false;
};

}  // namespace ftskill::persist
