// A glTF accessor checked against its buffer view and buffer, so that every
// element read afterwards lies inside the buffer's bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/vec4.hpp>
#include <initializer_list>
#include <span>
#include <string>

#include "octaray/result.hpp"

namespace tinygltf {
class Model;
}

namespace octaray::import {

// One component encoding a use of an accessor accepts.
struct ComponentFormat {
  int component_type = 0;  // TINYGLTF_COMPONENT_TYPE_*
  bool normalized = false;
};

class AccessorView {
 public:
  // Validates accessor `index` of `model`: index ranges, a plain (non-sparse,
  // non-matrix) type, stride >= element size, and the last element's end
  // within the buffer view and the view within its buffer, in overflow-free
  // arithmetic. `what` ("POSITION of mesh 0 primitive 1") names it in errors.
  static Result<AccessorView> open(const tinygltf::Model& model, int index, const std::string& what);

  // An Error unless the component count is one of `components` and the
  // encoding one of `formats`.
  Status expect(std::initializer_list<int> components, std::span<const ComponentFormat> formats) const;

  std::size_t count() const { return count_; }
  int components() const { return components_; }

  // Element `i` (< count()) as doubles; normalized integers are mapped to
  // [0,1] or [-1,1] as the glTF spec says; missing components are 0 (w: 1).
  glm::dvec4 element(std::size_t i) const;
  // Element `i` of an integer SCALAR accessor (indices), unconverted.
  std::uint32_t index(std::size_t i) const;

 private:
  double component(const unsigned char* at) const;

  const unsigned char* data_ = nullptr;  // element 0
  std::size_t stride_ = 0, count_ = 0;
  int components_ = 0, component_type_ = 0, component_size_ = 0;
  bool normalized_ = false;
  std::string what_;
};

}  // namespace octaray::import
