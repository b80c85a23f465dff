// glTF 2.0 loader: scene assembly. gltf_document.cpp reads and bounds the file and runs
// tinygltf on it; gltf_accessors.cpp decodes and validates accessors; here nodes are walked,
// primitives baked to world space, materials mapped to Phong, and linea's extensions (linear
// lights, Phong materials, occluders) read from the raw JSON. Everything tinygltf does not
// check (index ranges, transforms, extension contents) is validated, because a renderer must
// never read out of bounds or see NaN.
#include "scene/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "scene/gltf_accessors.h"
#include "scene/gltf_document.h"
#include "scene/gltf_json.h"

namespace linea {
namespace {

using namespace gltf;

constexpr double kMaxShininess = 1e4;
// Triangles of one scene after instancing: 16.7 million, about 1.6 GB of vertices when flat
// shaded; far beyond what an interactive renderer of linea's kind draws.
constexpr std::size_t kMaxTriangles = std::size_t(1) << 24;

// ---------------------------------------------------------------------------------------------
// Geometry

// Triangle list from the element sequence of a triangle mode (glTF 2.0 spec section 3.7.2.1):
// strips alternate so that every triangle keeps the winding of the first.
std::vector<std::uint32_t> triangleList(const std::vector<std::uint32_t>& e, int mode) {
  std::vector<std::uint32_t> t;
  const std::size_t n = e.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    t.assign(e.begin(), e.begin() + std::ptrdiff_t(n - n % 3));  // incomplete tail ignored, as GL
  } else if (n >= 3) {
    t.reserve((n - 2) * 3);
    for (std::size_t i = 0; i + 2 < n; ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        const bool odd = i % 2 == 1;
        t.insert(t.end(), {e[i], e[odd ? i + 2 : i + 1], e[odd ? i + 1 : i + 2]});
      } else {  // fan
        t.insert(t.end(), {e[i + 1], e[i + 2], e[0]});
      }
    }
  }
  return t;
}

