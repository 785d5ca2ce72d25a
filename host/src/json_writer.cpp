#include "json_writer.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace drillsim::host {

Json& Json::operator[](const std::string& key) {
  if (!is_object()) value = std::make_shared<JsonObject>();
  auto& object = *std::get<std::shared_ptr<JsonObject>>(value);
  for (auto& [k, v] : object)
    if (k == key) return v;
  object.emplace_back(key, Json{});
  return object.back().second;
}

void Json::push_back(Json item) {
  if (!std::holds_alternative<std::shared_ptr<JsonArray>>(value)) value = std::make_shared<JsonArray>();
  std::get<std::shared_ptr<JsonArray>>(value)->push_back(std::move(item));
}

void Json::set_path(const std::string& dotted, Json item) {
  Json* node = this;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      (*node)[part] = std::move(item);
      return;
    }
    Json& child = (*node)[part];
    if (!child.is_object()) {
      // A plain value already stands here ("x" and "x.mean" both given): keep it as "x.value".
      Json previous = child;
      child = Json::object();
      if (!std::holds_alternative<std::nullptr_t>(previous.value)) child["value"] = std::move(previous);
    }
    node = &child;
    start = dot + 1;
  }
}

namespace {

void escape(std::ostringstream& out, const std::string& s) {
  out << '"';
  for (char c : s) {
    switch (c) {
      case '"': out << "\\\""; break;
      case '\\': out << "\\\\"; break;
      case '\n': out << "\\n"; break;
      case '\t': out << "\\t"; break;
      case '\r': out << "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
          out << buffer;
        } else {
          out << c;
        }
    }
  }
  out << '"';
}

void write(std::ostringstream& out, const Json& json, int indent, int depth) {
  const std::string pad(static_cast<std::size_t>(indent * (depth + 1)), ' ');
  const std::string close_pad(static_cast<std::size_t>(indent * depth), ' ');
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::nullptr_t>) {
          out << "null";
        } else if constexpr (std::is_same_v<T, bool>) {
          out << (v ? "true" : "false");
        } else if constexpr (std::is_same_v<T, double>) {
          if (!std::isfinite(v)) {
            out << "null";
          } else {
            char buffer[32];
            std::snprintf(buffer, sizeof buffer, "%.17g", v);
            out << buffer;
          }
        } else if constexpr (std::is_same_v<T, std::string>) {
          escape(out, v);
        } else if constexpr (std::is_same_v<T, std::shared_ptr<JsonObject>>) {
          if (v->empty()) {
            out << "{}";
            return;
          }
          out << "{\n";
          for (std::size_t i = 0; i < v->size(); ++i) {
            out << pad;
            escape(out, (*v)[i].first);
            out << ": ";
            write(out, (*v)[i].second, indent, depth + 1);
            out << (i + 1 < v->size() ? ",\n" : "\n");
          }
          out << close_pad << "}";
        } else {
          if (v->empty()) {
            out << "[]";
            return;
          }
          out << "[\n";
          for (std::size_t i = 0; i < v->size(); ++i) {
            out << pad;
            write(out, (*v)[i], indent, depth + 1);
            out << (i + 1 < v->size() ? ",\n" : "\n");
          }
          out << close_pad << "]";
        }
      },
      json.value);
}

}  // namespace

std::string Json::dump(int indent) const {
  std::ostringstream out;
  write(out, *this, indent, 0);
  out << "\n";
  return out.str();
}

}  // namespace drillsim::host
