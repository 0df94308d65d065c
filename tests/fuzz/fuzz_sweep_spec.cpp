// libFuzzer target: the experiment-spec reader (LoadSweepSpec + ExpandSweep). The spec file sits
// three levels below the scratch directory, which links worlds/, so that the relative world
// paths of the seed specs ("../../../worlds/...") resolve.
#include "articover/experiments/sweep.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = articover::fuzz::WriteInput("a/b/c/input_spec.yaml", data, size);
  const auto out = articover::fuzz::ScratchDir() / "sweep_out";
  articover::fuzz::ExpectOnlyInputErrors([&] {
    const articover::experiments::SweepSpec spec = articover::experiments::LoadSweepSpec(path, out);
    (void)articover::experiments::ExpandSweep(spec);
  });
  return 0;
}
