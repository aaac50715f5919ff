// `wmr list`: the controllers, plants and reference types this build has, with every key, its
// unit, range and default, as text or JSON (the tools read the JSON: tools/wmr_list.py); the
// JSON also lists the performance indices (indices.h) under "indices".
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace wmr {

nlohmann::json ListJson();
std::string ListText();

}  // namespace wmr
