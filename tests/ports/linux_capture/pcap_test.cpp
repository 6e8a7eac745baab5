// tests/ports/linux_capture/pcap_test.cpp — pcap and pcapng readers (LINKTYPE_CAN_SOCKETCAN),
// both byte orders, truncation, and the time-ordered merge of several files.
#include <string>
#include <vector>

#include "capture/merged_capture.hpp"
#include "capture_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace ftskill::capture;
using namespace capture_test;

TEST_GROUP(Pcap){};

TEST(Pcap, ReadsLittleEndianMicrosecondFile) {
  std::string f = pcap_header(false, false);
  f += pcap_record(false, 1700000000, 250000, socketcan(0x101, {1, 2, 3}));
  f += pcap_record(false, 1700000001, 5, socketcan(0x80000000u | 0x1ABCDEF0u, {9}));
  IssueLog issues;
  const auto r = read_all(f, issues);
  STRCMP_EQUAL("pcap", r.format.c_str());
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(2u, r.frames.size());
  CHECK_EQUAL(1700000000250000000LL, r.frames[0].time_ns);
  CHECK_EQUAL(0x101u, r.frames[0].id);
  CHECK_EQUAL(3, r.frames[0].len);
  CHECK_EQUAL(3, r.frames[0].data[2]);
  CHECK(r.frames[1].extended);
  CHECK_EQUAL(0x1ABCDEF0u, r.frames[1].id);
  CHECK_EQUAL(1700000001000005000LL, r.frames[1].time_ns);
  CHECK_EQUAL(2u, r.frames[1].record);
}

TEST(Pcap, ReadsBigEndianNanosecondFile) {
  std::string f = pcap_header(true, true);
  f += pcap_record(true, 10, 123456789, socketcan(0x7FF, {0xAA, 0xBB}));
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(10123456789LL, r.frames[0].time_ns);
  CHECK_EQUAL(0x7FFu, r.frames[0].id);
  CHECK_EQUAL(0xBB, r.frames[0].data[1]);
}

TEST(Pcap, DecodesRemoteErrorAndFdFrames) {
  std::string f = pcap_header(false, false);
  f += pcap_record(false, 1, 0, socketcan(0x40000000u | 0x123u, {}));
  f += pcap_record(false, 2, 0, socketcan(0x20000000u | 0x40u, {0, 0, 0, 0, 0, 0, 0, 0}));
  std::string fd;
  put32(fd, 0x124, true);
  fd += static_cast<char>(12);
  fd += static_cast<char>(0x05);  // FDF | BRS
  fd += std::string(2, '\0');
  for (int i = 0; i < 64; ++i) fd += static_cast<char>(i);
  f += pcap_record(false, 3, 0, fd);
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(3u, r.frames.size());
  CHECK(r.frames[0].kind == FrameKind::kRemote);
  CHECK(r.frames[1].kind == FrameKind::kError);
  CHECK_EQUAL(error_class::kBusOff, r.frames[1].id);
  CHECK(r.frames[2].fd);
  CHECK_EQUAL(1, r.frames[2].fd_flags);
  CHECK_EQUAL(12, r.frames[2].len);
  CHECK_EQUAL(11, r.frames[2].data[11]);
}

TEST(Pcap, ReportsWhereATruncatedFileEnds) {
  std::string f = pcap_header(false, false);
  f += pcap_record(false, 1, 0, socketcan(0x101, {1}));
  const std::size_t second = f.size();
  f += pcap_record(false, 2, 0, socketcan(0x102, {2}));
  f.resize(f.size() - 5);
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kTruncated));
  CHECK_EQUAL(second, issues.kept()[0].where);
  CHECK(issues.kept()[0].message.find("record 2") != std::string::npos);
  CHECK(issues.kept()[0].message.find(std::to_string(f.size())) != std::string::npos);
}

TEST(Pcap, ReportsAFileEndingInsideARecordHeader) {
  std::string f = pcap_header(false, false) + pcap_record(false, 1, 0, socketcan(0x101, {1})) + "\x01\x02\x03";
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kTruncated));
}

