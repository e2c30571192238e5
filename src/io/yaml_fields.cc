#include "io/yaml_fields.h"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "io/yaml_tree.h"

namespace hrlq {

namespace {

bool IsQuoted(const YAML::Node& n) { return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"; }

// Plain scalars of a file have the tag "?", quoted ones "!"; an explicit tag
// must be a numeric one. Nodes built in memory (a config written and merged
// into an experiment's settings) have none.
bool HasNumericTag(const YAML::Node& n) {
  const std::string& tag = n.Tag();
  return tag == "?" || tag.empty() || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t prev = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

}  // namespace

std::string DescribeYaml(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "no value";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar:
      return IsQuoted(n) ? fmt::format("the string \"{}\"", n.Scalar()) : fmt::format("'{}'", n.Scalar());
    default: return "nothing";
  }
}

std::string UnknownFieldMessage(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  size_t best_d = 3;  // suggest only close spellings
  for (const auto& k : known) {
    const size_t d = EditDistance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  std::string msg = "unknown field";
  if (!best.empty()) msg += fmt::format(" (did you mean '{}'?)", best);
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  return msg + "; known fields: " + list;
}

double YamlNumber(const YAML::Node& v, const std::string& source, int line, const std::string& field) {
  auto fail = [&](const std::string& problem) { throw InputError(source, line, field, problem); };
  if (!v.IsScalar() || !HasNumericTag(v)) fail(fmt::format("expected a number, got {}", DescribeYaml(v)));
  const std::string& text = v.Scalar();
  std::string bare = text;
  std::transform(bare.begin(), bare.end(), bare.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!bare.empty() && (bare[0] == '+' || bare[0] == '-')) bare.erase(0, 1);
  if (!bare.empty() && bare[0] == '.') bare.erase(0, 1);
  if (bare == "nan" || bare == "inf" || bare == "infinity")
    fail(fmt::format("must be a finite number, got '{}'", text));
  // YAML allows a leading '+', from_chars does not.
  const char* b = text.data();
  const char* e = text.data() + text.size();
  if (b != e && *b == '+') ++b;
  double x = 0;
  const auto [ptr, ec] = std::from_chars(b, e, x);
  if (ec == std::errc::result_out_of_range) fail(fmt::format("'{}' is out of the range of a double", text));
  if (ec != std::errc() || ptr != e || b == e) fail(fmt::format("expected a number, got {}", DescribeYaml(v)));
  if (!std::isfinite(x)) fail(fmt::format("must be a finite number, got '{}'", text));
  return x;
}

void CheckNoRepeatedKeys(const YAML::Node& n, const std::string& source, const std::string& path) {
  if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) CheckNoRepeatedKeys(n[i], source, fmt::format("{}[{}]", path, i));
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = NodeText(it->first);
    const std::string field = path.empty() ? key : path + "." + key;
    const int line = it->first.Mark().line + 1;
    const auto [at, fresh] = seen.emplace(key, line);
    if (!fresh) throw InputError(source, line, field, fmt::format("repeated field (first on line {})", at->second));
    CheckNoRepeatedKeys(it->second, source, field);
  }
}

YamlFields::YamlFields(const YAML::Node& node, std::string source, std::string prefix)
    : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw InputError(source_, node_.Mark().line + 1, prefix_.empty() ? "(top level)" : prefix_,
                     "expected a mapping of fields, got " + DescribeYaml(node_));
}

YamlFields::YamlFields(YAML::Node* out) : out_(out) {}

int YamlFields::LineOf(const char* key) const {
  if (node_ && node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->first.Mark().line + 1;
    return node_.Mark().line + 1;
  }
  return 0;
}

void YamlFields::Fail(const char* key, const std::string& problem) const {
  throw InputError(source_, LineOf(key), Path(key), problem);
}

bool YamlFields::Has(const char* key) const {
  if (!reading()) return false;
  asked_.emplace_back(key);
  if (!node_ || !node_.IsMap()) return false;
  const YAML::Node& map = node_;
  return static_cast<bool>(map[key]);
}

