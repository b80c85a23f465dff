// `linea bench --suites emission`: what the cylinder emission model (DESIGN.md section 2) costs
// against the paper's isotropic one on the Table I scenes, shading only and with shadows, and
// how far it is from its own --reference. Both are measured in one run, one after the other, on
// the same renderer settings.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "apps/bench.h"

namespace linea::app {

namespace {

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

const char* const kScenes[] = {"table1-square", "table1-cube", "table1-sphere", "table1-disk",
                               "table1-patch"};

}  // namespace

void benchEmission(BenchRun& run) {
  nlohmann::json out = nlohmann::json::array();
  std::ostringstream md;
  md << "## Emission models: the cylinder against the isotropic tube\n\n"
     << "Lighting-pass GPU time (median of " << run.options.frames << " frames) at "
     << run.options.width << "x" << run.options.height
     << " of each Table I scene with its tube isotropic (the paper's model) and cylinder "
     << "(`--emission cylinder`: a Lambertian tube, I sin(phi) per element), and the cylinder "
     << "image's error against `--reference` (adaptive quadrature of the cylinder integrands, "
     << "ray-sampled visibility), in 1/256 of the image's peak, over covered pixels.\n\n"
     << "| scene | shadows | isotropic ms | cylinder ms | cylinder / isotropic | cylinder max / "
        "mean err | isotropic max err |\n|---|---|---|---|---|---|---|\n";
  double worstRatio = 0.0, worstErr = 0.0;
  for (int shadows = 0; shadows < 2; ++shadows) {
    for (const char* name : kScenes) {
      run.progress(std::string("emission: ") + name + (shadows ? ", shadows" : ", shading only"));
      const Scene scene = run.generated(name);
      gpu::RenderSettings iso = run.settings();
      iso.shadows = shadows;
      iso.emission = Emission::isotropic;
      gpu::RenderSettings cyl = iso;
      cyl.emission = Emission::cylinder;
      const Measured a = measureFrames(scene, iso, run.options.frames);
      const Measured b = measureFrames(scene, cyl, run.options.frames);
      gpu::RenderSettings ref = iso;
      ref.reference = true;
      const gpu::Frame refIso = gpu::Renderer(scene, ref).render();
      ref.emission = Emission::cylinder;
      const gpu::Frame refCyl = gpu::Renderer(scene, ref).render();
      const ImageError256 errIso = errorAgainst(a.frame, refIso);
      const ImageError256 errCyl = errorAgainst(b.frame, refCyl);
      const double ratio = a.lighting > 0.0 ? b.lighting / a.lighting : 0.0;
      worstRatio = std::max(worstRatio, ratio);
      worstErr = std::max(worstErr, errCyl.max);
      const std::string variant = shadows ? "shadows" : "shading";
      out.push_back({{"scene", name},
                     {"shadows", bool(shadows)},
                     {"isotropic_ms", a.lighting},
                     {"cylinder_ms", b.lighting},
                     {"cylinder_over_isotropic", ratio},
                     {"cylinder_max_err256", errCyl.max},
                     {"cylinder_mean_err256", errCyl.mean},
                     {"isotropic_max_err256", errIso.max}});
      for (const auto& [metric, v] :
           std::vector<std::pair<std::string, double>>{{"isotropic_ms", a.lighting},
                                                       {"cylinder_ms", b.lighting},
                                                       {"cylinder_over_isotropic", ratio},
                                                       {"cylinder_max_err256", errCyl.max},
                                                       {"cylinder_mean_err256", errCyl.mean},
                                                       {"isotropic_max_err256", errIso.max}})
        run.results.add("emission", name, variant, 0, metric, v);
      md << "| " << name << " | " << (shadows ? "yes" : "no") << " | " << fixed(a.lighting) << " | "
         << fixed(b.lighting) << " | **" << fixed(ratio) << "** | " << fixed(errCyl.max, 3) << " / "
         << fixed(errCyl.mean, 4) << " | " << fixed(errIso.max, 3) << " |\n";
    }
  }
  md << "\nThe cylinder model's extra work per visible piece is a second Chebyshev table read "
        "per fragment (the fit at n + 1), cos^(n+1) at the two ends and the bisector's terms of "
        "the diffuse closed form; visibility is the same.\n\n";
  run.results.goals.push_back(
      {"the cylinder model stays within 1/256 of its reference on every Table I scene, at most "
       "1.5 times the isotropic model's lighting time",
       "worst error " + fixed(worstErr, 3) + "/256, worst time ratio " + fixed(worstRatio),
       worstErr < 1.0 && worstRatio <= 1.5, ""});
  run.results.json["emission"] = out;
  run.results.report.push_back(md.str());
}

}  // namespace linea::app
