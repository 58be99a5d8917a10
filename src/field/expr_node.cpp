#include "field/expr_node.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <map>
#include <tuple>
#include <utility>

#include "field/expr_bounds.h"
#include "field/expr_parser.h"
#include "field/kernel_costs.h"

namespace vdbake::field {

namespace {

// ---- Kernels: one loop per op over N lanes. `out` never aliases an input (the register
// allocator guarantees it, and the caller's output buffer is its own), so it is __restrict and
// the loops vectorise without runtime alias checks, even at -O2.

template <size_t N, class F>
void map1(double* __restrict out, const double* a, F f) {
  for (size_t i = 0; i < N; ++i) out[i] = f(a[i]);
}
template <size_t N, class F>
void map2(double* __restrict out, const double* a, const double* b, F f) {
  for (size_t i = 0; i < N; ++i) out[i] = f(a[i], b[i]);
}
template <size_t N, class F>
void map3(double* __restrict out, const double* a, const double* b, const double* c, F f) {
  for (size_t i = 0; i < N; ++i) out[i] = f(a[i], b[i], c[i]);
}

double truth(bool b) { return b ? 1.0 : 0.0; }
// Ternaries rather than std::fmin/fmax so the loops vectorise (minpd/maxpd); a NaN first
// argument propagates.
double minOf(double a, double b) { return b < a ? b : a; }
double maxOf(double a, double b) { return a < b ? b : a; }
double clampOf(double v, double lo, double hi) { return minOf(maxOf(v, lo), hi); }

/// Runs `op` on N lanes. Constant folding runs the same code on one lane, so a folded value is
/// bit-identical to what evaluation would have computed.
template <size_t N>
void runOp(ExprOp op, const double* a, const double* b, const double* c, double* out) {
  switch (op) {
    case ExprOp::kNeg: return map1<N>(out, a, [](double v) { return -v; });
    case ExprOp::kNot: return map1<N>(out, a, [](double v) { return truth(v == 0.0); });
    case ExprOp::kSin: return map1<N>(out, a, [](double v) { return std::sin(v); });
    case ExprOp::kCos: return map1<N>(out, a, [](double v) { return std::cos(v); });
    case ExprOp::kTan: return map1<N>(out, a, [](double v) { return std::tan(v); });
    case ExprOp::kAsin: return map1<N>(out, a, [](double v) { return std::asin(v); });
    case ExprOp::kAcos: return map1<N>(out, a, [](double v) { return std::acos(v); });
    case ExprOp::kAtan: return map1<N>(out, a, [](double v) { return std::atan(v); });
    case ExprOp::kAbs: return map1<N>(out, a, [](double v) { return std::fabs(v); });
    // Zero keeps its sign and NaN stays NaN.
    case ExprOp::kSign:
      return map1<N>(out, a, [](double v) { return v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : v; });
    case ExprOp::kFloor: return map1<N>(out, a, [](double v) { return std::floor(v); });
    case ExprOp::kCeil: return map1<N>(out, a, [](double v) { return std::ceil(v); });
    case ExprOp::kFract: return map1<N>(out, a, [](double v) { return v - std::floor(v); });
    case ExprOp::kSqrt: return map1<N>(out, a, [](double v) { return std::sqrt(v); });
    case ExprOp::kExp: return map1<N>(out, a, [](double v) { return std::exp(v); });
    case ExprOp::kLog: return map1<N>(out, a, [](double v) { return std::log(v); });

    case ExprOp::kAdd: return map2<N>(out, a, b, [](double u, double v) { return u + v; });
    case ExprOp::kSub: return map2<N>(out, a, b, [](double u, double v) { return u - v; });
    case ExprOp::kMul: return map2<N>(out, a, b, [](double u, double v) { return u * v; });
    case ExprOp::kDiv: return map2<N>(out, a, b, [](double u, double v) { return u / v; });
    case ExprOp::kMod:
      return map2<N>(out, a, b, [](double u, double v) { return u - v * std::floor(u / v); });
    case ExprOp::kLess: return map2<N>(out, a, b, [](double u, double v) { return truth(u < v); });
    case ExprOp::kLessEqual:
      return map2<N>(out, a, b, [](double u, double v) { return truth(u <= v); });
    case ExprOp::kGreater:
      return map2<N>(out, a, b, [](double u, double v) { return truth(u > v); });
    case ExprOp::kGreaterEqual:
      return map2<N>(out, a, b, [](double u, double v) { return truth(u >= v); });
    case ExprOp::kEqual:
      return map2<N>(out, a, b, [](double u, double v) { return truth(u == v); });
    case ExprOp::kNotEqual:
      return map2<N>(out, a, b, [](double u, double v) { return truth(u != v); });
    // `&` on the bools, not `&&`: no branch in the loop.
    case ExprOp::kAnd:
      return map2<N>(out, a, b, [](double u, double v) { return truth((u != 0.0) & (v != 0.0)); });
    case ExprOp::kOr:
      return map2<N>(out, a, b, [](double u, double v) { return truth((u != 0.0) | (v != 0.0)); });
    case ExprOp::kAtan2:
      return map2<N>(out, a, b, [](double u, double v) { return std::atan2(u, v); });
    case ExprOp::kPow: return map2<N>(out, a, b, [](double u, double v) { return std::pow(u, v); });
    case ExprOp::kMin: return map2<N>(out, a, b, minOf);
    case ExprOp::kMax: return map2<N>(out, a, b, maxOf);
    case ExprOp::kStep:
      return map2<N>(out, a, b, [](double edge, double v) { return v < edge ? 0.0 : 1.0; });

    case ExprOp::kSelect:
      return map3<N>(out, a, b, c,
                     [](double cond, double u, double v) { return cond != 0.0 ? u : v; });
    case ExprOp::kClamp: return map3<N>(out, a, b, c, clampOf);
    case ExprOp::kLerp:
      return map3<N>(out, a, b, c, [](double u, double v, double t) { return u + (v - u) * t; });
    case ExprOp::kSmoothstep:
      return map3<N>(out, a, b, c, [](double e0, double e1, double v) {
        const double t = clampOf((v - e0) / (e1 - e0), 0.0, 1.0);
        return t * t * (3.0 - 2.0 * t);
      });
  }
}

// ---- Scalar graph: the AST with vectors split into components, constants folded and repeated
// subexpressions shared (p and r both read x, y, z; length(p) squares them once).

struct Value {
  enum class Kind { kConstant, kPosition, kTime, kField, kOp };
  Kind kind;
  double constant = 0.0;
  int index = 0;  ///< position axis or field index
  ExprOp op = ExprOp::kNeg;
  int args[3] = {-1, -1, -1};  ///< ids of earlier values, so ids are in dependency order
};

class ValueGraph {
 public:
  int constant(double value) {
    Value v{Value::Kind::kConstant};
    v.constant = value;
    return intern(v);
  }
  int leaf(Value::Kind kind, int index = 0) {
    Value v{kind};
    v.index = index;
    return intern(v);
  }
  int apply(ExprOp op, int a, int b = -1, int c = -1) {
    const int args[3] = {a, b, c};
    const int arity = exprOpArity(op);
    bool allConstant = true;
    double in[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < arity; ++i) {
      allConstant = allConstant && mValues[args[i]].kind == Value::Kind::kConstant;
      in[i] = mValues[args[i]].constant;
    }
    if (allConstant) {
      double folded = 0.0;
      runOp<1>(op, &in[0], &in[1], &in[2], &folded);
      return constant(folded);
    }
    Value v{Value::Kind::kOp};
    v.op = op;
    std::copy(args, args + 3, v.args);
    return intern(v);
  }
  const Value& operator[](int id) const { return mValues[id]; }

