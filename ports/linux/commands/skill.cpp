// `ftskill skill`: seed 002's contact-formation skills on the host: train the SECF classifier from
// labelled samples, evaluate it, propose the force events of a demonstration, learn the skill graph
// from demonstrations and their (edited) events, show it, export its board image. A contract: keep
// names, options and file formats stable (docs/secf.md, "Commands").
//
//   ftskill skill train-classifier --data CSV... --out FILE [--force-full-scale N] [--moment-full-scale NM]
//                                  [--recall-distance D] [--direction-floor F] [--training-vigilance V] [--epochs N] [--seed N]
//   ftskill skill classify --classifier FILE --data CSV... [--json FILE]
//   ftskill skill events DEMO --classifier FILE --out EVENTS [--persist S]
//   ftskill skill learn DEMO... --events EVENTS... --classifier FILE --out SKILL [settings, grasp]
//   ftskill skill show SKILL [--png FILE] [--dot FILE] [--timeline FILE]
//   ftskill skill export SKILL --board FILE [--grasp-name NAME]
// Demonstration logs: CSV t,x,y,z,rx,ry,rz,fx,fy,fz,mx,my,mz. Labelled samples: fx,fy,fz,mx,my,mz,secf.
// Bad files: file, line and column (exit 3); bad options name the option (exit 2).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/exit_code.hpp"
#include "skill/skill_host.hpp"

namespace {

using ftskill::host::CommandError;
using ftskill::host::kExitBadInput;
using ftskill::host::kExitIoError;
using ftskill::host::kExitUsage;
namespace secf = ftskill::secf;
namespace sk = ftskill::skillhost;

std::vector<std::uint8_t> read_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CommandError(kExitBadInput, file + ": cannot open");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}
void write_bytes(const std::string& file, const std::vector<std::uint8_t>& b) {
  std::ofstream out(file, std::ios::binary);
  if (!out || !out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size())))
    throw CommandError(kExitIoError, file + ": cannot write");
}

std::unique_ptr<secf::SecfClassifier> load_classifier(const std::string& file) {
  auto c = std::make_unique<secf::SecfClassifier>();
  const std::vector<std::uint8_t> b = read_bytes(file);
  const secf::ClassifierRefusal r = c->decode(b.data(), b.size());
  if (r != secf::ClassifierRefusal::kNone) throw CommandError(kExitBadInput, file + ": " + secf::to_string(r));
  return c;
}

// ----- train-classifier -----
struct TrainOptions {
  std::vector<std::string> data;
  std::string out;
  double force_fs = 20.0, moment_fs = 0.8, recall_distance = 0.05, training_vigilance = 0.0, direction_floor = 0.06;
  int epochs = 2;
  std::uint32_t seed = 1;
};

int run_train(const TrainOptions& o) {
  auto c = std::make_unique<secf::SecfClassifier>();
  secf::ClassifierSettings s;
  s.force_full_scale_mN = static_cast<std::uint32_t>(std::lround(o.force_fs * 1000.0));
  s.moment_full_scale_mNm = static_cast<std::uint32_t>(std::lround(o.moment_fs * 1000.0));
  s.recall_distance = ftskill::unorm_from_float(static_cast<float>(o.recall_distance));
  s.direction_floor = static_cast<std::uint16_t>(std::lround(o.direction_floor * 16384.0));
  s.training_vigilance = ftskill::unorm_from_float(static_cast<float>(o.training_vigilance));
  if (!ok(c->configure(s))) throw CommandError(kExitUsage, "--force-full-scale/--moment-full-scale: out of range");
  const std::vector<sk::LabelledSample> data = sk::read_labelled(o.data);
  if (data.empty()) throw CommandError(kExitBadInput, o.data.front() + ": no samples");
  const sk::TrainReport r = sk::train_classifier(*c, data, o.epochs, o.seed);
  std::vector<std::uint8_t> image(c->image_size());
  std::size_t written = 0;
  if (!ok(c->encode(image.data(), image.size(), written))) throw CommandError(kExitIoError, "cannot encode the classifier");
  write_bytes(o.out, image);
  std::size_t right = 0;
  for (const sk::LabelledSample& x : data) right += c->classify(sk::normalise(*c, x.wrench)).secf == x.secf;
  std::printf("classifier: %zu samples, %d epochs, %u of %d categories, refused %zu (full) %zu (conflict)\n", r.samples,
              o.epochs, r.categories, secf::kCategories, r.refused_full, r.refused_conflict);
  std::printf("training accuracy %.1f %%, image %zu bytes -> %s\n", 100.0 * static_cast<double>(right) / static_cast<double>(data.size()),
              written, o.out.c_str());
  if (r.refused_full > 0) {
    std::printf("warning: the classifier is full (%d categories): %zu samples were not learned\n", secf::kCategories,
                r.refused_full);
  }
  return 0;
}

