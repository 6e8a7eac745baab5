// firmware/persist/record_store.cpp — see record_store.hpp for the layout, the power-cut argument
// and the costs; docs/flash-store.md for the design.
#include "persist/record_store.hpp"

#include "core/bytes.hpp"
#include "core/crc.hpp"

namespace ftskill::persist {

namespace {

constexpr std::size_t kChunk = 64;  // bytes read or programmed at a time (a multiple of kRecordAlign)
constexpr std::size_t kHeaderCovered = 20;    // bytes 0..19 of either header are under its CRC
constexpr std::size_t kHeaderProgrammed = 24;  // bytes 0..23 are programmed before the payload

// a is newer than b in serial-number order (RFC 1982 style, so the counters may wrap).
bool newer(std::uint32_t a, std::uint32_t b) { return static_cast<std::int32_t>(a - b) > 0; }

bool erased(const std::uint8_t* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (p[i] != Storage::kErasedByte) return false;
  }
  return true;
}

void fill_erased(std::uint8_t* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) p[i] = Storage::kErasedByte;
}

std::size_t min_size(std::size_t a, std::size_t b) { return a < b ? a : b; }

}  // namespace

// ----- RecordWriter, RecordReader -----

Status RecordWriter::write(const std::uint8_t* data, std::size_t n) {
  if (!ok(status_)) return status_;
  if (n > capacity_ - length_) {
    // Only the programming pass has a capacity: the first pass's length. More bytes now means the
    // serialiser is not deterministic; the record is not committed.
    status_ = Status::kCorrupt;
    return status_;
  }
  crc_ = crc32_update(crc_, data, n);
  length_ += n;
  if (storage_ == nullptr) return Status::kOk;
  for (std::size_t i = 0; i < n; ++i) {
    buffer_[fill_++] = data[i];
    if (fill_ == sizeof buffer_) {
      status_ = flush();
      if (!ok(status_)) return status_;
    }
  }
  return Status::kOk;
}

Status RecordWriter::finish() {
  if (ok(status_) && storage_ != nullptr && fill_ > 0) {
    while (fill_ % kRecordAlign != 0) buffer_[fill_++] = Storage::kErasedByte;  // programming 0xFF is a no-op
    status_ = flush();
  }
  return status_;
}

Status RecordWriter::flush() {
  const Status s = storage_->program(offset_ + written_, buffer_, fill_);
  written_ += fill_;
  fill_ = 0;
  return s;
}

Status RecordReader::read(std::uint8_t* out, std::size_t n) {
  if (n > length_ - pos_) return Status::kCorrupt;
  const Status s = storage_.read(offset_ + pos_, out, n);
  if (ok(s)) pos_ += n;
  return s;
}

// ----- queries -----

Result<RecordInfo> RecordStore::info(std::uint8_t kind) const {
  if (kind >= kMaxKinds) return Status::kInvalidArgument;
  if (!entries_[kind].present) return Status::kEmpty;
  return entries_[kind].info;
}

std::uint32_t RecordStore::kinds_present() const {
  std::uint32_t mask = 0;
  for (std::size_t k = 0; k < kMaxKinds; ++k) {
    if (entries_[k].present) mask |= 1u << k;
  }
  return mask;
}

std::size_t RecordStore::live_bytes() const {
  std::size_t total = 0;
  for (const Entry& e : entries_) {
    if (e.present) total += record_size(e.info.length);
  }
  return total;
}

std::size_t RecordStore::capacity_for(std::uint8_t kind) const {
  if (kind >= kMaxKinds || !ok(check_geometry())) return 0;
  const std::size_t others = live_bytes() - (entries_[kind].present ? record_size(entries_[kind].info.length) : 0);
  const std::size_t room = slot_size() - kSlotHeaderSize - others;
  return room < kRecordHeaderSize ? 0 : (room - kRecordHeaderSize) / kRecordAlign * kRecordAlign;
}

std::size_t RecordStore::kind_count() const {
  std::size_t n = 0;
  for (const Entry& e : entries_) n += e.present ? 1 : 0;
  return n;
}

std::uint32_t RecordStore::sector_erases(std::size_t block) const {
  if (!ok(check_geometry()) || block >= 2 * blocks_per_slot()) return 0;
  return slot_erases_[block / blocks_per_slot()];
}

std::uint32_t RecordStore::max_sector_erases() const {
  return slot_erases_[0] > slot_erases_[1] ? slot_erases_[0] : slot_erases_[1];
}

