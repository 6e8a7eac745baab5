// ports/linux/skill/skill_learning.cpp — classification and filtering of a demonstration, the
// proposed events, training, segments and directions (seed 002 §IV-B), the merge (§IV-C), and the
// board graph and image. Rules in skill_host.hpp and docs/secf.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "host/exit_code.hpp"
#include "skill/skill_host.hpp"

namespace ftskill::skillhost {

using host::CommandError;
using host::kExitBadInput;

NormalisedWrench normalise(const secf::SecfClassifier& c, const double w[6]) {
  std::int32_t f[3], m[3];
  for (int i = 0; i < 3; ++i) {
    f[i] = static_cast<std::int32_t>(std::lround(std::clamp(w[i] * 1000.0, -2.0e9, 2.0e9)));
    m[i] = static_cast<std::int32_t>(std::lround(std::clamp(w[3 + i] * 1000.0, -2.0e9, 2.0e9)));
  }
  return c.normalise(f, m);
}

std::vector<std::uint8_t> classify_demo(const secf::SecfClassifier& c, const Demo& d) {
  std::vector<std::uint8_t> out;
  out.reserve(d.samples.size());
  for (const DemoSample& s : d.samples) out.push_back(c.classify(normalise(c, s.wrench)).secf);
  return out;
}

std::vector<Run> filter_runs(const Demo& d, const std::vector<std::uint8_t>& classes, double persist_s) {
  std::vector<std::uint8_t> filled(classes);
  std::uint8_t previous = secf::kUnclassified;
  for (std::uint8_t c : filled) {
    if (c != secf::kUnclassified) {
      previous = c;
      break;
    }
  }
  if (previous == secf::kUnclassified) return {};
  for (std::uint8_t& c : filled) {
    if (c == secf::kUnclassified) c = previous;
    previous = c;
  }
  const double period = (d.samples.back().t - d.samples.front().t) / static_cast<double>(d.samples.size() - 1);
  std::vector<Run> runs;
  for (std::size_t i = 0; i < filled.size(); ++i) {
    if (runs.empty() || runs.back().secf != filled[i]) {
      if (!runs.empty()) runs.back().t_end = d.samples[i].t;
      runs.push_back({d.samples[i].t, 0, filled[i]});
    }
  }
  runs.back().t_end = d.samples.back().t + period;
  // Drop the short runs (shortest first would be another rule; in time order is the seed's filter).
  const double eps = 1e-9;
  std::vector<Run> kept;
  for (const Run& r : runs) {
    if (r.t_end - r.t_start + eps < persist_s) {
      if (!kept.empty()) {
        kept.back().t_end = r.t_end;
        continue;
      }
    }
    if (!kept.empty() && kept.back().secf == r.secf) {
      kept.back().t_end = r.t_end;
    } else if (!kept.empty() && kept.back().t_end - kept.back().t_start + eps < persist_s) {
      // the first run was short: it joins this one
      const double start = kept.back().t_start;
      kept.back() = r;
      kept.back().t_start = start;
    } else {
      kept.push_back(r);
    }
  }
  return kept;
}

std::vector<Event> propose_events(const std::vector<Run>& runs) {
  std::vector<Event> events;
  for (const Run& r : runs) {
    auto seen = std::find_if(events.begin(), events.end(), [&](const Event& e) { return e.secf == r.secf; });
    if (seen != events.end()) {
      events.erase(seen + 1, events.end());
      continue;
    }
    events.push_back({r.t_start, r.secf});
  }
  return events;
}

TrainReport train_classifier(secf::SecfClassifier& c, const std::vector<LabelledSample>& data, int epochs,
                             std::uint32_t seed) {
  TrainReport r;
  r.samples = data.size();
  std::vector<std::size_t> order(data.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::mt19937 rng(seed);
  for (int e = 0; e < epochs; ++e) {
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t i : order) {
      const Status s = c.learn(normalise(c, data[i].wrench), data[i].secf);
      if (s == Status::kFull) ++r.refused_full;
      if (s == Status::kRefused) ++r.refused_conflict;
    }
  }
  r.categories = c.categories();
  return r;
}

namespace {

std::string where(const std::string& file, double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f s", t);
  return file + " at " + buf;
}

// The logged pose at time t: the first sample at or after t (the log's last one past its end).
const DemoSample& pose_at(const Demo& d, double t) {
  auto it = std::lower_bound(d.samples.begin(), d.samples.end(), t - 1e-9,
                             [](const DemoSample& s, double v) { return s.t < v; });
  return it == d.samples.end() ? d.samples.back() : *it;
}

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

void unit_or_zero(const double v[3], double min, double out[3]) {
  const double n = norm3(v);
  for (int i = 0; i < 3; ++i) out[i] = n >= min && n > 0 ? v[i] / n : 0.0;
}

std::int16_t q14(double v) { return static_cast<std::int16_t>(std::lround(std::clamp(v, -1.0, 1.0) * secf::kQ14One)); }

}  // namespace

std::vector<Segment> segments(const Demo& d, const std::vector<Event>& events, const std::string& events_file,
                              const LearnOptions& o) {
  if (events.size() < 2) throw CommandError(kExitBadInput, events_file + ": fewer than two events (a skill needs a start and a goal)");
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i].t < d.samples.front().t - 1e-9 || events[i].t > d.samples.back().t + 1e-9) {
      throw CommandError(kExitBadInput, events_file + ": event " + std::to_string(i + 1) + " (" +
                                            secf::secf_name(events[i].secf) + ") is outside " + d.file + "'s time");
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (events[k].secf == events[i].secf) {
        throw CommandError(kExitBadInput, events_file + ": event " + std::to_string(i + 1) + ": " +
                                              secf::secf_name(events[i].secf) +
                                              " is already an event (a loop; delete the events in between)");
      }
    }
  }
  std::vector<Segment> out;
  for (std::size_t p = 0; p + 1 < events.size(); ++p) {
    Segment s;
    s.from = events[p].secf;
    s.to = events[p + 1].secf;
    s.t_from = events[p].t;
    s.t_to = events[p + 1].t;
    const DemoSample& a = pose_at(d, s.t_from);
    const DemoSample& b = pose_at(d, s.t_to);
    // §IV-B: d = x(t_{p+1}) - x(t_p) normalised; r = angle(t_{p+1}) - angle(t_p), per fixed axis.
    for (int i = 0; i < 3; ++i) {
      s.translation_mm[i] = b.pose[i] - a.pose[i];
      double r = b.pose[3 + i] - a.pose[3 + i];
      r = std::remainder(r, 360.0);
      s.rotation_deg[i] = r;
    }
    unit_or_zero(s.translation_mm, o.min_translation_mm, s.direction);
    unit_or_zero(s.rotation_deg, o.min_rotation_deg, s.rotation);
    if (norm3(s.direction) == 0 && norm3(s.rotation) == 0) {
      throw CommandError(kExitBadInput, events_file + ": the segment " + secf::secf_name(s.from) + " -> " +
                                            secf::secf_name(s.to) + " (" + where(d.file, s.t_from) +
                                            ") moves less than the minimum translation and rotation");
    }
    out.push_back(s);
  }
  return out;
}

