// firmware/persist/knowledge_image.hpp — what a strategy (or monitor) that learns keeps across a
// reset: its knowledge as the payload of a FlashImageStore image. The application saves it when
// the strategy asks (RequestKind::kSave) and nothing moves, and loads it once at boot.
//
// Contract: save() writes the payload of layout() with w.write(); load() reads one back, checks
// info.layout first and returns kCorrupt for a layout it does not read; on any error the knowledge
// is left empty (boot() then sets up the default). boot() is called once, after load() (or without
// it when the store held no image): `loaded` says whether load() returned kOk.
// Thread model: the application's constructor and persist task only. Costs: the implementation's.
#pragma once

#include <cstdint>

#include "persist/persist.hpp"
#include "platform/status.hpp"

namespace ftskill::persist {

class KnowledgeImage {
 public:
  // Layout id of the payload save() writes.
  virtual std::uint16_t layout() const = 0;
  [[nodiscard]] virtual Status save(ImageWriter& w) = 0;
  [[nodiscard]] virtual Status load(ImageReader& r, const ImageInfo& info) = 0;
  virtual void boot(bool loaded) = 0;

 protected:
  ~KnowledgeImage() = default;
};

}  // namespace ftskill::persist
