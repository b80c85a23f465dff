// The subcommands of `linea`. Each returns the process exit status.
#pragma once

#include <string>
#include <vector>

namespace linea::app {

int renderCommand(const std::vector<std::string>& args);
int viewCommand(const std::vector<std::string>& args);
int sceneCommand(const std::vector<std::string>& args);
int benchCommand(const std::vector<std::string>& args);

}  // namespace linea::app