// ----- classify -----
struct ClassifyOptions {
  std::string classifier, json;
  std::vector<std::string> data;
};

int run_classify(const ClassifyOptions& o) {
  const auto c = load_classifier(o.classifier);
  const std::vector<sk::LabelledSample> data = sk::read_labelled(o.data);
  std::vector<std::vector<std::size_t>> confusion(secf::kSecfCount, std::vector<std::size_t>(secf::kSecfCount + 1, 0));
  for (const sk::LabelledSample& x : data) {
    const std::uint8_t got = c->classify(sk::normalise(*c, x.wrench)).secf;
    confusion[x.secf][got == secf::kUnclassified ? secf::kSecfCount : got]++;
  }
  nlohmann::json j;
  std::size_t right = 0, total = 0;
  double worst = 100.0;
  std::printf("%-20s %7s %9s %12s\n", "secf", "samples", "accuracy", "unclassified");
  for (std::uint8_t s = 0; s < secf::kSecfCount; ++s) {
    std::size_t n = 0;
    for (std::size_t k : confusion[s]) n += k;
    if (n == 0) continue;
    const double acc = 100.0 * static_cast<double>(confusion[s][s]) / static_cast<double>(n);
    worst = std::min(worst, acc);
    right += confusion[s][s];
    total += n;
    std::printf("%-20s %7zu %8.1f%% %12zu\n", secf::secf_name(s), n, acc, confusion[s][secf::kSecfCount]);
    j["per_secf"][secf::secf_name(s)] = {{"samples", n}, {"accuracy", acc / 100.0}, {"unclassified", confusion[s][secf::kSecfCount]}};
    for (std::uint8_t k = 0; k <= secf::kSecfCount; ++k) {
      if (confusion[s][k] != 0) j["confusion"][secf::secf_name(s)][secf::secf_name(k == secf::kSecfCount ? secf::kUnclassified : k)] = confusion[s][k];
    }
  }
  const double overall = total == 0 ? 0.0 : 100.0 * static_cast<double>(right) / static_cast<double>(total);
  std::printf("overall %.1f %% of %zu samples, worst SECF %.1f %%, %u categories\n", overall, total, worst, c->categories());
  j["overall_accuracy"] = overall / 100.0;
  j["worst_accuracy"] = worst / 100.0;
  j["samples"] = total;
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw CommandError(kExitIoError, o.json + ": cannot write");
    out << j.dump(1) << "\n";
  }
  return 0;
}

// ----- events -----
struct EventsOptions {
  std::string demo, classifier, out;
  double persist = 0.1;
};

int run_events(const EventsOptions& o) {
  const auto c = load_classifier(o.classifier);
  const sk::Demo d = sk::read_demo(o.demo);
  const std::vector<std::uint8_t> classes = sk::classify_demo(*c, d);
  std::size_t unclassified = 0;
  for (std::uint8_t x : classes) unclassified += x == secf::kUnclassified;
  const std::vector<sk::Run> runs = sk::filter_runs(d, classes, o.persist);
  if (runs.empty()) throw CommandError(kExitBadInput, o.demo + ": no sample could be classified");
  const std::vector<sk::Event> events = sk::propose_events(runs);
  std::string comment = "# ftskill skill events: the proposed force events of " + o.demo +
                        "\n# one event a line: TIME (s) SECF; edit, delete or add lines, then run ftskill skill learn\n"
                        "# filtered sequence (runs of at least " + std::to_string(o.persist) + " s):";
  for (const sk::Run& r : runs) {
    char buf[80];
    std::snprintf(buf, sizeof buf, " %.3f:%s", r.t_start, secf::secf_name(r.secf));
    comment += buf;
  }
  comment += "\n";
  sk::write_events(o.out, events, comment);
  std::printf("%s: %zu samples, %zu unclassified, %zu runs after the filter, %zu events -> %s\n", o.demo.c_str(),
              d.samples.size(), unclassified, runs.size(), events.size(), o.out.c_str());
  for (const sk::Event& e : events) std::printf("  %8.3f  %s\n", e.t, secf::secf_name(e.secf));
  return 0;
}