// ----- mount -----

Status RecordStore::check_geometry() const {
  const std::size_t unit = storage_.program_unit();
  const std::size_t block = storage_.block_size();
  if (block == 0 || block % kRecordAlign != 0 || storage_.size() % block != 0) return Status::kNotSupported;
  const std::size_t blocks = storage_.size() / block;
  if (blocks < 2 || blocks % 2 != 0 || blocks / 2 > 0xFFFFu) return Status::kNotSupported;
  if (!(unit == 1 || unit == 2 || unit == 4 || unit == 8)) return Status::kNotSupported;
  if (slot_size() < kSlotHeaderSize + record_size(kRecordAlign) || slot_size() > 0x7FFFFFFFu) {
    return Status::kNotSupported;
  }
  return Status::kOk;
}

Status RecordStore::mount() {
  mounted_ = false;
  active_ = kNoSlot;
  generation_ = 0;
  sequence_seen_ = false;
  last_sequence_ = 0;
  cursor_ = 0;
  slot_erases_[0] = slot_erases_[1] = 0;
  for (Entry& e : entries_) e = Entry{};
  counters_.torn_records = counters_.corrupt_records = counters_.unreadable_headers = 0;
  const Status g = check_geometry();
  if (!ok(g)) return g;
  for (std::uint8_t slot = 0; slot < 2; ++slot) {
    std::uint32_t generation = 0;
    std::uint32_t counts[2] = {0, 0};
    const Status s = read_slot_header(slot, generation, counts);
    if (s == Status::kEmpty) continue;
    if (!ok(s)) return s;
    if (active_ == kNoSlot || newer(generation, generation_)) {
      active_ = slot;
      generation_ = generation;
      slot_erases_[0] = counts[0];
      slot_erases_[1] = counts[1];
    }
  }
  if (active_ != kNoSlot) {
    const Status s = scan(active_);
    if (!ok(s)) return s;
  }
  mounted_ = true;
  return kinds_present() == 0 ? Status::kEmpty : Status::kOk;
}

// kOk with the generation and both erase counts for a committed slot header; kEmpty for anything
// else (erased, foreign, torn, uncommitted); a Storage error as it comes.
Status RecordStore::read_slot_header(std::uint8_t slot, std::uint32_t& generation, std::uint32_t counts[2]) const {
  std::uint8_t h[kSlotHeaderSize];
  const Status s = storage_.read(base(slot), h, sizeof h);
  if (!ok(s)) return s;
  if (get_le32(h) != kSlotMagic || get_le16(h + 4) != kStoreFormat || get_le16(h + 6) != blocks_per_slot() ||
      crc32(h, kHeaderCovered) != get_le32(h + 20) || get_le32(h + kRecordCommitOffset) != kSlotCommitMark) {
    return Status::kEmpty;
  }
  generation = get_le32(h + 8);
  counts[slot] = get_le32(h + 12);
  counts[1 - slot] = get_le32(h + 16);
  return Status::kOk;
}

bool RecordStore::parse_record_header(const std::uint8_t* h, std::size_t slot_offset, RecordInfo& info) const {
  if (get_le32(h) != kRecordMagic || h[4] >= kMaxKinds || h[5] != kRecordFormat ||
      crc32(h, kHeaderCovered) != get_le32(h + 20)) {
    return false;
  }
  const std::uint32_t length = get_le32(h + 12);
  if (length > slot_size() || record_size(length) > slot_size() - slot_offset) return false;
  info.kind = h[4];
  info.layout = get_le16(h + 6);
  info.sequence = get_le32(h + 8);
  info.length = length;
  info.crc = get_le32(h + 16);
  return true;
}

