// ports/linux/capture/dbc.cpp — DBC reader and signal decoder (see dbc.hpp).
#include "capture/dbc.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

namespace ftskill::capture {
namespace {

// A cursor over the text that knows its line and column, for error messages.
class Cursor {
 public:
  Cursor(const std::string& text, const std::string& name) : s_(text), name_(name) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw DbcError(name_ + ":" + std::to_string(line_) + ":" + std::to_string(col_) + ": " + what);
  }
  bool at_end() const { return i_ >= s_.size(); }
  char peek() const { return at_end() ? '\0' : s_[i_]; }
  void advance() {
    if (at_end()) return;
    if (s_[i_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++i_;
  }
  // Skips spaces, tabs and CRs, and newlines when `newlines`.
  void skip_space(bool newlines = true) {
    while (!at_end()) {
      const char c = s_[i_];
      if (c == ' ' || c == '\t' || c == '\r' || (newlines && c == '\n')) advance();
      else break;
    }
  }
  bool at_line_end() {
    skip_space(false);
    return at_end() || peek() == '\n';
  }
  static bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
  bool at_ident() {
    skip_space();
    return !at_end() && ident_char(peek());
  }
  std::string ident(const char* what) {
    skip_space();
    const std::size_t b = i_;
    while (!at_end() && ident_char(s_[i_])) advance();
    if (b == i_) fail(std::string("expected ") + what);
    return s_.substr(b, i_ - b);
  }
  void expect(char c, const char* what) {
    skip_space();
    if (peek() != c) fail(std::string("expected '") + c + "' " + what);
    advance();
  }
  bool accept(char c) {
    skip_space();
    if (peek() != c) return false;
    advance();
    return true;
  }
  double number(const char* what) {
    skip_space();
    const char* b = s_.c_str() + i_;
    char* e = nullptr;
    errno = 0;
    const double v = std::strtod(b, &e);
    if (e == b || errno == ERANGE || !std::isfinite(v)) fail(std::string("expected a number: ") + what);
    for (const char* q = b; q < e; ++q) advance();
    return v;
  }
  unsigned long long unsigned_int(const char* what) {
    skip_space();
    if (!std::isdigit(static_cast<unsigned char>(peek()))) fail(std::string("expected an unsigned integer: ") + what);
    unsigned long long v = 0;
    while (std::isdigit(static_cast<unsigned char>(peek()))) {
      if (v > 0xFFFFFFFFull) fail(std::string("integer out of range: ") + what);
      v = v * 10 + static_cast<unsigned>(peek() - '0');
      advance();
    }
    return v;
  }
  long long signed_int(const char* what) {
    skip_space();
    bool neg = false;
    if (peek() == '-') {
      neg = true;
      advance();
    }
    const auto v = static_cast<long long>(unsigned_int(what));
    return neg ? -v : v;
  }
  std::string quoted(const char* what) {
    skip_space();
    if (peek() != '"') fail(std::string("expected a quoted string: ") + what);
    advance();
    std::string out;
    for (;;) {
      if (at_end()) fail("string not closed");
      const char c = peek();
      advance();
      if (c == '"') break;
      if (c == '\\' && !at_end()) {
        out += peek();
        advance();
        continue;
      }
      out += c;
    }
    return out;
  }
  // Skips to just after the next ';' (strings respected).
  void skip_statement() {
    while (!at_end()) {
      const char c = peek();
      if (c == '"') {
        quoted("");
        continue;
      }
      advance();
      if (c == ';') return;
    }
  }
  void skip_line() {
    while (!at_end() && peek() != '\n') advance();
  }
  // Text of the current attribute value: a number or a string.
  std::string value_text() {
    skip_space();
    if (peek() == '"') return quoted("attribute value");
    const std::size_t b = i_;
    while (!at_end() && peek() != ';' && !std::isspace(static_cast<unsigned char>(peek()))) advance();
    return s_.substr(b, i_ - b);
  }
  int line() const { return line_; }
  int column() const { return col_; }
  std::string where() const { return name_ + ":" + std::to_string(line_) + ":" + std::to_string(col_) + ": "; }
  // True when the next token is on a later line and is a statement keyword: the statement before
  // it lacks its ';'.
  bool next_line_starts_statement() {
    std::size_t j = i_;
    bool newline = false;
    while (j < s_.size() && (s_[j] == ' ' || s_[j] == '\t' || s_[j] == '\r' || s_[j] == '\n')) newline |= s_[j++] == '\n';
    if (!newline && j < s_.size()) return false;
    std::size_t k = j;
    while (k < s_.size() && ident_char(s_[k])) ++k;
    return j == s_.size() || is_keyword(s_.substr(j, k - j));
  }
  // Ends a statement: its ';', or a warning when the next line starts another statement.
  void end_statement(const char* what, std::vector<std::string>& warnings) {
    skip_space(false);
    if (peek() == ';') {
      advance();
      return;
    }
    if (next_line_starts_statement()) {
      warnings.push_back(where() + "missing ';' ending " + what + " (taken as ended)");
      return;
    }
    skip_space();
    if (peek() == ';') {
      advance();
      return;
    }
    fail(std::string("expected ';' ending ") + what);
  }
  // After a statement that could not be read: skips to the next line that starts with a keyword.
  void resync() {
    while (!at_end()) {
      while (!at_end() && peek() != '\n') advance();
      if (at_end()) return;
      advance();
      std::size_t j = i_;
      while (j < s_.size() && (s_[j] == ' ' || s_[j] == '\t' || s_[j] == '\r')) ++j;
      std::size_t k = j;
      while (k < s_.size() && ident_char(s_[k])) ++k;
      if (k > j && is_keyword(s_.substr(j, k - j))) return;
    }
  }
  // Skips an unneeded statement to its ';', or to the next line starting with a keyword.
  void skip_statement_to_end(std::vector<std::string>& warnings, const std::string& kw) {
    while (!at_end()) {
      const char c = peek();
      if (c == '"') {
        quoted("");
        continue;
      }
      if (c == '\n' && next_line_starts_statement()) {
        warnings.push_back(where() + "missing ';' ending " + kw + " (taken as ended)");
        return;
      }
      advance();
      if (c == ';') return;
    }
  }
  static bool is_keyword(const std::string& w) {
    static const char* const kWords[] = {
        "VERSION", "NS_", "BS_", "BU_", "BO_", "SG_", "CM_", "BA_DEF_", "BA_DEF_DEF_", "BA_", "VAL_", "VAL_TABLE_",
        "SIG_VALTYPE_", "SG_MUL_VAL_", "BO_TX_BU_", "EV_", "ENVVAR_DATA_", "SIG_GROUP_", "SGTYPE_", "SGTYPE_VAL_",
        "SIG_TYPE_REF_", "BA_DEF_REL_", "BA_REL_", "BA_DEF_DEF_REL_", "BU_SG_REL_", "BU_EV_REL_", "BU_BO_REL_",
        "CAT_DEF_", "CAT_", "FILTER", "NS_DESC_", "EV_DATA_", "SIGTYPE_VALTYPE_", "BA_DEF_SGTYPE_", "BA_SGTYPE_",
        "SIG_TYPE_REF_"};
    for (const char* k : kWords) {
      if (w == k) return true;
    }
    return false;
  }

 private:
  const std::string& s_;
  const std::string& name_;
  std::size_t i_ = 0;
  int line_ = 1, col_ = 1;
};

// The bytes a signal touches; false (with `why`) when it cannot be decoded from the message.
bool place_signal(DbcSignal& s, unsigned message_length, std::string& why) {
  if (s.length == 0 || s.length > 64) {
    why = "signal " + s.name + ": length must be 1..64";
    return false;
  }
  if (s.little_endian) {
    if (s.start_bit + s.length > 512) {
      why = "signal " + s.name + " lies beyond 64 bytes";
      return false;
    }
    s.lowest_byte = s.start_bit / 8;
    s.highest_byte = (s.start_bit + s.length - 1) / 8;
  } else {
    s.be_msb = (s.start_bit / 8) * 8 + (7 - s.start_bit % 8);
    if (s.be_msb + s.length > 512) {
      why = "signal " + s.name + " lies beyond 64 bytes";
      return false;
    }
    s.lowest_byte = s.be_msb / 8;
    s.highest_byte = (s.be_msb + s.length - 1) / 8;
  }
  if (message_length > 0 && s.highest_byte >= message_length) {
    why = "signal " + s.name + " lies beyond the message's " + std::to_string(message_length) + " bytes";
    return false;
  }
  return true;
}

// Valid UTF-8? (Lead bytes C2..F4 and their continuation bytes; overlong three- and four-byte forms pass.)
bool is_utf8(const std::string& t) {
  std::size_t i = 0;
  while (i < t.size()) {
    const auto c = static_cast<unsigned char>(t[i]);
    const int n = c < 0x80 ? 0 : (c >= 0xC2 && c <= 0xDF) ? 1 : (c >= 0xE0 && c <= 0xEF) ? 2 : (c >= 0xF0 && c <= 0xF4) ? 3 : -1;
    if (n < 0 || i + static_cast<std::size_t>(n) >= t.size()) return false;  // a bad lead byte, or cut short
    for (int k = 1; k <= n; ++k) {
      if ((static_cast<unsigned char>(t[i + static_cast<std::size_t>(k)]) & 0xC0) != 0x80) return false;
    }
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

// Windows-1252 to UTF-8 (the five undefined bytes become U+FFFD).
std::string cp1252_to_utf8(const std::string& t) {
  static const std::uint16_t k80[32] = {0x20AC, 0xFFFD, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021,
                                        0x02C6, 0x2030, 0x0160, 0x2039, 0x0152, 0xFFFD, 0x017D, 0xFFFD,
                                        0xFFFD, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2013, 0x2014,
                                        0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0xFFFD, 0x017E, 0x0178};
  std::string out;
  out.reserve(t.size() + t.size() / 8);
  for (const char ch : t) {
    const auto c = static_cast<unsigned char>(ch);
    const unsigned u = c < 0x80 ? c : c < 0xA0 ? k80[c - 0x80] : c;
    if (u < 0x80) {
      out += static_cast<char>(u);
    } else if (u < 0x800) {
      out += static_cast<char>(0xC0 | (u >> 6));
      out += static_cast<char>(0x80 | (u & 0x3F));
    } else {
      out += static_cast<char>(0xE0 | (u >> 12));
      out += static_cast<char>(0x80 | ((u >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (u & 0x3F));
    }
  }
  return out;
}

DbcMessage* find_mut(Dbc& db, std::uint32_t raw_id) {
  const bool ext = (raw_id & 0x80000000u) != 0 || (raw_id & 0x1FFFFFFFu) > 0x7FFu;
  const std::uint32_t id = raw_id & 0x1FFFFFFFu;
  for (auto& m : db.messages) {
    if (m.id == id && m.extended == ext) return &m;
  }
  return nullptr;
}

DbcSignal* find_signal(DbcMessage* m, const std::string& name) {
  if (m == nullptr) return nullptr;
  for (auto& s : m->signals) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace


bool DbcMessage::present(std::size_t i, const std::uint8_t* data, std::size_t len) const {
  const DbcSignal* s = &signals[i];
  if (s->mux_switch == -1) return true;
  if (!s->fits(len)) return false;
  for (std::size_t depth = 0; depth <= signals.size(); ++depth) {  // the parser forbids cycles; bounded anyway
    if (s->mux_switch == -1) return true;
    if (s->mux_switch < 0) return false;
    const DbcSignal& sw = signals[static_cast<std::size_t>(s->mux_switch)];
    if (!sw.fits(len)) return false;
    const std::int64_t v = sw.raw(data, len);
    bool in = false;
    for (const auto& r : s->mux_ranges) in = in || (v >= r.first && v <= r.second);
    if (!in) return false;
    s = &sw;
  }
  return false;
}

namespace {
// Eight bytes as a little- or big-endian number (one load on the host's order, a byte swap on the other).
inline std::uint64_t load64(const std::uint8_t* p, bool little) {
  std::uint64_t w;
  std::memcpy(&w, p, sizeof w);
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  return little ? w : __builtin_bswap64(w);
#else
  return little ? __builtin_bswap64(w) : w;
#endif
}
}  // namespace

std::int64_t DbcSignal::raw(const std::uint8_t* data, std::size_t len) const {
  std::uint64_t v = 0;
  // The eight bytes from the signal's first byte hold it unless it spans nine (a 58..64-bit signal
  // off a byte boundary). Bytes past `len` read as zeros.
  const unsigned first = (little_endian ? start_bit : be_msb) - 8 * lowest_byte;
  if (first + length <= 64) {
    const std::uint8_t* w8 = data + lowest_byte;
    std::uint8_t window[8] = {};
    if (lowest_byte + 8 > len) {
      if (len > lowest_byte) std::memcpy(window, data + lowest_byte, len - lowest_byte);
      w8 = window;
    }
    const std::uint64_t w = load64(w8, little_endian);
    v = little_endian ? w >> first : w >> (64 - (first + length));
  } else if (little_endian) {
    for (unsigned b = 0; b < length; ++b) {
      const unsigned pos = start_bit + b;
      v |= static_cast<std::uint64_t>((data[pos / 8] >> (pos % 8)) & 1u) << b;
    }
  } else {
    for (unsigned b = 0; b < length; ++b) {
      const unsigned pos = be_msb + b;  // MSB-first numbering
      v = (v << 1) | ((data[pos / 8] >> (7 - pos % 8)) & 1u);
    }
  }
  if (length < 64) v &= (std::uint64_t{1} << length) - 1;
  if (is_signed && length < 64 && (v >> (length - 1)) & 1u) v |= ~((std::uint64_t{1} << length) - 1);
  return static_cast<std::int64_t>(v);
}

double DbcSignal::physical(std::int64_t r) const {
  if (float_kind == 1) {
    const auto bits = static_cast<std::uint32_t>(r);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return static_cast<double>(f) * factor + offset;
  }
  if (float_kind == 2) {
    double d;
    std::memcpy(&d, &r, sizeof d);
    return d * factor + offset;
  }
  const double x = is_signed ? static_cast<double>(r) : static_cast<double>(static_cast<std::uint64_t>(r));
  return x * factor + offset;
}

double DbcSignal::decode(const std::uint8_t* data, std::size_t len) const { return physical(raw(data, len)); }

const char* DbcSignal::value_name(std::int64_t r) const {
  const auto it = values.find(r);
  return it == values.end() ? nullptr : it->second.c_str();
}

int DbcMessage::signal_index(const std::string& n) const {
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

void Dbc::build_index() {
  by_key_.clear();
  for (std::size_t i = 0; i < messages.size(); ++i) {
    by_key_[messages[i].id | (messages[i].extended ? 0x80000000u : 0u)] = static_cast<int>(i);
  }
}
int Dbc::index_of(std::uint32_t id, bool extended) const {
  const auto it = by_key_.find(id | (extended ? 0x80000000u : 0u));
  return it == by_key_.end() ? -1 : it->second;
}
const DbcMessage* Dbc::find(std::uint32_t id, bool extended) const {
  const int i = index_of(id, extended);
  return i < 0 ? nullptr : &messages[static_cast<std::size_t>(i)];
}
const DbcMessage* Dbc::find(const std::string& n) const {
  for (const auto& m : messages) {
    if (m.name == n) return &m;
  }
  return nullptr;
}

namespace {

// One DBC file being read: the statements, each in its own function; a statement that throws
// DbcError is reported and skipped (see the header's "Defects").
class DbcReader {
 public:
  DbcReader(const std::string& text, const std::string& name, Dbc& db) : c_(text, name), db_(db), name_(name) {}

  void read() {
    for (;;) {
      c_.skip_space();
      if (c_.at_end()) break;
      try {
        statement();
      } catch (const DbcError& e) {
        db_.warnings.push_back(e.what());
        c_.resync();
      }
    }
    finish();
  }

 private:
  void warn(const std::string& what) { db_.warnings.push_back(c_.where() + what); }

  void statement() {
    if (!c_.at_ident()) c_.fail("expected a keyword");
    const std::string kw = c_.ident("a keyword");
    if (kw != "SG_") skipping_message_ = false;
    using Statement = void (DbcReader::*)();
    static const std::pair<const char*, Statement> kStatements[] = {
        {"VERSION", &DbcReader::version},        {"NS_", &DbcReader::namespace_block},
        {"BS_", &DbcReader::bit_timing},         {"BU_", &DbcReader::nodes},
        {"BO_", &DbcReader::message},            {"SG_", &DbcReader::signal},
        {"CM_", &DbcReader::comment},            {"VAL_", &DbcReader::values},
        {"VAL_TABLE_", &DbcReader::value_table}, {"SIG_VALTYPE_", &DbcReader::value_type},
        {"SG_MUL_VAL_", &DbcReader::multiplex_values}, {"BA_DEF_DEF_", &DbcReader::attribute_default},
        {"BA_", &DbcReader::attribute}};
    for (const auto& [word, read] : kStatements) {
      if (kw == word) {
        (this->*read)();
        return;
      }
    }
    // BA_DEF_, BO_TX_BU_, SIG_GROUP_, EV_, ENVVAR_DATA_, SGTYPE_ ...: not needed.
    c_.skip_statement_to_end(db_.warnings, kw);
  }

  void version() { db_.version = c_.quoted("the version"); }
  void bit_timing() {
    c_.expect(':', "after BS_");
    c_.skip_line();
  }
  void nodes() {
    c_.expect(':', "after BU_");
    while (!c_.at_line_end()) db_.nodes.push_back(c_.ident("a node name"));
  }
  void attribute_default() {
    const std::string attr = c_.quoted("attribute name");
    db_.attribute_defaults[attr] = c_.value_text();
    c_.end_statement("BA_DEF_DEF_", db_.warnings);
  }

  void namespace_block() {
    c_.expect(':', "after NS_");
    c_.skip_line();
    // The list of names is indented; it ends at the first line starting in column 1.
    for (;;) {
      if (c_.at_end()) break;
      c_.advance();  // the '\n'
      const char n = c_.peek();
      if (n == ' ' || n == '\t' || n == '\r' || n == '\n') {
        c_.skip_line();
        continue;
      }
      break;
    }
  }

  void message() {
    current_ = nullptr;
    skipping_message_ = true;  // until it is read: its signals go with it
    DbcMessage m;
    const unsigned long long raw_id = c_.unsigned_int("message id");
    m.extended = (raw_id & 0x80000000ull) != 0;
    m.id = static_cast<std::uint32_t>(raw_id & 0x1FFFFFFFull);
    m.name = c_.ident("the message name");
    c_.expect(':', "after the message name");
    m.length = static_cast<unsigned>(c_.unsigned_int("message length"));
    if (m.length > 64) c_.fail("message length above 64");
    if (c_.at_line_end()) {
      warn("message " + m.name + " has no transmitter");
    } else {
      m.transmitter = c_.ident("the transmitter");
    }
    if (raw_id == 0xC0000000ull || m.name == "VECTOR__INDEPENDENT_SIG_MSG") return;  // signals of no message
    if (!m.extended && m.id > 0x7FF) {
      warn("message " + m.name + ": id " + std::to_string(raw_id) + " above 0x7FF without bit 31, taken as extended");
      m.extended = true;
    }
    for (const auto& other : db_.messages) {
      if (other.id == m.id && other.extended == m.extended) {
        warn("message id of " + m.name + " used twice (by " + other.name + " before): " + m.name + " skipped");
        return;
      }
      if (other.name == m.name) warn("message name used twice: " + m.name);
    }
    db_.messages.push_back(std::move(m));
    current_ = &db_.messages.back();
    skipping_message_ = false;
  }

  void signal() {
    if (current_ == nullptr) {
      if (skipping_message_) {
        c_.skip_line();
        return;
      }
      c_.fail("SG_ outside a message");
    }
    DbcSignal s;
    s.name = c_.ident("the signal name");
    c_.skip_space();
    if (c_.peek() != ':') {
      const std::string mux = c_.ident("a multiplexer marker or ':'");
      if (mux == "M") {
        s.multiplexor = true;
      } else if (mux.size() > 1 && mux[0] == 'm' && std::isdigit(static_cast<unsigned char>(mux[1]))) {
        std::size_t k = 1;
        while (k < mux.size() && std::isdigit(static_cast<unsigned char>(mux[k]))) ++k;
        if (k < mux.size() && !(k + 1 == mux.size() && mux[k] == 'M')) c_.fail("bad multiplexer marker " + mux);
        if (k > 19) c_.fail("multiplexer value out of range in " + mux);
        s.multiplexed_by = std::stoll(mux.substr(1, k - 1));
        s.multiplexor = k < mux.size();  // mNM: multiplexed and itself a switch
      } else {
        c_.fail("bad multiplexer marker " + mux);
      }
    }
    c_.expect(':', "after the signal name");
    s.start_bit = static_cast<unsigned>(c_.unsigned_int("start bit"));
    c_.expect('|', "between start bit and length");
    s.length = static_cast<unsigned>(c_.unsigned_int("signal length"));
    c_.expect('@', "before the byte order");
    c_.skip_space();
    if (c_.peek() == '1') s.little_endian = true;
    else if (c_.peek() == '0') s.little_endian = false;
    else c_.fail("byte order must be 0 (Motorola) or 1 (Intel)");
    c_.advance();
    if (c_.peek() == '+') s.is_signed = false;
    else if (c_.peek() == '-') s.is_signed = true;
    else c_.fail("expected + (unsigned) or - (signed)");
    c_.advance();
    c_.expect('(', "before factor,offset");
    s.factor = c_.number("factor");
    c_.expect(',', "between factor and offset");
    s.offset = c_.number("offset");
    c_.expect(')', "after factor,offset");
    c_.expect('[', "before [min|max]");
    s.minimum = c_.number("minimum");
    c_.expect('|', "between minimum and maximum");
    s.maximum = c_.number("maximum");
    c_.expect(']', "after [min|max]");
    s.unit = c_.quoted("unit");
    while (!c_.at_line_end()) {
      if (c_.peek() == ',') {
        c_.advance();
        continue;
      }
      s.receivers.push_back(c_.ident("a receiver"));
    }
    if (current_->signal_index(s.name) >= 0) {
      warn("signal name used twice in " + current_->name + ": " + s.name + " (the second skipped)");
      return;
    }
    std::string why;
    if (!place_signal(s, current_->length, why)) {
      warn(why + " (skipped)");
      return;
    }
    if (s.multiplexor && s.multiplexed_by < 0) {
      if (current_->multiplexor >= 0) {
        warn("a second multiplexor M in " + current_->name + ": " + s.name + " skipped");
        return;
      }
      current_->multiplexor = static_cast<int>(current_->signals.size());
    }
    current_->signals.push_back(std::move(s));
  }

  DbcMessage* message_by_id() { return find_mut(db_, static_cast<std::uint32_t>(c_.unsigned_int("message id"))); }

  void comment() {
    c_.skip_space();
    if (c_.peek() == '"') {
      c_.quoted("comment");
    } else {
      const std::string what = c_.ident("BO_, SG_, BU_ or EV_");
      if (what == "BO_") {
        DbcMessage* m = message_by_id();
        const std::string t = c_.quoted("comment");
        if (m != nullptr) m->comment = t;
      } else if (what == "SG_") {
        DbcMessage* m = message_by_id();
        const std::string sig = c_.ident("signal name");
        const std::string t = c_.quoted("comment");
        if (DbcSignal* s = find_signal(m, sig)) s->comment = t;
      } else if (what == "BU_" || what == "EV_") {
        c_.ident("a name");
        c_.quoted("comment");
      } else {
        c_.fail("CM_ on " + what + " (expected BO_, SG_, BU_ or EV_)");
      }
    }
    c_.end_statement("CM_", db_.warnings);
  }

  // True at the ';' ending a list of items (consumed), or, with a warning, at the end of the text
  // or at a word where an item should be: the next statement's keyword.
  bool list_ended(const char* what) {
    c_.skip_space();
    if (c_.peek() == ';') {
      c_.advance();
      return true;
    }
    if (c_.at_end() || std::isalpha(static_cast<unsigned char>(c_.peek())) || c_.peek() == '_') {
      warn(std::string("missing ';' ending ") + what + " (taken as ended)");
      return true;
    }
    return false;
  }

  void value_pairs(std::map<std::int64_t, std::string>* into, const char* what) {
    while (!list_ended(what)) {
      const long long v = c_.signed_int("value");
      const std::string t = c_.quoted("value description");
      if (into != nullptr) (*into)[v] = t;
    }
  }

  void values() {
    c_.skip_space();
    if (!std::isdigit(static_cast<unsigned char>(c_.peek()))) {  // VAL_ of an environment variable
      c_.skip_statement_to_end(db_.warnings, "VAL_");
      return;
    }
    DbcMessage* m = message_by_id();
    const std::string sig = c_.ident("signal name");
    DbcSignal* s = find_signal(m, sig);
    c_.skip_space();
    if (std::isalpha(static_cast<unsigned char>(c_.peek())) || c_.peek() == '_') {  // the name of a VAL_TABLE_
      const std::string table = c_.ident("a value table name");
      const auto it = db_.value_tables.find(table);
      if (it == db_.value_tables.end()) warn("VAL_ names an undefined value table " + table);
      else if (s != nullptr) s->values = it->second;
      c_.end_statement("VAL_", db_.warnings);
      return;
    }
    value_pairs(s != nullptr ? &s->values : nullptr, "VAL_");
  }

  void value_table() {
    const std::string name = c_.ident("a value table name");
    value_pairs(&db_.value_tables[name], "VAL_TABLE_");
  }

  void value_type() {
    DbcMessage* m = message_by_id();
    const std::string sig = c_.ident("signal name");
    c_.accept(':');
    const auto kind = c_.unsigned_int("value type");
    c_.end_statement("SIG_VALTYPE_", db_.warnings);
    if (kind > 2) {
      warn("SIG_VALTYPE_ must be 0, 1 or 2 (" + sig + " left an integer)");
      return;
    }
    if (DbcSignal* s = find_signal(m, sig)) {
      if ((kind == 1 && s->length != 32) || (kind == 2 && s->length != 64)) {
        warn("float signal with the wrong length: " + sig + " (" + std::to_string(s->length) + " bits; left an integer)");
        return;
      }
      s->float_kind = static_cast<int>(kind);
    }
  }

  // SG_MUL_VAL_ id signal switch lo-hi, lo-hi ... ;
  void multiplex_values() {
    DbcMessage* m = message_by_id();
    const std::string sig = c_.ident("signal name");
    const std::string sw = c_.ident("the switch's name");
    std::vector<std::pair<std::int64_t, std::int64_t>> ranges;
    while (!list_ended("SG_MUL_VAL_")) {
      if (c_.peek() == ',') {
        c_.advance();
        continue;
      }
      const auto lo = static_cast<std::int64_t>(c_.unsigned_int("range start"));
      c_.expect('-', "in a range lo-hi");
      const auto hi = static_cast<std::int64_t>(c_.unsigned_int("range end"));
      ranges.emplace_back(lo, hi);
    }
    if (m == nullptr) return;
    const int si = m->signal_index(sig), wi = m->signal_index(sw);
    if (si < 0 || wi < 0) {
      warn("SG_MUL_VAL_ names a signal " + (si < 0 ? sig : sw) + " that " + m->name + " does not have");
      return;
    }
    if (!m->signals[static_cast<std::size_t>(wi)].multiplexor) {
      warn("SG_MUL_VAL_: " + sw + " is not a multiplexor (M or mNM) in " + m->name);
      return;
    }
    explicit_mux_.push_back({static_cast<std::size_t>(m - db_.messages.data()), si, wi, std::move(ranges)});
  }

  void attribute() {
    const std::string attr = c_.quoted("attribute name");
    c_.skip_space();
    if (c_.peek() == '"' || c_.peek() == '-' || std::isdigit(static_cast<unsigned char>(c_.peek()))) {
      c_.value_text();  // network attribute
    } else {
      const std::string what = c_.ident("BO_, SG_, BU_ or EV_");
      if (what == "BO_") {
        DbcMessage* m = message_by_id();
        const std::string v = c_.value_text();
        if (m != nullptr) m->attributes[attr] = v;
      } else if (what == "SG_") {
        DbcMessage* m = message_by_id();
        const std::string sig = c_.ident("signal name");
        const std::string v = c_.value_text();
        if (DbcSignal* s = find_signal(m, sig)) s->attributes[attr] = v;
      } else {
        c_.skip_statement_to_end(db_.warnings, "BA_");
        return;
      }
    }
    c_.end_statement("BA_", db_.warnings);
  }

  // Each multiplexed signal's switch and values: SG_MUL_VAL_ where the file has it, else the
  // message's `M` with [N, N]. A chain that loops is cut with a warning.
  void finish() {
    for (auto& m : db_.messages) {
      for (auto& s : m.signals) {
        if (s.multiplexed_by < 0) continue;
        s.mux_switch = m.multiplexor >= 0 && &m.signals[static_cast<std::size_t>(m.multiplexor)] != &s ? m.multiplexor : -2;
        s.mux_ranges = {{s.multiplexed_by, s.multiplexed_by}};
      }
    }
    for (auto& e : explicit_mux_) {
      if (e.signal == e.switch_index) continue;
      DbcSignal& s = db_.messages[e.message].signals[static_cast<std::size_t>(e.signal)];
      s.mux_switch = e.switch_index;
      s.mux_ranges = e.ranges;
      if (s.multiplexed_by < 0) s.multiplexed_by = e.ranges.empty() ? 0 : e.ranges.front().first;
    }
    for (auto& m : db_.messages) {
      for (std::size_t i = 0; i < m.signals.size(); ++i) {
        DbcSignal& s = m.signals[i];
        if (s.mux_switch == -2) {
          db_.warnings.push_back(name_ + ": " + m.name + "." + s.name + " is multiplexed (m" + std::to_string(s.multiplexed_by) +
                                 ") but the message has no multiplexor (M): never decoded");
        }
        int at = s.mux_switch;
        for (std::size_t depth = 0; at >= 0; ++depth) {
          if (static_cast<std::size_t>(at) == i || depth > m.signals.size()) {
            db_.warnings.push_back(name_ + ": " + m.name + "." + s.name + ": its multiplexors form a loop: never decoded");
            s.mux_switch = -2;
            break;
          }
          at = m.signals[static_cast<std::size_t>(at)].mux_switch;
        }
      }
    }
    db_.build_index();
  }

  struct ExplicitMux {
    std::size_t message;  // index: later BO_ move the messages
    int signal, switch_index;
    std::vector<std::pair<std::int64_t, std::int64_t>> ranges;
  };
  Cursor c_;
  Dbc& db_;
  const std::string& name_;
  DbcMessage* current_ = nullptr;
  bool skipping_message_ = false;  // the BO_ before could not be read: its SG_ lines go with it
  std::vector<ExplicitMux> explicit_mux_;
};

}  // namespace

Dbc parse_dbc(const std::string& raw, const std::string& name) {
  Dbc db;
  db.name = name;
  std::string text = raw.compare(0, 3, "\xEF\xBB\xBF") == 0 ? raw.substr(3) : raw;
  if (is_utf8(text)) {
    db.encoding = "UTF-8";
  } else {
    db.encoding = "Windows-1252";
    text = cp1252_to_utf8(text);
  }
  db.messages.reserve(64);
  DbcReader reader(text, name, db);
  reader.read();
  return db;
}

Dbc parse_dbc_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DbcError("cannot open " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_dbc(ss.str(), path);
}

}  // namespace ftskill::capture