// ----- learn -----
struct LearnOptions {
  std::vector<std::string> demos, events;
  std::string classifier, out, reaction = "back-off", grasp_name = "centre-top", grasp_offset = "0,0,0",
                              grasp_rotation = "0,0,0";
  double persist = 0.1, linear_speed = 5.0, angular_speed = 2.0, force_limit = 8.0, force_set = 5.0, limit_gain = 2.0,
         guard_force = 15.0, guard_moment = 0.6, min_translation = 1.0, min_rotation = 0.5;
};

void parse3(const std::string& option, const std::string& text, double scale, std::int32_t out[3]) {
  double v[3];
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &extra) != 3)
    throw CommandError(kExitUsage, option + ": '" + text + "' is not X,Y,Z");
  for (int i = 0; i < 3; ++i) {
    if (!(std::fabs(v[i] * scale) < 2.0e9)) throw CommandError(kExitUsage, option + ": out of range");
    out[i] = static_cast<std::int32_t>(std::lround(v[i] * scale));
  }
}

int run_learn(const LearnOptions& o) {
  if (o.demos.size() != o.events.size())
    throw CommandError(kExitUsage, "--events: one events file per demonstration (" + std::to_string(o.demos.size()) +
                                       " demonstrations, " + std::to_string(o.events.size()) + " events files)");
  sk::HostSkill skill;
  secf::SkillSettings& s = skill.settings;
  s.persist_ms = static_cast<std::uint16_t>(std::lround(o.persist * 1000.0));
  if (!secf::parse_reaction(o.reaction.c_str(), s.reaction)) throw CommandError(kExitUsage, "--reaction: hold, back-off or stop");
  s.linear_speed_um_s = static_cast<std::uint32_t>(std::lround(o.linear_speed * 1000.0));
  s.angular_speed_mdeg_s = static_cast<std::uint32_t>(std::lround(o.angular_speed * 1000.0));
  s.force_limit_mN = static_cast<std::uint32_t>(std::lround(o.force_limit * 1000.0));
  s.force_set_mN = static_cast<std::uint32_t>(std::lround(o.force_set * 1000.0));
  s.limit_gain_um_s_per_N = static_cast<std::uint32_t>(std::lround(o.limit_gain * 1000.0));
  s.guard_force_mN = static_cast<std::uint32_t>(std::lround(o.guard_force * 1000.0));
  s.guard_moment_mNm = static_cast<std::uint32_t>(std::lround(o.guard_moment * 1000.0));
  if (!secf::settings_valid(s))
    throw CommandError(kExitUsage, "--force-set/--force-limit/--guard-force: need 0 < set < limit < guard; speeds 0.001..100");
  if (o.grasp_name.empty() || o.grasp_name.size() >= secf::kGraspNameBytes)
    throw CommandError(kExitUsage, "--grasp-name: 1..15 printable characters");
  secf::Grasp g{};
  for (std::size_t i = 0; i < o.grasp_name.size(); ++i) {
    if (o.grasp_name[i] <= ' ' || o.grasp_name[i] > '~') throw CommandError(kExitUsage, "--grasp-name: printable, no spaces");
    g.name[i] = o.grasp_name[i];
  }
  parse3("--grasp-offset", o.grasp_offset, 1000.0, g.offset_um);
  parse3("--grasp-rotation", o.grasp_rotation, 1000.0, g.rotation_mdeg);
  skill.grasp = g;
  const auto c = load_classifier(o.classifier);
  skill.classifier_image = read_bytes(o.classifier);
  sk::LearnOptions lo;
  lo.min_translation_mm = o.min_translation;
  lo.min_rotation_deg = o.min_rotation;
  for (std::size_t i = 0; i < o.demos.size(); ++i) {
    const sk::Demo d = sk::read_demo(o.demos[i]);
    const std::vector<sk::Event> events = sk::read_events(o.events[i]);
    const std::vector<sk::Segment> segs = sk::segments(d, events, o.events[i], lo);
    sk::merge(skill, o.demos[i], segs);
    sk::DemoRecord rec;
    rec.file = o.demos[i];
    rec.runs = sk::filter_runs(d, sk::classify_demo(*c, d), o.persist);
    rec.events = events;
    skill.demonstrations.push_back(rec);
  }
  (void)sk::board_image(skill);  // the board's checks, before anything is written
  sk::write_skill(o.out, skill);
  std::printf("skill: %zu demonstrations, %zu paths, goal %s -> %s\n", o.demos.size(), skill.paths.size(),
              secf::secf_name(skill.goal), o.out.c_str());
  for (std::size_t p = 0; p < skill.paths.size(); ++p) {
    std::printf("  path %zu%s:", p, p == 0 ? " (primary)" : "");
    for (std::uint8_t x : skill.paths[p].sequence) std::printf(" %s", secf::secf_name(x));
    std::printf("  (%zu demonstrations)\n", skill.paths[p].demonstrations.size());
  }
  return 0;
}

