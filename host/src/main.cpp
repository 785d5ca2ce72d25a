// drillsim command line: run, check, plugins, version.
// Exit codes: 0 success, 2 usage / config / plugin errors, 3 a run that started and failed.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>

#include "drillsim/build_info.hpp"
#include "mpi_layer.hpp"
#include "plugin_catalogue.hpp"
#include "resume_manifest.hpp"
#include "study_check.hpp"
#include "study_config.hpp"
#include "study_runner.hpp"
#include "study_session.hpp"

namespace {

// The one piece of process-wide state: a signal handler can only reach a lock-free global. Solvers poll it
// through StudyContext::stop_requested().
std::atomic<bool> stop_requested{false};
std::atomic<int> stop_signal{0};  // which one, so the message names it

// The first SIGINT (Ctrl-C) or SIGTERM (kill, a batch system's time limit) asks the solvers to stop at the next
// block and the run to publish nothing; a second one of either kills the process as usual.
extern "C" void on_interrupt(int signal_number) {
  stop_signal.store(signal_number);
  stop_requested.store(true);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

// Every rank must name the same default results folder (non-root ranks write their checkpoints into it), so rank
// 0's stamp is sent to the others, one bit per all-reduce: MpiLayer offers no broadcast, and this runs once.
drillsim::host::OutputStamp shared_stamp(const drillsim::host::MpiLayer& mpi) {
  drillsim::host::OutputStamp stamp = drillsim::host::OutputStamp::now();
  if (mpi.size() == 1) return stamp;
  std::uint64_t time = mpi.is_root() ? static_cast<std::uint64_t>(stamp.microseconds) : 0, shared_time = 0;
  std::uint32_t suffix = mpi.is_root() ? stamp.suffix : 0, shared_suffix = 0;
  for (int bit = 0; bit < 64; ++bit)
    if (mpi.any(((time >> bit) & 1u) != 0)) shared_time |= std::uint64_t{1} << bit;
  for (int bit = 0; bit < 24; ++bit)
    if (mpi.any(((suffix >> bit) & 1u) != 0)) shared_suffix |= std::uint32_t{1} << bit;
  return {static_cast<std::int64_t>(shared_time), shared_suffix};
}

constexpr int exit_usage = 2;
constexpr int exit_run_failed = 3;

}  // namespace

int main(int argc, char** argv) {
  drillsim::host::MpiLayer mpi(&argc, &argv);
  CLI::App app{"drillsim: drillstring mechanics from a random viewpoint"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(drillsim::build::version));

  std::string config;
  std::string out_dir;
  std::vector<std::string> sets;
  std::size_t threads = 0;
  std::optional<std::uint64_t> seed;
  std::size_t sample_block = 64;
  bool quiet = false, force = false, json = false, strict = false;
  std::string plugin_name, kind_name;

  auto* run = app.add_subcommand("run", "run a study");
  std::uint64_t checkpoint_every = 0;
  std::string resume_dir;
  run->add_option("config", config, "study config (TOML); not with --resume")->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "results folder (default results/<study>-<UTC time>-<random suffix>)");
  run->add_option("--set", sets, "override a config value: table.key=value (repeatable)");
  std::vector<std::string> only_cases;
  run->add_option("--case", only_cases, "run only this case of the config's [cases] (repeatable)");
  run->add_option("--threads", threads, "worker threads (default: all cores); results do not depend on it")
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            const bool digits =
                !text.empty() && text.size() < 7 && text.find_first_not_of("0123456789") == std::string::npos;
            return digits && std::atoi(text.c_str()) >= 1
                       ? std::string()
                       : "--threads takes a whole number of threads from 1 to 999999, found '" + text +
                             "' (omit --threads to use all cores)";
          },
          "N >= 1", "thread count"));
  run->add_option("--seed", seed, "master seed, overriding [study] seed");
  run->add_option("--sample-block", sample_block, "samples per work block (tuning only; results do not change)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--quiet", quiet, "no progress bar");
  run->add_flag("--force", force,
                "replace an existing results folder that drillsim wrote (never the working folder, the config's "
                "folder or a folder holding them)");
  run->add_flag("--strict", strict, "treat every warning as an error (exit 3; also [study] strict = true)");
  run->add_option("--checkpoint-every", checkpoint_every,
                  "write finished Monte Carlo samples to a checkpoint every N samples (per MPI rank), so an "
                  "interrupted run can be resumed")
      ->check(CLI::PositiveNumber);
  run->add_option("--resume", resume_dir,
                  "continue the interrupted, checkpointed run whose results folder (or its .<name>.partial "
                  "folder) is DIR; same result, bit for bit, as an uninterrupted run");

  auto* check = app.add_subcommand("check", "validate a study config without running it");
  check->add_option("config", config, "study config (TOML)")->required()->check(CLI::ExistingFile);
  check->add_option("--set", sets, "override a config value: table.key=value (repeatable)");
  check->add_option("--case", only_cases, "check only this case of the config's [cases] (repeatable)");
  check->add_flag("--strict", strict, "treat every warning as an error (exit 3; also [study] strict = true)");

  auto* plugins = app.add_subcommand("plugins", "list plugins and their parameters");
  plugins->add_option("name", plugin_name, "show one plugin");
  plugins->add_option("--kind", kind_name,
                      "only this kind (element_model, bit_rock_law, friction_law, "
                      "random_input, solver, post_processor, drag_model, controller)");
  plugins->add_flag("--json", json, "machine-readable output");
  plugins->add_option("--config", config, "also search the plugin paths of this config")->check(CLI::ExistingFile);

  auto* version = app.add_subcommand("version", "print version, build and MPI support");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_usage;
  }

  if (version->parsed()) {
    std::cout << "drillsim " << drillsim::build::version << " (git " << drillsim::build::git_revision << ", "
              << drillsim::build::build_type << ")\n"
              << "plugin ABI " << drillsim::abi_version << ", " << DRILLSIM_COMPILER_ID
              << ", _GLIBCXX_USE_CXX11_ABI=" << drillsim::glibcxx_cxx11_abi
              << ", EIGEN_MAX_ALIGN_BYTES=" << drillsim::eigen_max_align_bytes << "\n"
              << "MPI: " << (drillsim::host::MpiLayer::available() ? "yes" : "no (built without MPI)") << "\n"
              << "built-in plugins: " << drillsim::host::PluginRegistry::builtin_directory().string() << "\n";
    return 0;
  }

  try {
    if (plugins->parsed()) {
      const auto registry = drillsim::host::load_registry({config});
      std::optional<drillsim::PluginKind> kind;
      if (!kind_name.empty()) kind = drillsim::host::parse_kind(kind_name);
      std::cout << (json ? drillsim::host::plugin_catalogue_json(registry, plugin_name, kind)
                         : drillsim::host::plugin_catalogue_text(registry, plugin_name, kind));
      return 0;
    }

    std::optional<drillsim::host::ResumeManifest> manifest;
    if (run->parsed()) {
      if (!resume_dir.empty()) {
        if (!config.empty())
          throw std::invalid_argument("--resume takes the study from the interrupted run; give no config file");
        if (!sets.empty() || seed || run->count("--sample-block") > 0 || !only_cases.empty())
          throw std::invalid_argument(
              "--resume restarts the run exactly as it was started: --set, --seed, --case and "
              "--sample-block are taken from it and cannot be given");
        const auto [final_dir, partial] = drillsim::host::resume_folders(resume_dir);
        manifest = drillsim::host::read_resume_manifest(partial);
        if (!std::filesystem::exists(manifest->config_file))
          throw std::invalid_argument("cannot resume: the study config '" + manifest->config_file.string() +
                                      "' the run was started with no longer exists");
        config = manifest->config_file.string();
        sets = manifest->overrides;
        only_cases = manifest->cases;
        seed = manifest->seed;
        sample_block = manifest->sample_block;
        out_dir = final_dir.string();
        if (checkpoint_every == 0) checkpoint_every = manifest->checkpoint_every;
      } else if (config.empty()) {
        throw std::invalid_argument("run: a study config file is required (or --resume DIR)");
      }
    }

    // The plugin folders are searched before any override is read, and an override written into
    // config.resolved.toml that did not choose the code that ran would misstate the run: refused, not ignored.
    const auto overrides = drillsim::host::parse_overrides(sets);
    const auto t0 = std::chrono::steady_clock::now();
    const drillsim::host::StudySource source{config};
    const auto registry = drillsim::host::load_registry(source);
    const auto t1 = std::chrono::steady_clock::now();
    const auto plan = drillsim::host::load_plan(source, registry, overrides, seed, only_cases);
    const auto t2 = std::chrono::steady_clock::now();

    // Every component of every case and point is built and every solver rule checked, in check and in run alike.
    // A run keeps the validated solver objects and runs them (what validate() found is not computed again).
    drillsim::host::ValidatedSolvers validated;
    const std::vector<std::string> validation_warnings =
        drillsim::host::check_plan(plan, registry, check->parsed() ? nullptr : &validated);
    if (mpi.is_root())
      for (const auto& note : plan.notes) std::cerr << "note: " << note << "\n";
    strict = strict || plan.strict;
    if (check->parsed()) {
      for (const auto& w : validation_warnings) std::cerr << "warning: " << w << "\n";
      if (strict && !validation_warnings.empty()) {
        std::cerr << "error: --strict: " << validation_warnings.size() << " warning"
                  << (validation_warnings.size() == 1 ? "" : "s") << " (a strict run would stop)\n";
        return exit_run_failed;
      }
      std::size_t points = 0;
      for (const auto& c : plan.cases) points += c.points.size();
      std::cout << config << ": OK (study '" << plan.name << "', " << plan.cases.size() << " case"
                << (plan.cases.size() == 1 ? "" : "s") << ", " << points << " run" << (points == 1 ? "" : "s") << ")\n";
      return 0;
    }

    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    drillsim::host::RunOptions options;
    // Fixed now, so a checkpointed run records the folder it will resume into.
    options.output = out_dir.empty() ? drillsim::host::default_output_directory(plan.name, shared_stamp(mpi))
                                     : std::filesystem::path(out_dir);
    options.checkpoint_every = checkpoint_every;
    options.resume = manifest.has_value();
    options.overrides = sets;
    options.cases = only_cases;
    options.seed_override = seed;
    options.threads = threads;
    options.quiet = quiet;
    options.force = force;
    options.strict = strict;
    options.validation_warnings = validation_warnings;
    options.validated = &validated;
    options.sample_block = sample_block;
    options.stop = &stop_requested;
    options.stop_signal = &stop_signal;
    options.mpi = &mpi;
    for (int i = 0; i < argc; ++i) options.command_line += (i ? " " : "") + std::string(argv[i]);
    options.prior_stages = {{"load_plugins_s", std::chrono::duration<double>(t1 - t0).count()},
                            {"validate_config_s", std::chrono::duration<double>(t2 - t1).count()}};
    const auto outcome = drillsim::host::run_study(plan, registry, options);
    if (!mpi.is_root()) return 0;
    for (const auto& w : outcome.warnings) std::cerr << "warning: " << w << "\n";
    bool plots = false;
    for (const auto& f : outcome.files) plots = plots || f.rfind("plots/", 0) == 0;
    std::cout << "results: " << outcome.directory.string() << "/ (summary.json, run.json, config.resolved.toml, "
              << outcome.files.size() << " files)\n";
    if (plots) std::cout << "plots:   " << (outcome.directory / "plots").string() << "/\n";
    return 0;
  } catch (const drillsim::host::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_usage;
  } catch (const drillsim::host::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_usage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_usage;
  } catch (const drillsim::host::RunError& e) {
    std::cerr << "error: run failed: " << e.what() << "\n";
    return exit_run_failed;
  } catch (const std::exception& e) {
    std::cerr << "error: run failed: " << e.what() << "\n";
    return exit_run_failed;
  }
}
