// Minimal JSON output for summary.json and run.json (numbers at full precision, NaN as null).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace drillsim::host {

struct Json;
using JsonObject = std::vector<std::pair<std::string, Json>>;  // insertion order is kept
using JsonArray = std::vector<Json>;

struct Json {
  std::variant<std::nullptr_t, bool, double, std::string, std::shared_ptr<JsonObject>, std::shared_ptr<JsonArray>>
      value = nullptr;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : value(b) {}
  Json(double x) : value(x) {}
  Json(int x) : value(static_cast<double>(x)) {}
  Json(long x) : value(static_cast<double>(x)) {}
  Json(unsigned long x) : value(static_cast<double>(x)) {}
  Json(long long x) : value(static_cast<double>(x)) {}
  Json(unsigned long long x) : value(static_cast<double>(x)) {}
  Json(const char* s) : value(std::string(s)) {}
  Json(std::string s) : value(std::move(s)) {}
  static Json object() {
    Json j;
    j.value = std::make_shared<JsonObject>();
    return j;
  }
  static Json array() {
    Json j;
    j.value = std::make_shared<JsonArray>();
    return j;
  }

  /// Object access; creates the member (and turns null into an object) when missing.
  Json& operator[](const std::string& key);
  void push_back(Json item);
  [[nodiscard]] bool is_object() const { return std::holds_alternative<std::shared_ptr<JsonObject>>(value); }

  /// Sets a dotted path ("hookload_surface_N.mean") creating nested objects.
  void set_path(const std::string& dotted, Json item);

  [[nodiscard]] std::string dump(int indent = 2) const;
};

}  // namespace drillsim::host
