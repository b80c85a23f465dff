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
// #line directives whose source numbers index `files` (for error messages); the lines of
// files[i] are numbered from i * 100000, as Mesa drops the source number from most messages.
std::string expandShaderSource(const std::string& file,
                               const std::vector<std::pair<std::string, std::string>>& defines,
                               std::vector<std::string>& files);

// A compiler log with each location made file:line (Mesa's "0:12(7): error:" as
// shaders/F:12:7: error:, NVIDIA's "0(43) : error C0000:" as shaders/F:43 : error C0000:,
// AMD's "ERROR: 0:43: ..." as ERROR: shaders/F:43: ...), with `files` and the line numbering
// of expandShaderSource: the line, or else the source number, says the file. Other lines stay
// as they are.
std::string readableShaderLog(const std::string& log, const std::vector<std::string>& files);

// What a program spends of GL_MAX_COMBINED_SHADER_OUTPUT_RESOURCES (each array element counts).
struct OutputResources {
  int storageBlocks = 0, images = 0, fragmentOutputs = 0;
  int total() const { return storageBlocks + images + fragmentOutputs; }
};
OutputResources outputResources(GLuint program);
// Throws GpuError naming `program`, its counts and the limit where total() exceeds `limit`.
void checkOutputResources(const std::string& program, const OutputResources& used, GLint limit);

// Compiles and links; throws GpuError with readable messages. A program with more storage
// blocks, images and fragment outputs than GL_MAX_COMBINED_SHADER_OUTPUT_RESOURCES allows is
// refused with a message saying so (a driver may link it and then misbehave).
Program buildProgram(const std::vector<ShaderStage>& stages,
                     const std::vector<std::pair<std::string, std::string>>& defines = {});

}  // namespace linea::gpu
