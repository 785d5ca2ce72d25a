#include "step_kernels.hpp"

#include <cmath>
#include <cstring>
#include <drillsim/random_block.hpp>
#include <limits>

namespace drillsim::sdof {

namespace {  // the copies are internal: close_common() below picks one

#define DRILLSIM_ISA_KERNELS "step_kernels.inc"
#include <drillsim/isa_copies.inc>

}  // namespace

void predict_all(const StepBlock& step) noexcept { DRILLSIM_ISA_DISPATCH(predict_all, step); }

std::size_t close_common(const StepBlock& step) noexcept { DRILLSIM_ISA_DISPATCH(close_common, step); }

}  // namespace drillsim::sdof
