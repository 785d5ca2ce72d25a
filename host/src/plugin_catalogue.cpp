#include "plugin_catalogue.hpp"

#include <sstream>

#include "json_writer.hpp"
#include "nearest_name.hpp"
#include "study_config.hpp"

namespace drillsim::host {

namespace {

/// "variable", "process" or "any": what a random input is, or what a slot takes.
const char* nature_name(RandomNature nature) {
  return nature == RandomNature::variable ? "variable" : nature == RandomNature::process ? "process" : "any";
}
std::string nature_text(RandomNature nature) {
  return nature == RandomNature::any ? std::string() : std::string(", a random ") + nature_name(nature);
}

}  // namespace

namespace {

std::string value_text(const Value& value) {
  std::ostringstream out;
  out.precision(12);
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>)
          out << "(not set)";
        else if constexpr (std::is_same_v<T, bool>)
          out << (v ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::string>)
          out << '"' << v << '"';
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          out << "[";
          for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
          out << "]";
        } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          out << "[";
          for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << '"' << v[i] << '"';
          out << "]";
        } else if constexpr (std::is_same_v<T, std::vector<ParameterSet>>)
          out << "[" << v.size() << " tables]";
        else
          out << v;
      },
      value);
  return out.str();
}

Json value_json(const Value& value) {
  return std::visit(
      [&](const auto& v) -> Json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>)
          return nullptr;
        else if constexpr (std::is_same_v<T, bool>)
          return v;
        else if constexpr (std::is_same_v<T, std::string>)
          return v;
        else if constexpr (std::is_same_v<T, double>)
          return v;
        else if constexpr (std::is_same_v<T, std::int64_t>)
          return static_cast<long long>(v);
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          Json a = Json::array();
          for (double x : v) a.push_back(x);
          return a;
        } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          Json a = Json::array();
          for (const auto& x : v) a.push_back(x);
          return a;
        } else {
          return Json::array();
        }
      },
      value);
}

void schema_text(std::ostringstream& out, const Schema& schema, const std::string& indent) {
  for (const auto& spec : schema) {
    out << indent << spec.name << "  (" << to_string(spec.type);
    if (!spec.unit.empty() && spec.type != ParamType::boolean) out << ", " << spec.unit;
    out << ")  " << (spec.required ? "required" : "default " + value_text(spec.default_value));
    const std::string rule = spec.rule();
    if (!rule.empty()) out << "  [" << rule << "]";
    out << "\n" << indent << "    " << spec.doc << "\n";
    if (spec.type == ParamType::tables) schema_text(out, spec.fields, indent + "    ");
  }
}

Json schema_json(const Schema& schema) {
  Json list = Json::array();
  for (const auto& spec : schema) {
    Json p = Json::object();
    p["name"] = spec.name;
    p["type"] = to_string(spec.type);
    p["unit"] = spec.unit;
    p["required"] = spec.required;
    p["default"] = value_json(spec.default_value);
    p["minimum"] = spec.minimum ? Json(*spec.minimum) : Json(nullptr);
    p["minimum_exclusive"] = spec.minimum_exclusive;
    p["maximum"] = spec.maximum ? Json(*spec.maximum) : Json(nullptr);
    p["maximum_exclusive"] = spec.maximum_exclusive;
    if (spec.type == ParamType::choice) {
      Json c = Json::array();
      for (const auto& s : spec.choices) c.push_back(s);
      p["choices"] = c;
    }
    if (spec.type == ParamType::tables) p["fields"] = schema_json(spec.fields);
    p["doc"] = spec.doc;
    list.push_back(p);
  }
  return list;
}

std::vector<const PluginEntry*> selected(const PluginRegistry& registry, const std::string& name,
                                         const std::optional<PluginKind>& kind) {
  std::vector<const PluginEntry*> out;
  std::vector<std::string> all_names;
  for (const PluginEntry* e : registry.entries()) {
    all_names.push_back(e->name);
    if ((name.empty() || e->name == name) && (!kind || e->kind == *kind)) out.push_back(e);
  }
  if (!name.empty() && out.empty())
    throw PluginError("no plugin named '" + name + "'" + did_you_mean(name, all_names) +
                      "; available: " + sorted_list(all_names));
  return out;
}

}  // namespace

