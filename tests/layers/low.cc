// Fixture of the layers_catch_link_back_edge test: the "low" layer calls a
// function only the "high" layer (which depends on low) defines.
namespace hrlq_layer_fixture {
int HighAnswer();
int LowAnswer() { return HighAnswer() + 1; }
}  // namespace hrlq_layer_fixture
