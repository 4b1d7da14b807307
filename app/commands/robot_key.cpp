// pushbench robot-key: makes the robot link's shared key (docs/ROBOT_LINK.md, "The key"), 32
// random bytes in a new file of mode 0600. The controller and the robot take the same file with
// --key; the file is never overwritten.
#include <cstdio>
#include <memory>

#include "app/cli.h"
#include "engine/core/error.h"
#include "link/protocol/link_key.h"

namespace pushbench::app {

void register_robot_key(CLI::App& app, Action& action) {
  auto out = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand(
      "robot-key",
      "Make a key for the robot link (PB2): 32 random bytes in a new file only you may read. Give "
      "the same file to the controller and to the robot with --key; copy it to the robot over a "
      "channel you trust (scp, a USB stick), never over the link itself");
  c->add_option("--out", *out, "The key file to create (refused if it exists)")->required();
  c->callback([out, &action] {
    action = [out] {
      try {
        link::write_new_key(*out);
      } catch (const InputError& e) {
        throw InputError(std::string("--out ") + e.what());
      }
      std::printf("robot-key: wrote %s (32 bytes, mode 0600)\n", out->c_str());
      return 0;
    };
  });
}

}  // namespace pushbench::app