void merge(HostSkill& skill, const std::string& demo_file, const std::vector<Segment>& segs) {
  std::vector<std::uint8_t> seq;
  for (const Segment& s : segs) seq.push_back(s.from);
  seq.push_back(segs.back().to);
  if (skill.paths.empty()) {
    skill.goal = seq.back();
  } else if (seq.back() != skill.goal) {
    throw CommandError(kExitBadInput, demo_file + ": ends at " + secf::secf_name(seq.back()) + ", the others at " +
                                          secf::secf_name(skill.goal) + " (the paths merge at one goal)");
  }
  for (std::size_t i = 0; i + 1 < seq.size(); ++i) {
    if (seq[i] == skill.goal) {
      throw CommandError(kExitBadInput, demo_file + ": passes the goal " + std::string(secf::secf_name(skill.goal)) + " before its end");
    }
  }
  auto path = std::find_if(skill.paths.begin(), skill.paths.end(), [&](const HostPath& p) { return p.sequence == seq; });
  if (path == skill.paths.end()) {
    HostPath p;
    p.sequence = seq;
    for (const Segment& s : segs) {
      HostNode n;
      n.secf = s.from;
      p.nodes.push_back(n);
    }
    skill.paths.push_back(p);
    path = skill.paths.end() - 1;
  }
  // Running mean of the unit vectors (k demonstrations so far), made unit again when exported.
  const double k = static_cast<double>(path->demonstrations.size());
  path->demonstrations.push_back(demo_file);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    HostNode& n = path->nodes[i];
    for (int a = 0; a < 3; ++a) {
      n.direction[a] = (n.direction[a] * k + segs[i].direction[a]) / (k + 1);
      n.rotation[a] = (n.rotation[a] * k + segs[i].rotation[a]) / (k + 1);
    }
    n.translation_mm = (n.translation_mm * k + norm3(segs[i].translation_mm)) / (k + 1);
    n.rotation_deg = (n.rotation_deg * k + norm3(segs[i].rotation_deg)) / (k + 1);
  }
}

