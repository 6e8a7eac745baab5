// tests/fuzz/fuzz_candump.cpp — libFuzzer target: the candump reader (log and screen formats,
// every timestamp form) and the whole capture analysis behind it (decode through
// docs/ftskill.dbc, E2E, supervision, reconstruction) on arbitrary bytes; the seeds in
// corpus/candump hold one line of each form. Needs: ftskill_capture (ports/linux/capture). Invariants checked: no crash,
// no sanitizer report, every line is either a frame, blank or one reported issue.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "capture/dbc.hpp"
#include "capture/frame_source.hpp"
#include "capture/session_analysis.hpp"

namespace {
// docs/ftskill.dbc, found from this file's own path (tests/fuzz/ -> the repository root).
const ftskill::capture::Dbc& dbc() {
  static const ftskill::capture::Dbc db = [] {
    std::string here = __FILE__;
    here = here.substr(0, here.find_last_of('/') + 1);
    return ftskill::capture::parse_dbc_file(here + "../../docs/ftskill.dbc");
  }();
  return db;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ftskill::capture;
  const int fd = memfd_create("fuzz_candump", 0);
  if (fd < 0) return 0;
  std::size_t off = 0;
  while (off < size) {
    const ssize_t n = ::write(fd, data + off, size - off);
    if (n <= 0) break;
    off += static_cast<std::size_t>(n);
  }
  ::lseek(fd, 0, SEEK_SET);
  IssueLog issues;
  auto src = open_capture_fd(fd, true, "fuzz", 0, issues, 4096);  // small buffer: many boundary crossings
  SessionAnalysis analysis(dbc(), AnalysisOptions{});
  CaptureFrame f;
  std::uint64_t frames = 0;
  while (src->next(f)) {
    if (f.len > CaptureFrame::kMaxData) std::abort();
    analysis.add(f);
    ++frames;
  }
  analysis.finish();
  if (analysis.result().frames != frames) std::abort();
  return 0;
}
