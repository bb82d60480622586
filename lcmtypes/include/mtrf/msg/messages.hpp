#pragma once
// Every message type of the contract (docs/messages.md) with its construction and validation.

#include "mtrf/msg/action.hpp"
#include "mtrf/msg/command.hpp"
#include "mtrf/msg/controller_status.hpp"
#include "mtrf/msg/joint_state.hpp"
#include "mtrf/msg/mocap.hpp"
#include "mtrf/msg/observation.hpp"
#include "mtrf/msg/safety_event.hpp"
#include "mtrf/msg/sim_command.hpp"
#include "mtrf/msg/training_stats.hpp"
