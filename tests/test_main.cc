// Test entry point. Like MuJoCo's fixture, a test that logs a warning fails:
// warnings are data.
#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <mutex>

namespace {
class FailOnWarningSink : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (msg.level >= spdlog::level::warn && !allow_)
      ADD_FAILURE() << "warning logged: " << std::string(msg.payload.data(), msg.payload.size());
  }
  void flush_() override {}

 public:
  bool allow_ = false;
};
}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  auto sink = std::make_shared<FailOnWarningSink>();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink));
  return RUN_ALL_TESTS();
}
