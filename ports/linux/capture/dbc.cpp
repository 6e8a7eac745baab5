// ports/linux/capture/dbc.cpp — DBC reader and signal decoder (see dbc.hpp).
#include "capture/dbc.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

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

 private:
  const std::string& s_;
  const std::string& name_;
  std::size_t i_ = 0;
  int line_ = 1, col_ = 1;
};

void finish_signal(Cursor& c, DbcSignal& s, unsigned message_length) {
  if (s.length == 0 || s.length > 64) c.fail("signal " + s.name + ": length must be 1..64");
  if (s.little_endian) {
    if (s.start_bit + s.length > 512) c.fail("signal " + s.name + " lies beyond 64 bytes");
    s.lowest_byte = s.start_bit / 8;
    s.highest_byte = (s.start_bit + s.length - 1) / 8;
  } else {
    s.be_msb = (s.start_bit / 8) * 8 + (7 - s.start_bit % 8);
    if (s.be_msb + s.length > 512) c.fail("signal " + s.name + " lies beyond 64 bytes");
    s.lowest_byte = s.be_msb / 8;
    s.highest_byte = (s.be_msb + s.length - 1) / 8;
  }
  if (message_length > 0 && s.highest_byte >= message_length && message_length <= 64) {
    c.fail("signal " + s.name + " lies beyond the message's " + std::to_string(message_length) + " bytes");
  }
}