PluginKind parse_kind(const std::string& text) {
  std::vector<std::string> names;
  for (PluginKind k : all_plugin_kinds) {
    const std::string n = to_string(k);
    names.push_back(n);
    if (text == n || n.rfind(text + "_", 0) == 0) return k;
  }
  throw PluginError("unknown plugin kind '" + text + "'" + did_you_mean(text, names) +
                    "; kinds: " + sorted_list(names));
}

std::string plugin_catalogue_text(const PluginRegistry& registry, const std::string& name,
                                  const std::optional<PluginKind>& kind) {
  const auto entries = selected(registry, name, kind);
  std::ostringstream out;
  if (name.empty() && !kind) {
    out << "Config tables every study has (drillsim itself):\n  [study]\n";
    schema_text(out, study_schema(), "    ");
    out << "  [plugins]\n";
    schema_text(out, plugins_schema(), "    ");
    out << "  [output]\n";
    schema_text(out, output_schema(), "    ");
    out << "\n";
  }
  for (PluginKind k : all_plugin_kinds) {
    bool header = false;
    for (const PluginEntry* e : entries) {
      if (e->kind != k) continue;
      if (!header) out << "== " << to_string(k) << " ==\n";
      header = true;
      out << e->name << " " << e->version << "  " << e->summary << nature_text(e->description->nature) << "\n    from "
          << e->path.string() << "\n";
      if (!name.empty() || kind) {
        schema_text(out, e->description->parameters, "    ");
        for (const auto& slot : e->description->slots) {
          out << "    slot [" << slot.role << (slot.multiple ? ".<name>" : "") << "]: " << to_string(slot.kind)
              << nature_text(slot.nature) << (slot.required ? "" : ", optional") << "  " << slot.doc << "\n";
          for (const auto& member : slot.members)
            out << "      [" << slot.role << "." << member.name << "]" << nature_text(member.nature)
                << (member.required ? "" : ", optional") << "  " << member.doc << "\n";
        }
      }
    }
    if (header) out << "\n";
  }
  if (name.empty()) out << "(drillsim plugins NAME shows one plugin's parameters; --json gives everything)\n";
  return out.str();
}

std::string plugin_catalogue_json(const PluginRegistry& registry, const std::string& name,
                                  const std::optional<PluginKind>& kind) {
  const auto entries = selected(registry, name, kind);
  Json root = Json::object();
  Json kinds = Json::object();
  for (PluginKind k : all_plugin_kinds) {
    Json names = Json::array();
    for (const PluginEntry* e : entries)
      if (e->kind == k) names.push_back(e->name);
    kinds[to_string(k)] = names;
  }
  root["kinds"] = kinds;
  Json list = Json::array();
  for (const PluginEntry* e : entries) {
    Json p = Json::object();
    p["name"] = e->name;
    p["kind"] = to_string(e->kind);
    p["version"] = e->version;
    p["summary"] = e->summary;
    p["path"] = e->path.string();
    if (e->kind == PluginKind::random_input) p["nature"] = nature_name(e->description->nature);
    p["parameters"] = schema_json(e->description->parameters);
    Json slots = Json::array();
    for (const auto& slot : e->description->slots) {
      Json s = Json::object();
      s["role"] = slot.role;
      s["kind"] = to_string(slot.kind);
      s["required"] = slot.required;
      s["multiple"] = slot.multiple;
      s["doc"] = slot.doc;
      s["takes"] = nature_name(slot.nature);
      Json members = Json::array();
      for (const auto& member : slot.members) {
        Json m = Json::object();
        m["name"] = member.name;
        m["takes"] = nature_name(member.nature);
        m["required"] = member.required;
        m["doc"] = member.doc;
        members.push_back(m);
      }
      s["members"] = members;
      slots.push_back(s);
    }
    p["slots"] = slots;
    list.push_back(p);
  }
  root["plugins"] = list;
  Json host = Json::object();
  host["study"] = schema_json(study_schema());
  host["plugins"] = schema_json(plugins_schema());
  host["output"] = schema_json(output_schema());
  root["host_tables"] = host;
  return root.dump();
}

}  // namespace drillsim::host
