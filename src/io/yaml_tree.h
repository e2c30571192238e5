#pragma once
// Operations on YAML trees that configs are built from: a deep copy, an
// overlay of one mapping on another, and dotted paths ("ars.step_size") into
// nested mappings. The file's nodes are never modified, so their line marks
// stay what error messages name.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace hrlq {

// Deep copy of the mapping structure; scalars and sequences are shared, and
// never modified. (Beware: assigning to a YAML::Node that refers to a file's
// node overwrites that node; rebinding a variable is Node::reset.)
YAML::Node CopyTree(const YAML::Node& n);

// `over` overlaid on `base`: mappings merge key by key, anything else in
// `over` replaces. The overriding key node is kept (its line).
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over);

// "a.b.c" -> {"a", "b", "c"}.
std::vector<std::string> SplitDots(const std::string& s);

// {a: {b: {c: value}}} for "a.b.c".
YAML::Node DottedNode(const std::string& dotted, const YAML::Node& value);

// The node at a dotted path of `tree`, or an undefined node.
YAML::Node AtPath(const YAML::Node& tree, const std::string& dotted);

// A value's text for ids and messages: a scalar as written, anything else in
// flow style ("[1, 2]").
std::string NodeText(const YAML::Node& n);

// The 1-based line of `key` in mapping `map` (its key node), or 0.
int KeyLine(const YAML::Node& map, const std::string& key);

}  // namespace hrlq
