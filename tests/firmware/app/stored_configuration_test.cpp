// firmware/app/stored_configuration: the board boots from its configuration record, with the
// development defaults only when there is none (and says so), never from a record that fails.
#include <cstdint>
#include <vector>

#include "app/stored_configuration.hpp"
#include "persist/record_store.hpp"
#include "platform/ram_flash.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

TEST_GROUP(StoredConfiguration) {
  std::vector<std::uint8_t> bytes = std::vector<std::uint8_t>(64 * 1024, 0xFF);
  RamFlash flash{bytes.data(), 4, 16 * 1024, 4};
  config::BoardConfig cell;  // a real cell's record: other node, limits, steps and full scales
  void setup() override {
    cell.can.node_id = 7;
    cell.limits.force_n = 25.0f;
    cell.steps.insertion_um = 300;
    cell.steps.descent_um = 250;
    cell.full_scale.force_n = 2.0f;
    cell.strategy.online_learning = false;
  }
};

TEST(StoredConfiguration, WithoutARecordTheBoardKeepsTheDevelopmentDefaultsAndSaysSo) {
  ApplicationConfig c;
  const ConfigurationBoot b = load_stored_configuration(flash, c);
  CHECK_FALSE(b.stored);
  CHECK_TRUE(b.store == Status::kEmpty);
  CHECK_TRUE(c.configuration == proto::ConfigurationState::kDevelopmentDefaults);
  CHECK_EQUAL(ApplicationConfig().link.node_id, c.link.node_id);
}

TEST(StoredConfiguration, AStoredRecordConfiguresEveryPartItNames) {
  CHECK_TRUE(ok(write_configuration_record(flash, cell)));
  ApplicationConfig c;
  const ConfigurationBoot b = load_stored_configuration(flash, c);
  CHECK_TRUE(b.stored);
  CHECK_TRUE(c.configuration == proto::ConfigurationState::kConfigured);
  CHECK_EQUAL(7, c.link.node_id);
  CHECK_EQUAL(25000u, c.nnc.controller.force_limit_mN);
  CHECK_EQUAL(300, c.nnc.controller.insertion_step_um);
  CHECK_EQUAL(250, c.nnc.knowledge_acquisition.descent_step_um);
  CHECK_FALSE(c.nnc.controller.online_learning);
  DOUBLES_EQUAL(2.0, c.ft.normalisation.full_scale[0], 0.0);
  // What apply_configuration() gives is what the stored record gives.
  ApplicationConfig direct;
  apply_configuration(cell, direct);
  CHECK_EQUAL(direct.nnc.controller.end_z_minus_motions, c.nnc.controller.end_z_minus_motions);
  CHECK_EQUAL(direct.link.heartbeat_timeout_us, c.link.heartbeat_timeout_us);
}

TEST(StoredConfiguration, ARecordThatNoLongerChecksIsNeverUsedNotEvenInPart) {
  CHECK_TRUE(ok(write_configuration_record(flash, cell)));
  persist::RecordStore store(flash);
  CHECK_TRUE(ok(store.mount()));
  const std::size_t payload = store.active_slot() * store.slot_size() + persist::kSlotHeaderSize + persist::kRecordHeaderSize;
  bytes[payload + 12] ^= 0x01;  // a field's bit: the record's CRC no longer matches
  ApplicationConfig c;
  const ConfigurationBoot b = load_stored_configuration(flash, c);
  CHECK_FALSE(b.stored);
  CHECK_TRUE(c.configuration == proto::ConfigurationState::kDevelopmentDefaults);
  CHECK_EQUAL(ApplicationConfig().link.node_id, c.link.node_id);
  CHECK_EQUAL(ApplicationConfig().nnc.controller.force_limit_mN, c.nnc.controller.force_limit_mN);
}

TEST(StoredConfiguration, ARecordOfANewerBuildIsRefusedAsNewer) {
  persist::RecordStore store(flash);
  (void)store.mount();
  std::vector<std::uint8_t> longer(config::kImageSize + 8, 0);
  CHECK_TRUE(ok(store.save(persist::kKindConfiguration, config::kImageFormat, [&](persist::RecordWriter& w) {
    return w.write(longer.data(), longer.size());
  })));
  ApplicationConfig c;
  const ConfigurationBoot b = load_stored_configuration(flash, c);
  CHECK_FALSE(b.stored);
  CHECK_TRUE(b.image.check == config::ImageCheck::kNewerRecord);
  CHECK_TRUE(c.configuration == proto::ConfigurationState::kDevelopmentDefaults);
}

TEST(StoredConfiguration, AnInvalidRecordIsNotWritten) {
  config::BoardConfig bad = cell;
  bad.can.node_id = 16;
  CHECK_TRUE(write_configuration_record(flash, bad) == Status::kInvalidArgument);
  persist::RecordStore store(flash);
  CHECK_TRUE(store.mount() == Status::kEmpty);
}

TEST(StoredConfiguration, TheConfigurationRecordAndTheKnowledgeLiveSideBySide) {
  CHECK_TRUE(ok(write_configuration_record(flash, cell)));
  persist::RecordStore store(flash);
  CHECK_TRUE(ok(store.mount()));
  const std::uint8_t knowledge[16] = {1, 2, 3};
  CHECK_TRUE(ok(store.save(persist::kKindKnowledge, 1, [&](persist::RecordWriter& w) { return w.write(knowledge, sizeof knowledge); })));
  ApplicationConfig c;
  CHECK_TRUE(load_stored_configuration(flash, c).stored);
  CHECK_EQUAL(7, c.link.node_id);
}
