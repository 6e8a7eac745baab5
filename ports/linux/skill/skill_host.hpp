// ports/linux/skill/skill_host.hpp — learning seed 002's contact-formation skills on the host
// (`ftskill skill`, docs/secf.md): the files, the classifier's training, the event proposal, the
// segments and their directions (§IV-B), the merge of several demonstrations at the goal (§IV-C),
// and the skill file. The classifier, the SECF set and the board image are the firmware's
// (firmware/secf), so the host decides as the board does.
//
// Every reader throws host::CommandError(kExitBadInput, "FILE:LINE:COLUMN: what") on a bad file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "secf/secf_classifier.hpp"
#include "secf/skill_image.hpp"

namespace ftskill::skillhost {

// One line of a demonstration log: t,x,y,z,rx,ry,rz,fx,fy,fz,mx,my,mz (s; mm; fixed-axis X-Y-Z
// degrees, base frame; N and N·m in the tool frame).
struct DemoSample {
  double t = 0;
  double pose[6] = {};
  double wrench[6] = {};
};
struct Demo {
  std::string file;
  std::vector<DemoSample> samples;
};
Demo read_demo(const std::string& file);

// One line of a labelled sample file: fx,fy,fz,mx,my,mz,secf (N, N·m, an SECF name).
struct LabelledSample {
  double wrench[6] = {};
  std::uint8_t secf = 0;
};
std::vector<LabelledSample> read_labelled(const std::vector<std::string>& files);

// One force event: its time and SECF. Events files: one event a line, "TIME SECF" (seconds, an
// SECF name), '#' starts a comment, blank lines ignored; times strictly increasing.
struct Event {
  double t = 0;
  std::uint8_t secf = 0;
};
std::vector<Event> read_events(const std::string& file);
void write_events(const std::string& file, const std::vector<Event>& events, const std::string& comment);

// A run of one SECF in the filtered sequence: from t_start to t_end (the next run's start, or the
// log's end plus one period).
struct Run {
  double t_start = 0, t_end = 0;
  std::uint8_t secf = 0;
};

// The classifier's input from a logged wrench (N, N·m -> mN, mN·m, rounded).
NormalisedWrench normalise(const secf::SecfClassifier& c, const double wrench[6]);
// Every sample classified (an SECF or kUnclassified).
std::vector<std::uint8_t> classify_demo(const secf::SecfClassifier& c, const Demo& d);
// §IV-A's filter: unclassified samples take the previous SECF (leading ones the first classified),
// runs shorter than persist_s are merged into the run before them (the first into the next), and
// neighbouring runs of one SECF joined. Empty when nothing was classified.
std::vector<Run> filter_runs(const Demo& d, const std::vector<std::uint8_t>& classes, double persist_s);
// The proposed force events (docs/secf.md, "Event rule"): the start of every run; when a run's SECF
// was already an event, the events after that earlier one are dropped (a loop, an oscillation or an
// accidental contact that the demonstration came back from, is cut) and the earlier one keeps its time.
std::vector<Event> propose_events(const std::vector<Run>& runs);

// ----- training -----
struct TrainReport {
  std::size_t samples = 0, refused_full = 0, refused_conflict = 0;
  std::uint16_t categories = 0;
};
TrainReport train_classifier(secf::SecfClassifier& c, const std::vector<LabelledSample>& data, int epochs,
                             std::uint32_t seed);

// ----- the skill -----
struct Segment {  // from one event to the next (§IV-B)
  std::uint8_t from = 0, to = 0;
  double t_from = 0, t_to = 0;
  double translation_mm[3] = {}, rotation_deg[3] = {};
  double direction[3] = {}, rotation[3] = {};  // unit vectors, or 0 below the minimum distances
};
struct LearnOptions {
  double min_translation_mm = 1.0;  // a segment moving less is a pure rotation
  double min_rotation_deg = 0.5;    // a segment turning less is a pure translation
};
// The segments of one demonstration between its events; throws (kExitBadInput, naming the events
// file and line) for an event outside the log, fewer than two events, an SECF twice (a loop), or a
// segment that neither moves nor turns above the minimums.
std::vector<Segment> segments(const Demo& d, const std::vector<Event>& events, const std::string& events_file,
                              const LearnOptions& o);

struct HostNode {
  std::uint8_t secf = 0;
  double direction[3] = {}, rotation[3] = {};
  double translation_mm = 0, rotation_deg = 0;  // mean demonstrated distances (for the reader)
};
struct HostPath {
  std::vector<std::uint8_t> sequence;  // the SECFs of the path, the goal last
  std::vector<HostNode> nodes;         // one a SECF but the goal
  std::vector<std::string> demonstrations;
};
struct DemoRecord {
  std::string file;
  std::vector<Run> runs;
  std::vector<Event> events;
};
struct HostSkill {
  std::uint8_t goal = 0;
  std::vector<HostPath> paths;  // paths[0] is the primary path
  secf::SkillSettings settings;
  secf::Grasp grasp;
  std::vector<std::uint8_t> classifier_image;
  std::vector<DemoRecord> demonstrations;
};
// §IV-C: demonstrations with the same SECF sequence form one path (directions averaged and made
// unit again), each other sequence its own path, in the order given (the first is primary); all
// must end at the same goal (throws naming the demonstration otherwise).
void merge(HostSkill& skill, const std::string& demo_file, const std::vector<Segment>& segs);

void write_skill(const std::string& file, const HostSkill& s);
HostSkill read_skill(const std::string& file);
// The board's graph; throws (kExitBadInput) when it exceeds the capacities or does not check.
secf::SkillGraph to_graph(const HostSkill& s);
std::vector<std::uint8_t> board_image(const HostSkill& s);

std::string to_dot(const HostSkill& s);

}  // namespace ftskill::skillhost