TEST(Pcap, ReportsATruncatedFileHeader) {
  IssueLog issues;
  const auto r = read_all(pcap_header(false, false).substr(0, 10), issues);
  CHECK_EQUAL(0u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kTruncated));
}

TEST(Pcap, RefusesOtherLinkTypes) {
  IssueLog issues;
  const auto r = read_all(pcap_header(false, false, 1) + pcap_record(false, 1, 0, std::string(60, 'x')), issues);
  CHECK_EQUAL(0u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kUnsupportedLink));
}

TEST(Pcap, AnImpossibleRecordLengthStopsTheFileAsCorrupt) {
  std::string f = pcap_header(false, false) + pcap_record(false, 1, 0, socketcan(0x101, {1}));
  put32(f, 1, false);
  put32(f, 0, false);
  put32(f, 0x7FFFFFFF, false);
  put32(f, 16, false);
  f += socketcan(0x102, {});
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kCorruptRecord));
}

TEST(Pcap, ABadRecordIsSkippedAndTheNextOneRead) {
  std::string f = pcap_header(false, false);
  f += pcap_record(false, 1, 0, std::string("\x00\x00\x01\x01", 4));  // shorter than the header
  f += pcap_record(false, 2, 0, socketcan(0x102, {2}));
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(0x102u, r.frames[0].id);
  CHECK_EQUAL(1u, issues.count(IssueKind::kMalformed));
}

namespace {
std::vector<CaptureFrame> read_with(const std::string& bytes, IssueLog& issues, SocketCanIdOrder order,
                                    std::vector<std::string>* notes = nullptr) {
  TempFile f(bytes);
  ReadOptions o;
  o.id_order = order;
  auto src = open_capture(f.path(), 0, issues, o);
  std::vector<CaptureFrame> out;
  CaptureFrame fr;
  while (src->next(fr)) out.push_back(fr);
  if (notes != nullptr) *notes = src->notes();
  return out;
}
bool mentions(const std::vector<std::string>& notes, const std::string& what) {
  for (const auto& n : notes) {
    if (n.find(what) != std::string::npos) return true;
  }
  return false;
}
// A little-endian pcap of 100 frames of our protocol's ids and a J1939 one, the id word in `little` order.
std::string mixed_bus(bool little) {
  const std::uint32_t ids[] = {0x081, 0x181, 0x281, 0x0A1, 0x701, 0x80000000u | 0x18FEF100u, 0x1B1};
  std::string f = pcap_header(false, false);
  for (std::uint32_t i = 0; i < 100; ++i) {
    const std::uint32_t w = ids[i % 7];
    const std::vector<std::uint8_t> d = {static_cast<std::uint8_t>(i), 2, 3};
    f += pcap_record(false, 1700000000 + i, 0, little ? socketcan_le(w, d) : socketcan(w, d));
  }
  return f;
}
}  // namespace

TEST(Pcap, DetectsIdsWrittenInHostByteOrder) {
  IssueLog issues;
  std::vector<std::string> notes;
  const auto frames = read_with(mixed_bus(true), issues, SocketCanIdOrder::kAuto, &notes);
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(100u, frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CHECK(frames[i].kind == FrameKind::kData);
    CHECK_EQUAL(i, frames[i].data[0]);  // in file order across the frames held for the detection
    CHECK_EQUAL(i + 1, frames[i].record);
  }
  CHECK_EQUAL(0x181u, frames[1].id);
  CHECK(frames[5].extended);
  CHECK_EQUAL(0x18FEF100u, frames[5].id);
  CHECK(mentions(notes, "host"));
}

TEST(Pcap, KeepsNetworkOrderWhenTheFileUsesIt) {
  IssueLog issues;
  std::vector<std::string> notes;
  const auto frames = read_with(mixed_bus(false), issues, SocketCanIdOrder::kAuto, &notes);
  CHECK_EQUAL(100u, frames.size());
  CHECK_EQUAL(0x181u, frames[1].id);
  CHECK_EQUAL(0x18FEF100u, frames[5].id);
  CHECK(mentions(notes, "network byte order (detected"));
}

