#include <string>

#include <nlohmann/json.hpp>

#include "host/exit_code.hpp"
#include "kb/given_pkb.hpp"
#include "kb_json/kb_json.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;

namespace {

// The message of the CommandError `f` throws ("" when it throws none), and that it is bad input.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const host::CommandError& e) {
    CHECK_TRUE(e.code() == host::kExitBadInput);
    return e.what();
  }
  return "";
}

nlohmann::json document(const char* entries) {
  return nlohmann::json::parse(std::string("{\"format\": \"ftskill-kb\", \"version\": 1, \"entries\": ") + entries + "}");
}

}  // namespace

TEST_GROUP(KbJson){};

TEST(KbJson, TheGivenBaseRoundTripsWithKindSourceAndEveryEntry) {
  kb::KnowledgeBase base;
  CHECK_TRUE(ok(kb::load_given_pkb(base)));
  const nlohmann::json j = host::kb_document_json(base);
  STRCMP_EQUAL("ftskill-kb", j["format"].get<std::string>().c_str());
  const host::KbDocument d = host::read_kb_json(j, "gvn.json");
  STRCMP_EQUAL(kb::to_string(base.kind()), d.kind.c_str());
  STRCMP_EQUAL(kb::to_string(base.source()), d.source.c_str());
  LONGS_EQUAL(base.size(), d.entries.size());
  for (std::size_t i = 0; i < base.size(); ++i) {
    CHECK_TRUE(d.entries[i].motion == base.entry(i).motion);
    for (std::size_t k = 0; k < 6; ++k) LONGS_EQUAL(base.entry(i).pattern[k], d.entries[i].pattern[k]);
  }
}

TEST(KbJson, ASimulationDocumentIsReadFromItsAcquisition) {
  const nlohmann::json j = nlohmann::json::parse(R"({"acquisition": {"chamfered": false, "entries": [
      {"pattern": [0.5, 0.5, 1.0, 0.5, 0.5, 0.5], "motion": "Z+"}]}})");
  const host::KbDocument d = host::read_kb_json(j, "run.json");
  STRCMP_EQUAL("acquired", d.kind.c_str());
  STRCMP_EQUAL(kb::to_string(kb::Source::kChamferlessRules), d.source.c_str());
  LONGS_EQUAL(1, d.entries.size());
  LONGS_EQUAL(kUnormOne, d.entries[0].pattern[2]);
  CHECK_TRUE(d.entries[0].motion == MotionPrimitive::kZPlus);
}

TEST(KbJson, ErrorsNameTheFileTheEntryAndTheField) {
  STRCMP_EQUAL("k.json: entries[1].motion: 'Q' is not a motion primitive (X+ X- Y+ Y- Z+ Z- Rz+ Rz- X+Y+ X+Y- X-Y+ X-Y-)",
               error_of([] {
                 (void)host::read_kb_json(document(R"([{"pattern": [0.5,0.5,0.5,0.5,0.5,0.5], "motion": "Z-"},
                                                      {"pattern": [0.5,0.5,0.5,0.5,0.5,0.5], "motion": "Q"}])"),
                                          "k.json");
               }).c_str());
  STRCMP_EQUAL("k.json: entries[0].pattern[2]: 1.500000 is outside [0,1]", error_of([] {
                 (void)host::read_kb_json(document(R"([{"pattern": [0.5,0.5,1.5,0.5,0.5,0.5], "motion": "Z-"}])"), "k.json");
               }).c_str());
  STRCMP_EQUAL("k.json: entries[0].pattern[0]: not a number", error_of([] {
                 (void)host::read_kb_json(document(R"([{"pattern": ["a",0.5,0.5,0.5,0.5,0.5], "motion": "Z-"}])"), "k.json");
               }).c_str());
  STRCMP_EQUAL("k.json: entries[0]: \"pattern\" must be an array of 6 numbers in [0,1]", error_of([] {
                 (void)host::read_kb_json(document(R"([{"pattern": [0.5], "motion": "Z-"}])"), "k.json");
               }).c_str());
  STRCMP_EQUAL("k.json: entries[0]: \"motion\" missing", error_of([] {
                 (void)host::read_kb_json(document(R"([{"pattern": [0.5,0.5,0.5,0.5,0.5,0.5]}])"), "k.json");
               }).c_str());
}

TEST(KbJson, ADocumentOfAnotherFormatOrVersionIsRefused) {
  CHECK_TRUE(error_of([] { (void)host::read_kb_json(nlohmann::json::parse(R"({"entries": []})"), "k.json"); })
                 .find("k.json: no knowledge base in it") == 0);
  STRCMP_EQUAL("k.json: unsupported \"version\"", error_of([] {
                 (void)host::read_kb_json(nlohmann::json::parse(R"({"format": "ftskill-kb", "version": 9, "entries": []})"),
                                          "k.json");
               }).c_str());
  STRCMP_EQUAL("k.json: not a JSON object", error_of([] { (void)host::read_kb_json(nlohmann::json::array(), "k.json"); }).c_str());
}
