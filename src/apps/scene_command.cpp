// `linea scene NAME -o FILE.gltf`: writes one of the shipped scenes (src/scene/scene_generators).
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/options.h"
#include "scene/scene_generators.h"

namespace linea::app {

namespace {

std::string sceneUsage() {
  std::string s = R"(usage: linea scene NAME -o FILE.gltf [--level N]
       linea scene --list

Writes one of linea's scenes as glTF 2.0 (with LINEA_lights_linear, LINEA_materials_phong and
LINEA_occluder), the same bytes on every run.

options:
  -o, --output FILE   the .gltf to write (default: NAME.gltf in the current folder)
  --level N           recursion depth of sphereflake and tetrahedron
  --list              list the scenes
  -h, --help          show this help

scenes:
)";
  for (const SceneGenerator& g : sceneGenerators()) {
    std::string line = "  " + g.name;
    line.resize(18, ' ');
    s += line + g.description;
    if (g.hasLevel)
      s += " (--level 1.." + std::to_string(g.maxLevel) + ", default " +
           std::to_string(g.defaultLevel) + ")";
    s += "\n";
  }
  return s;
}

}  // namespace

int sceneCommand(const std::vector<std::string>& args) {
  std::string name, output;
  int level = 0;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= args.size()) throw UsageError(a + ": missing value");
        return args[++i];
      };
      if (a == "-h" || a == "--help") {
        std::fputs(sceneUsage().c_str(), stdout);
        return 0;
      } else if (a == "--list") {
        for (const SceneGenerator& g : sceneGenerators()) std::printf("%s\n", g.name.c_str());
        return 0;
      } else if (a == "-o" || a == "--output") {
        output = value();
      } else if (a == "--level") {
        level = parseInt("--level", value(), 1, 64);
      } else if (!a.empty() && a[0] == '-') {
        throw UsageError("unknown option '" + a + "' (see linea scene --help)");
      } else if (name.empty()) {
        name = a;
      } else {
        throw UsageError("unexpected argument '" + a + "'");
      }
    }
    if (name.empty()) throw UsageError("no scene name given (see linea scene --list)");
    const SceneGenerator* g = nullptr;
    for (const SceneGenerator& s : sceneGenerators())
      if (s.name == name) g = &s;
    if (!g) throw UsageError("unknown scene '" + name + "' (see linea scene --list)");
    if (level != 0 && !g->hasLevel) throw UsageError("--level: " + name + " has no levels");
    if (level > g->maxLevel)
      throw UsageError("--level: " + name + " goes up to " + std::to_string(g->maxLevel));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 2;
  }
  if (output.empty()) output = name + ".gltf";
  try {
    generateScene(name, level)->write(output);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "linea: error: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "linea: wrote %s\n", output.c_str());
  return 0;
}

}  // namespace linea::app
