#include "study/stage_graph.h"

#include <algorithm>
#include <functional>

#include "core/error.h"

namespace hrlq {

std::vector<int> StageGraph::Dependencies(int i) const {
  std::vector<int> d;
  if (init_dep[i] >= 0) d.push_back(init_dep[i]);
  if (inherit_dep[i] >= 0 && inherit_dep[i] != init_dep[i]) d.push_back(inherit_dep[i]);
  return d;
}

StageGraph BuildStageGraph(const std::vector<StageEdges>& stages, const std::string& source) {
  const int n = static_cast<int>(stages.size());
  StageGraph g;
  g.init_dep.assign(n, -1);
  g.inherit_dep.assign(n, -1);
  auto find_stage = [&](int i, const std::string& key, int line, const std::string& name) {
    for (int j = 0; j < n; ++j)
      if (stages[j].name == name) return j;
    std::string names;
    for (const auto& s : stages) names += (names.empty() ? "" : ", ") + s.name;
    throw InputError(source, line, stages[i].field + "." + key, "unknown stage '" + name + "' (stages: " + names + ")");
  };
  for (int i = 0; i < n; ++i) {
    const StageEdges& s = stages[i];
    if (!s.init_from.empty()) g.init_dep[i] = find_stage(i, "init_from", s.init_from_line, s.init_from);
    if (!s.inherit_from.empty())
      g.inherit_dep[i] = s.inherit_from_written ? find_stage(i, "inherit_from", s.inherit_from_line, s.inherit_from)
                                                : find_stage(i, "init_from", s.init_from_line, s.inherit_from);
  }
  // Depth-first search; a stage met again on the current chain closes a cycle.
  std::vector<int> mark(n, 0);  // 0 new, 1 on the chain, 2 finished
  std::vector<int> chain;
  std::function<void(int)> visit = [&](int i) {
    mark[i] = 1;
    chain.push_back(i);
    for (int j : g.Dependencies(i)) {
      if (mark[j] == 1) {
        std::string cycle;
        for (size_t k = std::find(chain.begin(), chain.end(), j) - chain.begin(); k < chain.size(); ++k)
          cycle += stages[chain[k]].name + " -> ";
        const StageEdges& at = stages[chain.back()];
        const bool by_init = g.init_dep[chain.back()] == j;
        const std::string key = by_init ? "init_from" : "inherit_from";
        const int line = !by_init && at.inherit_from_written ? at.inherit_from_line : at.init_from_line;
        throw InputError(source, line, at.field + "." + key, "dependency cycle: " + cycle + stages[j].name);
      }
      if (mark[j] == 0) visit(j);
    }
    chain.pop_back();
    mark[i] = 2;
  };
  for (int i = 0; i < n; ++i)
    if (mark[i] == 0) visit(i);
  std::vector<bool> placed(n, false);
  while (static_cast<int>(g.order.size()) < n)
    for (int i = 0; i < n; ++i) {
      if (placed[i]) continue;
      const auto d = g.Dependencies(i);
      if (std::all_of(d.begin(), d.end(), [&](int j) { return placed[j]; })) {
        placed[i] = true;
        g.order.push_back(i);
        break;
      }
    }
  return g;
}

}  // namespace hrlq