// Maps normals like the inverse-transpose, without dividing by the determinant: the cofactor
// matrix is det * M^-T, well defined even for a singular (flattening) transform.
glm::dmat3 normalMatrix(const glm::dmat3& m) {
  const glm::dmat3 cof(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
  return glm::determinant(m) < 0.0 ? -cof : cof;
}

glm::dvec3 faceNormalUnnormalized(const std::vector<glm::vec3>& p, std::uint32_t a, std::uint32_t b,
                                  std::uint32_t c) {
  const glm::dvec3 pa(p[a]);
  return glm::cross(glm::dvec3(p[b]) - pa, glm::dvec3(p[c]) - pa);
}

// Used where no direction can be derived (a zero-area triangle with no usable NORMAL).
const glm::vec3 kFallbackNormal(0.0f, 1.0f, 0.0f);

struct PrimitiveStats {
  int pointLinePrimitives = 0;
  int flatNormalPrimitives = 0;
  int repairedNormals = 0;
  int noPositionPrimitives = 0;
  bool morphTargets = false;
};

int attribute(const tinygltf::Primitive& p, const char* name) {
  const auto it = p.attributes.find(name);
  return it == p.attributes.end() ? -1 : it->second;
}

// Bakes one primitive instanced by one node into a world-space triangle list. Returns nothing
// for primitives linea skips (points, lines, no POSITION).
std::optional<Mesh> bakePrimitive(const tinygltf::Model& m, int meshIndex, int primIndex, int node,
                                  const glm::dmat4& world, PrimitiveStats& stats,
                                  DecodeBudget& budget) {
  const tinygltf::Mesh& gmesh = m.meshes[std::size_t(meshIndex)];
  const tinygltf::Primitive& prim = gmesh.primitives[std::size_t(primIndex)];
  const std::string where = "mesh " + str(meshIndex) + " primitive " + str(primIndex);
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
    ++stats.pointLinePrimitives;
    return std::nullopt;
  }
  if (mode > TINYGLTF_MODE_TRIANGLE_FAN) fail(where + ": unknown primitive mode " + str(mode));
  if (!prim.targets.empty()) stats.morphTargets = true;
  const int positionIndex = attribute(prim, "POSITION");
  if (positionIndex < 0) {
    ++stats.noPositionPrimitives;
    return std::nullopt;
  }

  const std::vector<glm::dvec3> local = readPositions(m, positionIndex, budget, where);
  const std::size_t n = local.size();
  std::vector<std::uint32_t> elements;
  if (prim.indices >= 0) {
    elements = readIndices(m, prim.indices, budget, where);
    for (std::uint32_t i : elements)
      if (i >= n)
        fail(where + ": index " + std::to_string(i) + " out of range (" + str(n) + " vertices)");
  } else {
    if (n > std::numeric_limits<std::uint32_t>::max()) fail(where + ": too many vertices");
    elements.resize(n);
    for (std::size_t i = 0; i < n; ++i) elements[i] = std::uint32_t(i);
  }
  const std::vector<std::uint32_t> tris = triangleList(elements, mode);

  std::vector<glm::dvec3> localNormals;
  if (const int ni = attribute(prim, "NORMAL"); ni >= 0) {
    localNormals = readNormals(m, ni, budget, where);
    if (localNormals.size() != n) fail(where + ": NORMAL count differs from POSITION count");
  }
  std::vector<glm::vec2> localUvs;
  if (const int ti = attribute(prim, "TEXCOORD_0"); ti >= 0) {
    localUvs = readTexcoords(m, ti, budget, where);
    if (localUvs.size() != n) fail(where + ": TEXCOORD_0 count differs from POSITION count");
  }

  if (prim.material >= 0 && std::size_t(prim.material) >= m.materials.size())
    fail(where + ": material " + str(prim.material) + " does not exist");

  Mesh mesh;
  mesh.name = gmesh.name.empty() ? "mesh " + str(meshIndex) : gmesh.name;
  if (gmesh.primitives.size() > 1) mesh.name += "#" + str(primIndex);
  mesh.material = prim.material;  // -1 resolved to the default material by the caller
  mesh.node = node;

  // Keep only the vertices the triangles use: primitives often share one large accessor.
  std::vector<std::uint32_t> remap(n, std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint32_t> used;
  mesh.indices.reserve(tris.size());
  for (std::uint32_t i : tris) {
    if (remap[i] == std::numeric_limits<std::uint32_t>::max()) {
      remap[i] = std::uint32_t(used.size());
      used.push_back(i);
    }
    mesh.indices.push_back(remap[i]);
  }

  const glm::dmat3 linear(world);
  const glm::dmat3 nm = normalMatrix(linear);
  mesh.positions.reserve(used.size());
  for (std::uint32_t i : used) {
    const glm::dvec3 p = glm::dvec3(world * glm::dvec4(local[i], 1.0));
    if (!withinCoordinateRange(p))
      fail(where + ": vertex " + str(std::size_t(i)) + " in world space " +
           kOutsideCoordinateRange);
    mesh.positions.emplace_back(p);
  }
  if (!localUvs.empty())
    for (std::uint32_t i : used) mesh.uvs.push_back(localUvs[i]);

  // A mirroring transform turns counter-clockwise triangles clockwise: swap two corners.
  if (glm::determinant(linear) < 0.0)
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3)
      std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);

  if (localNormals.empty()) {
    // Flat shading needs one normal per face: give every triangle its own three vertices.
    ++stats.flatNormalPrimitives;
    Mesh flat = mesh;
    flat.positions.clear();
    flat.uvs.clear();
    flat.indices.clear();
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
      const auto* tri = &mesh.indices[t];
      const glm::vec3 fn =
          glm::vec3(safeNormalize(faceNormalUnnormalized(mesh.positions, tri[0], tri[1], tri[2]))
                        .value_or(glm::dvec3(kFallbackNormal)));
      for (int k = 0; k < 3; ++k) {
        flat.indices.push_back(std::uint32_t(flat.positions.size()));
        flat.positions.push_back(mesh.positions[tri[k]]);
        flat.normals.push_back(fn);
        if (!mesh.uvs.empty()) flat.uvs.push_back(mesh.uvs[tri[k]]);
      }
    }
    return flat;
  }

  // Given normals: inverse-transpose, renormalised; unusable ones get the (area-weighted)
  // normal of the faces around the vertex.
  std::vector<char> bad(used.size(), 0);
  mesh.normals.resize(used.size());
  bool anyBad = false;
  for (std::size_t v = 0; v < used.size(); ++v) {
    const auto unit = safeNormalize(nm * localNormals[used[v]]);
    if (unit && isFinite(localNormals[used[v]])) {
      mesh.normals[v] = glm::vec3(*unit);
    } else {
      bad[v] = 1;
      anyBad = true;
    }
  }
  if (anyBad) {
    std::vector<glm::dvec3> sum(used.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
      const auto* tri = &mesh.indices[t];
      const glm::dvec3 fn = faceNormalUnnormalized(mesh.positions, tri[0], tri[1], tri[2]);
      if (!isFinite(fn)) continue;
      for (int k = 0; k < 3; ++k) sum[tri[k]] += fn;
    }
    for (std::size_t v = 0; v < used.size(); ++v) {
      if (!bad[v]) continue;
      ++stats.repairedNormals;
      mesh.normals[v] = glm::vec3(safeNormalize(sum[v]).value_or(glm::dvec3(kFallbackNormal)));
    }
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Textures and materials

struct TextureTable {
  std::vector<int> sceneIndexOfTexture;  // glTF texture -> Scene::textures index or -1
};

std::optional<Texture> convertImage(const tinygltf::Image& image, int index,
                                    const ImageDecoding& decoding, std::string& why) {
  if (image.image.empty()) {
    const auto it = decoding.failures.find(index);
    why = it != decoding.failures.end() ? "cannot be decoded (" + it->second + ")"
          : image.uri.empty()           ? "has no data"
                                        : "file not found or unreadable";
    return std::nullopt;
  }
  const std::size_t pixels =
      std::size_t(std::max(image.width, 0)) * std::size_t(std::max(image.height, 0));
  const int bytesPerChannel = image.bits == 16 ? 2 : 1;
  if (image.component != 4 || (image.bits != 8 && image.bits != 16) || pixels == 0 ||
      image.image.size() != pixels * 4 * std::size_t(bytesPerChannel)) {
    why = "has an unexpected pixel layout";
    return std::nullopt;
  }
  Texture t;
  t.width = image.width;
  t.height = image.height;
  t.name = !image.name.empty()  ? image.name
           : !image.uri.empty() ? image.uri
                                : "image " + str(index);
  if (bytesPerChannel == 1) {
    t.rgba = image.image;
  } else {  // stb gives native-endian 16-bit samples; keep the high byte
    t.rgba.resize(pixels * 4);
    for (std::size_t i = 0; i < t.rgba.size(); ++i) {
      std::uint16_t s;
      std::memcpy(&s, &image.image[2 * i], 2);
      t.rgba[i] = static_cast<std::uint8_t>(s >> 8);
    }
  }
  return t;
}

// One Scene texture per decodable image that some glTF texture uses; broken ones are noted.
TextureTable loadTextures(const tinygltf::Model& m, const ImageDecoding& decoding, Scene& scene) {
  TextureTable table;
  std::vector<int> sceneIndexOfImage(m.images.size(), -2);  // -2: not converted yet
  for (std::size_t t = 0; t < m.textures.size(); ++t) {
    const int src = m.textures[t].source;
    int sceneIndex = -1;
    if (src < 0 || std::size_t(src) >= m.images.size()) {
      scene.notes.push_back("texture " + str(t) + ": image " + str(src) +
                            " does not exist; texture ignored");
    } else if (sceneIndexOfImage[std::size_t(src)] != -2) {
      sceneIndex = sceneIndexOfImage[std::size_t(src)];
    } else {
      std::string why;
      const tinygltf::Image& image = m.images[std::size_t(src)];
      if (auto tex = convertImage(image, src, decoding, why)) {
        sceneIndex = int(scene.textures.size());
        scene.textures.push_back(std::move(*tex));
      } else {
        const std::string label =
            image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "" : " ('" + image.uri + "')";
        scene.notes.push_back("image " + str(src) + label + " " + why +
                              "; textures using it are ignored");
      }
      sceneIndexOfImage[std::size_t(src)] = sceneIndex;
    }
    table.sceneIndexOfTexture.push_back(sceneIndex);
  }
  return table;
}

Material defaultMaterial() {
  Material d;
  d.name = "default";
  d.kd = glm::vec3(0.8f);
  d.ks = glm::vec3(0.0f);
  d.shininess = 1.0f;
  return d;
}

glm::dvec3 clamp01(const std::vector<double>& v, const glm::dvec3& fallback,
                   const std::string& what) {
  if (v.size() < 3) return fallback;
  glm::dvec3 r(v[0], v[1], v[2]);
  if (!isFinite(r)) fail(what + " is not finite");
  return glm::clamp(r, 0.0, 1.0);
}

// metallic-roughness -> Phong (README "Materials"): kd = base (1 - metallic),
// ks = mix(F0 = 0.04, base, metallic), n = 2 / alpha^2 - 2 with alpha = roughness^2.
void mapMetallicRoughness(const tinygltf::Material& gm, const std::string& where, Material& out) {
  const auto& pbr = gm.pbrMetallicRoughness;
  const glm::dvec3 base =
      clamp01(pbr.baseColorFactor, glm::dvec3(1.0), where + ": baseColorFactor");
  if (!std::isfinite(pbr.metallicFactor) || !std::isfinite(pbr.roughnessFactor))
    fail(where + ": metallicFactor/roughnessFactor is not finite");
  const double metallic = std::clamp(pbr.metallicFactor, 0.0, 1.0);
  const double roughness = std::clamp(pbr.roughnessFactor, 0.0, 1.0);
  out.kd = glm::vec3(base * (1.0 - metallic));
  out.ks = glm::vec3(glm::mix(glm::dvec3(0.04), base, metallic));
  const double alpha = roughness * roughness;
  const double n =
      alpha * alpha * (kMaxShininess + 2.0) <= 2.0 ? kMaxShininess : 2.0 / (alpha * alpha) - 2.0;
  out.shininess = float(std::clamp(n, 0.0, kMaxShininess));
}

// LINEA_materials_phong overrides what it specifies; missing members keep the mapped values.
void applyPhong(const json& phong, const std::string& where, Material& out) {
  const std::string w = where + " LINEA_materials_phong";
  if (!phong.is_object()) fail(w + ": not an object");
  const glm::dvec3 kd = vec3Or(phong, "diffuse", glm::dvec3(out.kd), w);
  const glm::dvec3 ks = vec3Or(phong, "specular", glm::dvec3(out.ks), w);
  if (glm::any(glm::lessThan(kd, glm::dvec3(0.0))) || glm::any(glm::lessThan(ks, glm::dvec3(0.0))))
    fail(w + ": negative diffuse or specular");
  const double n = numberOr(phong, "shininess", out.shininess, w);
  if (n < 0.0 || n > kMaxShininess)
    fail(w + ": shininess " + str(n) + " outside [0, " + str(kMaxShininess) + "]");
  out.kd = glm::vec3(kd);
  out.ks = glm::vec3(ks);
  out.shininess = float(n);
}

void loadMaterials(const tinygltf::Model& m, const json& doc, const TextureTable& textures,
                   Scene& scene) {
  const json* jmaterials = member(doc, "materials");
  int lostTextures = 0;
  for (std::size_t i = 0; i < m.materials.size(); ++i) {
    const tinygltf::Material& gm = m.materials[i];
    const json& jm = jmaterials && jmaterials->is_array() && i < jmaterials->size()
                         ? (*jmaterials)[i]
                         : json::object();
    const std::string where = "material " + str(i);
    Material out;
    out.name = gm.name;
    out.doubleSided = gm.doubleSided;
    mapMetallicRoughness(gm, where, out);
    if (const json* phong = extension(jm, "LINEA_materials_phong")) applyPhong(*phong, where, out);

    // emissiveFactor above 1 (as in the Cornell box) is taken as strength, as it stands.
    glm::dvec3 emissive(0.0);
    if (gm.emissiveFactor.size() >= 3)
      emissive = glm::dvec3(gm.emissiveFactor[0], gm.emissiveFactor[1], gm.emissiveFactor[2]);
    if (!isFinite(emissive)) fail(where + ": emissiveFactor is not finite");
    double strength = 1.0;
    if (const json* es = extension(jm, "KHR_materials_emissive_strength"))
      strength = numberOr(*es, "emissiveStrength", 1.0, where + " KHR_materials_emissive_strength");
    if (strength < 0.0) fail(where + ": negative emissiveStrength");
    out.emission = glm::vec3(glm::max(emissive, 0.0) * strength);

    const tinygltf::TextureInfo& bct = gm.pbrMetallicRoughness.baseColorTexture;
    if (bct.index >= 0) {
      if (std::size_t(bct.index) < textures.sceneIndexOfTexture.size() && bct.texCoord == 0)
        out.baseColorTexture = textures.sceneIndexOfTexture[std::size_t(bct.index)];
      if (out.baseColorTexture < 0) ++lostTextures;
    }
    scene.materials.push_back(std::move(out));
  }
  if (lostTextures > 0)
    scene.notes.push_back(str(lostTextures) +
                          " material(s) lost their base colour texture (missing or unusable "
                          "texture, or not on TEXCOORD_0)");
}

// ---------------------------------------------------------------------------------------------
// Lights

struct LinearLightDef {
  std::string name;
  glm::dvec3 intensity;  // colour * intensity, per unit length
  double length;
  Emission emission = Emission::isotropic;
  double radius = 0.0;  // of the drawn tube; 0: not given (the default, lamps.h)
};

struct PunctualLightDef {
  std::string name;
  std::string type;
  glm::dvec3 intensity;  // colour * intensity
};

const json* rootLightList(const json& doc, const char* ext) {
  const json* e = extension(doc, ext);
  if (!e) return nullptr;
  const json* lights = member(*e, "lights");
  if (!lights || !lights->is_array()) fail(std::string(ext) + ": missing 'lights' array");
  return lights;
}

glm::dvec3 lightIntensity(const json& light, const std::string& where) {
  const glm::dvec3 color = vec3Or(light, "color", glm::dvec3(1.0), where);
  const double intensity = numberOr(light, "intensity", 1.0, where);
  if (glm::any(glm::lessThan(color, glm::dvec3(0.0)))) fail(where + ": negative color");
  if (intensity < 0.0) fail(where + ": negative intensity " + str(intensity));
  const glm::dvec3 v = color * intensity;
  if (!std::isfinite(float(v.x)) || !std::isfinite(float(v.y)) || !std::isfinite(float(v.z)))
    fail(where + ": color times intensity is beyond single precision");
  return v;
}

std::string nameOf(const json& object) {
  const json* n = member(object, "name");
  return n && n->is_string() ? n->get<std::string>() : std::string();
}

// A linear light's optional "emission": "isotropic" (the default) or "cylinder".
Emission linearLightEmission(const json& light, const std::string& where) {
  const json* e = member(light, "emission");
  if (!e) return Emission::isotropic;
  const auto parsed = e->is_string() ? parseEmission(e->get<std::string>()) : std::nullopt;
  if (!parsed) fail(where + ": emission must be \"isotropic\" or \"cylinder\"");
  return *parsed;
}

// All declared lights are validated, used or not: a bad definition is a bad file.
std::vector<LinearLightDef> loadLinearLightDefs(const json& doc) {
  std::vector<LinearLightDef> defs;
  const json* lights = rootLightList(doc, "LINEA_lights_linear");
  if (!lights) return defs;
  for (std::size_t i = 0; i < lights->size(); ++i) {
    const json& l = (*lights)[i];
    const std::string where = "LINEA_lights_linear light " + str(i);
    if (!l.is_object()) fail(where + ": not an object");
    if (!member(l, "length")) fail(where + ": missing length");
    const double length = numberOr(l, "length", 0.0, where);
    if (!(length > 0.0)) fail(where + ": length " + str(length) + " must be positive");
    const double radius = numberOr(l, "radius", 0.0, where);
    if (member(l, "radius") && !(radius > 0.0))
      fail(where + ": radius " + str(radius) + " must be positive");
    defs.push_back(
        {nameOf(l), lightIntensity(l, where), length, linearLightEmission(l, where), radius});
  }
  return defs;
}

std::vector<PunctualLightDef> loadPunctualLightDefs(const json& doc) {
  std::vector<PunctualLightDef> defs;
  const json* lights = rootLightList(doc, "KHR_lights_punctual");
  if (!lights) return defs;
  for (std::size_t i = 0; i < lights->size(); ++i) {
    const json& l = (*lights)[i];
    const std::string where = "KHR_lights_punctual light " + str(i);
    if (!l.is_object()) fail(where + ": not an object");
    const json* type = member(l, "type");
    defs.push_back({nameOf(l), type && type->is_string() ? type->get<std::string>() : "",
                    lightIntensity(l, where)});
  }
  return defs;
}

// ---------------------------------------------------------------------------------------------
// Nodes, cameras and the scene walk

glm::dmat4 localTransform(const tinygltf::Node& n, const std::string& where) {
  auto finite = [&](const std::vector<double>& v, const char* what) {
    for (double d : v)
      if (!std::isfinite(d)) fail(where + ": " + what + " is not finite");
  };
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16) fail(where + ": matrix must have 16 numbers");
    finite(n.matrix, "matrix");
    glm::dmat4 m;
    for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = n.matrix[std::size_t(i)];  // column-major
    return m;
  }
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (!n.translation.empty()) {
    if (n.translation.size() != 3) fail(where + ": translation must have 3 numbers");
    finite(n.translation, "translation");
    t[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
  }
  if (!n.rotation.empty()) {
    if (n.rotation.size() != 4) fail(where + ": rotation must have 4 numbers");
    finite(n.rotation, "rotation");
    // glTF stores (x, y, z, w); exporters round, so renormalise.
    glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    const double len = glm::length(q);
    if (!(len > 1e-12)) fail(where + ": rotation quaternion has zero length");
    r = glm::mat4_cast(q / len);
  }
  if (!n.scale.empty()) {
    if (n.scale.size() != 3) fail(where + ": scale must have 3 numbers");
    finite(n.scale, "scale");
    s[0][0] = n.scale[0];
    s[1][1] = n.scale[1];
    s[2][2] = n.scale[2];
  }
  return t * r * s;
}

