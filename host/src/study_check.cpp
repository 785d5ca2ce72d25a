#include "study_check.hpp"

#include <memory>
#include <optional>
#include <set>

#include "drillsim/random.hpp"
#include "drillsim/random_input.hpp"
#include "drillsim/solver.hpp"
#include "nearest_name.hpp"

namespace drillsim::host {

namespace {

/// Results of a check go nowhere: validate() computes nothing worth keeping.
class DiscardSink final : public ResultSink {
 public:
  void scalar(const std::string&, double) override {}
  void table(Table) override {}
  void array(Array) override {}
  void plot(Plot) override {}
  void samples(SampleSet) override {}
};

struct Built {
  const ComponentConfig* config;
  std::shared_ptr<Plugin> object;
};

/// A random input as validate() sees it: forwards every call to the real input and records that one was made. A
/// random input the solver's validate() never asks anything (not even is_process(), mean() or variance()) is read
/// by nothing under this config -- a [random.x] table the solver's options leave out, a role no code reads -- and
/// `check` refuses it rather than run the study silently without it.
class RandomInputProbe final : public RandomInput {
 public:
  explicit RandomInputProbe(std::shared_ptr<Plugin> input)
      : owner_(std::move(input)), input_(dynamic_cast<RandomInput&>(*owner_)) {}

  bool is_process() const noexcept override { return seen(), input_.is_process(); }
  std::size_t state_size() const noexcept override { return seen(), input_.state_size(); }
  const char* unit() const noexcept override { return seen(), input_.unit(); }
  double mean(double dt) const noexcept override { return seen(), input_.mean(dt); }
  double variance(double dt) const noexcept override { return seen(), input_.variance(dt); }
  Status draw(const RandomRequest& request) const noexcept override { return seen(), input_.draw(request); }

  [[nodiscard]] bool consulted() const noexcept { return consulted_; }

 private:
  void seen() const noexcept { consulted_ = true; }

  std::shared_ptr<Plugin> owner_;
  const RandomInput& input_;
  mutable bool consulted_ = false;
};

/// The study as a solver sees it during validate(): its components, parameters and seed, but no sampling.
class CheckContext final : public StudyContext {
 public:
  CheckContext(const ResolvedStudy& study, std::vector<Built> components, std::uint64_t seed, std::string case_name)
      : study_(study), components_(std::move(components)), seed_(seed), case_name_(std::move(case_name)) {}

  const ParameterSet& parameters() const noexcept override { return study_.solver.parameters; }
  Plugin* component(const std::string& role) const noexcept override {
    asked_for_components = true;
    for (const auto& c : components_)
      if (c.config->table == role) return c.object.get();
    return nullptr;
  }
  std::vector<std::pair<std::string, Plugin*>> components(const std::string& role) const override {
    asked_for_components = true;
    std::vector<std::pair<std::string, Plugin*>> out;
    for (const auto& c : components_)
      if (c.config->role == role && c.config->table.size() > role.size())
        out.emplace_back(c.config->table.substr(role.size() + 1), c.object.get());
    return out;
  }
  std::uint64_t stream(const std::string& role) const noexcept override { return stream_id(role.c_str()); }
  std::uint64_t seed() const noexcept override { return seed_; }
  std::size_t threads() const noexcept override { return 1; }
  const std::string& case_name() const noexcept override { return case_name_; }
  Status map_samples(std::uint64_t, std::size_t, const SampleKernel&, std::vector<double>&) override {
    return Status::failure("map_samples is not available in validate(): validation computes no samples");
  }
  void parallel_for(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) override {
    if (count > 0) body(0, count);
  }
  ResultSink& results() noexcept override { return sink_; }
  void progress(const std::string&, double) noexcept override {}
  bool stop_requested() const noexcept override { return false; }
  void warn(const std::string& message) override { warnings.push_back(message); }

