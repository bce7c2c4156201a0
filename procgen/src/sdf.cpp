// Sdf: a compact postfix program of primitives and combinators.
//
// An expression compiles to a flat instruction list in postfix order; one
// loop with a switch evaluates it over a fixed stack (no allocation, no
// virtual call per node). The same loop runs on two value types: a point
// (distance, material) for sample() and a range (interval, material) for
// classify(). Every combinator is monotone in each operand, so the range of
// a combination follows from the ranges of its operands' ends.
#include "octaray/procgen/sdf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "field_generator.hpp"

namespace octaray::procgen {

enum class SdfOp : std::uint8_t {
  sphere,   // center, radius
  box,      // center, half size, rounding
  torus,    // center, major, minor
  capsule,  // a, b, radius
  plane,    // unit normal, offset
  unite,    // (k unused by the sharp combinators)
  subtract,
  intersect,
  smooth_unite,  // k
  smooth_subtract,
  smooth_intersect,
};

struct SdfInstr {
  SdfOp op = SdfOp::sphere;
  int material = 0;
  std::array<double, 7> arg{};
};

struct SdfCode {
  std::vector<SdfInstr> instrs;
  int max_stack = 1;  // operands pending at once while evaluating
};

namespace {

constexpr int k_max_stack = 64;
// Margins for rounding: primitives work with O(1) values in double.
constexpr double k_leaf_rounding = 1e-9;
constexpr double k_op_rounding = 1e-12;

bool is_primitive(SdfOp op) { return op <= SdfOp::plane; }
glm::dvec3 vec_at(const SdfInstr& in, int i) { return {in.arg[i], in.arg[i + 1], in.arg[i + 2]}; }

double primitive_distance(const SdfInstr& in, glm::dvec3 p) {
  const glm::dvec3 c = vec_at(in, 0);
  switch (in.op) {
    case SdfOp::sphere: return glm::length(p - c) - in.arg[3];
    case SdfOp::box: {
      const glm::dvec3 q = glm::abs(p - c) - (vec_at(in, 3) - in.arg[6]);
      const double inside = std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
      return glm::length(glm::max(q, 0.0)) + inside - in.arg[6];
    }
    case SdfOp::torus: {
      const glm::dvec2 q(glm::length(glm::dvec2(p.x - c.x, p.z - c.z)) - in.arg[3], p.y - c.y);
      return glm::length(q) - in.arg[4];
    }
    case SdfOp::capsule: {
      const glm::dvec3 pa = p - c;
      const glm::dvec3 ba = vec_at(in, 3) - c;
      const double len2 = glm::dot(ba, ba);
      const double t = len2 > 0.0 ? std::clamp(glm::dot(pa, ba) / len2, 0.0, 1.0) : 0.0;
      return glm::length(pa - ba * t) - in.arg[6];
    }
    case SdfOp::plane: return glm::dot(c, p) - in.arg[3];
    default: return 0.0;  // not a primitive
  }
}

double smooth_min(double a, double b, double k) {
  if (k <= 0.0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}
double smooth_max(double a, double b, double k) { return -smooth_min(-a, -b, k); }

// The distance of a combination. Non-decreasing in a; in b too, except for
// the subtractions, which are non-increasing in b.
double blend(SdfOp op, double a, double b, double k) {
  switch (op) {
    case SdfOp::unite: return std::min(a, b);
    case SdfOp::subtract: return std::max(a, -b);
    case SdfOp::intersect: return std::max(a, b);
    case SdfOp::smooth_unite: return smooth_min(a, b, k);
    case SdfOp::smooth_subtract: return smooth_max(a, -b, k);
    default: return smooth_max(a, b, k);
  }
}

bool picks_nearer(SdfOp op) { return op == SdfOp::unite || op == SdfOp::smooth_unite; }
bool decreasing_in_b(SdfOp op) { return op == SdfOp::subtract || op == SdfOp::smooth_subtract; }

// Stack values; trivial types, so a stack of them costs nothing to set up.
struct Point {
  double d;
  int material;
};

struct Range {
  Interval d;
  int material;
};

Point leaf(const SdfInstr& in, glm::dvec3 p) { return {primitive_distance(in, p), in.material}; }

Range leaf(const SdfInstr& in, const Box3& box) {
  const glm::dvec3 center = box.center();
  Interval d;
  if (in.op == SdfOp::sphere) {  // exact: nearest point and farthest corner
    const glm::dvec3 c = vec_at(in, 0);
    const glm::dvec3 far = glm::mix(box.lo, box.hi, glm::dvec3(glm::lessThan(c, center)));
    d = {glm::length(glm::clamp(c, box.lo, box.hi) - c) - in.arg[3],
         glm::length(far - c) - in.arg[3]};
  } else if (in.op == SdfOp::plane) {  // exact: linear in p
    const double reach = glm::dot(glm::abs(vec_at(in, 0)), box.half_size());
    const double mid = primitive_distance(in, center);
    d = {mid - reach, mid + reach};
  } else {  // 1-Lipschitz: within the box radius of the centre's distance
    const double mid = primitive_distance(in, center);
    d = {mid - box.radius(), mid + box.radius()};
  }
  return {widen(d, k_leaf_rounding), in.material};
}

Point combine(SdfOp op, Point a, Point b, double k) {
  const bool take_b = picks_nearer(op) && b.d < a.d;
  return {blend(op, a.d, b.d, k), take_b ? b.material : a.material};
}

// The material of a nearer-operand blend over a range: a's where a is the
// nearer everywhere (a wins ties, as in the Point version), b's where b is.
int nearer_material(const Range& a, const Range& b) {
  if (a.d.hi <= b.d.lo) return a.material;
  if (b.d.hi < a.d.lo) return b.material;
  return a.material == b.material ? a.material : -1;
}

Range combine(SdfOp op, Range a, Range b, double k) {
  const bool flip = decreasing_in_b(op);
  const Interval d{blend(op, a.d.lo, flip ? b.d.hi : b.d.lo, k),
                   blend(op, a.d.hi, flip ? b.d.lo : b.d.hi, k)};
  const int material = picks_nearer(op) ? nearer_material(a, b) : a.material;
  return {widen(d, k_op_rounding), material};
}

// The one evaluation loop. `stack` holds at least code.max_stack values.
template <class Value, class Where>
Value run(const SdfCode& code, const Where& where, Value* stack) {
  int top = 0;
  for (const SdfInstr& in : code.instrs) {
    if (is_primitive(in.op)) {
      stack[top++] = leaf(in, where);
    } else {
      --top;
      stack[top - 1] = combine(in.op, stack[top - 1], stack[top], in.arg[0]);
    }
  }
  return stack[0];
}

// Evaluation for any program size (the public Sdf functions).
Point run_any(const SdfCode& code, glm::dvec3 p) {
  std::vector<Point> stack(static_cast<std::size_t>(code.max_stack));
  return run(code, p, stack.data());
}

Sdf primitive(SdfOp op, int material, std::initializer_list<double> args) {
  auto code = std::make_shared<SdfCode>();
  SdfInstr in{op, material, {}};
  std::copy(args.begin(), args.end(), in.arg.begin());
  code->instrs.push_back(in);
  return Sdf(std::move(code));
}

// `code` op `right`, in place: right's program, then the combinator.
void append(SdfCode& code, SdfOp op, const SdfCode& right, float k) {
  code.instrs.insert(code.instrs.end(), right.instrs.begin(), right.instrs.end());
  code.instrs.push_back({op, 0, {static_cast<double>(k)}});
  // The left value waits on the stack while right is evaluated.
  code.max_stack = std::max(code.max_stack, 1 + right.max_stack);
}

Sdf combination(SdfOp op, const Sdf& a, const Sdf& b, float k) {
  auto code = std::make_shared<SdfCode>(*a.code());
  append(*code, op, *b.code(), k);
  return Sdf(std::move(code));
}

class SdfField {
 public:
  SdfField(std::shared_ptr<const SdfCode> code, std::vector<SdfMaterial> materials)
      : code_(std::move(code)), materials_(std::move(materials)) {}

  FieldSample eval(glm::dvec3 p) const {
    std::array<Point, k_max_stack> stack;
    const Point r = run(*code_, p, stack.data());
    return {r.d, r.material, 0.0};
  }

  FieldBound bound(const Box3& box) const {
    std::array<Range, k_max_stack> stack;
    const Range r = run(*code_, box, stack.data());
    return {r.d, r.material};
  }

  double hidden_below(double h) const { return -h; }  // 1-Lipschitz

  glm::vec3 surface_color(glm::dvec3 p, const FieldSample& s, glm::vec3) const {
    const SdfMaterial& m = materials_[static_cast<std::size_t>(s.material)];
    if (m.checker_size <= 0.0f) return m.color;
    const glm::dvec3 cell = glm::floor(p / static_cast<double>(m.checker_size));
    const auto parity = static_cast<std::int64_t>(cell.x + cell.y + cell.z) & 1;
    return parity != 0 ? m.checker_color : m.color;
  }

  glm::vec3 interior_color(int material) const {
    return materials_[static_cast<std::size_t>(material)].color;
  }
  int material_count() const { return static_cast<int>(materials_.size()); }

 private:
  std::shared_ptr<const SdfCode> code_;
  std::vector<SdfMaterial> materials_;
};

// What is wrong with one instruction, or an empty string.
std::string instr_problem(const SdfInstr& in, int material_count) {
  for (double a : in.arg) {
    if (!std::isfinite(a)) return "has a value that is not finite";
  }
  if (!is_primitive(in.op)) return in.arg[0] < 0.0 ? "has a negative blend radius" : "";
  if (in.material < 0 || in.material >= material_count) {
    return "uses material " + std::to_string(in.material) + " of " + std::to_string(material_count);
  }
  const glm::dvec3 v = vec_at(in, 3);
  switch (in.op) {
    case SdfOp::sphere: return in.arg[3] < 0.0 ? "has a negative radius" : "";
    case SdfOp::box:
      if (glm::any(glm::lessThan(v, glm::dvec3(0.0)))) return "has a negative size";
      if (in.arg[6] < 0.0 || in.arg[6] > std::min({v.x, v.y, v.z})) {
        return "has a rounding outside [0, smallest half size]";
      }
      return "";
    case SdfOp::torus: return std::min(in.arg[3], in.arg[4]) < 0.0 ? "has a negative radius" : "";
    case SdfOp::capsule: return in.arg[6] < 0.0 ? "has a negative radius" : "";
    default: return vec_at(in, 0) == glm::dvec3(0.0) ? "has a zero normal" : "";
  }
}

const char* op_name(SdfOp op) {
  constexpr const char* k_names[] = {
      "sphere",   "box",       "torus",        "capsule",         "plane",           "unite",
      "subtract", "intersect", "smooth_unite", "smooth_subtract", "smooth_intersect"};
  return k_names[static_cast<int>(op)];
}

}  // namespace

Sdf Sdf::sphere(glm::vec3 center, float radius, int material) {
  return primitive(SdfOp::sphere, material, {center.x, center.y, center.z, radius});
}

Sdf Sdf::box(glm::vec3 center, glm::vec3 half_size, float rounding, int material) {
  return primitive(SdfOp::box, material,
                   {center.x, center.y, center.z, half_size.x, half_size.y, half_size.z, rounding});
}

Sdf Sdf::torus(glm::vec3 center, float major, float minor, int material) {
  return primitive(SdfOp::torus, material, {center.x, center.y, center.z, major, minor});
}

Sdf Sdf::capsule(glm::vec3 a, glm::vec3 b, float radius, int material) {
  return primitive(SdfOp::capsule, material, {a.x, a.y, a.z, b.x, b.y, b.z, radius});
}

Sdf Sdf::plane(glm::vec3 normal, float offset, int material) {
  // Normalised here so the distance stays exact (1-Lipschitz); a zero normal
  // is kept and rejected by make_sdf_generator.
  const glm::dvec3 n(normal);
  const double len = glm::length(n);
  const glm::dvec3 unit = len > 0.0 ? n / len : n;
  return primitive(SdfOp::plane, material,
                   {unit.x, unit.y, unit.z, len > 0.0 ? offset / len : offset});
}

double Sdf::distance(glm::dvec3 p) const { return run_any(*code_, p).d; }
int Sdf::material(glm::dvec3 p) const { return run_any(*code_, p).material; }

Sdf unite(const Sdf& a, const Sdf& b) { return combination(SdfOp::unite, a, b, 0.0f); }
Sdf unite(std::span<const Sdf> shapes) {
  // Nothing: the half-space far below the volume.
  if (shapes.empty()) return Sdf::plane({0.0f, 1.0f, 0.0f}, -1e30f);
  std::size_t size = 0;
  for (const Sdf& s : shapes) size += s.code()->instrs.size() + 1;
  auto code = std::make_shared<SdfCode>(*shapes[0].code());
  code->instrs.reserve(size);
  // The chain of pairwise unions, appended in place rather than copied each time.
  for (const Sdf& s : shapes.subspan(1)) append(*code, SdfOp::unite, *s.code(), 0.0f);
  return Sdf(std::move(code));
}
Sdf subtract(const Sdf& a, const Sdf& b) { return combination(SdfOp::subtract, a, b, 0.0f); }
Sdf intersect(const Sdf& a, const Sdf& b) { return combination(SdfOp::intersect, a, b, 0.0f); }
Sdf smooth_unite(const Sdf& a, const Sdf& b, float k) {
  return combination(SdfOp::smooth_unite, a, b, k);
}
Sdf smooth_subtract(const Sdf& a, const Sdf& b, float k) {
  return combination(SdfOp::smooth_subtract, a, b, k);
}
Sdf smooth_intersect(const Sdf& a, const Sdf& b, float k) {
  return combination(SdfOp::smooth_intersect, a, b, k);
}

Result<std::unique_ptr<Generator>> make_sdf_generator(const Sdf& sdf,
                                                      std::vector<SdfMaterial> materials) {
  const SdfCode& code = *sdf.code();
  if (code.max_stack > k_max_stack) {
    return Error{"sdf: expression needs " + std::to_string(code.max_stack) +
                 " pending operands, at most " + std::to_string(k_max_stack) +
                 " (nest the deeper operand first)"};
  }
  const int count = static_cast<int>(materials.size());
  for (std::size_t i = 0; i < code.instrs.size(); ++i) {
    const std::string problem = instr_problem(code.instrs[i], count);
    if (!problem.empty()) {
      return Error{"sdf: instruction " + std::to_string(i) + " (" + op_name(code.instrs[i].op) +
                   ") " + problem};
    }
  }
  return std::unique_ptr<Generator>(
      std::make_unique<FieldGenerator<SdfField>>(SdfField(sdf.code(), std::move(materials))));
}

}  // namespace octaray::procgen