 private:
  // Constants compare by bit pattern so -0 and 0 (and NaNs) stay distinct.
  using Key = std::tuple<Value::Kind, uint64_t, int, ExprOp, int, int, int>;

  int intern(const Value& v) {
    uint64_t bits = 0;
    std::memcpy(&bits, &v.constant, sizeof bits);
    const Key key{v.kind, bits, v.index, v.op, v.args[0], v.args[1], v.args[2]};
    const auto [it, inserted] = mIds.emplace(key, static_cast<int>(mValues.size()));
    if (inserted) mValues.push_back(v);
    return it->second;
  }

  std::vector<Value> mValues;
  std::map<Key, int> mIds;
};

/// Value ids of a lowered expression: one for a number, three for a vector.
using Lanes = std::vector<int>;

int sumOfProducts(ValueGraph& g, const Lanes& a, const Lanes& b) {
  const int xx = g.apply(ExprOp::kMul, a[0], b[0]);
  const int yy = g.apply(ExprOp::kMul, a[1], b[1]);
  const int zz = g.apply(ExprOp::kMul, a[2], b[2]);
  return g.apply(ExprOp::kAdd, g.apply(ExprOp::kAdd, xx, yy), zz);
}

/// One node, its arguments already lowered.
Lanes lowerNode(const Ast& ast, const std::vector<Lanes>& args, ValueGraph& g) {
  switch (ast.kind) {
    case Ast::Kind::kConstant: return {g.constant(ast.value)};
    case Ast::Kind::kPosition: return {g.leaf(Value::Kind::kPosition, ast.index)};
    case Ast::Kind::kTime: return {g.leaf(Value::Kind::kTime)};
    case Ast::Kind::kField: return {g.leaf(Value::Kind::kField, ast.index)};
    case Ast::Kind::kMakeVector: return {args[0][0], args[1][0], args[2][0]};
    case Ast::Kind::kLength: return {g.apply(ExprOp::kSqrt, sumOfProducts(g, args[0], args[0]))};
    case Ast::Kind::kDot: return {sumOfProducts(g, args[0], args[1])};
    case Ast::Kind::kComponent: return {args[0][ast.index]};
    case Ast::Kind::kApply: break;
  }
  const size_t width = ast.type == ExprType::kVector ? 3 : 1;
  Lanes result(width);
  for (size_t k = 0; k < width; ++k) {
    int in[3] = {-1, -1, -1};
    for (size_t i = 0; i < args.size(); ++i) in[i] = args[i].size() == 1 ? args[i][0] : args[i][k];
    result[k] = g.apply(ast.op, in[0], in[1], in[2]);
  }
  return result;
}

/// The tree in post-order with an explicit stack: a flat sum `a+a+...` parses shallow but is a
/// tree as deep as it has terms, too deep for recursion.
Lanes lower(const Ast& root, ValueGraph& g) {
  std::vector<std::pair<const Ast*, bool>> pending = {{&root, false}};  // node, arguments done
  std::vector<Lanes> results;  // lowered values, each node's arguments on top in order
  while (!pending.empty()) {
    const auto [node, argumentsDone] = pending.back();
    pending.pop_back();
    if (!argumentsDone) {
      pending.emplace_back(node, true);
      for (auto arg = node->args.rbegin(); arg != node->args.rend(); ++arg) pending.emplace_back(arg->get(), false);
      continue;
    }
    const auto first = results.end() - static_cast<std::ptrdiff_t>(node->args.size());
    std::vector<Lanes> args(std::make_move_iterator(first), std::make_move_iterator(results.end()));
    results.erase(first, results.end());
    results.push_back(lowerNode(*node, args, g));
  }
  return std::move(results.back());
}

// ---- ExprCode: ops in dependency order over 512-lane buffers (not field::Program, the graph
// of field nodes a recipe builds).

struct Operand {
  enum class Kind : uint8_t { kPosition, kField, kConstant, kRegister };
  Kind kind = Kind::kRegister;
  int index = 0;
};

struct Instr {
  enum class Kind : uint8_t { kApply, kFillTime, kCopy };
  static constexpr int kOutput = -1;  ///< dst of the last op: the caller's buffer
  Kind kind;
  ExprOp op = ExprOp::kNeg;
  Operand args[3] = {};
  int dst = kOutput;  ///< register index or kOutput
};

struct ExprCode {
  std::vector<Instr> instrs;
  std::vector<double> constants;  ///< kBlockSize copies of each constant operand
  int registerCount = 0;
  std::vector<int> fields;  ///< sorted field indices read
};

/// Emits the values `root` needs; a register is reused once its value's last reader has run.
ExprCode compileExprCode(const ValueGraph& g, int root) {
  std::vector<int> readers(root + 1, 0);
  std::vector<bool> needed(root + 1, false);
  needed[root] = true;
  for (int id = root; id >= 0; --id) {
    if (!needed[id] || g[id].kind != Value::Kind::kOp) continue;
    for (int i = 0; i < exprOpArity(g[id].op); ++i) {
      needed[g[id].args[i]] = true;
      ++readers[g[id].args[i]];
    }
  }

  ExprCode program;
  std::vector<int> registerOf(root + 1, -1);
  std::vector<int> constantSlotOf(root + 1, -1);
  std::vector<int> freeRegisters;
  auto operandOf = [&](int id) {
    const Value& v = g[id];
    switch (v.kind) {
      case Value::Kind::kPosition: return Operand{Operand::Kind::kPosition, v.index};
      case Value::Kind::kField:
        program.fields.push_back(v.index);
        return Operand{Operand::Kind::kField, v.index};
      case Value::Kind::kConstant:
        if (constantSlotOf[id] < 0) {
          constantSlotOf[id] = static_cast<int>(program.constants.size() / kBlockSize);
          program.constants.insert(program.constants.end(), kBlockSize, v.constant);
        }
        return Operand{Operand::Kind::kConstant, constantSlotOf[id]};
      case Value::Kind::kTime:
      case Value::Kind::kOp: break;
    }
    return Operand{Operand::Kind::kRegister, registerOf[id]};
  };
  auto allocate = [&](int id) {
    if (id == root) return Instr::kOutput;
    if (freeRegisters.empty()) return registerOf[id] = program.registerCount++;
    registerOf[id] = freeRegisters.back();
    freeRegisters.pop_back();
    return registerOf[id];
  };

  for (int id = 0; id <= root; ++id) {
    const Value& v = g[id];
    if (!needed[id]) continue;
    if (v.kind == Value::Kind::kTime) {
      Instr fill{Instr::Kind::kFillTime};
      fill.dst = allocate(id);
      program.instrs.push_back(fill);
    } else if (v.kind == Value::Kind::kOp) {
      Instr apply{Instr::Kind::kApply, v.op};
      const int arity = exprOpArity(v.op);
      for (int i = 0; i < arity; ++i) apply.args[i] = operandOf(v.args[i]);
      // Allocate before releasing the operands so the destination never aliases one.
      apply.dst = allocate(id);
      for (int i = 0; i < arity; ++i) {
        if (--readers[v.args[i]] == 0 && registerOf[v.args[i]] >= 0) {
          freeRegisters.push_back(registerOf[v.args[i]]);
        }
      }
      program.instrs.push_back(apply);
    }
  }
  // A root that is a position, field or constant needs no op, only a copy into the output.
  if (program.instrs.empty()) {
    Instr copy{Instr::Kind::kCopy};
    copy.args[0] = operandOf(root);
    program.instrs.push_back(copy);
  }
  std::sort(program.fields.begin(), program.fields.end());
  program.fields.erase(std::unique(program.fields.begin(), program.fields.end()),
                       program.fields.end());
  return program;
}

/// The program as the interval evaluator reads it: constants by value, time as an operand.
ExprBoundsProgram boundsProgramOf(const ExprCode& program) {
  using BoundsKind = ExprBoundsOperand::Kind;
  auto operand = [&](const Operand& o) {
    ExprBoundsOperand b;
    b.index = o.index;
    switch (o.kind) {
      case Operand::Kind::kPosition: b.kind = BoundsKind::kPosition; break;
      case Operand::Kind::kField: b.kind = BoundsKind::kField; break;
      case Operand::Kind::kConstant:
        b.kind = BoundsKind::kConstant;
        b.value = program.constants[static_cast<size_t>(o.index) * kBlockSize];
        break;
      case Operand::Kind::kRegister: b.kind = BoundsKind::kRegister; break;
    }
    return b;
  };
  ExprBoundsProgram out;
  out.registerCount = program.registerCount;
  for (const Instr& instr : program.instrs) {
    ExprBoundsStep step;
    step.copy = instr.kind != Instr::Kind::kApply;
    step.op = instr.op;
    step.dst = instr.dst == Instr::kOutput ? -1 : instr.dst;
    if (instr.kind == Instr::Kind::kFillTime) step.args[0].kind = BoundsKind::kTime;
    if (instr.kind == Instr::Kind::kCopy) step.args[0] = operand(instr.args[0]);
    if (instr.kind == Instr::Kind::kApply) {
      for (int i = 0; i < exprOpArity(instr.op); ++i) step.args[i] = operand(instr.args[i]);
    }
    out.steps.push_back(step);
  }
  return out;
}

class ExprNode final : public FieldNode {
 public:
  explicit ExprNode(ExprCode program)
      : mProgram(std::move(program)), mBoundsProgram(boundsProgramOf(mProgram)), mCost(costOf(mProgram)) {
    mDependencies = mProgram.fields;
  }

