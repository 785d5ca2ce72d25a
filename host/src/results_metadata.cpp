#include "results_metadata.hpp"

#include <hdf5.h>

#include "drillsim/build_info.hpp"
#include "study_runner.hpp"
#include "sweep_outputs.hpp"

namespace drillsim::host {

namespace {

/// An open HDF5 object, closed on scope exit whatever happens (the C API has no destructors).
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[nodiscard]] hid_t get() const noexcept { return id_; }
  [[nodiscard]] bool valid() const noexcept { return id_ >= 0; }
  /// Closes now and reports whether the close succeeded (a file's close flushes it).
  bool close() {
    const herr_t status = close_(id_);
    id_ = -1;
    return status >= 0;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

class Stamp {
 public:
  Stamp(hid_t object, std::string where) : object_(object), where_(std::move(where)) {}

  void text(const std::string& name, const std::string& value) const {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    const char* pointer = value.c_str();
    write(name, type.get(), &pointer);
  }
  void number(const std::string& name, double value) const { write(name, H5T_IEEE_F64LE, &value, H5T_NATIVE_DOUBLE); }
  void count(const std::string& name, unsigned long long value) const {
    write(name, H5T_STD_U64LE, &value, H5T_NATIVE_ULLONG);
  }

 private:
  void write(const std::string& name, hid_t file_type, const void* data, hid_t memory_type = -1) const {
    if (H5Aexists(object_, name.c_str()) > 0) H5Adelete(object_, name.c_str());
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attribute(H5Acreate2(object_, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid() || H5Awrite(attribute.get(), memory_type < 0 ? file_type : memory_type, data) < 0)
      throw RunError("cannot write attribute '" + name + "' on '" + where_ + "' of results.h5");
  }
  hid_t object_;
  std::string where_;
};

/// Silences libhdf5's own error printing for the scope (failures become RunError).
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace

void stamp_results_h5(const std::filesystem::path& folder, const StudyPlan& plan) {
  const std::filesystem::path path = folder / "results.h5";
  if (!std::filesystem::exists(path)) return;  // no hdf5 writer in this study
  QuietErrors quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw RunError("cannot open '" + path.string() + "' to add the run's metadata");
  const Stamp root(file.get(), "/");
  root.text("drillsim_version", build::version);
  root.text("git_revision", build::git_revision);
  root.text("build_type", build::build_type);
  root.text("study", plan.name);
  root.text("description", plan.description);
  root.count("seed", plan.seed);
  root.text("config", plan.resolved_toml);
  if (!plan.has_cases && !plan.cases.empty()) root.text("case", plan.cases.front().name);
  for (const CasePlan& case_plan : plan.cases) {
    const std::string prefix = plan.has_cases ? case_plan.name + "/" : "";
    if (plan.has_cases && H5Lexists(file.get(), case_plan.name.c_str(), H5P_DEFAULT) > 0) {
      Handle group(H5Gopen2(file.get(), case_plan.name.c_str(), H5P_DEFAULT), H5Gclose);
      if (group.valid()) Stamp(group.get(), case_plan.name).text("case", case_plan.name);
    }
    if (!plan.has_sweep) continue;
    for (std::size_t p = 0; p < case_plan.points.size(); ++p) {
      const std::string name = prefix + sweep_point_name(p);
      if (H5Lexists(file.get(), name.c_str(), H5P_DEFAULT) <= 0) continue;  // this point wrote no arrays
      Handle group(H5Gopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
      if (!group.valid()) continue;
      const Stamp stamp(group.get(), name);
      stamp.count("sweep_point", p);
      stamp.text("case", case_plan.name);
      const SweepPoint& point = case_plan.points[p];
      for (const auto& [swept, value] : point.numeric) {
        stamp.number(swept, value);
        stamp.text(swept + "_unit", swept_unit(point.study, swept));
      }
      for (const auto& [swept, value] : point.labels) stamp.text(swept, value);
    }
  }
  if (!file.close()) throw RunError("cannot finish '" + path.string() + "' after adding the metadata");
}

}  // namespace drillsim::host
