// `regolith telemetry TRACE.csv` on a regolith trace v1 file (no flags).
#include "trace_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regolith;
  try {
    const telemetry::Trace tr = telemetry::parse_trace(fuzz::text_of(data, size), "fuzz.csv", {});
    fuzz::check_trace(tr);
  } catch (const telemetry::TraceError&) {
  }
  return 0;
}
