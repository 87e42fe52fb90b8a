// shadelab/probe_json.h — `shadelab probe --json`: a ProbeResult as JSON. The schema is
// docs/probe.schema.json (described in docs/probe.md).
#pragma once

#include <nlohmann/json.hpp>

#include <shadelab/probe.h>

namespace shadelab {

nlohmann::ordered_json probeToJson(const ProbeResult& r);

}  // namespace shadelab
