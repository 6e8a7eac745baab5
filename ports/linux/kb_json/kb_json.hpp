// ports/linux/kb_json/kb_json.hpp — a knowledge base as JSON, the one reader and writer of it for
// `ftskill kb` and `ftskill sim` (host only).
//
// The document `ftskill kb export --format json` writes:
//   {"format": "ftskill-kb", "version": 1, "kind": "acquired", "source": "chamfered",
//    "entries": [{"pattern": [fx, fy, fz, mx, my, mz], "motion": "X+"}, ...]}
// (pattern values in [0,1], 0.5 = zero: docs/conventions.md, "Normalised wrench"; motions spelled as
// MotionPrimitive's to_string). The reader also takes the document `ftskill sim --kb acq --json`
// writes, whose "acquisition" object carries "entries" in the same form and "chamfered" (the
// rule set the acquisition used): kind acquired, source chamfered or chamferless.
//
// Errors throw host::CommandError with kExitBadInput and a message that starts with `name: ` and
// names the place: `entries[3].pattern[2]: 1.5 is outside [0,1]`, `entries[1].motion: 'Q' is not a
// motion primitive ...`. Nothing is returned from a document with an error.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kb/kb.hpp"

namespace ftskill::host {

struct KbDocument {
  std::vector<kb::Entry> entries;
  std::string kind;    // as written ("" when the document has none); parse with kb::parse_kind
  std::string source;  // likewise, kb::parse_source
};

// The "entries" array of `base`, and the whole ftskill-kb document.
nlohmann::json kb_entries_json(const kb::KnowledgeBase& base);
nlohmann::json kb_document_json(const kb::KnowledgeBase& base);

// Either form above; any number of entries (the caller checks the board's capacity).
KbDocument read_kb_json(const nlohmann::json& document, const std::string& name);

// One value of a pattern, [0,1] to the board's Unorm rounded to nearest, and one motion by its
// name; `where: ...` errors as above. Also what the CSV form of `ftskill kb` reads its fields with.
Unorm kb_value(double v, const std::string& where);
MotionPrimitive kb_motion(const std::string& text, const std::string& where);

}  // namespace ftskill::host