// ----- show -----
struct ShowOptions {
  std::string skill, png, dot, timeline;
};

void run_tool(const std::string& command, const std::string& what) {
  if (std::system(command.c_str()) != 0) throw CommandError(kExitIoError, what + " failed: " + command);
}

int run_show(const ShowOptions& o) {
  const sk::HostSkill s = sk::read_skill(o.skill);
  const secf::SkillGraph g = sk::to_graph(s);
  std::printf("skill %s: goal %s, grasp %s, %u nodes, %u paths, reaction outside the graph: %s\n", o.skill.c_str(),
              secf::secf_name(s.goal), s.grasp.name, g.node_count, g.path_count, secf::to_string(s.settings.reaction));
  std::printf("%-5s %-20s %-20s %-24s %-24s\n", "path", "secf", "next", "direction", "rotation");
  for (std::size_t p = 0; p < s.paths.size(); ++p) {
    for (std::size_t i = 0; i < s.paths[p].nodes.size(); ++i) {
      const sk::HostNode& n = s.paths[p].nodes[i];
      std::printf("%-5zu %-20s %-20s (%6.3f %6.3f %6.3f)    (%6.3f %6.3f %6.3f)\n", p, secf::secf_name(n.secf),
                  secf::secf_name(s.paths[p].sequence[i + 1]), n.direction[0], n.direction[1], n.direction[2],
                  n.rotation[0], n.rotation[1], n.rotation[2]);
    }
  }
  const std::string dot = sk::to_dot(s);
  if (!o.dot.empty()) {
    std::ofstream out(o.dot);
    if (!out) throw CommandError(kExitIoError, o.dot + ": cannot write");
    out << dot;
  }
  if (!o.png.empty()) {
    if (std::system("command -v dot >/dev/null 2>&1") != 0)
      throw CommandError(kExitIoError, "--png: Graphviz's dot is not installed (apt-get install graphviz); --dot writes the graph");
    const std::string tmp = o.png + ".dot.tmp";
    {
      std::ofstream out(tmp);
      out << dot;
    }
    run_tool("dot -Tpng -o '" + o.png + "' '" + tmp + "'", "dot");
    std::remove(tmp.c_str());
  }
  if (!o.timeline.empty()) {
    // seed 002 Fig. 5: the filtered SECF sequence over time, the chosen events as vertical lines.
    const std::string data = o.timeline + ".dat.tmp", script = o.timeline + ".gp.tmp";
    std::ofstream d(data), gp(script);
    for (std::size_t k = 0; k < s.demonstrations.size(); ++k) {
      for (const sk::Run& r : s.demonstrations[k].runs) d << r.t_start << " " << int(r.secf) << "\n" << r.t_end << " " << int(r.secf) << "\n";
      d << "\n\n";
    }
    d.close();
    gp << "set terminal pngcairo size 1000," << 300 * std::max<std::size_t>(1, s.demonstrations.size()) << "\n";
    gp << "set output '" << o.timeline << "'\nset multiplot layout " << std::max<std::size_t>(1, s.demonstrations.size()) << ",1\n";
    gp << "set ytics (";
    for (std::uint8_t x = 0; x < secf::kSecfCount; ++x) gp << (x ? ", " : "") << "'" << secf::secf_name(x) << "' " << int(x);
    gp << ")\nset yrange [-0.5:" << secf::kSecfCount - 0.5 << "]\nset xlabel 'time (s)'\nset grid ytics\n";
    for (std::size_t k = 0; k < s.demonstrations.size(); ++k) {
      gp << "unset arrow\n";
      for (const sk::Event& e : s.demonstrations[k].events)
        gp << "set arrow from " << e.t << ",-0.5 to " << e.t << "," << secf::kSecfCount - 0.5 << " nohead dt 2 lc rgb 'red'\n";
      gp << "set title '" << s.demonstrations[k].file << ": SECF (filtered) and the chosen events'\n";
      gp << "plot '" << data << "' index " << k << " with lines lw 2 lc rgb 'blue' notitle\n";
    }
    gp << "unset multiplot\n";
    gp.close();
    run_tool("gnuplot '" + script + "'", "gnuplot");
    std::remove(data.c_str());
    std::remove(script.c_str());
  }
  return 0;
}

