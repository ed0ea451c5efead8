// The one-screen text summary `maintbot validate` prints.
#pragma once

#include <string>

#include "maintbot/model/assembly.hpp"

namespace maintbot::model {

[[nodiscard]] std::string summarize(const Assembly& assembly);

}  // namespace maintbot::model
