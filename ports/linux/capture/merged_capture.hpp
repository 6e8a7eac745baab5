// ports/linux/capture/merged_capture.hpp — several capture files read as one, in time order.
//
// Each file is read in its own order (a file whose time goes backwards is flagged by its reader
// and delivered as it is); across files the earliest pending frame comes first, ties go to the
// file listed first. Memory: one pending frame and one read buffer per file.
// Cost: O(files) a frame (a linear scan: captures come in a handful of files).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "capture/frame_source.hpp"

namespace ftskill::capture {

class MergedCapture {
 public:
  void add(std::unique_ptr<FrameSource> source, std::string name);
  bool next(CaptureFrame& out);

  std::size_t size() const { return sources_.size(); }
  const FrameSource& source(std::size_t i) const { return *sources_[i].src; }
  const std::string& name(std::size_t i) const { return sources_[i].name; }
  std::uint64_t bytes_read() const;

 private:
  struct Pending {
    std::unique_ptr<FrameSource> src;
    std::string name;
    CaptureFrame frame;
    bool has = false;
    bool primed = false;
  };
  std::vector<Pending> sources_;
};

}  // namespace ftskill::capture