void YamlFields::Keys(const std::vector<std::string>& required, const std::vector<std::string>& optional) {
  if (!reading() || !node_ || !node_.IsMap()) return;
  std::vector<std::string> all = required;
  all.insert(all.end(), optional.begin(), optional.end());
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = NodeText(it->first);
    if (std::find(all.begin(), all.end(), k) == all.end())
      throw InputError(source_, it->first.Mark().line + 1, Path(k.c_str()), UnknownFieldMessage(k, all));
  }
  for (const auto& k : required)
    if (!Has(k.c_str())) throw InputError(source_, node_.Mark().line + 1, Path(k.c_str()), "missing required field");
}

YAML::Node YamlFields::Get(const char* key) {
  seen_.emplace_back(key);
  // An absent key gives an undefined node (false in a boolean context); a
  // default-constructed YAML::Node would be a defined null.
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& map = node_;
  return map[key];
}

void YamlFields::Field(const char* key, double* v) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  *v = YamlNumber(n, source_, LineOf(key), Path(key));
}

namespace {
// A scalar for an integer or boolean field: plain (or tagged), not quoted.
bool PlainScalar(const YAML::Node& n) { return n.IsScalar() && HasNumericTag(n); }
}  // namespace

// Integers and booleans: a plain scalar that yaml-cpp decodes as T (for an
// unsigned T, without a minus sign: yaml-cpp would wrap it around).
template <class T>
void YamlFields::PlainField(const char* key, T* v, const char* expected) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  T x;
  const bool negative = std::is_unsigned_v<T> && n.IsScalar() && !n.Scalar().empty() && n.Scalar()[0] == '-';
  if (!PlainScalar(n) || negative || !YAML::convert<T>::decode(n, x))
    Fail(key, std::string("expected ") + expected + ", got " + DescribeYaml(n));
  *v = x;
}

void YamlFields::Field(const char* key, int* v) { PlainField(key, v, "an integer"); }
void YamlFields::Field(const char* key, int64_t* v) { PlainField(key, v, "an integer"); }
void YamlFields::Field(const char* key, uint64_t* v) { PlainField(key, v, "a non-negative integer"); }
void YamlFields::Field(const char* key, bool* v) { PlainField(key, v, "true or false"); }

void YamlFields::Field(const char* key, std::string* v) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  if (!n.IsScalar()) Fail(key, "expected text, got " + DescribeYaml(n));
  *v = n.Scalar();
}

// Lists: written in flow style; read from a sequence, or from one scalar
// standing for a one-element list. decode(node, line, path, alone) reads one
// element (alone: the scalar that stands for the list) or throws InputError.
template <class T, class Decode>
void YamlFields::ListField(const char* key, std::vector<T>* v, const char* list_of, Decode decode) {
  if (!reading()) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (const T& x : *v) seq.push_back(x);
    seq.SetStyle(YAML::EmitterStyle::Flow);
    (*out_)[key] = seq;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  if (n.IsScalar()) {
    *v = {decode(n, LineOf(key), Path(key), true)};
    return;
  }
  if (!n.IsSequence()) Fail(key, std::string("expected a list of ") + list_of + ", got " + DescribeYaml(n));
  std::vector<T> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.push_back(decode(n[i], n[i].Mark().line + 1, Path(key) + fmt::format("[{}]", i), false));
  *v = std::move(out);
}

void YamlFields::Field(const char* key, std::vector<double>* v) {
  ListField(key, v, "numbers", [this](const YAML::Node& e, int line, const std::string& path, bool) {
    return YamlNumber(e, source_, line, path);
  });
}

void YamlFields::Field(const char* key, std::vector<int>* v) {
  ListField(key, v, "integers", [this](const YAML::Node& e, int line, const std::string& path, bool alone) {
    int x;
    if (!PlainScalar(e) || !YAML::convert<int>::decode(e, x))
      throw InputError(
          source_, line, path,
          std::string(alone ? "expected an integer or a list of them, got " : "expected an integer, got ") +
              DescribeYaml(e));
    return x;
  });
}

