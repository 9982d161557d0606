// SPDX-License-Identifier: Apache-2.0
// placeholder: implemented by its stage
