// Out-of-line virtual destructors: they anchor each interface's vtable and type_info in the SDK
// library, so dynamic_cast works between the host and plugins loaded with RTLD_LOCAL.
#include "drillsim/sdk.hpp"

namespace drillsim {

Plugin::~Plugin() = default;
RandomInput::~RandomInput() = default;
FrictionLaw::~FrictionLaw() = default;
BitRockLaw::~BitRockLaw() = default;
ElementModel::~ElementModel() = default;
DragModel::~DragModel() = default;
Controller::~Controller() = default;
Solver::~Solver() = default;
PostProcessor::~PostProcessor() = default;
StudyContext::~StudyContext() = default;
ConfigReport::~ConfigReport() = default;
ResultSink::~ResultSink() = default;

Status BitRockLaw::expectation(const GaussianBitState&, const FrictionLaw*, BitRockExpectation&) const noexcept {
  return Status::not_provided("this bit-rock law has no closed-form expectations");
}

Status ElementModel::static_load(double* force) const noexcept {
  for (std::size_t i = 0; i < dof_count(); ++i) force[i] = 0.0;
  return Status::ok();
}

Status Solver::validate(StudyContext&, ConfigReport&) noexcept { return Status::ok(); }

Status PostProcessor::analyse(const std::vector<SampleSet>&, ResultSink&) noexcept { return Status::ok(); }

Status PostProcessor::write(const ResultStore&, const std::string&, WriteReport&) noexcept { return Status::ok(); }

const char* to_string(PluginKind kind) noexcept {
  switch (kind) {
    case PluginKind::element_model: return "element_model";
    case PluginKind::bit_rock_law: return "bit_rock_law";
    case PluginKind::friction_law: return "friction_law";
    case PluginKind::random_input: return "random_input";
    case PluginKind::solver: return "solver";
    case PluginKind::post_processor: return "post_processor";
    case PluginKind::drag_model: return "drag_model";
    case PluginKind::controller: return "controller";
  }
  return "unknown";
}

}  // namespace drillsim