TEST(Pcap, ABigEndianFileHasOneOrderAndKeepsItsFramesInOrder) {
  std::string f = pcap_header(true, false);
  for (std::uint32_t i = 0; i < 200; ++i) f += pcap_record(true, 10 + i, 0, socketcan(0x100 + i, {static_cast<std::uint8_t>(i)}));
  IssueLog issues;
  std::vector<std::string> notes;
  const auto frames = read_with(f, issues, SocketCanIdOrder::kAuto, &notes);
  CHECK_EQUAL(200u, frames.size());
  for (std::uint32_t i = 0; i < 200; ++i) CHECK_EQUAL(0x100 + i, frames[i].id);
  CHECK(mentions(notes, "big-endian: both orders agree"));
}

TEST(Pcap, AForcedIdOrderIsObeyed) {
  IssueLog issues;
  const auto frames = read_with(mixed_bus(true), issues, SocketCanIdOrder::kNetwork);
  // 0x181 written little-endian (81 01 00 00) read big-endian is 0x81010000: extended 0x01010000.
  CHECK(frames[1].extended);
  CHECK_EQUAL(0x01010000u, frames[1].id);
  const auto host = read_with(mixed_bus(true), issues, SocketCanIdOrder::kHost);
  CHECK_EQUAL(0x181u, host[1].id);
}

TEST(Pcap, ABadRecordAmongTheHeldFramesIsReportedInItsPlace) {
  std::string f = pcap_header(false, false);
  f += pcap_record(false, 1, 0, socketcan_le(0x101, {1}));
  f += pcap_record(false, 2, 0, std::string(5, '\0'));  // shorter than the SocketCAN header
  f += pcap_record(false, 3, 0, socketcan_le(0x102, {2}));
  IssueLog issues;
  const auto frames = read_with(f, issues, SocketCanIdOrder::kAuto);
  CHECK_EQUAL(2u, frames.size());
  CHECK_EQUAL(0x102u, frames[1].id);
  CHECK_EQUAL(1u, issues.count(IssueKind::kMalformed));
  CHECK(issues.kept()[0].message.find("record 2") != std::string::npos);
}

TEST(Pcap, ReadsLinuxCookedCaptureOfCanAndCanFd) {
  std::string f = pcap_header(false, false, 113);
  f += pcap_record(false, 10, 0, sll_header(0, 0x000C) + socketcan_le(0x181, {1, 2}));
  f += pcap_record(false, 11, 0, sll_header(0, 0x0800) + std::string(20, 'x'));  // an IPv4 packet
  std::string fd = socketcan_le(0x80000000u | 0x123456u, std::vector<std::uint8_t>(12, 7), 0x01);
  fd += std::string(72 - fd.size(), '\0');
  f += pcap_record(false, 12, 0, sll_header(4, 0x000D) + fd);
  IssueLog issues;
  std::vector<std::string> notes;
  const auto frames = read_with(f, issues, SocketCanIdOrder::kAuto, &notes);
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(2u, frames.size());
  CHECK_EQUAL(0x181u, frames[0].id);
  CHECK(frames[0].direction == Direction::kReceived);
  CHECK_FALSE(frames[0].fd);
  CHECK(frames[1].fd);
  CHECK(frames[1].extended);
  CHECK_EQUAL(0x123456u, frames[1].id);
  CHECK_EQUAL(12u, frames[1].len);
  CHECK_EQUAL(1, frames[1].fd_flags);
  CHECK(frames[1].direction == Direction::kTransmitted);
  CHECK(mentions(notes, "1 packets of other protocols"));
  CHECK(mentions(notes, "LINUX_SLL"));
}