  double cost(double) const override { return mCost; }

  Interval bounds(const BoundsContext& box) const override {
    return exprProgramBounds(mBoundsProgram, box);
  }

  void evaluate(const BlockContext& ctx, double* out) const override {
    // Per-thread scratch: concurrent blocks never share it, and it only grows.
    thread_local std::vector<double> registers;
    const size_t needed = static_cast<size_t>(mProgram.registerCount) * kBlockSize;
    if (registers.size() < needed) registers.resize(needed);

    for (const Instr& instr : mProgram.instrs) {
      double* dst = instr.dst == Instr::kOutput ? out : registers.data() + instr.dst * kBlockSize;
      switch (instr.kind) {
        case Instr::Kind::kFillTime:
          std::fill_n(dst, kBlockSize, ctx.settings().time);
          break;
        case Instr::Kind::kCopy:
          std::copy_n(resolve(instr.args[0], ctx, registers.data()), kBlockSize, dst);
          break;
        case Instr::Kind::kApply: {
          const int arity = exprOpArity(instr.op);
          const double* in[3] = {nullptr, nullptr, nullptr};
          for (int i = 0; i < arity; ++i) in[i] = resolve(instr.args[i], ctx, registers.data());
          runOp<kBlockSize>(instr.op, in[0], in[1], in[2], dst);
          break;
        }
      }
    }
  }

