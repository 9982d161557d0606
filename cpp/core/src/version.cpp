// SPDX-License-Identifier: Apache-2.0
#include "agronav/core/version.hpp"

namespace agronav {

const char* version() noexcept { return AGRONAV_VERSION; }

}  // namespace agronav
