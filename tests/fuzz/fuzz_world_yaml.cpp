// libFuzzer target: the world YAML reader (LoadWorld on a .yaml file).
#include "articover/sim/loader.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = articover::fuzz::WriteInput("input_world.yaml", data, size);
  articover::fuzz::ExpectOnlyInputErrors([&] { (void)articover::LoadWorld(path); });
  return 0;
}
