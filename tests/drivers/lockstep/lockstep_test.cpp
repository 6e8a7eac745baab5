#include <cstring>
#include <string>
#include <vector>

#include "core/crc.hpp"
#include "lockstep/lockstep.hpp"
#include "platform/ram_flash.hpp"
#include "slcan/slcan.hpp"
#include "drivers/slcan/fake_serial_port.hpp"

#include "CppUTest/TestHarness.h"

using namespace ftskill;
using namespace ftskill::lockstep;

namespace {

std::string tick_line(std::uint64_t t) {
  char buf[32];
  return std::string(buf, encode_tick(t, buf, sizeof buf));
}

std::string sample_line(const RawGaugeSample& s) {
  char buf[kMaxLine + 1];
  return std::string(buf, encode_sample(s, buf, sizeof buf));
}

RawGaugeSample sample(std::uint32_t seq, std::int32_t first, std::uint8_t channels = 6) {
  RawGaugeSample s;
  s.sequence = seq;
  s.channels = channels;
  for (std::uint8_t c = 0; c < channels; ++c) s.counts[c] = first + c;
  return s;
}

// Polls until an event or until the link has nothing left to read (one poll reads at most
// kMaxBytesPerPoll bytes).
LockstepLink::Event poll_all(LockstepLink& link, const test::FakeSerialPort& port) {
  for (int i = 0; i < 100; ++i) {
    const LockstepLink::Event e = link.poll();
    if (e != LockstepLink::Event::kNone || port.incoming.empty()) return e;
  }
  return LockstepLink::Event::kNone;
}

std::string short_line(const RawGaugeSample& s, std::uint32_t previous_sequence) {
  char buf[kMaxLine + 1];
  return std::string(buf, encode_short_sample(s, previous_sequence, buf, sizeof buf));
}

RawGaugeSample sample_of(std::uint32_t seq, std::int32_t c0, std::int32_t c1, std::int32_t c2, std::int32_t c3,
                         std::int32_t c4, std::int32_t c5) {
  RawGaugeSample s = sample(seq, 0);
  const std::int32_t counts[] = {c0, c1, c2, c3, c4, c5};
  for (int c = 0; c < 6; ++c) s.counts[c] = counts[c];
  return s;
}

void check_same_sample(const RawGaugeSample& want, const RawGaugeSample& got) {
  CHECK_EQUAL(want.channels, got.channels);
  CHECK_EQUAL(want.sequence, got.sequence);
  CHECK_EQUAL(want.device_status, got.device_status);
  CHECK_EQUAL(want.timestamp_us, got.timestamp_us);
  for (std::uint8_t c = 0; c < RawGaugeSample::kMaxChannels; ++c) CHECK_EQUAL(want.counts[c], got.counts[c]);
}

std::string error_line(LockstepError e) {
  char buf[8];
  return std::string(buf, encode_error(e, buf, sizeof buf));
}

}  // namespace

// ---- codec --------------------------------------------------------------------------------------

TEST_GROUP(LockstepCodec){};

TEST(LockstepCodec, WritesEveryRecordAsTheHeaderSpellsIt) {
  STRCMP_EQUAL("@00000000000F4240\r", tick_line(1000000).c_str());
  RawGaugeSample s = sample(0x1234ABCD, 0, 2);
  s.counts[0] = -1;
  s.counts[1] = 0x7FFFFFFF;
  s.device_status = 0x0500;
  STRCMP_EQUAL("G1234ABCD05002FFFFFFFF7FFFFFFF\r", sample_line(s).c_str());
  char buf[kMaxLine + 1];
  STRCMP_EQUAL("K01ABCDEF01\r", std::string(buf, encode_cell("01ABCDEF01", 10, buf, sizeof buf)).c_str());
  STRCMP_EQUAL("X\r", std::string(buf, encode_end(buf, sizeof buf)).c_str());
  STRCMP_EQUAL("E03\r", error_line(LockstepError::kClockBackwards).c_str());
}

TEST(LockstepCodec, EncodersWriteNothingIntoASmallBufferOrForAnInvalidSample) {
  char buf[kMaxLine + 1];
  CHECK_EQUAL(0u, encode_tick(1, buf, 17));
  CHECK_EQUAL(0u, encode_sample(sample(1, 0, 6), buf, 14 + 48));  // needs 14 + 48 + 1
  CHECK_EQUAL(0u, encode_sample(sample(1, 0, 0), buf, sizeof buf));
  RawGaugeSample nine = sample(1, 0, 8);
  nine.channels = 9;
  CHECK_EQUAL(0u, encode_sample(nine, buf, sizeof buf));
  CHECK_EQUAL(0u, encode_cell("AB", 2, buf, 3));
  char big[kMaxLine + 8];
  std::memset(big, '0', sizeof big);
  CHECK_EQUAL(0u, encode_cell(big, kMaxLine, buf, sizeof big));  // "K" + text would exceed kMaxLine
  CHECK_EQUAL(0u, encode_end(buf, 1));
  CHECK_EQUAL(0u, encode_error(LockstepError::kMalformed, buf, 3));
}

TEST(LockstepCodec, TickRoundTripsOverTheWhole64BitRange) {
  const std::uint64_t times[] = {0, 1, 999, 1000000, 0x0123456789ABCDEFull, ~0ull};
  for (std::uint64_t t : times) {
    const std::string line = tick_line(t);
    std::uint64_t back = 1234;
    CHECK_TRUE(decode_tick(line.data(), line.size() - 1, back));
    CHECK_EQUAL(t, back);
  }
  std::uint64_t lower = 0;
  CHECK_TRUE(decode_tick("@00000000000f4240", 17, lower));
  CHECK_EQUAL(1000000u, lower);
}