  size_t opCount() const { return mProgram.instrs.size(); }

 private:
  const double* resolve(const Operand& operand, const BlockContext& ctx,
                        const double* registers) const {
    const BlockPositions& positions = ctx.positions();
    switch (operand.kind) {
      case Operand::Kind::kPosition:
        return operand.index == 0 ? positions.x : operand.index == 1 ? positions.y : positions.z;
      case Operand::Kind::kField: return ctx.field(operand.index);
      case Operand::Kind::kConstant: return mProgram.constants.data() + operand.index * kBlockSize;
      case Operand::Kind::kRegister: break;
    }
    return registers + operand.index * kBlockSize;
  }

  /// The cost model's units (field/kernel_costs.h): a node's pass plus each op, a library call
  /// (sin, exp, pow, ...) costing several plain ones.
  static double costOf(const ExprCode& program) {
    double c = kernel_cost::kExprNode;
    for (const Instr& instr : program.instrs)
      c += instr.kind == Instr::Kind::kApply && isLibraryCall(instr.op) ? kernel_cost::kExprCall : kernel_cost::kExprOp;
    return c;
  }
  static bool isLibraryCall(ExprOp op) {
    switch (op) {
      case ExprOp::kSin: case ExprOp::kCos: case ExprOp::kTan: case ExprOp::kAsin: case ExprOp::kAcos:
      case ExprOp::kAtan: case ExprOp::kAtan2: case ExprOp::kExp: case ExprOp::kLog: case ExprOp::kPow: return true;
      default: return false;
    }
  }

  ExprCode mProgram;
  ExprBoundsProgram mBoundsProgram;
  double mCost;
};

}  // namespace

FieldNodePtr compileExpr(std::string_view source, const FieldLookup& lookup) {
  const AstPtr ast = parseExpr(source, lookup);
  ValueGraph graph;
  const Lanes root = lower(*ast, graph);
  return std::make_unique<ExprNode>(compileExprCode(graph, root[0]));
}

size_t exprOpCount(const FieldNode& exprNode) {
  const auto* node = dynamic_cast<const ExprNode*>(&exprNode);
  if (!node) throw std::invalid_argument("exprOpCount: not a node from compileExpr");
  return node->opCount();
}

}  // namespace vdbake::field
