#include "resume_manifest.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "study_config.hpp"
#include "study_runner.hpp"

namespace drillsim::host {

namespace fs = std::filesystem;

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

void write_resume_manifest(const fs::path& partial, const StudyPlan& plan, const RunOptions& options) {
  const fs::path dir = partial / "checkpoint";
  fs::create_directories(dir);
  std::ofstream out(dir / "resume.toml");
  out << "# Written by `drillsim run --checkpoint-every`; read by `drillsim run --resume`.\n"
      << "config_file = " << quoted(fs::absolute(plan.config_file).string()) << "\n"
      << "overrides = [";
  for (std::size_t i = 0; i < options.overrides.size(); ++i) out << (i ? ", " : "") << quoted(options.overrides[i]);
  out << "]\ncases = [";
  for (std::size_t i = 0; i < options.cases.size(); ++i) out << (i ? ", " : "") << quoted(options.cases[i]);
  out << "]\n";
  // A TOML integer is signed 64-bit; a seed may use all 64 bits, so it is stored as text.
  if (options.seed_override) out << "seed = " << quoted(std::to_string(*options.seed_override)) << "\n";
  out << "sample_block = " << options.sample_block << "\n"
      << "checkpoint_every = " << options.checkpoint_every << "\n"
      << "output = " << quoted(fs::absolute(options.output).string()) << "\n";
  std::ofstream resolved(dir / "config.resolved.toml");
  resolved << plan.resolved_toml;
  if (!out || !resolved) throw RunError("cannot write the resume manifest in '" + dir.string() + "'");
}

ResumeManifest read_resume_manifest(const fs::path& partial) {
  const fs::path file = partial / "checkpoint" / "resume.toml";
  if (!fs::exists(file))
    throw std::invalid_argument("nothing to resume: '" + file.string() +
                                "' does not exist (was the run started with --checkpoint-every?)");
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream message;
    message << file.string() << ":" << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(message.str());
  }
  auto need = [&](const char* key) -> toml::node& {
    toml::node* n = t.get(key);
    if (n == nullptr) throw std::invalid_argument(file.string() + ": key '" + key + "' is missing");
    return *n;
  };
  ResumeManifest m;
  m.config_file = need("config_file").value_or(std::string());
  m.output = need("output").value_or(std::string());
  if (auto* list = need("overrides").as_array())
    for (const auto& item : *list) m.overrides.push_back(item.value_or(std::string()));
  if (auto* list = t.get_as<toml::array>("cases"))
    for (const auto& item : *list) m.cases.push_back(item.value_or(std::string()));
  if (const auto* seed = t.get("seed")) m.seed = std::stoull(seed->value_or(std::string("0")));
  m.sample_block = static_cast<std::size_t>(need("sample_block").value_or(std::int64_t{0}));
  m.checkpoint_every = static_cast<std::uint64_t>(need("checkpoint_every").value_or(std::int64_t{0}));
  if (m.sample_block == 0 || m.config_file.empty() || m.output.empty())
    throw std::invalid_argument(file.string() + ": malformed (config_file, output and sample_block are required)");
  return m;
}

std::pair<fs::path, fs::path> resume_folders(const fs::path& given) {
  fs::path path = given;
  if (path.filename().empty()) path = path.parent_path();  // a trailing slash
  const std::string name = path.filename().string();
  const std::string suffix = ".partial";
  if (name.size() > suffix.size() + 1 && name.front() == '.' && name.substr(name.size() - suffix.size()) == suffix)
    return {path.parent_path() / name.substr(1, name.size() - suffix.size() - 1), path};
  return {path, path.parent_path() / ("." + name + suffix)};
}

}  // namespace drillsim::host
