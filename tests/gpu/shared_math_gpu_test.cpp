// The GPU (llvmpipe through OSMesa) against the C++ build of the same shaders/lib functions.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "core/chebyshev.h"
#include "gpu/context.h"
#include "gpu/renderer.h"
#include "gpu/shader.h"
#include "gpu/test_context.h"

namespace linea::gpu {
namespace {

using glm::vec3;
using glm::vec4;

struct EvalInput {
  vec4 P, N, R, A, B;
};
static_assert(sizeof(EvalInput) == 80);

vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  return glm::normalize(vec3(g(rng), g(rng), g(rng)));
}

// Both emission models: every other configuration is a cylinder light (with its n + 1 fits,
// which follow the isotropic ones in the table, as the renderer lays them out).
TEST(SharedMathGpu, LinearAndPointLightMatchTheCppBuild) {
  auto ctx = createTestContext();
  const std::vector<float> shininess = {0.0f, 1.0f, 8.0f, 64.0f, 1000.0f, 10000.0f};
  std::vector<ChebFit> fits;
  for (float n : shininess) fits.push_back(fitSpecularLobe(n, ChebSettings{}));
  for (float n : shininess) fits.push_back(fitSpecularLobe(n, Emission::cylinder, ChebSettings{}));
  const int cylinderOffset = int(shininess.size());
  Texture table = makeChebTexture(packChebTable(fits));

  std::mt19937 rng(99);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  std::vector<EvalInput> in;
  const int count = 4096;
  for (int i = 0; i < count; ++i) {
    EvalInput e;
    const vec3 N = randomUnit(rng);
    const vec3 mid = randomUnit(rng) * (0.2f + 3.0f * U(rng));
    const vec3 u = randomUnit(rng);
    const float L = 0.1f + 3.0f * U(rng);
    vec3 R = glm::normalize(mid + 0.3f * randomUnit(rng));
    if (i % 3 == 0) R = randomUnit(rng);
    // Every 17th point lies on the light's line (on the segment or beyond an end).
    e.P = i % 17 == 0 ? vec4(mid + 0.5f * L * u * (U(rng) - 0.5f) * 3.0f, 0.0f) : vec4(0.0f);
    const bool cylinder = (i / 2) % 2 == 1;
    e.P.w = float(i % int(shininess.size()) + (cylinder ? cylinderOffset : 0));
    e.N = vec4(N, cylinder ? float(shared::LINEA_EMISSION_CYLINDER) : 0.0f);
    e.R = vec4(R, 0.0f);
    e.A = vec4(mid - 0.5f * L * u, 0.0f);
    e.B = vec4(mid + 0.5f * L * u, 0.0f);
    in.push_back(e);
  }
  Buffer inputs = Buffer::create(), outputs = Buffer::create();
  gl::NamedBufferStorage(inputs.get(), GLsizeiptr(in.size() * sizeof(EvalInput)), in.data(), 0);
  gl::NamedBufferStorage(outputs.get(), GLsizeiptr(in.size() * sizeof(vec4)), nullptr, 0);
  Program prog = buildProgram({{GL_COMPUTE_SHADER, "test/eval_linear_light.comp"}});
  gl::UseProgram(prog.get());
  gl::ProgramUniform1i(prog.get(), gl::GetUniformLocation(prog.get(), "count"), count);
  gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, inputs.get());
  gl::BindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, outputs.get());
  gl::BindTextureUnit(shared::LINEA_TEXTURE_UNIT_CHEB, table.get());
  gl::DispatchCompute(GLuint((count + 63) / 64), 1, 1);
  gl::MemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<vec4> out(in.size());
  gl::GetNamedBufferSubData(outputs.get(), 0, GLsizeiptr(out.size() * sizeof(vec4)), out.data());
  checkGlError("compute");

  double worst = 0.0;
  int bitExact = 0;
  for (int i = 0; i < count; ++i) {
    const EvalInput& e = in[std::size_t(i)];
    const ChebFit& fit = fits[std::size_t(e.P.w)];
    const int emission = int(e.N.w);
    const glm::vec2 lin = shared::linearLightUnshadowedModel(vec3(e.P), vec3(e.N), vec3(e.R),
                                                             vec3(e.A), vec3(e.B), emission, fit);
    glm::vec2 pt =
        shared::pointLightTerms(vec3(e.P), vec3(e.N), vec3(e.R), vec3(e.A), fit.shininess);
    if (emission == shared::LINEA_EMISSION_CYLINDER)
      pt *= shared::cylinderWeight(vec3(e.P), vec3(e.A), glm::normalize(vec3(e.B) - vec3(e.A)));
    const vec4 cpu(lin, pt);
    for (int c = 0; c < 4; ++c) {
      ASSERT_TRUE(std::isfinite(out[std::size_t(i)][c])) << i;
      ASSERT_GE(out[std::size_t(i)][c], 0.0f) << i;
      // On the line the integrals are ~1/clearance and their value hangs on the last bits of
      // P: there only finiteness is the contract (DESIGN.md section 2, tested in core).
      if (i % 17 == 0) continue;
      // Different libm (atan, pow, exp) and fma contraction on the two sides: a few float
      // ulps, relative, with an absolute floor for the far tails of the n = 1e4 lobes.
      const double diff = std::abs(double(out[std::size_t(i)][c]) - cpu[c]);
      const double rel = diff / std::max(std::abs(double(cpu[c])), 1e-6);
      worst = std::max(worst, std::min(rel, diff * 1e3));
      EXPECT_LT(diff, 5e-4 * std::abs(cpu[c]) + 1e-6)
          << "config " << i << " component " << c << " gpu " << out[std::size_t(i)][c] << " cpu "
          << cpu[c];
      if (out[std::size_t(i)][c] == cpu[c]) ++bitExact;
    }
  }
  std::printf("GPU vs C++ build: largest relative difference %.2e, %d of %d values identical\n",
              worst, bitExact, 4 * count);
}

TEST(ShaderLoading, CompileErrorsNameTheFileAndLine) {
  auto ctx = createTestContext();
  std::vector<std::string> files;
  const std::string src = expandShaderSource("lighting.frag", {{"LINEA_TEST", "1"}}, files);
  EXPECT_EQ(src.rfind("#version 450 core", 0), 0u);
  EXPECT_NE(src.find("#define LINEA_TEST 1"), std::string::npos);
  ASSERT_GE(files.size(), 5u);
  EXPECT_EQ(files[0], "lighting.frag");
  EXPECT_THROW(buildProgram({{GL_FRAGMENT_SHADER, "no_such_file.frag"}}), GpuError);
  // A define that breaks the shared library must be reported with the library's file name.
  try {
    buildProgram({{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "lighting.frag"}},
                 {{"safeSqrt", "1 +"}});
    FAIL() << "expected a compile error";
  } catch (const GpuError& e) {
    EXPECT_NE(std::string(e.what()).find("shaders/lib/safe_math.glsl:"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace linea::gpu