TEST(Pcap, ReadsLinuxCookedV2CaptureInNetworkOrder) {
  std::string f = pcap_header(true, true, 276);
  f += pcap_record(true, 10, 5, sll2_header(0, 0x000C) + socketcan(0x7FF, {0xAA}));
  f += pcap_record(true, 10, 6, sll2_header(4, 0x000C) + socketcan(0x80000000u | 0x1FFFFFFFu, {}));
  IssueLog issues;
  const auto frames = read_with(f, issues, SocketCanIdOrder::kAuto);
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(2u, frames.size());
  CHECK_EQUAL(0x7FFu, frames[0].id);
  CHECK_EQUAL(0x1FFFFFFFu, frames[1].id);
  CHECK(frames[1].direction == Direction::kTransmitted);
  CHECK_EQUAL(10000000006LL, frames[1].time_ns);
}

TEST(Pcap, ACookedRecordShorterThanItsHeaderIsMalformed) {
  std::string f = pcap_header(false, false, 113);
  f += pcap_record(false, 10, 0, std::string(10, '\0'));
  f += pcap_record(false, 11, 0, sll_header(0, 0x000C) + socketcan_le(0x181, {1}));
  IssueLog issues;
  const auto frames = read_with(f, issues, SocketCanIdOrder::kAuto);
  CHECK_EQUAL(1u, frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kMalformed));
}

TEST(Pcap, ReadsTsharksExportedPduRecords) {
  // tshark -r x.log -w x.pcap writes LINKTYPE_WIRESHARK_UPPER_PDU with "can-hostendian".
  std::string rec;
  put16(rec, 12, true);
  put16(rec, 16, true);
  rec += std::string("can-hostendian\0\0", 16);
  put16(rec, 0, true);
  put16(rec, 0, true);
  put32(rec, 0x1A1, false);
  rec += std::string("\x02\x00\x00\x00\x02\xFC\x00\x00\x00\x00\x00\x00", 12);
  IssueLog issues;
  const auto r = read_all(pcap_header(false, false, 252) + pcap_record(false, 5, 0, rec), issues);
  CHECK_EQUAL(0u, issues.total());
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(0x1A1u, r.frames[0].id);
  CHECK_EQUAL(2, r.frames[0].len);
  CHECK_EQUAL(0xFC, r.frames[0].data[1]);
}

// ---------------------------------------------------------------------------------------------
namespace {
std::string block(std::uint32_t type, const std::string& body, bool big) {
  std::string b;
  std::string padded = body;
  while (padded.size() % 4) padded += '\0';
  put32(b, type, big);
  put32(b, static_cast<std::uint32_t>(padded.size() + 12), big);
  b += padded;
  put32(b, static_cast<std::uint32_t>(padded.size() + 12), big);
  return b;
}
std::string shb(bool big) {
  std::string body;
  put32(body, 0x1A2B3C4D, big);
  put16(body, 1, big);
  put16(body, 0, big);
  put32(body, 0xFFFFFFFF, big);
  put32(body, 0xFFFFFFFF, big);
  return block(0x0A0D0D0A, body, big);
}
std::string idb(bool big, std::uint16_t link, int tsresol = -1) {
  std::string body;
  put16(body, link, big);
  put16(body, 0, big);
  put32(body, 0, big);
  if (tsresol >= 0) {
    put16(body, 9, big);
    put16(body, 1, big);
    body += static_cast<char>(tsresol);
    body += std::string(3, '\0');
  }
  put16(body, 2, big);
  put16(body, 4, big);
  body += "can7";
  put16(body, 0, big);
  put16(body, 0, big);
  return block(1, body, big);
}
std::string epb(bool big, std::uint32_t iface, std::uint64_t ts, const std::string& pkt) {
  std::string body;
  put32(body, iface, big);
  put32(body, static_cast<std::uint32_t>(ts >> 32), big);
  put32(body, static_cast<std::uint32_t>(ts), big);
  put32(body, static_cast<std::uint32_t>(pkt.size()), big);
  put32(body, static_cast<std::uint32_t>(pkt.size()), big);
  return block(6, body + pkt, big);
}
}  // namespace

TEST_GROUP(Pcapng){};

