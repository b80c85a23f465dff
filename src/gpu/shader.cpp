#include "gpu/shader.h"

#include <algorithm>
#include <regex>
#include <sstream>

namespace linea::gpu {

namespace {

const std::string& shaderText(const std::string& file) {
  const auto& all = embeddedShaders();
  auto it = all.find(file);
  if (it == all.end()) throw GpuError("shader file not found: shaders/" + file);
  return it->second;
}

// Each file's lines are numbered from index * kLinesPerFile (the main file, index 0, from 1):
// Mesa reports the source-string number of #line only for syntax errors and 0 for the rest
// (its YYLLOC_DEFAULT clears it), so the line number alone must say the file.
constexpr long kLinesPerFile = 100000;

void expandInto(const std::string& file, std::vector<std::string>& files, std::string& out,
                int depth) {
  if (depth > 16) throw GpuError("shaders/" + file + ": #include nested too deeply");
  const int index = static_cast<int>(files.size());
  files.push_back(file);
  std::istringstream in(shaderText(file));
  std::string line;
  long lineNo = 0;
  static const std::regex include(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
  auto lineDirective = [&](long next) {
    return "#line " + std::to_string(index * kLinesPerFile + next) + " " + std::to_string(index) +
           "\n";
  };
  out += lineDirective(1);
  while (std::getline(in, line)) {
    ++lineNo;
    if (lineNo >= kLinesPerFile) throw GpuError("shaders/" + file + ": too many lines");
    std::smatch m;
    if (std::regex_match(line, m, include)) {
      expandInto(m[1].str(), files, out, depth + 1);
      out += lineDirective(lineNo + 1);
    } else {
      out += line + "\n";
    }
  }
}

}  // namespace

std::string readableShaderLog(const std::string& log, const std::vector<std::string>& files) {
  // Each driver's location at the start of a line, with the source-string number that the
  // #line directives set (GLSL 4.50 section 3.3). $1 is what precedes the location.
  struct Format {
    std::regex pattern;
    int source, line, column;  // submatch numbers; 0: none
  };
  static const Format formats[] = {
      {std::regex(R"(^()(\d+):(\d+)\((\d+)\))"), 2, 3, 4},   // Mesa: 0:12(7): error:
      {std::regex(R"(^()(\d+)\((\d+)\)(?= ?:))"), 2, 3, 0},  // NVIDIA: 0(43) : error C0000:
      {std::regex(R"(^((?:ERROR|WARNING): )(\d+):(\d+)(?=:))"), 2, 3, 0},  // AMD: ERROR: 0:43:
  };
  // file:line of a reported source number and line: the line says the file where it is past
  // the main file's numbers (expandInto), else the source number does.
  auto where = [&](const std::string& sourceText, const std::string& lineText) {
    const unsigned long source = std::stoul(sourceText), line = std::stoul(lineText);
    const unsigned long index = line >= kLinesPerFile ? line / kLinesPerFile : source;
    if (index >= files.size()) return sourceText + ":" + lineText;
    return "shaders/" + files[index] + ":" + std::to_string(line % kLinesPerFile);
  };
  std::string out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && (line.back() == '\0' || line.back() == '\r')) line.pop_back();
    for (const Format& f : formats) {
      std::smatch m;
      if (!std::regex_search(line, m, f.pattern)) continue;
      std::string loc = m[1].str() + where(m[f.source].str(), m[f.line].str());
      if (f.column) loc += ":" + m[f.column].str();
      line = loc + line.substr(static_cast<std::size_t>(m.length(0)));
      break;
    }
    out += line + "\n";
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\0')) out.pop_back();
  return out;
}

namespace {

// Shaders and programs report status and logs through parallel entry points.
template <typename GetIv>
bool objectStatus(GLuint object, GLenum status, GetIv getIv) {
  GLint ok = 0;
  getIv(object, status, &ok);
  return ok != 0;
}

template <typename GetIv, typename GetLog>
std::string infoLog(GLuint object, GetIv getIv, GetLog getLog) {
  GLint len = 0;
  getIv(object, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
  getLog(object, len, nullptr, log.data());
  return log;
}

}  // namespace

std::string expandShaderSource(const std::string& file,
                               const std::vector<std::pair<std::string, std::string>>& defines,
                               std::vector<std::string>& files) {
  std::string body;
  expandInto(file, files, body, 0);
  // Put #version first, then the defines, then the rest.
  const std::size_t v = body.find("#version");
  if (v == std::string::npos) throw GpuError("shaders/" + file + ": no #version line");
  const std::size_t eol = body.find('\n', v);
  std::string head = body.substr(v, eol - v + 1);
  std::string rest = body.substr(0, v) + "\n" + body.substr(eol + 1);
  std::string defs;
  for (const auto& [k, val] : defines) defs += "#define " + k + " " + val + "\n";
  return head + defs + rest;
}

OutputResources outputResources(GLuint program) {
  // Sum of the array sizes of `interface`'s active resources, those of image type only where
  // asked (the image types are the contiguous enums GL_IMAGE_1D .. GL_UNSIGNED_INT_IMAGE_2D_
  // MULTISAMPLE_ARRAY of ARB_shader_image_load_store).
  auto count = [&](GLenum interface, bool imagesOnly) {
    GLint n = 0;
    gl::GetProgramInterfaceiv(program, interface, GL_ACTIVE_RESOURCES, &n);
    int total = 0;
    for (GLint i = 0; i < n; ++i) {
      if (interface == GL_SHADER_STORAGE_BLOCK) {
        ++total;  // an array of blocks lists each element as its own block
        continue;
      }
      const GLenum props[2] = {GL_TYPE, GL_ARRAY_SIZE};
      GLint v[2] = {0, 1};
      gl::GetProgramResourceiv(program, interface, static_cast<GLuint>(i), 2, props, 2, nullptr, v);
      const bool image = v[0] >= GL_IMAGE_1D && v[0] <= GL_UNSIGNED_INT_IMAGE_2D_MULTISAMPLE_ARRAY;
      if (!imagesOnly || image) total += std::max(v[1], 1);
    }
    return total;
  };
  OutputResources r;
  r.storageBlocks = count(GL_SHADER_STORAGE_BLOCK, false);
  r.images = count(GL_UNIFORM, true);
  r.fragmentOutputs = count(GL_PROGRAM_OUTPUT, false);
  return r;
}

void checkOutputResources(const std::string& program, const OutputResources& used, GLint limit) {
  if (limit <= 0 || used.total() <= limit) return;
  throw GpuError(program + " uses " + std::to_string(used.total()) + " output resources (" +
                 std::to_string(used.storageBlocks) + " storage blocks, " +
                 std::to_string(used.images) + " images, " + std::to_string(used.fragmentOutputs) +
                 " fragment outputs), more than the " + std::to_string(limit) +
                 " this GL allows (GL_MAX_COMBINED_SHADER_OUTPUT_RESOURCES)");
}

Program buildProgram(const std::vector<ShaderStage>& stages,
                     const std::vector<std::pair<std::string, std::string>>& defines) {
  Program program = Program::create();
  std::vector<Shader> shaders;
  std::string names;
  for (const ShaderStage& st : stages) {
    std::vector<std::string> files;
    const std::string src = expandShaderSource(st.file, defines, files);
    Shader sh(st.stage);
    const char* text = src.c_str();
    gl::ShaderSource(sh.get(), 1, &text, nullptr);
    gl::CompileShader(sh.get());
    if (!objectStatus(sh.get(), GL_COMPILE_STATUS, gl::GetShaderiv))
      throw GpuError(
          "shader compilation failed:\n" +
          readableShaderLog(infoLog(sh.get(), gl::GetShaderiv, gl::GetShaderInfoLog), files));
    gl::AttachShader(program.get(), sh.get());
    names += (names.empty() ? "" : " + ") + st.file;
    shaders.push_back(std::move(sh));
  }
  gl::LinkProgram(program.get());
  if (!objectStatus(program.get(), GL_LINK_STATUS, gl::GetProgramiv))
    throw GpuError("shader link failed (" + names +
                   "): " + infoLog(program.get(), gl::GetProgramiv, gl::GetProgramInfoLog));
  // A driver may link a program past the limit and then misbehave: refuse it here.
  checkOutputResources(names, outputResources(program.get()),
                       glLimits().maxCombinedShaderOutputResources);
  return program;
}

}  // namespace linea::gpu
