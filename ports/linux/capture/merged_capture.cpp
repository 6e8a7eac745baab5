// ports/linux/capture/merged_capture.cpp — time-ordered merge of capture files.
#include "capture/merged_capture.hpp"

namespace ftskill::capture {

void MergedCapture::add(std::unique_ptr<FrameSource> source, std::string name) {
  Pending p;
  p.src = std::move(source);
  p.name = std::move(name);
  sources_.push_back(std::move(p));
}

std::uint64_t MergedCapture::bytes_read() const {
  std::uint64_t n = 0;
  for (const auto& s : sources_) n += s.src->bytes_read();
  return n;
}

bool MergedCapture::next(CaptureFrame& out) {
  if (sources_.size() == 1) return sources_[0].src->next(out);  // the common case, no copy
  // A handful of files: a linear scan beats a heap and keeps ties in file order.
  Pending* best = nullptr;
  for (auto& s : sources_) {
    if (!s.primed) {
      s.has = s.src->next(s.frame);
      s.primed = true;
    }
    if (s.has && (best == nullptr || s.frame.time_ns < best->frame.time_ns)) best = &s;
  }
  if (best == nullptr) return false;
  out = best->frame;
  best->has = best->src->next(best->frame);
  return true;
}

}  // namespace ftskill::capture
