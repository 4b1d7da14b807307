// pushbench experiment: the sweeps, one subcommand each (table, headings, placement, obstacles,
// learning, transfer, merge, status), writing JSON and Markdown.
#include "app/commands/experiment/common.h"

namespace pushbench::app {

void register_experiment(CLI::App& app, Action& action, const std::vector<std::string>& argv) {
  const SharedOptions o = std::make_shared<ExperimentOptions>();
  o->argv = argv;
  CLI::App* e = app.add_subcommand(
      "experiment",
      "The sweeps: table (Fig. 11), learning (Fig. 9), headings, placement, obstacles and "
      "transfer; merge joins the shards of one, status shows how far one has gone.");
  e->require_subcommand(1);
  register_table(e, o, action);
  register_headings(e, o, action);
  register_placement(e, o, action);
  register_obstacles(e, o, action);
  register_learning(e, o, action);
  register_transfer(e, o, action);
  register_merge(e, o, action);
  register_status(e, o, action);
}

}  // namespace pushbench::app