TEST(Pcapng, ReadsBothByteOrdersAndInterfaceNames) {
  for (bool big : {false, true}) {
    const std::string f = shb(big) + idb(big, 227) + epb(big, 0, 1700000000123456ull, socketcan(0x191, {1, 2}));
    IssueLog issues;
    const auto r = read_all(f, issues);
    STRCMP_EQUAL("pcapng", r.format.c_str());
    CHECK_EQUAL(0u, issues.total());
    CHECK_EQUAL(1u, r.frames.size());
    CHECK_EQUAL(0x191u, r.frames[0].id);
    CHECK_EQUAL(1700000000123456000LL, r.frames[0].time_ns);
  }
}

TEST(Pcapng, HonoursTheTimestampResolution) {
  const std::string f = shb(false) + idb(false, 227, 9) + epb(false, 0, 1700000000123456789ull, socketcan(0x101, {})) +
                        idb(false, 227, 0x80 | 10) + epb(false, 1, 2048, socketcan(0x102, {}));
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(2u, r.frames.size());
  CHECK_EQUAL(1700000000123456789LL, r.frames[0].time_ns);
  CHECK_EQUAL(2000000000LL, r.frames[1].time_ns);  // 2048 / 2^10 s
  CHECK_EQUAL(1u, issues.count(IssueKind::kTimeBackwards));
}

TEST(Pcapng, SkipsPacketsOfNonCanInterfacesReportingOnce) {
  const std::string f = shb(false) + idb(false, 1) + idb(false, 227) + epb(false, 0, 1, std::string(20, 'x')) +
                        epb(false, 0, 2, std::string(20, 'x')) + epb(false, 1, 3, socketcan(0x101, {7}));
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(7, r.frames[0].data[0]);
  CHECK_EQUAL(1u, issues.count(IssueKind::kUnsupportedLink));
}

TEST(Pcapng, ReportsWhereATruncatedBlockStarts) {
  std::string f = shb(false) + idb(false, 227) + epb(false, 0, 1, socketcan(0x101, {}));
  const std::size_t at = f.size();
  f += epb(false, 0, 2, socketcan(0x102, {}));
  f.resize(f.size() - 6);
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(1u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kTruncated));
  CHECK_EQUAL(at, issues.kept()[0].where);
}

TEST(Pcapng, APacketForAnUndeclaredInterfaceIsReported) {
  const std::string f = shb(false) + idb(false, 227) + epb(false, 3, 1, socketcan(0x101, {}));
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(0u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kMalformed));
}

TEST(Pcapng, ABadBlockLengthStopsTheFileAsCorrupt) {
  std::string f = shb(false) + idb(false, 227);
  put32(f, 6, false);
  put32(f, 13, false);  // not a multiple of 4
  f += std::string(8, '\0');
  IssueLog issues;
  const auto r = read_all(f, issues);
  CHECK_EQUAL(0u, r.frames.size());
  CHECK_EQUAL(1u, issues.count(IssueKind::kCorruptRecord));
}

TEST_GROUP(MergedCapture){};

TEST(MergedCapture, MergesFilesInTimeOrderWithTiesToTheFirstFile) {
  TempFile a("(1.0) can0 101#01\n(3.0) can0 101#03\n(5.0) can0 101#05\n");
  TempFile b("(2.0) can1 102#02\n(3.0) can1 102#33\n(9.0) can1 102#09\n");
  IssueLog issues;
  MergedCapture m;
  m.add(open_capture(a.path(), 0, issues), a.path());
  m.add(open_capture(b.path(), 1, issues), b.path());
  std::vector<std::uint8_t> order;
  std::vector<std::uint16_t> sources;
  CaptureFrame f;
  while (m.next(f)) {
    order.push_back(f.data[0]);
    sources.push_back(f.source);
  }
  const std::vector<std::uint8_t> want = {1, 2, 3, 0x33, 5, 9};
  CHECK(order == want);
  CHECK_EQUAL(0, sources[2]);
  CHECK_EQUAL(1, sources[3]);
  CHECK_EQUAL(0u, issues.total());
}
