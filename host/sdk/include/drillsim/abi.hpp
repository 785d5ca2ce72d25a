// ABI version and build fingerprint. The host refuses a plugin whose info record differs in any field:
// a mismatch in the C++ runtime ABI or Eigen's alignment corrupts memory silently, so it must never load.
#pragma once

#include <cstdint>

#ifndef EIGEN_MAX_ALIGN_BYTES
#include <Eigen/Core>
#endif

namespace drillsim {

/// Bumped whenever an SDK interface changes layout or meaning.
/// 2: BitRockLaw::harmonic_torque, BitRockExpectation's stiffness ratios, Plot's colour range, ParamType::file.
/// 3: Solver::validate and ConfigReport (`drillsim check` runs every rule a run would), Status::key and
///    ParameterError (errors located at their key), Slot::nature / members (random variables vs processes).
/// 4: the model contract: ElementModel::dofs (name, unit, roles), order (first-order models), nonlinear_force
///    (a block of samples, structure of arrays, with Jacobians), drives, contacts and the typed operating_point
///    that replaces the solvers' string lookups in derived_quantities (which stays, for summary.json only).
inline constexpr std::uint32_t abi_version = 4;

#if defined(__clang__)
#define DRILLSIM_COMPILER_ID "clang " __clang_version__
#elif defined(__GNUC__)
#define DRILLSIM_COMPILER_ID "gcc " __VERSION__
#else
#define DRILLSIM_COMPILER_ID "unknown"
#endif

#ifdef _GLIBCXX_USE_CXX11_ABI
inline constexpr int glibcxx_cxx11_abi = _GLIBCXX_USE_CXX11_ABI;
#else
inline constexpr int glibcxx_cxx11_abi = -1;
#endif

inline constexpr int eigen_max_align_bytes = EIGEN_MAX_ALIGN_BYTES;

}  // namespace drillsim