// Walk the active slot's records (see "HOW IT WORKS"); leaves cursor_ after the last programmed byte.
Status RecordStore::scan(std::uint8_t slot) {
  const std::size_t b = base(slot);
  const std::size_t end = slot_size();
  std::size_t pos = kSlotHeaderSize;
  bool in_damage = false;  // count a damaged region once, not once per 8 bytes
  while (pos + kRecordHeaderSize <= end) {
    std::uint8_t h[kRecordHeaderSize];
    Status s = storage_.read(b + pos, h, sizeof h);
    if (!ok(s)) return s;
    if (erased(h, sizeof h)) {
      std::size_t at = 0;
      s = first_programmed(b + pos + kRecordHeaderSize, b + end, at);
      if (!ok(s)) return s;
      if (at == b + end) break;  // erased to the end: the log ends here
      if (!in_damage) ++counters_.unreadable_headers;
      in_damage = true;
      pos = (at - b) / kRecordAlign * kRecordAlign;
      continue;
    }
    RecordInfo info;
    if (!parse_record_header(h, pos, info)) {
      if (!in_damage) ++counters_.unreadable_headers;
      in_damage = true;
      pos += kRecordAlign;
      continue;
    }
    in_damage = false;
    if (!sequence_seen_ || newer(info.sequence, last_sequence_)) last_sequence_ = info.sequence;
    sequence_seen_ = true;
    if (get_le32(h + kRecordCommitOffset) != kRecordCommitMark) {
      ++counters_.torn_records;
    } else {
      std::uint32_t crc = 0;
      s = payload_crc(b + pos + kRecordHeaderSize, info.length, crc);
      if (!ok(s)) return s;
      if (crc == info.crc) {
        consider(static_cast<std::uint32_t>(b + pos), info);
      } else {
        ++counters_.corrupt_records;
      }
    }
    pos += record_size(info.length);
  }
  cursor_ = pos < end ? pos : end;
  return Status::kOk;
}

void RecordStore::consider(std::uint32_t offset, const RecordInfo& info) {
  Entry& e = entries_[info.kind];
  if (!e.present || newer(info.sequence, e.info.sequence)) {
    e.present = true;
    e.offset = offset;
    e.info = info;
  }
}

// Finalised CRC-32 of `length` bytes at partition offset `offset`.
Status RecordStore::payload_crc(std::size_t offset, std::size_t length, std::uint32_t& crc) const {
  std::uint8_t chunk[kChunk];
  std::uint32_t running = 0xFFFFFFFFu;
  for (std::size_t done = 0; done < length;) {
    const std::size_t n = min_size(length - done, sizeof chunk);
    const Status s = storage_.read(offset + done, chunk, n);
    if (!ok(s)) return s;
    running = crc32_update(running, chunk, n);
    done += n;
  }
  crc = running ^ 0xFFFFFFFFu;
  return Status::kOk;
}

// Partition offset of the first byte in [from, to) that is not erased, or `to`.
Status RecordStore::first_programmed(std::size_t from, std::size_t to, std::size_t& at) const {
  std::uint8_t chunk[kChunk];
  for (std::size_t p = from; p < to;) {
    const std::size_t n = min_size(to - p, sizeof chunk);
    const Status s = storage_.read(p, chunk, n);
    if (!ok(s)) return s;
    for (std::size_t i = 0; i < n; ++i) {
      if (chunk[i] != Storage::kErasedByte) {
        at = p + i;
        return Status::kOk;
      }
    }
    p += n;
  }
  at = to;
  return Status::kOk;
}

// ----- load -----

Status RecordStore::reverify(std::uint8_t kind, std::size_t& offset) const {
  if (kind >= kMaxKinds) return Status::kInvalidArgument;
  const Entry& e = entries_[kind];
  if (!e.present) return Status::kEmpty;
  std::uint8_t h[kRecordHeaderSize];
  Status s = storage_.read(e.offset, h, sizeof h);
  if (!ok(s)) return s;
  RecordInfo again;
  if (!parse_record_header(h, e.offset - base(active_), again) ||
      get_le32(h + kRecordCommitOffset) != kRecordCommitMark || again.kind != kind ||
      again.sequence != e.info.sequence || again.length != e.info.length || again.crc != e.info.crc) {
    return Status::kCorrupt;
  }
  std::uint32_t crc = 0;
  s = payload_crc(e.offset + kRecordHeaderSize, e.info.length, crc);
  if (!ok(s)) return s;
  if (crc != e.info.crc) return Status::kCorrupt;
  offset = e.offset;
  return Status::kOk;
}

// ----- save -----

void RecordStore::count_save(Status s) {
  if (ok(s)) {
    ++counters_.saves;
    return;
  }
  ++counters_.save_failures;
  if (s == Status::kFull) ++counters_.full_refusals;
}

