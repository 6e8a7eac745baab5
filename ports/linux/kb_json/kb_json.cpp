// ports/linux/kb_json/kb_json.cpp — see kb_json.hpp.
#include "kb_json/kb_json.hpp"

#include <cmath>

#include "host/exit_code.hpp"

namespace ftskill::host {
namespace {

MotionPrimitive entry_motion(const nlohmann::json& item, const std::string& where) {
  if (!item.contains("motion") || !item["motion"].is_string()) throw CommandError(kExitBadInput, where + ": \"motion\" missing");
  return kb_motion(item["motion"].get<std::string>(), where + ".motion");
}

std::vector<kb::Entry> kb_entries(const nlohmann::json& entries, const std::string& name) {
  std::vector<kb::Entry> out;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const nlohmann::json& item = entries[i];
    const std::string where = name + ": entries[" + std::to_string(i) + "]";
    if (!item.is_object() || !item.contains("pattern") || !item["pattern"].is_array() || item["pattern"].size() != 6) {
      throw CommandError(kExitBadInput, where + ": \"pattern\" must be an array of 6 numbers in [0,1]");
    }
    kb::Entry e{};
    for (std::size_t k = 0; k < 6; ++k) {
      const std::string at = where + ".pattern[" + std::to_string(k) + "]";
      const nlohmann::json& v = item["pattern"][k];
      if (!v.is_number()) throw CommandError(kExitBadInput, at + ": not a number");
      e.pattern[k] = kb_value(v.get<double>(), at);
    }
    e.motion = entry_motion(item, where);
    out.push_back(e);
  }
  return out;
}

}  // namespace

Unorm kb_value(double v, const std::string& where) {
  if (!std::isfinite(v) || v < 0.0 || v > 1.0) {
    throw CommandError(kExitBadInput, where + ": " + std::to_string(v) + " is outside [0,1]");
  }
  return static_cast<Unorm>(std::lround(v * static_cast<double>(kUnormOne)));
}

MotionPrimitive kb_motion(const std::string& text, const std::string& where) {
  MotionPrimitive m = MotionPrimitive::kNone;
  if (!parse_primitive(text.c_str(), m)) {
    throw CommandError(kExitBadInput,
                       where + ": '" + text + "' is not a motion primitive (X+ X- Y+ Y- Z+ Z- Rz+ Rz- X+Y+ X+Y- X-Y+ X-Y-)");
  }
  return m;
}

nlohmann::json kb_entries_json(const kb::KnowledgeBase& base) {
  nlohmann::json entries = nlohmann::json::array();
  for (std::size_t i = 0; i < base.size(); ++i) {
    const kb::Entry& e = base.entry(i);
    nlohmann::json p = nlohmann::json::array();
    for (Unorm v : e.pattern) p.push_back(static_cast<double>(v) / static_cast<double>(kUnormOne));
    entries.push_back({{"pattern", p}, {"motion", to_string(e.motion)}});
  }
  return entries;
}

nlohmann::json kb_document_json(const kb::KnowledgeBase& base) {
  nlohmann::json j;
  j["format"] = "ftskill-kb";
  j["version"] = kb::kImageVersion;
  j["kind"] = kb::to_string(base.kind());
  j["source"] = kb::to_string(base.source());
  j["entries"] = kb_entries_json(base);
  return j;
}

KbDocument read_kb_json(const nlohmann::json& j, const std::string& name) {
  KbDocument d;
  if (!j.is_object()) throw CommandError(kExitBadInput, name + ": not a JSON object");
  try {
    if (j.contains("acquisition") && j["acquisition"].is_object() && j["acquisition"].contains("entries")) {
      const nlohmann::json& a = j["acquisition"];
      if (!a["entries"].is_array()) throw CommandError(kExitBadInput, name + ": \"acquisition.entries\" must be an array");
      d.kind = kb::to_string(kb::Kind::kAcquired);
      d.source = kb::to_string(a.value("chamfered", true) ? kb::Source::kChamferedRules : kb::Source::kChamferlessRules);
      d.entries = kb_entries(a["entries"], name);
      return d;
    }
    if (j.value("format", "") != "ftskill-kb") {
      throw CommandError(kExitBadInput, name + ": no knowledge base in it (\"format\": \"ftskill-kb\" of `ftskill kb export "
                                               "--format json`, or \"acquisition.entries\" of `ftskill sim --kb acq --json`)");
    }
    if (j.value("version", 0) != kb::kImageVersion) throw CommandError(kExitBadInput, name + ": unsupported \"version\"");
    d.kind = j.value("kind", "");
    d.source = j.value("source", "");
    if (!j.contains("entries") || !j["entries"].is_array()) throw CommandError(kExitBadInput, name + ": \"entries\" array missing");
    d.entries = kb_entries(j["entries"], name);
  } catch (const nlohmann::json::exception& e) {
    throw CommandError(kExitBadInput, name + ": " + e.what());
  }
  return d;
}

}  // namespace ftskill::host