TEST(LockstepCodec, SampleRoundTripsNegativeCountsForEveryChannelCountUpToEight) {
  for (std::uint8_t n = 1; n <= RawGaugeSample::kMaxChannels; ++n) {
    RawGaugeSample s = sample(0xFFFFFFF0u + n, -8388608, n);  // the 24-bit ADC's most negative count
    s.counts[n - 1] = INT32_MIN;
    s.device_status = 0xFFFF;
    const std::string line = sample_line(s);
    CHECK_EQUAL(14u + 8u * n + 1u, line.size());
    RawGaugeSample back;
    back.timestamp_us = 77;
    CHECK_TRUE(decode_sample(line.data(), line.size() - 1, back));
    CHECK_EQUAL(n, back.channels);
    CHECK_EQUAL(s.sequence, back.sequence);
    CHECK_EQUAL(0xFFFF, back.device_status);
    CHECK_EQUAL(0u, back.timestamp_us);
    for (std::uint8_t c = 0; c < n; ++c) CHECK_EQUAL(s.counts[c], back.counts[c]);
    for (std::uint8_t c = n; c < RawGaugeSample::kMaxChannels; ++c) CHECK_EQUAL(0, back.counts[c]);
  }
}

TEST(LockstepCodec, DecodersRefuseOtherRecordsBadHexAndWrongLengths) {
  std::uint64_t t = 5;
  CHECK_FALSE(decode_tick("@0000000000000001", 16, t));      // short
  CHECK_FALSE(decode_tick("@00000000000000010", 18, t));     // long
  CHECK_FALSE(decode_tick("@000000000000000G", 17, t));      // bad hex
  CHECK_FALSE(decode_tick("X0000000000000001", 17, t));      // another record
  CHECK_EQUAL(5u, t);
  RawGaugeSample s;
  s.sequence = 9;
  CHECK_FALSE(decode_sample("G000000010000100000001", 21, s));   // short of its one count
  CHECK_FALSE(decode_sample("G0000000100001000000012", 23, s));  // one digit too many
  CHECK_FALSE(decode_sample("G00000001000090000000100000001", 30, s));  // 9 channels
  CHECK_FALSE(decode_sample("G0000000100000", 14, s));                  // 0 channels
  CHECK_FALSE(decode_sample("G0000000100001x0000001", 22, s));          // bad hex in a count
  CHECK_EQUAL(9u, s.sequence);
  CHECK_TRUE(decode_sample("G000000010000100000001", 22, s));
  CHECK_EQUAL(1u, s.sequence);
}

TEST(LockstepCodec, ShortSampleSpellsEachCountInFourCharactersOfSixBitsMostSignificantFirst) {
  // 0 -> "0000", 1 -> "0001", -1 -> "oooo", 2^23 - 1 -> "Oooo", -2^23 -> "P000", 0x123456 -> "4SAF"
  const RawGaugeSample s = sample_of(42, 0, 1, -1, kShortCountMax, kShortCountMin, 0x123456);
  const std::string line = short_line(s, 41);
  STRCMP_EQUAL("g00000001ooooOoooP0004SAF\r", line.c_str());
  CHECK_EQUAL(kShortSampleLine, line.size());
  CHECK_EQUAL(26u, kShortSampleLine);
}

TEST(LockstepCodec, ShortSampleRoundTripsTheWhole24BitRangeAndTakesTheNextSequence) {
  const std::int32_t counts[] = {kShortCountMin, kShortCountMin + 1, -65536, -1, 0, 1, 4095, 0x5A5A5A,
                                 kShortCountMax - 1, kShortCountMax};
  const std::uint32_t previous[] = {0, 41, 0x7FFFFFFFu, 0xFFFFFFFFu};  // the last wraps to 0
  for (std::uint32_t prev : previous) {
    for (std::int32_t v : counts) {
      const RawGaugeSample s = sample_of(prev + 1u, v, -v - 1, v / 2, v, 7, -v - 1);
      const std::string line = short_line(s, prev);
      CHECK_EQUAL(kShortSampleLine, line.size());
      for (std::size_t i = 1; i + 1 < line.size(); ++i) CHECK_TRUE(line[i] >= '0' && line[i] <= 'o');
      RawGaugeSample back;
      back.timestamp_us = 77;
      back.counts[7] = 5;
      CHECK_TRUE(decode_short_sample(line.data(), line.size() - 1, prev, back));
      check_same_sample(s, back);
    }
  }
  RawGaugeSample wrapped;
  CHECK_TRUE(decode_short_sample("g000000000000000000000000", 25, 0xFFFFFFFFu, wrapped));
  CHECK_EQUAL(0u, wrapped.sequence);
}