Status RecordStore::begin_save(std::uint8_t kind, std::uint16_t layout, std::size_t length, std::uint32_t crc,
                               Plan& plan) {
  if (length > max_payload()) return Status::kFull;
  const std::size_t need = record_size(length);
  plan.sequence = sequence_seen_ ? last_sequence_ + 1u : 1u;
  if (active_ != kNoSlot && need <= slot_size() - cursor_) {
    plan.slot = active_;
    plan.offset = base(active_) + cursor_;
    return program_record_header(plan, kind, layout, length, crc);
  }
  // Compaction: the spare takes every other kind's newest record and then the new one.
  std::size_t total = kSlotHeaderSize + need;
  for (std::size_t k = 0; k < kMaxKinds; ++k) {
    if (k != kind && entries_[k].present) total += record_size(entries_[k].info.length);
  }
  if (total > slot_size()) return Status::kFull;
  const std::uint8_t target = active_ == kNoSlot ? 0 : static_cast<std::uint8_t>(1 - active_);
  Status s = prepare_spare(target);
  if (!ok(s)) return s;
  s = program_slot_header(target);
  if (!ok(s)) return s;
  std::size_t pos = base(target) + kSlotHeaderSize;
  for (std::uint8_t k = 0; k < kMaxKinds; ++k) {
    if (k == kind || !entries_[k].present) continue;
    std::size_t used = 0;
    bool copied = false;
    s = copy_record(entries_[k], pos, used, copied);
    if (!ok(s)) return s;
    if (copied) {
      plan.copied |= 1u << k;
      plan.copied_offset[k] = static_cast<std::uint32_t>(pos);
    }
    pos += used;
  }
  plan.slot = target;
  plan.compaction = true;
  plan.offset = pos;
  return program_record_header(plan, kind, layout, length, crc);
}

Status RecordStore::end_save(std::uint8_t kind, std::uint16_t layout, std::size_t length, std::uint32_t crc,
                             const Plan& plan, Status serialised, Status finished, const RecordWriter& writer) {
  Status s = ok(serialised) ? finished : serialised;
  if (ok(s) && (writer.length() != length || writer.crc() != crc)) s = Status::kCorrupt;  // the passes differ
  std::uint8_t expected[kRecordHeaderSize];
  if (ok(s)) {
    record_header_bytes(expected, kind, layout, plan.sequence, length, crc);
    s = verify_record(plan.offset, expected);
  }
  if (ok(s)) s = program_commit(plan.offset, kRecordCommitMark);
  if (ok(s) && plan.compaction) s = program_commit(base(plan.slot), kSlotCommitMark);  // the switch
  if (!ok(s)) {
    if (!plan.compaction) cursor_ = slot_size();  // the tail is suspect: no more appends here
    return s;
  }
  if (plan.compaction) {
    for (std::size_t k = 0; k < kMaxKinds; ++k) {
      if ((plan.copied >> k) & 1u) {
        entries_[k].offset = plan.copied_offset[k];
      } else {
        entries_[k] = Entry{};
      }
    }
    active_ = plan.slot;
    generation_ = generation_ + 1u;
    ++counters_.compactions;
  }
  Entry& e = entries_[kind];
  e.present = true;
  e.offset = static_cast<std::uint32_t>(plan.offset);
  e.info = RecordInfo{kind, layout, plan.sequence, static_cast<std::uint32_t>(length), crc};
  cursor_ = plan.offset - base(active_) + record_size(length);
  return Status::kOk;
}

// Erase the spare unless it is blank already (a new partition); count the erase once all its
// blocks are erased.
Status RecordStore::prepare_spare(std::uint8_t slot) {
  std::size_t at = 0;
  Status s = first_programmed(base(slot), base(slot) + slot_size(), at);
  if (!ok(s)) return s;
  if (at == base(slot) + slot_size()) return Status::kOk;
  for (std::size_t b = 0; b < blocks_per_slot(); ++b) {
    s = storage_.erase(slot * blocks_per_slot() + b);
    if (!ok(s)) return s;
  }
  ++slot_erases_[slot];
  return Status::kOk;
}

Status RecordStore::program_slot_header(std::uint8_t slot) {
  std::uint8_t h[kHeaderProgrammed];
  put_le32(h, kSlotMagic);
  put_le16(h + 4, kStoreFormat);
  put_le16(h + 6, static_cast<std::uint16_t>(blocks_per_slot()));
  put_le32(h + 8, generation_ + 1u);
  put_le32(h + 12, slot_erases_[slot]);
  put_le32(h + 16, slot_erases_[1 - slot]);
  put_le32(h + 20, crc32(h, kHeaderCovered));
  return storage_.program(base(slot), h, sizeof h);
}

