#include "ft_config/ft_config.hpp"

#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include <toml++/toml.h>

namespace ftskill::host {

namespace {

class Reader {
 public:
  explicit Reader(const std::string& name) : name_(name) {}

  [[noreturn]] void fail(const toml::source_region& at, const std::string& what) const {
    throw ConfigError(name_, at.begin.line, at.begin.column, what);
  }

  double number(const toml::node& n, const std::string& key) const {
    if (auto i = n.as_integer()) return static_cast<double>(i->get());
    if (auto f = n.as_floating_point()) return f->get();
    fail(n.source(), key + ": expected a number");
  }
  float real(const toml::node& n, const std::string& key) const {
    const double v = number(n, key);
    if (std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max())) fail(n.source(), key + ": out of float range");
    return static_cast<float>(v);
  }
  std::int64_t integer(const toml::node& n, const std::string& key, std::int64_t lo, std::int64_t hi) const {
    auto i = n.as_integer();
    if (!i) fail(n.source(), key + ": expected an integer");
    const std::int64_t v = i->get();
    if (v < lo || v > hi) fail(n.source(), key + ": " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool boolean(const toml::node& n, const std::string& key) const {
    auto b = n.as_boolean();
    if (!b) fail(n.source(), key + ": expected true or false");
    return b->get();
  }
  const toml::array& array(const toml::node& n, const std::string& key, std::size_t lo, std::size_t hi) const {
    auto a = n.as_array();
    if (!a) fail(n.source(), key + ": expected an array");
    if (a->size() < lo || a->size() > hi) {
      fail(n.source(), key + ": expected " + (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)) +
                           " values, found " + std::to_string(a->size()));
    }
    return *a;
  }
  void reals(const toml::node& n, const std::string& key, float* out, std::size_t count) const {
    const toml::array& a = array(n, key, count, count);
    for (std::size_t i = 0; i < count; ++i) out[i] = real(a[i], key + "[" + std::to_string(i) + "]");
  }
  // A number for every entry, or an array of `count`.
  void scalar_or_array(const toml::node& n, const std::string& key, float* out, std::size_t count) const {
    if (n.is_array()) {
      reals(n, key, out, count);
    } else {
      const float v = real(n, key);
      for (std::size_t i = 0; i < count; ++i) out[i] = v;
    }
  }
  const toml::table& table(const toml::node& n, const std::string& key) const {
    auto t = n.as_table();
    if (!t) fail(n.source(), key + ": expected a table [" + key + "]");
    return *t;
  }

  using Handler = std::function<void(const toml::node&, const std::string&)>;
  void each(const toml::table& t, const std::string& prefix, const std::map<std::string, Handler>& handlers) const {
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      const auto h = handlers.find(key);
      if (h == handlers.end()) fail(k.source(), "unknown key '" + prefix + key + "'");
      h->second(v, prefix + key);
    }
  }

 private:
  std::string name_;
};

}  // namespace