TEST(LockstepCodec, ShortSampleIsNotWrittenWhenTheSampleNeedsTheLongForm) {
  char buf[kMaxLine + 1];
  const RawGaugeSample fits = sample_of(8, kShortCountMin, kShortCountMax, 0, 0, 0, 0);
  CHECK_EQUAL(kShortSampleLine, encode_short_sample(fits, 7, buf, sizeof buf));
  CHECK_EQUAL(0u, encode_short_sample(fits, 7, buf, kShortSampleLine - 1));  // buffer too small
  CHECK_EQUAL(0u, encode_short_sample(fits, 7, nullptr, sizeof buf));
  CHECK_EQUAL(0u, encode_short_sample(fits, 8, buf, sizeof buf));  // the same sequence again
  CHECK_EQUAL(0u, encode_short_sample(fits, 6, buf, sizeof buf));  // a sample lost in between
  RawGaugeSample over = fits;
  over.counts[5] = kShortCountMax + 1;  // 2^23 needs 25 bits
  CHECK_EQUAL(0u, encode_short_sample(over, 7, buf, sizeof buf));
  RawGaugeSample under = fits;
  under.counts[0] = kShortCountMin - 1;
  CHECK_EQUAL(0u, encode_short_sample(under, 7, buf, sizeof buf));
  RawGaugeSample status = fits;
  status.device_status = 0x0001;
  CHECK_EQUAL(0u, encode_short_sample(status, 7, buf, sizeof buf));
  for (std::uint8_t n : {std::uint8_t{1}, std::uint8_t{5}, std::uint8_t{7}, std::uint8_t{8}}) {
    CHECK_EQUAL(0u, encode_short_sample(sample(8, 0, n), 7, buf, sizeof buf));
  }
}

TEST(LockstepCodec, ShortDecodersRefuseOtherRecordsCharactersOutsideTheAlphabetAndWrongLengths) {
  RawGaugeSample s;
  s.sequence = 9;
  CHECK_FALSE(decode_short_sample("g00000000000000000000000", 24, 0, s));    // one character short
  CHECK_FALSE(decode_short_sample("g0000000000000000000000000", 26, 0, s));  // one too many
  CHECK_FALSE(decode_short_sample("g00000000000/000000000000", 25, 0, s));   // 0x2F, below '0'
  CHECK_FALSE(decode_short_sample("g00000000000p000000000000", 25, 0, s));   // 0x70, above 'o'
  CHECK_FALSE(decode_short_sample("G000000000000000000000000", 25, 0, s));   // another record
  CHECK_EQUAL(9u, s.sequence);
  char buf[4];
  STRCMP_EQUAL("+\r", std::string(buf, encode_next_tick(buf, sizeof buf)).c_str());
  CHECK_EQUAL(0u, encode_next_tick(buf, 1));
  CHECK_TRUE(decode_next_tick("+", 1));
  CHECK_FALSE(decode_next_tick("++", 2));
  CHECK_FALSE(decode_next_tick("+0", 2));
  CHECK_FALSE(decode_next_tick("@", 1));
}

// ---- link ---------------------------------------------------------------------------------------

TEST_GROUP(LockstepLink) {
  // The board's end of the serial link: `incoming` is what the host sent, `written` the answers.
  test::FakeSerialPort port;
  LockstepLink link{port};
};

