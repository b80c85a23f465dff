#include "scene/gltf_accessors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>

namespace linea::gltf {

void DecodeBudget::spend(std::size_t count, std::size_t components, const std::string& where) {
  if (count > left_ || count * components > left_)
    fail(where +
         ": the accessors decoded for the scene (each time a primitive or a node uses "
         "one) exceed " +
         str(kMaxDecodedValues) + " values");
  left_ -= count * components;
}

namespace {

std::size_t componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

std::size_t componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    default:
      return 0;  // matrices have column padding rules; linea never reads them
  }
}

double decodeComponent(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<std::int8_t>(p[0]);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    default: {  // UNSIGNED_INT
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
  }
}

// Start of `count` elements of `elementSize` bytes, `stride` apart, at `offset` inside a buffer
// view, after checking that all of them lie inside the view and the view inside its buffer.
const unsigned char* viewData(const tinygltf::Model& m, int viewIndex, std::size_t offset,
                              std::size_t count, std::size_t elementSize, std::size_t stride,
                              const std::string& where) {
  if (viewIndex < 0 || std::size_t(viewIndex) >= m.bufferViews.size())
    fail(where + ": bufferView " + str(viewIndex) + " does not exist");
  const tinygltf::BufferView& view = m.bufferViews[std::size_t(viewIndex)];
  const std::string vwhere = "bufferView " + str(viewIndex);
  if (view.buffer < 0 || std::size_t(view.buffer) >= m.buffers.size())
    fail(vwhere + ": buffer " + str(view.buffer) + " does not exist");
  const std::vector<unsigned char>& data = m.buffers[std::size_t(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    fail(vwhere + " (offset " + str(view.byteOffset) + ", length " + str(view.byteLength) +
         ") exceeds buffer " + str(view.buffer) + " (" + str(data.size()) + " bytes)");
  if (count > 0) {
    const bool fits = offset <= view.byteLength && elementSize <= view.byteLength - offset &&
                      count - 1 <= (view.byteLength - offset - elementSize) / stride;
    if (!fits)
      fail(where + ": " + str(count) + " elements of " + str(elementSize) + " bytes (offset " +
           str(offset) + ", stride " + str(stride) + ") exceed " + vwhere + " (" +
           str(view.byteLength) + " bytes)");
  }
  return data.data() + view.byteOffset + offset;
}

struct AccessorValues {
  std::size_t count = 0;
  std::size_t components = 0;
  std::vector<double> values;  // count * components, row by row
  double at(std::size_t i, std::size_t c) const { return values[i * components + c]; }
};

void applySparse(const tinygltf::Model& m, const tinygltf::Accessor& a, std::size_t elementSize,
                 AccessorValues& out, const std::string& where) {
  const auto& s = a.sparse;
  if (s.count < 1 || std::size_t(s.count) > a.count)
    fail(where + ": sparse count " + str(s.count) + " out of range");
  if (s.indices.byteOffset < 0 || s.values.byteOffset < 0)
    fail(where + ": negative sparse byteOffset");
  const std::size_t n = std::size_t(s.count);
  const std::size_t indexSize = componentSize(s.indices.componentType);
  if (s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      s.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    fail(where + ": invalid sparse index componentType " + str(s.indices.componentType));
  // Sparse data is tightly packed (the spec forbids byteStride on these views).
  const unsigned char* idx = viewData(m, s.indices.bufferView, std::size_t(s.indices.byteOffset), n,
                                      indexSize, indexSize, where + " sparse indices");
  const unsigned char* val = viewData(m, s.values.bufferView, std::size_t(s.values.byteOffset), n,
                                      elementSize, elementSize, where + " sparse values");
  const std::size_t cs = componentSize(a.componentType);
  for (std::size_t k = 0; k < n; ++k) {
    const auto target = static_cast<std::size_t>(
        decodeComponent(idx + k * indexSize, s.indices.componentType, false));
    if (target >= a.count)
      fail(where + ": sparse index " + str(target) + " out of range (" + str(a.count) +
           " elements)");
    for (std::size_t c = 0; c < out.components; ++c)
      out.values[target * out.components + c] =
          decodeComponent(val + k * elementSize + c * cs, a.componentType, a.normalized);
  }
}

// Reads one accessor (base data, or zeros when it has no bufferView, then sparse substitution)
// after checking its type and component type against what the caller accepts.
AccessorValues readAccessor(const tinygltf::Model& m, int index, int expectedType,
                            std::initializer_list<int> allowedComponents, bool allowNormalized,
                            DecodeBudget& budget, const std::string& where) {
  if (index < 0 || std::size_t(index) >= m.accessors.size())
    fail(where + ": accessor " + str(index) + " does not exist");
  const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
  const std::string awhere = where + " (accessor " + str(index) + ")";
  if (a.type != expectedType) fail(awhere + ": unexpected accessor type");
  if (std::find(allowedComponents.begin(), allowedComponents.end(), a.componentType) ==
          allowedComponents.end() ||
      (a.normalized && !allowNormalized))
    fail(awhere + ": unsupported componentType " + str(a.componentType) +
         (a.normalized ? " (normalized)" : ""));
  const std::size_t cs = componentSize(a.componentType);
  AccessorValues out;
  out.count = a.count;
  out.components = componentCount(a.type);
  const std::size_t elementSize = cs * out.components;
  const unsigned char* base = nullptr;
  std::size_t stride = elementSize;
  if (a.bufferView >= 0) {
    if (std::size_t(a.bufferView) < m.bufferViews.size()) {
      const std::size_t declared = m.bufferViews[std::size_t(a.bufferView)].byteStride;
      if (declared != 0 && (declared < elementSize || declared % cs != 0))
        fail(awhere + ": byteStride " + str(declared) + " does not fit elements of " +
             str(elementSize) + " bytes");
      if (declared != 0) stride = declared;
    }
    base = viewData(m, a.bufferView, a.byteOffset, a.count, elementSize, stride, awhere);
  }
  // Checked before allocating: an accessor without a bufferView (all zeros) costs nothing in
  // the file, and one accessor read for many nodes is read once per node.
  budget.spend(a.count, out.components, awhere);
  out.values.assign(a.count * out.components, 0.0);
  if (base)
    for (std::size_t i = 0; i < a.count; ++i)
      for (std::size_t c = 0; c < out.components; ++c)
        out.values[i * out.components + c] =
            decodeComponent(base + i * stride + c * cs, a.componentType, a.normalized);
  if (a.sparse.isSparse) applySparse(m, a, elementSize, out, awhere);
  return out;
}

}  // namespace

std::vector<glm::dvec3> readPositions(const tinygltf::Model& m, int index, DecodeBudget& budget,
                                      const std::string& where) {
  const AccessorValues v =
      readAccessor(m, index, TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false, budget,
                   where + " POSITION");
  std::vector<glm::dvec3> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    out[i] = {v.at(i, 0), v.at(i, 1), v.at(i, 2)};
    if (!isFinite(out[i])) fail(where + ": POSITION has NaN or Inf (vertex " + str(i) + ")");
  }
  return out;
}

std::vector<glm::dvec3> readNormals(const tinygltf::Model& m, int index, DecodeBudget& budget,
                                    const std::string& where) {
  const AccessorValues v =
      readAccessor(m, index, TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false, budget,
                   where + " NORMAL");
  std::vector<glm::dvec3> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) out[i] = {v.at(i, 0), v.at(i, 1), v.at(i, 2)};
  return out;  // invalid ones are repaired after baking
}