ft::FtConfig parse_ft_config(const std::string& text, const std::string& name, const ft::FtConfig& base) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ConfigError(name, e.source().begin.line, e.source().begin.column, std::string(e.description()));
  }
  const Reader r(name);
  ft::FtConfig c = base;
  bool have_matrix = false, have_diagonal = false;
  float cpf = 0.0f, cpt = 0.0f;
  const toml::node* matrix_node = nullptr;
  const toml::node* offsets_node = nullptr;
  const toml::node* cal_node = nullptr;
  int channels = -1;
  constexpr std::int64_t kI32Min = std::numeric_limits<std::int32_t>::min();
  constexpr std::int64_t kI32Max = std::numeric_limits<std::int32_t>::max();

  r.each(root, "", {
    {"sample_rate_hz", [&](const toml::node& n, const std::string& k) { c.filter.sample_rate_hz = r.real(n, k); }},
    {"calibration", [&](const toml::node& n, const std::string& k) {
       cal_node = &n;
       r.each(r.table(n, k), k + ".", {
         {"channels", [&](const toml::node& v, const std::string& kk) { channels = static_cast<int>(r.integer(v, kk, 6, 8)); }},
         {"matrix", [&](const toml::node& v, const std::string&) { matrix_node = &v; have_matrix = true; }},
         {"offsets", [&](const toml::node& v, const std::string&) { offsets_node = &v; }},
         {"counts_per_force", [&](const toml::node& v, const std::string& kk) { cpf = r.real(v, kk); have_diagonal = true; }},
         {"counts_per_torque", [&](const toml::node& v, const std::string& kk) { cpt = r.real(v, kk); have_diagonal = true; }},
       });
     }},
    {"filter", [&](const toml::node& n, const std::string& k) {
       r.each(r.table(n, k), k + ".", {
         {"cutoff_hz", [&](const toml::node& v, const std::string& kk) { r.scalar_or_array(v, kk, c.filter.cutoff_hz, 6); }},
       });
     }},
    {"tare", [&](const toml::node& n, const std::string& k) {
       ft::TareConfig& t = c.tare;
       r.each(r.table(n, k), k + ".", {
         {"window_samples", [&](const toml::node& v, const std::string& kk) { t.window_samples = static_cast<std::uint32_t>(r.integer(v, kk, 1, 1000000)); }},
         {"at_startup", [&](const toml::node& v, const std::string& kk) { t.at_startup = r.boolean(v, kk); }},
         {"stillness_force_n", [&](const toml::node& v, const std::string& kk) { t.stillness_force_n = r.real(v, kk); }},
         {"stillness_torque_nm", [&](const toml::node& v, const std::string& kk) { t.stillness_torque_nm = r.real(v, kk); }},
         {"contact_force_n", [&](const toml::node& v, const std::string& kk) { t.contact_force_n = r.real(v, kk); }},
         {"contact_torque_nm", [&](const toml::node& v, const std::string& kk) { t.contact_torque_nm = r.real(v, kk); }},
         {"drift_action", [&](const toml::node& v, const std::string& kk) {
            auto s = v.as_string();
            const std::string a = s ? s->get() : std::string();
            if (a == "off") t.drift_action = ft::DriftAction::kOff;
            else if (a == "warn") t.drift_action = ft::DriftAction::kWarn;
            else if (a == "retare") t.drift_action = ft::DriftAction::kRetare;
            else r.fail(v.source(), kk + ": expected \"off\", \"warn\" or \"retare\"");
          }},
         {"drift_window_samples", [&](const toml::node& v, const std::string& kk) { t.drift_window_samples = static_cast<std::uint32_t>(r.integer(v, kk, 1, 1000000)); }},
         {"drift_force_n", [&](const toml::node& v, const std::string& kk) { t.drift_force_n = r.real(v, kk); }},
         {"drift_torque_nm", [&](const toml::node& v, const std::string& kk) { t.drift_torque_nm = r.real(v, kk); }},
       });
     }},
    {"tool_frame", [&](const toml::node& n, const std::string& k) {
       r.each(r.table(n, k), k + ".", {
         {"rotation", [&](const toml::node& v, const std::string& kk) {
            const toml::array& rows = r.array(v, kk, 3, 3);
            for (std::size_t i = 0; i < 3; ++i) r.reals(rows[i], kk + "[" + std::to_string(i) + "]", c.tool_frame.rotation[i], 3);
          }},
         {"origin_m", [&](const toml::node& v, const std::string& kk) { r.reals(v, kk, c.tool_frame.origin_m, 3); }},
       });
     }},
    {"tool_load", [&](const toml::node& n, const std::string& k) {
       ft::ToolLoadConfig& t = c.tool_load;
       r.each(r.table(n, k), k + ".", {
         {"mass_kg", [&](const toml::node& v, const std::string& kk) { t.mass_kg = r.real(v, kk); }},
         {"com_m", [&](const toml::node& v, const std::string& kk) { r.reals(v, kk, t.com_m, 3); }},
         {"gravity_dir", [&](const toml::node& v, const std::string& kk) { r.reals(v, kk, t.gravity_dir, 3); }},
         {"gravity_from_robot", [&](const toml::node& v, const std::string& kk) { t.gravity_from_robot = r.boolean(v, kk); }},
       });
     }},
    {"limits", [&](const toml::node& n, const std::string& k) {
       ft::OverloadConfig& o = c.overload;
       r.each(r.table(n, k), k + ".", {
         {"force_n", [&](const toml::node& v, const std::string& kk) { r.scalar_or_array(v, kk, o.limit, 3); }},
         {"torque_nm", [&](const toml::node& v, const std::string& kk) { r.scalar_or_array(v, kk, o.limit + 3, 3); }},
         {"rail_low", [&](const toml::node& v, const std::string& kk) { o.rail_low = static_cast<std::int32_t>(r.integer(v, kk, kI32Min, kI32Max)); }},
         {"rail_high", [&](const toml::node& v, const std::string& kk) { o.rail_high = static_cast<std::int32_t>(r.integer(v, kk, kI32Min, kI32Max)); }},
       });
     }},
    {"normalisation", [&](const toml::node& n, const std::string& k) {
       ft::NormalisationConfig& m = c.normalisation;
       r.each(r.table(n, k), k + ".", {
         {"full_scale_force_n", [&](const toml::node& v, const std::string& kk) { r.scalar_or_array(v, kk, m.full_scale, 3); }},
         {"full_scale_torque_nm", [&](const toml::node& v, const std::string& kk) { r.scalar_or_array(v, kk, m.full_scale + 3, 3); }},
         {"merit_scale", [&](const toml::node& v, const std::string& kk) { m.merit_scale = r.real(v, kk); }},
       });
     }},
    {"health", [&](const toml::node& n, const std::string& k) {
       ft::HealthConfig& h = c.health;
       r.each(r.table(n, k), k + ".", {
         {"count_min", [&](const toml::node& v, const std::string& kk) { h.count_min = static_cast<std::int32_t>(r.integer(v, kk, kI32Min, kI32Max)); }},
         {"count_max", [&](const toml::node& v, const std::string& kk) { h.count_max = static_cast<std::int32_t>(r.integer(v, kk, kI32Min, kI32Max)); }},
         {"max_abs_force_n", [&](const toml::node& v, const std::string& kk) { h.max_abs_force_n = r.real(v, kk); }},
         {"max_abs_torque_nm", [&](const toml::node& v, const std::string& kk) { h.max_abs_torque_nm = r.real(v, kk); }},
         {"stuck_window", [&](const toml::node& v, const std::string& kk) { h.stuck_window = static_cast<std::uint32_t>(r.integer(v, kk, 0, 1000000)); }},
         {"stuck_noise", [&](const toml::node& v, const std::string& kk) { h.stuck_noise = r.real(v, kk); }},
         {"device_status_fault_mask", [&](const toml::node& v, const std::string& kk) { h.device_status_fault_mask = static_cast<std::uint16_t>(r.integer(v, kk, 0, 0xFFFF)); }},
       });
     }},
  });

  if (have_matrix && have_diagonal) r.fail(cal_node->source(), "calibration: give either matrix/offsets or counts_per_force/counts_per_torque, not both");
  if (have_diagonal) {
    if (cpf == 0.0f || cpt == 0.0f) r.fail(cal_node->source(), "calibration: counts_per_force and counts_per_torque are both needed and non-zero");
    c.calibration = ft::diagonal_calibration(cpf, cpt);
  }
  if (have_matrix) {
    ft::CalibrationConfig cal;
    const toml::array& rows = r.array(*matrix_node, "calibration.matrix", 6, 6);
    const std::size_t n = channels > 0 ? static_cast<std::size_t>(channels) : (rows[0].as_array() ? rows[0].as_array()->size() : 6);
    if (n < 6 || n > 8) r.fail(rows[0].source(), "calibration.matrix[0]: rows need 6 to 8 values (one per channel)");
    cal.channels = static_cast<std::uint8_t>(n);
    for (std::size_t i = 0; i < 6; ++i) r.reals(rows[i], "calibration.matrix[" + std::to_string(i) + "]", cal.matrix[i], n);
    if (offsets_node != nullptr) r.reals(*offsets_node, "calibration.offsets", cal.offsets, n);
    c.calibration = cal;
  } else if (offsets_node != nullptr) {
    r.fail(offsets_node->source(), "calibration.offsets: needs calibration.matrix");
  }
  return c;
}

ft::FtConfig read_ft_config_file(const std::string& path, const ft::FtConfig& base) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, 0, "cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_ft_config(ss.str(), path, base);
}

}  // namespace ftskill::host
