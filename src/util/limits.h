// Limits on what a recipe may ask of the front end, so hostile or broken input ends in one
// located error instead of a stack overflow, an endless read or gigabytes of allocation.
// docs/accuracy.md ("Hostile input") lists them for users; change both together.
//
// The stack figures assume the 8 MiB main-thread stack of Linux and AddressSanitizer's larger
// frames: the recursive-descent parsers (toml++, expr) are the only passes whose recursion
// grows with the input, and they stop at these depths; every later pass over expression trees
// and field graphs is iterative (expr_node.cpp, program.cpp).
#pragma once

#include <cstddef>

namespace vdbake::limits {

/// A recipe file (or stdin) larger than this is refused before it is read. The bundled recipes
/// are under 4 KiB; generated ones with large expressions fit many times over.
constexpr size_t kMaxRecipeBytes = size_t{16} << 20;

/// Longest string value (an expression is one): refused where it is written.
constexpr size_t kMaxStringBytes = size_t{1} << 20;

/// Deepest nesting of TOML tables and keys: the segments of a table header and of a dotted key,
/// plus each inline table or array around a value, counted before toml++ parses (its own limit
/// covers nested values only, not dotted keys or headers). The recipe schema needs 5.
constexpr size_t kMaxTomlDepth = 64;

/// Most fields in one recipe. A block holds one 4 KiB buffer per field per nested warp level.
constexpr size_t kMaxFields = 4096;

/// Warps nested in warps along one chain: each level evaluates its source again at displaced
/// positions, recursively (a few KiB of stack and one scratch set per level and thread).
constexpr size_t kMaxWarpNesting = 16;

/// Longest `expr` source.
constexpr size_t kMaxExprBytes = size_t{1} << 20;

/// Deepest nesting in an expression: parentheses, calls, unary operators and `?:` branches.
/// The parser recurses about a dozen frames per level; 256 levels stay far below 1 MiB of stack.
constexpr size_t kMaxExprNesting = 256;

/// Longest recipe name (or file stem): outputs add ".partIIofNN_FFFF.vdb", and temporary files
/// a host, pid and random part, within the 255-byte file-name limit of Linux filesystems.
constexpr size_t kMaxNameLength = 128;

/// Smallest voxel size a recipe, a mesh node or `vdbake levelset` may ask for. OpenVDB's linear transforms refuse a voxel volume
/// below 3e-15 (3 x its double tolerance, math/Maps.h), i.e. voxels under 1.4422e-5 world units,
/// and would throw only when the grids are assembled, after the whole bake; refusing at the
/// recipe boundary says so before anything is evaluated. 1.5e-5 leaves room for rounding.
constexpr double kMinVoxelSize = 1.5e-5;

/// Longest command line `vdbake --standby` reads from stdin (a JSON array of strings). Linux
/// itself takes at most 128 KiB per argument and 2 MiB of argv in all (with the default stack).
constexpr size_t kMaxCommandLineBytes = size_t{1} << 20;

/// Did-you-mean compares words up to this length; longer ones are no typo of a schema name.
constexpr size_t kMaxSuggestLength = 256;

}  // namespace vdbake::limits