DbcMessage* find_mut(Dbc& db, std::uint32_t raw_id) {
  const bool ext = (raw_id & 0x80000000u) != 0;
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

bool DbcSignal::fits(std::size_t len) const { return highest_byte < len; }

bool DbcMessage::present(std::size_t i, const std::uint8_t* data, std::size_t len) const {
  const DbcSignal& s = signals[i];
  if (s.multiplexed_by < 0) return true;
  const DbcSignal& mux = signals[static_cast<std::size_t>(multiplexor)];
  return mux.fits(len) && mux.raw(data, len) == s.multiplexed_by && s.fits(len);
}

std::int64_t DbcSignal::raw(const std::uint8_t* data, std::size_t len) const {
  std::uint64_t v = 0;
  if (highest_byte < 8) {
    std::uint8_t padded[8] = {};
    if (len < 8) {
      std::memcpy(padded, data, len);
      data = padded;
    }
    std::uint64_t w = 0;
    if (little_endian) {
      for (int i = 7; i >= 0; --i) w = (w << 8) | data[i];
      v = w >> start_bit;
    } else {
      for (int i = 0; i < 8; ++i) w = (w << 8) | data[i];
      v = w >> (64 - (be_msb + length));
    }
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
  (void)len;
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

Dbc parse_dbc(const std::string& text, const std::string& name) {
  Dbc db;
  Cursor c(text, name);
  DbcMessage* current = nullptr;
  for (;;) {
    c.skip_space();
    if (c.at_end()) break;
    const std::string kw = c.ident("a keyword");
    if (kw == "VERSION") {
      db.version = c.quoted("the version");
    } else if (kw == "NS_") {
      c.expect(':', "after NS_");
      c.skip_line();
      // The list of names is indented; it ends at the first line starting in column 1.
      for (;;) {
        if (c.at_end()) break;
        c.advance();  // the '\n'
        const char n = c.peek();
        if (n == ' ' || n == '\t' || n == '\r' || n == '\n') {
          c.skip_line();
          continue;
        }
        break;
      }
    } else if (kw == "BS_") {
      c.expect(':', "after BS_");
      c.skip_line();
    } else if (kw == "BU_") {
      c.expect(':', "after BU_");
      while (!c.at_line_end()) db.nodes.push_back(c.ident("a node name"));
    } else if (kw == "BO_") {
      DbcMessage m;
      const unsigned long long raw_id = c.unsigned_int("message id");
      m.extended = (raw_id & 0x80000000ull) != 0;
      m.id = static_cast<std::uint32_t>(raw_id & 0x1FFFFFFFull);
      if (!m.extended && m.id > 0x7FF) c.fail("standard message id above 0x7FF (extended ids need bit 31)");
      m.name = c.ident("the message name");
      c.expect(':', "after the message name");
      m.length = static_cast<unsigned>(c.unsigned_int("message length"));
      if (m.length > 64) c.fail("message length above 64");
      m.transmitter = c.ident("the transmitter");
      for (const auto& other : db.messages) {
        if (other.id == m.id && other.extended == m.extended) c.fail("message id used twice (" + other.name + ")");
        if (other.name == m.name) c.fail("message name used twice: " + m.name);
      }
      db.messages.push_back(std::move(m));
      current = &db.messages.back();
    } else if (kw == "SG_") {
      if (current == nullptr) c.fail("SG_ outside a message");
      DbcSignal s;
      s.name = c.ident("the signal name");
      c.skip_space();
      if (c.peek() != ':') {
        const std::string mux = c.ident("a multiplexer marker or ':'");
        if (mux == "M") {
          if (current->multiplexor >= 0) c.fail("a second multiplexor in " + current->name);
          s.multiplexor = true;
        } else if (mux.size() > 1 && mux[0] == 'm' && mux.find_first_not_of("0123456789", 1) == std::string::npos) {
          s.multiplexed_by = std::stoll(mux.substr(1));
        } else {
          c.fail("extended multiplexing is not supported (" + mux + ")");
        }
      }
      c.expect(':', "after the signal name");
      s.start_bit = static_cast<unsigned>(c.unsigned_int("start bit"));
      c.expect('|', "between start bit and length");
      s.length = static_cast<unsigned>(c.unsigned_int("signal length"));
      c.expect('@', "before the byte order");
      c.skip_space();
      if (c.peek() == '1') s.little_endian = true;
      else if (c.peek() == '0') s.little_endian = false;
      else c.fail("byte order must be 0 (Motorola) or 1 (Intel)");
      c.advance();
      if (c.peek() == '+') s.is_signed = false;
      else if (c.peek() == '-') s.is_signed = true;
      else c.fail("expected + (unsigned) or - (signed)");
      c.advance();
      c.expect('(', "before factor,offset");
      s.factor = c.number("factor");
      c.expect(',', "between factor and offset");
      s.offset = c.number("offset");
      c.expect(')', "after factor,offset");
      c.expect('[', "before [min|max]");
      s.minimum = c.number("minimum");
      c.expect('|', "between minimum and maximum");
      s.maximum = c.number("maximum");
      c.expect(']', "after [min|max]");
      s.unit = c.quoted("unit");
      while (!c.at_line_end()) {
        if (c.peek() == ',') {
          c.advance();
          continue;
        }
        s.receivers.push_back(c.ident("a receiver"));
      }
      if (current->signal_index(s.name) >= 0) c.fail("signal name used twice in " + current->name + ": " + s.name);
      finish_signal(c, s, current->length);
      if (s.multiplexor) current->multiplexor = static_cast<int>(current->signals.size());
      current->signals.push_back(std::move(s));
    } else if (kw == "CM_") {
      c.skip_space();
      if (c.peek() == '"') {
        c.quoted("comment");
      } else {
        const std::string what = c.ident("BO_, SG_, BU_ or EV_");
        if (what == "BO_") {
          DbcMessage* m = find_mut(db, static_cast<std::uint32_t>(c.unsigned_int("message id")));
          const std::string t = c.quoted("comment");
          if (m != nullptr) m->comment = t;
        } else if (what == "SG_") {
          DbcMessage* m = find_mut(db, static_cast<std::uint32_t>(c.unsigned_int("message id")));
          const std::string sig = c.ident("signal name");
          const std::string t = c.quoted("comment");
          if (DbcSignal* s = find_signal(m, sig)) s->comment = t;
        } else {
          c.skip_statement();
          continue;
        }
      }
      c.expect(';', "ending CM_");
    } else if (kw == "VAL_") {
      DbcMessage* m = find_mut(db, static_cast<std::uint32_t>(c.unsigned_int("message id")));
      const std::string sig = c.ident("signal name");
      DbcSignal* s = find_signal(m, sig);
      while (!c.accept(';')) {
        if (c.at_end()) c.fail("VAL_ not ended by ';'");
        const long long v = c.signed_int("value");
        const std::string t = c.quoted("value description");
        if (s != nullptr) s->values[v] = t;
      }
    } else if (kw == "SIG_VALTYPE_") {
      DbcMessage* m = find_mut(db, static_cast<std::uint32_t>(c.unsigned_int("message id")));
      const std::string sig = c.ident("signal name");
      c.accept(':');
      const auto kind = c.unsigned_int("value type");
      if (kind > 2) c.fail("SIG_VALTYPE_ must be 0, 1 or 2");
      c.expect(';', "ending SIG_VALTYPE_");
      if (DbcSignal* s = find_signal(m, sig)) {
        if ((kind == 1 && s->length != 32) || (kind == 2 && s->length != 64)) c.fail("float signal with the wrong length: " + sig);
        s->float_kind = static_cast<int>(kind);
      }
    } else if (kw == "BA_DEF_DEF_") {
      const std::string attr = c.quoted("attribute name");
      db.attribute_defaults[attr] = c.value_text();
      c.expect(';', "ending BA_DEF_DEF_");
    } else if (kw == "BA_") {
      const std::string attr = c.quoted("attribute name");
      c.skip_space();
      if (c.peek() == '"' || c.peek() == '-' || std::isdigit(static_cast<unsigned char>(c.peek()))) {
        c.value_text();  // network attribute
      } else {
        const std::string what = c.ident("BO_, SG_, BU_ or EV_");
        if (what == "BO_") {
          DbcMessage* m = find_mut(db, static_cast<std::uint32_t>(c.unsigned_int("message id")));
          const std::string v = c.value_text();
          if (m != nullptr) m->attributes[attr] = v;
        } else if (what == "SG_") {
          DbcMessage* m = find_mut(db, static_cast<std::uint32_t>(c.unsigned_int("message id")));
          const std::string sig = c.ident("signal name");
          const std::string v = c.value_text();
          if (DbcSignal* s = find_signal(m, sig)) s->attributes[attr] = v;
        } else {
          c.skip_statement();
          continue;
        }
      }
      c.expect(';', "ending BA_");
    } else if (kw == "SG_MUL_VAL_") {
      c.fail("extended multiplexing (SG_MUL_VAL_) is not supported");
    } else {
      // BA_DEF_, VAL_TABLE_, BO_TX_BU_, SIG_GROUP_, EV_, ENVVAR_DATA_, SGTYPE_ ...: not needed.
      c.skip_statement();
    }
  }
  for (const DbcMessage& m : db.messages) {
    for (const DbcSignal& sig : m.signals) {
      if (sig.multiplexed_by >= 0 && m.multiplexor < 0) {
        throw DbcError(name + ": " + m.name + "." + sig.name + " is multiplexed (m" +
                       std::to_string(sig.multiplexed_by) + ") but the message has no multiplexor (M)");
      }
    }
  }
  db.build_index();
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