void YamlFields::Field(const char* key, std::vector<std::string>* v) {
  ListField(key, v, "strings", [this](const YAML::Node& e, int line, const std::string& path, bool) {
    if (!e.IsScalar()) throw InputError(source_, line, path, "expected text, got " + DescribeYaml(e));
    return e.Scalar();
  });
}

YAML::Node YamlFields::Raw(const char* key) {
  YAML::Node n = Get(key);
  if (n && n.IsNull()) Fail(key, "value missing");
  return n;
}

void YamlFields::Put(const char* key, const YAML::Node& node) { (*out_)[key] = node; }

void YamlFields::Section(const char* key, const std::function<void(YamlFields&)>& visit) {
  if (!reading()) {
    YAML::Node sub(YAML::NodeType::Map);
    YamlFields w(&sub);
    visit(w);
    (*out_)[key] = sub;
    return;
  }
  YAML::Node n = Get(key);
  if (n && !n.IsMap()) Fail(key, "expected a mapping of fields, got " + DescribeYaml(n));
  YamlFields r(n ? n : YAML::Node(YAML::NodeType::Undefined), source_, Path(key));
  visit(r);
  r.Finish();
}

void YamlFields::Finish() {
  if (!reading() || !node_ || !node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = NodeText(it->first);
    if (std::find(seen_.begin(), seen_.end(), k) == seen_.end()) {
      // The fields read, then those only asked about, each once.
      std::vector<std::string> known;
      for (const auto* list : {&seen_, &asked_})
        for (const auto& key : *list)
          if (std::find(known.begin(), known.end(), key) == known.end()) known.push_back(key);
      throw InputError(source_, it->first.Mark().line + 1, Path(k.c_str()), UnknownFieldMessage(k, known));
    }
  }
}

namespace {
class StrictnessCheck : public YAML::EventHandler {
 public:
  explicit StrictnessCheck(const std::string& source) : source_(source) {}
  // A second document is reported at its first node (where its content
  // starts), or its start if it has none.
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) second_start_ = mark;
  }
  void OnDocumentEnd() override {
    if (documents_ > 1) SecondDocument(second_start_);
  }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw InputError(source_, mark.line + 1, "", "YAML aliases (*name) are not supported; write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    Node(mark);
    const int at = FirstControlCharacter(value);
    if (at >= 0)
      throw InputError(
          source_, mark.line + 1, "",
          fmt::format("control character (code {}) in '{}'", static_cast<int>(value[at]), value.substr(0, at)));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark);
    Deeper(mark);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark);
    Deeper(mark);
  }
  void OnMapEnd() override { --depth_; }

 private:
  // Nesting is bounded while the events stream, before yaml-cpp builds the
  // (recursive) tree; the project's files nest 4 levels at most.
  void Deeper(const YAML::Mark& mark) {
    if (++depth_ > kMaxYamlDepth)
      throw InputError(source_, mark.line + 1, "", fmt::format("nested deeper than {} levels", kMaxYamlDepth));
  }
  void Node(const YAML::Mark& mark) const {
    if (documents_ > 1) SecondDocument(mark);
  }
  [[noreturn]] void SecondDocument(const YAML::Mark& mark) const {
    throw InputError(source_, mark.line + 1, "", "expected one YAML document, got several");
  }
  const std::string& source_;
  int documents_ = 0;
  int depth_ = 0;
  YAML::Mark second_start_;
};
}  // namespace

void CheckYamlText(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  StrictnessCheck check(source);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(check)) {
    }
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
}

YAML::Node LoadYamlString(const std::string& text, const std::string& source) {
  CheckYamlText(text, source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  CheckNoRepeatedKeys(root, source);
  return root;
}

YAML::Node LoadYamlFile(const std::string& path) {
  return LoadYamlString(ReadFileOrThrow(path, InputKind::kConfig), path);
}

}  // namespace hrlq