secf::SkillGraph to_graph(const HostSkill& s) {
  secf::SkillGraph g;
  g.goal = s.goal;
  std::size_t count = 0;
  for (const HostPath& p : s.paths) count += p.nodes.size();
  if (s.paths.size() > secf::kMaxPaths || count > secf::kMaxNodes) {
    throw CommandError(kExitBadInput, "the skill has " + std::to_string(s.paths.size()) + " paths and " +
                                          std::to_string(count) + " nodes; the board holds " +
                                          std::to_string(secf::kMaxPaths) + " and " + std::to_string(secf::kMaxNodes));
  }
  g.path_count = static_cast<std::uint8_t>(s.paths.size());
  for (std::size_t p = 0; p < s.paths.size(); ++p) {
    const std::size_t first = g.node_count;
    for (std::size_t i = 0; i < s.paths[p].nodes.size(); ++i) {
      const HostNode& h = s.paths[p].nodes[i];
      secf::SkillNode& n = g.nodes[g.node_count];
      n.secf = h.secf;
      n.path = static_cast<std::uint8_t>(p);
      n.next = i + 1 < s.paths[p].nodes.size() ? static_cast<std::uint8_t>(first + i + 1) : secf::kToGoal;
      double d[3], r[3];
      unit_or_zero(h.direction, 0.5, d);  // an averaged direction shorter than 0.5: the demonstrations disagree
      unit_or_zero(h.rotation, 0.5, r);
      for (int a = 0; a < 3; ++a) {
        n.direction[a] = q14(d[a]);
        n.rotation[a] = q14(r[a]);
      }
      ++g.node_count;
    }
  }
  const secf::SkillRefusal r = secf::check_graph(g);
  if (r != secf::SkillRefusal::kNone) throw CommandError(kExitBadInput, std::string("the graph is refused: ") + secf::to_string(r));
  return g;
}

std::vector<std::uint8_t> board_image(const HostSkill& s) {
  const secf::SkillGraph g = to_graph(s);
  static secf::SecfClassifier c;
  const secf::ClassifierRefusal cr = c.decode(s.classifier_image.data(), s.classifier_image.size());
  if (cr != secf::ClassifierRefusal::kNone) throw CommandError(kExitBadInput, std::string("classifier: ") + secf::to_string(cr));
  std::vector<std::uint8_t> out(secf::kMaxSkillImageBytes);
  std::size_t written = 0;
  const Status st = secf::encode_skill(g, s.settings, s.grasp, c, out.data(), out.size(), written);
  if (!ok(st)) throw CommandError(kExitBadInput, std::string("the skill image is refused: ") + to_string(st));
  out.resize(written);
  return out;
}

std::string to_dot(const HostSkill& s) {
  std::ostringstream o;
  o << "digraph skill {\n  rankdir=LR;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n";
  o << "  \"" << secf::secf_name(s.goal) << "\" [peripheries=2, label=\"" << secf::secf_name(s.goal) << "\\n(goal)\"];\n";
  char buf[160];
  for (std::size_t p = 0; p < s.paths.size(); ++p) {
    const HostPath& path = s.paths[p];
    for (std::size_t i = 0; i < path.nodes.size(); ++i) {
      const HostNode& n = path.nodes[i];
      std::snprintf(buf, sizeof buf, "d (%.2f %.2f %.2f)\\nr (%.2f %.2f %.2f)", n.direction[0], n.direction[1],
                    n.direction[2], n.rotation[0], n.rotation[1], n.rotation[2]);
      o << "  \"" << secf::secf_name(path.sequence[i]) << "\" -> \"" << secf::secf_name(path.sequence[i + 1])
        << "\" [label=\"" << (p == 0 ? "primary" : "path " + std::to_string(p)) << "\\n" << buf << "\""
        << (p == 0 ? ", penwidth=2" : ", style=dashed") << "];\n";
    }
  }
  o << "}\n";
  return o.str();
}

}  // namespace ftskill::skillhost
