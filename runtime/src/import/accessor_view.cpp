#include "accessor_view.hpp"

#include <algorithm>
#include <cstring>

#include "tinygltf_config.hpp"

namespace octaray::import {
namespace {

int component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;  // DOUBLE is not glTF 2.0
  }
}

int component_count(int type) {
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
      return 0;  // matrices: no mesh attribute we read uses them
  }
}

template <class T>
T load(const unsigned char* at) {
  T value;
  std::memcpy(&value, at, sizeof(T));  // glTF data need not be aligned for us
  return value;
}

}  // namespace

Result<AccessorView> AccessorView::open(const tinygltf::Model& model, int index, const std::string& what) {
  std::string name = "accessor " + std::to_string(index) + " (" + what + ")";
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
    return Error{name + ": no such accessor (the file has " + std::to_string(model.accessors.size()) + ")"};
  }
  const tinygltf::Accessor& acc = model.accessors[static_cast<std::size_t>(index)];
  if (acc.sparse.isSparse) return Error{name + ": sparse accessors are not supported"};
  AccessorView view;
  view.what_ = name;
  view.count_ = acc.count;
  view.components_ = component_count(acc.type);
  view.component_type_ = acc.componentType;
  view.component_size_ = component_size(acc.componentType);
  view.normalized_ = acc.normalized;
  if (view.components_ == 0) return Error{name + ": type is not SCALAR, VEC2, VEC3 or VEC4"};
  if (view.component_size_ == 0) {
    return Error{name + ": componentType " + std::to_string(acc.componentType) + " is not a glTF type"};
  }
  if (acc.count == 0) return view;
  if (acc.bufferView < 0 || static_cast<std::size_t>(acc.bufferView) >= model.bufferViews.size()) {
    return Error{name + ": bufferView " + std::to_string(acc.bufferView) + " does not exist"};
  }
  const tinygltf::BufferView& bv = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
  std::string view_name = "bufferView " + std::to_string(acc.bufferView);
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model.buffers.size()) {
    return Error{name + ": " + view_name + " names buffer " + std::to_string(bv.buffer) + ", which does not exist"};
  }
  const std::vector<unsigned char>& bytes = model.buffers[static_cast<std::size_t>(bv.buffer)].data;
  if (bv.byteOffset > bytes.size() || bv.byteLength > bytes.size() - bv.byteOffset) {
    return Error{name + ": " + view_name + " (offset " + std::to_string(bv.byteOffset) + ", length " +
                 std::to_string(bv.byteLength) + ") ends past its buffer's " + std::to_string(bytes.size()) + " bytes"};
  }
  std::size_t element = static_cast<std::size_t>(view.components_) * static_cast<std::size_t>(view.component_size_);
  view.stride_ = bv.byteStride == 0 ? element : bv.byteStride;
  if (view.stride_ < element) {
    return Error{name + ": byteStride " + std::to_string(bv.byteStride) + " of " + view_name +
                 " is smaller than an element (" + std::to_string(element) + " bytes)"};
  }
  // The last element must end inside the view: offset + (count-1) stride + element <= length.
  bool fits = acc.byteOffset <= bv.byteLength && element <= bv.byteLength - acc.byteOffset &&
              acc.count - 1 <= (bv.byteLength - acc.byteOffset - element) / view.stride_;
  if (!fits) {
    return Error{name + ": " + std::to_string(acc.count) + " elements from byte " + std::to_string(acc.byteOffset) +
                 " read past the end of " + view_name + " (" + std::to_string(bv.byteLength) + " bytes)"};
  }
  view.data_ = bytes.data() + bv.byteOffset + acc.byteOffset;
  return view;
}

Status AccessorView::expect(std::initializer_list<int> components, std::span<const ComponentFormat> formats) const {
  if (std::find(components.begin(), components.end(), components_) == components.end()) {
    return Error{what_ + ": has " + std::to_string(components_) +
                 " components per element, which this use does not allow"};
  }
  for (const ComponentFormat& f : formats) {
    if (f.component_type == component_type_ && f.normalized == normalized_) return {};
  }
  return Error{what_ + ": componentType " + std::to_string(component_type_) + (normalized_ ? " (normalized)" : "") +
               " is not allowed here" +
               (component_type_ == TINYGLTF_COMPONENT_TYPE_FLOAT ? "" : " (integer data needs KHR_mesh_quantization)")};
}

double AccessorView::component(const unsigned char* at) const {
  // Normalized integers as in the glTF spec: unsigned c / max, signed max(c / max, -1).
  switch (component_type_) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      double c = load<std::int8_t>(at);
      return normalized_ ? std::max(c / 127.0, -1.0) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      double c = load<std::uint8_t>(at);
      return normalized_ ? c / 255.0 : c;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      double c = load<std::int16_t>(at);
      return normalized_ ? std::max(c / 32767.0, -1.0) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      double c = load<std::uint16_t>(at);
      return normalized_ ? c / 65535.0 : c;
    }
    case TINYGLTF_COMPONENT_TYPE_INT:
      return load<std::int32_t>(at);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return load<std::uint32_t>(at);
    default:
      return load<float>(at);
  }
}

glm::dvec4 AccessorView::element(std::size_t i) const {
  glm::dvec4 v(0.0, 0.0, 0.0, 1.0);
  const unsigned char* at = data_ + i * stride_;
  for (int c = 0; c < components_; ++c) v[c] = component(at + c * component_size_);
  return v;
}

std::uint32_t AccessorView::index(std::size_t i) const {
  const unsigned char* at = data_ + i * stride_;
  switch (component_type_) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return load<std::uint8_t>(at);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return load<std::uint16_t>(at);
    default:
      return load<std::uint32_t>(at);  // expect() admits only the three index types
  }
}

}  // namespace octaray::import