std::vector<glm::vec2> readTexcoords(const tinygltf::Model& m, int index, DecodeBudget& budget,
                                     const std::string& where) {
  const AccessorValues v =
      readAccessor(m, index, TINYGLTF_TYPE_VEC2,
                   {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                   true, budget, where + " TEXCOORD_0");
  const int ct = m.accessors[std::size_t(index)].componentType;
  if (ct != TINYGLTF_COMPONENT_TYPE_FLOAT && !m.accessors[std::size_t(index)].normalized)
    fail(where + " TEXCOORD_0: integer texture coordinates must be normalized");
  std::vector<glm::vec2> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) {
    out[i] = {float(v.at(i, 0)), float(v.at(i, 1))};
    if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y))
      fail(where + ": TEXCOORD_0 has NaN or Inf (vertex " + str(i) + ")");
  }
  return out;
}

std::vector<std::uint32_t> readIndices(const tinygltf::Model& m, int index, DecodeBudget& budget,
                                       const std::string& where) {
  const AccessorValues v =
      readAccessor(m, index, TINYGLTF_TYPE_SCALAR,
                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                   false, budget, where + " indices");
  std::vector<std::uint32_t> out(v.count);
  for (std::size_t i = 0; i < v.count; ++i) out[i] = static_cast<std::uint32_t>(v.values[i]);
  return out;
}

}  // namespace linea::gltf
