// sil/run/json_fields.hpp — strict reading of scenario JSON: every field is checked for type and
// range, unknown fields are errors (a typo must not silently fall back to a default), and every
// error names the file, the field's path and the reason.
#pragma once
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rdv::sil::run {

// Thrown while reading a scenario; caught by the loader and turned into a message + exit 2.
struct ScenarioError : std::runtime_error {
  ScenarioError(const std::string& field, const std::string& reason)
      : std::runtime_error(field + ": " + reason), field_path(field), why(reason) {}
  std::string field_path;
  std::string why;
};

// A view of one JSON object with its path, that remembers which keys were read. With `resolved`
// it also writes every value it returns there, given or default, under the same keys: the
// resolved scenario (`rdv-sim check`), complete and in step with the reader by construction.
class Fields {
 public:
  Fields(const nlohmann::json& j, std::string path, nlohmann::json* resolved = nullptr);
  ~Fields() = default;
  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;
  double number(const std::string& key, double def, double lo, double hi);
  double number_required(const std::string& key, double lo, double hi);
  int integer(const std::string& key, int def, int lo, int hi);
  std::uint64_t seed(const std::string& key, std::uint64_t def);
  bool boolean(const std::string& key, bool def);
  std::string text(const std::string& key, const std::string& def);
  std::string choice(const std::string& key, const std::string& def, const std::vector<std::string>& allowed);
  std::vector<double> numbers(const std::string& key, std::size_t count, double lo, double hi);  // required
  std::vector<double> numbers_or(const std::string& key, const std::vector<double>& def, double lo, double hi);
  Fields object(const std::string& key);                // {} when absent
  std::vector<Fields> objects(const std::string& key);  // [] when absent
  const nlohmann::json* raw(const std::string& key);
  // Writes `value` as the resolved value of `key` (for fields read without an accessor).
  void record(const std::string& key, const nlohmann::json& value);
  // Throws for any key present in the object that no accessor asked for.
  void finish() const;

 private:
  const nlohmann::json& at(const std::string& key);
  std::string where(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  template <typename T>
  T keep(const std::string& key, T value) {
    record(key, value);
    return value;
  }
  const nlohmann::json* j_;
  std::string path_;
  nlohmann::json* resolved_;  // null: nothing is recorded
  std::set<std::string> used_;
  static const nlohmann::json& empty_object();
};

}  // namespace rdv::sil::run
