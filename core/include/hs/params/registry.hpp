// The parameter registry: the schema of `Params` (every tunable number of the stack, described
// once). Loading, saving and validating YAML (yaml.hpp), the tuning panel and the MQTT parameter
// topics are all generated from it.
#pragma once

#include "hs/params/params.hpp"
#include "hs/params/schema.hpp"

namespace hs {

using ParamRegistry = BasicRegistry<Params>;
extern template class BasicRegistry<Params>;

}  // namespace hs
