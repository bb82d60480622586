#pragma once
// The `graph` and `reward` subcommands of host_learner: a family's task graph and rewards
// evaluated on tables of states (state_table.hpp), without a robot. Each adds a subcommand to
// `app` whose callback does the work; an error prints "host_learner <cmd>: <what>" on stderr and
// ends the parse with exit code 1 (CLI::RuntimeError).
//
//   graph  --family F                 tasks and declared edges:
//                                       tasks: recenter lift ...
//                                       edge: recenter -> lift      (one line per edge)
//   graph  --family F --dot           the same as a Graphviz digraph
//   graph  --family F --describe      the CSV columns the family reads, as one CSV header line
//   graph  --family F --states S.csv  line 1: constants_json(); line 2: "row,prev_task,selected";
//                                     then per row "<i>,<prev_task>,<selected task>"
//   reward --family F --task T --states S.csv
//                                     line 1: constants_json(); line 2: "row,reward,success";
//                                     then per row "<i>,<reward>,<0|1>"
// Both take --config-dir DIR (default: default_config_dir, the source tree's
// host_learner/config/families). Rows are numbered from 0 in file order.
#include <string>

namespace CLI {
class App;
}

namespace mtrf::host {

void add_graph_command(CLI::App& app, std::string default_config_dir);
void add_reward_command(CLI::App& app, std::string default_config_dir);
// host_learner operator VERB --robot FILE [--robot-id ID] (--auth-key FILE | --no-auth):
// a person's hold / resume / estop / reset_fault / shutdown (session 0), resent every 250 ms
// until CTRL_STATUS shows it done (shutdown: the statuses stop); prints "operator: VERB done:
// <mode, codes, held, attention>" and exits 0, or says what the controller shows and exits 1.
void add_operator_command(CLI::App& app);

}  // namespace mtrf::host