TEST(LockstepLink, ATickMovesTheClockAndMakesItsSamplesVisibleOnlyThen) {
  port.incoming = sample_line(sample(1, 10)) + sample_line(sample(2, 20));
  CHECK(LockstepLink::Event::kNone == link.poll());
  CHECK_FALSE(link.front_end().data_ready());
  CHECK_EQUAL(2u, link.counters().samples);

  port.incoming = tick_line(1000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK_EQUAL(1000u, link.clock().now_us());
  CHECK_TRUE(link.front_end().data_ready());
  RawGaugeSample s;
  CHECK(Status::kOk == link.front_end().read(s));
  CHECK_EQUAL(1u, s.sequence);
  CHECK_EQUAL(1000u, s.timestamp_us);
  CHECK_EQUAL(10, s.counts[0]);
  CHECK(Status::kOk == link.front_end().read(s));
  CHECK_EQUAL(2u, s.sequence);
  CHECK_EQUAL(25, s.counts[5]);
  CHECK(Status::kEmpty == link.front_end().read(s));
  CHECK_FALSE(link.front_end().data_ready());
  CHECK_EQUAL(1u, link.counters().ticks);
}

TEST(LockstepLink, FramesReachTheCanPortAtTheTickAndTheSlcanBusStampsThemWithItsTime) {
  slcan::SlcanBus can(link.can_port(), link.clock());
  CHECK(Status::kOk == can.open(500000));
  STRCMP_EQUAL("C\rS6\rO\r", port.written.c_str());

  port.incoming = tick_line(1000) + "t70F1AA\r";
  CHECK(LockstepLink::Event::kTick == link.poll());
  CanRxFrame rx;
  CHECK_FALSE(can.receive(rx));  // the frame belongs to the next tick
  CHECK(LockstepLink::Event::kNone == link.poll());
  CHECK_FALSE(can.receive(rx));

  port.incoming = tick_line(2000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK_TRUE(can.receive(rx));
  CHECK_EQUAL(0x70Fu, rx.frame.id);
  CHECK_EQUAL(1, rx.frame.dlc);
  CHECK_EQUAL(0xAA, rx.frame.data[0]);
  CHECK_EQUAL(2000u, rx.timestamp_us);
  CHECK_EQUAL(1u, link.counters().frame_lines);
}

TEST(LockstepLink, AdapterRepliesReachTheSlcanBusLikeFrames) {
  slcan::SlcanBus can(link.can_port(), link.clock());
  port.incoming = std::string("\r") + "z\r" + "Z\r" + "\a" + tick_line(1);
  CHECK(LockstepLink::Event::kTick == link.poll());
  can.service();
  CHECK_EQUAL(1u, can.slcan_counters().ok_replies);
  CHECK_EQUAL(2u, can.slcan_counters().tx_acks);
  CHECK_EQUAL(1u, can.slcan_counters().error_replies);
  CHECK_EQUAL(4u, link.counters().frame_lines);
  CHECK_EQUAL(0u, link.counters().errors);
}

TEST(LockstepLink, PollStopsAfterATickAndLeavesTheNextTicksBytesUnread) {
  const std::string later = sample_line(sample(7, 0)) + tick_line(2000);
  port.incoming = tick_line(1000) + later;
  CHECK(LockstepLink::Event::kTick == link.poll());
  STRCMP_EQUAL(later.c_str(), port.incoming.c_str());
  CHECK_FALSE(link.front_end().data_ready());
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK_EQUAL(2000u, link.clock().now_us());
  CHECK_TRUE(link.front_end().data_ready());
}

TEST(LockstepLink, PollStopsAfterACellAndAfterTheEnd) {
  port.incoming = "K01000003E8\r" + tick_line(5) + "X\r";
  CHECK(LockstepLink::Event::kCell == link.poll());
  CHECK_EQUAL(10u, link.cell_length());
  CHECK_EQUAL(0, std::memcmp("01000003E8", link.cell_text(), 10));
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK(LockstepLink::Event::kEnd == link.poll());
  CHECK(LockstepLink::Event::kNone == link.poll());
}

TEST(LockstepLink, AcceptsCrLfAndLowerCaseHex) {
  port.incoming = "@00000000000003e8\r\n";
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK_EQUAL(1000u, link.clock().now_us());
  CHECK(LockstepLink::Event::kNone == link.poll());
  CHECK_EQUAL(0u, link.counters().errors);
}

TEST(LockstepLink, PollReadsAtMostItsBoundOfBytes) {
  std::string many;
  while (many.size() < 2 * kMaxBytesPerPoll) many += "z\r";
  port.incoming = many;
  CHECK(LockstepLink::Event::kNone == link.poll());
  CHECK_EQUAL(many.size() - kMaxBytesPerPoll, port.incoming.size());
}

TEST(LockstepLink, MalformedLinesAreAnsweredWithE01CountedAndDropped) {
  port.incoming = std::string("Q\r") + "@123\r" + "G00\r" + "t7FFX\r" + "zz\r" + "X1\r" + "abc\a" + tick_line(3);
  CHECK(LockstepLink::Event::kTick == link.poll());
  const std::string e = error_line(LockstepError::kMalformed);
  STRCMP_EQUAL((e + e + e + e + e + e + e).c_str(), port.written.c_str());
  CHECK_EQUAL(7u, link.counters().malformed);
  CHECK_EQUAL(7u, link.counters().errors);
  CHECK_EQUAL(0u, link.counters().frame_lines);
  CHECK_EQUAL(0u, link.counters().samples);
  CHECK_EQUAL(3u, link.clock().now_us());
}

TEST(LockstepLink, AnOverlongLineIsAnsweredOnceWithE02AndTheNextLineStillCounts) {
  port.incoming = std::string(kMaxLine + 40, '0') + "\r" + tick_line(9);
  CHECK(LockstepLink::Event::kTick == link.poll());
  STRCMP_EQUAL(error_line(LockstepError::kOverlong).c_str(), port.written.c_str());
  CHECK_EQUAL(1u, link.counters().overlong);
  CHECK_EQUAL(9u, link.clock().now_us());
}

TEST(LockstepLink, ALineOfExactlyMaxLineCharactersIsNotOverlong) {
  port.incoming = "K" + std::string(kMaxLine - 1, '0') + "\r";
  CHECK(LockstepLink::Event::kCell == link.poll());
  CHECK_EQUAL(kMaxLine - 1, link.cell_length());
  CHECK_EQUAL(0u, link.counters().overlong);
}

TEST(LockstepLink, ATickEarlierThanTheClockIsRefusedAndTheClockStays) {
  port.incoming = tick_line(5000) + tick_line(4999) + tick_line(5000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK(LockstepLink::Event::kTick == link.poll());  // 4999 refused, then 5000 again (allowed)
  STRCMP_EQUAL(error_line(LockstepError::kClockBackwards).c_str(), port.written.c_str());
  CHECK_EQUAL(1u, link.counters().clock_backwards);
  CHECK_EQUAL(2u, link.counters().ticks);
  CHECK_EQUAL(5000u, link.clock().now_us());
}

TEST(LockstepLink, SamplesBeyondTheQueueAreRefusedWithE05) {
  std::string in;
  for (std::uint32_t i = 0; i < kSampleQueue + 2; ++i) in += sample_line(sample(i, 0));
  port.incoming = in + tick_line(1);
  CHECK(LockstepLink::Event::kTick == poll_all(link, port));
  const std::string e = error_line(LockstepError::kSamplesFull);
  STRCMP_EQUAL((e + e).c_str(), port.written.c_str());
  CHECK_EQUAL(kSampleQueue, link.counters().samples);
  CHECK_EQUAL(2u, link.counters().samples_full);
  RawGaugeSample s;
  for (std::uint32_t i = 0; i < kSampleQueue; ++i) {
    CHECK(Status::kOk == link.front_end().read(s));
    CHECK_EQUAL(i, s.sequence);
  }
  CHECK(Status::kEmpty == link.front_end().read(s));
}

TEST(LockstepLink, UnreadSamplesStayAheadOfTheNextTicksAndCountAgainstTheQueue) {
  port.incoming = sample_line(sample(1, 0)) + tick_line(1000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  std::string in;
  for (std::uint32_t i = 2; i < kSampleQueue + 2; ++i) in += sample_line(sample(i, 0));
  port.incoming = in + tick_line(2000);
  CHECK(LockstepLink::Event::kTick == poll_all(link, port));
  CHECK_EQUAL(1u, link.counters().samples_full);  // 1 unread + 7 new fill the queue
  RawGaugeSample s;
  CHECK(Status::kOk == link.front_end().read(s));
  CHECK_EQUAL(1u, s.sequence);
  CHECK_EQUAL(1000u, s.timestamp_us);
  CHECK(Status::kOk == link.front_end().read(s));
  CHECK_EQUAL(2u, s.sequence);
  CHECK_EQUAL(2000u, s.timestamp_us);
}

TEST(LockstepLink, FrameBytesBeyondOneTicksBufferAreRefusedWithE04) {
  const std::string frame = "T1FFFFFFF81122334455667788\r";  // 27 bytes
  std::string in;
  const std::size_t fit = kFrameBytes / frame.size();
  for (std::size_t i = 0; i < fit + 1; ++i) in += frame;
  port.incoming = in;
  while (!port.incoming.empty()) CHECK(LockstepLink::Event::kNone == link.poll());
  STRCMP_EQUAL(error_line(LockstepError::kFramesFull).c_str(), port.written.c_str());
  CHECK_EQUAL(fit, link.counters().frame_lines);
  CHECK_EQUAL(1u, link.counters().frames_full);

  port.incoming = tick_line(1);
  CHECK(LockstepLink::Event::kTick == link.poll());
  std::uint8_t buf[kFrameBytes + 8];
  CHECK_EQUAL(fit * frame.size(), link.can_port().read(buf, sizeof buf));
}

TEST(LockstepLink, ACellAfterTheFirstTickIsRefusedWithE06) {
  port.incoming = tick_line(1) + "K00\r" + tick_line(2);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK(LockstepLink::Event::kTick == link.poll());
  STRCMP_EQUAL(error_line(LockstepError::kCellTooLate).c_str(), port.written.c_str());
  CHECK_EQUAL(1u, link.counters().errors);
}

TEST(LockstepLink, RefuseWritesTheErrorAndCountsIt) {
  link.refuse(LockstepError::kCellTooLate);
  STRCMP_EQUAL("E06\r", port.written.c_str());
  CHECK_EQUAL(1u, link.counters().errors);
}

TEST(LockstepLink, TheTickAnswerFollowsEverythingTheSlcanBusSentDuringTheTick) {
  slcan::SlcanBus can(link.can_port(), link.clock());
  CHECK(Status::kOk == can.open(500000));
  port.incoming = tick_line(0x2710);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CanFrame f;
  f.id = 0x701;
  f.dlc = 2;
  f.data[0] = 0x01;
  f.data[1] = 0x02;
  CHECK(CanSendResult::kSent == can.send(f));
  f.id = 0x181;
  CHECK(CanSendResult::kSent == can.send(f));
  can.service();
  CHECK(Status::kOk == link.answer_tick());
  STRCMP_EQUAL("C\rS6\rO\rt70120102\rt18120102\r@0000000000002710\r", port.written.c_str());
  port.written.clear();
  CHECK(Status::kOk == link.answer_end());
  STRCMP_EQUAL("X\r", port.written.c_str());
}

TEST(LockstepLink, ASlowLinkStillGetsWholeLinesAndAStuckOneReportsFull) {
  port.write_limit = 1;
  CHECK(Status::kOk == link.answer_tick());
  STRCMP_EQUAL("@0000000000000000\r", port.written.c_str());
  port.write_limit = 0;
  CHECK(Status::kFull == link.answer_tick());
  CHECK(Status::kFull == link.answer_end());
}

TEST(LockstepLink, AShortSampleFollowsTheSequenceOfTheLastAcceptedSample) {
  const RawGaugeSample first = sample_of(5, 100, -200, 300, -400, 500, -600);
  const RawGaugeSample second = sample_of(6, kShortCountMin, kShortCountMax, -1, 0, 1, 2);
  const RawGaugeSample third = sample_of(7, 1, 2, 3, 4, 5, 6);
  port.incoming = sample_line(first) + short_line(second, 5) + short_line(third, 6) + tick_line(1000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK_EQUAL(0u, link.counters().errors);
  CHECK_EQUAL(3u, link.counters().samples);
  RawGaugeSample s;
  for (const RawGaugeSample* want : {&first, &second, &third}) {
    CHECK(Status::kOk == link.front_end().read(s));
    RawGaugeSample stamped = *want;
    stamped.timestamp_us = 1000;
    check_same_sample(stamped, s);
  }
  // The board keeps the sequence across ticks.
  port.incoming = short_line(sample_of(8, 9, 9, 9, 9, 9, 9), 7) + tick_line(2000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK(Status::kOk == link.front_end().read(s));
  CHECK_EQUAL(8u, s.sequence);
  CHECK_EQUAL(9, s.counts[5]);
}

TEST(LockstepLink, AShortSampleBeforeAnyLongOneIsRefusedWithE01) {
  port.incoming = short_line(sample_of(1, 1, 2, 3, 4, 5, 6), 0) + tick_line(1000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  STRCMP_EQUAL(error_line(LockstepError::kMalformed).c_str(), port.written.c_str());
  CHECK_EQUAL(1u, link.counters().malformed);
  CHECK_EQUAL(0u, link.counters().samples);
  CHECK_FALSE(link.front_end().data_ready());
  // After a G the same line is accepted.
  port.written.clear();
  port.incoming = sample_line(sample(0, 0)) + short_line(sample_of(1, 1, 2, 3, 4, 5, 6), 0) + tick_line(2000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  STRCMP_EQUAL("", port.written.c_str());
  CHECK_EQUAL(2u, link.counters().samples);
}

TEST(LockstepLink, ARefusedSampleDoesNotMoveTheSequence) {
  std::string in;
  for (std::uint32_t i = 0; i < kSampleQueue; ++i) in += sample_line(sample(10 + i, 0));
  const std::uint32_t last = 10 + kSampleQueue - 1;
  in += short_line(sample_of(last + 1, 1, 1, 1, 1, 1, 1), last);  // the queue is full: E05
  port.incoming = in + tick_line(1000);
  CHECK(LockstepLink::Event::kTick == poll_all(link, port));
  CHECK_EQUAL(1u, link.counters().samples_full);
  RawGaugeSample s;
  while (ok(link.front_end().read(s))) {
  }
  port.incoming = short_line(sample_of(last + 1, 2, 2, 2, 2, 2, 2), last) + tick_line(2000);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK(Status::kOk == link.front_end().read(s));
  CHECK_EQUAL(last + 1, s.sequence);
  CHECK_EQUAL(2, s.counts[0]);
}

TEST(LockstepLink, APlusTickIsOneMillisecondAfterThePreviousTickAndIsAnsweredWithTheLongForm) {
  port.incoming = tick_line(5000) + "+\r" + sample_line(sample(3, 30)) + "+\r";
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK_EQUAL(6000u, link.clock().now_us());
  CHECK(Status::kOk == link.answer_tick());
  STRCMP_EQUAL("@0000000000001770\r", port.written.c_str());
  CHECK_FALSE(link.front_end().data_ready());
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK_EQUAL(7000u, link.clock().now_us());
  RawGaugeSample s;
  CHECK(Status::kOk == link.front_end().read(s));
  CHECK_EQUAL(7000u, s.timestamp_us);
  CHECK_EQUAL(3u, link.counters().ticks);
  CHECK_EQUAL(0u, link.counters().errors);
}

TEST(LockstepLink, APlusBeforeAnyTickIsRefusedWithE01AndTheClockStays) {
  port.incoming = "+\r" + std::string("+0\r") + tick_line(0) + "+\r";
  CHECK(LockstepLink::Event::kTick == link.poll());  // the two refused, then @0
  const std::string e = error_line(LockstepError::kMalformed);
  STRCMP_EQUAL((e + e).c_str(), port.written.c_str());
  CHECK_EQUAL(0u, link.clock().now_us());
  CHECK_EQUAL(1u, link.counters().ticks);
  CHECK(LockstepLink::Event::kTick == link.poll());  // + after @0: 1000
  CHECK_EQUAL(1000u, link.clock().now_us());
}

TEST(LockstepLink, APlusThatWouldPassTheLastTimeIsRefusedWithE01) {
  port.incoming = tick_line(~0ull - kTickStepUs + 1) + "+\r" + tick_line(~0ull);
  CHECK(LockstepLink::Event::kTick == link.poll());
  CHECK(LockstepLink::Event::kTick == link.poll());
  STRCMP_EQUAL(error_line(LockstepError::kMalformed).c_str(), port.written.c_str());
  CHECK_EQUAL(~0ull, link.clock().now_us());
}

TEST(LockstepLink, ShortAndLongLinesForTheSameSessionGiveTheSameSamplesAndTimes) {
  test::FakeSerialPort short_port;
  LockstepLink short_link{short_port};
  std::string long_in, short_in;
  long_in = short_in = sample_line(sample(100, -5));
  for (std::uint32_t i = 1; i <= 5; ++i) {
    const RawGaugeSample s = sample_of(100 + i, -8388608 + static_cast<std::int32_t>(i), 7, 0, -1,
                                       static_cast<std::int32_t>(i) * 1000, 8388607);
    long_in += sample_line(s) + tick_line(1000 * i);
    short_in += short_line(s, 99 + i) + (i == 1 ? tick_line(1000) : std::string("+\r"));
  }
  CHECK_TRUE(short_in.size() * 2 < long_in.size());
  port.incoming = long_in;
  short_port.incoming = short_in;
  for (int t = 0; t < 5; ++t) {
    CHECK(LockstepLink::Event::kTick == link.poll());
    CHECK(LockstepLink::Event::kTick == short_link.poll());
    CHECK_EQUAL(link.clock().now_us(), short_link.clock().now_us());
    RawGaugeSample a, b;
    while (ok(link.front_end().read(a))) {
      CHECK(Status::kOk == short_link.front_end().read(b));
      check_same_sample(a, b);
    }
    CHECK_FALSE(short_link.front_end().data_ready());
  }
  CHECK_EQUAL(0u, link.counters().errors + short_link.counters().errors);
}

// ---- flash transfers (F / f) --------------------------------------------------------------------

namespace {

std::vector<std::uint8_t> pattern_bytes(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + 37 * i);
  return v;
}

std::string flash_header_line(std::uint32_t offset, std::uint32_t length, std::uint32_t crc) {
  char buf[kMaxLine];
  return std::string(buf, encode_flash_header(offset, length, crc, buf, sizeof buf));
}

std::string flash_chunk_lines(const std::vector<std::uint8_t>& data) {
  std::string out;
  char buf[kMaxLine];
  for (std::size_t at = 0; at < data.size(); at += kFlashChunkBytes) {
    const std::size_t n = data.size() - at < kFlashChunkBytes ? data.size() - at : kFlashChunkBytes;
    out += std::string(buf, encode_flash_chunk(data.data() + at, n, buf, sizeof buf));
  }
  return out;
}

// The lines of one whole transfer of data to offset.
std::string flash_lines(std::uint32_t offset, const std::vector<std::uint8_t>& data) {
  return flash_header_line(offset, static_cast<std::uint32_t>(data.size()), crc32(data.data(), data.size())) +
         flash_chunk_lines(data);
}

template <class Flash>
bool flash_is_blank(const Flash& flash) {
  std::uint8_t b = 0;
  for (std::size_t i = 0; i < flash.size(); ++i) {
    if (flash.read(i, &b, 1) != Status::kOk || b != 0xFF) return false;
  }
  return true;
}

void poll_until_empty(LockstepLink& link, const test::FakeSerialPort& port) {
  for (int i = 0; i < 100 && !port.incoming.empty(); ++i) (void)link.poll();
}

}  // namespace

TEST(LockstepCodec, FlashRecordsRoundTripAndTheirDecodersRefuseBadHexAndLengths) {
  STRCMP_EQUAL("F0000004000000064CBF43926\r", flash_header_line(64, 100, 0xCBF43926u).c_str());
  std::uint32_t o = 0, l = 0, c = 0;
  const std::string h = flash_header_line(0xFFFFFFFCu, 4, 0x01234567u);
  CHECK_TRUE(decode_flash_header(h.c_str(), h.size() - 1, o, l, c));
  CHECK_EQUAL(0xFFFFFFFCu, o);
  CHECK_EQUAL(4u, l);
  CHECK_EQUAL(0x01234567u, c);
  CHECK_FALSE(decode_flash_header("F000000400000006XCBF43926", 25, o, l, c));
  CHECK_FALSE(decode_flash_header("F0000004000000064CBF4392", 24, o, l, c));

  const std::vector<std::uint8_t> data = pattern_bytes(kFlashChunkBytes, 3);
  const std::string line = flash_chunk_lines(data);
  CHECK_EQUAL(1 + 2 * kFlashChunkBytes + 1, line.size());
  std::uint8_t out[kFlashChunkBytes] = {};
  std::size_t n = 0;
  CHECK_TRUE(decode_flash_chunk(line.c_str(), line.size() - 1, out, n));
  CHECK_EQUAL(kFlashChunkBytes, n);
  MEMCMP_EQUAL(data.data(), out, n);
  CHECK_TRUE(decode_flash_chunk("fa0", 3, out, n));  // either case
  CHECK_EQUAL(1u, n);
  CHECK_EQUAL(0xA0, out[0]);
  CHECK_FALSE(decode_flash_chunk("fA", 2, out, n));      // odd digit count
  CHECK_FALSE(decode_flash_chunk("f", 1, out, n));       // no data
  CHECK_FALSE(decode_flash_chunk("fAG", 3, out, n));     // not hex
  const std::string long_line = "f" + std::string(2 * kFlashChunkBytes + 2, '0');
  CHECK_FALSE(decode_flash_chunk(long_line.c_str(), long_line.size(), out, n));
  char buf[kMaxLine];
  const std::vector<std::uint8_t> too_many = pattern_bytes(kFlashChunkBytes + 1, 0);
  CHECK_EQUAL(0u, encode_flash_chunk(too_many.data(), too_many.size(), buf, sizeof buf));
  CHECK_EQUAL(0u, encode_flash_header(0, 4, 0, buf, kFlashHeaderLine - 1));
}

TEST_GROUP(LockstepFlash) {
  test::FakeSerialPort port;
  std::uint8_t bytes[256];
  RamFlash flash{bytes, 4, 64, 4};  // 256 bytes
  LockstepLink link{port, &flash};
};

TEST(LockstepFlash, ATransferIsProgrammedReadBackAndAnsweredWithItsHeader) {
  const std::vector<std::uint8_t> data = pattern_bytes(100, 7);  // spans blocks 1..2, four chunks
  port.incoming = flash_lines(64, data);
  poll_until_empty(link, port);
  STRCMP_EQUAL(flash_header_line(64, 100, crc32(data.data(), data.size())).c_str(), port.written.c_str());
  std::uint8_t out[100];
  CHECK(Status::kOk == flash.read(64, out, sizeof out));
  MEMCMP_EQUAL(data.data(), out, sizeof out);
  std::uint8_t before[64];
  CHECK(Status::kOk == flash.read(0, before, sizeof before));
  for (std::uint8_t b : before) CHECK_EQUAL(0xFF, b);
  CHECK_EQUAL(1u, link.counters().flash_transfers);
  CHECK_EQUAL(100u, link.counters().flash_bytes);
  CHECK_EQUAL(0u, link.counters().errors);

  port.incoming = "K00\r";  // the board then builds its Application on the flashed storage
  CHECK(LockstepLink::Event::kCell == poll_all(link, port));
}

TEST(LockstepFlash, ATransferWithTheWrongCrcIsRefusedWithE09AndNothingOfItStays) {
  const std::vector<std::uint8_t> data = pattern_bytes(64, 1);
  port.incoming = flash_header_line(0, 64, crc32(data.data(), data.size()) ^ 1u) + flash_chunk_lines(data);
  poll_until_empty(link, port);
  STRCMP_EQUAL(error_line(LockstepError::kFlashCheck).c_str(), port.written.c_str());
  CHECK_TRUE(flash_is_blank(flash));
  CHECK_EQUAL(0u, link.counters().flash_transfers);
  CHECK_EQUAL(1u, link.counters().flash_refused);
}

TEST(LockstepFlash, BadHexInAChunkIsRefusedWithE01AndEndsTheTransferErased) {
  const std::vector<std::uint8_t> data = pattern_bytes(64, 2);
  std::string chunks = flash_chunk_lines(data);  // two 32-byte lines of 66 bytes
  chunks[66 + 5] = 'x';                          // in the second line
  port.incoming = flash_header_line(0, 64, crc32(data.data(), data.size())) + chunks;
  poll_until_empty(link, port);
  STRCMP_EQUAL(error_line(LockstepError::kMalformed).c_str(), port.written.c_str());
  CHECK_TRUE(flash_is_blank(flash));  // the first chunk was programmed, then erased

  port.written.clear();
  port.incoming = flash_chunk_lines(pattern_bytes(4, 0));  // the transfer is gone
  poll_until_empty(link, port);
  STRCMP_EQUAL(error_line(LockstepError::kFlashRange).c_str(), port.written.c_str());
  CHECK_TRUE(flash_is_blank(flash));
}

TEST(LockstepFlash, BadLengthsAreRefusedAndWriteNothing) {
  const std::vector<std::uint8_t> data = pattern_bytes(8, 5);
  const std::uint32_t crc = crc32(data.data(), data.size());
  const std::string e08 = error_line(LockstepError::kFlashRange);
  // length 0, a length and an offset that are no whole program units.
  port.incoming = flash_header_line(0, 0, crc) + flash_header_line(0, 6, crc) + flash_header_line(2, 8, crc);
  poll_until_empty(link, port);
  STRCMP_EQUAL((e08 + e08 + e08).c_str(), port.written.c_str());
  // A chunk that passes the announced length, and one that is no whole program unit.
  port.written.clear();
  port.incoming = flash_header_line(0, 8, crc) + flash_chunk_lines(pattern_bytes(12, 5));
  poll_until_empty(link, port);
  STRCMP_EQUAL(e08.c_str(), port.written.c_str());
  port.written.clear();
  port.incoming = flash_header_line(0, 8, crc) + flash_chunk_lines(pattern_bytes(6, 5));
  poll_until_empty(link, port);
  STRCMP_EQUAL(e08.c_str(), port.written.c_str());
  // An odd digit count.
  port.written.clear();
  port.incoming = flash_header_line(0, 8, crc) + "f0102030\r";
  poll_until_empty(link, port);
  STRCMP_EQUAL(error_line(LockstepError::kMalformed).c_str(), port.written.c_str());
  CHECK_TRUE(flash_is_blank(flash));
  CHECK_EQUAL(0u, link.counters().flash_transfers);
}

TEST(LockstepFlash, ATransferLargerThanTheFlashIsRefusedWithE08AndWritesNothing) {
  const std::vector<std::uint8_t> data = pattern_bytes(260, 9);
  port.incoming = flash_lines(0, data);
  poll_until_empty(link, port);
  const std::string e08 = error_line(LockstepError::kFlashRange);
  CHECK(port.written.rfind(e08, 0) == 0);  // the header, then each chunk (no transfer open)
  CHECK(port.written.find('F') == std::string::npos);
  port.written.clear();
  port.incoming = flash_header_line(224, 64, 0) + flash_header_line(0xFFFFFFFCu, 8, 0);  // past the end, wrapping
  poll_until_empty(link, port);
  STRCMP_EQUAL((e08 + e08).c_str(), port.written.c_str());
  CHECK_TRUE(flash_is_blank(flash));
  CHECK_EQUAL(0u, link.counters().flash_transfers);
}

TEST(LockstepFlash, TransfersAfterTheCellOrTheFirstTickAreRefusedWithE07) {
  const std::vector<std::uint8_t> data = pattern_bytes(8, 4);
  port.incoming = "K00\r";
  CHECK(LockstepLink::Event::kCell == poll_all(link, port));
  port.incoming = flash_lines(0, data);
  poll_until_empty(link, port);
  const std::string e07 = error_line(LockstepError::kFlashTooLate);
  STRCMP_EQUAL((e07 + e07).c_str(), port.written.c_str());
  CHECK_TRUE(flash_is_blank(flash));

  test::FakeSerialPort port2;
  std::uint8_t bytes2[256];
  RamFlash flash2{bytes2, 4, 64, 4};
  LockstepLink ticked{port2, &flash2};
  port2.incoming = tick_line(1) + flash_lines(0, data);
  CHECK(LockstepLink::Event::kTick == ticked.poll());
  poll_until_empty(ticked, port2);
  STRCMP_EQUAL((e07 + e07).c_str(), port2.written.c_str());
  CHECK_TRUE(flash_is_blank(flash2));

  test::FakeSerialPort port3;
  LockstepLink without_flash{port3};
  port3.incoming = flash_header_line(0, 8, 0);
  poll_until_empty(without_flash, port3);
  STRCMP_EQUAL(e07.c_str(), port3.written.c_str());
}

TEST(LockstepFlash, ATransferLeftOpenAtTheCellIsRefusedWithE09AndErased) {
  const std::vector<std::uint8_t> data = pattern_bytes(64, 6);
  port.incoming = flash_header_line(0, 64, crc32(data.data(), data.size())) +
                  flash_chunk_lines(std::vector<std::uint8_t>(data.begin(), data.begin() + 32)) + "K00\r";
  CHECK(LockstepLink::Event::kCell == poll_all(link, port));
  STRCMP_EQUAL(error_line(LockstepError::kFlashCheck).c_str(), port.written.c_str());
  CHECK_TRUE(flash_is_blank(flash));
}

TEST(LockstepFlash, ProgrammingOverProgrammedBitsFailsItsCheckNorSemantics) {
  const std::vector<std::uint8_t> a = pattern_bytes(16, 1), b = pattern_bytes(16, 2);
  port.incoming = flash_lines(0, a);
  poll_until_empty(link, port);
  CHECK_EQUAL(1u, link.counters().flash_transfers);
  port.written.clear();
  port.incoming = flash_lines(0, b);  // bits only clear: what reads back is a & b
  poll_until_empty(link, port);
  STRCMP_EQUAL(error_line(LockstepError::kFlashCheck).c_str(), port.written.c_str());
  CHECK_TRUE(flash_is_blank(flash));  // the refused transfer's block is erased
}