  std::vector<std::string> warnings;
  /// Whether validate() looked at any component: a solver whose validate() checks no wiring (the default one)
  /// leaves its random inputs to run(), and the unread-input rule has nothing to go on.
  mutable bool asked_for_components = false;

 private:
  const ResolvedStudy& study_;
  std::vector<Built> components_;
  std::uint64_t seed_;
  std::string case_name_;
  DiscardSink sink_;
};

/// Collects every problem of a study, located through the resolved components' source spots.
class Collector final : public ConfigReport {
 public:
  Collector(const ResolvedStudy& study, std::string label, std::vector<ConfigIssue>& issues,
            std::set<std::string>& seen, std::vector<std::string>& warnings)
      : study_(study), label_(std::move(label)), issues_(issues), seen_(seen), warnings_(warnings) {}

  void error_at(const std::string& table, const std::string& key, const std::string& message) override {
    if (key.empty()) {
      const ComponentConfig* own = component_at(table.empty() ? study_.solver.table : table);
      const std::string quoted = own != nullptr ? quoted_key(*own, message) : std::string();
      if (!quoted.empty()) return add(locate(*own, quoted), message);
    }
    if (key.empty()) {
      // Set-up code written before ParameterError names its key in the text, as 'solver.dt' or a leading
      // "[integrator] ...": locating it there beats pointing at the solver's table.
      if (const auto named = quoted_path(message)) return add(locate(named->first, named->second), message);
      if (message.size() > 2 && message.front() == '[') {
        // "[table] key: ..." or "[table] ...".
        const std::size_t close = message.find(']');
        const std::string prefix = message.substr(1, close - 1);
        if (has_table(prefix)) {
          std::string word;
          if (close != std::string::npos && close + 2 < message.size() && message[close + 1] == ' ') {
            const std::size_t end = message.find_first_of(": ", close + 2);
            if (end != std::string::npos && message[end] == ':') word = message.substr(close + 2, end - close - 2);
          }
          return add(locate(prefix, table_has_key(prefix, word) ? word : ""), message);
        }
      }
    }
    add(locate(table, key), message);
  }
  void warning_at(const std::string& table, const std::string& key, const std::string& message) override {
    const ConfigIssue issue = locate(table, key);
    ConfigIssue text = issue;
    text.message = message;
    const std::string line = label_ + text.format();
    if (seen_.insert("warning " + line).second) warnings_.push_back(line);
  }

  /// A component's constructor failed: at the key its Status names, else at its table.
  void constructor_failed(const ComponentConfig& component, const Status& status) {
    const std::string message = status.message().empty() ? "construction failed" : status.message();
    if (!status.key().empty()) return add(locate(component, status.key()), message);
    error_at(component.table == study_.solver.table ? "" : component.table, "", message);
  }

