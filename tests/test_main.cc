// Test entry point. Like MuJoCo's fixture, a test that logs a warning fails:
// warnings are data. tests/expect_warnings.h lets a test expect some.
#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <mutex>
#include <string>
#include <vector>

#include "expect_warnings.h"

namespace {

class FailOnWarningSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  // Under the sink's mutex.
  void Expect(bool on) {
    std::lock_guard<std::mutex> lock(mutex_);
    expecting_ = on;
    expected_.clear();
  }
  std::vector<std::string> Expected() {
    std::lock_guard<std::mutex> lock(mutex_);
    return expected_;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (msg.level < spdlog::level::warn) return;
    std::string text(msg.payload.data(), msg.payload.size());
    if (expecting_)
      expected_.push_back(std::move(text));
    else
      ADD_FAILURE() << "warning logged: " << text;
  }
  void flush_() override {}

 private:
  bool expecting_ = false;
  std::vector<std::string> expected_;
};

std::shared_ptr<FailOnWarningSink>& Sink() {
  static auto sink = std::make_shared<FailOnWarningSink>();
  return sink;
}

}  // namespace

namespace hrlq::testing {
ExpectWarnings::ExpectWarnings() { Sink()->Expect(true); }
ExpectWarnings::~ExpectWarnings() { Sink()->Expect(false); }
std::vector<std::string> ExpectWarnings::messages() const { return Sink()->Expected(); }
}  // namespace hrlq::testing

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", Sink()));
  return RUN_ALL_TESTS();
}