std::optional<Camera> convertCamera(const tinygltf::Camera& c, const glm::dmat4& world,
                                    const std::string& where) {
  if (c.type != "perspective") return std::nullopt;
  const tinygltf::PerspectiveCamera& p = c.perspective;
  if (!(float(p.yfov) > 0.0f) || !(p.yfov < glm::pi<double>()))
    fail(where + ": perspective yfov " + str(p.yfov) + " outside (0, pi)");
  if (!(p.aspectRatio >= 0.0) || !std::isfinite(p.aspectRatio))
    fail(where + ": invalid aspectRatio " + str(p.aspectRatio));
  if (!(float(p.znear) > 0.0f) || !(p.znear <= kMaxCoordinate))
    fail(where + ": znear must be positive and at most 1e9 (linea's coordinate range)");
  if (!(p.zfar == 0.0 || p.zfar > p.znear)) fail(where + ": zfar must be greater than znear");
  // The view must be rigid: keep the viewing axis exact, then the up direction, drop scale.
  const auto z = safeNormalize(glm::dvec3(world[2]));
  const auto y = z ? safeNormalize(glm::dvec3(world[1]) - glm::dot(glm::dvec3(world[1]), *z) * *z)
                   : std::nullopt;
  if (!z || !y) fail(where + ": camera node transform is degenerate");
  if (!withinCoordinateRange(glm::dvec3(world[3])))
    fail(where + ": the camera's position " + kOutsideCoordinateRange);
  const glm::dvec3 x = glm::cross(*y, *z);
  Camera out;
  out.name = c.name;
  out.worldFromView =
      glm::mat4(glm::dmat4(glm::dvec4(x, 0.0), glm::dvec4(*y, 0.0), glm::dvec4(*z, 0.0), world[3]));
  out.yfov = float(p.yfov);
  out.aspectRatio = float(p.aspectRatio);
  out.znear = float(p.znear);
  // A zfar beyond the coordinate range is as glTF's infinite one: linea's 0, far enough for the
  // scene's bounds (the projection's 2 zfar znear stays within float).
  out.zfar = p.zfar <= kMaxCoordinate ? float(p.zfar) : 0.0f;
  return out;
}

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, const json& doc, Scene& scene)
      : m_(model),
        doc_(doc),
        scene_(scene),
        linearDefs_(loadLinearLightDefs(doc)),
        punctualDefs_(loadPunctualLightDefs(doc)) {}

  void build() {
    const std::vector<int> roots = rootNodes();
    checkInstancedTriangles(roots);
    for (int root : roots) walk(root);
    addNotes();
  }

  int defaultMaterialUses() const { return defaultMaterialUses_; }

 private:
  std::vector<int> rootNodes() const {
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
      int s = m_.defaultScene < 0 ? 0 : m_.defaultScene;
      if (std::size_t(s) >= m_.scenes.size()) fail("default scene " + str(s) + " does not exist");
      roots = m_.scenes[std::size_t(s)].nodes;
    } else {  // no scenes: every node that is nobody's child
      std::vector<char> isChild(m_.nodes.size(), 0);
      for (const tinygltf::Node& n : m_.nodes)
        for (int c : n.children)
          if (c >= 0 && std::size_t(c) < m_.nodes.size()) isChild[std::size_t(c)] = 1;
      for (std::size_t i = 0; i < m_.nodes.size(); ++i)
        if (!isChild[i]) roots.push_back(int(i));
    }
    return roots;
  }

  // Iterative pre-order walk: deep hierarchies cannot overflow the stack, and a node reached
  // twice (a cycle, or a child shared by two parents, both invalid glTF) is an error.
  void walk(int root) {
    std::vector<std::pair<int, glm::dmat4>> stack{{root, glm::dmat4(1.0)}};
    visited_.resize(m_.nodes.size(), 0);
    while (!stack.empty()) {
      const auto [index, parent] = stack.back();
      stack.pop_back();
      if (index < 0 || std::size_t(index) >= m_.nodes.size())
        fail("node " + str(index) + " does not exist");
      if (visited_[std::size_t(index)])
        fail("node " + str(index) + " is reached twice (the node hierarchy must be a tree)");
      visited_[std::size_t(index)] = 1;
      const tinygltf::Node& node = m_.nodes[std::size_t(index)];
      const glm::dmat4 world = parent * localTransform(node, "node " + str(index));
      visitNode(index, node, world);
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
        stack.emplace_back(*it, world);
    }
  }

  // The triangles the walk will bake, from the accessors' counts alone, before any is decoded:
  // a mesh instanced by many nodes is baked once per node, so a small file could otherwise ask
  // for billions. Nodes, meshes and accessors out of range are left for the walk to report.
  void checkInstancedTriangles(const std::vector<int>& roots) const {
    std::vector<char> seen(m_.nodes.size(), 0);
    std::vector<int> stack(roots.rbegin(), roots.rend());
    std::size_t total = 0;
    while (!stack.empty()) {
      const int index = stack.back();
      stack.pop_back();
      if (index < 0 || std::size_t(index) >= m_.nodes.size() || seen[std::size_t(index)]) continue;
      seen[std::size_t(index)] = 1;
      const tinygltf::Node& node = m_.nodes[std::size_t(index)];
      if (node.mesh >= 0 && std::size_t(node.mesh) < m_.meshes.size())
        for (const tinygltf::Primitive& prim : m_.meshes[std::size_t(node.mesh)].primitives) {
          total += triangleCountOf(prim);
          if (total > kMaxTriangles)
            fail("the scene holds more than " + str(kMaxTriangles) +
                 " triangles (meshes counted once per node that uses them; node " + str(index) +
                 ")");
        }
      stack.insert(stack.end(), node.children.rbegin(), node.children.rend());
    }
  }

  // Triangles of a primitive by its element count (indices, else POSITION); 0 for points and
  // lines and whatever the baking will refuse.
  std::size_t triangleCountOf(const tinygltf::Primitive& prim) const {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode < TINYGLTF_MODE_TRIANGLES || mode > TINYGLTF_MODE_TRIANGLE_FAN) return 0;
    const int source = prim.indices >= 0 ? prim.indices : attribute(prim, "POSITION");
    if (source < 0 || std::size_t(source) >= m_.accessors.size()) return 0;
    const std::size_t n = m_.accessors[std::size_t(source)].count;
    if (mode == TINYGLTF_MODE_TRIANGLES) return n / 3;
    return n >= 3 ? n - 2 : 0;
  }

  const json& nodeJson(int index) const {
    static const json empty = json::object();
    const json* nodes = member(doc_, "nodes");
    return nodes && nodes->is_array() && std::size_t(index) < nodes->size()
               ? (*nodes)[std::size_t(index)]
               : empty;
  }

  void visitNode(int index, const tinygltf::Node& node, const glm::dmat4& world) {
    const std::string where = "node " + str(index);
    const json& jn = nodeJson(index);
    if (node.skin >= 0) skinned_ = true;
    if (node.mesh >= 0) addMesh(index, node, jn, world, where);
    if (const json* e = extension(jn, "LINEA_occluder"))
      addSphereOccluder(index, *e, jn, world, where);
    if (node.camera >= 0) addCamera(node, world, where);
    if (const json* e = extension(jn, "LINEA_lights_linear")) addLinearLight(*e, world, where);
    if (const json* e = extension(jn, "KHR_lights_punctual")) addPunctualLight(*e, world, where);
  }

  void addMesh(int index, const tinygltf::Node& node, const json& jn, const glm::dmat4& world,
               const std::string& where) {
    if (std::size_t(node.mesh) >= m_.meshes.size())
      fail(where + ": mesh " + str(node.mesh) + " does not exist");
    const bool casts = occluderCastsShadows(jn, where);
    // An exact sphere stands in for the mesh's triangles as an occluder.
    const json* occ = extension(jn, "LINEA_occluder");
    const bool replaced = occ && member(*occ, "sphere");
    const auto& prims = m_.meshes[std::size_t(node.mesh)].primitives;
    for (std::size_t p = 0; p < prims.size(); ++p) {
      auto mesh = bakePrimitive(m_, node.mesh, int(p), index, world, stats_, budget_);
      if (!mesh) continue;
      if (mesh->material < 0) {
        mesh->material = defaultMaterialIndex();
        ++defaultMaterialUses_;
      }
      mesh->castsShadows = casts && !replaced;
      scene_.meshes.push_back(std::move(*mesh));
    }
  }

  // LINEA_occluder on a node: {"castsShadows": false} makes its meshes visible but shadowless.
  bool occluderCastsShadows(const json& jn, const std::string& where) const {
    const json* occ = extension(jn, "LINEA_occluder");
    if (!occ) return true;
    if (!occ->is_object()) fail(where + ": LINEA_occluder must be an object");
    const json* v = member(*occ, "castsShadows");
    if (v && !v->is_boolean()) fail(where + ": LINEA_occluder castsShadows must be a boolean");
    return v ? v->get<bool>() : true;
  }

  // LINEA_occluder {"sphere": {"center": [x, y, z], "radius": r}}, in the node's local frame.
  // The node's transform must scale uniformly so that the sphere stays a sphere.
  void addSphereOccluder(int index, const json& occ, const json& jn, const glm::dmat4& world,
                         const std::string& where) {
    const json* sph = member(occ, "sphere");
    if (!sph) return;
    const std::string w = where + ": LINEA_occluder sphere";
    if (!sph->is_object()) fail(w + " must be an object");
    const json* c = member(*sph, "center");
    glm::dvec3 center(0.0);
    if (c) {
      if (!c->is_array() || c->size() != 3) fail(w + " center must be an array of 3 numbers");
      for (int i = 0; i < 3; ++i) {
        const json& x = (*c)[std::size_t(i)];
        if (!x.is_number() || !std::isfinite(x.get<double>()))
          fail(w + " center must be an array of 3 finite numbers");
        center[i] = x.get<double>();
      }
    }
    const json* r = member(*sph, "radius");
    if (!r || !r->is_number() || !std::isfinite(r->get<double>()) || !(r->get<double>() > 0.0))
      fail(w + " radius must be a positive finite number");
    const double s0 = glm::length(glm::dvec3(world[0])), s1 = glm::length(glm::dvec3(world[1])),
                 s2 = glm::length(glm::dvec3(world[2]));
    const double smax = std::max({s0, s1, s2}), smin = std::min({s0, s1, s2});
    if (!(smin > 0.0) || smax - smin > 1e-4 * smax)
      fail(w + " needs a uniform scale on the node (scales " + str(s0) + ", " + str(s1) + ", " +
           str(s2) + ")");
    if (!occluderCastsShadows(jn, where)) return;
    const glm::dvec3 cw(world * glm::dvec4(center, 1.0));
    const double rw = r->get<double>() * smax;
    if (!std::isfinite(rw) || !(float(rw) > 0.0f))
      fail(w + " is not finite after the node's transform");
    if (!withinCoordinateRange(glm::abs(cw) + rw))
      fail(w + " after the node's transform " + kOutsideCoordinateRange);
    scene_.spheres.push_back({glm::vec3(cw), float(rw), index});
  }

  int defaultMaterialIndex() {
    if (defaultMaterial_ < 0) {
      defaultMaterial_ = int(scene_.materials.size());
      scene_.materials.push_back(defaultMaterial());
    }
    return defaultMaterial_;
  }

  void addCamera(const tinygltf::Node& node, const glm::dmat4& world, const std::string& where) {
    if (std::size_t(node.camera) >= m_.cameras.size())
      fail(where + ": camera " + str(node.camera) + " does not exist");
    const tinygltf::Camera& c = m_.cameras[std::size_t(node.camera)];
    if (auto cam = convertCamera(c, world, "camera " + str(node.camera)))
      scene_.cameras.push_back(std::move(*cam));
    else
      ++skippedCameras_;
  }

  void addLinearLight(const json& e, const glm::dmat4& world, const std::string& where) {
    const std::string w = where + " LINEA_lights_linear";
    const LinearLightDef& def =
        linearDefs_[std::size_t(indexIn(e, "light", linearDefs_.size(), w))];
    const glm::dvec3 a = glm::dvec3(world * glm::dvec4(-0.5 * def.length, 0.0, 0.0, 1.0));
    const glm::dvec3 b = glm::dvec3(world * glm::dvec4(0.5 * def.length, 0.0, 0.0, 1.0));
    if (!withinCoordinateRange(a) || !withinCoordinateRange(b))
      fail(w + ": the light's segment after the node's transform " + kOutsideCoordinateRange);
    if (!(glm::length(glm::vec3(b) - glm::vec3(a)) > 0.0f))
      fail(w + ": the light's segment is degenerate after the node's transform");
    // The radius lies across the light's local X axis: scaled as the node's Y and Z axes are.
    const double across =
        0.5 * (glm::length(glm::dvec3(world[1])) + glm::length(glm::dvec3(world[2])));
    const float radius = float(def.radius * across);
    if (def.radius > 0.0 && !(radius > 0.0 && radius <= kMaxCoordinate))
      fail(w + ": the light's radius is degenerate or beyond 1e9 after the node's transform");
    scene_.linearLights.push_back(
        {def.name, glm::vec3(a), glm::vec3(b), glm::vec3(def.intensity), def.emission, radius});
  }

  void addPunctualLight(const json& e, const glm::dmat4& world, const std::string& where) {
    const std::string w = where + " KHR_lights_punctual";
    const PunctualLightDef& def =
        punctualDefs_[std::size_t(indexIn(e, "light", punctualDefs_.size(), w))];
    if (def.type != "point") {
      ++skippedPunctual_;
      return;
    }
    const glm::dvec3 p(world[3]);
    if (!withinCoordinateRange(p)) fail(w + ": position " + kOutsideCoordinateRange);
    scene_.pointLights.push_back({def.name, glm::vec3(p), glm::vec3(def.intensity)});
  }

  void addNotes() {
    auto& notes = scene_.notes;
    if (stats_.pointLinePrimitives > 0)
      notes.push_back("skipped " + str(stats_.pointLinePrimitives) +
                      " primitive(s) with point/line mode");
    if (stats_.noPositionPrimitives > 0)
      notes.push_back("skipped " + str(stats_.noPositionPrimitives) +
                      " primitive(s) without POSITION");
    if (stats_.flatNormalPrimitives > 0)
      notes.push_back("generated flat normals for " + str(stats_.flatNormalPrimitives) +
                      " primitive(s) without NORMAL");
    if (stats_.repairedNormals > 0)
      notes.push_back("replaced " + str(stats_.repairedNormals) +
                      " invalid normal(s) by face normals");
    if (stats_.morphTargets) notes.push_back("morph targets ignored (base geometry used)");
    if (skinned_ || !m_.skins.empty()) notes.push_back("skins ignored (geometry at rest pose)");
    if (!m_.animations.empty())
      notes.push_back("ignored " + str(m_.animations.size()) + " animation(s) (static scene)");
    if (skippedCameras_ > 0)
      notes.push_back("skipped " + str(skippedCameras_) +
                      " orthographic (non-perspective) camera(s)");
    if (skippedPunctual_ > 0)
      notes.push_back("skipped " + str(skippedPunctual_) +
                      " spot/directional light(s) of KHR_lights_punctual");
  }

  const tinygltf::Model& m_;
  const json& doc_;
  Scene& scene_;
  std::vector<LinearLightDef> linearDefs_;
  std::vector<PunctualLightDef> punctualDefs_;
  std::vector<char> visited_;
  PrimitiveStats stats_;
  DecodeBudget budget_;
  int defaultMaterial_ = -1;
  int defaultMaterialUses_ = 0;
  int skippedCameras_ = 0;
  int skippedPunctual_ = 0;
  bool skinned_ = false;
};

Scene load(const std::string& path) {
  Scene scene;
  scene.sourceFile = path;
  const Document d = readDocument(path, scene.notes);
  const TextureTable textures = loadTextures(d.model, d.images, scene);
  loadMaterials(d.model, d.doc, textures, scene);
  SceneBuilder(d.model, d.doc, scene).build();
  if (scene.materials.empty()) scene.materials.push_back(defaultMaterial());
  return scene;
}

}  // namespace

Scene loadGltf(const std::string& path) {
  try {
    return load(path);
  } catch (const SceneError&) {
    throw;
  } catch (const LoadError& e) {
    throw SceneError(path, e.what());
  } catch (const std::bad_alloc&) {
    throw SceneError(path, "out of memory (file too large or corrupt)");
  } catch (const std::exception& e) {
    throw SceneError(path, "cannot load: " + oneLine(e.what()));
  }
}

}  // namespace linea
