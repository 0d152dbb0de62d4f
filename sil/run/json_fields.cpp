#include "sil/run/json_fields.hpp"

#include <cmath>
#include <sstream>

namespace rdv::sil::run {

namespace {
std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

const nlohmann::json& Fields::empty_object() {
  static const nlohmann::json e = nlohmann::json::object();
  return e;
}

Fields::Fields(const nlohmann::json& j, std::string path, nlohmann::json* resolved)
    : j_(&j), path_(std::move(path)), resolved_(resolved) {
  if (!j.is_object()) throw ScenarioError(path_.empty() ? "(top level)" : path_, "must be a JSON object");
  if (resolved_ != nullptr && !resolved_->is_object()) *resolved_ = nlohmann::json::object();
}

void Fields::record(const std::string& key, const nlohmann::json& value) {
  if (resolved_ != nullptr) (*resolved_)[key] = value;
}

bool Fields::has(const std::string& key) const { return j_->contains(key); }

const nlohmann::json& Fields::at(const std::string& key) {
  used_.insert(key);
  return (*j_)[key];
}

const nlohmann::json* Fields::raw(const std::string& key) {
  if (!has(key)) return nullptr;
  return &at(key);
}

double Fields::number(const std::string& key, double def, double lo, double hi) {
  if (!has(key)) return keep(key, def);
  const nlohmann::json& v = at(key);
  if (!v.is_number()) throw ScenarioError(where(key), "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw ScenarioError(where(key), "must be finite");
  if (d < lo || d > hi) throw ScenarioError(where(key), "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(d));
  return keep(key, d);
}

double Fields::number_required(const std::string& key, double lo, double hi) {
  if (!has(key)) throw ScenarioError(where(key), "is required");
  return number(key, 0.0, lo, hi);
}

int Fields::integer(const std::string& key, int def, int lo, int hi) {
  if (!has(key)) return keep(key, def);
  const nlohmann::json& v = at(key);
  if (!v.is_number_integer()) throw ScenarioError(where(key), "must be an integer");
  const long long d = v.get<long long>();
  if (d < lo || d > hi)
    throw ScenarioError(
        where(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(d));
  return keep(key, static_cast<int>(d));
}

std::uint64_t Fields::seed(const std::string& key, std::uint64_t def) {
  if (!has(key)) return keep(key, def);
  const nlohmann::json& v = at(key);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
    throw ScenarioError(where(key), "must be a non-negative integer");
  return keep(key, v.get<std::uint64_t>());
}

bool Fields::boolean(const std::string& key, bool def) {
  if (!has(key)) return keep(key, def);
  const nlohmann::json& v = at(key);
  if (!v.is_boolean()) throw ScenarioError(where(key), "must be true or false");
  return keep(key, v.get<bool>());
}

std::string Fields::text(const std::string& key, const std::string& def) {
  if (!has(key)) return keep(key, def);
  const nlohmann::json& v = at(key);
  if (!v.is_string()) throw ScenarioError(where(key), "must be a string");
  return keep(key, v.get<std::string>());
}

std::string Fields::choice(const std::string& key, const std::string& def, const std::vector<std::string>& allowed) {
  const std::string s = text(key, def);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw ScenarioError(where(key), "must be one of " + list + ", got \"" + s + "\"");
}

std::vector<double> Fields::numbers(const std::string& key, std::size_t count, double lo, double hi) {
  if (!has(key)) throw ScenarioError(where(key), "is required");
  const nlohmann::json& v = at(key);
  if (!v.is_array() || (count != 0 && v.size() != count))
    throw ScenarioError(where(key), count != 0 ? "must be an array of " + std::to_string(count) + " numbers"
                                               : "must be an array of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) throw ScenarioError(where(key) + "[" + std::to_string(i) + "]", "must be a number");
    const double d = v[i].get<double>();
    if (!std::isfinite(d) || d < lo || d > hi)
      throw ScenarioError(where(key) + "[" + std::to_string(i) + "]",
                          "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(d));
    out.push_back(d);
  }
  return keep(key, out);
}

std::vector<double> Fields::numbers_or(const std::string& key, const std::vector<double>& def, double lo, double hi) {
  if (!has(key)) return keep(key, def);
  return numbers(key, def.size(), lo, hi);
}

Fields Fields::object(const std::string& key) {
  nlohmann::json* child = resolved_ != nullptr ? &(*resolved_)[key] : nullptr;
  if (!has(key)) return Fields(empty_object(), where(key), child);
  const nlohmann::json& v = at(key);
  if (!v.is_object()) throw ScenarioError(where(key), "must be a JSON object");
  return Fields(v, where(key), child);
}

std::vector<Fields> Fields::objects(const std::string& key) {
  std::vector<Fields> out;
  if (!has(key)) {
    record(key, nlohmann::json::array());
    return out;
  }
  const nlohmann::json& v = at(key);
  if (!v.is_array()) throw ScenarioError(where(key), "must be an array of objects");
  nlohmann::json* list = nullptr;
  if (resolved_ != nullptr) {  // sized first: the elements' addresses stay put while they are read
    list = &(*resolved_)[key];
    *list = nlohmann::json::array();
    for (std::size_t i = 0; i < v.size(); ++i) list->push_back(nlohmann::json::object());
  }
  for (std::size_t i = 0; i < v.size(); ++i)
    out.emplace_back(v[i], where(key) + "[" + std::to_string(i) + "]", list != nullptr ? &(*list)[i] : nullptr);
  return out;
}

void Fields::finish() const {
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    if (!used_.count(it.key())) throw ScenarioError(where(it.key()), "unknown field (misspelt?)");
  }
}

}  // namespace rdv::sil::run
