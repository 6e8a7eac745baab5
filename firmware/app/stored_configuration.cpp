#include "app/stored_configuration.hpp"

#include "core/crc.hpp"
#include "persist/record_store.hpp"

namespace ftskill {

void apply_configuration(const config::BoardConfig& c, ApplicationConfig& out) {
  config::apply(c, out.ft);
  config::apply(c, out.nnc.controller);
  config::apply(c, out.nnc.knowledge_acquisition);
  config::apply(c, out.link);
  out.configuration = proto::ConfigurationState::kConfigured;
}

ConfigurationBoot load_stored_configuration(Storage& storage, ApplicationConfig& out) {
  ConfigurationBoot boot;
  persist::RecordStore store(storage);
  boot.store = store.mount();
  if (!ok(boot.store)) return boot;
  if (!store.has(persist::kKindConfiguration)) {
    boot.store = Status::kEmpty;
    return boot;
  }
  std::uint8_t image[config::kImageSize];
  std::size_t length = 0;
  bool longer = false;  // more fields than this build knows: a newer build wrote it
  boot.store = store.load(persist::kKindConfiguration, [&](persist::RecordReader& r, const persist::RecordInfo& info) {
    longer = info.length > sizeof image;
    length = longer ? 0 : info.length;
    return r.read(image, length);
  });
  if (!ok(boot.store)) return boot;
  if (longer) {
    boot.image.check = config::ImageCheck::kNewerRecord;
    return boot;
  }
  config::BoardConfig c;
  boot.image = config::parse(image, length, c);
  if (!boot.image.ok()) return boot;
  apply_configuration(c, out);
  // The record's own CRC-32 (its last four bytes: the CRC of every byte before them). Not the CRC
  // over the whole record, which is the CRC-32 residue 0x2144DF1C for every valid record.
  out.configuration_crc = crc32(image, length - 4);
  boot.record = c;
  boot.stored = true;
  return boot;
}

Status write_configuration_record(Storage& storage, const config::BoardConfig& c) {
  std::uint8_t image[config::kImageSize];
  const std::size_t n = config::serialise(c, image, sizeof image);
  if (n == 0) return Status::kInvalidArgument;
  persist::RecordStore store(storage);
  const Status m = store.mount();
  if (!ok(m) && m != Status::kEmpty) return m;
  return store.save(persist::kKindConfiguration, config::kImageFormat,
                    [&](persist::RecordWriter& w) { return w.write(image, n); });
}

}  // namespace ftskill
