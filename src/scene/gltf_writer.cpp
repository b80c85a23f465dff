#include "scene/gltf_writer.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include <nlohmann/json.hpp>

namespace linea {

namespace {

using json = nlohmann::json;

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = unsigned(bytes[i]) << 16 | unsigned(bytes[i + 1]) << 8 | bytes[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += table[(v >> s) & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    const unsigned v = unsigned(bytes[i]) << 16 | (rest > 1 ? unsigned(bytes[i + 1]) << 8 : 0u);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += rest > 1 ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

json vec(const glm::vec3& v) {
  return {v.x, v.y, v.z};
}

}  // namespace

struct GltfWriter::Doc {
  json doc;
  std::vector<unsigned char> bin;
  std::vector<int> roots;
  std::vector<std::string> extensions = {"LINEA_materials_phong"};

  void use(const std::string& ext) {
    if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end())
      extensions.push_back(ext);
  }
  int accessor(const void* data, std::size_t bytes, int componentType, std::size_t count,
               const char* type, int target) {
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t offset = bin.size();
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + bytes);
    doc["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", target}});
    doc["accessors"].push_back({{"bufferView", int(doc["bufferViews"].size()) - 1},
                                {"componentType", componentType},
                                {"count", count},
                                {"type", type}});
    return int(doc["accessors"].size()) - 1;
  }
  int node(const json& n) {
    doc["nodes"].push_back(n);
    const int index = int(doc["nodes"].size()) - 1;
    roots.push_back(index);
    return index;
  }
};

GltfWriter::GltfWriter(std::string generator, std::string copyright)
    : doc_(std::make_unique<Doc>()) {
  doc_->doc["asset"] = {{"version", "2.0"}, {"generator", generator}, {"copyright", copyright}};
  for (const char* k : {"materials", "meshes", "nodes", "accessors", "bufferViews"})
    doc_->doc[k] = json::array();
}
GltfWriter::~GltfWriter() = default;
GltfWriter::GltfWriter(GltfWriter&&) noexcept = default;
GltfWriter& GltfWriter::operator=(GltfWriter&&) noexcept = default;

int GltfWriter::addMaterial(const PhongDef& m) {
  json j;
  j["name"] = m.name;
  // The fallback for other viewers: base colour from kd, no metal, rough as the lobe is wide.
  j["pbrMetallicRoughness"] = {{"baseColorFactor", {m.kd.r, m.kd.g, m.kd.b, 1.0}},
                               {"metallicFactor", 0.0},
                               {"roughnessFactor", 0.5}};
  j["extensions"]["LINEA_materials_phong"] = {
      {"diffuse", vec(m.kd)}, {"specular", vec(m.ks)}, {"shininess", m.shininess}};
  if (m.emission != glm::vec3(0.0f)) {
    const float peak = std::max({m.emission.r, m.emission.g, m.emission.b});
    if (peak > 1.0f) {
      j["emissiveFactor"] = vec(m.emission / peak);
      j["extensions"]["KHR_materials_emissive_strength"] = {{"emissiveStrength", peak}};
      doc_->use("KHR_materials_emissive_strength");
    } else {
      j["emissiveFactor"] = vec(m.emission);
    }
  }
  if (m.doubleSided) j["doubleSided"] = true;
  doc_->doc["materials"].push_back(j);
  return int(doc_->doc["materials"].size()) - 1;
}

int GltfWriter::addMesh(const std::string& name, const shapes::MeshData& m, int material) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : m.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const std::size_t n = m.positions.size();
  const int pos = doc_->accessor(m.positions.data(), n * 12, 5126, n, "VEC3", 34962);
  doc_->doc["accessors"][std::size_t(pos)]["min"] = vec(lo);
  doc_->doc["accessors"][std::size_t(pos)]["max"] = vec(hi);
  const int nrm = doc_->accessor(m.normals.data(), n * 12, 5126, n, "VEC3", 34962);
  const int idx = doc_->accessor(m.indices.data(), m.indices.size() * 4, 5125, m.indices.size(),
                                 "SCALAR", 34963);
  json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}},
               {"indices", idx},
               {"material", material},
               {"mode", 4}};
  doc_->doc["meshes"].push_back({{"name", name}, {"primitives", json::array({prim})}});
  return int(doc_->doc["meshes"].size()) - 1;
}