// ----- export -----
struct ExportOptions {
  std::string skill, board;
};

int run_export(const ExportOptions& o) {
  const sk::HostSkill s = sk::read_skill(o.skill);
  const std::vector<std::uint8_t> image = sk::board_image(s);
  // Read back as the board does (its grasp taken as the skill's own).
  auto g = std::make_unique<secf::SkillGraph>();
  auto c = std::make_unique<secf::SecfClassifier>();
  secf::SkillSettings st;
  secf::Grasp grasp;
  const secf::SkillRefusal r = secf::decode_skill(image.data(), image.size(), s.grasp, *g, st, grasp, *c);
  if (r != secf::SkillRefusal::kNone) throw CommandError(kExitBadInput, std::string("the board refuses the image: ") + secf::to_string(r));
  write_bytes(o.board, image);
  std::printf("skill image: %zu bytes (at most %zu), %u nodes, %u paths, %u categories, grasp %s -> %s\n", image.size(),
              secf::kMaxSkillImageBytes, g->node_count, g->path_count, c->categories(), grasp.name, o.board.c_str());
  return 0;
}

}  // namespace

void register_skill(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "skill", "Contact-formation skills (seed 002): train-classifier, classify, events, learn, show, export");
  cmd->require_subcommand(1);
  using ftskill::host::run_command;

  auto t = std::make_shared<TrainOptions>();
  CLI::App* train = cmd->add_subcommand("train-classifier", "Train the SECF classifier (Fuzzy ARTMAP) from labelled F/T samples");
  train->add_option("--data", t->data, "CSV fx,fy,fz,mx,my,mz,secf (N, N m, SECF names)")->required()->check(CLI::ExistingFile);
  train->add_option("--out", t->out, "classifier image to write")->required();
  train->add_option("--force-full-scale", t->force_fs, "force full scale of the classifier's input, N")->check(CLI::Range(0.001, 1000.0))->capture_default_str();
  train->add_option("--moment-full-scale", t->moment_fs, "moment full scale, N m")->check(CLI::Range(0.001, 1000.0))->capture_default_str();
  train->add_option("--recall-distance", t->recall_distance, "a sample farther from its category's box (mean a component) is unclassified")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  train->add_option("--direction-floor", t->direction_floor, "below this wrench size (full scales) no contact; 0: the raw wrench, no direction")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  train->add_option("--training-vigilance", t->training_vigilance, "ARTa's base vigilance while training")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  train->add_option("--epochs", t->epochs, "passes over the samples")->check(CLI::Range(1, 100))->capture_default_str();
  train->add_option("--seed", t->seed, "seed of the sample order")->capture_default_str();
  train->callback([t]() { run_command("skill train-classifier", [&] { return run_train(*t); }); });

  auto c = std::make_shared<ClassifyOptions>();
  CLI::App* classify = cmd->add_subcommand("classify", "Accuracy of a classifier on labelled samples, per SECF, with the confusion");
  classify->add_option("--classifier", c->classifier, "classifier image")->required()->check(CLI::ExistingFile);
  classify->add_option("--data", c->data, "CSV fx,fy,fz,mx,my,mz,secf")->required()->check(CLI::ExistingFile);
  classify->add_option("--json", c->json, "write the figures and the confusion table as JSON");
  classify->callback([c]() { run_command("skill classify", [&] { return run_classify(*c); }); });

  auto e = std::make_shared<EventsOptions>();
  CLI::App* events = cmd->add_subcommand("events", "Classify a demonstration, filter it, propose its force events (an editable file)");
  events->add_option("demo", e->demo, "demonstration log (CSV t,x,y,z,rx,ry,rz,fx,fy,fz,mx,my,mz)")->required()->check(CLI::ExistingFile);
  events->add_option("--classifier", e->classifier, "classifier image")->required()->check(CLI::ExistingFile);
  events->add_option("--out", e->out, "events file to write")->required();
  events->add_option("--persist", e->persist, "shortest run kept, s (seed 002: 10 Hz)")->check(CLI::Range(0.0, 2.0))->capture_default_str();
  events->callback([e]() { run_command("skill events", [&] { return run_events(*e); }); });

  auto l = std::make_shared<LearnOptions>();
  CLI::App* learn = cmd->add_subcommand("learn", "Segments, directions and the merged graph from demonstrations and their events");
  learn->add_option("demos", l->demos, "demonstration logs, the primary path's first")->required()->check(CLI::ExistingFile);
  learn->add_option("--events", l->events, "events files, one per demonstration, in the same order")->required()->check(CLI::ExistingFile);
  learn->add_option("--classifier", l->classifier, "classifier image (goes into the skill)")->required()->check(CLI::ExistingFile);
  learn->add_option("--out", l->out, "skill file to write (JSON)")->required();
  learn->add_option("--reaction", l->reaction, "reaction to an SECF outside the graph: hold, back-off or stop")->capture_default_str();
  learn->add_option("--persist", l->persist, "event persistence, s")->check(CLI::Range(0.0, 2.0))->capture_default_str();
  learn->add_option("--linear-speed", l->linear_speed, "constant translational speed, mm/s")->check(CLI::Range(0.001, 100.0))->capture_default_str();
  learn->add_option("--angular-speed", l->angular_speed, "constant rotational speed, deg/s")->check(CLI::Range(0.001, 100.0))->capture_default_str();
  learn->add_option("--force-limit", l->force_limit, "force limit, N: above it the command is corrected")->check(CLI::Range(0.001, 1000.0))->capture_default_str();
  learn->add_option("--force-set", l->force_set, "force set value, N")->check(CLI::Range(0.001, 1000.0))->capture_default_str();
  learn->add_option("--limit-gain", l->limit_gain, "correction, mm/s per N above the set value")->check(CLI::Range(0.0, 100.0))->capture_default_str();
  learn->add_option("--guard-force", l->guard_force, "force guard, N")->check(CLI::Range(0.001, 1000.0))->capture_default_str();
  learn->add_option("--guard-moment", l->guard_moment, "moment guard, N m")->check(CLI::Range(0.001, 1000.0))->capture_default_str();
  learn->add_option("--min-translation", l->min_translation, "a segment moving less has no translation, mm")->check(CLI::Range(0.0, 1000.0))->capture_default_str();
  learn->add_option("--min-rotation", l->min_rotation, "a segment turning less has no rotation, deg")->check(CLI::Range(0.0, 180.0))->capture_default_str();
  learn->add_option("--grasp-name", l->grasp_name, "the grasp the demonstrations used (the board refuses another)")->capture_default_str();
  learn->add_option("--grasp-offset", l->grasp_offset, "the block's offset in the tool frame, X,Y,Z mm")->capture_default_str();
  learn->add_option("--grasp-rotation", l->grasp_rotation, "the block's rotation in the tool frame, RX,RY,RZ deg")->capture_default_str();
  learn->callback([l]() { run_command("skill learn", [&] { return run_learn(*l); }); });

  auto s = std::make_shared<ShowOptions>();
  CLI::App* show = cmd->add_subcommand("show", "The skill graph (table, Graphviz) and the demonstrations' SECF sequences (PNG)");
  show->add_option("skill", s->skill, "skill file")->required()->check(CLI::ExistingFile);
  show->add_option("--png", s->png, "the graph as PNG (Graphviz dot)");
  show->add_option("--dot", s->dot, "the graph as a Graphviz file");
  show->add_option("--timeline", s->timeline, "the SECF sequence over time with the events, PNG (gnuplot)");
  show->callback([s]() { run_command("skill show", [&] { return run_show(*s); }); });

  auto x = std::make_shared<ExportOptions>();
  CLI::App* exp = cmd->add_subcommand("export", "The board image of a skill (graph, settings, grasp, classifier)");
  exp->add_option("skill", x->skill, "skill file")->required()->check(CLI::ExistingFile);
  exp->add_option("--board", x->board, "board image to write")->required();
  exp->callback([x]() { run_command("skill export", [&] { return run_export(*x); }); });
}