 private:
  [[nodiscard]] const ComponentConfig* component_at(const std::string& name) const {
    if (study_.solver.table == name) return &study_.solver;
    for (const auto& c : study_.components)
      if (c.table == name) return &c;
    for (const auto& c : study_.post)
      if (c.table == name) return &c;
    return nullptr;
  }
  [[nodiscard]] bool table_has_key(const std::string& name, const std::string& key) const {
    if (key.empty()) return false;
    if (study_.solver.table == name) return study_.solver.spots.count(key) != 0;
    for (const auto& c : study_.components)
      if (c.table == name) return c.spots.count(key) != 0;
    return false;
  }
  [[nodiscard]] bool has_table(const std::string& name) const {
    if (study_.solver.table == name) return true;
    for (const auto& c : study_.components)
      if (c.table == name) return true;
    return false;
  }
  /// The first word in quotes that is a key the config wrote in `component`'s table ("parameter 'x_max' = ..."),
  /// or "" if none.
  [[nodiscard]] static std::string quoted_key(const ComponentConfig& component, const std::string& message) {
    for (std::size_t open = message.find('\''); open != std::string::npos; open = message.find('\'', open + 1)) {
      const std::size_t close = message.find('\'', open + 1);
      if (close == std::string::npos) break;
      const std::string word = message.substr(open + 1, close - open - 1);
      if (component.spots.count(word) != 0) return word;
      open = close;
    }
    return "";
  }
  /// The first 'table.key' in quotes whose table is one of the study's and whose key the config wrote.
  [[nodiscard]] std::optional<std::pair<std::string, std::string>> quoted_path(const std::string& message) const {
    for (std::size_t open = message.find('\''); open != std::string::npos; open = message.find('\'', open + 1)) {
      const std::size_t close = message.find('\'', open + 1);
      if (close == std::string::npos) break;
      const std::string path = message.substr(open + 1, close - open - 1);
      const std::size_t dot = path.rfind('.');
      if (dot != std::string::npos && dot > 0 && has_table(path.substr(0, dot)))
        return std::make_pair(path.substr(0, dot), path.substr(dot + 1));
      open = close;
    }
    return std::nullopt;
  }
  ConfigIssue locate(const std::string& table, const std::string& key) const {
    const std::string name = table.empty() ? study_.solver.table : table;
    if (study_.solver.table == name) return locate(study_.solver, key);
    for (const auto& c : study_.components)
      if (c.table == name) return locate(c, key);
    for (const auto& c : study_.post)
      if (c.table == name) return locate(c, key);
    // A table the config does not have (an optional slot left out): the solver's table says who asked.
    ConfigIssue issue = locate(study_.solver, "");
    issue.table = name;
    issue.key = key;
    return issue;
  }
  static ConfigIssue locate(const ComponentConfig& component, const std::string& key) {
    ConfigIssue issue;
    const auto it = key.empty() ? component.spots.end() : component.spots.find(key);
    const SourceSpot& spot = it != component.spots.end() ? it->second : component.spot;
    issue.file = spot.file;
    issue.line = spot.line;
    issue.column = spot.column;
    issue.table = component.table;
    issue.key = key;
    return issue;
  }
  void add(ConfigIssue issue, const std::string& message) {
    // The location already says "[table] key:": a message that starts with the same words says it once.
    const std::string table_prefix = "[" + issue.table + "] ";
    std::string text = message;
    if (text.rfind(table_prefix, 0) == 0) {
      text = text.substr(table_prefix.size());
      if (!issue.key.empty() && text.rfind(issue.key + ": ", 0) == 0) text = text.substr(issue.key.size() + 2);
    }
    issue.message = text;
    if (seen_.insert(issue.format()).second) issues_.push_back(std::move(issue));
  }

