// firmware/persist/knowledge_image.hpp — what a strategy (or monitor) that learns keeps across a
// reset: its knowledge as a record of the board's RecordStore (record_store.hpp). The application
// saves it when the strategy asks (RequestKind::kSave) and nothing moves, and loads it once at
// boot: the newer of its own record (kind()) and a provisioning record (provisioning_kind(), what a
// production tool or an image transfer writes), or, on a board whose flash still holds the
// two-slot image of the first firmware (FlashImageStore, persist.hpp), that image (read_legacy_image),
// which the next save turns into a record.
//
// check_record() answers, without touching the knowledge, whether read_record() would take a payload
// (what an image transfer asks before it stores one).
// Contract: write_record() writes the payload of layout() with w.write(), the same bytes each
// time it is called (RecordStore calls it twice: measure, then program). read_record() and
// read_legacy_image() check the layout first and return kCorrupt for one they do not read; on any
// error the knowledge is left empty (boot() then sets up the default). boot() is called once,
// after loading (or without it when the store held nothing): `loaded` says whether a read returned
// kOk. (The names are the interface's own: the board's stack analysis resolves a virtual call by
// its method name, so a "save" would also reach every other save of the image.)
// Thread model: the application's constructor and persist task only. Costs: the implementation's.
#pragma once

#include <cstddef>
#include <cstdint>

#include "persist/persist.hpp"
#include "persist/record_store.hpp"
#include "platform/status.hpp"

namespace ftskill::persist {

class KnowledgeImage {
 public:
  // The record kind save() writes, and the kind of a provisioning record it also loads (0: none).
  virtual std::uint8_t kind() const = 0;
  virtual std::uint8_t provisioning_kind() const = 0;
  // Layout id of the payload save() writes.
  virtual std::uint16_t layout() const = 0;
  [[nodiscard]] virtual Status write_record(RecordWriter& w) = 0;
  [[nodiscard]] virtual Status read_record(RecordReader& r, const RecordInfo& info) = 0;
  [[nodiscard]] virtual Status read_legacy_image(ImageReader& r, const ImageInfo& info) = 0;
  // Whether bytes[0 .. n) is a payload read_record() would take as a record of `kind` (kind() or
  // provisioning_kind()) with `layout`: kOk, or kCorrupt (another layout, or a payload that does
  // not read). Changes nothing: an image transfer checks before it stores.
  [[nodiscard]] virtual Status check_record(std::uint8_t kind, std::uint16_t layout, const std::uint8_t* bytes,
                                            std::size_t n) const = 0;
  virtual void boot(bool loaded) = 0;

 protected:
  ~KnowledgeImage() = default;
};

}  // namespace ftskill::persist
