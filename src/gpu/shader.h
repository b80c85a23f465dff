// Shader programs from the embedded sources (shaders/ compiled into the binary), with
// `#include "lib/x.glsl"` resolved and compile errors reported as file:line: message.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gpu/gl_objects.h"

namespace linea::gpu {

// Every file under shaders/, keyed by its path relative to shaders/ (generated at build time).
const std::map<std::string, std::string>& embeddedShaders();

struct ShaderStage {
  GLenum stage;      // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, GL_COMPUTE_SHADER
  std::string file;  // e.g. "lighting.frag"
};

// The source of `file` with its includes expanded, `defines` inserted after #version, and
// #line directives whose source numbers index `files` (for error messages).
std::string expandShaderSource(const std::string& file,
                               const std::vector<std::pair<std::string, std::string>>& defines,
                               std::vector<std::string>& files);

// Compiles and links; throws GpuError with readable messages.
Program buildProgram(const std::vector<ShaderStage>& stages,
                     const std::vector<std::pair<std::string, std::string>>& defines = {});

}  // namespace linea::gpu
