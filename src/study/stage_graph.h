#pragma once
// The dependency graph of an experiment's stages: a stage depends on the stage
// whose final policies start its runs (init_from) and on the one whose winning
// config it copies fields from (inherit_from). Built once when the experiment
// is read (unknown stages and cycles are errors there); the batch runs the
// stages in its order and looks dependencies up in it.
#include <string>
#include <vector>

namespace hrlq {

// What the graph is built from, one per stage in file order.
struct StageEdges {
  std::string name;
  std::string field;         // "stages[2]", for messages
  std::string init_from;     // "" or a stage name
  std::string inherit_from;  // "" or a stage name (init_from's when not written)
  bool inherit_from_written = false;
  int init_from_line = 0;  // of the key in the file (0: absent)
  int inherit_from_line = 0;
};

struct StageGraph {
  std::vector<int> init_dep;     // per stage: the init_from stage's index, or -1
  std::vector<int> inherit_dep;  // per stage: the inherit_from stage's index, or -1
  std::vector<int> order;        // every stage once, dependencies first, else file order

  // The stages `stage` depends on (init_from first), each once.
  std::vector<int> Dependencies(int stage) const;
};

// Throws InputError naming `source`, the line and the field for a stage name
// that is not a stage, and for a cycle ("dependency cycle: a -> b -> a").
StageGraph BuildStageGraph(const std::vector<StageEdges>& stages, const std::string& source);

}  // namespace hrlq
