// Fixture of the layers_catch_link_back_edge test: the "high" layer, which
// may use low.
namespace hrlq_layer_fixture {
int LowAnswer();
int HighAnswer() { return 41; }
int HighTwice() { return 2 * LowAnswer(); }
}  // namespace hrlq_layer_fixture