int GltfWriter::addNode(const NodeDef& n) {
  json j;
  j["name"] = n.name;
  if (n.mesh >= 0) j["mesh"] = n.mesh;
  if (n.translation != glm::vec3(0.0f)) j["translation"] = vec(n.translation);
  if (n.rotation != glm::quat(1, 0, 0, 0))
    j["rotation"] = {n.rotation.x, n.rotation.y, n.rotation.z, n.rotation.w};
  if (n.scale != glm::vec3(1.0f)) j["scale"] = vec(n.scale);
  if (n.sphere || !n.castsShadows) {
    json occ = json::object();
    if (n.sphere) occ["sphere"] = {{"center", vec(glm::vec3(*n.sphere))}, {"radius", n.sphere->w}};
    if (!n.castsShadows) occ["castsShadows"] = false;
    j["extensions"]["LINEA_occluder"] = occ;
    doc_->use("LINEA_occluder");
  }
  return doc_->node(j);
}

void GltfWriter::addLinearLight(const std::string& name, const glm::vec3& a, const glm::vec3& b,
                                const glm::vec3& color, float intensity, Emission emission) {
  json& lights = doc_->doc["extensions"]["LINEA_lights_linear"]["lights"];
  if (lights.is_null()) lights = json::array();
  const float length = glm::length(b - a);
  lights.push_back(
      {{"name", name}, {"color", vec(color)}, {"intensity", intensity}, {"length", length}});
  if (emission != Emission::isotropic) lights.back()["emission"] = emissionName(emission);
  doc_->use("LINEA_lights_linear");
  // The node's local X axis along a -> b: the shortest rotation from +X.
  const glm::vec3 dir = (b - a) / length;
  // q = (1 + x.dir, x cross dir), normalised; half a turn about Y when dir is -X.
  glm::quat q(1.0f + dir.x, 0.0f, -dir.z, dir.y);
  if (!(glm::length(q) > 1e-6f)) q = glm::quat(0.0f, 0.0f, 1.0f, 0.0f);
  q = glm::normalize(q);
  json j = {{"name", name},
            {"translation", vec(0.5f * (a + b))},
            {"extensions", {{"LINEA_lights_linear", {{"light", int(lights.size()) - 1}}}}}};
  if (q != glm::quat(1, 0, 0, 0)) j["rotation"] = {q.x, q.y, q.z, q.w};
  doc_->node(j);
}

void GltfWriter::addPointLight(const std::string& name, const glm::vec3& position,
                               const glm::vec3& color, float intensity) {
  json& lights = doc_->doc["extensions"]["KHR_lights_punctual"]["lights"];
  if (lights.is_null()) lights = json::array();
  lights.push_back(
      {{"name", name}, {"type", "point"}, {"color", vec(color)}, {"intensity", intensity}});
  doc_->use("KHR_lights_punctual");
  doc_->node({{"name", name},
              {"translation", vec(position)},
              {"extensions", {{"KHR_lights_punctual", {{"light", int(lights.size()) - 1}}}}}});
}

void GltfWriter::addCamera(const std::string& name, const glm::vec3& eye, const glm::vec3& target,
                           const glm::vec3& up, float yfov, float aspect) {
  doc_->doc["cameras"].push_back(
      {{"name", name},
       {"type", "perspective"},
       {"perspective", {{"yfov", yfov}, {"aspectRatio", aspect}, {"znear", 0.05}}}});
  const glm::vec3 z = glm::normalize(eye - target);
  const glm::vec3 x = glm::normalize(glm::cross(up, z));
  const glm::vec3 y = glm::cross(z, x);
  const glm::quat q = glm::quat_cast(glm::mat3(x, y, z));
  doc_->node({{"name", name},
              {"camera", int(doc_->doc["cameras"].size()) - 1},
              {"translation", vec(eye)},
              {"rotation", {q.x, q.y, q.z, q.w}}});
}

std::string GltfWriter::text() const {
  json d = doc_->doc;
  d["extensionsUsed"] = doc_->extensions;
  d["scenes"] = json::array({json{{"nodes", doc_->roots}}});
  d["scene"] = 0;
  d["buffers"] =
      json::array({{{"byteLength", doc_->bin.size()},
                    {"uri", "data:application/octet-stream;base64," + base64(doc_->bin)}}});
  return d.dump(1) + "\n";
}

void GltfWriter::write(const std::string& path) const {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp =
      target.parent_path() / (target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary);
    const std::string t = text();
    out.write(t.data(), std::streamsize(t.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(path + ": cannot write");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot write: " + ec.message());
  }
}

}  // namespace linea
