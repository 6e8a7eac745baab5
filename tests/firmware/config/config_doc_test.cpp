// tests/firmware/config/config_doc_test.cpp — docs/config.md's field table is the code's table:
// every row, in order, with the same name, unit, range, default and image offset, so the page
// cannot drift from the record. On a mismatch the test prints the rows the code expects.
#include <cctype>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "config/board_config.hpp"

// CppUTest last: its leak checker redefines new.
#include <CppUTest/TestHarness.h>

using namespace ftskill::config;

namespace {

// "| 0 | `can.node_id` | id | 1 .. 15 | 1 | 8 |": one line of the page's table.
std::string expected_row(std::size_t i) {
  const FieldRow& r = field(i);
  char range[64];
  char value[kFieldTextCapacity];
  (void)format_range(r, range, sizeof range);
  (void)format_field(BoardConfig{}, i, value, sizeof value);
  return "| " + std::to_string(i) + " | `" + r.name + "` | " + r.unit + " | " + range + " | " + value + " | " +
         std::to_string(r.image_offset) + " |";
}

// The rows of the page's section "Fields" whose first cell is a field index.
std::vector<std::string> documented_rows() {
  std::ifstream in(FTSKILL_SOURCE_DIR "/docs/config.md");
  CHECK_TEXT(in.good(), "docs/config.md not found");
  std::vector<std::string> rows;
  std::string line;
  bool in_fields = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_fields = line == "## Fields";
    if (in_fields && line.size() > 3 && line[0] == '|' && line[1] == ' ' &&
        std::isdigit(static_cast<unsigned char>(line[2]))) {
      rows.push_back(line);
    }
  }
  return rows;
}

}  // namespace

TEST_GROUP(ConfigDoc){};

TEST(ConfigDoc, ThePagesFieldTableIsTheCodesTable) {
  const std::vector<std::string> rows = documented_rows();
  bool same = rows.size() == kFieldCount;
  for (std::size_t i = 0; same && i < kFieldCount; ++i) same = rows[i] == expected_row(i);
  if (!same) {
    std::printf("\ndocs/config.md, \"Fields\", should read:\n");
    for (std::size_t i = 0; i < kFieldCount; ++i) std::printf("%s\n", expected_row(i).c_str());
  }
  UNSIGNED_LONGS_EQUAL(kFieldCount, rows.size());
  for (std::size_t i = 0; i < kFieldCount; ++i) STRCMP_EQUAL(expected_row(i).c_str(), rows[i].c_str());
}
