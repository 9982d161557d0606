// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace agronav {

/// The library version, "MAJOR.MINOR.PATCH", the one given to CMake's project().
const char* version() noexcept;

}  // namespace agronav
