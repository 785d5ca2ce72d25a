#include "drillsim/parameters.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace drillsim {

const char* to_string(ParamType type) noexcept {
  switch (type) {
    case ParamType::real: return "real";
    case ParamType::integer: return "integer";
    case ParamType::boolean: return "boolean";
    case ParamType::text: return "string";
    case ParamType::file: return "file path";
    case ParamType::choice: return "choice";
    case ParamType::reals: return "array of reals";
    case ParamType::texts: return "array of strings";
    case ParamType::tables: return "array of tables";
  }
  return "unknown";
}

ParamSpec& ParamSpec::otherwise(Value value) {
  required = false;
  default_value = std::move(value);
  return *this;
}

ParamSpec& ParamSpec::optional_without_default() {
  required = false;
  default_value = std::monostate{};
  return *this;
}

ParamSpec& ParamSpec::at_least(double value) {
  minimum = value;
  minimum_exclusive = false;
  return *this;
}

ParamSpec& ParamSpec::above(double value) {
  minimum = value;
  minimum_exclusive = true;
  return *this;
}

ParamSpec& ParamSpec::at_most(double value) {
  maximum = value;
  maximum_exclusive = false;
  return *this;
}

ParamSpec& ParamSpec::below(double value) {
  maximum = value;
  maximum_exclusive = true;
  return *this;
}

std::string ParamSpec::rule() const {
  std::ostringstream out;
  out.precision(12);
  if (type == ParamType::choice) {
    out << "one of: ";
    for (std::size_t i = 0; i < choices.size(); ++i) out << (i ? ", " : "") << choices[i];
    return out.str();
  }
  if (!minimum && !maximum) return {};
  if (minimum) out << *minimum << (minimum_exclusive ? " < " : " <= ");
  out << name;
  if (maximum) out << (maximum_exclusive ? " < " : " <= ") << *maximum;
  return out.str();
}

namespace {
ParamSpec make(std::string name, ParamType type, std::string unit, std::string doc) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.unit = std::move(unit);
  spec.doc = std::move(doc);
  return spec;
}
}  // namespace

ParamSpec real(std::string name, std::string unit, std::string doc) {
  return make(std::move(name), ParamType::real, std::move(unit), std::move(doc));
}
ParamSpec integer(std::string name, std::string doc) {
  return make(std::move(name), ParamType::integer, "1", std::move(doc));
}
ParamSpec boolean(std::string name, std::string doc) {
  return make(std::move(name), ParamType::boolean, "", std::move(doc));
}
ParamSpec text(std::string name, std::string doc) { return make(std::move(name), ParamType::text, "", std::move(doc)); }
ParamSpec file(std::string name, std::string doc) { return make(std::move(name), ParamType::file, "", std::move(doc)); }
ParamSpec choice(std::string name, std::vector<std::string> choices, std::string doc) {
  ParamSpec spec = make(std::move(name), ParamType::choice, "", std::move(doc));
  spec.choices = std::move(choices);
  return spec;
}
ParamSpec reals(std::string name, std::string unit, std::string doc) {
  return make(std::move(name), ParamType::reals, std::move(unit), std::move(doc));
}
ParamSpec texts(std::string name, std::string doc) {
  return make(std::move(name), ParamType::texts, "", std::move(doc));
}
ParamSpec tables(std::string name, Schema fields, std::string doc) {
  ParamSpec spec = make(std::move(name), ParamType::tables, "", std::move(doc));
  spec.fields = std::move(fields);
  return spec;
}

void ParameterSet::set(const std::string& name, Value value) {
  for (auto& entry : entries_) {
    if (entry.first == name) {
      entry.second = std::move(value);
      return;
    }
  }
  entries_.emplace_back(name, std::move(value));
}

const Value* ParameterSet::find(const std::string& name) const noexcept {
  for (const auto& entry : entries_)
    if (entry.first == name) return &entry.second;
  return nullptr;
}

bool ParameterSet::has(const std::string& name) const noexcept {
  const Value* value = find(name);
  return value != nullptr && !std::holds_alternative<std::monostate>(*value);
}

namespace {
template <class T>
const T& get_or_empty(const ParameterSet& set, const std::string& name) noexcept {
  static const T empty{};
  const Value* value = set.find(name);
  if (value == nullptr) return empty;
  if (const T* typed = std::get_if<T>(value)) return *typed;
  return empty;
}
}  // namespace

double ParameterSet::real(const std::string& name) const noexcept {
  const Value* value = find(name);
  if (value != nullptr) {
    if (const double* x = std::get_if<double>(value)) return *x;
    if (const std::int64_t* i = std::get_if<std::int64_t>(value)) return static_cast<double>(*i);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::int64_t ParameterSet::integer(const std::string& name) const noexcept {
  return get_or_empty<std::int64_t>(*this, name);
}
bool ParameterSet::boolean(const std::string& name) const noexcept { return get_or_empty<bool>(*this, name); }
const std::string& ParameterSet::text(const std::string& name) const noexcept {
  return get_or_empty<std::string>(*this, name);
}
const std::vector<double>& ParameterSet::reals(const std::string& name) const noexcept {
  return get_or_empty<std::vector<double>>(*this, name);
}
const std::vector<std::string>& ParameterSet::texts(const std::string& name) const noexcept {
  return get_or_empty<std::vector<std::string>>(*this, name);
}
const std::vector<ParameterSet>& ParameterSet::tables(const std::string& name) const noexcept {
  return get_or_empty<std::vector<ParameterSet>>(*this, name);
}

}  // namespace drillsim
