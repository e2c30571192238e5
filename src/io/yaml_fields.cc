#include "io/yaml_fields.h"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/checks.h"

#include "core/atomic_file.h"

namespace hrlq {

YamlFields::YamlFields(const YAML::Node& node, std::string source, std::string prefix)
    : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw InputError(source_, node_.Mark().line + 1, prefix_.empty() ? "(top level)" : prefix_,
                     "expected a mapping of key: value");
}

YamlFields::YamlFields(YAML::Node* out) : out_(out) {}

int YamlFields::LineOf(const char* key) const {
  if (node_ && node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.as<std::string>() == key) return it->first.Mark().line + 1;
    return node_.Mark().line + 1;
  }
  return 0;
}

void YamlFields::Fail(const char* key, const std::string& problem) const {
  throw InputError(source_, LineOf(key), Path(key), problem);
}

YAML::Node YamlFields::Get(const char* key) {
  seen_.emplace_back(key);
  // An absent key gives an undefined node (false in a boolean context); a
  // default-constructed YAML::Node would be a defined null.
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& map = node_;
  YAML::Node n = map[key];
  if (n && n.IsNull()) Fail(key, "value missing");
  return n;
}

namespace {
bool IsNonFiniteSpelling(const std::string& s) {
  std::string l = s;
  std::transform(l.begin(), l.end(), l.begin(), ::tolower);
  return l == ".nan" || l == ".inf" || l == "-.inf" || l == "+.inf" || l == "nan" || l == "inf" ||
         l == "-inf" || l == "infinity" || l == "-infinity";
}
}  // namespace

void YamlFields::Field(const char* key, double* v) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  if (!n.IsScalar()) Fail(key, "expected a number");
  double x;
  if (!YAML::convert<double>::decode(n, x)) Fail(key, "not a number: '" + n.Scalar() + "'");
  if (!std::isfinite(x) || IsNonFiniteSpelling(n.Scalar())) Fail(key, "must be finite, got '" + n.Scalar() + "'");
  *v = x;
}

void YamlFields::Field(const char* key, int* v) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  int x;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, x)) Fail(key, "expected an integer, got '" + n.Scalar() + "'");
  *v = x;
}

void YamlFields::Field(const char* key, int64_t* v) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  long long x;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, x))
    Fail(key, "expected an integer, got '" + n.Scalar() + "'");
  *v = x;
}

void YamlFields::Field(const char* key, uint64_t* v) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  unsigned long long x;
  if (!n.IsScalar() || (!n.Scalar().empty() && n.Scalar()[0] == '-') ||
      !YAML::convert<unsigned long long>::decode(n, x))
    Fail(key, "expected a non-negative integer, got '" + n.Scalar() + "'");
  *v = x;
}

void YamlFields::Field(const char* key, bool* v) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  bool x;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, x)) Fail(key, "expected true or false, got '" + n.Scalar() + "'");
  *v = x;
}

void YamlFields::Field(const char* key, std::string* v) {
  if (!reading()) {
    (*out_)[key] = *v;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  if (!n.IsScalar()) Fail(key, "expected a string");
  *v = n.Scalar();
}

void YamlFields::Field(const char* key, std::vector<double>* v) {
  if (!reading()) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (double x : *v) seq.push_back(x);
    seq.SetStyle(YAML::EmitterStyle::Flow);
    (*out_)[key] = seq;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  if (n.IsScalar()) {  // a single value stands for a one-element list
    double x;
    if (!YAML::convert<double>::decode(n, x) || !std::isfinite(x) || IsNonFiniteSpelling(n.Scalar()))
      Fail(key, "expected a finite number or a list of them, got '" + n.Scalar() + "'");
    *v = {x};
    return;
  }
  if (!n.IsSequence()) Fail(key, "expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    double x;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], x) || !std::isfinite(x) ||
        IsNonFiniteSpelling(n[i].Scalar()))
      throw InputError(source_, n[i].Mark().line + 1, Path(key) + fmt::format("[{}]", i),
                       "expected a finite number");
    out.push_back(x);
  }
  *v = std::move(out);
}

void YamlFields::Field(const char* key, std::vector<int>* v) {
  if (!reading()) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (int x : *v) seq.push_back(x);
    seq.SetStyle(YAML::EmitterStyle::Flow);
    (*out_)[key] = seq;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  if (n.IsScalar()) {
    int x;
    if (!YAML::convert<int>::decode(n, x)) Fail(key, "expected an integer or a list of them");
    *v = {x};
    return;
  }
  if (!n.IsSequence()) Fail(key, "expected a list of integers");
  std::vector<int> out;
  for (size_t i = 0; i < n.size(); ++i) {
    int x;
    if (!n[i].IsScalar() || !YAML::convert<int>::decode(n[i], x))
      throw InputError(source_, n[i].Mark().line + 1, Path(key) + fmt::format("[{}]", i), "expected an integer");
    out.push_back(x);
  }
  *v = std::move(out);
}

void YamlFields::Field(const char* key, std::vector<std::string>* v) {
  if (!reading()) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (const auto& x : *v) seq.push_back(x);
    seq.SetStyle(YAML::EmitterStyle::Flow);
    (*out_)[key] = seq;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  if (n.IsScalar()) {
    *v = {n.Scalar()};
    return;
  }
  if (!n.IsSequence()) Fail(key, "expected a list of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar())
      throw InputError(source_, n[i].Mark().line + 1, Path(key) + fmt::format("[{}]", i), "expected a string");
    out.push_back(n[i].Scalar());
  }
  *v = std::move(out);
}

YAML::Node YamlFields::Raw(const char* key) { return Get(key); }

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
  YamlFields r(n ? n : YAML::Node(YAML::NodeType::Undefined), source_, Path(key));
  visit(r);
  r.Finish();
}

void YamlFields::Finish() {
  if (!reading() || !node_ || !node_.IsMap()) return;
  std::vector<std::pair<std::string, int>> keys;  // key, line: yaml-cpp keeps a repeated key's first value silently
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    const int line = it->first.Mark().line + 1;
    for (const auto& [prev, prev_line] : keys)
      if (prev == k)
        throw InputError(source_, line, Path(k.c_str()),
                         "repeated field (first on line " + std::to_string(prev_line) + ")");
    keys.emplace_back(k, line);
    if (std::find(seen_.begin(), seen_.end(), k) == seen_.end()) {
      std::string known;
      for (const auto& s : seen_) known += (known.empty() ? "" : ", ") + s;
      throw InputError(source_, it->first.Mark().line + 1, Path(k.c_str()),
                       "unknown field (known: " + known + ")");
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
    throw InputError(source_, mark.line + 1, "",
                     "YAML aliases (*name) are not supported; write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    Node(mark);
    const int at = FirstControlCharacter(value);
    if (at >= 0)
      throw InputError(source_, mark.line + 1, "",
                       fmt::format("control character (code {}) in '{}'", static_cast<int>(value[at]),
                                   value.substr(0, at)));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark);
  }
  void OnMapEnd() override {}

 private:
  void Node(const YAML::Mark& mark) const {
    if (documents_ > 1) SecondDocument(mark);
  }
  [[noreturn]] void SecondDocument(const YAML::Mark& mark) const {
    throw InputError(source_, mark.line + 1, "", "expected one YAML document, got several");
  }
  const std::string& source_;
  int documents_ = 0;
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
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
}

YAML::Node LoadYamlFile(const std::string& path) { return LoadYamlString(ReadFileOrThrow(path), path); }

}  // namespace hrlq
