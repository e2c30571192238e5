#include "io/yaml_tree.h"

namespace hrlq {

YAML::Node CopyTree(const YAML::Node& n) {
  if (!n.IsMap()) return n;
  YAML::Node out(YAML::NodeType::Map);
  for (auto it = n.begin(); it != n.end(); ++it) out.force_insert(it->first, CopyTree(it->second));
  return out;
}

YAML::Node Merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over || !over.IsDefined()) return CopyTree(base);
  if (!base || !base.IsDefined() || !base.IsMap() || !over.IsMap()) return CopyTree(over);
  YAML::Node out(YAML::NodeType::Map);
  for (auto it = base.begin(); it != base.end(); ++it)
    if (!over[it->first.Scalar()]) out.force_insert(it->first, CopyTree(it->second));
  for (auto it = over.begin(); it != over.end(); ++it) {
    const YAML::Node b = base[it->first.Scalar()];
    out.force_insert(it->first, b ? Merge(b, it->second) : CopyTree(it->second));
  }
  return out;
}

std::vector<std::string> SplitDots(const std::string& s) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = s.find('.', start);
    parts.push_back(s.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

YAML::Node DottedNode(const std::string& dotted, const YAML::Node& value) {
  const auto parts = SplitDots(dotted);
  YAML::Node node = value;
  for (size_t i = parts.size(); i-- > 0;) {
    YAML::Node m(YAML::NodeType::Map);
    m.force_insert(parts[i], node);
    node.reset(m);
  }
  return node;
}

YAML::Node AtPath(const YAML::Node& tree, const std::string& dotted) {
  YAML::Node n = CopyTree(tree);  // operator[] on a const copy never inserts
  for (const auto& p : SplitDots(dotted)) {
    if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& cn = n;
    const YAML::Node child = cn[p];
    if (!child) return YAML::Node(YAML::NodeType::Undefined);
    n.reset(child);
  }
  return n;
}

std::string NodeText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

int KeyLine(const YAML::Node& map, const std::string& key) {
  if (!map || !map.IsMap()) return 0;
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->first.Mark().line + 1;
  return 0;
}

}  // namespace hrlq
