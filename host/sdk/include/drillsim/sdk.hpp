// Everything a plugin author needs: include this one header.
#pragma once

#include "drillsim/bit_rock_law.hpp"
#include "drillsim/controller.hpp"
#include "drillsim/counts.hpp"
#include "drillsim/drag_model.hpp"
#include "drillsim/element_model.hpp"
#include "drillsim/friction_law.hpp"
#include "drillsim/nearest_name.hpp"
#include "drillsim/parameters.hpp"
#include "drillsim/plugin.hpp"
#include "drillsim/post_processor.hpp"
#include "drillsim/random.hpp"
#include "drillsim/random_input.hpp"
#include "drillsim/results.hpp"
#include "drillsim/solver.hpp"
#include "drillsim/status.hpp"