void RecordStore::record_header_bytes(std::uint8_t* h, std::uint8_t kind, std::uint16_t layout,
                                      std::uint32_t sequence, std::size_t length, std::uint32_t crc) {
  fill_erased(h, kRecordHeaderSize);
  put_le32(h, kRecordMagic);
  h[4] = kind;
  h[5] = kRecordFormat;
  put_le16(h + 6, layout);
  put_le32(h + 8, sequence);
  put_le32(h + 12, static_cast<std::uint32_t>(length));
  put_le32(h + 16, crc);
  put_le32(h + 20, crc32(h, kHeaderCovered));
}

Status RecordStore::program_record_header(const Plan& plan, std::uint8_t kind, std::uint16_t layout,
                                          std::size_t length, std::uint32_t crc) {
  // The sequence number is spent from here on, whatever happens: no two headers share one.
  last_sequence_ = plan.sequence;
  sequence_seen_ = true;
  std::uint8_t h[kRecordHeaderSize];
  record_header_bytes(h, kind, layout, plan.sequence, length, crc);
  const Status s = storage_.program(plan.offset, h, kHeaderProgrammed);
  if (!ok(s) && !plan.compaction) cursor_ = slot_size();
  return s;
}

Status RecordStore::program_commit(std::size_t offset, std::uint32_t mark) {
  std::uint8_t m[8];
  fill_erased(m, sizeof m);
  put_le32(m, mark);
  Status s = storage_.program(offset + kRecordCommitOffset, m, commit_length());
  if (!ok(s)) return s;
  std::uint8_t back[4];
  s = storage_.read(offset + kRecordCommitOffset, back, sizeof back);
  if (!ok(s)) return s;
  if (get_le32(back) != mark) {
    ++counters_.verify_failures;
    return Status::kCorrupt;
  }
  return Status::kOk;
}

// Header bytes 0..23 read back as `expected`, and the payload's CRC as expected's field 16.
Status RecordStore::verify_record(std::size_t offset, const std::uint8_t* expected) {
  std::uint8_t back[kHeaderProgrammed];
  Status s = storage_.read(offset, back, sizeof back);
  if (!ok(s)) return s;
  std::uint32_t crc = 0;
  s = payload_crc(offset + kRecordHeaderSize, get_le32(expected + 12), crc);
  if (!ok(s)) return s;
  bool same = crc == get_le32(expected + 16);
  for (std::size_t i = 0; i < sizeof back; ++i) same = same && back[i] == expected[i];
  if (!same) {
    ++counters_.verify_failures;
    return Status::kCorrupt;
  }
  return Status::kOk;
}

// Copy a live record to partition offset `to` in the spare: header bytes 0..23, the payload (its
// CRC taken on the way), a read-back check, then its commit word. A source that no longer matches
// its CRC is dropped (dropped_records): its copy stays uncommitted, which the next mount skips.
// `used` is the bytes taken at `to` (0 when the source header itself no longer reads right).
Status RecordStore::copy_record(const Entry& from, std::size_t to, std::size_t& used, bool& copied) {
  used = 0;
  copied = false;
  std::uint8_t h[kRecordHeaderSize];
  Status s = storage_.read(from.offset, h, sizeof h);
  if (!ok(s)) return s;
  RecordInfo again;
  if (!parse_record_header(h, from.offset - base(active_), again) || again.sequence != from.info.sequence ||
      again.length != from.info.length || again.crc != from.info.crc) {
    ++counters_.dropped_records;
    return Status::kOk;
  }
  s = storage_.program(to, h, kHeaderProgrammed);
  if (!ok(s)) return s;
  used = record_size(from.info.length);
  std::uint8_t chunk[kChunk];
  std::uint32_t running = 0xFFFFFFFFu;
  const std::size_t padded = used - kRecordHeaderSize;
  for (std::size_t done = 0; done < padded;) {
    const std::size_t n = min_size(padded - done, sizeof chunk);
    s = storage_.read(from.offset + kRecordHeaderSize + done, chunk, n);
    if (!ok(s)) return s;
    if (done < from.info.length) running = crc32_update(running, chunk, min_size(n, from.info.length - done));
    s = storage_.program(to + kRecordHeaderSize + done, chunk, n);
    if (!ok(s)) return s;
    done += n;
  }
  if ((running ^ 0xFFFFFFFFu) != from.info.crc) {
    ++counters_.dropped_records;
    return Status::kOk;
  }
  s = verify_record(to, h);
  if (!ok(s)) return s;
  s = program_commit(to, kRecordCommitMark);
  if (!ok(s)) return s;
  copied = true;
  return Status::kOk;
}

}  // namespace ftskill::persist