  const ResolvedStudy& study_;
  std::string label_;
  std::vector<ConfigIssue>& issues_;
  std::set<std::string>& seen_;
  std::vector<std::string>& warnings_;
};

std::shared_ptr<Plugin> construct(const ComponentConfig& config, Collector& collector) {
  Status status;
  Plugin* raw = nullptr;
  try {
    // An in-process plugin (a Python law) is built by `make`; a library's by its exported `create`.
    raw = config.plugin->make ? config.plugin->make(config.parameters, status)
                              : config.plugin->create(config.parameters, status);
  } catch (...) {
    status = Status::failure("the plugin's factory threw an exception");
  }
  if (raw == nullptr) {
    collector.constructor_failed(config, status);
    return nullptr;
  }
  auto library = config.plugin->library;
  return std::shared_ptr<Plugin>(raw, [library](Plugin* p) { delete p; });
}

/// Every random input validate() never consulted is an error at its table's `plugin` key, naming the random
/// inputs the solver does read here (the nearest of them first) -- or that it reads none.
void refuse_unread_inputs(const ResolvedStudy& study,
                          const std::vector<std::pair<const ComponentConfig*, const RandomInputProbe*>>& probes,
                          Collector& collector) {
  std::vector<std::string> read;
  for (const auto& [config, probe] : probes)
    if (probe->consulted()) read.push_back(config->table);
  for (const auto& [config, probe] : probes) {
    if (probe->consulted()) continue;
    std::string message = "random input [" + config->table + "] (plugin '" + config->plugin->name +
                          "') is read by nothing in this study: solver '" + study.solver.plugin->name +
                          "' with these settings does not use it (rule: every random input a config declares is "
                          "consumed; remove the table, or set the solver option that uses it)";
    if (read.empty()) {
      message += "; the solver reads no random input here";
    } else {
      const std::string nearest = nearest_name(config->table, read);
      message += "; the random inputs it reads here: ";
      for (std::size_t i = 0; i < read.size(); ++i) message += (i ? ", " : "") + read[i];
      if (!nearest.empty()) message += " (nearest: " + nearest + ")";
    }
    collector.error_at(config->table, "plugin", message);
  }
}

}  // namespace

std::shared_ptr<Plugin> ValidatedSolvers::take(std::size_t case_index, std::size_t point) noexcept {
  if (case_index >= objects.size() || point >= objects[case_index].size()) return nullptr;
  return std::move(objects[case_index][point]);
}

std::vector<std::string> check_plan(const StudyPlan& plan, const PluginRegistry&, ValidatedSolvers* keep) {
  std::vector<ConfigIssue> issues;
  std::set<std::string> seen;
  std::vector<std::string> warnings;
  if (keep != nullptr) keep->objects.assign(plan.cases.size(), {});
  std::size_t kept = 0;
  for (std::size_t case_index = 0; case_index < plan.cases.size(); ++case_index) {
    const CasePlan& case_plan = plan.cases[case_index];
    if (keep != nullptr) keep->objects[case_index].resize(case_plan.points.size());
    for (std::size_t p = 0; p < case_plan.points.size(); ++p) {
      const ResolvedStudy& study = case_plan.points[p].study;
      std::string label = plan.has_cases || plan.has_sweep ? "case " + case_plan.name : std::string();
      if (plan.has_sweep) label += " point " + std::to_string(p + 1);
      if (!label.empty()) label += ": ";
      Collector collector(study, label, issues, seen, warnings);
      const std::size_t issues_before = issues.size();
      auto solver_object = construct(study.solver, collector);
      std::vector<Built> components;
      for (const auto& c : study.components) components.push_back({&c, construct(c, collector)});
      for (const auto& c : study.post) (void)construct(c, collector);
      for (const auto& c : study.writers) (void)construct(c, collector);
      bool complete = solver_object != nullptr;
      for (const auto& c : components) complete = complete && c.object != nullptr;
      if (!complete || issues.size() > issues_before) continue;  // validate() needs every component
      auto* solver = dynamic_cast<Solver*>(solver_object.get());
      std::vector<std::pair<const ComponentConfig*, const RandomInputProbe*>> probes;
      for (auto& c : components)
        if (c.config->plugin->kind == PluginKind::random_input && dynamic_cast<RandomInput*>(c.object.get())) {
          auto probe = std::make_shared<RandomInputProbe>(std::move(c.object));
          probes.emplace_back(c.config, probe.get());
          c.object = std::move(probe);
        }
      CheckContext context(study, std::move(components), plan.seed, case_plan.name);
      Status status;
      try {
        status = solver->validate(context, collector);
      } catch (const std::exception& error) {
        status = Status::failure(std::string("exception in validate(): ") + error.what());
      }
      if (!status) collector.failed("", status);
      for (const auto& w : context.warnings) collector.warning_at("", "", w);
      if (status && issues.size() == issues_before && context.asked_for_components)
        refuse_unread_inputs(study, probes, collector);
      if (keep != nullptr && kept < ValidatedSolvers::limit) {
        keep->objects[case_index][p] = std::move(solver_object);
        ++kept;
      }
    }
  }
  if (!issues.empty()) throw ConfigError(issues);
  return warnings;
}

}  // namespace drillsim::host
