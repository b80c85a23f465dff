// linea: one program, subcommands (DESIGN.md section 4).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "apps/commands.h"

namespace {

const char* kUsage = R"(usage: linea COMMAND [options]

linea renders scenes lit by linear light sources (tubes), shaded analytically per fragment
(Poulin & Amanatides 1990).

commands:
  render SCENE   render a glTF or NFF scene headless to PNG / EXR (linea render --help)
  view SCENE     fly through a scene in a window, changing the quality (linea view --help)
  scene NAME     write one of linea's scenes as glTF (linea scene --help)
  bench          measure speed and accuracy: the paper's tables, curves (linea bench --help)

exit status: 0 success, 2 bad input (usage or scene), 1 other failure.
)";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    if (command == "render") return linea::app::renderCommand(args);
    if (command == "view") return linea::app::viewCommand(args);
    if (command == "scene") return linea::app::sceneCommand(args);
    if (command == "bench") return linea::app::benchCommand(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "linea: error: unknown command '%s' (see linea --help)\n", command.c_str());
  return 2;
}
