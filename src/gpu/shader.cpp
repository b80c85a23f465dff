#include "gpu/shader.h"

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

void expandInto(const std::string& file, std::vector<std::string>& files, std::string& out,
                int depth) {
  if (depth > 16) throw GpuError("shaders/" + file + ": #include nested too deeply");
  const int index = static_cast<int>(files.size());
  files.push_back(file);
  std::istringstream in(shaderText(file));
  std::string line;
  int lineNo = 0;
  static const std::regex include(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
  out += "#line 1 " + std::to_string(index) + "\n";
  while (std::getline(in, line)) {
    ++lineNo;
    std::smatch m;
    if (std::regex_match(line, m, include)) {
      expandInto(m[1].str(), files, out, depth + 1);
      out += "#line " + std::to_string(lineNo + 1) + " " + std::to_string(index) + "\n";
    } else {
      out += line + "\n";
    }
  }
}

// Mesa reports "0:12(7): error: ..."; turn the source number back into a file name.
std::string readableLog(const std::string& log, const std::vector<std::string>& files) {
  static const std::regex loc(R"((\d+):(\d+)\((\d+)\))");
  std::string out;
  std::sregex_iterator it(log.begin(), log.end(), loc), end;
  std::size_t last = 0;
  for (; it != end; ++it) {
    const auto& m = *it;
    const std::size_t idx = std::stoul(m[1].str());
    out += log.substr(last, m.position(0) - last);
    out += (idx < files.size() ? "shaders/" + files[idx] : m[1].str()) + ":" + m[2].str() + ":" +
           m[3].str();
    last = m.position(0) + m.length(0);
  }
  out += log.substr(last);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\0')) out.pop_back();
  return out;
}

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
      throw GpuError("shader compilation failed:\n" +
                     readableLog(infoLog(sh.get(), gl::GetShaderiv, gl::GetShaderInfoLog), files));
    gl::AttachShader(program.get(), sh.get());
    names += (names.empty() ? "" : " + ") + st.file;
    shaders.push_back(std::move(sh));
  }
  gl::LinkProgram(program.get());
  if (!objectStatus(program.get(), GL_LINK_STATUS, gl::GetProgramiv))
    throw GpuError("shader link failed (" + names +
                   "): " + infoLog(program.get(), gl::GetProgramiv, gl::GetProgramInfoLog));
  return program;
}

}  // namespace linea::gpu
